/* table1: the paper's Table 1 (000_2777f31e0e014d2d.txt) on the PIC16F877 with sdcc instead of CCS PCW:
 * the cost of one float +, *, / against one 8-bit unsigned integer +, *, /.
 *
 * Time: each operation runs on 8 operand pairs between a start and a stop of TMR1, clocked by the
 * instruction clock (Fosc/4, prescaler 1:1, so one count = one instruction cycle = 1 us at 4 MHz). The
 * cost of starting and stopping the timer is measured the same way around nothing and subtracted. The
 * program prints one line per operation, "name mean min max\n" in instruction cycles, on the USART at
 * 19200 baud, and stops in done(); gpsim (tools/gpsim-usart) and tether print the same lines.
 *
 * Program words: built with -DONLY=<op> (one row, one call site) and -DONLY=<op> -DTWICE (two call sites
 * in the window), against the copy row of the same type (the same harness, loads and store, no operation);
 * see the Makefile's `words` target. The first call costs words(op) - words(copy) (the library function
 * plus one call site), each further call words(op, twice) - words(op) minus the same for the copy (the
 * paper's "call overhead"). */
#include <stdint.h>

#include "../pic16f877.h"

#define SPBRG_19200_AT_4MHZ 12u
#define TRISC_RX_INPUT_MASK (1u << 7)
#define PAIRS 8u

/* Which rows are compiled in: one of them (for counting program words), or all (the timing run). */
#define OP_NONE 0
#define OP_FADD 1
#define OP_FMUL 2
#define OP_FDIV 3
#define OP_UADD 4
#define OP_UMUL 5
#define OP_UDIV 6
#define OP_FCOPY 7 /* fa = fb: the loads and the store without an operation, the baseline for floats */
#define OP_UCOPY 8 /* ua = ub: the same for uint8 */
#define OP_ALL 9
#ifndef ONLY
#define ONLY OP_ALL
#endif
#define WANT(op) (ONLY == OP_ALL || ONLY == (op))

__code uint16_t __at(CONFIG_WORD_ADDR) cfg = TETHER_PIC16F877_CONFIG_DEFAULT;

/* volatile: the compiler must load the operands and store the result for every operation, as a
 * learner's table update does. */
volatile float fb, fc, fa;
volatile uint8_t ub, uc, ua;

static const float fb_values[PAIRS] = {1.5f, -3.25f, 100.0f, 0.001f, 12345.0f, -0.5f, 7.0f, 2.0e10f};
static const float fc_values[PAIRS] = {2.25f, 0.75f, -0.01f, 1000.0f, 3.0f, -0.125f, 7.0f, 3.0e-5f};
static const uint8_t ub_values[PAIRS] = {1, 17, 100, 200, 255, 3, 128, 99};
static const uint8_t uc_values[PAIRS] = {1, 3, 7, 15, 255, 200, 2, 10};

static uint16_t lo, hi;
static uint32_t sum;

static void usart_init(void)
{
    TRISC = TRISC_RX_INPUT_MASK;
    SPBRG = SPBRG_19200_AT_4MHZ;
    TXSTA = TXSTA_TXEN_MASK | TXSTA_BRGH_MASK;
    RCSTA = RCSTA_SPEN_MASK | RCSTA_CREN_MASK;
}

static void put(uint8_t byte)
{
    while (!(PIR1 & PIR1_TXIF_MASK)) {
    }
    TXREG = byte;
}

static void put_u16(uint16_t v)
{
    static uint8_t digits[5];
    uint8_t n = 0;
    do {
        digits[n++] = (uint8_t)('0' + v % 10u);
        v /= 10u;
    } while (v != 0u);
    while (n != 0u) {
        put(digits[--n]);
    }
}

static void put_str(const char *s)
{
    while (*s != '\0') {
        put((uint8_t)*s++);
    }
}

static void timer_clear(void)
{
    T1CON = 0;
    TMR1H = 0;
    TMR1L = 0;
}

static uint16_t timer_read(void)
{
    return ((uint16_t)TMR1H << 8) | TMR1L;
}

static uint16_t overhead;

static void record(uint16_t t)
{
    t -= overhead;
    sum += t;
    if (t < lo) {
        lo = t;
    }
    if (t > hi) {
        hi = t;
    }
}

static void report(const char *name)
{
    put_str(name);
    put(' ');
    put_u16((uint16_t)(sum / PAIRS));
    put(' ');
    put_u16(lo);
    put(' ');
    put_u16(hi);
    put('\n');
    sum = 0;
    lo = 0xFFFFu;
    hi = 0;
}

/* The measured window: start TMR1, the statement, stop TMR1. */
#define MEASURE(stmt)                                                                                   \
    do {                                                                                                \
        timer_clear();                                                                                  \
        T1CON = T1CON_TMR1ON_MASK;                                                                      \
        stmt;                                                                                           \
        T1CON = 0;                                                                                      \
    } while (0)

/* With TWICE, two operations in one window: only for counting program words (the second call site). */
#ifdef TWICE
#define MEASURE_OP(first, second) MEASURE(first; second)
#else
#define MEASURE_OP(first, second) MEASURE(first)
#endif

/* One row of the table: the operation on every operand pair, then its line on the USART. */
#define ROW(op, name, b, c, b_values, c_values, first, second)                                         \
    do {                                                                                                \
        if (WANT(op)) {                                                                                 \
            for (i = 0; i < PAIRS; i++) {                                                               \
                b = b_values[i];                                                                        \
                c = c_values[i];                                                                        \
                MEASURE_OP(first, second);                                                              \
                record(timer_read());                                                                   \
            }                                                                                           \
            report(name);                                                                               \
        }                                                                                               \
    } while (0)
#define FLOAT_ROW(op, name, first, second) ROW(op, name, fb, fc, fb_values, fc_values, first, second)
#define UINT8_ROW(op, name, first, second) ROW(op, name, ub, uc, ub_values, uc_values, first, second)

void done(void)
{
    for (;;) {
    }
}

void main(void)
{
    uint8_t i;
    usart_init();
    MEASURE((void)0);
    overhead = timer_read();
    sum = 0;
    lo = 0xFFFFu;
    hi = 0;
    FLOAT_ROW(OP_FCOPY, "float=", fa = fb, fa = fc);
    FLOAT_ROW(OP_FADD, "float+", fa = fb + fc, fa = fc + fb);
    FLOAT_ROW(OP_FMUL, "float*", fa = fb * fc, fa = fc * fb);
    FLOAT_ROW(OP_FDIV, "float/", fa = fb / fc, fa = fc / fb);
    UINT8_ROW(OP_UCOPY, "uint8=", ua = ub, ua = uc);
    UINT8_ROW(OP_UADD, "uint8+", ua = ub + uc, ua = uc + ub);
    UINT8_ROW(OP_UMUL, "uint8*", ua = ub * uc, ua = uc * ub);
    UINT8_ROW(OP_UDIV, "uint8/", ua = ub / uc, ua = uc / ub);
    put_str("end\n");
    while (!(TXSTA & TXSTA_TRMT_MASK)) {
    }
    done();
}
