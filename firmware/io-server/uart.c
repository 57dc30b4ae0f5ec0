/*
 * uart.c - USART0: bytes received by the RX-complete interrupt go to a ring
 * buffer, so the main loop may spend milliseconds on a reply (or an ADC
 * read) without losing input; transmission is polled.
 */
#include "uart.h"

#include <avr/interrupt.h>
#include <avr/io.h>

#include "counters.h"

/* 115200 baud with U2X0 (see uart.h); a program that reuses this file at
 * another rate defines UART_UBRR (with U2X0: F_CPU / (8 * baud) - 1). */
#ifndef UART_UBRR
#define UART_UBRR 16u
#endif
#define UART_RING_MASK (UART_RX_RING - 1u)

#if (UART_RX_RING & UART_RING_MASK) != 0
#error "UART_RX_RING must be a power of two"
#endif

static volatile uint8_t rx_ring[UART_RX_RING];
static volatile uint8_t rx_head; /* written by the ISR */
static volatile uint8_t rx_tail; /* written by the main loop */

ISR(USART_RX_vect)
{
    uint8_t status = UCSR0A;
    uint8_t b = UDR0; /* read UDR0 after UCSR0A: the flags belong to it */
    uint8_t next = (uint8_t)((rx_head + 1u) & UART_RING_MASK);
    if (status & (1u << FE0)) {
        counter_inc(COUNTER_UART_FRAME_ERROR);
    }
    if (status & (1u << DOR0)) {
        counter_inc(COUNTER_UART_OVERRUN);
    }
    if (next == rx_tail) {
        counter_inc(COUNTER_RX_RING_FULL);
        return;
    }
    rx_ring[rx_head] = b;
    rx_head = next;
}

void uart_init(void)
{
    UBRR0H = (uint8_t)(UART_UBRR >> 8);
    UBRR0L = (uint8_t)UART_UBRR;
    UCSR0A = (uint8_t)(1u << U2X0);
    UCSR0C = (uint8_t)((1u << UCSZ01) | (1u << UCSZ00)); /* 8N1 */
    UCSR0B = (uint8_t)((1u << RXCIE0) | (1u << RXEN0) | (1u << TXEN0));
}

uint8_t uart_get(uint8_t *b)
{
    uint8_t tail = rx_tail;
    if (tail == rx_head) {
        return 0u;
    }
    *b = rx_ring[tail];
    rx_tail = (uint8_t)((tail + 1u) & UART_RING_MASK);
    return 1u;
}

uint8_t uart_rx_empty(void)
{
    return rx_tail == rx_head;
}

void uart_write(const uint8_t *data, uint8_t n)
{
    uint8_t i;
    for (i = 0; i < n; i++) {
        while ((UCSR0A & (1u << UDRE0)) == 0u) {
        }
        UDR0 = data[i];
    }
}
