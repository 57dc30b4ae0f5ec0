//! One interface over both emulated MCUs, so a link, a world or a test can drive either board without
//! knowing which it is (it learns the MCU from [`Board::mcu`], as a host learns it from Identity).
//!
//! Time is counted in the board's own cycles: CPU clocks on the ATmega328P, instruction cycles (4
//! oscillator clocks) on the PIC16F877; [`Board::cycle_hz`] converts either to seconds.

use crate::EmuError;
use crate::avr::{self, Atmega328p};
use crate::pic14::{self, Pic16f877};

/// Which MCU a board emulates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum McuKind {
    /// ATmega328P (Arduino Uno).
    Atmega328p,
    /// PIC16F877 (the Alice micro-robot).
    Pic16f877,
}

impl McuKind {
    /// The name used on the command line and in device specs (`atmega328p`, `pic16f877`).
    pub const fn name(self) -> &'static str {
        match self {
            McuKind::Atmega328p => "atmega328p",
            McuKind::Pic16f877 => "pic16f877",
        }
    }
}

/// A port letter; each MCU has a subset (ATmega328P: B, C, D; PIC16F877: A to E).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PortName {
    /// Port A.
    A,
    /// Port B.
    B,
    /// Port C.
    C,
    /// Port D.
    D,
    /// Port E.
    E,
}

impl PortName {
    /// The letter, for messages.
    pub const fn letter(self) -> char {
        match self {
            PortName::A => 'A',
            PortName::B => 'B',
            PortName::C => 'C',
            PortName::D => 'D',
            PortName::E => 'E',
        }
    }
}

/// One pin: a port and a bit (0..7) in it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Pin {
    /// Port.
    pub port: PortName,
    /// Bit within the port.
    pub bit: u8,
}

impl Pin {
    /// A pin from its port and bit.
    pub const fn new(port: PortName, bit: u8) -> Self {
        Self { port, bit }
    }
}

impl std::fmt::Display for Pin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "P{}{}", self.port.letter(), self.bit)
    }
}

/// A pin's level changed, at a cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PinEdge {
    /// Board cycle of the change.
    pub cycle: u64,
    /// The pin.
    pub pin: Pin,
    /// New level.
    pub high: bool,
}

/// Why [`Board::run_until`] returned, in terms common to both MCUs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum BoardStop {
    /// The requested cycle was reached.
    CycleLimit,
    /// The core sleeps and only the outside (a pin, UART input) can wake it; only for an unbounded run.
    Asleep,
    /// The program ended: `cli; sleep` on the AVR (the simavr convention).
    Halted,
    /// The watchdog reset the chip.
    WatchdogReset,
    /// Any other stop of the underlying board (a breakpoint, a BREAK instruction).
    Other,
}

/// An emulated MCU board as the outside sees it: time, UART, pins, ADC and EEPROM.
pub trait Board: Send + std::fmt::Debug {
    /// The MCU emulated.
    fn mcu(&self) -> McuKind;
    /// Board cycles per second of emulated time.
    fn cycle_hz(&self) -> u64;
    /// Cycles since power-on.
    fn cycles(&self) -> u64;
    /// Seconds of emulated time since power-on.
    fn seconds(&self) -> f64 {
        self.cycles() as f64 / self.cycle_hz() as f64
    }
    /// Run until the cycle counter reaches `cycle` (or the board stops for another reason).
    fn run_until(&mut self, cycle: u64) -> Result<BoardStop, EmuError>;
    /// Power-cycle the chip: the cycle counter restarts at 0; flash and EEPROM are kept.
    fn reset(&mut self);
    /// Fill data RAM with a power-on pattern (undefined on a chip; [`Board::reset`] clears it): call it
    /// after a reset, before the first instruction, to see whether the firmware sets what it uses.
    fn fill_power_on_ram(&mut self, ram: crate::power_on_ram::PowerOnRam);
    /// Move the bytes the firmware transmitted, each with the cycle its stop bit ended, into `out`.
    fn drain_uart_output(&mut self, out: &mut Vec<(u64, u8)>);
    /// Finish sending the byte the transmitter holds, now, as if its frame had ended: for a board that
    /// stopped for good (`cli; sleep`), so its last byte is not lost. Boards whose transmitter runs on
    /// while halted need nothing here.
    fn flush_uart_tx(&mut self) {}
    /// Send bytes to the firmware back to back at its own baud rate, starting now.
    fn push_uart_input(&mut self, bytes: &[u8]);
    /// Bytes pushed that the receiver has not yet taken off the line.
    fn uart_input_pending(&self) -> usize;
    /// The firmware's current baud rate (from its baud registers).
    fn uart_baud(&self) -> f64;
    /// Move the pin changes the firmware made, with their cycles, into `out`.
    fn drain_pin_edges(&mut self, out: &mut Vec<PinEdge>);
    /// Drive an input pin from outside, now.
    fn set_pin(&mut self, pin: Pin, high: bool) -> Result<(), EmuError>;
    /// Stop driving a pin from outside.
    fn release_pin(&mut self, pin: Pin) -> Result<(), EmuError>;
    /// The level of a pin now.
    fn pin_level(&self, pin: Pin) -> Result<bool, EmuError>;
    /// Set the voltage on an ADC input channel.
    fn set_adc_voltage(&mut self, channel: u8, volts: f64) -> Result<(), EmuError>;
    /// The EEPROM contents.
    fn eeprom(&self) -> &[u8];
    /// Load EEPROM contents from address 0; bytes past `data` are erased (0xFF).
    fn load_eeprom(&mut self, data: &[u8]) -> Result<(), EmuError>;
    /// EEPROM writes completed (wear).
    fn eeprom_writes(&self) -> u64;
}

