/*
 * fq_check.c - the float helpers (fq_float.asm) and fq_exp on the PIC16F877,
 * for tests/tests/float_q_ieee.rs: each pass reads two operands a, b (4 bytes
 * each, IEEE-754 binary32 little-endian, a first) from the UART (19200 baud,
 * polled), computes the operations below into fr[] and ir[], with a toggle of
 * RB4 before the first and after each (the intervals, less the empty pair's,
 * are each operation's cycles), then calls done(), where the test stops to
 * read them.  The integer operands are b's low bytes.
 *   fr: 0 a + b, 1 a - b, 2 a * b, 3 a / b, 4 (float)(uint8_t)b,
 *       5 (float)(int8_t)b, 6 (float)(uint16_t)b, 7 (float)(int16_t)b, 8 fq_exp(a)
 *   ir: 0 a < b, 1 b < a, 2 (uint8_t)a, 3 (int8_t)a, 4..5 (uint16_t)a,
 *       6..7 (int16_t)a (little-endian)
 * (the toggles: empty pair, then after add, sub, mul, div, a<b, b<a, the four
 * int to float, the four float to int, exp: 15 operations)
 */
#include <stdint.h>

#include "pic16f877.h"
#include "fq_exp.h"

__code uint16_t __at(CONFIG_WORD_ADDR) cfg = TETHER_PIC16F877_CONFIG_DEFAULT;

#define CHECK_MARKER 0x10u
/* 4 MHz / (16 * (12 + 1)) = 19231 baud with BRGH = 1. */
#define CHECK_SPBRG 12u
#define CHECK_TRISC_RX 0x80u
#define CHECK_OPERAND_BYTES 8u
#define CHECK_FLOATS 9u
#define CHECK_INTS 8u

union check_operands {
    float f[2];
    uint8_t b[CHECK_OPERAND_BYTES];
    uint16_t u16[4];
};
volatile union check_operands op;
volatile float fr[CHECK_FLOATS];
volatile uint8_t ir[CHECK_INTS];
volatile uint16_t ir16[2];

static void mark(void)
{
    PORTB ^= CHECK_MARKER;
}

/* The test's breakpoint: the results are all written. */
void done(void)
{
    PORTB = PORTB;
}

void main(void)
{
    uint8_t i;
    float a;
    float b;
    TRISB = 0u;
    PORTB = 0u;
    TRISC = CHECK_TRISC_RX;
    SPBRG = CHECK_SPBRG;
    TXSTA = TXSTA_BRGH_MASK;
    RCSTA = RCSTA_SPEN_MASK | RCSTA_CREN_MASK;
    for (;;) {
        for (i = 0u; i < CHECK_OPERAND_BYTES; i++) {
            while ((PIR1 & PIR1_RCIF_MASK) == 0u) {
            }
            op.b[i] = RCREG;
        }
        a = op.f[0];
        b = op.f[1];
        mark();
        mark();
        fr[0] = a + b;
        mark();
        fr[1] = a - b;
        mark();
        fr[2] = a * b;
        mark();
        fr[3] = a / b;
        mark();
        ir[0] = a < b;
        mark();
        ir[1] = b < a;
        mark();
        fr[4] = (float)op.b[4];
        mark();
        fr[5] = (float)(int8_t)op.b[4];
        mark();
        fr[6] = (float)op.u16[2];
        mark();
        fr[7] = (float)(int16_t)op.u16[2];
        mark();
        ir[2] = (uint8_t)a;
        mark();
        ir[3] = (uint8_t)(int8_t)a;
        mark();
        ir16[0] = (uint16_t)a;
        mark();
        ir16[1] = (uint16_t)(int16_t)a;
        mark();
        fr[8] = fq_exp(a);
        mark();
        done();
    }
}
