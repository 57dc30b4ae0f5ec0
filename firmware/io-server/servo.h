/*
 * servo.h - up to 4 servos on any digital pins, pulsed by Timer1 the way the
 * Arduino Servo library does it: one 20 ms frame in which the servos' pulses
 * follow one another, each started and ended by a Timer1 compare interrupt
 * that drives the pins.  Timer1 runs at clk/8 (0.5 us a tick) in CTC mode
 * (TOP = OCR1A), so each interrupt loads the length of the next interval and
 * the counter restarts at every match: a pulse lasts exactly its ticks, and
 * the pins move a fixed interrupt latency after each match.
 */
#ifndef IO_SERVO_H
#define IO_SERVO_H

#include <stdint.h>

/** Servos driven at once (Timer1 slots). */
#if defined(__SDCC_pic14)
/** Servos driven at once: 2 on the PIC16F877 (its 368 bytes of RAM). */
#define SERVO_SLOTS 2u
#else
#define SERVO_SLOTS 4u
#endif
/** The frame: one pulse per servo every 20 ms. */
#define SERVO_FRAME_US 20000u
/** Defaults of SetPinMode(Servo): the Arduino Servo library's. */
#define SERVO_DEFAULT_MIN_US 544u
#define SERVO_DEFAULT_MAX_US 2400u
/** Accepted pulse limits for ServoConfig (4 x 3000 us fit in one frame). */
#define SERVO_LIMIT_MIN_US 200u
#define SERVO_LIMIT_MAX_US 3000u
/** Largest angle of ServoWrite(Angle). */
#define SERVO_MAX_DEG 180u

/** Starts Timer1 and its compare-A interrupt (frames run with no servos). */
void servo_init(void);

/** Attaches `pin` (or reconfigures it if attached) with pulse limits, and
 *  centres it.  Returns TETHER_CODE_OUT_OF_RANGE for a bad pin or limits
 *  (min >= max, outside 200..3000 us), TETHER_CODE_BUSY if 4 other pins are
 *  attached, TETHER_CODE_NONE when done. */
uint8_t servo_attach(uint8_t pin, uint16_t min_us, uint16_t max_us);

/** Detaches `pin` if attached (its pin is left low, still an output). */
void servo_detach(uint8_t pin);

/** Sets an attached servo's pulse in microseconds, within its limits.
 *  TETHER_CODE_OUT_OF_RANGE if not attached or outside them, else _NONE. */
uint8_t servo_write_us(uint8_t pin, uint16_t us);

/** Sets an attached servo's angle 0..180 (mapped onto min..max).
 *  TETHER_CODE_OUT_OF_RANGE if not attached or above 180, else _NONE. */
uint8_t servo_write_deg(uint8_t pin, uint8_t deg);

/** The pulse of an attached servo in microseconds, 0 if not attached.
 *  (ATmega328P only: nothing calls it on the PIC16F877, whose program
 *  memory has no word to spare for it.) */
uint16_t servo_read_us(uint8_t pin);

#endif /* IO_SERVO_H */
