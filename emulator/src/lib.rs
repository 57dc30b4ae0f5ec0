//! Cycle-exact microcontroller emulators for tether.
//!
//! `avr` holds the ATmega328P: a core generic over a narrow [`avr::bus::Bus`] trait, and a board that owns
//! memory and peripherals and implements that bus. `pic14` holds the PIC16F877 the same way, over its own
//! [`pic14::bus::Bus`].
#![deny(missing_docs)]

pub mod avr;
pub mod board;
pub mod budget;
pub mod error;
pub mod image;
pub mod opcode_table;
pub mod pic14;
pub mod power_on_ram;
pub mod rng;
pub mod scheduler;
pub mod world;

pub use error::EmuError;
