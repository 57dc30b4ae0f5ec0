; fq_scratch_own.inc - fq_float.asm's own scratch section (the images float-q-ieee, float-q-bench).
; ---- the one scratch area, shared by every routine (20 bytes in one bank) ----------------------
fq_fscratch udata
A3      res 1   ; a's byte 3 (W on entry): sign in bit 7
AE      res 1   ; a's biased exponent (0: zero)
AM2     res 1   ; a's mantissa with its leading 1 (AM2.7), later the result's
AM1     res 1
AM0     res 1
AX      res 1   ; the bits below the result's mantissa: bit 7 the round bit, the rest sticky
B3      res 1   ; b's byte 3
BE      res 1
BM2     res 1
BM1     res 1
BM0     res 1
BX      res 1
SGN     res 1   ; the result's sign, bit 7
EL      res 1   ; the result's biased exponent, 16-bit signed (it leaves 1..254 in between)
EH      res 1
CNT     res 1
Q0      res 1   ; ___fsdiv's quotient, ___fsmul's low product bytes
Q1      res 1
Q2      res 1
Q3      res 1
; _fq_exp's own (it calls the routines above, which use everything before this)
XX      res 4   ; x, little-endian
XT      res 4   ; n as a float
XR      res 4   ; r
XP      res 4   ; the polynomial
XN      res 1   ; n
XW      res 1   ; byte 3 of the last result while b is loaded
