//! The text form of the budget reports.
use std::io::{self, Write};
use tether_emulator::budget::runtime::{CycleStats, RunEnd, RunReport, StepReport, UartReport};
use tether_emulator::budget::static_report::thousands;
use tether_emulator::budget::{StaticReport, Usage};
use tether_emulator::image::{AddressSpace, SymbolKind};

/// The Arduino-style lines, the memory table and the largest symbols.
pub fn static_report(out: &mut impl Write, r: &StaticReport) -> io::Result<()> {
    for line in r.arduino_lines() {
        writeln!(out, "{line}")?;
    }
    writeln!(out)?;
    writeln!(out, "{:<8} {:>8} {:>8} {:>6}  made of", "memory", "used", "of", "%")?;
    let s = r.sections;
    let flash_parts = s.map(|s| {
        let mut p = format!(".text {} + .data {}", thousands(s.text), thousands(s.data));
        if s.bootloader > 0 {
            p.push_str(&format!(" + .bootloader {}", thousands(s.bootloader)));
        }
        p
    });
    row(out, "flash", &r.flash, flash_parts.as_deref().unwrap_or("bytes the HEX file writes"))?;
    row(out, "", &r.flash_full, "the full flash, with no bootloader")?;
    match &r.ram {
        Some(ram) => {
            let parts = s.map(|s| format!(".data {} + .bss {} + .noinit {}", thousands(s.data), thousands(s.bss), thousands(s.noinit)));
            row(out, "RAM", ram, parts.as_deref().unwrap_or(""))?;
        }
        None => writeln!(out, "{:<8} {:>8} {:>8} {:>6}  unknown from a HEX file", "RAM", "?", thousands(2048u32), "")?,
    }
    match &r.eeprom {
        Some(ee) => row(out, "EEPROM", ee, if s.is_some() { ".eeprom" } else { "the HEX file's EEPROM records" })?,
        None => writeln!(out, "{:<8} {:>8} {:>8} {:>6}  unknown from a HEX file", "EEPROM", "?", thousands(1024u32), "")?,
    }
    if let Some(note) = &r.note {
        writeln!(out, "\nnote: {note}")?;
    }
    if !r.largest.is_empty() {
        writeln!(out, "\nlargest symbols")?;
        writeln!(out, "{:>8}  {:<8} {:<9} {:>8}  name", "bytes", "kind", "section", "address")?;
        for sym in &r.largest {
            let kind = match sym.kind {
                SymbolKind::Function => "function",
                SymbolKind::Object => "object",
            };
            let addr = match sym.space {
                AddressSpace::Flash => format!("{:#06x}", sym.address),
                AddressSpace::Data => format!("{:#06x}", sym.address),
                AddressSpace::Eeprom => format!("ee{:#05x}", sym.address),
            };
            let section = if sym.section.is_empty() { "?" } else { &sym.section };
            writeln!(out, "{:>8}  {:<8} {:<9} {:>8}  {}", thousands(sym.size), kind, section, addr, sym.name)?;
        }
    }
    Ok(())
}

fn row(out: &mut impl Write, name: &str, u: &Usage, parts: &str) -> io::Result<()> {
    writeln!(out, "{:<8} {:>8} {:>8} {:>5.1}%  {}", name, thousands(u.used), thousands(u.total), u.percent(), parts)
}

/// The run-time section of an ATmega328P run.
pub fn run_report(out: &mut impl Write, r: &RunReport, clock_hz: u64) -> io::Result<()> {
    let s = &r.stack;
    let stack = format!(
        "stack: peak {} bytes (painted; {} sampled at {} batch ends, SP down to {:#06x}), {} bytes never touched \
         between the stack and the globals' end at {:#06x}{}",
        thousands(s.peak_bytes),
        thousands(s.peak_bytes_sampled),
        thousands(s.samples),
        s.min_sp_sampled,
        thousands(s.margin_bytes),
        s.end_of_globals,
        if s.overflow { ": OVERFLOW, the stack reached the globals" } else { "" }
    );
    run_common(
        out,
        &RunView {
            end: r.end,
            cycles: r.cycles,
            seconds: r.seconds,
            stack,
            steps: r.steps.as_ref(),
            awake_percent: r.awake_percent,
            uart: &r.uart,
            eeprom_writes: r.eeprom_writes,
            watchdog_resets: r.watchdog_resets,
        },
        clock_hz,
    )
}

