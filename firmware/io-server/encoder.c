/* encoder.c - see encoder.h. */
#include "encoder.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>

#define ENCODER_INT0_BIT PD2
#define ENCODER_INT1_BIT PD3

static volatile int32_t counts[ENCODER_MAX];
static volatile int8_t steps[ENCODER_MAX] = {1, 1};

#if defined(ENCODER_QUADRATURE)
/* Quadrature build: channel B of encoder 0 on PD3 gives the direction at
 * each change of A (forward when A and B differ just after it), so every
 * change of A counts +1 or -1: 2 counts per pulse.  Encoder 1 is absent. */
#define ENCODER_B_BIT PD3
ISR(INT0_vect)
{
    uint8_t p = PIND;
    uint8_t a = (uint8_t)((p >> ENCODER_INT0_BIT) & 1u);
    uint8_t b = (uint8_t)((p >> ENCODER_B_BIT) & 1u);
    counts[0] += (a != b) ? 1 : -1;
}
#else
ISR(INT0_vect)
{
    counts[0] += steps[0];
}
#endif

ISR(INT1_vect)
{
    counts[1] += steps[1];
}

void encoder_init(uint8_t count)
{
    uint8_t eicra = 0;
    uint8_t eimsk = 0;
    if (count >= 1u) {
        DDRD &= (uint8_t)~(1u << ENCODER_INT0_BIT);
        PORTD |= (uint8_t)(1u << ENCODER_INT0_BIT);
        eicra |= (uint8_t)(1u << ISC00); /* any change */
        eimsk |= (uint8_t)(1u << INT0);
#if defined(ENCODER_QUADRATURE)
        DDRD &= (uint8_t)~(1u << ENCODER_B_BIT);
        PORTD |= (uint8_t)(1u << ENCODER_B_BIT);
#endif
    }
    if (count >= 2u) {
        DDRD &= (uint8_t)~(1u << ENCODER_INT1_BIT);
        PORTD |= (uint8_t)(1u << ENCODER_INT1_BIT);
        eicra |= (uint8_t)(1u << ISC10);
        eimsk |= (uint8_t)(1u << INT1);
    }
    EICRA = eicra;
    EIFR = (uint8_t)((1u << INTF0) | (1u << INTF1)); /* forget edges of the set-up */
    EIMSK = eimsk;
}

int32_t encoder_count(uint8_t i)
{
    int32_t c = 0;
    if (i < ENCODER_MAX) {
        ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { c = counts[i]; }
    }
    return c;
}

void encoder_set_forward(uint8_t i, uint8_t forward)
{
    if (i < ENCODER_MAX) {
        steps[i] = forward ? (int8_t)1 : (int8_t)-1;
    }
}
