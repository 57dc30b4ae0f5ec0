//! The PIC16F877 board: core + register file + peripherals, and what the outside drives. The outside
//! API has the ATmega328P board's names (`load_flash`, `run_until`, `uart_output`, `push_uart_input`,
//! `set_pin`, `pin_changes`, `eeprom`, `load_eeprom`), so a world or a link can drive either.
//!
//! Time is counted in instruction cycles (4 oscillator clocks): at the default 4 MHz one cycle is 1 us.
//!
//! Run loop: the core runs batches up to the cycle limit or the next peripheral event (the scheduler's
//! deadline); the board services the events and goes on. A sleeping core does not run: the board jumps
//! the cycle counter to the next event that can wake it (the watchdog, an EEPROM write; TMR0 and the
//! USART stop with the instruction clock) and lets the core wake when an enabled flag is up.
//! Simplification: the oscillator start-up timer (1024 clocks from SLEEP with XT) and the power-up
//! timer are not added.

use crate::EmuError;
use crate::pic14::bus::Bus;
use crate::pic14::cpu::{Cpu, CpuState, NO_BREAK, PC_MASK, StackReport, Stop};
use crate::pic14::io::Io;
use crate::pic14::peripherals::eeprom::EEPROM_SIZE;
use crate::pic14::peripherals::gpio::{PinChange, Port};
use crate::pic14::regs::config;

/// The clock of the Alice robot's PIC16F877: 4 MHz, 1 instruction cycle per microsecond.
pub const DEFAULT_CLOCK_HZ: u64 = 4_000_000;
/// Instructions a program-memory read makes the core ignore after the one that sets EECON1.RD.
const PROGRAM_READ_IGNORED: u16 = 2;
/// RC6, the USART's TX pin (driven by the USART while SPEN is set).
const TX_PIN_BIT: u8 = 6;

/// Why a run returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum RunStop {
    /// The requested cycle was reached.
    CycleLimit,
    /// The core sleeps and nothing scheduled can wake it (no watchdog, no enabled interrupt that a
    /// peripheral will raise): only the outside can. Returned only for a run without a finite limit.
    Asleep,
    /// The watchdog reset the chip; the program restarts from address 0 on the next run.
    WatchdogReset,
    /// [`Pic16f877::run_until_pc`]: the PC reached the address (the instruction there has not run).
    PcReached,
}

/// A PIC16F877 with its peripherals.
#[derive(Debug, Clone)]
pub struct Pic16f877 {
    cpu: Cpu,
    io: Io,
    clock_hz: u64,
    watchdog_resets: u64,
}

impl Default for Pic16f877 {
    fn default() -> Self {
        Self::new()
    }
}

impl Pic16f877 {
    /// A 4 MHz board with erased program memory and EEPROM, just powered on.
    pub fn new() -> Self {
        Self::with_clock(DEFAULT_CLOCK_HZ)
    }

    /// A board whose oscillator runs at `hz` (at least 4 Hz: one instruction cycle is 4 clocks).
    pub fn with_clock(hz: u64) -> Self {
        let hz = hz.max(4);
        let mut board = Self { cpu: Cpu::new(), io: Io::new(hz), clock_hz: hz, watchdog_resets: 0 };
        board.reset();
        board
    }

    /// Oscillator frequency in Hz.
    pub fn clock_hz(&self) -> u64 {
        self.clock_hz
    }

    /// Load program memory (14-bit words from address 0) and power-cycle the chip. The configuration
    /// word stays as it was (erased: watchdog on, as on a blank chip) unless set with
    /// [`Pic16f877::set_config`].
    pub fn load_flash(&mut self, words: &[u16]) -> Result<(), EmuError> {
        self.cpu.load_flash(words)?;
        self.reset();
        Ok(())
    }

    /// Set the configuration word (address 0x2007; WDTE enables the watchdog) and power-cycle.
    pub fn set_config(&mut self, word: u16) {
        self.cpu.set_config(word);
        self.reset();
    }

    /// Power cycle: cycles restart at 0, RAM and latches are cleared, registers take their power-on
    /// values; program memory, the configuration word, the EEPROM and what the outside drives are kept.
    pub fn reset(&mut self) {
        self.cpu.power_on_reset();
        self.cpu.cycles = 0;
        self.io.watchdog.enabled = self.cpu.config() & config::WDTE != 0;
        self.io.power_on(0);
    }

    /// Sets every general-purpose RAM byte (and the shared area) to `value`. Power-on RAM is undefined
    /// on the chip, and [`Pic16f877::reset`] clears it; filling it after a reset, before the first
    /// instruction, shows whether firmware initialises what it uses (sdcc's pic14 start-up clears
    /// nothing it has no initial value for).
    pub fn fill_ram(&mut self, value: u8) {
        self.io.fill_ram(value);
    }

