//! The PIC16F877's register file beyond the core's own registers: general-purpose RAM with the
//! datasheet's mirroring, the special function registers of the peripherals, INTCON and the interrupt
//! lines, and the scheduler that times the peripherals. Implements the core's [`Bus`].
//!
//! Register file map (datasheet Figure 2-3): GPRs at 0x20..0x7F (bank 0), 0xA0..0xEF (bank 1),
//! 0x110..0x16F (bank 2), 0x190..0x1EF (bank 3), 368 bytes, with 0x70..0x7F "accesses 70h-7Fh" in
//! banks 1..3; INTCON in every bank; TMR0 / PORTB of bank 0 again in bank 2; OPTION_REG / TRISB of
//! bank 1 again in bank 3. Unimplemented locations read as 0.
//!
//! Modelled: the ports, TMR0 with its prescaler, TMR1 (internal clock), TMR2 with PR2 and its
//! postscaler, the watchdog, the USART (asynchronous), the data EEPROM, the analog / digital pin
//! selection of ADCON1, the A/D converter, CCP1 / CCP2 in PWM, compare and capture modes. The SSP and
//! the parallel slave port are not yet: their registers hold what is written and nothing counts,
//! converts or raises a flag.

use crate::pic14::bus::Bus;
use crate::pic14::peripherals::adc::Adc;
use crate::pic14::peripherals::ccp::{Ccp, ccpcon};
use crate::pic14::peripherals::eeprom::Eeprom;
use crate::pic14::peripherals::gpio::{Gpio, Port, PortState};
use crate::pic14::peripherals::timer0::Timer0;
use crate::pic14::peripherals::timer1::Timer1;
use crate::pic14::peripherals::timer2::Timer2;
use crate::pic14::peripherals::usart::Usart;
use crate::pic14::peripherals::watchdog::Watchdog;
use crate::pic14::regs::*;
use crate::scheduler::Scheduler;

/// Scheduler slot: TMR0 roll-over.
const SLOT_TMR0: usize = 0;
/// Scheduler slot: watchdog time-out.
const SLOT_WDT: usize = 1;
/// Scheduler slot: USART transmit shift register done.
const SLOT_TX: usize = 2;
/// Scheduler slot: USART byte received.
const SLOT_RX: usize = 3;
/// Scheduler slot: EEPROM write done.
const SLOT_EE: usize = 4;
/// Scheduler slot: TMR1 roll-over.
const SLOT_TMR1: usize = 5;
/// Scheduler slot: TMR2 match with PR2.
const SLOT_TMR2: usize = 6;
/// Scheduler slot: A/D conversion done.
const SLOT_ADC: usize = 7;
/// Scheduler slot: CCP1's PWM output falls.
const SLOT_CCP1: usize = 8;
/// Scheduler slot: CCP2's PWM output falls.
const SLOT_CCP2: usize = 9;
/// PCON after a power-on reset: POR (bit 1) clear, BOR (bit 0) set.
const PCON_AFTER_POWER_ON: u8 = 0x01;
/// Scheduler slot: CCP1's compare match.
const SLOT_CMP1: usize = 10;
/// Scheduler slot: CCP2's compare match.
const SLOT_CMP2: usize = 11;
/// Scheduler slot: a program-memory read (EECON1.RD with EEPGD) ends the core's batch, so the board
/// performs it before the next instruction.
const SLOT_PGM_READ: usize = 12;
/// Number of slots.
const SLOTS: usize = 13;
/// CCP1's pin, RC2.
const CCP1_PIN: u8 = 1 << 2;
/// CCP2's pin, RC1.
const CCP2_PIN: u8 = 1 << 1;
/// RC6: the USART's TX pin.
const TX_PIN: u8 = 1 << 6;
/// CCPR1L.
const CCPR1L: u16 = 0x015;
/// CCPR1H.
const CCPR1H: u16 = 0x016;
/// CCP1CON.
const CCP1CON: u16 = 0x017;
/// CCPR2L.
const CCPR2L: u16 = 0x01B;
/// CCPR2H.
const CCPR2H: u16 = 0x01C;
/// CCP2CON.
const CCP2CON: u16 = 0x01D;

/// Marks a [`Io::map`] entry as general-purpose RAM.
const GPR: u16 = 0x8000;
/// Number of 9-bit data addresses.
const DATA_SPACE: usize = 512;
/// Bits of TRISE that software can write (IBF and OBF are read-only; bit 3 is unimplemented).
const TRISE_WRITABLE: u8 = 0x37;

