//! The PIC16F877 board with hand-assembled programs: watchdog reset and wake-up per the configuration
//! word, SLEEP, the stack budget through the board, pins with cycle stamps, USART receive overrun, the
//! EEPROM unlock sequence.

use tether_emulator::EmuError;
use tether_emulator::pic14::regs::status::{PD, TO};
use tether_emulator::pic14::{CoreError, Pic16f877, Port, RunStop};

const fn movlw(k: u8) -> u16 {
    0x3000 | k as u16
}
const fn movwf(f: u16) -> u16 {
    0x0080 | (f & 0x7F)
}
const fn bsf(f: u16, b: u16) -> u16 {
    0x1400 | (b << 7) | (f & 0x7F)
}
const fn bcf(f: u16, b: u16) -> u16 {
    0x1000 | (b << 7) | (f & 0x7F)
}
const fn goto(k: u16) -> u16 {
    0x2800 | k
}
const fn call(k: u16) -> u16 {
    0x2000 | k
}
const fn clrf(f: u16) -> u16 {
    0x0180 | (f & 0x7F)
}
const SLEEP: u16 = 0x0063;
const CLRWDT: u16 = 0x0064;
const STATUS: u16 = 0x03;
const RP0: u16 = 5;
/// XT, WDT on, PWRT on, BOR on, LVP off.
const CONFIG_WDT_ON: u16 = 0x3F75;
const CONFIG_WDT_OFF: u16 = 0x3F71;
/// 18 ms nominal x 128 (OPTION_REG resets to 0xFF: prescaler on the WDT at 1:128), at 1 us a cycle.
const WDT_AT_RESET: u64 = 18_000 * 128;

fn board(words: &[u16], config: u16) -> Pic16f877 {
    let mut b = Pic16f877::new();
    b.load_flash(words).unwrap();
    b.set_config(config);
    b
}

#[test]
fn watchdog_resets_a_stuck_program_per_the_config_word() {
    let mut b = board(&[goto(0)], CONFIG_WDT_ON);
    assert_eq!(b.run_until(10 * WDT_AT_RESET).unwrap(), RunStop::WatchdogReset);
    assert_eq!(b.cycles(), WDT_AT_RESET);
    assert_eq!(b.cpu().status & (TO | PD), PD, "WDT reset: TO = 0, PD = 1");
    assert_eq!(b.watchdog_resets(), 1);
    // With the watchdog off in the configuration word nothing happens.
    let mut b = board(&[goto(0)], CONFIG_WDT_OFF);
    assert_eq!(b.run_until(3 * WDT_AT_RESET).unwrap(), RunStop::CycleLimit);
    // CLRWDT in the loop keeps it from firing.
    let mut b = board(&[CLRWDT, goto(0)], CONFIG_WDT_ON);
    assert_eq!(b.run_until(3 * WDT_AT_RESET).unwrap(), RunStop::CycleLimit);
    assert_eq!(b.watchdog_resets(), 0);
}

#[test]
fn watchdog_wakes_a_sleeping_core_which_goes_on_after_sleep() {
    let mut b = board(&[SLEEP, movlw(0x42), goto(2)], CONFIG_WDT_ON);
    assert_eq!(b.run_until(WDT_AT_RESET + 10).unwrap(), RunStop::CycleLimit);
    assert_eq!(b.cpu().w, 0x42);
    assert_eq!(b.cpu().status & (TO | PD), 0, "WDT wake-up: TO = 0, PD = 0");
    assert_eq!(b.watchdog_resets(), 0);
    // Asleep with no watchdog and nothing enabled: only the outside could wake it.
    let mut b = board(&[SLEEP, goto(1)], CONFIG_WDT_OFF);
    assert_eq!(b.run_until(u64::MAX).unwrap(), RunStop::Asleep);
    assert_eq!(b.cycles(), 1);
}

