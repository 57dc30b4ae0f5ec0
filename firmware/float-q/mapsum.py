#!/usr/bin/env python3
"""Sums a gplink map's sections: program words and data bytes, the part from libsdcc (sections of
objects other than the program's own module) apart, and float-q's own helpers (section fq_float and
its scratch fq_fscratch, from fq_float.asm) apart from libsdcc, and the whole float-q's other assembly
(fq_cell.asm's cell access, fq_start.asm's start-up) apart from both. Used by the Makefile's `fit` target on maps
linked against an oversized copy of the PIC16F877 linker script (big.lkr), to say how much the
program needs where the real chip has no room for it."""
import sys

path, module = sys.argv[1], sys.argv[2]
words = lib_words = data = lib_data = fq_words = fq_data = asm_words = 0
FQ_SECTIONS = ("fq_float", "fq_fscratch")
ASM_SECTIONS = ("fq_cell", "fq_start")
on = False
seen_share = False
for line in open(path):
    if "Section Info" in line:
        on = True
        continue
    if "Program Memory Usage" in line:
        break
    f = line.split()
    if not on or len(f) != 5 or not f[4].startswith("0x"):
        continue
    name, kind, _addr, where, size = f[0], f[1], f[2], f[3], int(f[4], 16)
    own = module in name or name in ("STARTUP", "c_interrupt", "sharebank", ".cinit") \
        or name.startswith(".config")
    if where == "program":
        words += size // 2 if kind == "code" else size // 2
        if name in FQ_SECTIONS:
            fq_words += size // 2
        elif name in ASM_SECTIONS:
            asm_words += size // 2
        elif not own:
            lib_words += size // 2
    elif where == "data":
        # Special function registers are not RAM; the 16-byte sharebank is one overlaid section
        # that every module names.
        if name.startswith("UD_abs_") or (name == "sharebank" and seen_share):
            continue
        seen_share = seen_share or name == "sharebank"
        data += size
        if name in FQ_SECTIONS:
            fq_data += size
        elif not own:
            lib_data += size
print(f"needs {words} words of program memory ({100 * words / 8192:.0f} % of 8,192; "
      f"fq_float.asm {fq_words}, " + (f"fq_cell.asm and fq_start.asm {asm_words}, " if asm_words else "")
      + f"libsdcc {lib_words}) and {data} bytes of data "
      f"({100 * data / 368:.0f} % of 368; fq_float.asm {fq_data}, libsdcc {lib_data})")