/// Which ADCON1.PCFG settings make which of AN7..AN0 analog (or a reference) rather than digital
/// (datasheet Register 11-2, the PCFG table).
const ANALOG_BY_PCFG: [u8; 16] =
    [0xFF, 0xFF, 0x1F, 0x1F, 0x0B, 0x0B, 0x00, 0x00, 0xFF, 0x3F, 0x3F, 0x3F, 0x1F, 0x0F, 0x01, 0x0D];

/// The canonical address of every 9-bit address (mirrors folded), with [`GPR`] set on RAM.
fn build_map() -> Box<[u16; DATA_SPACE]> {
    let mut map = Box::new([0u16; DATA_SPACE]);
    for (a, slot) in map.iter_mut().enumerate() {
        let a = a as u16;
        let (bank, off) = (a >> 7, a & 0x7F);
        *slot = match (bank, off) {
            (_, 0x70..=0x7F) => GPR | off,
            (0, 0x20..=0x6F) | (1, 0x20..=0x6F) | (2, 0x10..=0x6F) | (3, 0x10..=0x6F) => GPR | a,
            (_, 0x0B) => INTCON,
            (2, 0x01) | (2, 0x06) => off,
            (3, 0x01) | (3, 0x06) => 0x80 | off,
            _ => a,
        };
    }
    map
}

/// The register file and peripherals.
#[derive(Debug, Clone)]
pub struct Io {
    map: Box<[u16; DATA_SPACE]>,
    /// General-purpose RAM, indexed by canonical address.
    ram: Box<[u8; DATA_SPACE]>,
    /// Registers of the peripherals not modelled yet, indexed by canonical address.
    plain: Box<[u8; DATA_SPACE]>,
    instruction_hz: u64,
    /// INTCON.
    pub intcon: u8,
    /// PIR1 (TXIF / RCIF follow the USART).
    pub pir1: u8,
    /// PIR2.
    pub pir2: u8,
    /// PIE1.
    pub pie1: u8,
    /// PIE2.
    pub pie2: u8,
    /// PCON.
    pub pcon: u8,
    /// ADCON1 (PCFG picks the analog pins).
    pub adcon1: u8,
    /// TRISE's upper bits.
    trise_high: u8,
    /// TMR0 and OPTION_REG.
    pub timer0: Timer0,
    /// TMR1 and T1CON.
    pub timer1: Timer1,
    /// TMR2, PR2 and T2CON.
    pub timer2: Timer2,
    /// The A/D converter.
    pub adc: Adc,
    /// CCP1 and CCP2.
    pub ccp: [Ccp; 2],
    /// The watchdog.
    pub watchdog: Watchdog,
    /// The USART.
    pub usart: Usart,
    /// The data EEPROM.
    pub eeprom: Eeprom,
    /// PORTA..PORTE.
    pub gpio: Gpio,
    sched: Scheduler<SLOTS>,
    deadline: u64,
    /// The deadline, or the cycle after `irq_since` while `irq` is set: [`Bus::due`], kept in a field
    /// because the core compares it before every instruction.
    due: u64,
    irq: bool,
    /// The cycle `irq` last became true.
    irq_since: u64,
    wake: bool,
    /// TMR0 stands still in SLEEP (its clock is the instruction clock).
    asleep: bool,
    /// TMR0's count when SLEEP stopped it.
    timer0_frozen: u8,
    watchdog_fired: bool,
    /// GPRs (by canonical address) that no section of the program allocates: a store to one is a stray
    /// write ([`crate::budget::stray`]). All false while the watch is off.
    unowned: Box<[bool; DATA_SPACE]>,
    /// Stray stores seen since the watch was armed.
    stray: crate::budget::StrayWrites,
}

impl Io {
    /// The register file of a chip with `clock_hz` oscillator (4 clocks per instruction cycle).
    pub fn new(clock_hz: u64) -> Self {
        let instruction_hz = (clock_hz / 4).max(1);
        let mut io = Self {
            map: build_map(),
            ram: Box::new([0; DATA_SPACE]),
            plain: Box::new([0; DATA_SPACE]),
            instruction_hz,
            intcon: 0,
            pir1: 0,
            pir2: 0,
            pie1: 0,
            pie2: 0,
            pcon: 0,
            adcon1: 0,
            trise_high: 0,
            timer0: Timer0::new(),
            timer1: Timer1::default(),
            timer2: Timer2::default(),
            adc: Adc::default(),
            ccp: [Ccp::default(), Ccp::default()],
            watchdog: Watchdog::new(instruction_hz),
            usart: Usart::default(),
            eeprom: Eeprom::default(),
            gpio: Gpio::default(),
            sched: Scheduler::new(),
            deadline: u64::MAX,
            due: u64::MAX,
            irq: false,
            irq_since: 0,
            wake: false,
            asleep: false,
            timer0_frozen: 0,
            watchdog_fired: false,
            unowned: Box::new([false; DATA_SPACE]),
            stray: crate::budget::StrayWrites::default(),
        };
        io.reset_registers(0);
        io
    }

