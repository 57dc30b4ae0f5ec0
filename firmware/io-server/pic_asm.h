/*
 * pic_asm.h - counting in the interrupt, in the PIC16F877's own
 * instructions: sdcc 4.2.0's pic14 code for an increment of a 32-bit
 * count in RAM takes some seventy words (a BANKSEL before every byte,
 * temporaries), these take eight.  Each names a C global by its assembler
 * symbol (a leading underscore) and a byte offset into it, as literals.
 */
#ifndef IO_PIC_ASM_H
#define IO_PIC_ASM_H

/* Z, bit 2 of STATUS. */
#define PIC_ASM_Z "2"

/** One increment step: INCF of byte `off` of `sym`, skipped unless the
 *  byte below it wrapped (Z from its own INCF). */
#define PIC_ASM_CARRY(sym, off) "\tBTFSC\tSTATUS, " PIC_ASM_Z "\n\tINCF\t(_" sym " + " off "), F\n"

/** +1 on the 16-bit value at byte `off` of `sym`. */
#define PIC_ASM_INC16(sym, off, off1) \
    __asm__("\tBANKSEL\t_" sym "\n\tINCF\t(_" sym " + " off "), F\n" PIC_ASM_CARRY(sym, off1))

/** +1 on the 32-bit value `sym`. */
#define PIC_ASM_INC32(sym) \
    __asm__("\tBANKSEL\t_" sym "\n\tINCF\t(_" sym " + 0), F\n" PIC_ASM_CARRY(sym, "1") \
            PIC_ASM_CARRY(sym, "2") PIC_ASM_CARRY(sym, "3"))

/** -1 on the 32-bit value `sym`: x - 1 = ~(~x + 1). */
#define PIC_ASM_DEC32(sym) \
    __asm__("\tBANKSEL\t_" sym "\n" \
            "\tCOMF\t(_" sym " + 0), F\n\tCOMF\t(_" sym " + 1), F\n" \
            "\tCOMF\t(_" sym " + 2), F\n\tCOMF\t(_" sym " + 3), F\n" \
            "\tINCF\t(_" sym " + 0), F\n" PIC_ASM_CARRY(sym, "1") PIC_ASM_CARRY(sym, "2") \
            PIC_ASM_CARRY(sym, "3") \
            "\tCOMF\t(_" sym " + 0), F\n\tCOMF\t(_" sym " + 1), F\n" \
            "\tCOMF\t(_" sym " + 2), F\n\tCOMF\t(_" sym " + 3), F\n")

#endif /* IO_PIC_ASM_H */
