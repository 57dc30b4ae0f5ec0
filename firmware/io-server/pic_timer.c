/* pic_timer.c - clock.h and servo.h on the PIC16F877's TMR1 + CCP1 (see
 * pic_timer.h for the scheme). */
#include "pic_timer.h"

#include "clock.h"
#include "pins.h"
#include "servo.h"
#include "tether_msg.h"

/* CCP1CON 1011: compare, special event trigger (resets TMR1 at the match). */
#define CCP1_SPECIAL_EVENT 0x0Bu
#define SERVO_NO_PIN 0xFFu
#define US_PER_MS 1000u
/* Written first into CCPR1H while the two bytes change, so that no value in
 * between can match the few counts TMR1 has run since the reset. */
#define CCPR1H_SAFE 0xFFu

/* The slots, as arrays rather than an array of structs: sdcc's pic14 code
 * indexes those with a multiply. */
static uint8_t slot_pin[SERVO_SLOTS]; /* SERVO_NO_PIN when the slot is free */
static uint16_t slot_us[SERVO_SLOTS]; /* pulse */
static uint16_t slot_min[SERVO_SLOTS];
static uint16_t slot_max[SERVO_SLOTS];

uint32_t timer_us;
uint32_t timer_ms;
uint16_t timer_ms_frac;
uint16_t timer_cur_top = SERVO_FRAME_US;

/* The pin of the interval running now and of the one prepared (port index
 * and mask; mask 0 for the rest of the frame and free slots, so the clear
 * and the set always run).  Interrupt only, but for the first values. */
static uint8_t cur_port;
static uint8_t cur_mask;
static uint8_t next_port;
static uint8_t next_mask;
static uint16_t next_top = SERVO_FRAME_US;
/* The interval `next` times: a slot (0..3) or the rest of the frame. */
static uint8_t next_phase = SERVO_SLOTS;
/* Microseconds of the pulses prepared in this frame. */
static uint16_t frame_used;

void timer_isr_body(void)
{
    uint8_t p;
    uint16_t ended = timer_cur_top;
    PIR1 &= (uint8_t)~PIR1_CCP1IF_MASK;
    p = (uint8_t)~cur_mask;
    PINS_PORT_AND(cur_port, p);
    PINS_PORT_OR(next_port, next_mask);
    CCPR1H = CCPR1H_SAFE;
    CCPR1L = (uint8_t)next_top;
    CCPR1H = (uint8_t)(next_top >> 8);
    timer_cur_top = next_top;
    cur_port = next_port;
    cur_mask = next_mask;
    timer_us += ended;
    timer_ms_frac += ended;
    while (timer_ms_frac >= US_PER_MS) {
        timer_ms_frac -= US_PER_MS;
        timer_ms++;
    }
    /* Prepare the interval after this one: the next attached slot, or the
     * rest of the frame. */
    p = next_phase;
    for (;;) {
        if (p >= SERVO_SLOTS) {
            p = 0u;
        } else {
            p++;
        }
        if (p >= SERVO_SLOTS || slot_pin[p] != SERVO_NO_PIN) {
            break;
        }
    }
    if (p < SERVO_SLOTS) {
        next_port = PINS_PORT(slot_pin[p]);
        next_mask = PINS_MASK(slot_pin[p]);
        next_top = slot_us[p];
        frame_used += slot_us[p];
    } else {
        next_port = 0u;
        next_mask = 0u;
        next_top = (uint16_t)(SERVO_FRAME_US - frame_used);
        frame_used = 0u;
    }
    next_phase = p;
}

void clock_init(void)
{
    TMR1H = 0u;
    TMR1L = 0u;
    CCPR1L = (uint8_t)SERVO_FRAME_US;
    CCPR1H = (uint8_t)(SERVO_FRAME_US >> 8);
    CCP1CON = CCP1_SPECIAL_EVENT;
    PIR1 &= (uint8_t)~PIR1_CCP1IF_MASK;
    PIE1 |= PIE1_CCP1IE_MASK;
    T1CON = T1CON_TMR1ON_MASK;
}

/* TMR1 now, and whether a match is pending (CCP1IF set, the interrupt not
 * yet run): then TMR1 was read after the reset, and the interval that
 * ended is in *extra.  Interrupts off. */
static uint16_t timer_now(uint16_t *extra)
{
    uint8_t hi = TMR1H;
    uint8_t lo = TMR1L;
    if (hi != TMR1H) {
        hi = TMR1H;
        lo = TMR1L;
    }
    *extra = 0u;
    if (PIR1 & PIR1_CCP1IF_MASK) {
        /* The match came before this test, maybe after the read: read again,
         * after it for sure. */
        hi = TMR1H;
        lo = TMR1L;
        if (hi != TMR1H) {
            hi = TMR1H;
            lo = TMR1L;
        }
        *extra = timer_cur_top;
    }
    return (uint16_t)(((uint16_t)hi << 8) | lo);
}