    /// Sets every general-purpose RAM byte to `ram`'s pattern (as [`Pic16f877::fill_ram`]: after a
    /// reset, before the first instruction).
    pub fn fill_power_on_ram(&mut self, ram: crate::power_on_ram::PowerOnRam) {
        self.io.fill_power_on_ram(ram);
    }

    /// Run until the cycle counter reaches `limit` (an instruction that starts before it finishes past
    /// it), or the watchdog resets the chip, or the core sleeps with nothing to wake it.
    pub fn run_until(&mut self, limit: u64) -> Result<RunStop, EmuError> {
        loop {
            self.io.service(self.cpu.cycles);
            if let Some(addr) = self.io.eeprom.take_program_read() {
                self.read_program_word(addr);
                continue;
            }
            if self.io.take_watchdog(self.cpu.cycles) {
                if self.cpu.state == CpuState::Sleeping {
                    self.cpu.watchdog_wake();
                    self.io.wake(self.cpu.cycles);
                } else {
                    self.cpu.watchdog_reset();
                    self.io.reset_registers(self.cpu.cycles);
                    self.watchdog_resets += 1;
                    return Ok(RunStop::WatchdogReset);
                }
            }
            if self.cpu.cycles >= limit {
                return Ok(RunStop::CycleLimit);
            }
            if self.cpu.state == CpuState::Sleeping {
                if self.io.wake_pending() {
                    self.io.wake(self.cpu.cycles);
                } else {
                    let next = self.io.deadline();
                    if next == u64::MAX && limit == u64::MAX {
                        return Ok(RunStop::Asleep);
                    }
                    self.cpu.cycles = next.min(limit).max(self.cpu.cycles);
                    continue;
                }
            }
            match self.cpu.run(&mut self.io, limit)? {
                Stop::Breakpoint => return Ok(RunStop::PcReached),
                Stop::Deadline | Stop::Sleeping | Stop::Stepped => {}
            }
        }
    }

    /// EECON1.RD with EEPGD asked for the program-memory word at `addr`: it lands in EEDATH:EEDATA, and
    /// the two instructions after the one that set RD are ignored ("the microcontroller will use the next
    /// two instruction cycles to read the data", datasheet 4.5), one cycle each.
    fn read_program_word(&mut self, addr: u16) {
        let word = self.cpu.flash_word(addr);
        self.io.eeprom.program_word_read(word);
        self.cpu.pc = self.cpu.pc.wrapping_add(PROGRAM_READ_IGNORED) & PC_MASK;
        self.cpu.cycles += u64::from(PROGRAM_READ_IGNORED);
    }

    /// As [`Pic16f877::run_until`], but stop when the PC reaches `pc` (a word address, for example a
    /// label's from the .cod / .map file) before the instruction there runs.
    pub fn run_until_pc(&mut self, pc: u16, limit: u64) -> Result<RunStop, EmuError> {
        self.cpu.break_pc = pc;
        let r = self.run_until(limit);
        self.cpu.break_pc = NO_BREAK;
        r
    }

    /// Run for `cycles` more cycles.
    pub fn run_for(&mut self, cycles: u64) -> Result<RunStop, EmuError> {
        self.run_until(self.cpu.cycles.saturating_add(cycles))
    }

    /// Instruction cycles since power-on.
    pub fn cycles(&self) -> u64 {
        self.cpu.cycles
    }

    /// Seconds of emulated time since power-on.
    pub fn seconds(&self) -> f64 {
        self.cpu.cycles as f64 * 4.0 / self.clock_hz as f64
    }

    /// The core.
    pub fn cpu(&self) -> &Cpu {
        &self.cpu
    }

    /// The core, to change registers or set [`Cpu::stop_on_stack_overflow`].
    pub fn cpu_mut(&mut self) -> &mut Cpu {
        &mut self.cpu
    }

    /// The register file and peripherals.
    pub fn io(&self) -> &Io {
        &self.io
    }

    /// What the hardware stack went through (depth, peak, overflows, underflows).
    pub fn stack_report(&self) -> StackReport {
        self.cpu.stack_report()
    }

    /// Watchdog resets since the board was made.
    pub fn watchdog_resets(&self) -> u64 {
        self.watchdog_resets
    }

    /// Arms the stray-write watch ([`crate::budget::stray`]): a store to any general-purpose register
    /// outside `allocated` (`(start, bytes)` of the map's data sections,
    /// [`crate::budget::stray::allocated_data`]) is counted from now on.
    pub fn watch_stray_writes(&mut self, allocated: &[(u16, u16)]) {
        self.io.watch_stray_writes(allocated);
    }

    /// What the stray-write watch has seen since it was armed.
    pub fn stray_writes(&self) -> crate::budget::StrayWrites {
        self.io.stray_writes()
    }

