/* pic_timer.c - clock.h and servo.h on the PIC16F877's TMR1 + CCP1 (see
 * pic_timer.h for the scheme). */
#include "pic_timer.h"

#include "pic_counters.h"
#include "pic_encoder.h"
#include "pic_uart.h"

#include "clock.h"
#include "pins.h"
#include "servo.h"
#include "tether_msg.h"

/* CCP1CON 1011: compare, special event trigger (resets TMR1 at the match). */
#define CCP1_SPECIAL_EVENT 0x0Bu
#define SERVO_NO_PIN 0xFFu
#define US_PER_MS 1000u
/* Milliseconds of one frame (SERVO_FRAME_US). */
#define FRAME_MS 20u
/* Written first into CCPR1H while the two bytes change, so that no value in
 * between can match the few counts TMR1 has run since the reset. */
#define CCPR1H_SAFE 0xFFu
/* The interval after the slots: the rest of the frame. */
#define PHASE_REST 2u

#if SERVO_SLOTS != 2
#error "pic_timer.c is written for two servo slots (its interrupt names each)"
#endif

/* The two slots, each by name: sdcc's pic14 code indexes arrays of 16-bit
 * values with a library multiply, and a constant index costs nothing. */
static uint8_t slot_pin[SERVO_SLOTS]; /* SERVO_NO_PIN when the slot is free */
static uint8_t slot_port[SERVO_SLOTS]; /* PORTx's address */
static uint8_t slot_mask[SERVO_SLOTS];
static uint16_t slot0_us;
static uint16_t slot1_us;
static uint16_t slot0_min;
static uint16_t slot0_max;
static uint16_t slot1_min;
static uint16_t slot1_max;
/* The limits of the slot limits() looked up. */
static uint16_t lim_min;
static uint16_t lim_max;

uint32_t timer_us;
uint32_t timer_ms;
uint16_t timer_frame_us;
uint16_t timer_cur_top = SERVO_FRAME_US;

/* The pins the interrupt drives, in one object (one bank, one BANKSEL):
 * the port (its address, for FSR) and the mask that clears the pin of the
 * interval running now, and the port and mask that set the pin of the one
 * prepared (mask 0 for the rest of the frame, so the clear and the set
 * always run).  Interrupt only, but for the first values. */
#define ISR_CUR_FSR 0u
#define ISR_CUR_CLEAR 1u
#define ISR_NEXT_FSR 2u
#define ISR_NEXT_MASK 3u
uint8_t timer_pins[4] = {PORTA_ADDR, 0xFFu, PORTA_ADDR, 0u};
/* Cycles from the clear to the set in the interrupt (MOVF, MOVWF, MOVF,
 * IORWF after the ANDWF): a pulse's pin rises this much after its
 * interval starts and falls right as it ends, so the interval is the pulse
 * plus this. */
#define ISR_SKEW_CYCLES 4u
static uint16_t next_top = SERVO_FRAME_US;
/* The interval `next` times: slot 0, slot 1 or PHASE_REST. */
static uint8_t next_phase = PHASE_REST;
/* The interval running now is the rest of the frame (the first is). */
static uint8_t cur_rest = 1u;
/* Microseconds of the pulses prepared in this frame. */
static uint16_t frame_used;

/* The CCP1 match: clock bookkeeping, pins, the next interval (inline in the
 * interrupt routine below, so that it costs no stack level). */
