/*
 * cq_learn.h - the Compact Q-Learning of Asadpour and Siegwart (seed paper
 * 000_2777f31e0e014d2d, section 3.3 and section 5), integer only:
 *
 *   cells       unsigned bytes, Q(x, a) in 0 .. q_max (240 in the paper)
 *   selection   roulette: T = |A| + sum_a Q(x, a); r uniform in 0 .. T - 1;
 *               the first action a whose partial sum sum_{k <= a} (Q(x, k) + 1)
 *               is above r (the paper's "random number ... less than or equal to
 *               the partial sum" with r counted from 1)
 *   update      Q(x, a) <- clamp(Q(x, a) + r + f(x, a, y), 0, q_max),
 *               f = gamma(v(y)) if Q(x, a) < theta_q else 0,
 *               v(y) = max_b Q(y, b),
 *               gamma(v) = gamma_high if v >= v_high, gamma_low if
 *               v_low <= v < v_high, else 0 (2 / 64, 1 / 32 in the paper)
 *   exploit     the first action with the largest Q(x, a)
 *   PRNG        xorshift16 (7, 9, 8), see cq_rand
 *
 * The host twin (bridge/src/learn/compact_q.rs) implements exactly this, so
 * for the same seed and the same states the two tables are equal bit for bit.
 * No pointers, no multiplication or division (the PIC16F877 has neither
 * hardware nor stack levels to spare for library calls).
 */
#ifndef CQ_LEARN_H
#define CQ_LEARN_H

#include <stdint.h>

/** States: 4 thresholded sensors, 16 patterns, the all-blocked one folded
 *  into another (cq_state), so 15 (the paper's number). */
#define CQ_STATES 15u
/** Actions: 0 forward, 1 turn left, 2 turn right. */
#define CQ_ACTIONS 3u
/** Cells of the table, row-major: state * CQ_ACTIONS + action. */
#define CQ_CELLS 45u
/** The straight move, the one action that earns +1. */
#define CQ_ACTION_FORWARD 0u
/** PRNG state used when a seed folds to 0 (xorshift's one fixed point). */
#define CQ_RAND_ZERO_SEED 0xACE1u

/** The Q-table. */
extern uint8_t cq_q[CQ_CELLS];
/** The table as QTableRead, PolicySave and PolicyLoad carry it (cq_main.c): here one byte per
 *  cell; another learner on the same main loop (firmware/float-q) gives its own. */
#define CQ_TABLE_BYTES CQ_CELLS
#define cq_table_byte(i) (cq_q[(i)])
#define cq_table_set_byte(i, v) (cq_q[(i)] = (v))
/** Learner parameters, in LearnParams' order (protocol/src/message.rs) and
 *  the EEPROM's (cq_eeprom.h): one array, so that saving and loading them is
 *  a loop. */
#define CQ_PARAMS 7u
extern uint8_t cq_par[CQ_PARAMS];
#define cq_q_init (cq_par[0])
#define cq_q_max (cq_par[1])
#define cq_theta_q (cq_par[2])
#define cq_v_high (cq_par[3])
#define cq_gamma_high (cq_par[4])
#define cq_v_low (cq_par[5])
#define cq_gamma_low (cq_par[6])
/** xorshift16 state x = hi:lo (never 0). */
extern uint8_t cq_rand_lo, cq_rand_hi;

/** Sets the PRNG state from a 32-bit seed folded by the caller to 16 bits,
 *  (seed ^ (seed >> 16)) & 0xFFFF (no 32-bit argument: it would cost the PIC
 *  temporaries), or CQ_RAND_ZERO_SEED if that is 0. */
void cq_seed(uint16_t folded);
/** One xorshift16 step: x ^= x << 7; x ^= x >> 9; x ^= x << 8 (16-bit
 *  arithmetic); returns the new state. */
uint16_t cq_rand(void);
/** Fills every cell with cq_q_init. */
void cq_table_init(void);
/** Roulette selection in state `s` (draws 1 or more PRNG numbers: a draw
 *  is masked with the smallest 2^k - 1 >= T - 1 and redrawn while >= T). */
uint8_t cq_select(uint8_t s);
/** Exploiting in state `s`: the action with the largest cell (no PRNG draw)
 *  when one is largest; when the largest is shared, cq_select(s) instead. */
uint8_t cq_greedy(uint8_t s);
/** The update of Q(x, a) after reward `r` (-1, 0, +1) and next state `y`. */
void cq_update(uint8_t x, uint8_t a, int8_t r, uint8_t y);

#endif /* CQ_LEARN_H */
