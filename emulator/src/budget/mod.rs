//! Budget tracking: how much of an MCU's flash, RAM, EEPROM and time a firmware image takes.
//!
//! - [`static_report`]: from the image file alone, what `avr-size` and the Arduino IDE print.
//! - [`planner`]: before writing firmware, whether a learner's table fits and how to lay it out.
//! - [`runtime`]: from running the image in the emulator, peak stack, step times, CPU load, UART and
//!   EEPROM use.
//! - [`limits`]: CI limits (`--max-flash 90%`) and what is over them.
//! - [`stray`]: stores outside the program's data (below SP on the AVR, unallocated registers on the PIC),
//!   counted by the emulator as they happen.

pub mod limits;
pub mod mcu;
pub mod pic_report;
pub mod pic_runtime;
pub mod planner;
pub mod runtime;
pub mod static_report;
pub mod stray;

pub use limits::{Overage, Percent, Resource};
pub use mcu::{MemoryMap, Mcu, RamRegion};
pub use pic_report::PicReport;
pub use planner::{Cell, Plan, Shape};
pub use runtime::{RunConfig, RunReport};
pub use static_report::{StaticReport, Usage};
pub use stray::{StrayWrite, StrayWrites};

/// Why a budget could not be computed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BudgetError {
    /// The image file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// What the OS said.
        source: std::io::Error,
    },
    /// The image did not load (truncated, not AVR, too large for the MCU...).
    #[error(transparent)]
    Image(#[from] crate::image::ImageError),
    /// An ELF file shorter than its own headers say: cut short in a copy or a download.
    #[error("the ELF file is truncated: it is {len} bytes but its headers reach byte {needed}; copy or rebuild it")]
    Truncated {
        /// The file's length.
        len: u64,
        /// How long its headers say it is, at least.
        needed: u64,
    },
    /// The ELF file's section headers could not be read (the loader read its program headers).
    #[error("malformed ELF section headers: {0}")]
    Sections(#[from] object::read::Error),
    /// [`StaticReport`] was asked for a non-AVR MCU ([`PicReport`] reads PIC images).
    #[error("StaticReport reads AVR images only; for {mcu} images use budget::PicReport (`tether budget --mcu {mcu}`)")]
    UnsupportedMcu {
        /// The MCU asked for.
        mcu: &'static str,
    },
    /// A cell type the planner does not know.
    #[error("unknown cell type {text:?}: use u8, i8, u16, i16 or f32")]
    UnknownCell {
        /// What was given.
        text: String,
    },
    /// A table with no states or no actions.
    #[error("a table needs at least one state and one action")]
    EmptyTable,
    /// states x actions x cell does not fit in 64 bits.
    #[error("states x actions x cell size overflows 64 bits: no memory anywhere holds that table")]
    TableTooLarge,
    /// The emulator stopped on an error while running the image.
    #[error("the emulator stopped at cycle {cycle}: {source}")]
    Emulator {
        /// When.
        cycle: u64,
        /// What.
        source: crate::EmuError,
    },
    /// `--until-symbol` names nothing in the image.
    #[error("the image has no function or label named {name}")]
    NoSuchSymbol {
        /// The name given.
        name: String,
    },
    /// A run with nothing to stop it.
    #[error("a run needs a limit: give a number of emulated seconds above zero")]
    NoRunLimit,
}
