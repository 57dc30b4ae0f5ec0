/*
 * pic_counters.h - counters.h's counters on the PIC16F877 as bytes, so the
 * interrupt increments one with a carry by hand (PIC_COUNT), which sdcc's
 * pic14 code does in a few instructions where a volatile uint16_t takes
 * twenty.
 */
#ifndef IO_PIC_COUNTERS_H
#define IO_PIC_COUNTERS_H

#include <stdint.h>

#include "counters.h"

/** The counters, low byte first. */
typedef union {
    uint16_t w[COUNTER_COUNT];     /**< each counter */
    uint8_t b[2u * COUNTER_COUNT]; /**< their bytes */
} pic_counters_t;

/** The counters (counter_inc / counter_get, and the interrupt). */
extern pic_counters_t pic_counters;

/** Adds one to counter `i` (a constant) from the interrupt. */
#define PIC_COUNT(i) \
    if (++pic_counters.b[2u * (i)] == 0u) { ++pic_counters.b[2u * (i) + 1u]; }

#endif /* IO_PIC_COUNTERS_H */
