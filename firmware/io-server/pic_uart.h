/*
 * pic_uart.h - the USART of the PIC16F877 at 19200 baud 8N1: SPBRG 12 with
 * BRGH = 1 gives 4 MHz / (16 * 13) = 19231 baud (+0.16 %, datasheet Table
 * 10-4), the fastest standard rate within 2 % at 4 MHz; 10 bits a byte is
 * 520 instruction cycles.  The receive interrupt (PIC_UART_ISR) takes bytes
 * into a ring, so the main loop may spend a reply's time without losing
 * input; sending is polled (hal_tx, the name compact-q's wire code calls).
 */
#ifndef IO_PIC_UART_H
#define IO_PIC_UART_H

#include <stdint.h>

/** Receive ring (a power of two): 32 bytes, 16.6 ms of input. */
#define UART_RX_RING 32u
#define UART_RING_MASK (UART_RX_RING - 1u)

/** Received bytes, written by the interrupt at uart_head. */
extern volatile uint8_t uart_ring[UART_RX_RING];
/** Next slot the interrupt writes. */
extern volatile uint8_t uart_head;
/** Next slot the main loop reads. */
extern volatile uint8_t uart_tail;

/** Sets the USART up and enables its receive interrupt (PEIE too). */
void uart_init(void);

/** 1 if a received byte waits in the ring. */
#define uart_ready() (uart_tail != uart_head)

/** Takes the oldest received byte (call only when uart_ready()). */
uint8_t uart_pop(void);

/** Sends one byte, waiting for room in TXREG. */
void hal_tx(uint8_t b);

/** The receive interrupt's part: every byte in the FIFO into the ring (a
 *  full ring drops and counts it), framing errors (FERR, read before the
 *  byte it belongs to) and overruns (OERR, which stops reception until
 *  CREN is cleared, 10.2.2) counted.  No calls: it costs no stack level. */
#define PIC_UART_ISR()                                                        \
    if (PIR1 & PIR1_RCIF_MASK) {                                              \
        while (PIR1 & PIR1_RCIF_MASK) {                                       \
            uint8_t st_ = RCSTA;                                              \
            uint8_t b_ = RCREG;                                               \
            uint8_t next_ = (uint8_t)((uart_head + 1u) & UART_RING_MASK);      \
            if (st_ & RCSTA_FERR_MASK) {                                      \
                PIC_COUNT_FRAME_ERROR();                                 \
            }                                                                 \
            if (next_ == uart_tail) {                                         \
                PIC_COUNT_RING_FULL();                                    \
            } else {                                                          \
                uart_ring[uart_head] = b_;                                    \
                uart_head = next_;                                            \
            }                                                                 \
        }                                                                     \
        if (RCSTA & RCSTA_OERR_MASK) {                                        \
            RCSTA &= (uint8_t)~RCSTA_CREN_MASK;                               \
            RCSTA |= RCSTA_CREN_MASK;                                         \
            PIC_COUNT_OVERRUN();                                          \
        }                                                                     \
    }

#endif /* IO_PIC_UART_H */
