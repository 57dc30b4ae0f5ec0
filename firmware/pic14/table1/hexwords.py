#!/usr/bin/env python3
"""Program words in a PIC14 Intel HEX (INHX8M: byte address = 2 x word address), the config word excluded."""
import sys

CONFIG_BYTE_ADDR = 0x2007 * 2
words = set()
base = 0
for line in open(sys.argv[1]):
    line = line.strip()
    if not line.startswith(":"):
        continue
    raw = bytes.fromhex(line[1:])
    count, addr, kind = raw[0], (raw[1] << 8) | raw[2], raw[3]
    if kind == 4:
        base = ((raw[4] << 8) | raw[5]) << 16
    elif kind == 0:
        for i in range(0, count, 2):
            a = base + addr + i
            if a < CONFIG_BYTE_ADDR:
                words.add(a // 2)
print(len(words))
