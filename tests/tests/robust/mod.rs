//! The robustness harness every committed firmware image goes through, in the emulator (issue 4,
//! "Robustness of the device side").
//!
//! Each image is fed a long seeded stream in its own wire (tether-protocol frames, Firmata, or, for an
//! image that takes no input, line noise and random pin levels) mixing random bytes, corrupted frames,
//! oversize frames and valid requests with out-of-range values, interleaved with valid requests whose
//! replies are checked. The harness checks that it:
//! - never resets: no watchdog reset, no boot message unasked (every reply is predicted, a second
//!   Identity or REPORT_VERSION is not), the PIC's PC never back at the reset vector, the images' own
//!   start counters (`io_boots`, `fm_boots`) at 1;
//! - never hangs: every reply within a bound of emulated cycles (its bytes on the wire and a quarter
//!   second);
//! - never overflows its stack or writes outside its data: AVR free SRAM painted before the first
//!   instruction and read back against the end of the globals (`_end`), SP sampled; the PIC's 8-level
//!   hardware stack peak and overflow count; the emulator's stray-write watch (`budget::stray`);
//! - keeps answering valid requests correctly, and reports the errors it counted when asked (io-server's
//!   counters against what the stream injected; other images' own loss counters read from RAM).
//!
//! Frames per image: `TETHER_ROBUST_FRAMES` (default [`DEFAULT_FRAMES`], what CI runs); the seed:
//! `TETHER_ROBUST_SEED`. Adding an image is one line in `tests/tests/robust_images.rs`.

#![allow(dead_code)] // each test binary uses part of it

pub mod chip;
pub mod compact_q;
pub mod crawler_q;
pub mod firmata;
pub mod io_server;
pub mod quiet;
pub mod tether;

use chip::Chip;

/// Units per image in CI.
pub const DEFAULT_FRAMES: u64 = 100_000;
/// The stream's seed unless `TETHER_ROBUST_SEED` says otherwise.
pub const DEFAULT_SEED: u64 = 0x7E7E_5EED;

/// How an image is spoken to, and the model of what it answers.
#[derive(Debug, Clone, Copy)]
pub enum Wire {
    /// io-server's tether protocol (pins, servos, robot steps, error counters).
    IoServer(io_server::IoServerSpec),
    /// compact-q's supervision commands, learning all along (compact-q, and float-q on its main loop).
    CompactQ(compact_q::CompactQSpec),
    /// crawler-q: learning on its own, its table reported unasked.
    CrawlerQ,
    /// Firmata 2.5.
    Firmata,
    /// No input at all: line noise and pin levels, the marker's timing watched.
    Quiet(quiet::QuietSpec),
}

/// Frames per image for this run.
pub fn frames() -> u64 {
    std::env::var("TETHER_ROBUST_FRAMES")
        .ok()
        .and_then(|v| v.replace('_', "").parse().ok())
        .unwrap_or(DEFAULT_FRAMES)
}

fn seed() -> u64 {
    std::env::var("TETHER_ROBUST_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_SEED)
}

/// Runs the harness on `firmware/images/<image>` spoken to over `wire`; panics on the first failure.
pub fn run(image: &str, wire: Wire) {
    let frames = frames();
    let seed = seed();
    let chip = Chip::load(image);
    let (chip, summary) = match wire {
        Wire::IoServer(spec) => {
            drive_tether(chip, &mut io_server::IoServer::new(spec), frames, seed)
        }
        Wire::CompactQ(spec) => {
            drive_tether(chip, &mut compact_q::CompactQ::new(spec), frames, seed)
        }
        Wire::CrawlerQ => drive_tether(chip, &mut crawler_q::CrawlerQ::default(), frames, seed),
        Wire::Firmata => firmata::drive(chip, frames, seed),
        Wire::Quiet(spec) => {
            let mut chip = chip;
            let s = quiet::drive(&mut chip, Chip::load(image), &spec, frames, seed);
            (chip, s)
        }
    };
    let health = chip.check_health();
    let dropped = chip.uart_dropped();
    let seconds = {
        let mut chip = chip;
        chip.board().seconds()
    };
    println!(
        "{image} (seed {seed:#x}): {summary}; {health}; emulated UART losses {dropped:?}; {seconds:.1} emulated s"
    );
}

fn drive_tether(
    chip: Chip,
    model: &mut dyn tether::Model,
    frames: u64,
    seed: u64,
) -> (Chip, String) {
    let mut host = tether::Host::new(chip);
    let summary = tether::drive(&mut host, model, frames, seed);
    assert_eq!(
        host.chip.uart_dropped().1,
        0,
        "UART input the emulated receiver refused"
    );
    (host.chip, summary)
}

/// One `#[test]` per image: `name: "mcu/file", Wire::...;`.
#[macro_export]
macro_rules! robust_images {
    ($($(#[$attr:meta])* $name:ident: $image:literal, $wire:expr;)*) => {
        $(
            $(#[$attr])*
            #[test]
            fn $name() {
                robust::run($image, $wire);
            }
        )*
    };
}
