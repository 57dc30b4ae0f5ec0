/* pic_counters.c - counters.h on the PIC16F877: the interrupt increments
 * its counters directly (PIC_UART_ISR); the main loop's go with interrupts
 * off, as a 16-bit increment takes several instructions.  The counter is
 * reached through FSR / INDF: sdcc's pic14 code indexes an array of 16-bit
 * values with a library multiply.  (counters.h's `counters` array is the
 * ATmega328P's; here they are pic_counters.) */
#include "pic_counters.h"

#include "pic16f877.h"

pic_counters_t pic_counters;

/* Points FSR / IRP at the low byte of counter i (a macro: sdcc 4.2.0 may
 * move an INDF access across a call). */
#define POINT(i)                                                        \
    do {                                                                \
        if ((uint16_t)&pic_counters >= 0x100u) {                        \
            STATUS |= STATUS_IRP_MASK;                                  \
        } else {                                                        \
            STATUS &= (uint8_t)~STATUS_IRP_MASK;                        \
        }                                                               \
        FSR = (uint8_t)((uint8_t)(uint16_t)&pic_counters + (i) + (i));  \
    } while (0)

void pic_counters_init(void)
{
    uint8_t i;
    for (i = 0; i < 2u * COUNTER_COUNT; i++) {
        pic_counters.b[i] = 0u;
    }
}

void counter_inc(uint8_t i)
{
    if (i < COUNTER_COUNT) {
        INTCON &= (uint8_t)~INTCON_GIE_MASK;
        POINT(i);
        INDF++;
        if (INDF == 0u) {
            FSR++;
            INDF++;
        }
        INTCON |= INTCON_GIE_MASK;
    }
}

uint16_t counter_get(uint8_t i)
{
    uint8_t lo = 0u;
    uint8_t hi = 0u;
    if (i < COUNTER_COUNT) {
        INTCON &= (uint8_t)~INTCON_GIE_MASK;
        POINT(i);
        lo = INDF;
        FSR++;
        hi = INDF;
        INTCON |= INTCON_GIE_MASK;
    }
    return (uint16_t)(((uint16_t)hi << 8) | lo);
}
