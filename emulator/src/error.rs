//! The emulator's error type: the core's errors folded in, plus the board's own.

use crate::avr::CoreError;
use crate::avr::peripherals::gpio::Port;

/// What can go wrong driving an emulated board. Bad input is an error, never a panic.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EmuError {
    /// The AVR core stopped on an error (bad instruction, access outside memory, image too large).
    #[error(transparent)]
    Core(#[from] CoreError),
    /// The PIC16F877 core stopped on an error (invalid instruction, stack overflow it was told to stop
    /// on, image too large).
    #[error(transparent)]
    Pic14(#[from] crate::pic14::CoreError),
    /// A pin that the port does not have (bit past 7, or PC7, which the ATmega328P lacks).
    #[error("pin P{port:?}{bit} does not exist on the ATmega328P (PB0..7, PC0..6, PD0..7)")]
    NoSuchPin {
        /// Port asked for.
        port: Port,
        /// Bit asked for.
        bit: u8,
    },
    /// An ADC channel past ADC7.
    #[error("ADC channel {channel} does not exist: the ATmega328P has ADC0..ADC7")]
    NoSuchAdcChannel {
        /// Channel asked for.
        channel: u8,
    },
    /// A voltage that is not a finite number.
    #[error("voltage {volts} is not a finite number of volts")]
    BadVoltage {
        /// The value given.
        volts: f64,
    },
    /// A port the board's MCU does not have (the ATmega328P has ports B, C and D only).
    #[error("port {port} does not exist on the {mcu}")]
    NoSuchPort {
        /// The MCU asked.
        mcu: &'static str,
        /// Port letter asked for.
        port: char,
    },
    /// A baud rate of zero for the outside party of the UART.
    #[error("baud rate 0 is not a rate; give the outside party's real baud (for example 115200)")]
    ZeroBaud,
    /// A pin the PIC16F877's port does not have (RA0..5, RB0..7, RC0..7, RD0..7, RE0..2).
    #[error("pin R{port:?}{bit} does not exist on the PIC16F877 (RA0..5, RB0..7, RC0..7, RD0..7, RE0..2)")]
    NoSuchPicPin {
        /// Port asked for.
        port: crate::pic14::Port,
        /// Bit asked for.
        bit: u8,
    },
    /// An ADC channel past AN7 on the PIC16F877.
    #[error("ADC channel {channel} does not exist: the PIC16F877 has AN0..AN7")]
    NoSuchPicAdcChannel {
        /// Channel asked for.
        channel: u8,
    },
    /// An EEPROM image larger than the PIC16F877's 256-byte EEPROM.
    #[error("EEPROM image is {len} bytes, but the PIC16F877 has only {capacity} bytes of EEPROM")]
    PicEepromImageTooLarge {
        /// Size of the image offered.
        len: usize,
        /// EEPROM size.
        capacity: usize,
    },
    /// An EEPROM image larger than the EEPROM.
    #[error("EEPROM image is {len} bytes, but the ATmega328P has only {capacity} bytes of EEPROM")]
    EepromImageTooLarge {
        /// Size of the image offered.
        len: usize,
        /// EEPROM size.
        capacity: usize,
    },
}