#define TIMER_ISR_BODY()                                                      \
{                                                                             \
    uint8_t p;                                                                \
    /* The pins first, back to back in fixed instructions (IRP 0: the  */ \
    /* ports are below 0x100). */                                          \
    __asm__("\tBANKSEL\t_timer_pins\n\tBCF\tSTATUS, 7\n"                     \
            "\tMOVF\t(_timer_pins + 0), W\n\tMOVWF\tFSR\n"                    \
            "\tMOVF\t(_timer_pins + 1), W\n\tANDWF\tINDF, F\n"                \
            "\tMOVF\t(_timer_pins + 2), W\n\tMOVWF\tFSR\n"                    \
            "\tMOVF\t(_timer_pins + 3), W\n\tIORWF\tINDF, F\n");              \
    PIR1 &= (uint8_t)~PIR1_CCP1IF_MASK;                                       \
    CCPR1H = CCPR1H_SAFE;                                                     \
    CCPR1L = (uint8_t)next_top;                                               \
    CCPR1H = (uint8_t)(next_top >> 8);                                        \
    /* The interval that ended: a frame's whole 20 ms are counted at its      \
     * end, the pulses before as they end. */                                 \
    if (cur_rest) {                                                           \
        timer_us += SERVO_FRAME_US;                                           \
        timer_ms += FRAME_MS;                                                 \
        timer_frame_us = 0u;                                                  \
    } else {                                                                  \
        timer_frame_us += timer_cur_top;                                      \
    }                                                                         \
    timer_cur_top = next_top;                                                 \
    timer_pins[ISR_CUR_FSR] = timer_pins[ISR_NEXT_FSR];                       \
    timer_pins[ISR_CUR_CLEAR] = (uint8_t)~timer_pins[ISR_NEXT_MASK];          \
    p = next_phase;                                                           \
    cur_rest = (uint8_t)(p == PHASE_REST);                                    \
    /* Prepare the interval after this one: the next attached slot, or the    \
     * rest of the frame. */                                                  \
    if (p == PHASE_REST) {                                                    \
        p = 0u;                                                               \
        if (slot_pin[0] == SERVO_NO_PIN) {                                    \
            p = 1u;                                                           \
        }                                                                     \
    } else {                                                                  \
        p++;                                                                  \
    }                                                                         \
    if (p == 1u && slot_pin[1] == SERVO_NO_PIN) {                             \
        p = PHASE_REST;                                                       \
    }                                                                         \
    next_phase = p;                                                           \
    if (p == 0u) {                                                            \
        timer_pins[ISR_NEXT_FSR] = slot_port[0];                              \
        timer_pins[ISR_NEXT_MASK] = slot_mask[0];                             \
        next_top = slot0_us + ISR_SKEW_CYCLES;                                \
        frame_used = next_top;                                                \
    } else if (p == 1u) {                                                     \
        timer_pins[ISR_NEXT_FSR] = slot_port[1];                              \
        timer_pins[ISR_NEXT_MASK] = slot_mask[1];                             \
        next_top = slot1_us + ISR_SKEW_CYCLES;                                \
        frame_used += next_top;                                               \
    } else {                                                                  \
        timer_pins[ISR_NEXT_MASK] = 0u;                                       \
        next_top = (uint16_t)(SERVO_FRAME_US - frame_used);                   \
        frame_used = 0u;                                                      \
    }                                                                         \
}

void clock_init(void)
{
    /* sdcc's pic14 start-up clears no RAM. */
    timer_us = 0u;
    timer_ms = 0u;
    timer_frame_us = 0u;
    frame_used = 0u;
    TMR1H = 0u;
    TMR1L = 0u;
    CCPR1L = (uint8_t)SERVO_FRAME_US;
    CCPR1H = (uint8_t)(SERVO_FRAME_US >> 8);
    CCP1CON = CCP1_SPECIAL_EVENT;
    PIR1 &= (uint8_t)~PIR1_CCP1IF_MASK;
    PIE1 |= PIE1_CCP1IE_MASK;
    T1CON = T1CON_TMR1ON_MASK;
}

/* What clock_micros read last, for clock_millis: the milliseconds of the
 * frames that ended, and the microseconds since the frame began. */
static uint32_t snap_ms;
static uint16_t snap_frame;

uint32_t clock_micros(void)
{
    uint32_t t;
    uint16_t f;
    uint8_t hi;
    uint8_t lo;
    INTCON &= (uint8_t)~INTCON_GIE_MASK;
    t = timer_us;
    snap_ms = timer_ms;
    f = timer_frame_us;
    hi = TMR1H;
    lo = TMR1L;
    if (hi != TMR1H) {
        hi = TMR1H;
        lo = TMR1L;
    }
    if (PIR1 & PIR1_CCP1IF_MASK) {
        /* A match the interrupt has not served yet: it came before this
         * test, maybe after the read, so read again (after it for sure), and
         * count the interval that ended. */
        hi = TMR1H;
        lo = TMR1L;
        if (hi != TMR1H) {
            hi = TMR1H;
            lo = TMR1L;
        }
        if (cur_rest) {
            /* A frame ended: the new one counts from 0. */
            t += SERVO_FRAME_US;
            snap_ms += FRAME_MS;
            f = 0u;
        } else {
            f += timer_cur_top;
        }
    }
    INTCON |= INTCON_GIE_MASK;
    f += (uint16_t)(((uint16_t)hi << 8) | lo);
    snap_frame = f;
    return t + f;
}