#[test]
fn stack_overflow_is_counted_or_stops_the_run() {
    // 9 nested CALLs: word i calls word i + 1; word 9 loops.
    let mut words: Vec<u16> = (1..=9).map(call).collect();
    words.push(goto(9));
    let mut b = board(&words, CONFIG_WDT_OFF);
    b.run_until(100).unwrap();
    let r = b.stack_report();
    assert_eq!((r.peak_depth, r.overflows), (8, 1));
    let mut b = board(&words, CONFIG_WDT_OFF);
    b.cpu_mut().stop_on_stack_overflow = true;
    assert_eq!(b.run_until(100), Err(EmuError::Pic14(CoreError::StackOverflow { pc: 8 })));
}

#[test]
fn port_writes_are_pin_changes_with_cycle_stamps_and_inputs_come_from_outside() {
    // bank 1: TRISB = 0, ADCON1 = 6 (PORTA digital); bank 0: PORTB = 0x05, then PORTB = 0x04.
    let words = [
        bsf(STATUS, RP0),
        clrf(0x86),
        movlw(6),
        movwf(0x9F),
        bcf(STATUS, RP0),
        movlw(0x05),
        movwf(0x06),
        movlw(0x04),
        movwf(0x06),
        0x0805, // MOVF PORTA, W
        goto(10),
    ];
    let mut b = board(&words, CONFIG_WDT_OFF);
    b.set_pin(Port::A, 1, true).unwrap();
    b.run_until(12).unwrap();
    let changes: Vec<_> = b.pin_changes().map(|c| (c.cycle, c.port, c.bit, c.high)).collect();
    assert_eq!(changes, vec![(6, Port::B, 0, true), (6, Port::B, 2, true), (8, Port::B, 0, false)]);
    assert_eq!(b.cpu().w, 0x02, "RA1 driven high from outside");
    assert!(b.pin_level(Port::B, 2).unwrap());
    assert_eq!(b.set_pin(Port::E, 3, true), Err(EmuError::NoSuchPicPin { port: Port::E, bit: 3 }));
}

#[test]
fn analog_pins_read_zero_until_adcon1_makes_them_digital() {
    let mut b = board(&[0x0805, goto(1)], CONFIG_WDT_OFF); // MOVF PORTA, W
    b.set_pin(Port::A, 0, true).unwrap();
    b.run_until(2).unwrap();
    assert_eq!(b.cpu().w, 0, "ADCON1 = 0 at reset: RA0 is analog and reads 0");
}

#[test]
fn usart_receive_fifo_is_two_deep_and_overrun_sets_oerr() {
    // RCSTA = SPEN | CREN; SPBRG = 12, BRGH = 1 in bank 1; then loop.
    let words = [bsf(STATUS, RP0), movlw(12), movwf(0x99), movlw(0x04), movwf(0x98), bcf(STATUS, RP0), movlw(0x90), movwf(0x18), goto(8)];
    let mut b = board(&words, CONFIG_WDT_OFF);
    b.run_until(10).unwrap();
    b.push_uart_input(b"abc");
    b.run_for(3 * 520 + 10).unwrap();
    assert_eq!(b.register(0x18) & 0x02, 0x02, "OERR");
    assert_eq!(b.register(0x0C) & 0x20, 0x20, "RCIF");
    assert_eq!(b.uart_dropped().2, 1);
}

#[test]
fn eeprom_write_needs_the_unlock_sequence() {
    // Bank 3 (RP1 = 1, RP0 = 1): EECON1 = WREN | WR without 0x55 / 0xAA: refused.
    let words = [bsf(STATUS, 6), bsf(STATUS, RP0), movlw(0x06), movwf(0x18C), goto(4)];
    let mut b = board(&words, CONFIG_WDT_OFF);
    b.run_until(10_000).unwrap();
    assert_eq!(b.eeprom_writes(), 0);
    assert_eq!(b.io().eeprom.refused_writes, 1);
    assert_eq!(b.register(0x18C) & 0x02, 0, "WR not set");
    assert!(b.load_eeprom(&[0; 257]).is_err());
}

