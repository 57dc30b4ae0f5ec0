//! `tether emulate --mcu pic16f877`: a gpasm / gplink Intel HEX image on the PIC16F877 board, its USART
//! on stdio. The run ends at --max-cycles, at --until-symbol (a label of the gpasm listing `IMAGE.lst`,
//! of the gplink map `IMAGE.map` for sdcc programs, or of gpsim's `IMAGE.cod`), or when the core sleeps
//! with nothing left to wake it.
use anyhow::{bail, Context, Result};
use std::io::{Read, Write};
use std::time::Instant;
use tether_emulator::image::pic14::{parse_cod_symbols, parse_hex, parse_listing_symbols, parse_map_symbols};
use tether_emulator::pic14::{Pic16f877, RunStop, NO_BREAK};

use super::{dump, save_atomically, Cmd, End};
use tether_emulator::EmuError;

/// The PIC16F877's default clock: 4 MHz, 1 instruction cycle per microsecond.
const PIC_CLOCK_HZ: u64 = 4_000_000;
/// Instruction cycles between two looks at stdio: 4 ms at 4 MHz.
const CHUNK_CYCLES: u64 = 4_000;
/// The largest HEX file read (an 8K-word image is about 40 KB of text).
const MAX_HEX_BYTES: u64 = 1 << 20;

/// The largest symbol file read (listing, map or .cod).
const MAX_SYMBOL_FILE_BYTES: u64 = 16 << 20;

/// The program address of label `name`, from the files next to the image: gpasm's listing `IMAGE.lst`
/// (its symbol table), gplink's map `IMAGE.map` (sdcc programs: their listing has none) or gpsim's
/// `IMAGE.cod` (written by both), the first of them that exists and has the name.
fn label_address(image: &std::path::Path, name: &str) -> Result<u16> {
    type Parser = fn(&[u8]) -> Vec<(String, u32)>;
    let sources: [(&str, &str, Parser); 3] = [
        ("lst", "gpasm listing", |b| parse_listing_symbols(&String::from_utf8_lossy(b))),
        ("map", "gplink map", |b| parse_map_symbols(&String::from_utf8_lossy(b))),
        ("cod", "gpsim .cod file", parse_cod_symbols),
    ];
    let mut looked = Vec::new();
    for (ext, what, parse) in sources {
        let path = image.with_extension(ext);
        let Ok(meta) = std::fs::metadata(&path) else { continue };
        if meta.len() > MAX_SYMBOL_FILE_BYTES {
            bail!("{} is {} bytes, too large for a {what}", path.display(), meta.len());
        }
        let bytes = std::fs::read(&path).with_context(|| format!("--until-symbol reads the {what} {}", path.display()))?;
        if let Some((_, addr)) = parse(&bytes).into_iter().find(|(n, _)| n == name) {
            return u16::try_from(addr).ok().filter(|a| usize::from(*a) < 8192).context("label outside program memory");
        }
        looked.push(path.display().to_string());
    }
    if looked.is_empty() {
        bail!("--until-symbol needs {}, .map or .cod next to the image", image.with_extension("lst").display());
    }
    bail!("no label named {name} in {}", looked.join(" or "))
}

