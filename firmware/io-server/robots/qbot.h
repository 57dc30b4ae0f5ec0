/*
 * robots/qbot.h - pin map of Qbot, the quadruped of 002_1399245238a6bee6.txt
 * (the Qbot thesis): four servo channels, the hind-left and hind-right hips
 * and the two motors of the front legs' parallel mechanism (each front
 * channel drives the left and the right leg's servo through one Y cable:
 * the thesis' lateral symmetry).  MG995 servos, 500..2500 us for 0..180
 * degrees, horns centred (90) with the joint vertical, the hind-right one
 * mounted mirrored.
 *
 * Act carries the thesis' action coding: action 0..15 is 4 bits, bit j
 * moves motor j by c = 3b - 2 grid positions (one up for a 1, two down for
 * a 0), clamped to the grid 0..ROBOT_QUAD_POSITIONS-1 across each joint's
 * collision-free range; Observation.sensors holds the four positions and,
 * fifth, the bit mask of the motors the last Act drove against an end of
 * their range (the range-limit penalty's input).
 *
 * Pin numbers are Arduino Uno numbers (D0..D13, A0..A5 = 14..19).  The
 * emulator's world is emulator/src/world/qbot (wired.rs has this map).
 */
#ifndef ROBOT_QBOT_H
#define ROBOT_QBOT_H

/** Identity.firmware: 12 bytes at most, names the pin map. */
#ifndef ROBOT_FIRMWARE_NAME
#define ROBOT_FIRMWARE_NAME "io-srv-qbot"
#endif
/** Which io-server robot code this map uses (robot.c). */
#define ROBOT_KIND_QUAD 1

/** Sensors of an Observation: 4 motor positions and the limit mask. */
#define ROBOT_SENSOR_COUNT 5u
#define ROBOT_SENSOR_CHANNELS {0u}
#define ROBOT_ENCODER_COUNT 0u

/** Servos (slots 0..3): hind-left D9, hind-right D10, front motor A D11,
 *  front motor B D12. */
#define ROBOT_QUAD_CHANNELS 4u
#define ROBOT_SERVO_PINS {9u, 10u, 11u, 12u}
#define ROBOT_SERVO_MIN_US 500u
#define ROBOT_SERVO_MAX_US 2500u

/** Grid positions per motor: 5 in the thesis' first experiments (qbot9.h:
 *  9, its fifth). */
#ifndef ROBOT_QUAD_POSITIONS
#define ROBOT_QUAD_POSITIONS 5u
#endif

/** Servo angle of position 0 of each channel, degrees: the joints at -24,
 *  -24 (mirrored: servo 114), 4 and -44 degrees from the vertical. */
#define ROBOT_QUAD_DEG0 {66, 114, 94, 46}
/** Servo degrees from one position to the next: the ranges of 48, 48, 40
 *  and 40 degrees over ROBOT_QUAD_POSITIONS - 1 steps. */
#ifndef ROBOT_QUAD_STEP_DEG
#define ROBOT_QUAD_STEP_DEG {12, -12, 10, 10}
#endif

/** Toggled once per Act, for run-time budget reports (D13 = PB5). */
#define ROBOT_STEP_PIN 13u

/** Actions: every 4-bit number. */
#define ROBOT_ACTION_COUNT 16u

#endif /* ROBOT_QBOT_H */
