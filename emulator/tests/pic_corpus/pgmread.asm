; Program-memory reads through EECON1.EEPGD (datasheet 4.5, Example 4-3): EEADRH:EEADR = the word
; address, EEPGD and RD set, two NOPs (the two instructions after RD are ignored while the word is read;
; gpsim executes them, so NOPs keep both the same), then EEDATH:EEDATA hold the 14-bit word. Reads a
; 4-word table at 0x123, the last word of memory (0x1FFF) and erased memory (0x3FFF), stored low byte
; first from 0x70 (the shared area, reachable from bank 2 and 3), and counts the reads.
        list p=16f877, r=dec
        #include <p16f877.inc>
        __config _XT_OSC & _WDT_OFF & _PWRTE_ON & _LVP_OFF & _BODEN_ON
        cblock 0x7E
          n, reads
        endc
        org 0
        clrf reads
        movlw 0x70
        movwf FSR
        bsf STATUS, RP1        ; bank 2: EEADR, EEADRH, EEDATA, EEDATH
        movlw high table
        movwf EEADRH
        movlw low table
        movwf EEADR
        movlw 4
        movwf n
next    call read
        incf EEADR, f
        decfsz n, f
        goto next
        movlw 0x1F
        movwf EEADRH
        movlw 0xFF
        movwf EEADR
        call read
        movlw 0x10
        movwf EEADRH
        clrf EEADR
        call read
        bcf STATUS, RP1
done    goto done

read    bsf STATUS, RP0        ; bank 3: EECON1
        bsf EECON1, EEPGD
        bsf EECON1, RD
        nop
        nop
        bcf STATUS, RP0        ; bank 2
        movf EEDATA, w
        movwf INDF
        incf FSR, f
        movf EEDATH, w
        movwf INDF
        incf FSR, f
        incf reads, f
        return

        org 0x123
table   dw 0x3ABC, 0x1234, 0x0001, 0x2A55
        org 0x1FFF
        dw 0x2ACE
        end