    /// Instruction cycles per second.
    pub fn instruction_hz(&self) -> u64 {
        self.instruction_hz
    }

    /// Registers to their reset values (datasheet Table 12-6), at `cycle`. RAM and EEPROM contents are
    /// kept; port latches too.
    pub fn reset_registers(&mut self, cycle: u64) {
        self.intcon &= intcon::RBIF; // 0000 000x
        self.pir1 = 0;
        self.pir2 = 0;
        self.pie1 = 0;
        self.pie2 = 0;
        self.adcon1 = 0;
        self.trise_high = 0;
        self.plain.fill(0);
        self.timer0 = Timer0::new();
        self.timer0.write(0, cycle);
        self.timer1 = Timer1::default();
        self.timer2 = Timer2::default();
        self.adc.reset();
        self.ccp = [Ccp::default(), Ccp::default()];
        self.gpio.ports[Port::C.index()].peripheral = 0;
        self.usart.reset();
        self.eeprom.reset();
        self.gpio.reset(cycle);
        self.gpio.ports[Port::B.index()].pullups = false;
        self.asleep = false;
        self.watchdog_fired = false;
        self.watchdog.clear(cycle);
        self.sched.clear();
        self.reschedule_timer0();
        self.reschedule_watchdog();
        self.reschedule_timers12(cycle);
        self.sync_usart(cycle);
    }

    /// Power-on: registers reset, RAM and port latches cleared (undefined on a chip; zero keeps runs
    /// deterministic and matches gpsim), PCON.POR clear ("0 = A Power-on Reset occurred (must be set in
    /// software after a Power-on Reset occurs)", Register 2-8; gpsim agrees) and BOR set (unknown after
    /// a power-on reset, Table 12-4).
    pub fn power_on(&mut self, cycle: u64) {
        self.ram.fill(0);
        for p in &mut self.gpio.ports {
            p.latch = 0;
        }
        self.intcon = 0;
        self.reset_registers(cycle);
        self.usart.power_on();
        self.pcon = PCON_AFTER_POWER_ON;
    }

    /// Sets all of the general-purpose RAM to `value`.
    pub fn fill_ram(&mut self, value: u8) {
        self.ram.fill(value);
    }

    /// Sets the general-purpose RAM to a power-on pattern.
    pub fn fill_power_on_ram(&mut self, ram: crate::power_on_ram::PowerOnRam) {
        ram.apply(&mut self.ram[..]);
    }

    /// The general-purpose RAM, indexed by canonical 9-bit address (0x70..0x7F for the shared area).
    pub fn ram(&self) -> &[u8; DATA_SPACE] {
        &self.ram
    }

    /// Arms the stray-write watch: every general-purpose register outside `allocated` (`(start, bytes)`
    /// ranges of 9-bit data addresses, as [`crate::budget::stray::allocated_data`] reads them from the
    /// map; mirrors resolve to the same register) is watched, and a store to one is counted. The counts
    /// so far are cleared. An empty `allocated` watches every GPR.
    pub fn watch_stray_writes(&mut self, allocated: &[(u16, u16)]) {
        for (slot, &c) in self.unowned.iter_mut().zip(self.map.iter()) {
            *slot = c & GPR != 0;
        }
        let mut owned = [false; DATA_SPACE];
        for &(start, bytes) in allocated {
            for a in start..start.saturating_add(bytes) {
                let c = self.map[usize::from(a) % DATA_SPACE];
                if c & GPR != 0 {
                    owned[usize::from(c & !GPR)] = true;
                }
            }
        }
        for (a, &c) in self.map.iter().enumerate() {
            if c & GPR != 0 && owned[usize::from(c & !GPR)] {
                self.unowned[a] = false;
            }
        }
        self.stray = crate::budget::StrayWrites::default();
    }

    /// Turns the stray-write watch off (the counts stay).
    pub fn unwatch_stray_writes(&mut self) {
        self.unowned.fill(false);
    }

    /// What the stray-write watch has seen since it was armed.
    pub fn stray_writes(&self) -> crate::budget::StrayWrites {
        self.stray
    }

    #[cold]
    #[inline(never)]
    fn note_stray(&mut self, addr: u16, cycle: u64) {
        self.stray.note(crate::budget::StrayWrite { addr, pc: None, cycle, sp: None });
    }

