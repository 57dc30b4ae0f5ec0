/* learner.c - see learner.h. */
#include "learner.h"

void learner_init(learner_t *l)
{
    uint8_t s;
    uint8_t a;
    for (s = 0; s < LEARNER_STATES; s++) {
        for (a = 0; a < LEARNER_ACTIONS; a++) {
            l->q[s][a] = 0;
        }
    }
    l->last_action = 0;
    l->has_last = 0;
    l->steps = 0;
    l->penalties = 0;
}

static int32_t row_max(const learner_t *l, uint8_t s)
{
    return l->q[s][learner_greedy(l, s)];
}

int32_t learner_update(learner_t *l, uint8_t s, uint8_t a, int32_t counts,
                       uint16_t ms, uint8_t next)
{
    int32_t reward;
    int32_t target;
    if (ms == 0u) {
        ms = 1u;
    }
    /* Velocity in counts a second, as the paper's encoder difference over
     * the millis() difference. */
    reward = (int32_t)((counts * 1000L) / (int32_t)ms);
    if (l->has_last && a == l->last_action && counts > -LEARNER_NO_MOVE_COUNTS
        && counts < LEARNER_NO_MOVE_COUNTS) {
        reward += LEARNER_PENALTY;
        l->penalties++;
    }
    target = reward + (row_max(l, next) * LEARNER_GAMMA_NUM) / LEARNER_GAMMA_DEN;
    l->q[s][a] += (target - l->q[s][a]) / LEARNER_ALPHA_DEN;
    l->last_action = a;
    l->has_last = 1u;
    l->steps++;
    return reward;
}

uint8_t learner_greedy(const learner_t *l, uint8_t s)
{
    uint8_t a;
    uint8_t best = 0;
    for (a = 1; a < LEARNER_ACTIONS; a++) {
        if (l->q[s][a] > l->q[s][best]) {
            best = a;
        }
    }
    return best;
}

uint8_t learner_table_byte(const learner_t *l, uint8_t i)
{
    uint8_t cell = (uint8_t)(i / 4u);
    uint32_t v = (uint32_t)l->q[cell / LEARNER_ACTIONS][cell % LEARNER_ACTIONS];
    return (uint8_t)(v >> (8u * (i % 4u)));
}

uint8_t learner_next_state(uint8_t s, uint8_t a)
{
    switch (a) {
    case 0u: return (uint8_t)(s & ~1u); /* left arm back */
    case 1u: return (uint8_t)(s | 1u);  /* left arm forward */
    case 2u: return (uint8_t)(s | 2u);  /* right arm forward */
    default: return (uint8_t)(s & ~2u); /* right arm back */
    }
}