#[test]
fn adc_converts_the_outside_voltage_in_12_tad() {
    // ADCON1 = 0x80 (right-justified, all analog); ADCON0 = FOSC/8 | AN1 | ADON; BSF ADCON0, GO; loop.
    let words = [bsf(STATUS, RP0), movlw(0x80), movwf(0x9F), bcf(STATUS, RP0), movlw(0x49), movwf(0x1F), bsf(0x1F, 2), goto(7)];
    let mut b = board(&words, CONFIG_WDT_OFF);
    b.set_adc_voltage(1, 2.5).unwrap();
    b.run_until(7).unwrap();
    assert_eq!(b.register(0x1F) & 0x04, 0x04, "GO set: converting");
    // 12 TAD of 8 TOSC = 96 TOSC = 24 instruction cycles after the BSF at cycle 6.
    b.run_until(6 + 24).unwrap();
    assert_eq!(b.register(0x1F) & 0x04, 0, "done");
    assert_eq!(b.register(0x0C) & 0x40, 0x40, "ADIF");
    let result = u16::from(b.register(0x1E)) << 8 | u16::from(b.register(0x9E));
    assert_eq!(result, 512, "2.5 V of 5 V");
    assert_eq!(b.set_adc_voltage(8, 1.0), Err(EmuError::NoSuchPicAdcChannel { channel: 8 }));
    assert!(matches!(b.set_adc_voltage(0, f64::NAN), Err(EmuError::BadVoltage { .. })));
}

#[test]
fn an_eeprom_write_wakes_the_core_from_sleep_through_eeif_with_gie_off() {
    // Bank 3: EECON1 = WREN; 0x55, 0xAA to EECON2; BSF EECON1, WR; bank 0: PIE2.EEIE via bank 1,
    // INTCON.PEIE (GIE off); SLEEP; MOVLW 0x77; loop.
    let words = [
        bsf(STATUS, RP0),
        movlw(0x10),
        movwf(0x8D), // PIE2 = EEIE
        movlw(0x40),
        movwf(0x8B), // INTCON = PEIE
        bsf(STATUS, 6), // bank 3
        movlw(0x04),
        movwf(0x18C), // EECON1 = WREN
        movlw(0x55),
        movwf(0x18D),
        movlw(0xAA),
        movwf(0x18D),
        bsf(0x18C, 1), // WR at cycle 12
        SLEEP,
        movlw(0x77),
        goto(15),
    ];
    let mut b = board(&words, CONFIG_WDT_OFF);
    assert_eq!(b.run_until(100_000).unwrap(), RunStop::CycleLimit);
    assert_eq!(b.eeprom_writes(), 1);
    assert_eq!(b.cpu().w, 0x77, "woke and ran on after SLEEP (GIE off: no vector)");
    assert_eq!(b.cpu().status & (TO | PD), TO, "woken by an interrupt flag: PD stays 0, TO 1");
    assert_eq!(b.cpu().stack_report().depth, 0);
    // The write took 4 ms = 4,000 cycles from the BSF WR at cycle 12, and the sleep skipped to it.
    let mut b = board(&words, CONFIG_WDT_OFF);
    b.run_until(12 + 4_000).unwrap();
    assert_eq!(b.cpu().w, 0xAA, "still asleep just before the write ends");
    b.run_until(12 + 4_000 + 3).unwrap();
    assert_eq!(b.cpu().w, 0x77);
}

