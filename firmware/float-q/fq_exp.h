/*
 * fq_exp.h - exp for float-q's Boltzmann selection, in place of sdcc's expf
 * (745 words): Cody-Waite range reduction and Cephes' degree-5 polynomial, in
 * float operations only (fq_float.asm on the PIC, the host's float in
 * test/host_learn.c), so a Rust twin of the same sequence of f32 operations
 * gives the same bits (tests/tests/float_q_ieee.rs):
 *
 *   x < -87         0 (exp(-87) = 1.6e-38 is near the smallest normal float;
 *                   the helpers flush subnormals to zero)
 *   x > 88          taken as 88 (float-q never calls it above 0)
 *   n = (int8_t)(x * log2(e) -+ 0.5)          (rounded half away from zero)
 *   r = (x - n * 0.693359375) - n * -2.12194440e-4
 *   p = ((((1.9875691500e-4 r + 1.3981999507e-3) r + 8.3334519073e-3) r
 *         + 4.1665795894e-2) r + 1.6666665459e-1) r + 5.0000001201e-1
 *   y = (p * (r * r) + r) + 1
 *   exp(x) = y * 2^n, by adding n to y's exponent field (0 if it leaves the
 *            normal range below)
 */
#ifndef FQ_EXP_H
#define FQ_EXP_H

float fq_exp(float x);

#endif /* FQ_EXP_H */
