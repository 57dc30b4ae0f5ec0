/*
 * pic_encoder.h - the state pic_encoder.c shares with its part of the
 * interrupt (PIC_ENCODER_ISR, expanded in pic_main.c's interrupt routine).
 */
#ifndef IO_PIC_ENCODER_H
#define IO_PIC_ENCODER_H

#include <stdint.h>

#include "encoder.h"
#include "pic_asm.h"

/** A count, also as its bytes (the interrupt counts them in assembler,
 *  pic_asm.h). */
typedef union {
    int32_t v;     /**< the count */
    uint8_t b[4];  /**< its bytes, low first */
} enc_count_t;

/** Counts of encoders 0 and 1 since reset (by name: sdcc indexes arrays
 *  of 32-bit values with a library multiply).  Written by the interrupt
 *  only; read with interrupts off. */
extern enc_count_t enc_count0;
extern enc_count_t enc_count1;
/** Non-zero while the wheel's last action runs it backwards. */
extern volatile uint8_t enc_back0;
extern volatile uint8_t enc_back1;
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
            if (enc_back0) {                                                  \
                PIC_ASM_DEC32("enc_count0");                                       \
            } else {                                                          \
                PIC_ASM_INC32("enc_count0");                                       \
            }                                                                 \
        }                                                                     \
        if (changed_ & enc_mask1) {                                           \
            if (enc_back1) {                                                  \
                PIC_ASM_DEC32("enc_count1");                                       \
            } else {                                                          \
                PIC_ASM_INC32("enc_count1");                                       \
            }                                                                 \
        }                                                                     \
    }

#endif /* IO_PIC_ENCODER_H */
