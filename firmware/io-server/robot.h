/*
 * robot.h - Observe and Act for the robot whose pin map the build chose
 * (make ROBOT=alice|qbert|qbot|qbot9|epuck: robots/<robot>.h, included through ROBOT_HEADER).
 */
#ifndef IO_ROBOT_H
#define IO_ROBOT_H

#include <stdint.h>

#include "tether_msg.h"

#ifndef ROBOT_HEADER
#define ROBOT_HEADER "robots/alice.h"
#endif
#include ROBOT_HEADER

/** Sets the robot's pins up (motors off / arm centred, encoders on). */
void robot_init(void);

/** Fills an Observation: millis, the sensors of the pin map, encoders. */
void robot_observe(tether_observation_t *obs);

/** Carries out `action` and toggles the step-marker pin.  Returns
 *  TETHER_CODE_OUT_OF_RANGE for an action the robot lacks, else _NONE. */
uint8_t robot_act(uint8_t action);

#endif /* IO_ROBOT_H */