    /// Reads a register as the firmware would at `cycle`, without side effects (RCREG is not popped).
    pub fn peek(&self, addr: u16, cycle: u64) -> u8 {
        let c = self.map[usize::from(addr) % DATA_SPACE];
        if c & GPR != 0 { self.ram[usize::from(c & !GPR)] } else { self.read_sfr(c, cycle) }
    }

    fn analog_pins(&self) -> (u8, u8) {
        let an = ANALOG_BY_PCFG[usize::from(self.adcon1 & 0x0F)];
        // AN0..AN3 are RA0..RA3, AN4 is RA5, AN5..AN7 are RE0..RE2.
        let ra = (an & 0x0F) | ((an & 0x10) << 1);
        let re = an >> 5;
        (ra, re)
    }

    fn read_sfr(&self, c: u16, cycle: u64) -> u8 {
        match c {
            TMR0 => self.timer0.read(cycle),
            TMR1L => self.timer1.read(cycle) as u8,
            TMR1H => (self.timer1.read(cycle) >> 8) as u8,
            T1CON => self.timer1.t1con,
            TMR2 => self.timer2.read(cycle),
            T2CON => self.timer2.t2con,
            PR2 => self.timer2.pr2,
            CCPR1L => self.ccp[0].ccprl,
            CCPR1H => self.ccp[0].ccprh,
            CCP1CON => self.ccp[0].con,
            CCPR2L => self.ccp[1].ccprl,
            CCPR2H => self.ccp[1].ccprh,
            CCP2CON => self.ccp[1].con,
            PORTA => self.gpio.read(Port::A) & !self.analog_pins().0,
            PORTB => self.gpio.read(Port::B),
            PORTC => self.read_portc(cycle),
            PORTD => self.gpio.read(Port::D),
            PORTE => self.gpio.read(Port::E) & !self.analog_pins().1,
            INTCON => self.intcon,
            PIR1 => self.pir1,
            PIR2 => self.pir2,
            RCSTA => self.usart.rcsta,
            OPTION_REG => self.timer0.option,
            TRISA => self.gpio.ports[Port::A.index()].tris & Port::A.mask(),
            TRISB => self.gpio.ports[Port::B.index()].tris,
            TRISC => self.gpio.ports[Port::C.index()].tris,
            TRISD => self.gpio.ports[Port::D.index()].tris,
            TRISE => self.trise_high | (self.gpio.ports[Port::E.index()].tris & Port::E.mask()),
            PIE1 => self.pie1,
            PIE2 => self.pie2,
            PCON => self.pcon,
            TXSTA => self.usart.read_txsta(),
            SPBRG => self.usart.spbrg,
            ADCON1 => self.adcon1,
            ADCON0 => self.adc.adcon0,
            ADRESH => self.adc.adresh,
            ADRESL => self.adc.adresl,
            EEDATA => self.eeprom.eedata,
            EEADR => self.eeprom.eeadr,
            EEDATH => self.eeprom.eedath,
            EEADRH => self.eeprom.eeadrh,
            EECON1 => self.eeprom.eecon1,
            TXREG | RCREG | EECON2 => 0,
            _ if Self::plain_register(c) => self.plain[usize::from(c)],
            _ => 0,
        }
    }

    /// Registers of modules not modelled yet: they keep what is written.
    fn plain_register(c: u16) -> bool {
        matches!(c, 0x013 | 0x014 | 0x091 | 0x093 | 0x094)
    }

    fn sync_usart(&mut self, cycle: u64) {
        self.pir1 &= !(pir1::TXIF | pir1::RCIF);
        if self.usart.txif() {
            self.pir1 |= pir1::TXIF;
        }
        if self.usart.rcif() {
            self.pir1 |= pir1::RCIF;
        }
        self.sched.set(SLOT_TX, self.usart.tx_due());
        self.sched.set(SLOT_RX, self.usart.rx_due());
        self.update_lines(cycle);
    }

    fn reschedule_timer0(&mut self) {
        let due = if self.asleep { None } else { self.timer0.next_overflow() };
        self.sched.set(SLOT_TMR0, due);
        self.refresh_deadline();
    }

    /// A TMR2 period starts at `cycle`: each CCP in PWM mode sets its pin (unless its duty is 0) and
    /// arms its falling edge.
    fn pwm_period_start(&mut self, cycle: u64) {
        let (prescale, period) = (self.timer2.ratio(), self.timer2.period());
        for (i, (slot, pin)) in [(SLOT_CCP1, CCP1_PIN), (SLOT_CCP2, CCP2_PIN)].into_iter().enumerate() {
            if !self.ccp[i].pwm() {
                continue;
            }
            let (high, fall) = self.ccp[i].period_start(prescale, period);
            self.set_ccp_pin(pin, high, cycle);
            self.sched.set(slot, fall.map(|d| cycle + d));
        }
    }

