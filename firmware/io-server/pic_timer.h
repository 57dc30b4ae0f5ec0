/*
 * pic_timer.h - TMR1 and CCP1 on the PIC16F877: the one timer behind both
 * clock.h (device time) and servo.h (servo pulses), the state the interrupt
 * shares with them, and the one interrupt routine of the program (which
 * also takes the USART's bytes and the encoders' edges).
 *
 * TMR1 counts instruction cycles (1 us at 4 MHz, prescaler 1:1) and CCP1 in
 * compare mode with the special event trigger (CCP1CON 1011) resets it at
 * every match, so each match ends an interval of exactly CCPR1 counts (as
 * the emulator models the trigger, firmware/compact-q does the same; on
 * silicon the reset may come one count later) and raises CCP1IF.  The
 * intervals make a 20 ms servo frame: each attached servo's pulse in turn,
 * its pin high for the whole interval, then the rest of the frame with no
 * pin high.  The interrupt works one interval ahead, as servo.c's does on
 * the ATmega328P: at each match it clears the pin of the interval that
 * ended and sets the one of the interval it prepared before, first thing,
 * in fixed instructions (the set 4 cycles after the clear; each pulse's
 * interval is 4 cycles longer than the pulse to make up for it), so a pulse
 * has its width to the cycle whatever the latency; then it loads CCPR1 and
 * prepares the interval after.
 *
 * Why CCP compare and software pins rather than CCP's PWM: the PWM runs on
 * TMR2, whose longest period at 4 MHz is 4.1 ms (prescaler 16, PR2 255),
 * where a servo wants 20 ms; and only two pins (RC1, RC2) have a CCP output.
 * This way any digital pin takes a servo, with the width to the microsecond.
 *
 * Device time is the sum of the intervals that ended plus TMR1, so the
 * clock needs no timer of its own and never drifts from the frames;
 * microseconds wrap after 2^32 us (71.6 minutes), milliseconds after 49
 * days.
 */
#ifndef IO_PIC_TIMER_H
#define IO_PIC_TIMER_H

#include <stdint.h>

#include "pic16f877.h"

/** Microseconds of the frames that ended (20,000 each). */
extern uint32_t timer_us;
/** Milliseconds of the frames that ended (20 each). */
extern uint32_t timer_ms;
/** Microseconds of the pulses that ended in the frame running now. */
extern uint16_t timer_frame_us;
/** Length of the interval running now (CCPR1). */
extern uint16_t timer_cur_top;

/** The interrupt routine (the USART, the encoders and this timer). */
void isr(void) __interrupt 0;

#endif /* IO_PIC_TIMER_H */
