; A CCP1 compare match in the same instruction cycle as a TMR2 match: TMR2 resets every 100 cycles
; (PR2 = 99, 1:1), CCP1's special event trigger resets TMR1 at CCPR1 = 101, so the two periods differ
; by one or two cycles and their matches fall together every so often. 200 CCP1 matches are counted
; (and the TMR2 ones beside them); a match lost when both fall in one cycle would make TMR1 roll over
; first, 65,536 cycles later.
        list p=16f877, r=dec
        #include <p16f877.inc>
        __config _XT_OSC & _WDT_OFF & _PWRTE_ON & _LVP_OFF & _BODEN_ON
        cblock 0x20
          m_ccp, m_tmr2, t1l_at, t1_rolled
        endc
        org 0
        bsf STATUS, RP0
        movlw 99
        movwf PR2
        bcf STATUS, RP0
        clrf m_ccp
        clrf m_tmr2
        clrf TMR1H
        clrf TMR1L
        movlw 101
        movwf CCPR1L
        clrf CCPR1H
        movlw b'00001011'      ; CCP1: special event trigger
        movwf CCP1CON
        movlw b'00000100'      ; TMR2 on, 1:1
        movwf T2CON
        movlw b'00000001'      ; TMR1 on, 1:1, internal clock
        movwf T1CON
wait    btfss PIR1, TMR2IF
        goto ccp
        bcf PIR1, TMR2IF
        incf m_tmr2, f
ccp     btfss PIR1, CCP1IF
        goto wait
        bcf PIR1, CCP1IF
        movf TMR1L, w
        movwf t1l_at
        incf m_ccp, f
        movlw 200
        subwf m_ccp, w
        btfss STATUS, Z
        goto wait
        movf PIR1, w           ; TMR1IF (bit 0) set only if TMR1 rolled over
        andlw 1
        movwf t1_rolled
done    goto done
        end
