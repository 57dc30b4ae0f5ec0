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

/* The cell at byte offset j (state * 4) of a row.  sdcc's pic14 port scales a float array's index
 * by a call of __muluchar (and 7 bytes of RAM for it); a data pointer to the byte offset needs
 * neither (cq_table_init; the learning step's reads and writes are fq_cell.asm's). */
#if defined(__SDCC)
#define FQ_AT(row, j) (*(__data float *)&(row).b[(j)])
#else
#define FQ_AT(row, j) ((row).f[(j) >> 2])
#endif

/* The working values (fq_learn.h, struct fq_work): the builder's, or these. */
#ifndef FQ_WORK
static struct fq_work fq_work;
#define FQ_WORK fq_work
#endif
#define W FQ_WORK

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

#if defined(__SDCC)
/* Q(s, a), and Q(s, a) = v: fq_cell.asm. */
float fq_cell(uint8_t a, uint8_t s);
void fq_put(float v, uint8_t a, uint8_t s);
#define cell fq_cell
#else
static float cell(uint8_t a, uint8_t s)
{
    if (a == 0u) {
        return fq_q0.f[s];
    }
    if (a == 1u) {
        return fq_q1.f[s];
    }
    return fq_q2.f[s];
}

static void fq_put(float v, uint8_t a, uint8_t s)
{
    if (a == 0u) {
        fq_q0.f[s] = v;
    } else if (a == 1u) {
        fq_q1.f[s] = v;
    } else {
        fq_q2.f[s] = v;
    }
}
#endif

void cq_table_init(void)
{
    uint8_t j;
    W.d = (float)cq_q_init;
    for (j = 0u; j < FQ_ROW_BYTES; j = (uint8_t)(j + 4u)) {
        FQ_AT(fq_q0, j) = W.d;
        FQ_AT(fq_q1, j) = W.d;
        FQ_AT(fq_q2, j) = W.d;
    }
}

/* Also leaves max_b Q(s, b) in W.v (the largest cell, found by the same comparisons). */
uint8_t cq_greedy(uint8_t s)
{
    uint8_t best = 0u;
    W.v = cell(0u, s);
    if (cell(1u, s) > W.v) {
        best = 1u;
        W.v = cell(1u, s);
    }
    if (cell(2u, s) > W.v) {
        best = 2u;
        W.v = cell(2u, s);
    }
    return best;
}

/* W.d = exp((Q(s, a) - m) k) with m = W.v, k = W.k; 0 below FQ_EXP_FLOOR. */
static void weight(uint8_t a, uint8_t s)
{
    W.d = cell(a, s) - W.v;
    W.d = W.d * W.k;
    if (W.d < FQ_EXP_FLOOR) {
        W.d = 0.0f;
    } else {
        W.d = fq_exp(W.d);
    }
}

uint8_t cq_select(uint8_t s)
{
    if (fq_tau_pct == 0u) {
        return cq_greedy(s);
    }
    (void)cq_greedy(s); /* m = W.v */
    W.k = 100.0f / (float)fq_tau_pct; /* 1 / tau */
    weight(0u, s);
    W.w0 = W.d;
    weight(1u, s);
    W.w1 = W.w0 + W.d; /* w0 + w1 */
    weight(2u, s);
    W.d = W.w1 + W.d;
    /* u uniform in (0, w0 + w1 + w2): a draw is 1..65535. */
    W.d = (float)cq_rand() * FQ_DRAW_SCALE * W.d;
    if (W.d < W.w0) {
        return 0u;
    }
    if (W.d < W.w1) {
        return 1u;
    }
    return 2u;
}

/* Q(x, a) += beta (r + gamma max_b Q(y, b) - Q(x, a)), one operation at a time in the order of the
 * expression (W.k holds Q(x, a)). */
void cq_update(uint8_t x, uint8_t a, int8_t r, uint8_t y)
{
    (void)cq_greedy(y); /* W.v = max_b Q(y, b) */
    W.d = FQ_GAMMA * W.v;
    W.d = (float)r + W.d;
    W.k = cell(a, x);
    W.d = W.d - W.k;
    W.d = (float)fq_beta_pct * FQ_HUNDREDTH * W.d;
    W.k = W.k + W.d;
    fq_put(W.k, a, x);
}

/* Byte i of the row-major table: cell i / 4 = state * 3 + action, byte i % 4
 * of it (sdcc keeps a float little-endian).  Returns the row's byte index,
 * the action in bits 6..7 (no division on the PIC). */
#define FQ_ACTION_SHIFT 6u
#define FQ_BYTE_MASK 0x3Fu
static uint8_t locate(uint8_t i)
{
    uint8_t cell = (uint8_t)(i >> 2);
    uint8_t s = 0u;
    while (cell >= CQ_ACTIONS) {
        cell = (uint8_t)(cell - CQ_ACTIONS);
        s++;
    }
    return (uint8_t)((uint8_t)(cell << FQ_ACTION_SHIFT) | (uint8_t)(s << 2) | (uint8_t)(i & 3u));
}

uint8_t cq_table_byte(uint8_t i)
{
    uint8_t j = locate(i);
    uint8_t a = (uint8_t)(j >> FQ_ACTION_SHIFT);
    j &= FQ_BYTE_MASK;
    if (a == 0u) {
        return fq_q0.b[j];
    }
    if (a == 1u) {
        return fq_q1.b[j];
    }
    return fq_q2.b[j];
}

void cq_table_set_byte(uint8_t i, uint8_t v)
{
    uint8_t j = locate(i);
    uint8_t a = (uint8_t)(j >> FQ_ACTION_SHIFT);
    j &= FQ_BYTE_MASK;
    if (a == 0u) {
        fq_q0.b[j] = v;
    } else if (a == 1u) {
        fq_q1.b[j] = v;
    } else {
        fq_q2.b[j] = v;
    }
}
