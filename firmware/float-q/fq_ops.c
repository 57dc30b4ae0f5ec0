/*
 * fq_ops.c - what the float operations of one float-q learning step cost on
 * the PIC16F877 (sdcc 4.2.0): neither float-q (fq_pic16f877.c) nor its
 * learner alone (fq_bench.c) fits the chip, but the float helpers and expf
 * alone do, so this times them.  Each operation runs between two toggles of
 * RB4 on volatile operands (so none is folded at compile time); the time
 * between consecutive toggles, less the toggle's own (the empty pair at the
 * start), is the operation's.  Order (tests/tests/float_q.rs reads it):
 *   0 nothing (the toggle and loop overhead)
 *   1 a + b          (___fsadd)
 *   2 a * b          (___fsmul)
 *   3 a / b          (___fsdiv)
 *   4 a < b          (___fslt)
 *   5 (float)u8      (___uchar2fs)
 *   6 expf(-0.35)    (the weight of an action 0.175 below the best at tau 0.5)
 *   7 expf(-3.0)
 *   8 expf(-20.0)
 */
#include <math.h>
#include <stdint.h>

#include "pic16f877.h"

__code uint16_t __at(CONFIG_WORD_ADDR) cfg = TETHER_PIC16F877_CONFIG_DEFAULT;

#define OPS_MARKER 0x10u

#include "expf.c"
#include "ldexpf.c"
#include "errno.c"

volatile float fa = 0.9f;
volatile float fb = 1.7f;
volatile float fr;
volatile uint8_t ub = 20u;
volatile uint8_t lt;

static void mark(void)
{
    PORTB ^= OPS_MARKER;
}

void main(void)
{
    TRISB = 0u;
    PORTB = 0u;
    for (;;) {
        mark();
        mark();
        fr = fa + fb;
        mark();
        fr = fa * fb;
        mark();
        fr = fa / fb;
        mark();
        lt = fa < fb;
        mark();
        fr = (float)ub;
        mark();
        fr = expf(-0.35f);
        mark();
        fr = expf(-3.0f);
        mark();
        fr = expf(-20.0f);
        mark();
    }
}
