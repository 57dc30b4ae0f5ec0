//! The ATmega328P board: core + data space + peripherals, and what the outside drives.
//!
//! ```no_run
//! use tether_emulator::avr::{Atmega328p, RunStop};
//! # fn main() -> Result<(), tether_emulator::EmuError> {
//! let image: Vec<u8> = std::fs::read("prog.bin").unwrap_or_default();
//! let mut board = Atmega328p::new(); // 16 MHz, like an Uno
//! board.load_flash(&image)?;
//! board.push_uart_input(b"hello");
//! loop {
//!     let stop = board.run_for(1_000_000)?;
//!     for (cycle, byte) in board.uart_output() {
//!         print!("{}", byte as char);
//!         let _ = cycle;
//!     }
//!     if stop == RunStop::SleepingInterruptsOff {
//!         break; // `cli; sleep`: the end of the program
//!     }
//! }
//! # Ok(()) }
//! ```
//!
//! Run loop: the core runs batches up to the cycle limit or the next peripheral event (the scheduler's
//! deadline); the board services the events and goes on. A sleeping core does not run: the board jumps
//! the cycle counter to the next event, and when an interrupt that can wake the current sleep mode is
//! pending it adds the oscillator start-up time (16K cycles from power-down / power-save with an Uno's
//! fuses, 6 from the standby modes, none from idle / ADC noise reduction) and lets the core take it.
//! A running core that spins in a polling loop (`while (!(TIFR0 & _BV(OCF0A)));`, waiting for UDRE0)
//! jumps over the passes that cannot change anything until the next event ([`crate::avr::idle`]; `Io`
//! keeps the promise that makes it exact, see [`Io`]'s `read_is_stable`), on by default and switched by
//! [`Atmega328p::set_loop_skipping`]; the outside's inputs arrive between runs, so they cannot fall
//! inside a skipped stretch.
//!
//! Resets: [`Atmega328p::reset`] is a power cycle: cycles restart at 0, SRAM is zeroed (undefined on a
//! real chip; zero keeps runs deterministic), every register takes its reset value, queued UART bytes are
//! dropped, and the EEPROM, the flash and what the outside drives (pins, ADC voltages) are kept. A
//! watchdog reset keeps counting cycles and keeps SRAM, as the chip does, and sets MCUSR.WDRF.
//! Simplification: the reset time-out delay (14 CK + 65 ms with SUT = 11) after a reset is not added.
//!
//! Where this board and simavr 1.6 disagree (measured on avr-gcc 5.4 programs; the datasheet decides,
//! and this board follows it):
//! - the Timer0/1 prescaler (and Timer2's) runs from reset, so a timer started at an arbitrary cycle
//!   gets its first tick at the next multiple of its division; simavr starts counting at the CSn write
//!   (Arduino's first `micros()` reads 4 here, 0 in simavr);
//! - an 8N1 frame is 10 bit-times; simavr's UART takes about 11;
//! - simavr computes the baud when UBRR0L is written, so U2X0 set afterwards is ignored there;
//! - simavr clears TXC0 when UDR0 is written; the datasheet clears it only by writing 1 or by the TX
//!   vector;
//! - EEPROM: the CPU halts 4 cycles after EERE and 2 after EEPE, and a write takes 3.4 ms; simavr
//!   adds neither;
//! - waking from power-down / power-save costs the oscillator start-up (16K CK with an Uno's fuses);
//! - an interrupt's response is 4 cycles (push PC, jump to the vector; 4 more from sleep), simavr's 0 (1
//!   from sleep); RETI is 4 in both (KNOWN_DIFFERENCES.md case 4).
//!
//! Both set a compare flag "at the next timer clock cycle" (datasheet, "Output Compare Unit"), when TCNTn
//! leaves OCRnx (measured for Timer0 at clk/1, /8, /64 and Timer1 in CTC mode).
//!
//! Simplifications, all in one place (each peripheral's docs say more): PINx reads have no input
//! synchroniser delay; INTn / PCINT flags rise without their 2-3 cycle latency; a UART frame starts at
//! the UDR0 write rather than the next baud-generator tick, bytes pushed while the receiver is off or
//! asleep wait (flow control), UMSEL0 / MPCM0 are stored only, TXD / RXD / SCK / MOSI are not driven
//! bit by bit; the ADC reads its input at the end of a conversion; Timer2's asynchronous busy flags read
//! 0; ICNC1 adds no delay; GTCCR.TSM is stored but does not hold the prescalers; the watchdog oscillator
//! is exactly 128 kHz; CLKPR does not divide the clock and MCUCR.IVSEL does not move the vectors; the
//! SPI works as master only; TWI and the analog comparator are storage only ([`crate::avr::io::STORAGE_ONLY`]).
//!
//! The core (not this file) makes the interrupt response 4 cycles and RETI 4, per the datasheet:
//! 4 cycles per interrupt more than simavr, all of it in the response.

