//! `tether budget`: flash / RAM / EEPROM of an image, its run-time budget in the emulator, CI limits, and
//! the what-if planner for learner tables.
use anyhow::{Context, Result, bail};
use std::io::Write;
use std::path::PathBuf;
use tether_emulator::budget::runtime::{self, RunConfig, StepMark};
use tether_emulator::board::McuKind;
use tether_emulator::budget::{Mcu, Overage, Percent, Resource, StaticReport};
use tether_emulator::image::{AddressSpace, Image, MemoryLimits};

mod args;
mod pic;
mod plan;
mod print;

/// The largest --uart-input file: 64 MiB, about an hour of 115200-baud traffic.
const MAX_UART_INPUT_BYTES: u64 = 64 << 20;

/// Exit status when a limit (--max-flash, --max-ram, --max-step) is exceeded; errors exit with 1.
pub const EXIT_OVER_BUDGET: i32 = 3;

/// How much of the microcontroller a firmware image takes: flash, RAM, EEPROM, stack, time.
///
/// STATIC REPORT. `tether budget crc-Os.elf` prints what the Arduino IDE prints after a build, then a table:
///
///     Sketch uses 804 bytes (2%) of program storage space. Maximum is 32,256 bytes.
///     Global variables use 442 bytes (21%) of dynamic memory, leaving 1,606 bytes for local
///     variables. Maximum is 2,048 bytes.
///
/// The figures are the ELF section sizes summed as the Arduino IDE's avr-size recipe sums them: flash =
/// .text + .data + .bootloader (initial values of .data are stored in flash), RAM = .data + .bss +
/// .noinit, EEPROM = .eeprom. Percentages are truncated, as the IDE does. Flash is given against 32,256
/// bytes (an Uno's 32 KB minus the 512-byte optiboot bootloader, the IDE's maximum) and, in the table,
/// against the full 32,768 for boards flashed with a programmer. "Leaving ... for local variables" is
/// what the stack and heap share. Below it come the largest functions and objects (--top) with their
/// sections: .text (code and PROGMEM tables), .data, .bss, .eeprom. An Intel HEX file carries no
/// sections: only flash is reported, and the report says why; use the ELF file.
///
/// PIC16F877 (a gplink HEX with its .map beside it, as sdcc + gputils write them; known from the
/// configuration word it sets, or say --mcu pic16f877):
///
///     Program uses 5,737 words (70%) of program memory. Maximum is 8,192 words.
///     Data uses 282 bytes (76%) of RAM, leaving 86 bytes. Maximum is 368 bytes.
///
/// Program words are those the HEX file (or the map's code sections) occupy below the ID locations; RAM is
/// the map's data sections in the general-purpose banks, shown per bank (no object may cross one). sdcc
/// gives locals a static home, so that is all the RAM the program needs; the return stack is the chip's
/// 8-level hardware stack, whose peak --run reports (an overflow wraps on silicon and loses a return
/// address; the report says how many calls did). --until-symbol takes a map label such as _done;
/// --step-pin a pin such as RB4; times are in instruction cycles (clock / 4, 1 us at 4 MHz).
///
/// RUN-TIME REPORT (--run). The image runs in the emulator for --seconds of emulated time (or until
/// `cli; sleep` or --until-symbol), and the report adds:
///
/// - peak stack: the free RAM above the globals is painted with 0xC5 before the first instruction and
///   read back after the run; the lowest byte no longer 0xC5 is the deepest the stack went, interrupts
///   included, exact to the byte (it reads one push of 0xC5 at the very bottom as untouched, and counts
///   heap use as stack). The margin is what was never touched between the stack and the end of .bss.
///   SP is also sampled every --batch cycles as a cross-check, which can only read shallower.
/// - control steps (--step-pin PB5): the firmware raises the pin when a step starts and lowers it when
///   the step's work is done, as you would for a logic analyser. Step = rising to falling edge, shown as
///   min / median / p99 / max cycles and microseconds, and against --period (200ms on Alice); the
///   period seen (rising to rising) is shown too. CPU load = the pin's duty. With --step-mark toggle
///   (the pin flipped once per step) a step is edge to edge, work and wait: it shows jitter and overruns
///   (a step above 100% of --period), not the work's length. "awake" is the share of batch ends at
///   which the core was not sleeping, whatever the marker.
/// - a scripted host (--uart-input FILE): its bytes go to the firmware's RXD from --uart-input-at on, at
///   the firmware's baud or --uart-input-baud, so a protocol firmware can be driven through a session;
///   --uart-input-every 200ms sends one frame (up to each 0x00 delimiter) a period, as a learner would
///   (paced to the --batch granularity: 62.5 us at the defaults).
/// - UART: bytes sent per second, on average and in the busiest 100 ms, against what the firmware's own
///   baud carries with 8N1 (baud / 10 bytes per second).
/// - EEPROM writes (each cell lasts about 100,000) and watchdog resets.
///
/// LIMITS FOR CI. --max-flash 90% --max-ram 75% (--max-step 50% with --run and --step-pin --period):
/// after the report, each limit exceeded is named on stderr with how far over it is, and the exit status
/// is 3 (errors exit 1). --max-flash is against the bootloader maximum, or the full flash with
/// --no-bootloader. With --step-mark toggle a step is a whole period, so --max-step 105% is the
/// useful form there (5% of jitter or overrun allowed).
///
/// WHAT-IF PLANNER. `tether budget plan --states 15 --actions 3 --cell u8 --mcu pic16f877` says whether a
/// Q-table fits RAM and EEPROM before any firmware is written; see `tether budget plan --help`.
///
/// --json prints one JSON object instead of the text: {"image", "static", "run" (or null), "over"}.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, verbatim_doc_comment)]
pub struct Cmd {
    #[command(subcommand)]
    plan: Option<plan::Sub>,
    /// The firmware image: an ELF file from avr-gcc (sections and symbols) or Intel HEX (flash only).
    #[arg(value_name = "IMAGE", required = true)]
    image: Option<PathBuf>,
    /// The microcontroller the image is for: atmega328p (ELF or HEX) or pic16f877 (gplink HEX, with the
    /// .map beside it for RAM and sections). Default: read from the image (an ELF, or a HEX with
    /// avr-gcc's reset jump, is the ATmega328P's; a HEX setting the PIC's configuration word the
    /// PIC16F877's); given, an image for the other MCU is refused.
    #[arg(long, value_name = "MCU")]
    mcu: Option<String>,
    /// How many of the largest symbols to list.
    #[arg(long, default_value_t = 10, value_name = "N")]
    top: usize,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
    /// Fail (exit 3) when flash is above this share of the maximum, e.g. 90%.
    #[arg(long, value_name = "PERCENT")]
    max_flash: Option<Percent>,
    /// Fail (exit 3) when globals take more than this share of RAM, e.g. 75%.
    #[arg(long, value_name = "PERCENT")]
    max_ram: Option<Percent>,
    /// With --run, --step-pin and --period: fail (exit 3) when the longest step takes more than this share
    /// of the control period, e.g. 50%.
    #[arg(long, value_name = "PERCENT", requires_all = ["run", "step_pin", "period"])]
    max_step: Option<Percent>,
    /// Judge flash against the whole 32,768 bytes (no bootloader) instead of 32,256.
    #[arg(long)]
    no_bootloader: bool,
    /// Also run the image in the emulator and report stack, steps, load, UART and EEPROM use.
    #[arg(long)]
    run: bool,
    /// With --run: emulated seconds to run.
    #[arg(long, default_value_t = 1.0, value_name = "S")]
    seconds: f64,
    /// With --run: stop when the PC reaches this function or label (ELF only).
    #[arg(long, value_name = "NAME", requires = "run")]
    until_symbol: Option<String>,
    /// With --run: the step-marker pin, high while a control step runs (PB5 is the Uno's LED, pin 13; on
    /// the PIC16F877 write it like RB4).
    #[arg(long, value_name = "PIN", requires = "run")]
    step_pin: Option<String>,
    /// With --step-pin: how the firmware marks steps: pulse (high while the step's work runs) or toggle
    /// (flipped once per step; a step is then edge to edge, work and wait).
    #[arg(long, default_value = "pulse", value_name = "MARK", value_parser = args::parse_mark)]
    step_mark: StepMark,
    /// With --step-pin: the control period, as 200ms, 0.2s, 500us or 3200000cycles.
    #[arg(long, value_name = "TIME", requires = "step_pin")]
    period: Option<args::Period>,
    /// With --run: the clock in Hz (default 16 MHz for the ATmega328P, 4 MHz for the PIC16F877).
    #[arg(long, value_name = "HZ")]
    clock: Option<u64>,
    /// With --run: a scripted host: send this file's bytes to the firmware's RXD (frames, commands).
    #[arg(long, value_name = "FILE", requires = "run")]
    uart_input: Option<PathBuf>,
    /// With --uart-input: when the host starts sending, in emulated time (after the firmware's setup).
    #[arg(long, default_value = "10ms", value_name = "TIME")]
    uart_input_at: args::Period,
    /// With --uart-input: send one frame (bytes up to and including a 0x00 delimiter) every TIME instead of
    /// all at once, like a host sending one request a control period; e.g. 200ms.
    #[arg(long, value_name = "TIME", requires = "uart_input")]
    uart_input_every: Option<args::Period>,
    /// With --uart-input: the host's baud rate (default: exactly the firmware's own).
    #[arg(long, value_name = "BAUD")]
    uart_input_baud: Option<u32>,
    /// With --run: cycles between two samples of SP, the pins and the UART.
    #[arg(long, default_value_t = 1000, value_name = "CYCLES")]
    batch: u64,
}

