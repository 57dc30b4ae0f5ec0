/*
 * robots/epuck.h - pin map of the e-puck of 004_97e26140aa8600e7.txt (the
 * relational Q-learning paper) behind an ATmega328P: eight IR proximity
 * sensors on the ADC, two wheels whose speed is a PWM duty and a direction
 * bit each.
 *
 * Sensors: the e-puck reads 0..4095; the world puts a reading r on its
 * channel as r * 5 V / 4096, so the 10-bit ADC (AVcc = 5 V) reads exactly
 * r / 4 (rounded down) and the host multiplies by 4 to get the e-puck's
 * scale back (to one ADC step, 4 counts).  The six front sensors the paper
 * perceives with (ps0, ps1, ps2, ps5, ps6, ps7) are on A0..A5; the two back
 * ones (ps3, ps4), which no perception uses but equation 9's reward reads,
 * on ADC6 / ADC7 (the analog-only pins of the TQFP package, A6 / A7 on a
 * Nano).  Observation.sensors is ps0..ps7 in that order.
 *
 * Wheels: the duty of the enable pin's fast PWM (Timer0, 976.6 Hz) sets the
 * speed, 4 steps/s per count of high time: OCR0x = speed / 4 - 1 is high
 * for speed / 4 of the 256 counts of a period, so a duty of 125 / 256 is
 * 500 steps/s (the full 256 would be 1024; the e-puck stops at 1000).  The
 * direction pin: high = forward.  The world reading the pins is
 * emulator/src/world/epuck/wired.rs.
 *
 * Act a (0..24) is the pair (a / 5, a % 5) of motor choices {-500, -100,
 * 200, 300, 500} steps/s for (left, right), the numbering of the direct
 * world's ACTIONS (emulator/src/world/epuck/direct.rs).
 *
 * Pin numbers are Arduino Uno numbers (D0..D13, A0..A5 = 14..19).
 */
#ifndef ROBOT_EPUCK_H
#define ROBOT_EPUCK_H

/** Identity.firmware: 12 bytes at most, names the pin map. */
#define ROBOT_FIRMWARE_NAME "io-srv-epuck"
/** Which io-server robot code this map uses (robot.c). */
#define ROBOT_KIND_PWM_WHEELS 1

/** IR sensors ps0..ps7: ADC channels (ps3, ps4 at the back on ADC6, ADC7). */
#define ROBOT_SENSOR_COUNT 8u
#define ROBOT_SENSOR_CHANNELS {0u, 1u, 2u, 6u, 7u, 3u, 4u, 5u}
/** No wheel encoders (the e-puck's steppers count their own steps). */
#define ROBOT_ENCODER_COUNT 0u

/* Motors: PWM speed (D5 = PD5 = OC0B left, D6 = PD6 = OC0A right) and
 * direction (D4 = PD4 left, D7 = PD7 right, high = forward). */
#define ROBOT_LEFT_EN_PIN   5u
#define ROBOT_LEFT_DIR_PIN  4u
#define ROBOT_RIGHT_EN_PIN  6u
#define ROBOT_RIGHT_DIR_PIN 7u

/** Toggled once per Act, for run-time budget reports (D8 = PB0). */
#define ROBOT_STEP_PIN 8u

/* The motor choices of one wheel: {PWM duty (OCR0x), forward}.  Speed =
 * 4 (duty + 1) steps/s: -500, -100, 200, 300, 500. */
#define ROBOT_WHEEL_CHOICES 5u
#define ROBOT_WHEEL_SPEEDS {                                  \
    {124u, 0u}, /* -500 */                                    \
    {24u, 0u},  /* -100 */                                    \
    {49u, 1u},  /*  200 */                                    \
    {74u, 1u},  /*  300 */                                    \
    {124u, 1u}, /*  500 */                                    \
}

/** Actions: every (left, right) pair, left * ROBOT_WHEEL_CHOICES + right. */
#define ROBOT_ACTION_COUNT 25u

#endif /* ROBOT_EPUCK_H */