#[test]
fn rb0_int_edge_and_rb_port_change_raise_their_interrupts() {
    // 0: GOTO 5; 4: ISR: GOTO 4 (GIE stays clear, INTF stays set); 5: main: INTCON = GIE | INTE; 7: loop.
    let words = [goto(5), 0, 0, 0, goto(4), movlw(0x90), movwf(0x0B), goto(7)];
    let mut b = board(&words, CONFIG_WDT_OFF);
    b.run_until(20).unwrap();
    assert_eq!(b.cpu().w, 0x90);
    // OPTION_REG.INTEDG is 1 after reset: a falling edge does nothing, a rising one sets INTF.
    b.set_pin(Port::B, 0, false).unwrap();
    b.run_until(30).unwrap();
    assert_eq!(b.register(0x0B) & 0x02, 0);
    b.set_pin(Port::B, 0, true).unwrap();
    b.run_until(40).unwrap();
    assert_eq!(b.register(0x0B) & 0x02, 0x02, "INTF");
    assert_eq!((b.stack_report().depth, b.cpu().pc), (1, 4), "the interrupt was taken");
    // A change on RB4..RB7 (inputs) sets RBIF; RB1..RB3 do not.
    b.set_pin(Port::B, 2, true).unwrap();
    assert_eq!(b.register(0x0B) & 0x01, 0);
    b.set_pin(Port::B, 6, true).unwrap();
    assert_eq!(b.register(0x0B) & 0x01, 0x01, "RBIF");
}

#[test]
fn ccp1_pwm_drives_rc2_from_tmr2_period_and_duty() {
    // Bank 1: PR2 = 99, TRISC = 0; bank 0: CCPR1L = 50 (duty 200 TOSC = 50 cycles), CCP1CON = PWM,
    // T2CON = TMR2ON (prescale 1); loop.
    let words = [
        bsf(STATUS, RP0),
        movlw(99),
        movwf(0x92),
        clrf(0x87),
        bcf(STATUS, RP0),
        movlw(50),
        movwf(0x15),
        movlw(0x0C),
        movwf(0x17),
        movlw(0x04),
        movwf(0x12), // T2CON written at cycle 10: TMR2 counts from 0, resets 100 cycles later
        goto(11),
    ];
    let mut b = board(&words, CONFIG_WDT_OFF);
    b.run_until(10 + 3 * 100 + 1).unwrap();
    let edges: Vec<(u64, bool)> =
        b.pin_changes().filter(|c| c.port == Port::C && c.bit == 2).map(|c| (c.cycle, c.high)).collect();
    assert_eq!(edges, vec![(110, true), (160, false), (210, true), (260, false), (310, true)]);
    assert_eq!(b.register(0x16), 50, "duty latched into CCPR1H");
}

/// TMR1 on at 1:1 (T1CON 0x10), CCP1CON (0x17) = `mode`, CCP2CON (0x1D) = every rising edge, then spin;
/// RC2 and RC1 stay inputs (TRISC resets to all ones), so the edges come from outside.
fn capture_board(mode: u8) -> Pic16f877 {
    board(&[movlw(0x01), movwf(0x10), movlw(mode), movwf(0x17), movlw(0x05), movwf(0x1D), goto(6)], CONFIG_WDT_OFF)
}

fn tmr1(b: &Pic16f877) -> u16 {
    u16::from_le_bytes([b.register(0x0E), b.register(0x0F)])
}

/// Drives `edges` pulses on RC2 (high at k * 100, low at k * 100 + 50); returns after each edge of the
/// mode's kind TMR1's count at that edge and what CCPR1 holds then.
fn pulse_rc2(b: &mut Pic16f877, edges: u64, falling: bool) -> Vec<(u16, u16)> {
    let mut seen = Vec::new();
    for k in 1..=edges {
        for (at, high) in [(k * 100, true), (k * 100 + 50, false)] {
            b.run_until(at).unwrap();
            let t = tmr1(b);
            b.set_pin(Port::C, 2, high).unwrap();
            if high != falling {
                seen.push((t, b.io().ccp[0].ccpr()));
            }
        }
    }
    seen
}

