/* pic_pins.c - pins.h on the PIC16F877 (numbering: pic_pins.h). */
#include "pins.h"

#include "pic16f877.h"
#include "servo.h"
#include "tether_msg.h"

#define PINS_FIRST_PORTB 8u
#define PINS_FIRST_PORTC 16u
#define PINS_FIRST_PORTD 24u
#define PINS_FIRST_PORTE 32u
#define PORT_A 0u
#define PORT_B 1u
#define PORT_C 2u
#define PORT_D 3u
#define PORT_E 4u
/* ADCON1: ADFM set (right-justified: ADRESH holds the top 2 bits), and PCFG 0010
 * (AN0-AN4 analog, port E digital) or 0000 (AN0-AN7 analog). */

#define ADCON1_AN0_TO_AN4 0x02u
#define ADCON1_AN0_TO_AN7 0x00u
/* ADCON0: Fosc / 8 (TAD 2 us at 4 MHz, above the 1.6 us minimum), ADON. */
#define ADCON0_FOSC8_ON 0x41u
#define ADCON0_CHS_SHIFT 3u
/* Acquisition wait before GO: about 20 us (datasheet 11.1, Example 11-1). */
#define ADC_ACQ_LOOPS 5u
/* TMR2 for CCP2's PWM: PR2 255 and 1:4, a 1,024 us period (977 Hz, an Uno's
 * analogWrite rate); CCP2CON 1100 is PWM with the two low duty bits 0. */
#define PWM_PR2 0xFFu
#define T2CON_ON_PRESCALE4 0x05u
#define CCP2_PWM 0x0Cu
/* OPTION_REG bit 7: 0 turns PORTB's weak pull-ups on. */
#define OPTION_NOT_RBPU 0x80u

/* PORTB pins in InputPullup mode: the pull-ups are on while it is not 0. */
static uint8_t pullups;

uint8_t pins_digital(uint8_t pin)
{
    if (pin == PINS_RA4) {
        return 1u;
    }
    if (pin < PINS_FIRST_PORTB || pin >= PINS_COUNT) {
        return 0u;
    }
    return (uint8_t)(pin != PINS_UART_TX && pin != PINS_UART_RX);
}

static uint8_t analog_only(uint8_t pin)
{
    return (uint8_t)(pin < PINS_FIRST_PORTB && pin != PINS_RA4 && pin < 6u);
}

void pins_set_level(uint8_t pin, uint8_t high)
{
    uint8_t m = PINS_MASK(pin);
    uint8_t port = PINS_PORT(pin);
    if (high) {
        PINS_PORT_OR(port, m);
    } else {
        m = (uint8_t)~m;
        PINS_PORT_AND(port, m);
    }
}

/* TRIS bit of `pin`: 1 input, 0 output. */
static void set_tris(uint8_t pin, uint8_t input)
{
    uint8_t m = PINS_MASK(pin);
    uint8_t port = PINS_PORT(pin);
    if (input) {
        PINS_TRIS_OR(port, m);
    } else {
        m = (uint8_t)~m;
        PINS_TRIS_AND(port, m);
    }
}

static void set_pullup(uint8_t pin, uint8_t on)
{
    if (PINS_PORT(pin) != PORT_B) {
        return;
    }
    if (on) {
        pullups |= PINS_MASK(pin);
    } else {
        pullups &= (uint8_t)~PINS_MASK(pin);
    }
    if (pullups) {
        OPTION_REG &= (uint8_t)~OPTION_NOT_RBPU;
    } else {
        OPTION_REG |= OPTION_NOT_RBPU;
    }
}

static void pwm_off(void)
{
    CCP2CON = 0u;
}

void pins_make_output(uint8_t pin)
{
    if (pin == PINS_PWM_PIN) {
        pwm_off();
    }
    set_pullup(pin, 0u);
    set_tris(pin, 0u);
}

void pins_init(void)
{
    ADCON1 = ADCON1_ADFM_MASK | ADCON1_AN0_TO_AN4;
    ADCON0 = ADCON0_FOSC8_ON;
    TRISA = 0x3Fu;
    PR2 = PWM_PR2;
    T2CON = T2CON_ON_PRESCALE4;
    pwm_off();
    pullups = 0u;
    OPTION_REG |= OPTION_NOT_RBPU;
}

