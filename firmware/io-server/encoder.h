/*
 * encoder.h - single-channel wheel encoders on INT0 (D2) and INT1 (D3).
 *
 * Every edge (EICRA "any logical change") of an encoder pin is counted in its
 * interrupt, up or down by the sign the robot's last action gave the wheel
 * (a single-channel encoder cannot see direction; the motor's direction bit
 * knows it).  The pins are inputs with the pull-up on.
 *
 * Built with -DENCODER_QUADRATURE (crawler-q), encoder 0 is a two-channel
 * quadrature encoder instead: A on INT0 (D2), B on D3, and each change of A
 * counts +1 forward (A != B just after it) or -1 backward; INT1 is not used.
 */
#ifndef IO_ENCODER_H
#define IO_ENCODER_H

#include <stdint.h>

/** Encoders the hardware has (INT0, INT1). */
#define ENCODER_MAX 2u

/** Enables the first `count` (at most 2) encoder interrupts. */
void encoder_init(uint8_t count);

/** Count of encoder `i` since reset (0 for i >= ENCODER_MAX). */
int32_t encoder_count(uint8_t i);

/** Sets the sign edges of encoder `i` count with: forward 1 = +1, 0 = -1. */
void encoder_set_forward(uint8_t i, uint8_t forward);

#endif /* IO_ENCODER_H */