use crate::EmuError;
use crate::avr::bus::Bus;
use crate::avr::cpu::{Cpu, CpuState, Stop};
use crate::avr::idle::NoSkip;
use crate::avr::io::{Io, SleepMode};
use crate::avr::peripherals::eeprom::EEPROM_SIZE;
use crate::avr::peripherals::gpio::{PinChange, Port};
use crate::avr::peripherals::regs::{bv, sys};
use crate::avr::sreg;

/// Clock of an Arduino Uno.
pub const DEFAULT_CLOCK_HZ: u64 = 16_000_000;

/// Why a run returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum RunStop {
    /// The requested cycle was reached.
    CycleLimit,
    /// SLEEP ran with SREG.I clear: `cli; sleep`, how avr-gcc programs end a run under simavr. With
    /// SMCR.SE set the core sleeps for good; with SE clear (avr-libc's `sleep_cpu()` without
    /// `sleep_enable()`) SLEEP was a NOP on the chip, and running on continues after it, but the run
    /// still stops here so the convention works the same as in simavr.
    SleepingInterruptsOff,
    /// The core sleeps with interrupts on but no peripheral event is scheduled, so only the outside
    /// (a pin, UART input) can wake it. Returned only for a run without a finite limit.
    Asleep,
    /// A BREAK instruction ran (running on treats it as a NOP, as the chip does without a debugger).
    Break,
    /// The watchdog reset the chip; the program restarts from address 0 on the next run.
    WatchdogReset,
    /// [`Atmega328p::run_until_pc`]: the PC reached the requested address (the instruction there has
    /// not run yet).
    PcReached,
}

/// An ATmega328P with its peripherals.
#[derive(Debug, Clone)]
pub struct Atmega328p {
    cpu: Cpu,
    io: Io,
    watchdog_resets: u64,
    loop_skipping: bool,
}

impl Default for Atmega328p {
    fn default() -> Self {
        Self::new()
    }
}

impl Atmega328p {
    /// A 16 MHz board (an Arduino Uno) with erased flash and EEPROM, just powered on.
    pub fn new() -> Self {
        Self::with_clock(DEFAULT_CLOCK_HZ)
    }

    /// A board clocked at `hz` (at least 1 Hz; baud rates, the EEPROM write time and the watchdog
    /// period are converted with it).
    pub fn with_clock(hz: u64) -> Self {
        let hz = hz.max(1);
        let mut io = Io::new(hz);
        io.reset(0, 0);
        Self { cpu: Cpu::new(), io, watchdog_resets: 0, loop_skipping: true }
    }

    /// CPU clock in Hz.
    pub fn clock_hz(&self) -> u64 {
        self.io.clock_hz()
    }

    /// Load a flash image (bytes from address 0) and power-cycle the chip so it starts at address 0.
    pub fn load_flash(&mut self, image: &[u8]) -> Result<(), EmuError> {
        self.cpu.load_flash(image)?;
        self.reset();
        Ok(())
    }

    /// Power cycle (see the module docs for what is kept).
    pub fn reset(&mut self) {
        self.cpu.reset();
        self.cpu.cycles = 0;
        self.io.clear_sram();
        self.io.power_on();
    }

    fn watchdog_reset(&mut self) {
        self.cpu.reset();
        self.io.reset(self.cpu.cycles, bv(sys::WDRF));
        self.watchdog_resets += 1;
    }

