/*
 * robots/qbot9.h - Qbot (robots/qbot.h) with 9 grid positions per motor, as
 * in the thesis' fifth and sixth experiments: the same ranges in steps of 6,
 * -6, 5 and 5 servo degrees.
 */
#ifndef ROBOT_QBOT9_H
#define ROBOT_QBOT9_H

#define ROBOT_FIRMWARE_NAME "io-srv-qbot9"
#define ROBOT_QUAD_POSITIONS 9u
#define ROBOT_QUAD_STEP_DEG {6, -6, 5, 5}
#include "qbot.h"

#endif /* ROBOT_QBOT9_H */