/// What both MCUs' run reports show, with the MCU's own stack line.
pub struct RunView<'a> {
    /// Why the run ended.
    pub end: RunEnd,
    /// Cycles run.
    pub cycles: u64,
    /// Emulated seconds.
    pub seconds: f64,
    /// The stack line (RAM stack on the AVR, hardware stack on the PIC).
    pub stack: String,
    /// The steps, if a marker pin was given.
    pub steps: Option<&'a StepReport>,
    /// Share of samples awake.
    pub awake_percent: f64,
    /// The UART.
    pub uart: &'a UartReport,
    /// EEPROM writes.
    pub eeprom_writes: u64,
    /// Watchdog resets.
    pub watchdog_resets: u64,
}

/// The run-time section; `cycle_hz` converts cycles to time (CPU clock, or the PIC's clock / 4).
pub fn run_common(out: &mut impl Write, r: &RunView<'_>, clock_hz: u64) -> io::Result<()> {
    let end = match r.end {
        RunEnd::Time => "time limit",
        RunEnd::SleepCli => "cli; sleep",
        RunEnd::Symbol => "--until-symbol reached",
    };
    writeln!(out, "\nrun: {} cycles, {:.3} s emulated, ended by {end}", thousands(r.cycles), r.seconds)?;
    writeln!(out, "{}", r.stack)?;
    if let Some(st) = r.steps {
        let pin = &st.pin;
        match &st.step_cycles {
            Some(c) => writeln!(out, "steps on {pin}: {}", stats(c, "steps", clock_hz))?,
            None => writeln!(out, "steps on {pin}: no complete step (no rise and fall, or fewer than two toggles)")?,
        }
        if let Some(p) = &st.period_cycles {
            writeln!(out, "period seen (rise to rise): {}", stats(p, "periods", clock_hz))?;
        }
        if let (Some(period), Some(worst)) = (st.control_period_cycles, st.worst_step_percent) {
            writeln!(
                out,
                "worst step: {worst:.1}% of the {} control period ({} cycles)",
                micros(period, clock_hz),
                thousands(period)
            )?;
        }
        match st.duty_percent {
            Some(duty) => {
                writeln!(out, "CPU load: {duty:.1}% inside steps; awake at {:.1}% of samples", r.awake_percent)?
            }
            None => writeln!(out, "CPU load: awake at {:.1}% of samples (toggle marks carry no duty)", r.awake_percent)?,
        }
    } else {
        writeln!(out, "CPU: awake at {:.1}% of samples (give --step-pin for step times)", r.awake_percent)?;
    }
    let u = r.uart;
    if u.bytes_out == 0 {
        writeln!(out, "UART: nothing sent")?;
    } else {
        writeln!(
            out,
            "UART: {} bytes sent, {:.0} B/s on average, {:.0} B/s in the busiest 100 ms: {:.1}% of the {:.0} B/s \
             that {:.0} baud carries (8N1)",
            thousands(u.bytes_out),
            u.bytes_per_second,
            u.peak_bytes_per_second,
            u.peak_percent,
            u.capacity_bytes_per_second,
            u.baud
        )?;
    }
    if u.bytes_in > 0 {
        writeln!(out, "UART input: {} bytes from --uart-input", thousands(u.bytes_in))?;
    }
    let (out_lost, in_lost, overruns) = u.dropped;
    if out_lost + in_lost + overruns > 0 {
        writeln!(out, "UART bytes lost: {out_lost} output, {in_lost} input, {overruns} overruns")?;
    }
    writeln!(out, "EEPROM writes: {}; watchdog resets: {}", thousands(r.eeprom_writes), r.watchdog_resets)
}

fn stats(c: &CycleStats, noun: &str, clock_hz: u64) -> String {
    format!(
        "{} {noun}, min {} / median {} / p99 {} / max {} ({} cycles max)",
        thousands(c.count),
        micros(c.min, clock_hz),
        micros(c.median, clock_hz),
        micros(c.p99, clock_hz),
        micros(c.max, clock_hz),
        thousands(c.max)
    )
}

/// Cycles as a time: `12.5 us`, `3.20 ms`, `1.000 s`.
fn micros(cycles: u64, clock_hz: u64) -> String {
    let us = cycles as f64 * 1e6 / clock_hz.max(1) as f64;
    if us < 1000.0 {
        format!("{us:.1} us")
    } else if us < 1e6 {
        format!("{:.2} ms", us / 1000.0)
    } else {
        format!("{:.3} s", us / 1e6)
    }
}
