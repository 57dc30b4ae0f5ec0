/* pins.c - see pins.h. */
#include "pins.h"

#include <avr/io.h>

#include "servo.h"
#include "tether_msg.h"

/* DDRx and PORTx follow PINx in the I/O space (datasheet 14.4). */
#define PINS_DDR_OFFSET  1u
#define PINS_PORT_OFFSET 2u
/* Arduino numbers of the port boundaries. */
#define PINS_FIRST_PORTB 8u
#define PINS_FIRST_PORTC 14u
/* D0 / D1: RXD / TXD. */
#define PINS_FIRST_FREE 2u

/* PWM pins and their timer outputs. */
#define PWM_PIN_OC2B 3u  /* PD3 */
#define PWM_PIN_OC0B 5u  /* PD5 */
#define PWM_PIN_OC0A 6u  /* PD6 */
#define PWM_PIN_OC2A 11u /* PB3 */

uint8_t pins_locate(uint8_t pin, pin_loc_t *loc)
{
    if (pin < PINS_FIRST_FREE || pin >= PINS_COUNT) {
        return 0u;
    }
    if (pin < PINS_FIRST_PORTB) {
        loc->pinx = &PIND;
        loc->mask = (uint8_t)(1u << pin);
    } else if (pin < PINS_FIRST_PORTC) {
        loc->pinx = &PINB;
        loc->mask = (uint8_t)(1u << (pin - PINS_FIRST_PORTB));
    } else {
        loc->pinx = &PINC;
        loc->mask = (uint8_t)(1u << (pin - PINS_FIRST_PORTC));
    }
    return 1u;
}

void pins_init(void)
{
    ADMUX = (uint8_t)(1u << REFS0); /* AVcc reference, right-adjusted */
    ADCSRA = (uint8_t)((1u << ADEN) | (1u << ADPS2) | (1u << ADPS1) | (1u << ADPS0));
    TCCR2A = (uint8_t)((1u << WGM21) | (1u << WGM20)); /* fast PWM */
    TCCR2B = (uint8_t)(1u << CS22);                    /* clk/64, 976.5 Hz */
}

void pins_pwm_off(uint8_t pin)
{
    switch (pin) {
    case PWM_PIN_OC2B: TCCR2A &= (uint8_t)~(1u << COM2B1); break;
    case PWM_PIN_OC0B: TCCR0A &= (uint8_t)~(1u << COM0B1); break;
    case PWM_PIN_OC0A: TCCR0A &= (uint8_t)~(1u << COM0A1); break;
    case PWM_PIN_OC2A: TCCR2A &= (uint8_t)~(1u << COM2A1); break;
    default: break;
    }
}

static uint8_t is_pwm_pin(uint8_t pin)
{
    return pin == PWM_PIN_OC2B || pin == PWM_PIN_OC0B || pin == PWM_PIN_OC0A
        || pin == PWM_PIN_OC2A;
}

uint8_t pins_set_mode(uint8_t pin, uint8_t mode)
{
    pin_loc_t loc;
    volatile uint8_t *ddr;
    volatile uint8_t *port;
    if (!pins_locate(pin, &loc)) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    ddr = loc.pinx + PINS_DDR_OFFSET;
    port = loc.pinx + PINS_PORT_OFFSET;
    if (mode == TETHER_PIN_SERVO) {
        return servo_attach(pin, SERVO_DEFAULT_MIN_US, SERVO_DEFAULT_MAX_US);
    }
    if (mode == TETHER_PIN_ANALOG && pin < PINS_FIRST_PORTC) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    if (mode == TETHER_PIN_PWM && !is_pwm_pin(pin)) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    if (mode >= TETHER_PIN_MODE_COUNT) {
        return TETHER_CODE_OUT_OF_RANGE; /* the decoder already refuses it */
    }
    servo_detach(pin);
    pins_pwm_off(pin);
    switch (mode) {
    case TETHER_PIN_OUTPUT:
    case TETHER_PIN_PWM:
        *ddr |= loc.mask;
        break;
    case TETHER_PIN_INPUT_PULLUP:
        *ddr &= (uint8_t)~loc.mask;
        *port |= loc.mask;
        break;
    default: /* input, analog: no pull-up */
        *ddr &= (uint8_t)~loc.mask;
        *port &= (uint8_t)~loc.mask;
        break;
    }
    return TETHER_CODE_NONE;
}