    /// Run until the cycle counter reaches `cycle` (an instruction that starts before it finishes past
    /// it), or the program ends, breaks, or the watchdog resets the chip.
    pub fn run_until(&mut self, limit: u64) -> Result<RunStop, EmuError> {
        loop {
            if self.cpu.state == CpuState::Sleeping {
                if self.cpu.sreg & sreg::I == 0 {
                    return Ok(RunStop::SleepingInterruptsOff);
                }
                match self.io.sleeping() {
                    Some(mode) if self.io.wake_pending().is_some() => {
                        self.cpu.cycles += Io::startup_cycles(mode);
                        self.io.wake(self.cpu.cycles);
                        self.io.service(self.cpu.cycles);
                    }
                    None if self.io.pending().is_some() => {}
                    _ => {
                        if self.cpu.cycles >= limit {
                            return Ok(RunStop::CycleLimit);
                        }
                        let next = self.io.deadline().min(limit);
                        if next == u64::MAX {
                            return Ok(RunStop::Asleep);
                        }
                        self.cpu.cycles = self.cpu.cycles.max(next);
                        self.io.service(self.cpu.cycles);
                        if self.io.take_reset_request() {
                            self.watchdog_reset();
                            return Ok(RunStop::WatchdogReset);
                        }
                        continue;
                    }
                }
            }
            if self.cpu.cycles >= limit {
                return Ok(RunStop::CycleLimit);
            }
            let stop = if self.loop_skipping {
                self.cpu.run(&mut self.io, limit)?
            } else {
                self.cpu.run(&mut NoSkip(&mut self.io), limit)?
            };
            // EEPROM accesses halt the CPU for a few cycles after their instruction.
            self.cpu.cycles += self.io.take_halt();
            self.io.service(self.cpu.cycles);
            if self.io.take_reset_request() {
                self.watchdog_reset();
                return Ok(RunStop::WatchdogReset);
            }
            if self.io.take_sleep_nop() && self.cpu.sreg & sreg::I == 0 {
                return Ok(RunStop::SleepingInterruptsOff);
            }
            match stop {
                Stop::Break => return Ok(RunStop::Break),
                Stop::Deadline | Stop::Sleeping | Stop::Stepped => {}
            }
        }
    }

    /// Like [`Atmega328p::run_until`], but also stop when the PC reaches byte address `pc_bytes` (a
    /// symbol's address from the ELF), before that instruction runs. It runs one instruction at a time
    /// (sleep still jumps to the next event), so it is several times slower than `run_until`.
    pub fn run_until_pc(&mut self, pc_bytes: u32, limit: u64) -> Result<RunStop, EmuError> {
        loop {
            if self.cpu.pc_bytes() == pc_bytes && self.cpu.state == CpuState::Running {
                return Ok(RunStop::PcReached);
            }
            if self.cpu.cycles >= limit {
                return Ok(RunStop::CycleLimit);
            }
            // Jump ahead only while the core dozes with nothing to wake it: once a wake-up is pending (or
            // the board has woken the I/O side but the core has not yet entered the handler), step, or
            // run_until would run the handler, and the PC that was asked for, in one go.
            let dozing = self.cpu.state == CpuState::Sleeping
                && self.io.sleeping().is_some()
                && self.io.wake_pending().is_none();
            let step_limit = if dozing {
                self.io.deadline().min(limit)
            } else {
                self.cpu.cycles + 1
            };
            match self.run_until(step_limit.min(limit))? {
                RunStop::CycleLimit => {}
                other => return Ok(other),
            }
        }
    }

    /// Run for `cycles` more cycles (see [`Atmega328p::run_until`]).
    pub fn run_for(&mut self, cycles: u64) -> Result<RunStop, EmuError> {
        self.run_until(self.cpu.cycles.saturating_add(cycles))
    }

    /// Turn polling-loop skipping ([`crate::avr::idle`]) on (the default) or off. It never changes a
    /// result: cycles, state and every pin change and UART byte come out the same either way (the
    /// `avr_loop_skipping` test runs the corpus both ways); off is for measuring what it saves.
    pub fn set_loop_skipping(&mut self, on: bool) {
        self.loop_skipping = on;
    }

    /// Whether polling-loop skipping is on.
    pub fn loop_skipping(&self) -> bool {
        self.loop_skipping
    }

    /// Cycles since power-on.
    pub fn cycles(&self) -> u64 {
        self.cpu.cycles
    }

    /// Emulated time since power-on, in seconds.
    pub fn seconds(&self) -> f64 {
        self.cpu.cycles as f64 / self.clock_hz() as f64
    }

