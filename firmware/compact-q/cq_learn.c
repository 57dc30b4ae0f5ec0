/* cq_learn.c - Compact Q-Learning, integer only (see cq_learn.h). */
#include "cq_learn.h"

uint8_t cq_q[CQ_CELLS];
uint8_t cq_par[CQ_PARAMS];
uint8_t cq_rand_lo = (uint8_t)CQ_RAND_ZERO_SEED;
uint8_t cq_rand_hi = (uint8_t)(CQ_RAND_ZERO_SEED >> 8);

void cq_seed(uint16_t folded)
{
    cq_rand_lo = (uint8_t)folded;
    cq_rand_hi = (uint8_t)(folded >> 8);
    if (folded == 0u) {
        cq_rand_lo = (uint8_t)CQ_RAND_ZERO_SEED;
        cq_rand_hi = (uint8_t)(CQ_RAND_ZERO_SEED >> 8);
    }
}

/* x ^= x << 7; x ^= x >> 9; x ^= x << 8 on x = hi:lo, byte by byte (16-bit
 * shifts cost the PIC temporaries and cycles). */
uint16_t cq_rand(void)
{
    uint8_t t_hi = (uint8_t)((uint8_t)(cq_rand_hi << 7) | (uint8_t)(cq_rand_lo >> 1));
    uint8_t t_lo = (uint8_t)(cq_rand_lo << 7);
    cq_rand_hi ^= t_hi;
    cq_rand_lo ^= t_lo;
    cq_rand_lo ^= (uint8_t)(cq_rand_hi >> 1);
    cq_rand_hi ^= cq_rand_lo;
    return (uint16_t)(((uint16_t)cq_rand_hi << 8) | cq_rand_lo);
}

void cq_table_init(void)
{
    uint8_t i;
    for (i = 0; i < CQ_CELLS; i++) {
        cq_q[i] = cq_q_init;
    }
}

/* First cell of state s's row: s * 3 without a multiply. */
#define CQ_ROW(s) ((uint8_t)((s) + (s) + (s)))

uint8_t cq_select(uint8_t s)
{
    uint8_t base = CQ_ROW(s);
    uint8_t a;
    uint16_t total = (uint16_t)CQ_ACTIONS + cq_q[base] + cq_q[base + 1u] + cq_q[base + 2u];
    uint16_t mask = 1u;
    uint16_t r;
    uint16_t acc = 0u;
    while (mask < total - 1u) {
        mask = (uint16_t)((mask << 1) | 1u);
    }
    do {
        r = cq_rand() & mask;
    } while (r >= total);
    for (a = 0; a < CQ_ACTIONS - 1u; a++) {
        acc += (uint16_t)cq_q[base + a] + 1u;
        if (r < acc) {
            return a;
        }
    }
    return CQ_ACTIONS - 1u;
}

uint8_t cq_greedy(uint8_t s)
{
    uint8_t base = CQ_ROW(s);
    uint8_t best = 0u;
    uint8_t ties = 1u;
    uint8_t v = cq_q[base];
    uint8_t a;
    for (a = 1u; a < CQ_ACTIONS; a++) {
        if (cq_q[base + a] > v) {
            best = a;
            v = cq_q[base + a];
            ties = 1u;
        } else if (cq_q[base + a] == v) {
            ties++;
        }
    }
    /* No single best action (a state never learned has all its cells equal): choose as while learning,
     * so the robot does not push one way for ever where the table knows nothing. */
    if (ties > 1u) {
        return cq_select(s);
    }
    return best;
}

void cq_update(uint8_t x, uint8_t a, int8_t r, uint8_t y)
{
    uint8_t cell = (uint8_t)(CQ_ROW(x) + a);
    uint8_t yb = CQ_ROW(y);
    uint8_t q = cq_q[cell];
    uint8_t v = cq_q[yb];
    uint16_t t;
    if (cq_q[yb + 1u] > v) {
        v = cq_q[yb + 1u];
    }
    if (cq_q[yb + 2u] > v) {
        v = cq_q[yb + 2u];
    }
    t = q;
    if (q < cq_theta_q) {
        if (v >= cq_v_high) {
            t += cq_gamma_high;
        } else if (v >= cq_v_low) {
            t += cq_gamma_low;
        }
    }
    if (r > 0) {
        t++;
    } else if (r < 0 && t > 0u) {
        t--;
    }
    if (t > cq_q_max) {
        t = cq_q_max;
    }
    cq_q[cell] = (uint8_t)t;
}
