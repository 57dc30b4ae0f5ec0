//! `tether emulate`: run a firmware image in the emulator with USART0 on stdio or a pty.
use anyhow::{bail, Context, Result};
use std::io::{Read, Write};
use std::path::PathBuf;
use std::time::Instant;
use tether_emulator::avr::{Atmega328p, RunStop};
use tether_emulator::board::McuKind;
use tether_emulator::EmuError;
use tether_emulator::image::{AddressSpace, Image, MemoryLimits};
use tether_emulator::power_on_ram::PowerOnRam;

mod dump;
mod pic;
mod pty;
mod wired;

/// Run a firmware image (ELF or Intel HEX) in tether's cycle-exact emulator.
///
/// USART0's output goes to stdout as raw bytes, flushed as the firmware sends them, and stdin goes to its
/// input; stdout carries nothing else, messages go to stderr. The run ends when the firmware executes
/// `cli; sleep` (the convention simavr uses), at --max-cycles, or when the PC reaches --until-symbol. An
/// emulator error (an instruction the chip lacks, an access outside memory) ends it with a non-zero exit
/// status and a message naming the PC and the opcode.
///
/// Compare a program with simavr in one line: `tools/avr-diff prog.elf`.
#[derive(Debug, clap::Args)]
pub struct Cmd {
    /// The microcontroller: atmega328p, or pic16f877 (Intel HEX from gpasm / gplink; --until-symbol reads
    /// the gpasm listing, the gplink map or gpsim's .cod file beside the image). Default: read from the
    /// image (a HEX that sets the PIC's configuration word is the PIC16F877's); given, an image for the
    /// other MCU is refused.
    #[arg(long, value_name = "MCU")]
    mcu: Option<String>,
    /// The firmware image: an ELF file from avr-gcc (symbols kept) or Intel HEX.
    #[arg(long)]
    image: PathBuf,
    /// Stop after this many cycles (at the first instruction boundary at or past it).
    #[arg(long, value_name = "N")]
    max_cycles: Option<u64>,
    /// Stop when the PC reaches this function or label, before its first instruction runs (ELF only).
    #[arg(long, value_name = "NAME")]
    until_symbol: Option<String>,
    /// Put USART0 on a new pseudo-terminal instead of stdio and print its path on stderr, so any serial
    /// program (`cat`, `screen`, pyFirmata, the bridge itself) can open it. Emulated time is paced to real
    /// time times --speed. Like an Uno's USB port, whose DTR pulse resets the board when a port is
    /// opened: the board is held in reset until a client opens the pty, starts 300 ms later (as the
    /// bootloader waits), so the client sees every byte the firmware sends from boot even if it flushes
    /// its input on open (pySerial does), and is reset again each time a client reopens the pty after
    /// closing it. --max-cycles counts from the last reset.
    #[arg(long)]
    pty: bool,
    /// With --pty: run the board from the start and never reset it, whether or not a client has the pty
    /// open; bytes sent before a client opens it wait in the pty for it.
    #[arg(long, requires = "pty")]
    no_reset_on_open: bool,
    /// With --pty: how much faster than real time to run (1 = real time, 0 = unpaced).
    #[arg(long, default_value_t = 1.0, value_name = "FACTOR", conflicts_with = "realtime")]
    speed: f64,
    /// With --pty: pace emulated time to the wall clock (the same as --speed 1).
    #[arg(long)]
    realtime: bool,
    /// Put VOLTS on ADC channel CH (0..=7, e.g. `--adc 0=2.5` for A0) before the run; repeat it for
    /// more channels. Channels not named read 0 V. The voltages survive resets, as an outside source
    /// does.
    #[arg(long, value_name = "CH=VOLTS", value_parser = parse_adc)]
    adc: Vec<(u8, f64)>,
    /// Write a JSON dump at the end (cycles, pc, sp, sreg, r0..r31, SHA-256 of SRAM and EEPROM) to PATH,
    /// or to stderr for "-". Its format is the simavr oracle's, line for line. On the pic16f877: cycles,
    /// pc, w, status, fsr, pclath, the hardware stack, SHA-256 of the 368 RAM bytes and the EEPROM.
    #[arg(long, value_name = "PATH")]
    json: Option<String>,
    /// With --json: also write SRAM and EEPROM contents as hex.
    #[arg(long, requires = "json")]
    dump_memory: bool,
    /// Load EEPROM contents from FILE (raw bytes: 1024 on the ATmega328P, 256 on the PIC16F877) if it
    /// exists, and save them there at the end, so a learned policy survives a power cycle. It overrides
    /// the image's EEPROM contents.
    #[arg(long, value_name = "FILE")]
    eeprom: Option<PathBuf>,
    /// The clock in Hz (timing of the USART, timers and --pty pacing follows it); 16 MHz for the
    /// atmega328p and 4 MHz for the pic16f877 by default.
    #[arg(long, value_name = "HZ")]
    clock: Option<u64>,
    /// Print cycles, wall time and emulated MHz on stderr at the end (and the cycles polling-loop
    /// skipping jumped over).
    #[arg(long)]
    bench: bool,
    /// Wire a simulated robot to the board's pins: alice-x-maze or alice-h-maze (Alice's motors on port
    /// B bits 0..3, her step marker on bit 4, her IR sensors on ADC channels 0..3, compact-q's pin map,
    /// on either MCU). It moves as the firmware drives it and sets the sensor voltages, over any --adc
    /// on those channels; its figures (position, wall contacts, cycles) are printed on stderr at the end.
    #[arg(long, value_name = "WORLD")]
    world: Option<String>,
    /// With --world: seed of its sensor noise and wheel jitter.
    #[arg(long, default_value_t = 1, requires = "world")]
    world_seed: u64,
    /// Run every pass of every polling loop instead of jumping over the passes that cannot change
    /// anything (`while (!(TIFR0 & _BV(OCF0A)));`). The result is the same to the cycle either way; this
    /// is for measuring what the skip saves.
    #[arg(long)]
    no_loop_skipping: bool,
    /// Data RAM at power-on and after each reset of --pty: zero (the default, as gpsim and simavr give
    /// it), a byte (0xA5, 255) or seed:N (bytes of a pattern seeded with N). RAM is undefined on a
    /// chip, and sdcc's pic14 start-up clears none of it: firmware that works from zero but not from
    /// 0xFF or seed:1 reads a variable its init code never set.
    #[arg(long, value_name = "PATTERN", default_value_t = PowerOnRam::Zero)]
    ram_fill: PowerOnRam,
}