/// Run `cmd`'s image on a PIC16F877.
pub(super) fn run(cmd: &Cmd) -> Result<()> {
    let size = std::fs::metadata(&cmd.image).with_context(|| format!("reading {}", cmd.image.display()))?.len();
    if size > MAX_HEX_BYTES {
        bail!("{} is {size} bytes, too large for a PIC16F877 HEX file", cmd.image.display());
    }
    let bytes = std::fs::read(&cmd.image).with_context(|| format!("reading {}", cmd.image.display()))?;
    let image = parse_hex(&bytes).with_context(|| format!("loading {}", cmd.image.display()))?;
    let stop_pc = match &cmd.until_symbol {
        None => NO_BREAK,
        Some(name) => label_address(&cmd.image, name)?,
    };
    let clock = cmd.clock.unwrap_or(PIC_CLOCK_HZ);
    let mut board = Pic16f877::with_clock(clock);
    board.load_flash(&image.words).context("loading program memory")?;
    if let Some(config) = image.config {
        board.set_config(config);
    }
    // After set_config, whose reset clears RAM.
    board.fill_power_on_ram(cmd.ram_fill);
    if let Some(eeprom) = &image.eeprom {
        board.load_eeprom(eeprom).context("loading the image's EEPROM contents")?;
    }
    if let Some(path) = cmd.eeprom.as_ref().filter(|p| p.exists()) {
        let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
        board.load_eeprom(&bytes).with_context(|| format!("loading EEPROM from {}", path.display()))?;
    }
    for &(channel, volts) in &cmd.adc {
        board.set_adc_voltage(channel, volts).with_context(|| format!("--adc {channel}={volts}"))?;
    }
    let mut world = match &cmd.world {
        Some(name) => Some(super::wired::Wired::new(name, &mut board, cmd.world_seed)?),
        None => None,
    };
    let limit = cmd.max_cycles.unwrap_or(u64::MAX);
    let started = Instant::now();
    let outcome = if cmd.pty {
        super::pty::run(&mut board, &cmd.pty_options(), world.as_mut(), |b| step_chunk(b, limit, stop_pc))
    } else {
        run_stdio(&mut board, limit, stop_pc, world.as_mut())
    };
    if let Some(w) = &world {
        eprintln!("{}", w.summary());
    }
    let wall = started.elapsed().as_secs_f64();
    if cmd.bench {
        let cycles = board.cycles();
        let rate = if wall > 0.0 { cycles as f64 / wall / 1e6 } else { 0.0 };
        eprintln!("tether: {cycles} instruction cycles in {wall:.3} s: {rate:.1} M instruction cycles/s");
    }
    let report = board.stack_report();
    if report.overflows > 0 || report.underflows > 0 {
        eprintln!(
            "tether: hardware stack: peak {} of 8 levels, {} overflows, {} underflows",
            report.peak_depth, report.overflows, report.underflows
        );
    }
    // The state is worth having even when the run failed: write it first.
    if let Some(path) = &cmd.json {
        let stop = outcome.as_ref().map(|s| dump::stop_name(*s)).unwrap_or("error");
        dump::write_text(path, &dump::render_pic(stop, &board, cmd.dump_memory))?;
    }
    if let Some(path) = &cmd.eeprom {
        save_atomically(path, board.eeprom())?;
    }
    outcome.map(|_| ()).with_context(|| format!("emulator stopped at program address {:#06x}", board.cpu().pc))
}

/// Run up to one chunk; `Some(end)` when the run is over (the label, --max-cycles, or the core asleep
/// with nothing to wake it). Watchdog resets do not end it: the chip runs on.
fn step_chunk(board: &mut Pic16f877, limit: u64, stop_pc: u16) -> Result<Option<End>, EmuError> {
    let target = board.cycles().saturating_add(CHUNK_CYCLES).min(limit);
    let stop = if stop_pc == NO_BREAK { board.run_until(target)? } else { board.run_until_pc(stop_pc, target)? };
    Ok(match stop {
        RunStop::PcReached => Some(End::Symbol),
        RunStop::Asleep => Some(End::Asleep),
        _ if board.cycles() >= limit => Some(End::MaxCycles),
        _ => None,
    })
}

/// USART on stdout / stdin, in chunks.
fn run_stdio(
    board: &mut Pic16f877,
    limit: u64,
    stop_pc: u16,
    mut world: Option<&mut super::wired::Wired>,
) -> Result<End> {
    let (tx, rx) = std::sync::mpsc::sync_channel::<Vec<u8>>(64);
    std::thread::spawn(move || {
        let mut stdin = std::io::stdin();
        let mut buf = [0u8; 256];
        while let Ok(n @ 1..) = stdin.read(&mut buf) {
            if tx.send(buf[..n].to_vec()).is_err() {
                break;
            }
        }
    });
    let mut stdout = std::io::stdout().lock();
    loop {
        while let Ok(bytes) = rx.try_recv() {
            board.push_uart_input(&bytes);
        }
        let stop = step_chunk(board, limit, stop_pc)?;
        if let Some(w) = world.as_deref_mut() {
            w.tick(board)?;
        }
        let out: Vec<u8> = board.uart_output().map(|(_, b)| b).collect();
        if !out.is_empty() {
            // A closed stdout (`| head`) ends nothing: the run still finishes.
            let _ = stdout.write_all(&out);
            let _ = stdout.flush();
        }
        if let Some(end) = stop {
            return Ok(end);
        }
    }
}
