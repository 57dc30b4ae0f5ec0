/*
 * pic_counters.h - counters.h's counters on the PIC16F877 as bytes, so the
 * interrupt increments one in four instructions (pic_asm.h) where sdcc's
 * pic14 code for a volatile uint16_t takes twenty.
 */
#ifndef IO_PIC_COUNTERS_H
#define IO_PIC_COUNTERS_H

#include <stdint.h>

#include "counters.h"
#include "pic_asm.h"

/** The counters, low byte first. */
typedef union {
    uint16_t w[COUNTER_COUNT];     /**< each counter */
    uint8_t b[2u * COUNTER_COUNT]; /**< their bytes */
} pic_counters_t;

/** The counters (counter_inc / counter_get, and the interrupt). */
extern pic_counters_t pic_counters;

/** Zeroes every counter (sdcc's pic14 start-up clears no RAM). */
void pic_counters_init(void);

/* The interrupt's counters, by byte offset (literals for the assembler). */
#if COUNTER_RX_RING_FULL != 7u || COUNTER_UART_OVERRUN != 8u || COUNTER_UART_FRAME_ERROR != 9u
#error "counters.h renumbered: update the byte offsets below"
#endif
/** +1 on the counters the receive interrupt keeps. */
#define PIC_COUNT_RING_FULL() PIC_ASM_INC16("pic_counters", "14", "15")
#define PIC_COUNT_OVERRUN() PIC_ASM_INC16("pic_counters", "16", "17")
#define PIC_COUNT_FRAME_ERROR() PIC_ASM_INC16("pic_counters", "18", "19")

#endif /* IO_PIC_COUNTERS_H */
