//! `tether emulate --mcu pic16f877`: a gpasm / gplink Intel HEX image on the PIC16F877 board, its USART
//! on stdio. The run ends at --max-cycles, at --until-symbol (a label of the gpasm listing `IMAGE.lst`,
//! or of the gplink map `IMAGE.map` for sdcc programs), or when the core sleeps with nothing left to wake it.
use anyhow::{bail, Context, Result};
use std::io::{Read, Write};
use std::time::Instant;
use tether_emulator::image::pic14::{parse_hex, parse_listing_symbols, parse_map_symbols};
use tether_emulator::pic14::{Pic16f877, RunStop, NO_BREAK};

use super::{save_atomically, Cmd};

/// The PIC16F877's default clock: 4 MHz, 1 instruction cycle per microsecond.
const PIC_CLOCK_HZ: u64 = 4_000_000;
/// Instruction cycles between two looks at stdio: 4 ms at 4 MHz.
const CHUNK_CYCLES: u64 = 4_000;
/// The largest HEX file read (an 8K-word image is about 40 KB of text).
const MAX_HEX_BYTES: u64 = 1 << 20;

/// Run `cmd`'s image on a PIC16F877.
pub(super) fn run(cmd: &Cmd) -> Result<()> {
    if cmd.pty || cmd.json.is_some() {
        bail!("--pty and --json are not supported with --mcu pic16f877 yet");
    }
    if !cmd.adc.is_empty() {
        bail!("--adc is not supported with --mcu pic16f877 yet");
    }
    let size = std::fs::metadata(&cmd.image).with_context(|| format!("reading {}", cmd.image.display()))?.len();
    if size > MAX_HEX_BYTES {
        bail!("{} is {size} bytes, too large for a PIC16F877 HEX file", cmd.image.display());
    }
    let bytes = std::fs::read(&cmd.image).with_context(|| format!("reading {}", cmd.image.display()))?;
    let image = parse_hex(&bytes).with_context(|| format!("loading {}", cmd.image.display()))?;
    let stop_pc = match &cmd.until_symbol {
        None => NO_BREAK,
        Some(name) => {
            // gpasm's listing has a symbol table; gplink's (sdcc programs) has none, its map has them.
            let lst = cmd.image.with_extension("lst");
            let map = cmd.image.with_extension("map");
            let mut symbols = match std::fs::read_to_string(&lst) {
                Ok(text) => parse_listing_symbols(&text),
                Err(_) if map.exists() => Vec::new(),
                Err(e) => {
                    return Err(e).with_context(|| format!("--until-symbol reads the gpasm listing {}", lst.display()));
                }
            };
            if symbols.is_empty() && map.exists() {
                let text = std::fs::read_to_string(&map)
                    .with_context(|| format!("--until-symbol reads the gplink map {}", map.display()))?;
                symbols = parse_map_symbols(&text);
            }
            let Some((_, addr)) = symbols.iter().find(|(n, _)| n == name) else {
                bail!("no label named {name} in {} or {}", lst.display(), map.display());
            };
            u16::try_from(*addr).ok().filter(|a| usize::from(*a) < 8192).context("label outside program memory")?
        }
    };
    let clock = cmd.clock.unwrap_or(PIC_CLOCK_HZ);
    let mut board = Pic16f877::with_clock(clock);
    board.load_flash(&image.words).context("loading program memory")?;
    if let Some(config) = image.config {
        board.set_config(config);
    }
    if let Some(eeprom) = &image.eeprom {
        board.load_eeprom(eeprom).context("loading the image's EEPROM contents")?;
    }
    if let Some(path) = cmd.eeprom.as_ref().filter(|p| p.exists()) {
        let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
        board.load_eeprom(&bytes).with_context(|| format!("loading EEPROM from {}", path.display()))?;
    }
    let mut world = match &cmd.world {
        Some(name) => Some(super::wired::Wired::new(name, &mut board, cmd.world_seed)?),
        None => None,
    };
    let limit = cmd.max_cycles.unwrap_or(u64::MAX);
    let started = Instant::now();
    let outcome = run_stdio(&mut board, limit, stop_pc, world.as_mut());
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
    if let Some(path) = &cmd.eeprom {
        save_atomically(path, board.eeprom())?;
    }
    outcome.with_context(|| format!("emulator stopped at program address {:#06x}", board.cpu().pc))
}

/// USART on stdout / stdin, in chunks.
fn run_stdio(
    board: &mut Pic16f877,
    limit: u64,
    stop_pc: u16,
    mut world: Option<&mut super::wired::Wired>,
) -> Result<()> {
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
        let target = board.cycles().saturating_add(CHUNK_CYCLES).min(limit);
        let stop = if stop_pc == NO_BREAK { board.run_until(target)? } else { board.run_until_pc(stop_pc, target)? };
        if let Some(w) = world.as_deref_mut() {
            w.tick(board)?;
        }
        let out: Vec<u8> = board.uart_output().map(|(_, b)| b).collect();
        if !out.is_empty() {
            // A closed stdout (`| head`) ends nothing: the run still finishes.
            let _ = stdout.write_all(&out);
            let _ = stdout.flush();
        }
        match stop {
            RunStop::PcReached | RunStop::Asleep => return Ok(()),
            _ if board.cycles() >= limit => return Ok(()),
            _ => {}
        }
    }
}
