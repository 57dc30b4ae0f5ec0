//! What can go wrong opening or using a link, in words a user can act on.

use std::path::PathBuf;

/// Why a link could not be opened, read or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LinkError {
    /// The port exists but the user may not open it.
    #[error(
        "permission denied opening {path}: add yourself to the dialout group \
         (`sudo usermod -aG dialout $USER`, then log out and in again)"
    )]
    PermissionDenied {
        /// The port.
        path: PathBuf,
    },
    /// Another program has the port open.
    #[error(
        "{path} is busy: {holder} has it open; close that program (on Ubuntu, brltty grabs CH340, \
         CP210x and FTDI adapters: `sudo apt remove brltty`)"
    )]
    Busy {
        /// The port.
        path: PathBuf,
        /// Who holds it ("process 1234 (screen)"), or "another program" when that cannot be found.
        holder: String,
    },
    /// No port by that name.
    #[error("no such port {path}; ports present: {}", list_or_none(available))]
    NoSuchPort {
        /// The port asked for.
        path: PathBuf,
        /// The ports that do exist.
        available: Vec<String>,
    },
    /// The port opened but could not be set up (baud rate, raw mode).
    #[error("cannot set up {path}: {reason}")]
    Setup {
        /// The port.
        path: PathBuf,
        /// What the serial driver said.
        reason: String,
    },
    /// The device went away: a read saw EOF or EIO, or the port hung up. It was unplugged, reset
    /// with its USB chip, or the program behind a pty ended; reopening may bring it back.
    #[error("{path} went away (unplugged?)")]
    Gone {
        /// The port or link.
        path: PathBuf,
    },
    /// Any other I/O error on an open port.
    #[error("I/O error on {path}: {source}")]
    Io {
        /// The port.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// The emulated board stopped on an emulator error.
    #[error("emulated board: {0}")]
    Emulator(#[from] tether_emulator::EmuError),
    /// The image is an ELF for another machine than the AVR.
    #[error(
        "{path} is an ELF for machine {machine}, not an AVR (83): build it with avr-gcc -mmcu=atmega328p"
    )]
    WrongMcu {
        /// The image.
        path: PathBuf,
        /// Its ELF e_machine.
        machine: u16,
    },
    /// An ELF was given for the PIC16F877, which tether loads from Intel HEX.
    #[error(
        "{path} is an ELF; the PIC16F877 takes Intel HEX from gplink (sdcc -mpic14 -p16f877, see \
         firmware/pic14/README.md), and an AVR ELF wants emulated:atmega328p:<image>"
    )]
    NotPicHex {
        /// The image.
        path: PathBuf,
    },
    /// An Intel HEX given for one MCU reads as an image built for the other.
    #[error("{path} looks like an image for the {built_for}, not the {wanted} ({why}): run it with emulated:{hint}:<image>")]
    HexForOtherMcu {
        /// The image.
        path: PathBuf,
        /// The MCU it was asked to run on.
        wanted: &'static str,
        /// The MCU it looks built for.
        built_for: &'static str,
        /// The `emulated:` device name to use instead.
        hint: &'static str,
        /// What gave it away.
        why: String,
    },
    /// The firmware of the emulated board ended its run (`cli; sleep`): nothing will answer.
    #[error("the emulated firmware stopped (cli; sleep) at cycle {cycle}")]
    FirmwareStopped {
        /// The cycle it stopped at.
        cycle: u64,
    },
}

fn list_or_none(ports: &[String]) -> String {
    if ports.is_empty() {
        "none (is the board plugged in? `tether ports` lists them)".to_owned()
    } else {
        ports.join(", ")
    }
}

impl LinkError {
    /// Whether the device went away and reopening the same path may bring it back.
    pub fn is_gone(&self) -> bool {
        matches!(self, LinkError::Gone { .. } | LinkError::NoSuchPort { .. })
    }
}
