/*
 * learner.h - the crawler's Q-learning of 003_a4ae4521bd628815.txt in
 * integers: a 4 x 4 table of int32 cells, the paper's Bellman update (its
 * equation 1) with alpha = 1/2 and gamma = 3/4, the reward the encoder's
 * velocity in counts a second, and a harsh penalty for repeating an action
 * that did not move the robot.  tether-bridge's learn::crawler computes the
 * same in floats.  Plain C99, no AVR headers: it builds for the host too.
 */
#ifndef CRAWLER_LEARNER_H
#define CRAWLER_LEARNER_H

#include <stdint.h>

/** Arm-position states: bit 0 the left arm forward, bit 1 the right arm. */
#define LEARNER_STATES 4u
/** Actions: robots/qbert.h's ROBOT_ACTIONS. */
#define LEARNER_ACTIONS 4u
/** Bytes of the table as it goes over the wire (int32 LE, row-major). */
#define LEARNER_TABLE_BYTES (LEARNER_STATES * LEARNER_ACTIONS * 4u)
/** Fewer counts than this in an action is "no movement". */
#define LEARNER_NO_MOVE_COUNTS 2
/** Added to the reward of a repeated action that did not move. */
#define LEARNER_PENALTY (-1000L)
/** gamma = GAMMA_NUM / GAMMA_DEN. */
#define LEARNER_GAMMA_NUM 3L
#define LEARNER_GAMMA_DEN 4L
/** alpha = 1 / ALPHA_DEN. */
#define LEARNER_ALPHA_DEN 2L

/** The table and what the update needs to remember. */
typedef struct {
    int32_t q[LEARNER_STATES][LEARNER_ACTIONS]; /**< the Q-table */
    uint8_t last_action;                        /**< previous action */
    uint8_t has_last;                           /**< 0 before the first */
    uint16_t steps;                             /**< updates so far */
    uint16_t penalties;                         /**< no-move penalties */
} learner_t;

/** Empties the table (every cell 0) and forgets the previous action. */
void learner_init(learner_t *l);

/** Learns from action `a` taken in state `s` (both < 4, not checked),
 *  which moved the encoder by `counts` in `ms` milliseconds (0 is taken as
 *  1) and led to `next`.  Returns the reward used, penalty included. */
int32_t learner_update(learner_t *l, uint8_t s, uint8_t a, int32_t counts,
                       uint16_t ms, uint8_t next);

/** The action of the largest value in state `s` (the first of equals). */
uint8_t learner_greedy(const learner_t *l, uint8_t s);

/** Byte `i` (< LEARNER_TABLE_BYTES) of the table as it goes over the wire:
 *  the cells row-major by state, each int32 little-endian. */
uint8_t learner_table_byte(const learner_t *l, uint8_t i);

/** The state after action `a` in state `s` (the arms are deterministic). */
uint8_t learner_next_state(uint8_t s, uint8_t a);

#endif /* CRAWLER_LEARNER_H */