#[test]
fn ccp_capture_latches_tmr1_on_rc2_edges_every_edge_or_every_4th_or_16th_rising() {
    // Every rising edge (0101) and every falling edge (0100): each one captures, and sets CCP1IF.
    for (mode, falling) in [(0x05, false), (0x04, true)] {
        let mut b = capture_board(mode);
        for (t, ccpr) in pulse_rc2(&mut b, 5, falling) {
            assert_eq!(ccpr, t, "mode {mode:04b}: CCPR1 is TMR1 at the edge");
            assert!(t > 0);
        }
        assert_ne!(b.io().pir1 & 0x04, 0, "CCP1IF");
    }
    // Every 4th / 16th rising edge: the prescaler starts cleared, so the 4th (16th) edge is the first
    // capture; the edges between leave CCPR1 and CCP1IF alone.
    for (mode, every) in [(0x06, 4usize), (0x07, 16)] {
        let mut b = capture_board(mode);
        let seen = pulse_rc2(&mut b, 2 * every as u64, false);
        for (i, &(t, ccpr)) in seen.iter().enumerate() {
            let n = i + 1;
            let want = if n < every { 0 } else { seen[(n / every) * every - 1].0 };
            assert_eq!(ccpr, want, "mode {mode:04b}, rising edge {n}: TMR1 {t}");
        }
        assert_ne!(b.io().pir1 & 0x04, 0, "CCP1IF");
        let mut b = capture_board(mode);
        pulse_rc2(&mut b, every as u64 - 1, false);
        assert_eq!(b.io().pir1 & 0x04, 0, "no CCP1IF before the {every}th edge");
    }
}

#[test]
fn ccp2_captures_on_rc1_and_leaving_capture_mode_clears_the_prescaler() {
    let mut b = capture_board(0x06);
    b.run_until(100).unwrap();
    let t = tmr1(&b);
    b.set_pin(Port::C, 1, true).unwrap();
    assert_eq!(b.io().ccp[1].ccpr(), t, "CCPR2 is TMR1 at the RC1 edge");
    assert_ne!(b.io().pir2 & 0x01, 0, "CCP2IF");

    // CCP1 every 4th rising edge; when RB0 goes high the program turns CCP1 off and on again
    // (`clrf CCP1CON`, `movlw 6`, `movwf CCP1CON`), which clears the prescaler (8.1.4).
    const PORTB: u16 = 0x06;
    const BTFSS_RB0: u16 = 0x1C00 | PORTB;
    let words = [
        movlw(0x01), movwf(0x10), movlw(0x06), movwf(0x17), // TMR1 on; CCP1 every 4th rising edge
        BTFSS_RB0, goto(4),                                 // wait for RB0
        clrf(0x17), movlw(0x06), movwf(0x17), goto(9),      // CCP1 off and on again; spin
    ];
    let mut b = board(&words, CONFIG_WDT_OFF);
    pulse_rc2(&mut b, 3, false);
    b.run_until(1_000).unwrap();
    b.set_pin(Port::B, 0, true).unwrap();
    b.run_until(1_020).unwrap();
    assert_eq!(b.cpu().pc, 9, "the program has rewritten CCP1CON");
    // Three more edges after the restart: 6 in all, but only 3 since the prescaler cleared.
    let mut later = Vec::new();
    for k in 11..=14 {
        b.run_until(k * 100).unwrap();
        let t = tmr1(&b);
        b.set_pin(Port::C, 2, true).unwrap();
        later.push((t, b.io().ccp[0].ccpr()));
        b.run_until(k * 100 + 50).unwrap();
        b.set_pin(Port::C, 2, false).unwrap();
    }
    assert_eq!(later[..3].iter().map(|&(_, c)| c).collect::<Vec<_>>(), [0, 0, 0], "no capture at edges 4..6");
    assert_eq!(later[3].1, later[3].0, "the 4th edge after the restart captures");
}

const fn movf_w(f: u16) -> u16 {
    0x0800 | (f & 0x7F)
}
const fn incf_f(f: u16) -> u16 {
    0x0A80 | (f & 0x7F)
}
const fn btfss(f: u16, b: u16) -> u16 {
    0x1C00 | (b << 7) | (f & 0x7F)
}
const RCSTA: u16 = 0x18;
const RCREG: u16 = 0x1A;
const PIR1: u16 = 0x0C;
const FSR: u16 = 0x04;
const INDF: u16 = 0x00;
/// 19200 baud at 4 MHz (SPBRG 12, BRGH 1): 52 cycles a bit, 520 a frame.
const FRAME: u64 = 520;

