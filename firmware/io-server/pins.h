/*
 * pins.h - the pin functions io_core.c calls, one implementation per MCU
 * (pins.c here, pic_pins.c on the PIC16F877, numbered in pic_pins.h).
 *
 * ATmega328P: Arduino Uno pin numbers: D0..D7 = PD0..PD7,
 * D8..D13 = PB0..PB5, A0..A5 (14..19) = PC0..PC5.  D0 and D1 carry the
 * USART and are refused.  Digital I/O, pin modes, PWM and the ADC.
 */
#ifndef IO_PINS_H
#define IO_PINS_H

#include <stdint.h>

#if defined(__SDCC_pic14)
#include "pic_pins.h"
#else
/** Pins numbered (D0..D13, A0..A5). */
#define PINS_COUNT 20u
/** ADC channels (ADC6 / ADC7 exist on the TQFP and QFN packages). */
#define PINS_ADC_CHANNELS 8u
/** The largest AnalogWrite duty (8-bit timers). */
#define PINS_PWM_MAX 255u

/** Where a pin lives: its PINx register (DDRx and PORTx follow it) and bit. */
typedef struct {
    volatile uint8_t *pinx; /**< PINB, PINC or PIND */
    uint8_t mask;           /**< the pin's bit */
} pin_loc_t;

/** Looks pin `pin` up: 1 and *loc filled if it is usable, 0 if it is not a
 *  pin or is one of the USART's (D0, D1). */
uint8_t pins_locate(uint8_t pin, pin_loc_t *loc);

/** Disconnects the timer output of a PWM pin (D3, D5, D6, D11), so its
 *  PORTx bit drives it again; no effect on other pins.  No error codes. */
void pins_pwm_off(uint8_t pin);
#endif

/** Sets up the ADC and the PWM timer (ATmega328P: AVcc reference, clk/128,
 *  Timer2). */
void pins_init(void);

/** SetPinMode: returns a TETHER_CODE_* error, or TETHER_CODE_NONE when done.
 *  ATmega328P modes: input, output, input with pull-up on any pin; analog on
 *  A0..A5; PWM on D3, D5, D6, D11; servo on any (servo.c; Busy when 4 are
 *  taken).  PIC16F877: pic_pins.h. */
uint8_t pins_set_mode(uint8_t pin, uint8_t mode);

/** DigitalWrite: drives the PORTx bit (the pull-up on an input, as on an
 *  Arduino); stops PWM on the pin first.  TETHER_CODE_* or _NONE. */
uint8_t pins_write(uint8_t pin, uint8_t high);

/** DigitalRead into *high.  TETHER_CODE_* or _NONE. */
uint8_t pins_read(uint8_t pin, uint8_t *high);

/** AnalogWrite: PWM duty 0..255 on D3, D5, D6, D11.  TETHER_CODE_* or _NONE. */
uint8_t pins_pwm(uint8_t pin, uint16_t duty);

/** One ADC conversion of `channel` (< PINS_ADC_CHANNELS; not checked),
 *  waiting for it: 13 ADC clocks of 8 us = 104 us. */
uint16_t pins_adc(uint8_t channel);

/** CapabilityReply entry of `pin`: its TETHER_PINCAP_* bits (0 for a pin
 *  that is not one or belongs to the USART).  No error codes. */
uint8_t pins_caps(uint8_t pin);

/** Levels of port `port` (pins 8 * port + i, bit i; 0 for pins past A5). */
uint8_t pins_port_levels(uint8_t port);

#endif /* IO_PINS_H */
