/*
 * cq_eeprom.h - compact-q's EEPROM layout (the same on both MCUs; the
 * PIC16F877 has 256 bytes, all used, the ATmega328P 1024, of which the
 * first 256).
 *
 *   0x00        policy magic: CQ_EE_MAGIC when a saved policy is whole (it is
 *               cleared first and written last by PolicySave)
 *   0x01..0x07  q_init, q_max, theta_q, v_high, gamma_high, v_low, gamma_low
 *   0x08, 0x09  period_ms, little-endian
 *   0x0A, 0x0B  the PRNG state, little-endian (so a loaded policy resumes
 *               the same random sequence)
 *   0x0C..0x38  the 45 cells, row-major
 *   0x3F        minutes recorded (0..CQ_EE_MINUTES; anything above, as an
 *               erased 0xFF, reads as 0)
 *   0x40..0xFF  the per-minute reward sums, i16 little-endian, minute i at
 *               0x40 + 2 i
 */
#ifndef CQ_EEPROM_H
#define CQ_EEPROM_H

#define CQ_EE_MAGIC_ADDR 0x00u
#define CQ_EE_MAGIC 0xC5u
#define CQ_EE_PARAMS 0x01u
#define CQ_EE_PERIOD 0x08u
#define CQ_EE_RAND 0x0Au
#define CQ_EE_CELLS 0x0Cu
#define CQ_EE_MINUTES_ADDR 0x3Fu
#define CQ_EE_SUMS 0x40u
/** Minutes the EEPROM holds; later minutes are summed but not recorded. */
#define CQ_EE_MINUTES 96u

#endif /* CQ_EEPROM_H */