/// Cycles run between two looks at the UART streams: 1 ms of a 16 MHz chip, little overhead and a
/// latency no serial program notices.
const CHUNK_CYCLES: u64 = 16_000;

impl Cmd {
    /// Run it.
    pub fn run(self) -> Result<()> {
        let mcu = match self.mcu.as_deref() {
            None => tether_bridge::link::image_mcu(&self.image),
            Some("atmega328p") => McuKind::Atmega328p,
            Some("pic16f877") => McuKind::Pic16f877,
            Some(other) => bail!("unknown --mcu {other}: use atmega328p or pic16f877"),
        };
        if let Some(name) = &self.mcu {
            tether_bridge::link::check_image_for(mcu, &self.image).with_context(|| {
                format!("--mcu {name} does not fit the image (leave --mcu out: it is read from the image)")
            })?;
        }
        if mcu == McuKind::Pic16f877 {
            return pic::run(&self);
        }
        let limits = MemoryLimits::ATMEGA328P;
        let image = Image::load(&self.image, limits)
            .with_context(|| format!("loading {}", self.image.display()))?;
        let stop_pc = self.stop_pc(&image)?;
        let mut board = Atmega328p::with_clock(self.clock());
        board.set_loop_skipping(!self.no_loop_skipping);
        board.load_flash(&image.flash).context("loading flash")?;
        board.fill_power_on_ram(self.ram_fill);
        if let Some(eeprom) = &image.eeprom {
            board.load_eeprom(eeprom).context("loading the image's .eeprom section")?;
        }
        if let Some(path) = &self.eeprom {
            if path.exists() {
                let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
                board
                    .load_eeprom(&bytes)
                    .with_context(|| format!("loading EEPROM from {}", path.display()))?;
            }
        }

        for &(channel, volts) in &self.adc {
            board.set_adc_voltage(channel, volts).with_context(|| format!("--adc {channel}={volts}"))?;
        }

        let mut world = match &self.world {
            Some(name) => Some(wired::Wired::new(name, &mut board, self.world_seed)?),
            None => None,
        };
        let started = Instant::now();
        let outcome = if self.pty {
            let limit = self.limit();
            pty::run(&mut board, &self.pty_options(), world.as_mut(), |b| step_chunk(b, limit, stop_pc))
        } else {
            run_stdio(&mut board, self.limit(), stop_pc, world.as_mut())
        };
        let wall = started.elapsed();
        if let Some(w) = &world {
            eprintln!("{}", w.summary());
        }

        if self.bench {
            let cycles = board.cycles();
            let secs = wall.as_secs_f64();
            let mhz = if secs > 0.0 { cycles as f64 / secs / 1e6 } else { 0.0 };
            let skipped = board.cpu().skipped_cycles;
            eprintln!("tether: {cycles} cycles in {secs:.3} s: {mhz:.1} emulated MHz ({skipped} cycles skipped in polling loops)");
        }
        // The state is worth having even when the run failed: write it first.
        let stop = outcome.as_ref().map(|s| dump::stop_name(*s)).unwrap_or("error");
        if let Some(path) = &self.json {
            dump::write(path, stop, &board, self.dump_memory)?;
        }
        if let Some(path) = &self.eeprom {
            save_atomically(path, board.eeprom())?;
        }
        outcome.map(|_| ()).map_err(|e| match image.function_at(u32::from(board.cpu().pc) * 2) {
            Some(f) => e.context(format!("emulator stopped in {}", f.name)),
            None => e,
        })
    }