uint8_t pins_write(uint8_t pin, uint8_t high)
{
    pin_loc_t loc;
    volatile uint8_t *port;
    if (!pins_locate(pin, &loc)) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    port = loc.pinx + PINS_PORT_OFFSET;
    pins_pwm_off(pin);
    if (high) {
        *port |= loc.mask;
    } else {
        *port &= (uint8_t)~loc.mask;
    }
    return TETHER_CODE_NONE;
}

uint8_t pins_read(uint8_t pin, uint8_t *high)
{
    pin_loc_t loc;
    if (!pins_locate(pin, &loc)) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    *high = (uint8_t)((*loc.pinx & loc.mask) != 0u);
    return TETHER_CODE_NONE;
}

uint8_t pins_pwm(uint8_t pin, uint16_t duty)
{
    pin_loc_t loc;
    if (!is_pwm_pin(pin) || duty > PINS_PWM_MAX || !pins_locate(pin, &loc)) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    servo_detach(pin);
    *(loc.pinx + PINS_DDR_OFFSET) |= loc.mask;
    /* 0 and full scale are steady levels, as Arduino's analogWrite: fast PWM
     * would still give a one-tick spike at 0. */
    if (duty == 0u || duty == PINS_PWM_MAX) {
        return pins_write(pin, (uint8_t)(duty != 0u));
    }
    switch (pin) {
    case PWM_PIN_OC2B: OCR2B = (uint8_t)duty; TCCR2A |= (uint8_t)(1u << COM2B1); break;
    case PWM_PIN_OC0B: OCR0B = (uint8_t)duty; TCCR0A |= (uint8_t)(1u << COM0B1); break;
    case PWM_PIN_OC0A: OCR0A = (uint8_t)duty; TCCR0A |= (uint8_t)(1u << COM0A1); break;
    default:           OCR2A = (uint8_t)duty; TCCR2A |= (uint8_t)(1u << COM2A1); break;
    }
    return TETHER_CODE_NONE;
}

uint16_t pins_adc(uint8_t channel)
{
    ADMUX = (uint8_t)((1u << REFS0) | (channel & 0x07u));
    ADCSRA |= (uint8_t)(1u << ADSC);
    while (ADCSRA & (1u << ADSC)) {
    }
    return ADC; /* ADCL first, then ADCH: avr-gcc reads the pair in order */
}

uint8_t pins_caps(uint8_t pin)
{
    pin_loc_t loc;
    uint8_t caps = 0;
    if (pins_locate(pin, &loc)) {
        caps = TETHER_PINCAP_INPUT | TETHER_PINCAP_OUTPUT | TETHER_PINCAP_INPUT_PULLUP
            | TETHER_PINCAP_SERVO;
        if (pin >= PINS_FIRST_PORTC) {
            caps |= TETHER_PINCAP_ANALOG;
        }
        /* The PWM pins spelt out, not is_pwm_pin: a third call would stop
         * avr-gcc inlining it, and change crawler-q's and Firmata's images. */
        if (pin == PWM_PIN_OC2B || pin == PWM_PIN_OC0B || pin == PWM_PIN_OC0A
            || pin == PWM_PIN_OC2A) {
            caps |= TETHER_PINCAP_PWM;
        }
    }
    return caps;
}

uint8_t pins_port_levels(uint8_t port)
{
    uint8_t levels = 0;
    uint8_t i;
    for (i = 0; i < 8u; i++) {
        uint8_t pin = (uint8_t)(port * 8u + i);
        pin_loc_t loc;
        /* D0 / D1 are read too: they are the USART's, but readable. */
        if (pin < PINS_FIRST_FREE) {
            if (PIND & (1u << pin)) {
                levels |= (uint8_t)(1u << i);
            }
        } else if (pins_locate(pin, &loc) && (*loc.pinx & loc.mask)) {
            levels |= (uint8_t)(1u << i);
        }
    }
    return levels;
}