fn avr_port(port: PortName) -> Result<avr::peripherals::gpio::Port, EmuError> {
    use avr::peripherals::gpio::Port;
    match port {
        PortName::B => Ok(Port::B),
        PortName::C => Ok(Port::C),
        PortName::D => Ok(Port::D),
        other => Err(EmuError::NoSuchPort { mcu: "ATmega328P", port: other.letter() }),
    }
}

fn from_avr_port(port: avr::peripherals::gpio::Port) -> PortName {
    use avr::peripherals::gpio::Port;
    match port {
        Port::B => PortName::B,
        Port::C => PortName::C,
        Port::D => PortName::D,
    }
}

impl Board for Atmega328p {
    fn mcu(&self) -> McuKind {
        McuKind::Atmega328p
    }
    fn cycle_hz(&self) -> u64 {
        self.clock_hz()
    }
    fn cycles(&self) -> u64 {
        Atmega328p::cycles(self)
    }
    fn run_until(&mut self, cycle: u64) -> Result<BoardStop, EmuError> {
        Ok(match Atmega328p::run_until(self, cycle)? {
            avr::RunStop::CycleLimit => BoardStop::CycleLimit,
            avr::RunStop::Asleep => BoardStop::Asleep,
            avr::RunStop::SleepingInterruptsOff => BoardStop::Halted,
            avr::RunStop::WatchdogReset => BoardStop::WatchdogReset,
            _ => BoardStop::Other,
        })
    }
    fn reset(&mut self) {
        Atmega328p::reset(self);
    }
    fn fill_power_on_ram(&mut self, ram: crate::power_on_ram::PowerOnRam) {
        Atmega328p::fill_power_on_ram(self, ram);
    }
    fn drain_uart_output(&mut self, out: &mut Vec<(u64, u8)>) {
        out.extend(self.uart_output());
    }
    fn flush_uart_tx(&mut self) {
        Atmega328p::flush_uart_tx(self);
    }
    fn push_uart_input(&mut self, bytes: &[u8]) {
        Atmega328p::push_uart_input(self, bytes);
    }
    fn uart_input_pending(&self) -> usize {
        Atmega328p::uart_input_pending(self)
    }
    fn uart_baud(&self) -> f64 {
        Atmega328p::uart_baud(self)
    }
    fn drain_pin_edges(&mut self, out: &mut Vec<PinEdge>) {
        out.extend(self.pin_changes().map(|c| PinEdge {
            cycle: c.cycle,
            pin: Pin::new(from_avr_port(c.port), c.bit),
            high: c.high,
        }));
    }
    fn set_pin(&mut self, pin: Pin, high: bool) -> Result<(), EmuError> {
        Atmega328p::set_pin(self, avr_port(pin.port)?, pin.bit, high)
    }
    fn release_pin(&mut self, pin: Pin) -> Result<(), EmuError> {
        Atmega328p::release_pin(self, avr_port(pin.port)?, pin.bit)
    }
    fn pin_level(&self, pin: Pin) -> Result<bool, EmuError> {
        Atmega328p::pin_level(self, avr_port(pin.port)?, pin.bit)
    }
    fn set_adc_voltage(&mut self, channel: u8, volts: f64) -> Result<(), EmuError> {
        Atmega328p::set_adc_voltage(self, channel, volts)
    }
    fn eeprom(&self) -> &[u8] {
        Atmega328p::eeprom(self)
    }
    fn load_eeprom(&mut self, data: &[u8]) -> Result<(), EmuError> {
        Atmega328p::load_eeprom(self, data)
    }
    fn eeprom_writes(&self) -> u64 {
        Atmega328p::eeprom_writes(self)
    }
}

