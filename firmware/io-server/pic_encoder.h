/*
 * pic_encoder.h - the state pic_encoder.c shares with its part of the
 * interrupt (PIC_ENCODER_ISR, expanded in pic_main.c's interrupt routine).
 */
#ifndef IO_PIC_ENCODER_H
#define IO_PIC_ENCODER_H

#include <stdint.h>

#include "encoder.h"

/** Counts since reset. */
extern volatile int32_t enc_counts[ENCODER_MAX];
/** +1 or -1: the sign the wheel's last action gave its edges. */
extern volatile int8_t enc_steps[ENCODER_MAX];
/** PORTB masks of encoders 0 and 1 (0 when not in use). */
extern volatile uint8_t enc_mask0;
extern volatile uint8_t enc_mask1;
/** PORTB as the interrupt saw it last. */
extern volatile uint8_t enc_last;

/** The PORTB change interrupt's part: reads PORTB (ending the mismatch),
 *  clears RBIF, counts each encoder pin that changed.  No calls. */
#define PIC_ENCODER_ISR()                                                     \
    if (INTCON & INTCON_RBIF_MASK) {                                          \
        uint8_t now_ = PORTB;                                                 \
        uint8_t changed_ = (uint8_t)(now_ ^ enc_last);                        \
        INTCON &= (uint8_t)~INTCON_RBIF_MASK;                                 \
        enc_last = now_;                                                      \
        if (changed_ & enc_mask0) {                                           \
            enc_counts[0] += enc_steps[0];                                    \
        }                                                                     \
        if (changed_ & enc_mask1) {                                           \
            enc_counts[1] += enc_steps[1];                                    \
        }                                                                     \
    }

#endif /* IO_PIC_ENCODER_H */
