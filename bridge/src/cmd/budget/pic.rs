//! `tether budget` for PIC16F877 images (gplink HEX + map): the static report, `--run` with the
//! hardware stack's peak, and the CI limits.
use super::{Cmd, EXIT_OVER_BUDGET, args, print};
use anyhow::{Context, Result, bail};
use std::io::Write;
use std::path::Path;
use tether_emulator::budget::pic_runtime::{self, PicRunConfig, PicRunReport};
use tether_emulator::budget::{Overage, PicReport, Resource};
use tether_emulator::image::pic14::{parse_hex, parse_map_symbols};
use tether_emulator::pic14::board::DEFAULT_CLOCK_HZ;

/// Run the PIC form of `tether budget`.
pub fn run(cmd: &Cmd, path: &Path) -> Result<()> {
    let report = PicReport::from_file(path, cmd.top).with_context(|| format!("reading {}", path.display()))?;
    let clock = cmd.clock.unwrap_or(DEFAULT_CLOCK_HZ);
    let run = if cmd.run { Some(run_image(cmd, path, clock)?) } else { None };
    let over = over(cmd, &report, run.as_ref());
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if cmd.json {
        let value = serde_json::json!({
            "image": path.display().to_string(),
            "mcu": "pic16f877",
            "static": report,
            "run": run,
            "over": over,
        });
        writeln!(out, "{}", serde_json::to_string_pretty(&value)?)?;
    } else {
        static_text(&mut out, &report)?;
        if let Some(run) = &run {
            run_text(&mut out, run, clock)?;
        }
    }
    out.flush()?;
    if !over.is_empty() {
        for o in &over {
            eprintln!("tether budget: {o}");
        }
        std::process::exit(EXIT_OVER_BUDGET);
    }
    Ok(())
}

fn run_image(cmd: &Cmd, path: &Path, clock: u64) -> Result<PicRunReport> {
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    let image = parse_hex(&bytes).with_context(|| format!("reading {}", path.display()))?;
    let until_pc = match &cmd.until_symbol {
        None => None,
        Some(name) => {
            let map_path = path.with_extension("map");
            let map = std::fs::read_to_string(&map_path).with_context(|| {
                format!("--until-symbol needs the gplink map beside the image: reading {}", map_path.display())
            })?;
            match parse_map_symbols(&map).into_iter().find(|(n, _)| n == name) {
                Some((_, addr)) => Some(u16::try_from(addr).context("symbol address past program memory")?),
                None => bail!("{} has no label named {name} (C functions are `_name`)", map_path.display()),
            }
        }
    };
    let step_pin = match &cmd.step_pin {
        None => None,
        Some(text) => Some(args::parse_pic_pin(text).map_err(anyhow::Error::msg)?),
    };
    // One instruction cycle is four oscillator clocks.
    let cycle_hz = (clock / 4).max(1);
    let config = PicRunConfig {
        clock_hz: clock,
        seconds: cmd.seconds,
        until_pc,
        step_pin,
        step_mark: cmd.step_mark,
        period_cycles: cmd.period.map(|p| p.cycles(cycle_hz)),
        uart_input: cmd.read_uart_input()?,
        uart_input_at: cmd.uart_input_at.cycles(cycle_hz),
        uart_input_every: cmd.uart_input_every.map(|p| p.cycles(cycle_hz)),
        batch_cycles: cmd.batch,
    };
    Ok(pic_runtime::run(&image, &config)?)
}

fn over(cmd: &Cmd, report: &PicReport, run: Option<&PicRunReport>) -> Vec<Overage> {
    let mut over = Vec::new();
    if let Some(limit) = cmd.max_flash {
        let p = report.program_words;
        over.extend(Overage::check(Resource::Flash, p.used.into(), p.total.into(), limit, "words"));
    }
    if let (Some(limit), Some(ram)) = (cmd.max_ram, report.ram) {
        over.extend(Overage::check(Resource::Ram, ram.used.into(), ram.total.into(), limit, "bytes"));
    }
    let step = run.and_then(|r| r.steps.as_ref()).and_then(|s| Some((s.step_cycles?.max, s.control_period_cycles?)));
    if let (Some(limit), Some((max, period))) = (cmd.max_step, step) {
        over.extend(Overage::check(Resource::Step, max, period, limit, "cycles"));
    }
    over
}

fn static_text(out: &mut impl Write, r: &PicReport) -> std::io::Result<()> {
    use tether_emulator::budget::static_report::thousands;
    for line in r.lines() {
        writeln!(out, "{line}")?;
    }
    writeln!(out)?;
    writeln!(out, "{:<20} {:>6} {:>6} {:>6}", "memory", "used", "of", "%")?;
    let p = r.program_words;
    writeln!(out, "{:<20} {:>6} {:>6} {:>5.1}%  words", "program", thousands(p.used), thousands(p.total), p.percent())?;
    for b in &r.banks {
        let pct = if b.size == 0 { 0.0 } else { f64::from(b.used) * 100.0 / f64::from(b.size) };
        writeln!(out, "{:<20} {:>6} {:>6} {:>5.1}%  bytes", b.name, b.used, b.size, pct)?;
    }
    match &r.eeprom {
        Some(e) => writeln!(out, "{:<20} {:>6} {:>6} {:>5.1}%  bytes the HEX file initialises", "EEPROM", e.used, e.total, e.percent())?,
        None => writeln!(out, "{:<20} {:>6} {:>6}         none initialised by the HEX file", "EEPROM", 0, 256)?,
    }
    if let Some(word) = r.config_word {
        writeln!(out, "config word {word:#06x}")?;
    }
    if let Some(note) = &r.note {
        writeln!(out, "\nnote: {note}")?;
    }
    if !r.largest.is_empty() {
        writeln!(out, "\nlargest sections")?;
        writeln!(out, "{:>6} {:<6} {:<8} {:>8}  name", "size", "unit", "kind", "address")?;
        for s in &r.largest {
            let unit = if s.program { "words" } else { "bytes" };
            writeln!(out, "{:>6} {:<6} {:<8} {:>#8x}  {}", thousands(s.size), unit, s.kind, s.address, s.name)?;
        }
    }
    Ok(())
}

fn run_text(out: &mut impl Write, r: &PicRunReport, clock: u64) -> std::io::Result<()> {
    let s = &r.stack;
    let stack = format!(
        "hardware stack: peak {} of {} levels ({} never used){}",
        s.peak_depth,
        s.levels,
        s.margin_levels,
        if s.overflows > 0 {
            format!(": OVERFLOW, {} calls wrapped the stack and lost a return address on silicon", s.overflows)
        } else {
            String::new()
        }
    );
    let view = print::RunView {
        end: r.end,
        cycles: r.cycles,
        seconds: r.seconds,
        stack,
        steps: r.steps.as_ref(),
        awake_percent: r.awake_percent,
        uart: &r.uart,
        eeprom_writes: r.eeprom_writes,
        watchdog_resets: r.watchdog_resets,
    };
    // Time in instruction cycles: the oscillator clock / 4.
    print::run_common(out, &view, (clock / 4).max(1))
}
