//! The end-of-run JSON dump, written line for line as tools/simavr-oracle/oracle.c writes it so the two
//! compare with `diff`:
//!
//! ```text
//! {
//!   "stop": "sleep_cli",
//!   "cycles": 67993,
//!   "pc": 200,
//!   "sp": 2265,
//!   "sreg": 0,
//!   "regs": [0, 0, ..., 1],
//!   "sram_sha256": "<64 hex digits of data space 0x0100..=0x08FF>",
//!   "eeprom_sha256": "<64 hex digits of all 1024 bytes>"
//! }
//! ```
//!
//! `pc` is a word address (the CPU's own PC); with --dump-memory, "sram" and "eeprom" (hex) follow.
//!
//! The PIC16F877's dump ([`render_pic`]) has the same shape with the midrange core's state: `pc`, `w`,
//! `status`, `fsr`, `pclath`, the hardware stack (`stack`, oldest first, and its peak, overflows and
//! underflows), `watchdog_resets`, and `ram_sha256` over the 368 bytes of general-purpose RAM in address
//! order (0x20..0x7F, 0xA0..0xEF, 0x110..0x16F, 0x190..0x1EF: the order the gpsim differential suite
//! compares them in), `eeprom_sha256` over the 256 EEPROM bytes; "ram" and "eeprom" with --dump-memory.
use anyhow::{Context, Result};
use sha2::{Digest, Sha256};
use std::fmt::Write as _;
use super::End;
use tether_emulator::avr::Atmega328p;
use tether_emulator::pic14::Pic16f877;

/// The PIC16F877's general-purpose RAM as 9-bit data addresses (368 bytes; the shared 0x70..0x7F once).
const PIC_GPR: [std::ops::Range<u16>; 4] = [0x20..0x80, 0xA0..0xF0, 0x110..0x170, 0x190..0x1F0];

/// The name the dump (and the oracle) gives a way of stopping.
pub(super) fn stop_name(end: End) -> &'static str {
    match end {
        End::SleepCli => "sleep_cli",
        End::MaxCycles => "max_cycles",
        End::Symbol => "symbol",
        End::Asleep => "asleep",
    }
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().fold(String::with_capacity(bytes.len() * 2), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    })
}

/// The dump's text.
pub(super) fn render(stop: &str, board: &Atmega328p, memory: bool) -> String {
    let cpu = board.cpu();
    let regs: Vec<String> = cpu.regs.iter().map(u8::to_string).collect();
    let mut out = String::new();
    let _ = writeln!(out, "{{");
    let _ = writeln!(out, "  \"stop\": \"{stop}\",");
    let _ = writeln!(out, "  \"cycles\": {},", board.cycles());
    let _ = writeln!(out, "  \"pc\": {},", cpu.pc);
    let _ = writeln!(out, "  \"sp\": {},", cpu.sp);
    let _ = writeln!(out, "  \"sreg\": {},", cpu.sreg);
    let _ = writeln!(out, "  \"regs\": [{}],", regs.join(", "));
    let _ = writeln!(out, "  \"sram_sha256\": \"{}\",", hex(&Sha256::digest(board.sram())));
    let end = if memory { "," } else { "" };
    let _ = writeln!(out, "  \"eeprom_sha256\": \"{}\"{end}", hex(&Sha256::digest(board.eeprom())));
    if memory {
        let _ = writeln!(out, "  \"sram\": \"{}\",", hex(board.sram()));
        let _ = writeln!(out, "  \"eeprom\": \"{}\"", hex(board.eeprom()));
    }
    let _ = writeln!(out, "}}");
    out
}

/// The PIC16F877 dump's text (module docs).
pub(super) fn render_pic(stop: &str, board: &Pic16f877, memory: bool) -> String {
    let cpu = board.cpu();
    let stack = board.stack_report();
    let returns: Vec<String> = cpu.stack().map(|a| a.to_string()).collect();
    let ram: Vec<u8> = PIC_GPR.iter().flat_map(|r| r.clone()).map(|a| board.register(a)).collect();
    let mut out = String::new();
    let _ = writeln!(out, "{{");
    let _ = writeln!(out, "  \"stop\": \"{stop}\",");
    let _ = writeln!(out, "  \"cycles\": {},", board.cycles());
    let _ = writeln!(out, "  \"pc\": {},", cpu.pc);
    let _ = writeln!(out, "  \"w\": {},", cpu.w);
    let _ = writeln!(out, "  \"status\": {},", cpu.status);
    let _ = writeln!(out, "  \"fsr\": {},", cpu.fsr);
    let _ = writeln!(out, "  \"pclath\": {},", cpu.pclath);
    let _ = writeln!(out, "  \"stack\": [{}],", returns.join(", "));
    let _ = writeln!(out, "  \"stack_peak\": {},", stack.peak_depth);
    let _ = writeln!(out, "  \"stack_overflows\": {},", stack.overflows);
    let _ = writeln!(out, "  \"stack_underflows\": {},", stack.underflows);
    let _ = writeln!(out, "  \"watchdog_resets\": {},", board.watchdog_resets());
    let _ = writeln!(out, "  \"ram_sha256\": \"{}\",", hex(&Sha256::digest(&ram)));
    let end = if memory { "," } else { "" };
    let _ = writeln!(out, "  \"eeprom_sha256\": \"{}\"{end}", hex(&Sha256::digest(board.eeprom())));
    if memory {
        let _ = writeln!(out, "  \"ram\": \"{}\",", hex(&ram));
        let _ = writeln!(out, "  \"eeprom\": \"{}\"", hex(board.eeprom()));
    }
    let _ = writeln!(out, "}}");
    out
}

/// Write the dump to `path`, or stderr for "-".
pub(super) fn write(path: &str, stop: &str, board: &Atmega328p, memory: bool) -> Result<()> {
    write_text(path, &render(stop, board, memory))
}

/// Write a dump's text to `path`, or stderr for "-".
pub(super) fn write_text(path: &str, text: &str) -> Result<()> {
    if path == "-" {
        eprint!("{text}");
        Ok(())
    } else {
        std::fs::write(path, text).with_context(|| format!("writing the JSON dump to {path}"))
    }
}
