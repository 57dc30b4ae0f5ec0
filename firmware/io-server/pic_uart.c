/* pic_uart.c - see pic_uart.h. */
#include "pic_uart.h"

#include "pic16f877.h"

#define SPBRG_19200 12u
/* TRISC: RC7 (RX) and RC6 (TX) inputs: the USART drives TX itself once
 * SPEN is set (datasheet 10.0: both TRISC bits set). */
#define TRISC_UART 0xC0u

volatile uint8_t uart_ring[UART_RX_RING];
volatile uint8_t uart_head;
volatile uint8_t uart_tail;

void uart_init(void)
{
    uart_head = 0u;
    uart_tail = 0u;
    TRISC |= TRISC_UART;
    SPBRG = SPBRG_19200;
    TXSTA = TXSTA_TXEN_MASK | TXSTA_BRGH_MASK;
    RCSTA = RCSTA_SPEN_MASK | RCSTA_CREN_MASK;
    PIE1 |= PIE1_RCIE_MASK;
    INTCON |= INTCON_PEIE_MASK;
}

uint8_t uart_pop(void)
{
    uint8_t tail = uart_tail;
    uint8_t b = uart_ring[tail];
    uart_tail = (uint8_t)((tail + 1u) & UART_RING_MASK);
    return b;
}

void hal_tx(uint8_t b)
{
    while (!(PIR1 & PIR1_TXIF_MASK)) {
    }
    TXREG = b;
}
