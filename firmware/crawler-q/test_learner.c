/* test_learner.c - learner.c on the host: the update's arithmetic, the
 * penalty, the greedy choice and the wire layout of the table. */
#include <stdio.h>

#include "learner.h"

static int failures;

#define EXPECT(cond)                                                   \
    do {                                                               \
        if (!(cond)) {                                                 \
            printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond);     \
            failures++;                                                \
        }                                                              \
    } while (0)

int main(void)
{
    learner_t l;
    learner_init(&l);
    /* 723 counts in 723 ms: 1000 counts a second; Q = (1000 + 0) / 2. */
    EXPECT(learner_update(&l, 0, 2, 723, 723, 2) == 1000);
    EXPECT(l.q[0][2] == 500);
    /* The future term: 3/4 of the best in the next state. */
    EXPECT(learner_update(&l, 2, 3, 0, 723, 0) == 0);
    EXPECT(l.q[2][3] == (0 + (500 * 3) / 4) / 2);
    /* Repeating an action that moved nothing: the penalty. */
    EXPECT(learner_update(&l, 0, 1, 1, 723, 1) == 1);
    EXPECT(learner_update(&l, 1, 1, -1, 723, 1) == -1 - 1000);
    EXPECT(l.penalties == 1);
    /* A repeat that moved is no penalty; 0 ms counts as 1. */
    EXPECT(learner_update(&l, 1, 1, 2, 0, 1) == 2000);
    EXPECT(l.penalties == 1 && l.steps == 5);
    EXPECT(learner_greedy(&l, 0) == 2);
    EXPECT(learner_greedy(&l, 3) == 0); /* the first of equals */
    l.q[3][1] = -2;
    EXPECT(learner_table_byte(&l, (3 * 4 + 1) * 4) == 0xFE);
    EXPECT(learner_table_byte(&l, (3 * 4 + 1) * 4 + 3) == 0xFF);
    EXPECT(learner_table_byte(&l, 2 * 4) == (uint8_t)(l.q[0][2] & 0xFF));
    EXPECT(learner_next_state(0, 2) == 2 && learner_next_state(3, 0) == 2 && learner_next_state(2, 1) == 3);
    if (failures == 0) {
        printf("learner: all passed\n");
    }
    return failures == 0 ? 0 : 1;
}