    /// PORTC as read at `cycle`: while SPEN is set the USART drives RC6 (TX) whatever TRISC says
    /// (datasheet 10.0: SPEN "configures RC7/RX/DT and RC6/TX/CK pins as serial port pins").
    fn read_portc(&self, cycle: u64) -> u8 {
        let levels = self.gpio.read(Port::C);
        if !self.usart.drives_tx_pin() {
            return levels;
        }
        let tx = if self.usart.tx_level(cycle) { TX_PIN } else { 0 };
        (levels & !TX_PIN) | tx
    }

    /// Changes a port through `f` at `cycle`; on PORTC, an edge of RC2 / RC1 is an event for a CCP in
    /// capture mode.
    fn update_port(&mut self, port: Port, cycle: u64, f: impl FnOnce(&mut PortState)) {
        let before = self.gpio.read(port);
        self.gpio.update(port, cycle, f);
        if port == Port::C {
            self.port_c_edges(before, cycle);
        }
    }

    /// PORTC's levels were `before` until `cycle`: captures on the edges of the CCP pins.
    fn port_c_edges(&mut self, before: u8, cycle: u64) {
        let after = self.gpio.read(Port::C);
        for (i, pin) in [(0, CCP1_PIN), (1, CCP2_PIN)] {
            if (before ^ after) & pin != 0 && self.ccp[i].capture_edge(after & pin != 0) {
                self.ccp[i].capture(self.timer1.read(cycle));
                if i == 0 {
                    self.pir1 |= pir1::CCP1IF;
                } else {
                    self.pir2 |= pir2::CCP2IF;
                }
                self.update_lines(cycle);
            }
        }
    }

    fn set_ccp_pin(&mut self, pin: u8, high: bool, cycle: u64) {
        self.update_port(Port::C, cycle, |s| {
            s.peripheral_level = if high { s.peripheral_level | pin } else { s.peripheral_level & !pin };
        });
    }

    /// CCPxCON written: PWM mode takes RC2 / RC1 from the port latch (low until the next period).
    fn write_ccpcon(&mut self, i: usize, value: u8, cycle: u64) {
        let (slot, pin) = if i == 0 { (SLOT_CCP1, CCP1_PIN) } else { (SLOT_CCP2, CCP2_PIN) };
        let was = self.ccp[i].drives_pin();
        self.ccp[i].con = value & ccpcon::IMPLEMENTED;
        self.ccp[i].mode_written();
        let drives = self.ccp[i].drives_pin();
        if drives != was {
            self.update_port(Port::C, cycle, |s| {
                s.peripheral = if drives { s.peripheral | pin } else { s.peripheral & !pin };
                s.peripheral_level &= !pin;
            });
        }
        if !self.ccp[i].pwm() {
            self.sched.cancel(slot);
        }
        self.reschedule_timers12(cycle);
    }

    /// Re-arms TMR1's roll-over, TMR2's match and the compare matches at `now` (TMR1 and TMR2 stop in
    /// SLEEP with the instruction clock). An event handler passes its own cycle: a compare match due at
    /// that same cycle and not served yet keeps it (passing the cycle after would push it a whole
    /// TMR1 period on, 65,536 counts, as it once did when TMR2 matched in the same cycle).
    fn reschedule_timers12(&mut self, now: u64) {
        let (t1, t2) = if self.asleep { (None, None) } else { (self.timer1.next_overflow(), self.timer2.next_match()) };
        self.sched.set(SLOT_TMR1, t1);
        self.sched.set(SLOT_TMR2, t2);
        for (i, slot) in [(0, SLOT_CMP1), (1, SLOT_CMP2)] {
            let due = match self.ccp[i].compare_mode() {
                Some(_) if !self.asleep => self.timer1.next_match(self.ccp[i].ccpr(), self.ccp[i].match_after(now)),
                _ => None,
            };
            self.sched.set(slot, due);
        }
        self.refresh_deadline();
    }