    /// The core (registers, SREG, SP, PC, cycles).
    pub fn cpu(&self) -> &Cpu {
        &self.cpu
    }

    /// The core, writable.
    pub fn cpu_mut(&mut self) -> &mut Cpu {
        &mut self.cpu
    }

    /// The data space and peripherals.
    pub fn io(&self) -> &Io {
        &self.io
    }

    /// The data space and peripherals, writable.
    pub fn io_mut(&mut self) -> &mut Io {
        &mut self.io
    }

    /// The sleep mode the chip is in, if asleep.
    pub fn sleep_mode(&self) -> Option<SleepMode> {
        self.io.sleeping()
    }

    /// Watchdog resets since the board was made.
    pub fn watchdog_resets(&self) -> u64 {
        self.watchdog_resets
    }

    /// Arms the stray-write watch ([`crate::budget::stray`]): from now on, every store to a data address
    /// at or above `floor` (the end of the globals, `__heap_start`) and below SP is counted. Arm it after
    /// the start-up code has painted the stack; the counts so far are cleared.
    pub fn watch_stray_writes(&mut self, floor: u16) {
        self.cpu.stray_floor = floor;
        self.cpu.stray = crate::budget::StrayWrites::default();
    }

    /// What the stray-write watch has seen since it was armed.
    pub fn stray_writes(&self) -> crate::budget::StrayWrites {
        self.cpu.stray
    }

    // ----- UART ---------------------------------------------------------------------------------------

