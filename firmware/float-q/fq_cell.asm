; fq_cell.asm - a cell of fq_learn.c's float table read and written by its byte address: what the
; C takes from sdcc's pic14 port instead is a call of __muluchar per access (a float index scaled
; by 4), 7 bytes of RAM for it and 8 more for the temporaries of a C accessor, all of them the
; deepest of the learning step's, which decide the size of the program's temporaries.
;
;   float fq_cell(uint8_t a, uint8_t s)          Q(s, a); a in W, s in STK00; the float returned
;                                                as sdcc returns one (byte 3 in W, 2..0 in STK00..02)
;   void fq_put(float v, uint8_t a, uint8_t s)   Q(s, a) = v; v's bytes 3..0 in W, STK00..STK02,
;                                                a in STK03, s in STK04 (STK07 used: free then)
; An action above 2 is taken as 2 (as fq_learn.c's C form).  Each row lies in one bank, so the low
; byte of a cell's address never carries.

        list    p=16f877, r=dec
        #include <p16f877.inc>

        extern  STK00, STK01, STK02, STK03, STK04, STK05, STK06, STK07
        extern  _fq_q0, _fq_q1, _fq_q2
        global  _fq_cell, _fq_put

fq_cell code

; FSR and IRP at Q(s, a) for a in W, s in STK06 (STK05 used)
row_at:
        xorlw   0
        btfsc   STATUS, Z
        goto    at0
        xorlw   1
        btfsc   STATUS, Z
        goto    at1
        movlw   high _fq_q2
        movwf   STK05
        movlw   low _fq_q2
        goto    at_s
at1:
        movlw   high _fq_q1
        movwf   STK05
        movlw   low _fq_q1
        goto    at_s
at0:
        movlw   high _fq_q0
        movwf   STK05
        movlw   low _fq_q0
at_s:
        movwf   FSR
        bcf     STATUS, C
        rlf     STK06, F
        bcf     STATUS, C
        rlf     STK06, W        ; 4 s
        addwf   FSR, F
        bcf     STATUS, IRP
        btfsc   STK05, 0
        bsf     STATUS, IRP
        return

_fq_cell:
        movwf   STK04           ; a
        movf    STK00, W
        movwf   STK06           ; s
        movf    STK04, W
        call    row_at
        movf    INDF, W
        movwf   STK02
        incf    FSR, F
        movf    INDF, W
        movwf   STK01
        incf    FSR, F
        movf    INDF, W
        movwf   STK00
        incf    FSR, F
        movf    INDF, W
        return

_fq_put:
        movwf   STK07           ; v's byte 3 (row_at uses STK05 and STK06)
        movf    STK04, W
        movwf   STK06           ; s
        movf    STK03, W
        call    row_at
        movf    STK02, W
        movwf   INDF
        incf    FSR, F
        movf    STK01, W
        movwf   INDF
        incf    FSR, F
        movf    STK00, W
        movwf   INDF
        incf    FSR, F
        movf    STK07, W
        movwf   INDF
        return

        end