    /// A compare match of CCP `i` at `at`.
    fn compare_match(&mut self, i: usize, at: u64) {
        self.ccp[i].last_match = Some(at);
        let pin = if i == 0 { CCP1_PIN } else { CCP2_PIN };
        if i == 0 {
            self.pir1 |= pir1::CCP1IF;
        } else {
            self.pir2 |= pir2::CCP2IF;
        }
        match self.ccp[i].compare_mode() {
            Some(0b1000) => self.set_ccp_pin(pin, true, at),
            Some(0b1001) => self.set_ccp_pin(pin, false, at),
            Some(0b1011) => {
                self.timer1.reset(at);
                let adcon0 = self.adc.adcon0;
                if i == 1 && self.adc.write_adcon0(adcon0 | crate::pic14::peripherals::adc::adcon0::GO, self.adcon1) {
                    let t = self.adc.conversion_cycles(self.instruction_hz);
                    self.sched.schedule(SLOT_ADC, at + t);
                }
            }
            _ => {}
        }
        self.reschedule_timers12(at);
    }

    fn reschedule_watchdog(&mut self) {
        self.sched.set(SLOT_WDT, self.watchdog.due(self.timer0.option));
        self.refresh_deadline();
    }

    /// The scheduler's next event is the deadline; [`Bus::due`] follows it.
    #[inline(always)]
    fn refresh_deadline(&mut self) {
        self.deadline = self.sched.next_cycle();
        self.due = if self.irq { self.deadline.min(self.irq_since.saturating_add(1)) } else { self.deadline };
    }

    /// Recomputes the interrupt and wake lines from INTCON / PIRs / PIEs, and the deadline.
    fn update_lines(&mut self, cycle: u64) {
        let core = (self.intcon >> 3) & self.intcon & 0x07 != 0;
        let periph = self.intcon & intcon::PEIE != 0 && ((self.pir1 & self.pie1) | (self.pir2 & self.pie2)) != 0;
        self.wake = core || periph;
        let irq = self.wake && self.intcon & intcon::GIE != 0;
        if irq && !self.irq {
            self.irq_since = cycle;
        }
        self.irq = irq;
        self.refresh_deadline();
    }

    /// Handles every event due at or before `now`.
    pub fn service(&mut self, now: u64) {
        while let Some((slot, at)) = self.sched.pop_due(now) {
            match slot {
                SLOT_TMR0 => {
                    self.intcon |= intcon::T0IF;
                    self.timer0.overflowed(at);
                    self.reschedule_timer0();
                }
                SLOT_TMR1 => {
                    self.pir1 |= pir1::TMR1IF;
                    self.timer1.overflowed(at);
                    self.reschedule_timers12(at);
                }
                SLOT_CMP1 => self.compare_match(0, at),
                SLOT_CMP2 => self.compare_match(1, at),
                SLOT_TMR2 => {
                    if self.timer2.matched(at) {
                        self.pir1 |= pir1::TMR2IF;
                    }
                    self.pwm_period_start(at);
                    self.reschedule_timers12(at);
                }
                SLOT_CCP1 => self.set_ccp_pin(CCP1_PIN, false, at),
                SLOT_CCP2 => self.set_ccp_pin(CCP2_PIN, false, at),
                SLOT_ADC => {
                    self.adc.finish(self.adcon1);
                    self.pir1 |= pir1::ADIF;
                }
                SLOT_WDT => self.watchdog_fired = true,
                SLOT_TX => self.usart.tx_done(at),
                SLOT_RX => self.usart.rx_done(at),
                SLOT_EE => {
                    self.eeprom.finish_write();
                    self.pir2 |= pir2::EEIF;
                }
                _ => {}
            }
            self.sync_usart(at);
        }
        self.update_lines(now);
    }

    /// Takes the watchdog's time-out, if one happened; the watchdog restarts.
    pub fn take_watchdog(&mut self, cycle: u64) -> bool {
        let fired = std::mem::take(&mut self.watchdog_fired);
        if fired {
            self.watchdog.clear(cycle);
            self.reschedule_watchdog();
        }
        fired
    }

    /// The core left SLEEP at `cycle`: the instruction clock runs again.
    pub fn wake(&mut self, cycle: u64) {
        if self.asleep {
            self.asleep = false;
            self.timer0.resume(self.timer0_frozen, cycle);
            self.timer1.resume(cycle);
            self.timer2.resume(cycle);
            self.reschedule_timer0();
            self.reschedule_timers12(cycle);
        }
    }

    /// Whether the core sleeps (set by SLEEP, cleared by [`Io::wake`]).
    pub fn asleep(&self) -> bool {
        self.asleep
    }

    /// Queue UART input at `cycle`.
    pub fn push_uart_input(&mut self, bytes: &[u8], cycle: u64) {
        self.usart.push_input(bytes, cycle);
        self.sync_usart(cycle);
    }

    /// Queue one UART byte with a bad stop bit (a framing error) at `cycle`.
    pub fn push_uart_framing_error(&mut self, byte: u8, cycle: u64) {
        self.usart.push_framing_error(byte, cycle);
        self.sync_usart(cycle);
    }