uint32_t clock_millis(void)
{
    uint32_t m;
    uint16_t f;
    (void)clock_micros();
    m = snap_ms;
    f = snap_frame;
    /* f is below a frame (20,000 us) plus a few counts. */
    while (f >= US_PER_MS) {
        f -= US_PER_MS;
        m++;
    }
    return m;
}

void servo_init(void)
{
    slot_pin[0] = SERVO_NO_PIN;
    slot_pin[1] = SERVO_NO_PIN;
    slot0_us = 0u;
    slot1_us = 0u;
}

static uint8_t find(uint8_t pin)
{
    if (slot_pin[0] == pin) {
        return 0u;
    }
    if (slot_pin[1] == pin) {
        return 1u;
    }
    return SERVO_SLOTS;
}

/* The limits of slot s into lim_min / lim_max. */
static void limits(uint8_t s)
{
    if (s == 0u) {
        lim_min = slot0_min;
        lim_max = slot0_max;
    } else {
        lim_min = slot1_min;
        lim_max = slot1_max;
    }
}

static void slot_set(uint8_t s, uint16_t us)
{
    INTCON &= (uint8_t)~INTCON_GIE_MASK;
    if (s == 0u) {
        slot0_us = us;
    } else {
        slot1_us = us;
    }
    INTCON |= INTCON_GIE_MASK;
}

uint8_t servo_attach(uint8_t pin, uint16_t min_us, uint16_t max_us)
{
    uint8_t s;
    /* RA4 is open drain when driven: it cannot give a pulse. */
    if (!pins_digital(pin) || pin == PINS_RA4 || min_us >= max_us || min_us < SERVO_LIMIT_MIN_US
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
    slot_port[s] = (uint8_t)(PORTA_ADDR + PINS_PORT(pin));
    slot_mask[s] = PINS_MASK(pin);
    if (s == 0u) {
        slot0_min = min_us;
        slot0_max = max_us;
    } else {
        slot1_min = min_us;
        slot1_max = max_us;
    }
    slot_set(s, (uint16_t)(min_us + (max_us - min_us) / 2u));
    slot_pin[s] = pin;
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
            timer_pins[ISR_NEXT_MASK] = 0u;
        }
        if (timer_pins[ISR_CUR_FSR] == slot_port[s]
            && timer_pins[ISR_CUR_CLEAR] == (uint8_t)~slot_mask[s]) {
            timer_pins[ISR_CUR_CLEAR] = 0xFFu;
        }
        pins_set_level(pin, 0u);
        INTCON |= INTCON_GIE_MASK;
    }
}

uint8_t servo_write_us(uint8_t pin, uint16_t us)
{
    uint8_t s = find(pin);
    if (pin == SERVO_NO_PIN || s == SERVO_SLOTS) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    limits(s);
    if (us < lim_min || us > lim_max) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    slot_set(s, us);
    return TETHER_CODE_NONE;
}

uint8_t servo_write_deg(uint8_t pin, uint8_t deg)
{
    uint8_t s = find(pin);
    uint16_t us;
    uint16_t span;
    uint16_t rest;
    uint8_t k;
    if (pin == SERVO_NO_PIN || s == SERVO_SLOTS || deg > SERVO_MAX_DEG) {
        return TETHER_CODE_OUT_OF_RANGE;
    }
    limits(s);
    /* min + round((max - min) * deg / 180), in 16 bits with no multiply or
     * divide (libsdcc's cost 500 words): with max - min = 180 q + r, that is
     * min + q deg + (r deg + 90) / 180, and r deg + 90 < 2^16. */
    span = (uint16_t)(lim_max - lim_min);
    us = lim_min;
    while (span >= SERVO_MAX_DEG) {
        span -= SERVO_MAX_DEG;
        us += deg;
    }
    rest = SERVO_MAX_DEG / 2u;
    for (k = 0; k < deg; k++) {
        rest += span;
    }
    while (rest >= SERVO_MAX_DEG) {
        rest -= SERVO_MAX_DEG;
        us++;
    }
    return servo_write_us(pin, us);
}

/* The one interrupt routine: the USART's bytes, the encoders, the timer.
 * No calls, so it takes one of the 8 stack levels and no more. */
void isr(void) __interrupt 0
{
    /* The timer first: its pins move a fixed time after the match. */
    if (PIR1 & PIR1_CCP1IF_MASK) {
        TIMER_ISR_BODY()
    }
    PIC_UART_ISR()
    PIC_ENCODER_ISR()
}