uint32_t clock_micros(void)
{
    uint32_t t;
    uint16_t extra;
    uint16_t now;
    INTCON &= (uint8_t)~INTCON_GIE_MASK;
    t = timer_us;
    now = timer_now(&extra);
    INTCON |= INTCON_GIE_MASK;
    return t + extra + now;
}

uint32_t clock_millis(void)
{
    uint32_t m;
    uint16_t f;
    uint16_t extra;
    INTCON &= (uint8_t)~INTCON_GIE_MASK;
    m = timer_ms;
    f = timer_ms_frac;
    f += timer_now(&extra);
    INTCON |= INTCON_GIE_MASK;
    /* At most the 999 left over, a whole 20 ms frame and its TMR1 count. */
    f += extra;
    while (f >= US_PER_MS) {
        f -= US_PER_MS;
        m++;
    }
    return m;
}

void servo_init(void)
{
    uint8_t i;
    for (i = 0; i < SERVO_SLOTS; i++) {
        slot_pin[i] = SERVO_NO_PIN;
    }
}

static uint8_t find(uint8_t pin)
{
    uint8_t i;
    for (i = 0; i < SERVO_SLOTS; i++) {
        if (slot_pin[i] == pin) {
            return i;
        }
    }
    return SERVO_SLOTS;
}

uint8_t servo_attach(uint8_t pin, uint16_t min_us, uint16_t max_us)
{
    uint8_t s;
    if (!pins_digital(pin) || min_us >= max_us || min_us < SERVO_LIMIT_MIN_US
        || max_us > SERVO_LIMIT_MAX_US) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    s = find(pin);
    if (s == SERVO_SLOTS) {
        s = find(SERVO_NO_PIN);
    }
    if (s == SERVO_SLOTS) {
        return TETHER_CODE_BUSY;
    }
    pins_set_level(pin, 0u);
    pins_make_output(pin);
    INTCON &= (uint8_t)~INTCON_GIE_MASK;
    slot_min[s] = min_us;
    slot_max[s] = max_us;
    slot_us[s] = (uint16_t)(min_us + (max_us - min_us) / 2u);
    slot_pin[s] = pin;
    INTCON |= INTCON_GIE_MASK;
    return TETHER_CODE_NONE;
}

void servo_detach(uint8_t pin)
{
    uint8_t s = find(pin);
    if (pin != SERVO_NO_PIN && s != SERVO_SLOTS) {
        INTCON &= (uint8_t)~INTCON_GIE_MASK;
        slot_pin[s] = SERVO_NO_PIN;
        /* The interrupt may have prepared or be running this pin's pulse:
         * forget it (the interval still runs its length, with no pin). */
        if (next_phase == s) {
            next_mask = 0u;
        }
        if (cur_port == PINS_PORT(pin) && cur_mask == PINS_MASK(pin)) {
            cur_mask = 0u;
        }
        pins_set_level(pin, 0u);
        INTCON |= INTCON_GIE_MASK;
    }
}

uint8_t servo_write_us(uint8_t pin, uint16_t us)
{
    uint8_t s = find(pin);
    if (pin == SERVO_NO_PIN || s == SERVO_SLOTS || us < slot_min[s] || us > slot_max[s]) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    INTCON &= (uint8_t)~INTCON_GIE_MASK;
    slot_us[s] = us;
    INTCON |= INTCON_GIE_MASK;
    return TETHER_CODE_NONE;
}

uint8_t servo_write_deg(uint8_t pin, uint8_t deg)
{
    uint8_t s = find(pin);
    uint16_t us;
    uint16_t span;
    uint16_t rest;
    if (pin == SERVO_NO_PIN || s == SERVO_SLOTS || deg > SERVO_MAX_DEG) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    /* min + round((max - min) * deg / 180), in 16 bits (a 32-bit multiply
     * and divide are 500 words of libsdcc): with max - min = 180 q + r,
     * that is min + q deg + (r deg + 90) / 180, and r deg + 90 < 2^16. */
    span = (uint16_t)(slot_max[s] - slot_min[s]);
    us = slot_min[s];
    while (span >= SERVO_MAX_DEG) {
        span -= SERVO_MAX_DEG;
        us += deg;
    }
    rest = (uint16_t)((uint16_t)(uint8_t)span * deg + SERVO_MAX_DEG / 2u);
    while (rest >= SERVO_MAX_DEG) {
        rest -= SERVO_MAX_DEG;
        us++;
    }
    return servo_write_us(pin, us);
}

uint16_t servo_read_us(uint8_t pin)
{
    uint8_t s = find(pin);
    uint16_t t = 0;
    if (pin != SERVO_NO_PIN && s != SERVO_SLOTS) {
        INTCON &= (uint8_t)~INTCON_GIE_MASK;
        t = slot_us[s];
        INTCON |= INTCON_GIE_MASK;
    }
    return t;
}
