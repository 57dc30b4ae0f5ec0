/* pic_encoder.c - encoder.h on the PIC16F877: single-channel wheel
 * encoders on two of RB4..RB7 (the pin map's ROBOT_ENCODER_LEFT_MASK and
 * _RIGHT_MASK, inputs
 * with PORTB's weak pull-ups), counted by the PORTB change interrupt
 * (RBIE; PIC_ENCODER_ISR).  Every edge counts, up or down by the sign the
 * robot's last action gave the wheel.
 *
 * The interrupt compares PORTB with the levels it saw last, so a read of
 * PORTB by the main loop (which ends the mismatch, datasheet 3.2) loses no
 * edge: RBIF stays set until the interrupt clears it. */
#include "pic_encoder.h"

#include "pic16f877.h"
#include "robot.h"

/* OPTION_REG bit 7: 0 turns PORTB's weak pull-ups on. */
#define ENC_NOT_RBPU 0x80u

enc_count_t enc_count0;
enc_count_t enc_count1;
volatile uint8_t enc_back0;
volatile uint8_t enc_back1;
/* The masks of the encoders in use, as plain bytes for the interrupt. */
volatile uint8_t enc_mask0;
volatile uint8_t enc_mask1;
/* PORTB as the interrupt saw it last. */
volatile uint8_t enc_last;

void encoder_init(uint8_t count)
{
    uint8_t m;
    enc_count0.v = 0;
    enc_count1.v = 0;
    enc_back0 = 0u;
    enc_back1 = 0u;
    enc_mask0 = count >= 1u ? ROBOT_ENCODER_LEFT_MASK : 0u;
    enc_mask1 = count >= 2u ? ROBOT_ENCODER_RIGHT_MASK : 0u;
    m = (uint8_t)(enc_mask0 | enc_mask1);
    if (m == 0u) {
        return;
    }
    TRISB |= m;
    OPTION_REG &= (uint8_t)~ENC_NOT_RBPU;
    enc_last = PORTB;
    INTCON &= (uint8_t)~INTCON_RBIF_MASK;
    INTCON |= INTCON_RBIE_MASK;
}

int32_t encoder_count(uint8_t i)
{
    int32_t c = 0;
    INTCON &= (uint8_t)~INTCON_GIE_MASK;
    if (i == 0u) {
        c = enc_count0.v;
    } else if (i == 1u) {
        c = enc_count1.v;
    }
    INTCON |= INTCON_GIE_MASK;
    return c;
}

void encoder_set_forward(uint8_t i, uint8_t forward)
{
    if (i == 0u) {
        enc_back0 = (uint8_t)!forward;
    } else if (i == 1u) {
        enc_back1 = (uint8_t)!forward;
    }
}
