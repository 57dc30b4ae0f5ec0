; fq_float.asm - compact IEEE-754 binary32 arithmetic for the PIC16F877, in place of libsdcc's
; float helpers, under the names sdcc 4.2.0's pic14 code calls (README.md, "The float helpers").
;
; Calling convention (what sdcc's pic14 port emits for a float operator):
;   first operand a    byte 3 (sign, exponent) in W, byte 2 in STK00, byte 1 in STK01, byte 0 in STK02
;   second operand b   byte 3 in STK03, byte 2 in STK04, byte 1 in STK05, byte 0 in STK06
;   float result       byte 3 in W, byte 2 in STK00, byte 1 in STK01, byte 0 in STK02
;   8-bit argument / result in W; 16-bit: high byte in W, low byte in STK00
; The caller selects its own bank again after each call, and treats STK00..STK06 as clobbered.
;
; Arithmetic: round to nearest, ties to even, as IEEE-754 (and the host's f32).  Choices, all of
; which the learner never meets (its values are within 1e-35 .. 1e4):
;   - subnormal operands are read as zero of their sign, and a result whose exponent falls below
;     the normal range after rounding is zero of its sign (flush to zero);
;   - a result above the largest float is infinity of its sign; x / 0 is infinity (0 / 0 too);
;   - infinities and NaNs as operands are not recognised (read as large finite numbers);
;   - float to integer truncates toward zero and saturates (Rust's `as`), C leaves it undefined.
; Every routine is a leaf (no call deeper than pack / int2fs / fs2mag, one level) and all share
; the one scratch area below.

        list    p=16f877, r=dec
        #include <p16f877.inc>

        extern  STK00, STK01, STK02, STK03, STK04, STK05, STK06

        global  ___fsadd, ___fssub, ___fsmul, ___fsdiv, ___fslt
        global  ___uchar2fs, ___schar2fs, ___uint2fs, ___sint2fs
        global  ___fs2uchar, ___fs2schar, ___fs2uint, ___fs2sint
        global  _fq_exp

#ifdef FQ_SCRATCH
        #include "fq_scratch_io.inc"
#else
        #include "fq_scratch_own.inc"
#endif

fq_float code

; Unpack the float (s3, s2, s1, s0) into exponent e and mantissa m2:m1:m0 (leading 1 set);
; Z is set when the exponent is 0 (zero, or subnormal read as zero).
UNPACK  macro   s3, s2, s1, s0, e, m2, m1, m0
        rlf     s2, W           ; C = the exponent's low bit
        rlf     s3, W           ; W = the exponent
        movwf   e
        movf    s2, W
        iorlw   0x80
        movwf   m2
        movf    s1, W
        movwf   m1
        movf    s0, W
        movwf   m0
        movf    e, F
        endm

; b's operand bytes into the scratch (b3 into B3, unpacked into BE, BM).
UNPACKB macro
        movf    STK03, W
        movwf   B3
        UNPACK  B3, STK04, STK05, STK06, BE, BM2, BM1, BM0
        endm

; ---- a - b, a + b -------------------------------------------------------------------------------
___fssub:
        banksel A3
        movwf   A3
        movlw   0x80
        xorwf   STK03, F        ; a - b = a + (-b)
        goto    add_go
___fsadd:
        banksel A3
        movwf   A3
add_go:
        UNPACK  A3, STK00, STK01, STK02, AE, AM2, AM1, AM0
        UNPACKB
        clrf    AX
        clrf    BX
        clrf    EH
        movf    BE, F
        btfsc   STATUS, Z
        goto    add_b0          ; b = 0: the result is a
        movf    AE, F
        btfsc   STATUS, Z
        goto    add_swap        ; a = 0, b not: the result is b
        ; |a| >= |b|, or swap them (exponent, then mantissa, from the top byte)
        movf    AE, W
        subwf   BE, W
        btfss   STATUS, C
        goto    add_order
        btfss   STATUS, Z
        goto    add_swap
        movf    AM2, W
        subwf   BM2, W
        btfss   STATUS, C
        goto    add_order
        btfss   STATUS, Z
        goto    add_swap
        movf    AM1, W
        subwf   BM1, W
        btfss   STATUS, C
        goto    add_order
        btfss   STATUS, Z
        goto    add_swap
        movf    AM0, W
        subwf   BM0, W
        btfss   STATUS, C
        goto    add_order
        btfsc   STATUS, Z
        goto    add_order       ; equal magnitudes: no swap
add_swap:
        movf    A3, W           ; exchange a and b (A3..AM0 with B3..BM0)
        xorwf   B3, W
        xorwf   A3, F
        xorwf   B3, F
        movf    AE, W
        xorwf   BE, W
        xorwf   AE, F
        xorwf   BE, F
        movf    AM2, W
        xorwf   BM2, W
        xorwf   AM2, F
        xorwf   BM2, F
        movf    AM1, W
        xorwf   BM1, W
        xorwf   AM1, F
        xorwf   BM1, F
        movf    AM0, W
        xorwf   BM0, W
        xorwf   AM0, F
        xorwf   BM0, F
        movf    BE, F
        btfsc   STATUS, Z
        goto    add_b0          ; (after a = 0 was swapped in as b)
add_order:
        ; align b: shift right by d = AE - BE, the bits shifted out of BX kept as a sticky bit
        movf    BE, W
        subwf   AE, W
        movwf   CNT             ; d, 0..253
        movlw   26
        subwf   CNT, W
        btfss   STATUS, C
        goto    add_bytes
        clrf    BM2             ; d >= 26: b is below a quarter of a's last place, only sticky
        clrf    BM1
        clrf    BM0
        movlw   1
        movwf   BX
        goto    add_aligned
add_bytes:
        movlw   8               ; whole bytes first
        subwf   CNT, W
        btfss   STATUS, C
        goto    add_bits
        movwf   CNT
        movf    BX, W
        btfss   STATUS, Z
        bsf     BM0, 0          ; BX's bits leave: keep them as sticky in what becomes BX
        movf    BM0, W
        movwf   BX
        movf    BM1, W
        movwf   BM0
        movf    BM2, W
        movwf   BM1
        clrf    BM2
        goto    add_bytes
add_bits:
        movf    CNT, F
        btfsc   STATUS, Z
        goto    add_aligned
add_bit:
        bcf     STATUS, C
        rrf     BM2, F
        rrf     BM1, F
        rrf     BM0, F
        rrf     BX, F
        btfsc   STATUS, C
        bsf     BX, 0
        decfsz  CNT, F
        goto    add_bit
add_aligned:
        movf    AE, W
        movwf   EL
        movf    A3, W
        movwf   SGN             ; the larger magnitude's sign
        xorwf   B3, W
        andlw   0x80
        btfss   STATUS, Z
        goto    add_sub
        movf    BX, W           ; same signs: AM:AX += BM:BX
        addwf   AX, F
        movf    BM0, W
        btfsc   STATUS, C
        incfsz  BM0, W
        addwf   AM0, F
        movf    BM1, W
        btfsc   STATUS, C
        incfsz  BM1, W
        addwf   AM1, F
        movf    BM2, W
        btfsc   STATUS, C
        incfsz  BM2, W
        addwf   AM2, F
        btfss   STATUS, C
        goto    pack
        rrf     AM2, F          ; carried out: one place right, the carry back in on top
        rrf     AM1, F
        rrf     AM0, F
        rrf     AX, F
        btfsc   STATUS, C
        bsf     AX, 0
        incf    EL, F
        goto    pack
add_sub:
        movf    BX, W           ; signs differ: AM:AX -= BM:BX (never below 0)
        subwf   AX, F
        movf    BM0, W
        btfss   STATUS, C
        incfsz  BM0, W
        subwf   AM0, F
        movf    BM1, W
        btfss   STATUS, C
        incfsz  BM1, W
        subwf   AM1, F
        movf    BM2, W
        btfss   STATUS, C
        incfsz  BM2, W
        subwf   AM2, F
        movf    AM2, W
        iorwf   AM1, W
        iorwf   AM0, W
        iorwf   AX, W
        btfss   STATUS, Z
        goto    norm
        clrf    SGN             ; x - x = +0
        goto    zero
add_b0:
        movf    AE, F
        btfss   STATUS, Z
        goto    add_a
        movf    A3, W           ; both zero: -0 only if both are -0
        andwf   B3, W
        movwf   SGN
        goto    zero
add_a:
        movf    AE, W
        movwf   EL
        movf    A3, W
        movwf   SGN
        goto    pack

; Shift AM:AX left until AM2.7 is 1, one down the exponent each place; then pack.
norm:
        btfsc   AM2, 7
        goto    pack
        bcf     STATUS, C
        rlf     AX, F
        rlf     AM0, F
        rlf     AM1, F
        rlf     AM2, F
        movlw   1
        subwf   EL, F
        btfss   STATUS, C
        decf    EH, F
        goto    norm

; Round AM2:AM1:AM0 by AX to nearest even, then give SGN, EH:EL, AM as the float result.
pack:
        movlw   0x80
        subwf   AX, W           ; C: AX >= 0x80, Z: AX = 0x80 (a tie)
        btfss   STATUS, C
        goto    pack_range
        btfss   STATUS, Z
        goto    pack_up
        btfss   AM0, 0
        goto    pack_range      ; a tie and even: stays
pack_up:
        incf    AM0, F
        btfss   STATUS, Z
        goto    pack_range
        incf    AM1, F
        btfss   STATUS, Z
        goto    pack_range
        incf    AM2, F
        btfss   STATUS, Z
        goto    pack_range
        bsf     AM2, 7          ; 1.111..1 rounded up to 10.000..0
        incf    EL, F
        btfsc   STATUS, Z
        incf    EH, F
pack_range:
        btfsc   EH, 7
        goto    zero            ; exponent below 0
        movf    EH, F
        btfss   STATUS, Z
        goto    inf             ; above 255
        movf    EL, W
        btfsc   STATUS, Z
        goto    zero            ; 0: below the normal range
        xorlw   0xFF
        btfsc   STATUS, Z
        goto    inf
        bcf     AM2, 7
        rrf     EL, W           ; C = the exponent's low bit
        btfsc   STATUS, C
        bsf     AM2, 7
        andlw   0x7F
        btfsc   SGN, 7
        iorlw   0x80
        movwf   A3
out:
        movf    AM0, W
        movwf   STK02
        movf    AM1, W
        movwf   STK01
        movf    AM2, W
        movwf   STK00
        movf    A3, W
        return
zero:
        clrf    AM2
        clrf    AM1
        clrf    AM0
        movf    SGN, W
        andlw   0x80
        movwf   A3
        goto    out
inf:
        movlw   0x80
        movwf   AM2
        clrf    AM1
        clrf    AM0
        movf    SGN, W
        iorlw   0x7F
        movwf   A3
        goto    out

; ---- a * b --------------------------------------------------------------------------------------
___fsmul:
        banksel A3
        movwf   A3
        UNPACK  A3, STK00, STK01, STK02, AE, AM2, AM1, AM0
        UNPACKB
        movf    A3, W
        xorwf   B3, W
        movwf   SGN
        movf    AE, F
        btfsc   STATUS, Z
        goto    zero
        movf    BE, F
        btfsc   STATUS, Z
        goto    zero
        clrf    EH              ; EH:EL = AE + BE - 127
        movf    AE, W
        addwf   BE, W
        movwf   EL
        btfsc   STATUS, C
        incf    EH, F
        movlw   127
        subwf   EL, F
        btfss   STATUS, C
        decf    EH, F
        ; 24 x 24 bits: the product AM2:AM1:AM0:AX:Q1:Q0, the multiplier (a) shifted out of its bottom
        movf    AM2, W
        movwf   AX
        movf    AM1, W
        movwf   Q1
        movf    AM0, W
        movwf   Q0
        clrf    AM2
        clrf    AM1
        clrf    AM0
        movlw   24
        movwf   CNT
        bcf     STATUS, C
mul_bit:
        btfss   Q0, 0
        goto    mul_shift
        movf    BM0, W
        addwf   AM0, F
        movf    BM1, W
        btfsc   STATUS, C
        incfsz  BM1, W
        addwf   AM1, F
        movf    BM2, W
        btfsc   STATUS, C
        incfsz  BM2, W
        addwf   AM2, F
mul_shift:
        rrf     AM2, F
        rrf     AM1, F
        rrf     AM0, F
        rrf     AX, F
        rrf     Q1, F
        rrf     Q0, F
        bcf     STATUS, C
        decfsz  CNT, F
        goto    mul_bit
        btfsc   AM2, 7          ; product in [2, 4): one up the exponent
        goto    mul_top
        rlf     Q0, F           ; in [1, 2): one place left (C is 0)
        rlf     Q1, F
        rlf     AX, F
        rlf     AM0, F
        rlf     AM1, F
        rlf     AM2, F
        goto    mul_sticky
mul_top:
        incf    EL, F
        btfsc   STATUS, Z
        incf    EH, F
mul_sticky:
        movf    Q1, W
        iorwf   Q0, W
        btfss   STATUS, Z
        bsf     AX, 0
        goto    pack

; ---- a / b --------------------------------------------------------------------------------------
___fsdiv:
        banksel A3
        movwf   A3
        UNPACK  A3, STK00, STK01, STK02, AE, AM2, AM1, AM0
        UNPACKB
        movf    A3, W
        xorwf   B3, W
        movwf   SGN
        movf    BE, F
        btfsc   STATUS, Z
        goto    inf             ; x / 0
        movf    AE, F
        btfsc   STATUS, Z
        goto    zero
        clrf    EH              ; EH:EL = AE - BE + 127
        movf    BE, W
        subwf   AE, W
        movwf   EL
        btfss   STATUS, C
        decf    EH, F
        movlw   127
        addwf   EL, F
        btfsc   STATUS, C
        incf    EH, F
        ; 32 quotient bits of AM / BM (restoring); the remainder R3:AM2:AM1:AM0, R3 in CNT's
        ; neighbour BX (bit 0)
        clrf    BX
        movlw   32
        movwf   CNT
div_bit:
        movf    BM0, W          ; R -= BM
        subwf   AM0, F
        movf    BM1, W
        btfss   STATUS, C
        incfsz  BM1, W
        subwf   AM1, F
        movf    BM2, W
        btfss   STATUS, C
        incfsz  BM2, W
        subwf   AM2, F
        btfsc   BX, 0
        bsf     STATUS, C       ; R had its 25th bit: it was >= BM
        btfsc   STATUS, C
        goto    div_one
        movf    BM0, W          ; R < BM: add it back, quotient bit 0
        addwf   AM0, F
        movf    BM1, W
        btfsc   STATUS, C
        incfsz  BM1, W
        addwf   AM1, F
        movf    BM2, W
        btfsc   STATUS, C
        incfsz  BM2, W
        addwf   AM2, F
        bcf     STATUS, C
div_one:
        rlf     Q0, F
        rlf     Q1, F
        rlf     Q2, F
        rlf     Q3, F
        bcf     STATUS, C       ; R <<= 1, its top bit into BX
        rlf     AM0, F
        rlf     AM1, F
        rlf     AM2, F
        clrf    BX
        rlf     BX, F
        decfsz  CNT, F
        goto    div_bit
        btfsc   Q3, 7
        goto    div_norm
        bcf     STATUS, C       ; AM < BM at the start: quotient in [0.5, 1), one place left
        rlf     Q0, F
        rlf     Q1, F
        rlf     Q2, F
        rlf     Q3, F
        movlw   1
        subwf   EL, F
        btfss   STATUS, C
        decf    EH, F
div_norm:
        movf    AM2, W          ; a remainder left: sticky
        iorwf   AM1, W
        iorwf   AM0, W
        iorwf   BX, W
        btfss   STATUS, Z
        bsf     Q0, 0
        movf    Q3, W
        movwf   AM2
        movf    Q2, W
        movwf   AM1
        movf    Q1, W
        movwf   AM0
        movf    Q0, W
        movwf   AX
        goto    pack

; ---- a < b: W = 1 or 0 --------------------------------------------------------------------------
; Same signs: the magnitudes' order as 31-bit integers (reversed when negative); signs differ:
; a < b when a is the negative one, unless both are zero.
___fslt:
        banksel A3
        movwf   A3
        movf    STK03, W
        movwf   B3
        movf    A3, W
        xorwf   B3, W
        movwf   SGN             ; bit 7: the signs differ
        movf    A3, W           ; magnitude a - b, top byte first (AM2, BM2 the top bytes less sign)
        andlw   0x7F
        movwf   AM2
        movf    B3, W
        andlw   0x7F
        movwf   BM2
        btfss   SGN, 7
        goto    lt_same
        iorwf   AM2, W          ; signs differ: both zero?
        iorwf   STK00, W
        iorwf   STK01, W
        iorwf   STK02, W
        iorwf   STK04, W
        iorwf   STK05, W
        iorwf   STK06, W
        btfsc   STATUS, Z
        retlw   0
        btfsc   A3, 7
        retlw   1
        retlw   0
lt_same:
        movf    BM2, W
        subwf   AM2, W          ; C: |a| >= |b| so far; Z: equal so far
        btfss   STATUS, Z
        goto    lt_decided
        movf    STK04, W
        subwf   STK00, W
        btfss   STATUS, Z
        goto    lt_decided
        movf    STK05, W
        subwf   STK01, W
        btfss   STATUS, Z
        goto    lt_decided
        movf    STK06, W
        subwf   STK02, W
        btfsc   STATUS, Z
        retlw   0               ; equal
lt_decided:
        btfsc   A3, 7
        goto    lt_neg
        btfsc   STATUS, C
        retlw   0               ; |a| > |b|, both positive
        retlw   1
lt_neg:
        btfsc   STATUS, C
        retlw   1               ; |a| > |b|, both negative: a < b
        retlw   0

; ---- integers to float (exact: at most 16 significant bits) -------------------------------------
___uchar2fs:
        banksel A3
        clrf    SGN
u8_go:
        movwf   AM2
        clrf    AM1
        movlw   127 + 7
        goto    int2fs
___schar2fs:
        banksel A3
        movwf   SGN
        btfss   SGN, 7
        goto    u8_go
        sublw   0               ; |x| (-128 gives 0x80, right as unsigned)
        goto    u8_go
___uint2fs:
        banksel A3
        clrf    SGN
u16_go:
        movwf   AM2
        movf    STK00, W
        movwf   AM1
        movlw   127 + 15
        goto    int2fs
___sint2fs:
        banksel A3
        movwf   SGN
        btfss   SGN, 7
        goto    u16_go
        movwf   AM2             ; |x| = -(AM2:STK00), 16-bit
        comf    AM2, F
        comf    STK00, F
        incf    STK00, F
        btfsc   STATUS, Z
        incf    AM2, F
        movf    AM2, W
        goto    u16_go
; The integer AM2:AM1 (AM2 alone for 8 bits), W the biased exponent its top bit AM2.7 would have
; (127 + 15, or 127 + 7), SGN its sign: normalised into a float.
int2fs:
        movwf   EL
        clrf    EH
        clrf    AM0
        clrf    AX
        movf    AM2, W
        iorwf   AM1, W
        btfss   STATUS, Z
        goto    norm
        clrf    SGN             ; integer 0: +0
        goto    zero

; ---- float to integer: truncate toward zero, saturate ------------------------------------------
; The magnitude's integer part into AM1:AM0 (0xFFFF when 65536 or more), SGN the sign.
fs2mag:
        banksel A3
        movwf   A3
        movwf   SGN
        UNPACK  A3, STK00, STK01, STK02, AE, AM2, AM1, AM0
        movlw   127
        subwf   AE, W
        btfss   STATUS, C
        goto    mag_zero        ; |x| < 1 (and zero)
        sublw   15
        btfss   STATUS, C
        goto    mag_full        ; exponent 16 or more: 65536 or more
        movwf   CNT             ; 15 - unbiased exponent: right shifts of the top 16 bits
        movf    AM1, W
        movwf   AM0
        movf    AM2, W
        movwf   AM1             ; AM1:AM0 = the top 16 mantissa bits
        incf    CNT, F
mag_shift:
        decf    CNT, F
        btfsc   STATUS, Z
        return
        bcf     STATUS, C
        rrf     AM1, F
        rrf     AM0, F
        goto    mag_shift
mag_zero:
        clrf    AM1
        clrf    AM0
        return
mag_full:
        movlw   0xFF
        movwf   AM1
        movwf   AM0
        return

___fs2uint:
        call    fs2mag
        btfsc   SGN, 7
        goto    u_zero          ; negative: 0
        movf    AM0, W
        movwf   STK00
        movf    AM1, W
        return
u_zero:
        clrf    STK00
        retlw   0

___fs2uchar:
        call    fs2mag
        btfsc   SGN, 7
        retlw   0
        movf    AM1, F
        btfss   STATUS, Z
        retlw   0xFF            ; 256 or more
        movf    AM0, W
        return

; the magnitude AM1:AM0 as a signed integer of at most W + 1 (W = 0x7F or 0x7FFF's top byte)
___fs2sint:
        call    fs2mag
        btfsc   SGN, 7
        goto    si_neg
        btfss   AM1, 7
        goto    si_pos
        movlw   0xFF            ; 32768 or more: 32767
        movwf   STK00
        retlw   0x7F
si_pos:
        movf    AM0, W
        movwf   STK00
        movf    AM1, W
        return
si_neg:
        btfss   AM1, 7
        goto    si_negate
        clrf    STK00           ; 32768 or more: -32768
        retlw   0x80
si_negate:
        comf    AM1, F
        comf    AM0, F
        incf    AM0, F
        btfsc   STATUS, Z
        incf    AM1, F
        goto    si_pos

___fs2schar:
        call    fs2mag
        movf    AM1, F
        btfss   STATUS, Z
        goto    sc_full
        btfsc   SGN, 7
        goto    sc_neg
        btfsc   AM0, 7
        retlw   0x7F            ; 128 or more: 127
        movf    AM0, W
        return
sc_neg:
        movlw   0x81
        subwf   AM0, W
        btfsc   STATUS, C
        retlw   0x80            ; 129 or more (128 is -128 itself)
        movf    AM0, W
        sublw   0
        return
sc_full:
        btfsc   SGN, 7
        retlw   0x80
        retlw   0x7F

; ---- exp (fq_exp.h gives the definition; this is it in the routines above) ---------------------
; Results stay in a's place (W, STK00..STK02) from one operation to the next; b is loaded beside.

; a = the float at f (little-endian)
LOADA   macro   f
        movf    f, W
        movwf   STK02
        movf    f + 1, W
        movwf   STK01
        movf    f + 2, W
        movwf   STK00
        movf    f + 3, W
        endm
; b = the float at f
LOADB   macro   f
        movf    f, W
        movwf   STK06
        movf    f + 1, W
        movwf   STK05
        movf    f + 2, W
        movwf   STK04
        movf    f + 3, W
        movwf   STK03
        endm
; b = the constant k (its IEEE-754 bits), keeping a's W
LOADK   macro   k
        movwf   XW
        movlw   (k) & 0xFF
        movwf   STK06
        movlw   ((k) >> 8) & 0xFF
        movwf   STK05
        movlw   ((k) >> 16) & 0xFF
        movwf   STK04
        movlw   ((k) >> 24) & 0xFF
        movwf   STK03
        movf    XW, W
        endm
; the float at f = a (a stays, W its byte 3 again)
STORE   macro   f
        movwf   f + 3
        movf    STK00, W
        movwf   f + 2
        movf    STK01, W
        movwf   f + 1
        movf    STK02, W
        movwf   f
        movf    f + 3, W
        endm
; b = a (the last result)
ATOB    macro
        movwf   STK03
        movf    STK00, W
        movwf   STK04
        movf    STK01, W
        movwf   STK05
        movf    STK02, W
        movwf   STK06
        endm

K_M87   equ     0xC2AE0000      ; -87
K_88    equ     0x42B00000      ; 88
K_LOG2E equ     0x3FB8AA3B      ; log2(e)
K_HALF  equ     0x3F000000      ; 0.5
K_MHALF equ     0xBF000000      ; -0.5
K_LN2HI equ     0x3F318000      ; 0.693359375
K_LN2LO equ     0xB95E8083      ; -2.12194440e-4
K_P5    equ     0x39506967      ; 1.9875691500e-4
K_P4    equ     0x3AB743CE      ; 1.3981999507e-3
K_P3    equ     0x3C088908      ; 8.3334519073e-3
K_P2    equ     0x3D2AA9C1      ; 4.1665795894e-2
K_P1    equ     0x3E2AAAAA      ; 1.6666665459e-1
K_P0    equ     0x3F000000      ; 5.0000001201e-1 (0.5 in binary32)
K_ONE   equ     0x3F800000      ; 1

_fq_exp:
        banksel XX
        STORE   XX
        LOADA   XX
        LOADK   K_M87
        call    ___fslt         ; x < -87: 0
        iorlw   0
        btfss   STATUS, Z
        goto    exp_zero
        movlw   (K_88) & 0xFF   ; 88 < x: x = 88
        movwf   STK02
        movlw   ((K_88) >> 8) & 0xFF
        movwf   STK01
        movlw   ((K_88) >> 16) & 0xFF
        movwf   STK00
        LOADB   XX
        movlw   ((K_88) >> 24) & 0xFF
        call    ___fslt
        iorlw   0
        btfsc   STATUS, Z
        goto    exp_in
        movlw   ((K_88) >> 16) & 0xFF
        movwf   XX + 2
        movlw   ((K_88) >> 24) & 0xFF
        movwf   XX + 3
        clrf    XX + 1
        clrf    XX
exp_in:
        LOADA   XX              ; t = x log2(e)
        LOADK   K_LOG2E
        call    ___fsmul
        movwf   XW
        btfsc   XW, 7
        goto    exp_neg
        LOADK   K_HALF
        goto    exp_round
exp_neg:
        LOADK   K_MHALF
exp_round:
        call    ___fsadd        ; t -+ 0.5
        call    ___fs2schar     ; n
        movwf   XN
        call    ___schar2fs     ; t = n
        STORE   XT
        LOADK   K_LN2HI
        call    ___fsmul
        ATOB
        LOADA   XX
        call    ___fssub        ; r = x - t ln2_hi
        STORE   XR
        LOADA   XT
        LOADK   K_LN2LO
        call    ___fsmul
        ATOB
        LOADA   XR
        call    ___fssub        ; r = r - t ln2_lo
        STORE   XR
        LOADK   K_P5            ; Horner, from p = P5 r + P4
        call    ___fsmul
        LOADK   K_P4
        call    ___fsadd
        call    exp_horner
        LOADK   K_P3
        call    ___fsadd
        call    exp_horner
        LOADK   K_P2
        call    ___fsadd
        call    exp_horner
        LOADK   K_P1
        call    ___fsadd
        call    exp_horner
        LOADK   K_P0
        call    ___fsadd
        STORE   XP
        LOADA   XR              ; y = p (r r) + r + 1
        LOADB   XR
        call    ___fsmul
        ATOB
        LOADA   XP
        call    ___fsmul
        movwf   XW
        LOADB   XR
        movf    XW, W
        call    ___fsadd
        LOADK   K_ONE
        call    ___fsadd
        movwf   XW              ; y's exponent plus n
        rlf     STK00, W
        rlf     XW, W
        addwf   XN, W
        btfsc   STATUS, Z
        goto    exp_zero        ; below the normal range
        movwf   XT
        bcf     STK00, 7
        btfsc   XT, 0
        bsf     STK00, 7
        bcf     STATUS, C
        rrf     XT, W           ; (y > 0: no sign)
        return
; a = a * r, keeping W (a's byte 3) across loading b
exp_horner:
        movwf   XW
        LOADB   XR
        movf    XW, W
        goto    ___fsmul
exp_zero:
        clrf    STK00
        clrf    STK01
        clrf    STK02
        retlw   0

        end
