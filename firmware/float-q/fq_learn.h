/*
 * fq_learn.h - float-q: the floating-point Q-learning that seed paper
 * 000_2777f31e0e014d2d (section 6) compares Compact Q-Learning against, on
 * compact-q's main loop, wire path and board layer (firmware/compact-q),
 * which include this header in place of cq_learn.h and cq_eeprom.h
 * (CQ_LEARNER_HEADER, see fq_pic16f877.c).  It gives the same interface
 * under the same names:
 *
 *   cells       IEEE-754 binary32 (sdcc's float), one array per action (a
 *               15 x 3 table is 180 bytes, more than one 80-byte PIC bank)
 *   update      Q(x, a) += beta (r + gamma max_b Q(y, b) - Q(x, a)),
 *               gamma = 0.9 (FQ_GAMMA, fixed as in the paper)
 *   selection   Boltzmann: P(a | x) = exp(Q(x, a) / tau) / sum_b exp(Q(x, b) / tau),
 *               computed as exp((Q(x, a) - max_b Q(x, b)) / tau) with fq_exp
 *               (fq_exp.h; fq_float.asm on the PIC)
 *   exploit     the first action with the largest Q(x, a)
 *   PRNG        compact-q's xorshift16 (7, 9, 8), the same definition
 *
 * beta and tau come from LearnStart's parameters, reinterpreted (LearnParams
 * has no float fields): theta_q is beta in hundredths (20 = 0.2), v_high is
 * tau in hundredths (50 = 0.5; 0 selects greedily, the limit tau -> 0).
 * q_init is the initial value of every cell (an integer); q_max only has to
 * be >= q_init (compact-q's check); gamma_high, v_low and gamma_low are not
 * used.  PolicySave stores them, so PolicyLoad resumes with the same beta
 * and tau.
 */
#ifndef FQ_LEARN_H
#define FQ_LEARN_H

#include <stdint.h>

/* ---- the learner interface compact-q's cq_main.c uses (cq_learn.h) ---- */
#define CQ_STATES 15u
#define CQ_ACTIONS 3u
/** Cells of the table: state * CQ_ACTIONS + action. */
#define CQ_CELLS 45u
#define CQ_ACTION_FORWARD 0u
#define CQ_RAND_ZERO_SEED 0xACE1u

/** LearnStart's seven byte parameters, in LearnParams' order. */
#define CQ_PARAMS 7u
extern uint8_t cq_par[CQ_PARAMS];
#define cq_q_init (cq_par[0])
#define cq_q_max (cq_par[1])
#define cq_theta_q (cq_par[2])
#define cq_v_high (cq_par[3])
#define cq_gamma_high (cq_par[4])
#define cq_v_low (cq_par[5])
#define cq_gamma_low (cq_par[6])
/** beta in hundredths (LearnParams.theta_q). */
#define fq_beta_pct (cq_par[2])
/** tau in hundredths (LearnParams.v_high). */
#define fq_tau_pct (cq_par[3])
/** xorshift16 state x = hi:lo (never 0). */
extern uint8_t cq_rand_lo, cq_rand_hi;

void cq_seed(uint16_t folded);
uint16_t cq_rand(void);
/** Every cell = (float)q_init. */
void cq_table_init(void);
/** Boltzmann selection in state s (one PRNG draw; greedy, no draw, when tau is 0). */
uint8_t cq_select(uint8_t s);
/** The first action with the largest cell in state s. */
uint8_t cq_greedy(uint8_t s);
/** Q(x, a) += beta (r + gamma max_b Q(y, b) - Q(x, a)). */
void cq_update(uint8_t x, uint8_t a, int8_t r, uint8_t y);

/** The learner's working floats: the row maximum m (cq_greedy leaves it), 1 / tau (in an update,
 *  Q(x, a)), the weight w0, w0 + w1, and the value in hand.  The whole float-q keeps them in its
 *  frame buffer, free while a learning step runs (FQ_WORK, fq_pic16f877.c). */
struct fq_work {
    float v;
    float k;
    float w0;
    float w1;
    float d;
};

/** The table as QTableRead, PolicySave and PolicyLoad carry it: the 45
 *  cells row-major (cell = state * 3 + action, as compact-q's), each 4
 *  bytes of IEEE-754 binary32, little-endian: byte i is byte i % 4 of cell
 *  i / 4.  QTableChunk's total is therefore 180 (bytes, not cells). */
#define CQ_TABLE_BYTES 180u
uint8_t cq_table_byte(uint8_t i);
void cq_table_set_byte(uint8_t i, uint8_t v);

/** The Identity name. */
#define CQ_NAME_LEN 7u
#define CQ_NAME {'f', 'l', 'o', 'a', 't', '-', 'q'}

/* ---- the EEPROM layout (cq_eeprom.h's names; the PIC has 256 bytes) ----
 *   0x00        policy magic FQ 0xF5 (compact-q's is 0xC5: one's policy is
 *               never loaded as the other's)
 *   0x01..0x07  the seven parameters
 *   0x08, 0x09  period_ms, little-endian
 *   0x0A, 0x0B  the PRNG state, little-endian
 *   0x0C..0xBF  the table, 180 bytes as QTableRead gives them
 *   0xC0        minutes recorded (0..31)
 *   0xC2..0xFF  the per-minute reward sums, i16 little-endian, minute i at
 *               0xC2 + 2 i: 31 minutes (compact-q keeps 96; the paper's
 *               run is 20 minutes of learning and 10 of testing)
 */
#define CQ_EEPROM_H
#define CQ_EE_MAGIC_ADDR 0x00u
#define CQ_EE_MAGIC 0xF5u
#define CQ_EE_PARAMS 0x01u
#define CQ_EE_PERIOD 0x08u
#define CQ_EE_RAND 0x0Au
#define CQ_EE_CELLS 0x0Cu
#define CQ_EE_MINUTES_ADDR 0xC0u
#define CQ_EE_SUMS 0xC2u
#define CQ_EE_MINUTES 31u

#endif /* FQ_LEARN_H */
