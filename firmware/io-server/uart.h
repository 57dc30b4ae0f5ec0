/*
 * uart.h - USART0 at 115200 baud, 8N1, receive interrupt into a ring buffer.
 *
 * 115200 with U2X0 = 1: UBRR0 = F_CPU / (8 * baud) - 1 = 16 gives
 * 16 MHz / (8 * 17) = 117647 baud, 2.1 % fast: inside the receiver's
 * tolerance (about +-2.5 % at 8N1 with U2X0, datasheet table 20-3), the same
 * setting an Arduino Uno uses at 115200.
 */
#ifndef IO_UART_H
#define IO_UART_H

#include <stdint.h>

/** Receive ring size: a power of two up to 256; 64 bytes = 5.4 ms of input
 *  at 115200 baud, longer than the longest reply the main loop sends
 *  meanwhile.  A program at a slower rate whose main loop blocks longer sets
 *  it higher: crawler-q (9600 baud) builds with 256, as its two table
 *  reports block for 94 ms, 90 bytes of input, more than 64 hold. */
#ifndef UART_RX_RING
#define UART_RX_RING 64u
#endif
#if UART_RX_RING > 256u
#error "UART_RX_RING indexes are uint8_t: at most 256"
#endif

/** Sets USART0 up and enables its receive interrupt. */
void uart_init(void);

/** Takes the oldest received byte into *b: 1 if there was one, else 0. */
uint8_t uart_get(uint8_t *b);

/** 1 if no received byte is waiting (call with interrupts off to sleep). */
uint8_t uart_rx_empty(void);

/** Sends `n` bytes, waiting for room in UDR0 before each. */
void uart_write(const uint8_t *data, uint8_t n);

#endif /* IO_UART_H */
