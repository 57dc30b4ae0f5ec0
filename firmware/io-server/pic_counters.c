/* pic_counters.c - counters.h on the PIC16F877: the interrupt increments
 * its counters directly (PIC_UART_ISR); the main loop's go with interrupts
 * off, as a 16-bit increment takes several instructions. */
#include "counters.h"

#include "pic16f877.h"

volatile uint16_t counters[COUNTER_COUNT];

void counter_inc(uint8_t i)
{
    if (i < COUNTER_COUNT) {
        INTCON &= (uint8_t)~INTCON_GIE_MASK;
        counters[i]++;
        INTCON |= INTCON_GIE_MASK;
    }
}

uint16_t counter_get(uint8_t i)
{
    uint16_t v = 0;
    if (i < COUNTER_COUNT) {
        INTCON &= (uint8_t)~INTCON_GIE_MASK;
        v = counters[i];
        INTCON |= INTCON_GIE_MASK;
    }
    return v;
}
