/* fq_learn.c - float Q-learning with Boltzmann selection (see fq_learn.h). */
#include "fq_exp.h"
#include "fq_learn.h"

/** gamma, fixed as in the paper. */
#define FQ_GAMMA 0.9f
/** Parameters are carried in hundredths. */
#define FQ_HUNDREDTH 0.01f
/** 1 / 65536: a 16-bit draw as a fraction of 1. */
#define FQ_DRAW_SCALE (1.0f / 65536.0f)
/** Weights of arguments below this are taken as 0: exp(-80) is 1.8e-35,
 *  nothing next to the best action's 1 (fq_exp itself gives 0 below -87). */
#define FQ_EXP_FLOOR (-80.0f)
/** Bytes of one action's row (15 floats). */
#define FQ_ROW_BYTES 60u

/* One array per action: each fits a bank. */
union fq_row {
    float f[CQ_STATES];
    uint8_t b[FQ_ROW_BYTES];
};
union fq_row fq_q0, fq_q1, fq_q2;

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

/* compact-q's xorshift16 (7, 9, 8), byte by byte. */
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
    uint8_t s;
    float v = (float)cq_q_init;
    for (s = 0; s < CQ_STATES; s++) {
        fq_q0.f[s] = v;
        fq_q1.f[s] = v;
        fq_q2.f[s] = v;
    }
}

uint8_t cq_greedy(uint8_t s)
{
    uint8_t best = 0u;
    float v = fq_q0.f[s];
    if (fq_q1.f[s] > v) {
        best = 1u;
        v = fq_q1.f[s];
    }
    if (fq_q2.f[s] > v) {
        best = 2u;
    }
    return best;
}

/* exp(d * k) for d = Q - max Q <= 0, 0 below FQ_EXP_FLOOR. */
static float weight(float d, float k)
{
    d = d * k;
    if (d < FQ_EXP_FLOOR) {
        return 0.0f;
    }
    return fq_exp(d);
}

uint8_t cq_select(uint8_t s)
{
    float m;
    float k;
    float w0;
    float w1;
    float u;
    if (fq_tau_pct == 0u) {
        return cq_greedy(s);
    }
    m = fq_q0.f[s];
    if (fq_q1.f[s] > m) {
        m = fq_q1.f[s];
    }
    if (fq_q2.f[s] > m) {
        m = fq_q2.f[s];
    }
    k = 100.0f / (float)fq_tau_pct; /* 1 / tau */
    w0 = weight(fq_q0.f[s] - m, k);
    w1 = weight(fq_q1.f[s] - m, k);
    /* u uniform in (0, sum of weights): a draw is 1..65535. */
    u = (float)cq_rand() * FQ_DRAW_SCALE * (w0 + w1 + weight(fq_q2.f[s] - m, k));
    if (u < w0) {
        return 0u;
    }
    if (u < w0 + w1) {
        return 1u;
    }
    return 2u;
}

void cq_update(uint8_t x, uint8_t a, int8_t r, uint8_t y)
{
    float v = fq_q0.f[y];
    float q;
    if (fq_q1.f[y] > v) {
        v = fq_q1.f[y];
    }
    if (fq_q2.f[y] > v) {
        v = fq_q2.f[y];
    }
    if (a == 0u) {
        q = fq_q0.f[x];
    } else if (a == 1u) {
        q = fq_q1.f[x];
    } else {
        q = fq_q2.f[x];
    }
    q += (float)fq_beta_pct * FQ_HUNDREDTH * ((float)r + FQ_GAMMA * v - q);
    if (a == 0u) {
        fq_q0.f[x] = q;
    } else if (a == 1u) {
        fq_q1.f[x] = q;
    } else {
        fq_q2.f[x] = q;
    }
}

/* Byte i of the row-major table: cell i / 4 = state * 3 + action, byte i % 4
 * of it (sdcc keeps a float little-endian).  Returns the row's byte index
 * and leaves the action in row_action (no division on the PIC). */
static uint8_t row_action;
static uint8_t locate(uint8_t i)
{
    uint8_t cell = (uint8_t)(i >> 2);
    uint8_t s = 0u;
    while (cell >= CQ_ACTIONS) {
        cell = (uint8_t)(cell - CQ_ACTIONS);
        s++;
    }
    row_action = cell;
    return (uint8_t)((uint8_t)(s << 2) | (uint8_t)(i & 3u));
}

uint8_t cq_table_byte(uint8_t i)
{
    uint8_t j = locate(i);
    if (row_action == 0u) {
        return fq_q0.b[j];
    }
    if (row_action == 1u) {
        return fq_q1.b[j];
    }
    return fq_q2.b[j];
}

void cq_table_set_byte(uint8_t i, uint8_t v)
{
    uint8_t j = locate(i);
    if (row_action == 0u) {
        fq_q0.b[j] = v;
    } else if (row_action == 1u) {
        fq_q1.b[j] = v;
    } else {
        fq_q2.b[j] = v;
    }
}
