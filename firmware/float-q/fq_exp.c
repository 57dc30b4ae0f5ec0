/* fq_exp.c - exp in float operations (see fq_exp.h). */
#include <stdint.h>

#include "fq_exp.h"

/** Below this, 0. */
#define FQ_EXP_MIN (-87.0f)
/** Above this, the argument is taken as this. */
#define FQ_EXP_MAX 88.0f
#define FQ_LOG2E 1.44269504088896341f
/** ln 2 in two parts: the first has 9 significant bits, so n * FQ_LN2_HI is exact. */
#define FQ_LN2_HI 0.693359375f
#define FQ_LN2_LO (-2.12194440e-4f)
#define FQ_HALF 0.5f
/* Cephes expf's coefficients, for |r| <= ln(2) / 2. */
#define FQ_P5 1.9875691500e-4f
#define FQ_P4 1.3981999507e-3f
#define FQ_P3 8.3334519073e-3f
#define FQ_P2 4.1665795894e-2f
#define FQ_P1 1.6666665459e-1f
#define FQ_P0 5.0000001201e-1f
/** The exponent field's bit in byte 2, and the sign's in byte 3. */
#define FQ_EXP_LOW_BIT 0x80u
#define FQ_SIGN_BIT 0x80u

union fq_bits {
    float f;
    uint8_t b[4];
};

float fq_exp(float x)
{
    union fq_bits y;
    float t;
    float r;
    float p;
    int8_t n;
    uint8_t e;
    if (x < FQ_EXP_MIN) {
        return 0.0f;
    }
    if (x > FQ_EXP_MAX) {
        x = FQ_EXP_MAX;
    }
    t = x * FQ_LOG2E;
    if (t < 0.0f) {
        t = t - FQ_HALF;
    } else {
        t = t + FQ_HALF;
    }
    n = (int8_t)t;
    t = (float)n;
    r = x - t * FQ_LN2_HI;
    r = r - t * FQ_LN2_LO;
    p = FQ_P5 * r + FQ_P4;
    p = p * r + FQ_P3;
    p = p * r + FQ_P2;
    p = p * r + FQ_P1;
    p = p * r + FQ_P0;
    y.f = p * (r * r) + r;
    y.f = y.f + 1.0f;
    /* y is in [0.7, 1.42]: its exponent plus n is 0 .. 254 for x in [-87, 88]. */
    e = (uint8_t)((uint8_t)(y.b[3] << 1) | (uint8_t)(y.b[2] >> 7));
    e = (uint8_t)(e + (uint8_t)n);
    if (e == 0u) {
        return 0.0f;
    }
    y.b[3] = (uint8_t)((y.b[3] & FQ_SIGN_BIT) | (uint8_t)(e >> 1));
    y.b[2] = (uint8_t)((y.b[2] & (uint8_t)~FQ_EXP_LOW_BIT) | (uint8_t)(e << 7));
    return y.f;
}
