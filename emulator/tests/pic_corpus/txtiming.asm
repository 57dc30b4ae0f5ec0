; USART transmit timing: two bytes back to back at 19200 baud (SPBRG 12, BRGH 1, 52 cycles a bit),
; the second written 3 cycles after the first has moved straight into the empty TSR, so it waits in
; TXREG. 1100 NOPs (one instruction a cycle) cover both frames, so a step-by-step log of TXSTA.TRMT,
; PIR1.TXIF and RC6 (PORTC) sees every change to the cycle (tests/pic_usart_timing.rs); then the
; program checks TRMT (the second frame has left the shift register). What the datasheet says and
; where gpsim 0.31 departs from it: PROVENANCE.md.
        list p=16f877, r=dec
        #include <p16f877.inc>
        __config _XT_OSC & _WDT_OFF & _PWRTE_ON & _LVP_OFF & _BODEN_ON
        org 0
        bsf STATUS, RP0
        movlw 12
        movwf SPBRG             ; cycle 2: the BRG restarts
        movlw (1 << TXEN) | (1 << BRGH)
        movwf TXSTA
        bcf STATUS, RP0
        bsf RCSTA, SPEN         ; cycle 6: TXIF rises, RC6 goes high (idle)
        movlw 0x55
        movwf TXREG             ; cycle 8: straight into the TSR (TRMT falls)
        movlw 0x0F
        nop
        movwf TXREG             ; cycle 11: waits in TXREG (TXIF falls)
        fill (nop), 1100
        bsf STATUS, RP0
trmt    btfss TXSTA, TRMT
        goto trmt
        bcf STATUS, RP0
done    goto done
        end
