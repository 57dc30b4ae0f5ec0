; CCP capture against TMR1 (1:1). RC2 / RC1 are outputs, so the program makes its own edges with port
; writes (datasheet 8.1.1: "If the RC2/CCP1 is configured as an output, a write to the port can cause a
; capture condition"). After each edge `rec` stores CCPRxL, CCPRxH and the CCPxIF bit at FSR (from 0x30)
; and clears the flag: every rising edge (0101), every falling edge (0100), a second capture overwriting
; the first, on CCP1; every rising edge on CCP2. The every-4th / every-16th modes are not here: gpsim
; captures on the first rising edge after the prescaler is cleared (PROVENANCE.md); tests/pic14_board.rs
; checks them against the datasheet.
        list p=16f877, r=dec
        #include <p16f877.inc>
        __config _XT_OSC & _WDT_OFF & _PWRTE_ON & _LVP_OFF & _BODEN_ON
        org 0
        bsf STATUS, RP0
        bcf TRISC, 2
        bcf TRISC, 1
        bcf STATUS, RP0
        clrf PORTC
        movlw 0x30
        movwf FSR
        clrf TMR1H
        clrf TMR1L
        movlw b'00000001'      ; TMR1 on, 1:1, internal clock
        movwf T1CON
        ; every rising edge
        movlw b'00000101'
        movwf CCP1CON
        bcf PIR1, CCP1IF
        bsf PORTC, 2           ; rising: a capture
        call rec1
        bcf PORTC, 2           ; falling: none in this mode
        call rec1
        ; every falling edge
        movlw b'00000100'
        movwf CCP1CON
        bcf PIR1, CCP1IF
        bsf PORTC, 2
        call rec1
        nop
        bcf PORTC, 2
        call rec1
        ; a second rising edge before CCPR1 is read overwrites the first capture
        movlw b'00000101'
        movwf CCP1CON
        bcf PIR1, CCP1IF
        bsf PORTC, 2
        bcf PORTC, 2
        nop
        bsf PORTC, 2
        call rec1
        ; CCP2, every rising edge on RC1
        movlw b'00000101'
        movwf CCP2CON
        bcf PIR2, CCP2IF
        nop
        nop
        bsf PORTC, 1
        movf CCPR2L, w
        movwf INDF
        incf FSR, f
        movf CCPR2H, w
        movwf INDF
        incf FSR, f
        movf PIR2, w
        andlw 0x01
        movwf INDF
        incf FSR, f
done    goto done

rec1    movf CCPR1L, w
        movwf INDF
        incf FSR, f
        movf CCPR1H, w
        movwf INDF
        incf FSR, f
        movf PIR1, w
        andlw 0x04
        movwf INDF
        incf FSR, f
        bcf PIR1, CCP1IF
        return
        end