uint8_t pins_set_mode(uint8_t pin, uint8_t mode)
{
    if (mode >= TETHER_PIN_MODE_COUNT || pin >= PINS_COUNT) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    if (analog_only(pin)) {
        return mode == TETHER_PIN_ANALOG ? TETHER_CODE_NONE : TETHER_CODE_OUT_OF_RANGE;
    }
    if (!pins_digital(pin)) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    if (mode == TETHER_PIN_SERVO) {
        return servo_attach(pin, SERVO_DEFAULT_MIN_US, SERVO_DEFAULT_MAX_US);
    }
    if (mode == TETHER_PIN_ANALOG && pin < PINS_FIRST_PORTE) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    if (mode == TETHER_PIN_PWM && pin != PINS_PWM_PIN) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    if (mode == TETHER_PIN_INPUT_PULLUP && PINS_PORT(pin) != PORT_B) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    servo_detach(pin);
    if (pin == PINS_PWM_PIN) {
        pwm_off();
    }
    if (pin >= PINS_FIRST_PORTE) {
        /* Port E goes analog or digital as a whole (PCFG). */
        ADCON1 = (uint8_t)(ADCON1_ADFM_MASK
                           | (mode == TETHER_PIN_ANALOG ? ADCON1_AN0_TO_AN7 : ADCON1_AN0_TO_AN4));
    }
    set_pullup(pin, (uint8_t)(mode == TETHER_PIN_INPUT_PULLUP));
    set_tris(pin, (uint8_t)(mode != TETHER_PIN_OUTPUT && mode != TETHER_PIN_PWM));
    return TETHER_CODE_NONE;
}

uint8_t pins_write(uint8_t pin, uint8_t high)
{
    if (!pins_digital(pin)) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    if (pin == PINS_PWM_PIN) {
        pwm_off();
    }
    pins_set_level(pin, high);
    return TETHER_CODE_NONE;
}

uint8_t pins_read(uint8_t pin, uint8_t *high)
{
    if (!pins_digital(pin)) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    *high = (uint8_t)((pins_port_levels(PINS_PORT(pin)) & PINS_MASK(pin)) != 0u);
    return TETHER_CODE_NONE;
}

uint8_t pins_pwm(uint8_t pin, uint16_t duty)
{
    if (pin != PINS_PWM_PIN || duty > PINS_PWM_MAX) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    servo_detach(pin);
    TRISC &= (uint8_t)~PINS_MASK(PINS_PWM_PIN);
    /* 0 and full scale are steady levels, as Arduino's analogWrite. */
    if (duty == 0u || duty == PINS_PWM_MAX) {
        pwm_off();
        pins_set_level(pin, (uint8_t)(duty != 0u));
        return TETHER_CODE_NONE;
    }
    CCPR2L = (uint8_t)duty;
    CCP2CON = CCP2_PWM;
    return TETHER_CODE_NONE;
}

uint16_t pins_adc(uint8_t channel)
{
    uint8_t i;
    ADCON0 = (uint8_t)(ADCON0_FOSC8_ON | (uint8_t)((channel & 7u) << ADCON0_CHS_SHIFT));
    for (i = 0; i < ADC_ACQ_LOOPS; i++) {
    }
    ADCON0 |= ADCON0_GO_DONE_MASK;
    while (ADCON0 & ADCON0_GO_DONE_MASK) {
    }
    return (uint16_t)(((uint16_t)ADRESH << 8) | ADRESL);
}

uint8_t pins_caps(uint8_t pin)
{
    uint8_t caps;
    if (pin >= PINS_COUNT) {
        return 0u;
    }
    if (analog_only(pin)) {
        return TETHER_PINCAP_ANALOG;
    }
    if (!pins_digital(pin)) {
        return 0u;
    }
    caps = TETHER_PINCAP_INPUT | TETHER_PINCAP_OUTPUT;
    if (pin == PINS_RA4) {
        return caps;
    }
    caps |= TETHER_PINCAP_SERVO;
    if (PINS_PORT(pin) == PORT_B) {
        caps |= TETHER_PINCAP_INPUT_PULLUP;
    }
    if (pin == PINS_PWM_PIN) {
        caps |= TETHER_PINCAP_PWM;
    }
    if (pin >= PINS_FIRST_PORTE) {
        caps |= TETHER_PINCAP_ANALOG;
    }
    return caps;
}

uint8_t pins_port_levels(uint8_t port)
{
    switch (port) {
    case PORT_A: return PORTA;
    case PORT_B: return PORTB;
    case PORT_C: return PORTC;
    case PORT_D: return PORTD;
    case PORT_E: return (uint8_t)(PORTE & 0x07u);
    default: return 0u;
    }
}