/// USART at 19200 baud receiving (SPBRG 12, BRGH 1, RCSTA = SPEN | CREN), FSR = 0x40: words 0..=9.
const USART_SETUP: [u16; 10] =
    [bsf(STATUS, RP0), movlw(12), movwf(0x99), movlw(0x04), movwf(0x98), bcf(STATUS, RP0), movlw(0x90), movwf(RCSTA), movlw(0x40), movwf(FSR)];

/// From word `at`: wait for RCIF, store RCSTA then RCREG at FSR (two bytes a byte received), forever.
fn receive_loop(at: u16) -> [u16; 9] {
    [btfss(PIR1, 5), goto(at), movf_w(RCSTA), movwf(INDF), incf_f(FSR), movf_w(RCREG), movwf(INDF), incf_f(FSR), goto(at)]
}

#[test]
fn usart_ferr_is_buffered_with_its_byte_and_read_before_rcreg() {
    let mut words = USART_SETUP.to_vec();
    words.extend(receive_loop(10));
    let mut b = board(&words, CONFIG_WDT_OFF);
    b.run_until(20).unwrap();
    b.push_uart_input(b"a");
    b.push_uart_framing_error(b'b');
    b.push_uart_input(b"c");
    b.run_for(3 * FRAME + 100).unwrap();
    let got: Vec<u8> = (0x40..0x46).map(|a| b.register(a)).collect();
    // RCSTA as read before each RCREG: FERR (bit 2) only while the bad byte is at the head.
    assert_eq!(got, [0x90, b'a', 0x94, b'b', 0x90, b'c']);
    assert_eq!(b.register(RCSTA) & 0x04, 0, "FERR clears once the bad byte is read");
    assert_eq!(b.uart_dropped(), (0, 0, 0));
}

#[test]
fn usart_overrun_keeps_the_fifo_inhibits_reception_until_cren_is_cleared() {
    // Wait for RB0, then: RCSTA, RCREG, RCREG, RCSTA stored at FSR; CREN cleared and set; RCSTA stored;
    // then the receive loop.
    const PORTB: u16 = 0x06;
    let mut words = USART_SETUP.to_vec();
    words.extend([btfss(PORTB, 0), goto(10)]);
    for f in [RCSTA, RCREG, RCREG, RCSTA] {
        words.extend([movf_w(f), movwf(INDF), incf_f(FSR)]);
    }
    words.extend([bcf(RCSTA, 4), bsf(RCSTA, 4), movf_w(RCSTA), movwf(INDF), incf_f(FSR)]);
    let at = words.len() as u16;
    words.extend(receive_loop(at));
    let mut b = board(&words, CONFIG_WDT_OFF);
    b.run_until(20).unwrap();
    b.push_uart_input(b"abc");
    b.run_for(3 * FRAME + 100).unwrap();
    assert_eq!(b.register(RCSTA), 0x92, "OERR on the 3rd byte");
    assert_eq!(b.uart_dropped().2, 1, "the 3rd byte is lost");
    b.set_pin(Port::B, 0, true).unwrap();
    b.run_for(100).unwrap();
    b.push_uart_input(b"d");
    b.run_for(FRAME + 100).unwrap();
    let got: Vec<u8> = (0x40..0x48).map(|a| b.register(a)).collect();
    // OERR with both FIFO bytes readable; clearing CREN clears OERR; then reception goes on.
    assert_eq!(got, [0x92, b'a', b'b', 0x92, 0x90, 0x90, b'd', 0]);
}