    /// Drive (or release, `None`) a pin from outside at `cycle`. RB0/INT edges of the OPTION_REG.INTEDG
    /// polarity set INTF; a change of an input among RB7..RB4 sets RBIF.
    pub fn drive_pin(&mut self, port: Port, bit: u8, level: Option<bool>, cycle: u64) {
        let before = self.gpio.read(port);
        self.gpio.drive(port, |s| match level {
            Some(h) => {
                s.driven |= 1 << bit;
                s.drive = if h { s.drive | (1 << bit) } else { s.drive & !(1 << bit) };
            }
            None => s.driven &= !(1 << bit),
        });
        let after = self.gpio.read(port);
        if port == Port::C {
            self.port_c_edges(before, cycle);
        }
        if port == Port::B {
            let tris = self.gpio.ports[Port::B.index()].tris;
            let rising = self.timer0.option & option::INTEDG != 0;
            let edge = if rising { !before & after } else { before & !after };
            if edge & tris & 1 != 0 {
                self.intcon |= intcon::INTF;
            }
            if (before ^ after) & tris & 0xF0 != 0 {
                self.intcon |= intcon::RBIF;
            }
            self.update_lines(cycle);
        }
    }
}

impl Bus for Io {
    #[inline(always)]
    fn read(&mut self, addr: u16, cycle: u64) -> u8 {
        let c = self.map[usize::from(addr) % DATA_SPACE];
        if c & GPR != 0 {
            return self.ram[usize::from(c & !GPR)];
        }
        match c {
            RCREG => {
                let b = self.usart.read_rcreg();
                self.sync_usart(cycle);
                b
            }
            _ => self.read_sfr(c, cycle),
        }
    }

    #[inline(always)]
    fn write(&mut self, addr: u16, value: u8, cycle: u64) {
        let i = usize::from(addr) % DATA_SPACE;
        let c = self.map[i];
        if c & GPR != 0 {
            if self.unowned[i] {
                self.note_stray(addr, cycle);
            }
            self.ram[usize::from(c & !GPR)] = value;
            return;
        }
        if c != EECON2 && c != EECON1 {
            self.eeprom.other_write();
        }
        match c {
            TMR0 => {
                self.timer0.write(value, cycle);
                self.reschedule_timer0();
            }
            TMR1L | TMR1H => {
                self.timer1.write_byte(c == TMR1H, value, cycle);
                self.reschedule_timers12(cycle);
            }
            T1CON => {
                self.timer1.write_t1con(value, cycle);
                self.reschedule_timers12(cycle);
            }
            TMR2 => {
                self.timer2.write_tmr2(value, cycle);
                self.reschedule_timers12(cycle);
            }
            T2CON => {
                self.timer2.write_t2con(value, cycle);
                self.reschedule_timers12(cycle);
            }
            PR2 => {
                self.timer2.write_pr2(value, cycle);
                self.reschedule_timers12(cycle);
            }
            CCPR1L => {
                self.ccp[0].ccprl = value;
                self.reschedule_timers12(cycle);
            }
            CCPR2L => {
                self.ccp[1].ccprl = value;
                self.reschedule_timers12(cycle);
            }
            // CCPRxH is read-only in PWM mode (the latched duty) and the capture / compare high byte
            // otherwise.
            CCPR1H if !self.ccp[0].pwm() => {
                self.ccp[0].ccprh = value;
                self.reschedule_timers12(cycle);
            }
            CCPR2H if !self.ccp[1].pwm() => {
                self.ccp[1].ccprh = value;
                self.reschedule_timers12(cycle);
            }
            CCP1CON => self.write_ccpcon(0, value, cycle),
            CCP2CON => self.write_ccpcon(1, value, cycle),
            PORTA | PORTB | PORTC | PORTD | PORTE => {
                let port = Port::ALL[usize::from(c - PORTA)];
                self.update_port(port, cycle, |s| s.latch = value);
            }
            INTCON => {
                self.intcon = value;
                self.update_lines(cycle);
            }
            PIR1 => {
                // TXIF and RCIF are read-only: they follow the USART.
                let ro = pir1::TXIF | pir1::RCIF;
                self.pir1 = (value & !ro) | (self.pir1 & ro);
                self.update_lines(cycle);
            }
            PIR2 => {
                self.pir2 = value;
                self.update_lines(cycle);
            }
            RCSTA => {
                self.usart.write_rcsta(value, cycle);
                self.sync_usart(cycle);
            }
            TXREG => {
                self.usart.write_txreg(value, cycle);
                self.sync_usart(cycle);
            }
            OPTION_REG => {
                self.timer0.set_option(value, cycle);
                self.gpio.update(Port::B, cycle, |s| s.pullups = value & option::RBPU == 0);
                self.reschedule_timer0();
                self.reschedule_watchdog();
            }
            TRISA | TRISB | TRISC | TRISD => {
                let port = Port::ALL[usize::from(c - TRISA)];
                self.update_port(port, cycle, |s| s.tris = value);
            }
            TRISE => {
                self.trise_high = value & TRISE_WRITABLE & !Port::E.mask();
                self.gpio.update(Port::E, cycle, |s| s.tris = value | !Port::E.mask());
            }
            PIE1 => {
                self.pie1 = value;
                self.update_lines(cycle);
            }
            PIE2 => {
                self.pie2 = value;
                self.update_lines(cycle);
            }
            PCON => self.pcon = value & 0x03,
            TXSTA => {
                self.usart.write_txsta(value, cycle);
                self.sync_usart(cycle);
            }
            SPBRG => self.usart.write_spbrg(value, cycle),
            ADCON1 => self.adcon1 = value & 0x8F,
            ADCON0 => {
                if self.adc.write_adcon0(value, self.adcon1) {
                    let t = self.adc.conversion_cycles(self.instruction_hz);
                    self.sched.schedule(SLOT_ADC, cycle + t);
                } else if self.adc.adcon0 & crate::pic14::peripherals::adc::adcon0::GO == 0 {
                    // Clearing GO (or ADON) aborts a conversion: no result, no ADIF.
                    self.sched.cancel(SLOT_ADC);
                }
                self.refresh_deadline();
            }
            EEDATA => self.eeprom.eedata = value,
            EEADR => self.eeprom.eeadr = value,
            EEDATH => self.eeprom.eedath = value & 0x3F,
            EEADRH => self.eeprom.eeadrh = value & 0x1F,
            EECON1 => {
                if self.eeprom.write_eecon1(value) {
                    let t = self.instruction_hz * crate::pic14::peripherals::eeprom::WRITE_TIME_US / 1_000_000;
                    self.sched.schedule(SLOT_EE, cycle + t.max(1));
                }
                if self.eeprom.program_read_pending() {
                    // The instruction writing EECON1 ends at `cycle + 1`: stop there.
                    self.sched.schedule(SLOT_PGM_READ, cycle + 1);
                }
                self.refresh_deadline();
            }
            EECON2 => self.eeprom.write_eecon2(value),
            _ if Self::plain_register(c) => self.plain[usize::from(c)] = value,
            _ => {}
        }
    }

