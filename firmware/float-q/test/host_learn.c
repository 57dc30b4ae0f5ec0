/*
 * host_learn.c - fq_learn.c on the host, for tests/tests/float_q.rs: the
 * learner checked against a Rust twin of its definition (tests/tests/fq_twin,
 * which float_q_bench.rs also checks the PIC's float-q-bench against).
 *
 *   host_learn <beta_pct> <tau_pct> <q_init> <seed> <steps>
 *
 * runs fq_bench.c's loop for <steps> steps (states from the PRNG, an
 * obstacle pattern with 15 folded into 7; reward -1 when the front bit is
 * set, else +1 after forward, else 0), then prints one line of the 180
 * table bytes as QTableRead gives them (cq_table_byte) in hex, and one line
 * of how often each action was selected.  Built with cc -std=c99 with
 * fq_exp.c (the C form of fq_float.asm's exp).
 */
#include <stdio.h>
#include <stdlib.h>

#include "../fq_learn.h"

#define STATE_BITS 0x0Fu
#define ALL_BLOCKED 15u
#define FRONT_BLOCKED 7u
#define FRONT 0x01u

int main(int argc, char **argv)
{
    unsigned long steps;
    unsigned long n;
    unsigned long count[CQ_ACTIONS] = {0, 0, 0};
    uint8_t x = 0u;
    uint8_t a = 0u;
    unsigned i;
    if (argc != 6) {
        fprintf(stderr, "usage: host_learn beta_pct tau_pct q_init seed steps\n");
        return 2;
    }
    fq_beta_pct = (uint8_t)atoi(argv[1]);
    fq_tau_pct = (uint8_t)atoi(argv[2]);
    cq_q_init = (uint8_t)atoi(argv[3]);
    cq_seed((uint16_t)strtoul(argv[4], NULL, 0));
    steps = strtoul(argv[5], NULL, 0);
    cq_table_init();
    for (n = 0; n < steps; n++) {
        uint8_t y = (uint8_t)(cq_rand() & STATE_BITS);
        int8_t r = 0;
        if (y == ALL_BLOCKED) {
            y = FRONT_BLOCKED;
        }
        if (y & FRONT) {
            r = -1;
        } else if (a == CQ_ACTION_FORWARD) {
            r = 1;
        }
        cq_update(x, a, r, y);
        a = cq_select(y);
        count[a]++;
        x = y;
    }
    for (i = 0; i < CQ_TABLE_BYTES; i++) {
        printf("%02x", cq_table_byte((uint8_t)i));
    }
    printf("\n%lu %lu %lu\n", count[0], count[1], count[2]);
    return 0;
}