    /// A register as the firmware would read it now (9-bit data address; INDF reads 0), without side
    /// effects.
    pub fn register(&self, addr: u16) -> u8 {
        match (addr & 0x7F) as u8 {
            crate::pic14::regs::INDF_OFFSET => 0,
            crate::pic14::regs::PCL_OFFSET => self.cpu.pc as u8,
            crate::pic14::regs::STATUS_OFFSET => self.cpu.status,
            crate::pic14::regs::FSR_OFFSET => self.cpu.fsr,
            crate::pic14::regs::PCLATH_OFFSET => self.cpu.pclath,
            _ => self.io.peek(addr, self.cpu.cycles),
        }
    }

    // ----- UART ---------------------------------------------------------------------------------------

    /// Drain the bytes the firmware transmitted, each with the cycle its stop bit ended.
    pub fn uart_output(&mut self) -> impl Iterator<Item = (u64, u8)> + '_ {
        self.io.usart.drain_output()
    }

    /// Send bytes to the firmware back to back at its own baud rate, starting now.
    pub fn push_uart_input(&mut self, bytes: &[u8]) {
        self.io.push_uart_input(bytes, self.cpu.cycles);
    }

    /// Send one byte, after any already pushed, whose stop bit is 0: it is received (RCIF) with
    /// RCSTA.FERR reading 1 while it is the byte RCREG gives next (datasheet 10.2.2).
    pub fn push_uart_framing_error(&mut self, byte: u8) {
        self.io.push_uart_framing_error(byte, self.cpu.cycles);
    }

    /// Bytes pushed that the receiver has not yet taken off the line.
    pub fn uart_input_pending(&self) -> usize {
        self.io.usart.input_pending()
    }

    /// The firmware's current baud rate (from SPBRG and BRGH).
    pub fn uart_baud(&self) -> f64 {
        self.io.usart.baud(self.io.instruction_hz())
    }

    /// UART bytes lost: (output not drained, input refused because its queue was full, overruns).
    pub fn uart_dropped(&self) -> (u64, u64, u64) {
        let u = &self.io.usart;
        (u.output_dropped, u.input_dropped, u.overruns)
    }

    // ----- pins ---------------------------------------------------------------------------------------

    /// Drain the pin changes the firmware made, with their cycles.
    pub fn pin_changes(&mut self) -> impl Iterator<Item = PinChange> + '_ {
        self.io.gpio.drain_changes()
    }

    fn check_pin(port: Port, bit: u8) -> Result<(), EmuError> {
        if bit > 7 || port.mask() & (1 << bit) == 0 {
            return Err(EmuError::NoSuchPicPin { port, bit });
        }
        Ok(())
    }

    /// Drive an input pin high or low from outside, now.
    pub fn set_pin(&mut self, port: Port, bit: u8, high: bool) -> Result<(), EmuError> {
        Self::check_pin(port, bit)?;
        self.io.drive_pin(port, bit, Some(high), self.cpu.cycles);
        Ok(())
    }

    /// Stop driving a pin.
    pub fn release_pin(&mut self, port: Port, bit: u8) -> Result<(), EmuError> {
        Self::check_pin(port, bit)?;
        self.io.drive_pin(port, bit, None, self.cpu.cycles);
        Ok(())
    }

    /// The level of a pin now.
    pub fn pin_level(&self, port: Port, bit: u8) -> Result<bool, EmuError> {
        Self::check_pin(port, bit)?;
        if port == Port::C && bit == TX_PIN_BIT && self.io.usart.drives_tx_pin() {
            return Ok(self.io.usart.tx_level(self.cpu.cycles));
        }
        Ok(self.io.gpio.ports[port.index()].levels(port.mask()) & (1 << bit) != 0)
    }

    // ----- ADC ----------------------------------------------------------------------------------------

    /// Set the voltage on AN0..AN7 (AN3 / AN2 are also VREF+ / VREF- when ADCON1 selects them).
    pub fn set_adc_voltage(&mut self, channel: u8, volts: f64) -> Result<(), EmuError> {
        if !volts.is_finite() {
            return Err(EmuError::BadVoltage { volts });
        }
        let slot = self.io.adc.inputs.get_mut(usize::from(channel)).ok_or(EmuError::NoSuchPicAdcChannel { channel })?;
        *slot = volts;
        Ok(())
    }

    // ----- memories -----------------------------------------------------------------------------------

    /// The EEPROM contents (256 bytes).
    pub fn eeprom(&self) -> &[u8] {
        &self.io.eeprom.data[..]
    }

    /// Load EEPROM contents from address 0; bytes past `data` are erased (0xFF).
    pub fn load_eeprom(&mut self, data: &[u8]) -> Result<(), EmuError> {
        if data.len() > EEPROM_SIZE {
            return Err(EmuError::PicEepromImageTooLarge { len: data.len(), capacity: EEPROM_SIZE });
        }
        let cells = &mut self.io.eeprom.data;
        cells[..data.len()].copy_from_slice(data);
        cells[data.len()..].fill(0xFF);
        Ok(())
    }

    /// EEPROM writes completed.
    pub fn eeprom_writes(&self) -> u64 {
        self.io.eeprom.writes
    }
}