    #[inline(always)]
    fn interrupt_pending(&self) -> bool {
        self.irq
    }

    fn wake_pending(&self) -> bool {
        self.wake
    }

    #[inline(always)]
    fn interrupt_since(&self) -> u64 {
        self.irq_since
    }

    fn interrupt_entered(&mut self, cycle: u64) {
        self.intcon &= !intcon::GIE;
        self.update_lines(cycle);
    }

    fn retfie(&mut self, cycle: u64) {
        self.intcon |= intcon::GIE;
        self.update_lines(cycle);
    }

    fn sleep(&mut self, cycle: u64) {
        self.watchdog.clear(cycle);
        self.reschedule_watchdog();
        self.timer0_frozen = self.timer0.read(cycle);
        self.timer1.pause(cycle);
        self.timer2.pause(cycle);
        self.asleep = true;
        self.reschedule_timer0();
        self.reschedule_timers12(cycle);
    }

    fn clear_watchdog(&mut self, cycle: u64) {
        self.watchdog.clear(cycle);
        self.reschedule_watchdog();
    }

    fn stable(&self, addr: u16) -> bool {
        let c = self.map[usize::from(addr) % DATA_SPACE];
        // Not TMR0 / TMR1 / TMR2 (they count without events), RCREG (a read pops it), PORTC while a
        // frame is on RC6 (the TX pin moves every bit, with no event) or TRISE / the unmodelled modules'
        // plain registers (fine, but rare).
        c & GPR != 0
            || matches!(c, INTCON | PIR1 | PIR2 | PORTA | PORTB | PORTD | PORTE | EECON1 | ADCON0 | RCSTA | TXSTA)
            || (c == PORTC && !(self.usart.drives_tx_pin() && self.usart.tx_pin_moving()))
    }

    #[inline(always)]
    fn deadline(&self) -> u64 {
        self.deadline
    }

    #[inline(always)]
    fn due(&self) -> u64 {
        self.due
    }
}
