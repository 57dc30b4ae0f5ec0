/*
 * fq_bench.c - the float learner alone on the PIC16F877, no protocol, no
 * board layer beyond one pin: what the float learning step costs, for the
 * budget figures of README.md, with float-q's own float helpers
 * (fq_float.asm) and exp: the committed image float-q-bench (the whole
 * float-q, fq_pic16f877.c, is the image float-q).
 *
 * The loop runs learning steps back to back on states drawn from the PRNG
 * (an obstacle pattern, 15 folded into 7 as cq_main.c does), reward +1 for
 * forward and -1 on the states with the front bit set, beta 0.2, tau 0.5,
 * and toggles RB4 after each step, so the time between two toggles is one
 * update plus one Boltzmann selection (tether budget --run --step-pin RB4
 * --step-mark toggle); step_done, which toggles it, is where
 * tests/tests/float_q_bench.rs stops to compare the table with its Rust twin.
 */
#include <stdint.h>

#include "pic16f877.h"
#include "fq_learn.h"

__code uint16_t __at(CONFIG_WORD_ADDR) cfg = TETHER_PIC16F877_CONFIG_DEFAULT;

#define BENCH_BETA_PCT 20u
#define BENCH_TAU_PCT 50u
#define BENCH_MARKER 0x10u
#define BENCH_STATE_BITS 0x0Fu
#define BENCH_ALL_BLOCKED 15u
#define BENCH_FRONT_BLOCKED 7u
#define BENCH_FRONT 0x01u

#include "fq_learn.c"

/* The test's breakpoint after each step (tests/tests/float_q_bench.rs reads the table there). */
void step_done(void)
{
    PORTB ^= BENCH_MARKER;
}

void main(void)
{
    uint8_t x = 0u;
    uint8_t a = 0u;
    TRISB = 0u;
    PORTB = 0u;
    fq_beta_pct = BENCH_BETA_PCT;
    fq_tau_pct = BENCH_TAU_PCT;
    cq_q_init = 0u; /* sdcc's start-up clears no RAM */
    cq_seed(0x2777u);
    cq_table_init();
    for (;;) {
        uint8_t y = (uint8_t)(cq_rand() & BENCH_STATE_BITS);
        int8_t r = 0;
        if (y == BENCH_ALL_BLOCKED) {
            y = BENCH_FRONT_BLOCKED;
        }
        if (y & BENCH_FRONT) {
            r = -1;
        } else if (a == CQ_ACTION_FORWARD) {
            r = 1;
        }
        cq_update(x, a, r, y);
        a = cq_select(y);
        x = y;
        step_done();
    }
}