impl Cmd {
    /// Run it.
    pub fn run(self) -> Result<()> {
        if let Some(sub) = self.plan {
            return sub.run();
        }
        let Some(path) = &self.image else { bail!("give an IMAGE (or `tether budget plan ...`)") };
        let mcu = self.image_mcu(path)?;
        if mcu == Mcu::Pic16f877 {
            return pic::run(&self, path);
        }
        let report = StaticReport::from_file(path, mcu, self.top)
            .with_context(|| format!("reading {}", path.display()))?;
        let run = if self.run { Some(self.run_image(path, &report)?) } else { None };
        let over = self.over(&report, run.as_ref());
        let out = std::io::stdout();
        let mut out = out.lock();
        if self.json {
            let value = serde_json::json!({
                "image": path.display().to_string(),
                "static": report,
                "run": run,
                "over": over,
            });
            writeln!(out, "{}", serde_json::to_string_pretty(&value)?)?;
        } else {
            print::static_report(&mut out, &report)?;
            if let Some(run) = &run {
                print::run_report(&mut out, run, self.avr_clock())?;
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

    /// The MCU of --mcu, checked against the image, or the one the image was built for.
    fn image_mcu(&self, path: &std::path::Path) -> Result<Mcu> {
        let kind = match &self.mcu {
            None => tether_bridge::link::image_mcu(path),
            Some(name) => {
                let kind = match Mcu::from_name(name) {
                    Some(Mcu::Pic16f877) => McuKind::Pic16f877,
                    Some(_) => McuKind::Atmega328p,
                    None => bail!("unknown --mcu {name}: use atmega328p or pic16f877"),
                };
                tether_bridge::link::check_image_for(kind, path).with_context(|| {
                    format!("--mcu {name} does not fit the image (leave --mcu out: it is read from the image)")
                })?;
                kind
            }
        };
        Ok(if kind == McuKind::Pic16f877 { Mcu::Pic16f877 } else { Mcu::Atmega328p })
    }

    fn run_image(&self, path: &std::path::Path, report: &StaticReport) -> Result<runtime::RunReport> {
        let image = Image::load(path, MemoryLimits::ATMEGA328P)?;
        let Some(end_of_globals) = report.ram_end_of_globals else {
            bail!(
                "--run needs the end of the globals to paint the stack from, and {} is a HEX file without \
                 sections: use the ELF file",
                path.display()
            )
        };
        let until_pc_bytes = match &self.until_symbol {
            None => None,
            Some(name) => match image.symbol(name) {
                Some(s) if s.space == AddressSpace::Flash => Some(s.address),
                Some(_) => bail!("{name} is data, not code: --until-symbol needs a function or label"),
                None => bail!("{} has no symbol named {name}", path.display()),
            },
        };
        let clock = self.avr_clock();
        let step_pin = match &self.step_pin {
            None => None,
            Some(text) => Some(args::parse_pin(text).map_err(anyhow::Error::msg)?),
        };
        let config = RunConfig {
            clock_hz: clock,
            seconds: self.seconds,
            until_pc_bytes,
            step_pin,
            step_mark: self.step_mark,
            period_cycles: self.period.map(|p| p.cycles(clock)),
            batch_cycles: self.batch,
            uart_input: self.read_uart_input()?,
            uart_input_at: self.uart_input_at.cycles(clock),
            uart_input_baud: self.uart_input_baud,
            uart_input_every: self.uart_input_every.map(|p| p.cycles(clock)),
        };
        Ok(runtime::run(&image, end_of_globals, &config)?)
    }

    fn avr_clock(&self) -> u64 {
        self.clock.unwrap_or(tether_emulator::avr::board::DEFAULT_CLOCK_HZ)
    }

    fn read_uart_input(&self) -> Result<Vec<u8>> {
        let Some(path) = &self.uart_input else { return Ok(Vec::new()) };
        let size = std::fs::metadata(path).with_context(|| format!("reading {}", path.display()))?.len();
        if size > MAX_UART_INPUT_BYTES {
            bail!("{} is {size} bytes: --uart-input takes at most {MAX_UART_INPUT_BYTES}", path.display());
        }
        std::fs::read(path).with_context(|| format!("reading {}", path.display()))
    }

    fn over(&self, report: &StaticReport, run: Option<&runtime::RunReport>) -> Vec<Overage> {
        let mut over = Vec::new();
        if let Some(limit) = self.max_flash {
            let flash = if self.no_bootloader { report.flash_full } else { report.flash };
            over.extend(Overage::check(Resource::Flash, flash.used.into(), flash.total.into(), limit, "bytes"));
        }
        if let (Some(limit), Some(ram)) = (self.max_ram, report.ram) {
            over.extend(Overage::check(Resource::Ram, ram.used.into(), ram.total.into(), limit, "bytes"));
        }
        let step = run.and_then(|r| r.steps.as_ref()).and_then(|s| Some((s.step_cycles?.max, s.control_period_cycles?)));
        if let (Some(limit), Some((max, period))) = (self.max_step, step) {
            over.extend(Overage::check(Resource::Step, max, period, limit, "cycles"));
        }
        over
    }
}