    /// Drain the bytes the firmware transmitted, each with the cycle its stop bit ended.
    pub fn uart_output(&mut self) -> impl Iterator<Item = (u64, u8)> + '_ {
        self.io.usart.drain_output()
    }

    /// At the end of a run (`cli; sleep`), let the UART finish the bytes still in its shift register and
    /// buffer so [`Atmega328p::uart_output`] returns them too, stamped with the cycles they would finish
    /// at; the cycle counter and the rest of the chip do not move. Firmware that ends right after writing
    /// UDR0 (without waiting for TXC0) would otherwise lose its last one or two bytes, as it does on the
    /// chip if it then powers down.
    pub fn flush_uart_tx(&mut self) {
        self.io.flush_uart_tx();
    }

    /// Send bytes to the firmware back-to-back at exactly its own baud rate, starting now.
    pub fn push_uart_input(&mut self, bytes: &[u8]) {
        self.io.push_uart_input(bytes, None, self.cpu.cycles);
    }

    /// Send bytes at the outside party's `baud`; a mismatch beyond the receiver's tolerance gives
    /// frame errors and wrong bytes, as on the chip.
    pub fn push_uart_input_at_baud(&mut self, bytes: &[u8], baud: u32) -> Result<(), EmuError> {
        if baud == 0 {
            return Err(EmuError::ZeroBaud);
        }
        self.io.push_uart_input(bytes, Some(baud), self.cpu.cycles);
        Ok(())
    }

    /// Bytes pushed that the firmware's receiver has not yet taken off the line.
    pub fn uart_input_pending(&self) -> usize {
        self.io.usart.input_pending()
    }

    /// The firmware's current baud rate (from UBRR0 and U2X0).
    pub fn uart_baud(&self) -> f64 {
        self.io.usart.baud()
    }

    /// UART bytes lost: (output not drained in time, input refused because its queue was full, frames
    /// lost to data overrun in the firmware).
    pub fn uart_dropped(&self) -> (u64, u64, u64) {
        let u = &self.io.usart;
        (u.output_dropped, u.input_dropped, u.overruns)
    }

    // ----- SPI ----------------------------------------------------------------------------------------

    /// Drain the bytes the firmware sent as SPI master, with the cycles their transfers ended.
    pub fn spi_output(&mut self) -> impl Iterator<Item = (u64, u8)> + '_ {
        self.io.spi.drain_output()
    }

    /// Queue the bytes an outside SPI slave answers with, one per transfer (with none queued, MISO's
    /// level is read).
    pub fn push_spi_response(&mut self, bytes: &[u8]) {
        self.io.spi.push_response(bytes);
    }

    // ----- pins ---------------------------------------------------------------------------------------

    /// Drain the pin changes the chip made (firmware writes, timer outputs), with their cycles.
    pub fn pin_changes(&mut self) -> impl Iterator<Item = PinChange> + '_ {
        self.io.gpio.drain_changes()
    }

    /// Pin changes lost because the queue was not drained.
    pub fn pin_changes_dropped(&self) -> u64 {
        self.io.gpio.dropped
    }

    fn check_pin(port: Port, bit: u8) -> Result<(), EmuError> {
        if bit > 7 || port.mask() & (1 << bit) == 0 {
            return Err(EmuError::NoSuchPin { port, bit });
        }
        Ok(())
    }

    /// Drive an input pin high or low from outside, now (a button, an encoder, a sensor).
    pub fn set_pin(&mut self, port: Port, bit: u8, high: bool) -> Result<(), EmuError> {
        Self::check_pin(port, bit)?;
        self.io.drive_pin(port, bit, Some(high), self.cpu.cycles);
        Ok(())
    }

    /// Stop driving a pin (it floats, or follows its pull-up).
    pub fn release_pin(&mut self, port: Port, bit: u8) -> Result<(), EmuError> {
        Self::check_pin(port, bit)?;
        self.io.drive_pin(port, bit, None, self.cpu.cycles);
        Ok(())
    }

    /// The level of a pin now.
    pub fn pin_level(&self, port: Port, bit: u8) -> Result<bool, EmuError> {
        Self::check_pin(port, bit)?;
        Ok(self.io.gpio.level(port, bit))
    }

    // ----- ADC ----------------------------------------------------------------------------------------

    /// Set the voltage on ADC0..ADC7.
    pub fn set_adc_voltage(&mut self, channel: u8, volts: f64) -> Result<(), EmuError> {
        if !volts.is_finite() {
            return Err(EmuError::BadVoltage { volts });
        }
        let slot = self.io.adc.inputs.get_mut(usize::from(channel)).ok_or(EmuError::NoSuchAdcChannel { channel })?;
        *slot = volts;
        Ok(())
    }

    /// Set AVcc (5 V by default) and the AREF pin voltage (5 V by default).
    pub fn set_adc_references(&mut self, avcc: f64, aref: f64) -> Result<(), EmuError> {
        for v in [avcc, aref] {
            if !v.is_finite() {
                return Err(EmuError::BadVoltage { volts: v });
            }
        }
        self.io.adc.avcc = avcc;
        self.io.adc.aref = aref;
        Ok(())
    }

    /// Set the die temperature the temperature sensor (ADC MUX 8) reports, in °C (25 by default).
    pub fn set_temperature(&mut self, celsius: f64) -> Result<(), EmuError> {
        if !celsius.is_finite() {
            return Err(EmuError::BadVoltage { volts: celsius });
        }
        self.io.adc.temperature_c = celsius;
        Ok(())
    }

    // ----- memories -----------------------------------------------------------------------------------

    /// The EEPROM contents (1024 bytes).
    pub fn eeprom(&self) -> &[u8] {
        &self.io.eeprom.data[..]
    }

    /// Load EEPROM contents from address 0 (a saved policy); bytes past `data` are erased (0xFF).
    pub fn load_eeprom(&mut self, data: &[u8]) -> Result<(), EmuError> {
        if data.len() > EEPROM_SIZE {
            return Err(EmuError::EepromImageTooLarge { len: data.len(), capacity: EEPROM_SIZE });
        }
        let cells = &mut self.io.eeprom.data;
        cells[..data.len()].copy_from_slice(data);
        cells[data.len()..].fill(0xFF);
        Ok(())
    }

    /// EEPROM writes completed since the board was made.
    pub fn eeprom_writes(&self) -> u64 {
        self.io.eeprom.writes
    }

    /// SRAM, data addresses 0x100..=0x8FF.
    pub fn sram(&self) -> &[u8] {
        &self.io.sram()[..]
    }

    /// Sets all of SRAM to `ram`'s pattern: after a reset, before the first instruction, it shows
    /// whether the firmware's start-up sets what it uses (avr-gcc's crt clears .bss and copies
    /// .data; code built otherwise may not).
    pub fn fill_power_on_ram(&mut self, ram: crate::power_on_ram::PowerOnRam) {
        ram.apply(&mut self.io.sram_mut()[..]);
    }
}