    fn pty_options(&self) -> pty::Options {
        pty::Options {
            speed: if self.realtime { 1.0 } else { self.speed },
            reset_on_open: !self.no_reset_on_open,
            ram_fill: self.ram_fill,
        }
    }

    fn clock(&self) -> u64 {
        self.clock.unwrap_or(16_000_000)
    }

    fn limit(&self) -> u64 {
        self.max_cycles.unwrap_or(u64::MAX)
    }

    /// The word address --until-symbol names.
    fn stop_pc(&self, image: &Image) -> Result<Option<u32>> {
        let Some(name) = &self.until_symbol else { return Ok(None) };
        let Some(symbol) = image.symbol(name) else {
            if image.symbols.is_empty() {
                bail!("--until-symbol needs symbols, and {} has none (use the ELF file)", self.image.display());
            }
            bail!("{} has no symbol named {name}", self.image.display());
        };
        if symbol.space != AddressSpace::Flash {
            bail!("{name} is a {:?} symbol, not code: --until-symbol needs a function or label", symbol.space);
        }
        Ok(Some(symbol.address / 2))
    }
}

/// The highest ADC input channel (ADC0..ADC7; the 328P's MUX values above select internal sources).
const MAX_ADC_CHANNEL: u8 = 7;
/// The highest voltage --adc takes: the ADC reads anything at or above its 5 V reference as 1023, and
/// more than that on a pin would damage the chip.
const MAX_ADC_VOLTS: f64 = 5.5;

/// `CH=VOLTS` for --adc.
fn parse_adc(arg: &str) -> Result<(u8, f64), String> {
    let (ch, volts) = arg.split_once('=').ok_or_else(|| format!("{arg:?} is not CH=VOLTS (e.g. 0=2.5)"))?;
    let channel: u8 = ch
        .trim()
        .parse()
        .ok()
        .filter(|c| *c <= MAX_ADC_CHANNEL)
        .ok_or_else(|| format!("ADC channel {ch:?}: use 0..={MAX_ADC_CHANNEL}"))?;
    let volts: f64 = volts.trim().parse().map_err(|_| format!("voltage {volts:?} is not a number"))?;
    if !(0.0..=MAX_ADC_VOLTS).contains(&volts) {
        return Err(format!("voltage {volts} is outside 0..={MAX_ADC_VOLTS} V"));
    }
    Ok((channel, volts))
}

/// Run with USART0 on stdout / stdin. stdin is read on its own thread so a quiet terminal never stalls
/// the emulation.
fn run_stdio(
    board: &mut Atmega328p,
    limit: u64,
    stop_pc: Option<u32>,
    mut world: Option<&mut wired::Wired>,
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
        let mut wrote = false;
        for (_, byte) in board.uart_output() {
            // A closed stdout (`| head`) ends nothing: the run still finishes and writes its dump.
            let _ = stdout.write_all(&[byte]);
            wrote = true;
        }
        if wrote {
            let _ = stdout.flush();
        }
        if let Some(stop) = stop {
            return Ok(stop);
        }
    }
}

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum End {
    /// `cli; sleep`: the program is over.
    SleepCli,
    /// --max-cycles.
    MaxCycles,
    /// The PC reached --until-symbol.
    Symbol,
    /// The PIC16F877 sleeps with nothing left to wake it.
    Asleep,
}

/// Run up to one chunk; `Some(end)` when the run is over. BREAK and watchdog resets do not end it: the
/// chip runs on past both (BREAK is a NOP without a debugger), and so does simavr.
pub(crate) fn step_chunk(board: &mut Atmega328p, limit: u64, stop_pc: Option<u32>) -> Result<Option<End>, EmuError> {
    let target = board.cycles().saturating_add(CHUNK_CYCLES).min(limit);
    let stop = match stop_pc {
        None => board.run_until(target)?,
        Some(pc) => board.run_until_pc(pc * 2, target)?,
    };
    match stop {
        RunStop::SleepingInterruptsOff => {
            // Bytes still in the USART's buffer and shift register leave the pin after the core stops.
            board.flush_uart_tx();
            return Ok(Some(End::SleepCli));
        }
        RunStop::PcReached => return Ok(Some(End::Symbol)),
        _ => {}
    }
    Ok((board.cycles() >= limit).then_some(End::MaxCycles))
}

/// Write `bytes` to `path` through a temporary file and a rename, so a crash never leaves half a policy.
fn save_atomically(path: &std::path::Path, bytes: &[u8]) -> Result<()> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, bytes).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("saving EEPROM to {}", path.display()))
}