#[test]
fn a_program_memory_read_fills_eedath_eedata_and_ignores_the_next_two_instructions() {
    // Bank 2: EEADR = 10 (EEADRH stays 0); bank 3: EEPGD, RD; then two INCFs the read makes the core
    // ignore (datasheet 4.5), one it runs, and a spin; the word at 10 is data.
    let words = [
        bsf(STATUS, 6), movlw(10), movwf(0x10D), bsf(STATUS, RP0), bsf(0x18C, 7), bsf(0x18C, 0),
        incf_f(0x70), incf_f(0x70), incf_f(0x71), goto(9), 0x1234,
    ];
    let mut b = board(&words, CONFIG_WDT_OFF);
    assert_eq!(b.run_until_pc(9, 100).unwrap(), RunStop::PcReached);
    assert_eq!((b.register(0x10C), b.register(0x10E)), (0x34, 0x12), "EEDATA, EEDATH");
    assert_eq!((b.register(0x70), b.register(0x71)), (0, 1), "the two instructions after RD are ignored");
    assert_eq!(b.cycles(), 9, "6 instructions, 2 ignored cycles, 1 instruction");
}

#[test]
fn pcon_says_power_on_until_the_firmware_sets_por() {
    // PCON (0x8E) is in bank 1.
    const PCON: u16 = 0x8E;
    let mut pic = board(&[bsf(STATUS, RP0), movlw(0x03), movwf(PCON), goto(3)], CONFIG_WDT_OFF);
    // Register 2-8: POR reads 0 after a power-on reset ("must be set in software").
    assert_eq!(pic.register(PCON) & 0x02, 0, "POR clear after power-on");
    pic.run_until(10).expect("runs");
    assert_eq!(pic.register(PCON) & 0x03, 0x03, "set by the firmware");
    // `reset` is a power cycle: POR clear again, so firmware can tell a power-on from a restart.
    pic.reset();
    assert_eq!(pic.register(PCON) & 0x02, 0, "POR clear after the power cycle");
}

#[test]
fn fill_ram_sets_every_general_purpose_byte() {
    let mut pic = board(&[goto(0)], CONFIG_WDT_OFF);
    pic.fill_ram(0xA5);
    for addr in [0x20u16, 0x6F, 0x70, 0x7F, 0xA0, 0xEF, 0x110, 0x16F, 0x190, 0x1EF] {
        assert_eq!(pic.register(addr), 0xA5, "{addr:#x}");
    }
    // The shared area is the same bytes from every bank.
    assert_eq!(pic.register(0xF0), 0xA5);
    pic.reset();
    assert_eq!(pic.register(0x20), 0, "a power cycle clears it again");
}

#[test]
fn a_compare_match_in_the_same_cycle_as_a_tmr2_match_is_not_lost() {
    // PR2 = 99 (TMR2 resets every 100 cycles from its first at 111), CCPR1 = 102 with the special event
    // trigger and TMR1 started at cycle 9: the first match falls on 111 too, the later ones every 102
    // cycles. Once, TMR2's event rescheduled the match still due in its cycle a whole roll-over on.
    let words = [
        bsf(STATUS, RP0),
        movlw(99),
        movwf(0x92),
        bcf(STATUS, RP0),
        movlw(102),
        movwf(0x15),
        movlw(0x0B),
        movwf(0x17),
        movlw(0x01),
        movwf(0x10),
        movlw(0x04),
        movwf(0x12),
        goto(12),
    ];
    let mut b = board(&words, CONFIG_WDT_OFF);
    const PIR1: u16 = 0x0C;
    const CCP1IF: u8 = 1 << 2;
    const TMR2IF: u8 = 1 << 1;
    let mut first = [None, None];
    for cycle in 1..=400 {
        b.run_until(cycle).unwrap();
        let pir1 = b.register(PIR1);
        for (k, flag) in [CCP1IF, TMR2IF].into_iter().enumerate() {
            if pir1 & flag != 0 && first[k].is_none() {
                first[k] = Some(b.cycles());
            }
        }
    }
    assert_eq!(first[0], first[1], "the first compare match and TMR2 match share a cycle");
    assert!(first[0].is_some(), "CCP1 matched");
    assert!(tmr1(&b) < 102, "TMR1 restarts at each match, it never runs past CCPR1: {}", tmr1(&b));
}
