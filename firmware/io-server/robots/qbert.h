/*
 * robots/qbert.h - pin map of Qbert, the two-arm crawler of
 * 003_a4ae4521bd628815.txt: two servo arms (joint 0 the left arm, joint 1
 * the right one, mirror-mounted: 120 degrees swings the left arm back and
 * the right arm forward) drag the body forward; one wheel encoder on a
 * trailing wheel measures how far it went.
 *
 * Pin numbers are Arduino Uno numbers (D0..D13, A0..A5 = 14..19).
 */
#ifndef ROBOT_QBERT_H
#define ROBOT_QBERT_H

/** Identity.firmware: 12 bytes at most, names the pin map. */
#define ROBOT_FIRMWARE_NAME "io-srv-qbert"
/** Which io-server robot code this map uses (robot.c). */
#define ROBOT_KIND_ARM 1

/** No analog sensors: Observation.sensors holds the two servo angles. */
#define ROBOT_SENSOR_COUNT 0u
#define ROBOT_SENSOR_CHANNELS {0u}

/** One quadrature wheel encoder: channel A on INT0 (PD2, D2), B on D3 (PD3);
 *  each change of A counts +1 forward, -1 backward (both builds, io-server
 *  and crawler-q, compile encoder.c with ENCODER_QUADRATURE). */
#define ROBOT_ENCODER_COUNT 1u
#define ROBOT_ENCODER_B_PIN 3u

/** crawler-q's LEDs: red while it learns, green once it exploits. */
#define ROBOT_RED_LED_PIN   7u
#define ROBOT_GREEN_LED_PIN 8u

/* Arm servos, attached at reset (servo slots 0 and 1). */
#define ROBOT_SHOULDER_PIN 9u
#define ROBOT_ELBOW_PIN    10u
#define ROBOT_SERVO_MIN_US 544u
#define ROBOT_SERVO_MAX_US 2400u
/** The two positions of each joint, in degrees. */
#define ROBOT_ARM_LOW_DEG  60u
#define ROBOT_ARM_HIGH_DEG 120u

/** Toggled once per Act, for run-time budget reports (D13 = PB5). */
#define ROBOT_STEP_PIN 13u

/* Actions: {joint (0 shoulder, 1 elbow), angle}. 4 arm positions x 4
 * actions, as the crawler's Q-learner has them. */
#define ROBOT_ACTION_COUNT 4u
#define ROBOT_ACTIONS {                                    \
    {0u, ROBOT_ARM_HIGH_DEG}, /* 0: shoulder up */         \
    {0u, ROBOT_ARM_LOW_DEG},  /* 1: shoulder down */       \
    {1u, ROBOT_ARM_HIGH_DEG}, /* 2: elbow up */            \
    {1u, ROBOT_ARM_LOW_DEG},  /* 3: elbow down */          \
}

#endif /* ROBOT_QBERT_H */
