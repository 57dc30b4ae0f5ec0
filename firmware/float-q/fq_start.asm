; fq_start.asm - the start-up of the whole float-q (fq_pic16f877.c), in place of libsdcc's
; __sdcc_gsinit_startup (its idata.c): the same work, the initial values of the .cinit table that
; gplink makes copied into RAM, then main; but with the shared bank's STK00..STK11 for its
; pointers and counts, where libsdcc's takes 13 bytes of banked RAM of its own for the rest of the
; run.  Nothing else runs yet (interrupts are off), so nothing else uses them.
;
; The table (gputils' cinit structure, each byte one `retlw` word, 16-bit values low byte first):
; the number of records, then for each the source (a program address), the destination (a data
; address) and the size in bytes.

        list    p=16f877, r=dec
        #include <p16f877.inc>

        extern  STK00, STK01, STK02, STK03, STK04, STK05, STK06, STK07, STK08, STK09, STK10, STK11
        extern  _cinit, _main
        global  __sdcc_gsinit_startup

fq_start code

; W = the program byte at STK01:STK00 (its retlw), and STK01:STK00 moves on by one.  PCLATH is
; left pointing at the table: the caller selects its own page again.
gs_read:
        movf    STK01, W
        movwf   PCLATH
        movf    STK00, W
        incf    STK00, F
        btfsc   STATUS, Z
        incf    STK01, F
        movwf   PCL

; W = the next table byte, PCLATH this page again
READ    macro
        call    gs_read
        pagesel $
        endm

__sdcc_gsinit_startup:
        movlw   low _cinit
        movwf   STK00
        movlw   high _cinit
        movwf   STK01
        READ
        movwf   STK02           ; records left, STK03:STK02
        READ
        movwf   STK03
gs_record:
        movf    STK02, W
        iorwf   STK03, W
        btfsc   STATUS, Z
        goto    gs_done
        READ
        movwf   STK04           ; source, STK05:STK04
        READ
        movwf   STK05
        READ
        movwf   FSR             ; destination: FSR and IRP
        READ
        bcf     STATUS, IRP
        andlw   0x01
        btfss   STATUS, Z
        bsf     STATUS, IRP
        READ
        movwf   STK06           ; size, STK07:STK06
        READ
        movwf   STK07
        movf    STK00, W        ; the table's place kept in STK11:STK10 while the data is read
        movwf   STK10
        movf    STK01, W
        movwf   STK11
        movf    STK04, W
        movwf   STK00
        movf    STK05, W
        movwf   STK01
gs_byte:
        movf    STK06, W
        iorwf   STK07, W
        btfsc   STATUS, Z
        goto    gs_next
        READ
        movwf   INDF
        incf    FSR, F
        movlw   1
        subwf   STK06, F
        btfss   STATUS, C
        decf    STK07, F
        goto    gs_byte
gs_next:
        movf    STK10, W
        movwf   STK00
        movf    STK11, W
        movwf   STK01
        movlw   1
        subwf   STK02, F
        btfss   STATUS, C
        decf    STK03, F
        goto    gs_record
gs_done:
        pagesel _main
        goto    _main

        end