fn pic_port(port: PortName) -> pic14::Port {
    match port {
        PortName::A => pic14::Port::A,
        PortName::B => pic14::Port::B,
        PortName::C => pic14::Port::C,
        PortName::D => pic14::Port::D,
        PortName::E => pic14::Port::E,
    }
}

fn from_pic_port(port: pic14::Port) -> PortName {
    match port {
        pic14::Port::A => PortName::A,
        pic14::Port::B => PortName::B,
        pic14::Port::C => PortName::C,
        pic14::Port::D => PortName::D,
        pic14::Port::E => PortName::E,
    }
}

impl Board for Pic16f877 {
    fn mcu(&self) -> McuKind {
        McuKind::Pic16f877
    }
    fn cycle_hz(&self) -> u64 {
        // One instruction cycle is four oscillator clocks.
        (self.clock_hz() / 4).max(1)
    }
    fn cycles(&self) -> u64 {
        Pic16f877::cycles(self)
    }
    fn run_until(&mut self, cycle: u64) -> Result<BoardStop, EmuError> {
        Ok(match Pic16f877::run_until(self, cycle)? {
            pic14::RunStop::CycleLimit => BoardStop::CycleLimit,
            pic14::RunStop::Asleep => BoardStop::Asleep,
            pic14::RunStop::WatchdogReset => BoardStop::WatchdogReset,
            _ => BoardStop::Other,
        })
    }
    fn reset(&mut self) {
        Pic16f877::reset(self);
    }
    fn fill_power_on_ram(&mut self, ram: crate::power_on_ram::PowerOnRam) {
        Pic16f877::fill_power_on_ram(self, ram);
    }
    fn drain_uart_output(&mut self, out: &mut Vec<(u64, u8)>) {
        out.extend(self.uart_output());
    }
    fn push_uart_input(&mut self, bytes: &[u8]) {
        Pic16f877::push_uart_input(self, bytes);
    }
    fn uart_input_pending(&self) -> usize {
        Pic16f877::uart_input_pending(self)
    }
    fn uart_baud(&self) -> f64 {
        Pic16f877::uart_baud(self)
    }
    fn drain_pin_edges(&mut self, out: &mut Vec<PinEdge>) {
        out.extend(self.pin_changes().map(|c| PinEdge {
            cycle: c.cycle,
            pin: Pin::new(from_pic_port(c.port), c.bit),
            high: c.high,
        }));
    }
    fn set_pin(&mut self, pin: Pin, high: bool) -> Result<(), EmuError> {
        Pic16f877::set_pin(self, pic_port(pin.port), pin.bit, high)
    }
    fn release_pin(&mut self, pin: Pin) -> Result<(), EmuError> {
        Pic16f877::release_pin(self, pic_port(pin.port), pin.bit)
    }
    fn pin_level(&self, pin: Pin) -> Result<bool, EmuError> {
        Pic16f877::pin_level(self, pic_port(pin.port), pin.bit)
    }
    fn set_adc_voltage(&mut self, channel: u8, volts: f64) -> Result<(), EmuError> {
        Pic16f877::set_adc_voltage(self, channel, volts)
    }
    fn eeprom(&self) -> &[u8] {
        Pic16f877::eeprom(self)
    }
    fn load_eeprom(&mut self, data: &[u8]) -> Result<(), EmuError> {
        Pic16f877::load_eeprom(self, data)
    }
    fn eeprom_writes(&self) -> u64 {
        Pic16f877::eeprom_writes(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_boards_answer_through_the_trait() {
        let mut avr = Atmega328p::new();
        avr.load_flash(&[0xFF, 0xCF]).unwrap(); // rjmp .-2: spin in place (erased AVR flash is no instruction)
        let boards: Vec<Box<dyn Board>> = vec![Box::new(avr), Box::new(Pic16f877::new())];
        for mut b in boards {
            assert_eq!(b.cycles(), 0);
            b.set_adc_voltage(0, 2.5).unwrap();
            b.set_pin(Pin::new(PortName::B, 0), true).unwrap();
            assert!(b.pin_level(Pin::new(PortName::B, 0)).unwrap());
            b.run_until(1000).unwrap();
            assert!(b.cycles() >= 1000);
        }
        assert_eq!(Pic16f877::new().cycle_hz(), 1_000_000);
        let mut avr = Atmega328p::new();
        assert!(matches!(
            Board::set_pin(&mut avr, Pin::new(PortName::A, 0), true),
            Err(EmuError::NoSuchPort { port: 'A', .. })
        ));
    }
}
