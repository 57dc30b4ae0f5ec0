/*
 * pic_pins.h - pin numbers of io-server on the PIC16F877 (included by
 * pins.h): pin = 8 * port + bit, ports A..E = 0..4, so a DigitalPortValue
 * of port p is PORTx itself.
 *
 *   0..5    RA0..RA5   RA0-RA3, RA5 = AN0-AN4: analog only (ADCON1 keeps
 *                      them analog); RA4 digital (open drain when driven)
 *   6, 7    -          (RA6, RA7 do not exist)
 *   8..15   RB0..RB7   digital; pull-ups are all or none (OPTION_REG.RBPU)
 *   16..23  RC0..RC7   digital; RC1 also PWM (CCP2); RC6 / RC7 the USART's
 *   24..31  RD0..RD7   digital
 *   32..34  RE0..RE2   digital, or analog AN5-AN7 (SetPinMode Analog on one
 *                      makes all three analog: PCFG 0000; a digital mode on
 *                      one makes all three digital again: PCFG 0010)
 *
 * Servos on any digital pin (pic_timer.c).  AnalogRead converts any of
 * AN0..AN7 whatever their mode (the converter samples the pin).
 */
#ifndef IO_PIC_PINS_H
#define IO_PIC_PINS_H

/** Pins numbered (RA0 .. RE2). */
#define PINS_COUNT 35u
/** ADC channels AN0..AN7. */
#define PINS_ADC_CHANNELS 8u
/** The largest AnalogWrite duty (8 bits of CCP2's 10). */
#define PINS_PWM_MAX 255u

/** Port index of a pin (0 = A .. 4 = E). */
#define PINS_PORT(pin) ((uint8_t)((pin) >> 3))
/** Bit of a pin in its port. */
#define PINS_BIT(pin) ((uint8_t)((pin) & 7u))
/** Mask of a pin in its port. */
#define PINS_MASK(pin) ((uint8_t)(1u << PINS_BIT(pin)))
/** PORTx |= m / PORTx &= m on port `port` (0 = A .. 4 = E) through FSR /
 *  INDF: PORTA..PORTE are 0x05..0x09, TRISA..TRISE 0x85..0x89, all below
 *  0x100 (IRP 0).  One IORWF / ANDWF on INDF: no interrupt comes between
 *  the read and the write back.  (sdcc saves FSR in the interrupt.) */
#define PINS_INDIRECT(base, port) \
    do { STATUS &= (uint8_t)~STATUS_IRP_MASK; FSR = (uint8_t)((base) + (port)); } while (0)
#define PINS_PORT_OR(port, m) do { PINS_INDIRECT(PORTA_ADDR, port); INDF |= (m); } while (0)
#define PINS_PORT_AND(port, m) do { PINS_INDIRECT(PORTA_ADDR, port); INDF &= (m); } while (0)
#define PINS_TRIS_OR(port, m) do { PINS_INDIRECT(TRISA_ADDR, port); INDF |= (m); } while (0)
#define PINS_TRIS_AND(port, m) do { PINS_INDIRECT(TRISA_ADDR, port); INDF &= (m); } while (0)
/** The PWM pin: RC1, CCP2's output. */
#define PINS_PWM_PIN 17u
/** RA4: digital, but open drain when driven (no servo). */
#define PINS_RA4 4u
/** RC6 (TX) and RC7 (RX). */
#define PINS_UART_TX 22u
#define PINS_UART_RX 23u

/** 1 if `pin` can be a digital pin (it exists and is not the USART's or an
 *  analog-only one of port A), else 0.  No error codes. */
uint8_t pins_digital(uint8_t pin);

/** Sets pin `pin`'s PORTx bit to `high` in one instruction (BSF / BCF on a
 *  known port, so no interrupt can come between the read and the write
 *  back); the caller checked the pin.  No error codes. */
void pins_set_level(uint8_t pin, uint8_t high);

/** Makes digital pin `pin` an output (PWM and pull-up off) without
 *  touching a servo on it: servo_attach's.  No error codes. */
void pins_make_output(uint8_t pin);

#endif /* IO_PIC_PINS_H */
