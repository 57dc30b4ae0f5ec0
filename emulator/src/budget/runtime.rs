//! The run-time budget: run an image in the emulated ATmega328P and measure what it takes.
//!
//! **Stack: painted, not only sampled.** Before the first instruction, every SRAM byte between the end of
//! the globals (avr-libc's `__heap_start`, i.e. past `.data`, `.bss` and `.noinit`) and RAMEND is filled
//! with [`PAINT`] (0xC5, the value of avr-libc's FAQ's `StackPaint`); avr-gcc's start-up code clears
//! only `.bss` and copies only `.data`, so the painted bytes stay until something writes them. After the
//! run the lowest byte that is not paint is the deepest the stack ever went, interrupts included, exact
//! to the byte except for two cases: a push of the value 0xC5 itself onto the deepest byte reads as
//! untouched (the peak is then under-reported by the run of 0xC5s at its bottom), and a program that uses
//! the heap (`malloc`) writes above the globals too, so heap and stack are counted together. As a
//! cross-check the stack pointer is also sampled between instruction batches ([`RunConfig::batch_cycles`]);
//! that figure can only be shallower, since it misses peaks that come and go inside a batch.
//!
//! **Steps.** Two marker conventions ([`StepMark`]), both visible to a logic analyser on a real board:
//! - `Pulse`: the firmware raises the pin when a control step starts and lowers it when the step's work
//!   is done. A step's length is rising edge to falling edge, in cycles; the period seen is rising edge to
//!   rising edge. CPU load is the marker's duty (time inside steps over the run).
//! - `Toggle`: the firmware toggles the pin once per step. Every edge starts a step, so the interval
//!   between two edges is one whole step, work and wait; it shows the loop's jitter and any step that
//!   overran its period, but not how long the work took, and there is no duty.
//!
//! Independently of the marker, the share of batch ends at which the core was awake rather than sleeping
//! is a sampled estimate of all work, interrupts included.
//!
//! Everything is read through the board's public API: `run_until` / `run_until_pc`, `cpu().sp`,
//! `pin_changes()`, `uart_output()`, `uart_baud()`, `eeprom_writes()`, `sleep_mode()`; painting writes
//! SRAM through `io_mut().sram_mut()` once, before the first instruction.

use super::BudgetError;
use crate::avr::cpu::RAMEND;
use crate::avr::io::SRAM_START;
use crate::avr::peripherals::gpio::Port;
use crate::avr::{Atmega328p, RunStop};
use crate::image::Image;
use serde::Serialize;

/// The byte painted over the free SRAM (avr-libc FAQ's `StackPaint` uses the same).
pub const PAINT: u8 = 0xC5;
/// Step lengths kept for percentiles; steps past this still count and update min / max.
pub const MAX_STEP_SAMPLES: usize = 1 << 20;
/// Bits a UART byte takes on the wire with 8N1 framing (start, 8 data, stop).
pub(super) const BITS_PER_BYTE_8N1: f64 = 10.0;
/// Bytes of the host script handed to the board at a time, and the backlog below which the next slice
/// goes: small enough that the board's input queue never refuses one.
const UART_INPUT_SLICE: usize = 4096;
/// The byte that ends every frame of tether's protocol (COBS-encoded, so it occurs nowhere else).
const FRAME_DELIMITER: u8 = 0x00;
/// The window the busiest UART stretch is measured over: a tenth of a second.
pub(super) const UART_WINDOWS_PER_SECOND: u64 = 10;

/// What to run and what to watch.
#[derive(Debug, Clone, PartialEq)]
pub struct RunConfig {
    /// The MCU clock in Hz.
    pub clock_hz: u64,
    /// Stop after this many emulated seconds.
    pub seconds: f64,
    /// Stop earlier when the PC reaches this flash byte address (a symbol's address).
    pub until_pc_bytes: Option<u32>,
    /// The step-marker pin.
    pub step_pin: Option<(Port, u8)>,
    /// How the firmware marks steps on it.
    pub step_mark: StepMark,
    /// The control period the steps are judged against, in cycles.
    pub period_cycles: Option<u64>,
    /// Cycles between two looks at SP, the pins and the UART (smaller: finer SP samples, slower).
    pub batch_cycles: u64,
    /// A scripted host: bytes sent to the firmware's RXD, fed in slices so none is refused.
    pub uart_input: Vec<u8>,
    /// The cycle from which the host starts sending (after the firmware has set its UART up).
    pub uart_input_at: u64,
    /// The host's baud rate; `None`: exactly the firmware's own.
    pub uart_input_baud: Option<u32>,
    /// Pace the script by frames: split it after each 0x00 (the protocol's frame delimiter) and send one
    /// frame every this many cycles, as a host that sends one request a control period does. `None`:
    /// send it all as fast as the line allows.
    pub uart_input_every: Option<u64>,
}

impl RunConfig {
    /// A run of `seconds` at 16 MHz with 1,000-cycle batches and nothing else watched.
    pub fn new(seconds: f64) -> Self {
        Self {
            clock_hz: crate::avr::board::DEFAULT_CLOCK_HZ,
            seconds,
            until_pc_bytes: None,
            step_pin: None,
            step_mark: StepMark::Pulse,
            period_cycles: None,
            batch_cycles: 1000,
            uart_input: Vec::new(),
            uart_input_at: 0,
            uart_input_baud: None,
            uart_input_every: None,
        }
    }
}

/// How the firmware marks control steps on the marker pin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum StepMark {
    /// High while a step's work runs: step = rising to falling edge.
    #[default]
    Pulse,
    /// Toggled once per step: step = edge to edge.
    Toggle,
}

/// Why the run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunEnd {
    /// The emulated time ran out.
    Time,
    /// The firmware executed `cli; sleep`.
    SleepCli,
    /// The PC reached the symbol asked for.
    Symbol,
}

/// The stack's peak.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct StackReport {
    /// First data address past the globals, where the painting started.
    pub end_of_globals: u32,
    /// RAMEND (0x8FF), where the stack starts.
    pub ramend: u32,
    /// Deepest stack from the paint: bytes from RAMEND down to the lowest byte written.
    pub peak_bytes: u32,
    /// Bytes still untouched between the globals and the deepest stack byte.
    pub margin_bytes: u32,
    /// The lowest SP seen at a batch end.
    pub min_sp_sampled: u16,
    /// RAMEND - that SP: a lower bound of the peak.
    pub peak_bytes_sampled: u32,
    /// SP samples taken.
    pub samples: u64,
    /// Whether the stack reached the globals (no paint left, or SP sampled below their end).
    pub overflow: bool,
}

/// min / median / p99 / max of some cycle counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct CycleStats {
    /// How many values (all of them, kept or not).
    pub count: u64,
    /// Smallest.
    pub min: u64,
    /// Median (nearest rank).
    pub median: u64,
    /// 99th percentile (nearest rank).
    pub p99: u64,
    /// Largest.
    pub max: u64,
}

impl CycleStats {
    pub(super) fn of(values: &mut [u64], count: u64, min: u64, max: u64) -> Option<Self> {
        if values.is_empty() {
            return None;
        }
        values.sort_unstable();
        let rank = |p: f64| {
            let r = (p / 100.0 * values.len() as f64).ceil() as usize;
            values[r.clamp(1, values.len()) - 1]
        };
        Some(Self { count, min, median: rank(50.0), p99: rank(99.0), max })
    }
}

/// The control steps seen on the marker pin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepReport {
    /// The pin, as `PB5`.
    pub pin: String,
    /// The marker convention.
    pub mark: StepMark,
    /// Step lengths in cycles (pulse: rising to falling edge; toggle: edge to edge); `None` when no step
    /// completed.
    pub step_cycles: Option<CycleStats>,
    /// Pulse marks: rising edge to rising edge, in cycles; `None` with fewer than two steps, and for
    /// toggle marks (where it is the step itself).
    pub period_cycles: Option<CycleStats>,
    /// The control period asked for, in cycles.
    pub control_period_cycles: Option<u64>,
    /// The longest step as a percentage of the control period.
    pub worst_step_percent: Option<f64>,
    /// Pulse marks: time inside steps over the run, percent; `None` for toggle marks.
    pub duty_percent: Option<f64>,
}

/// The UART's traffic.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct UartReport {
    /// Bytes the firmware sent.
    pub bytes_out: u64,
    /// Bytes the scripted host handed to the firmware's receiver.
    pub bytes_in: u64,
    /// Averaged over the run.
    pub bytes_per_second: f64,
    /// The busiest tenth of a second, scaled to bytes per second (the average for shorter runs).
    pub peak_bytes_per_second: f64,
    /// The baud rate the firmware set (UBRR0, U2X0) at the end of the run.
    pub baud: f64,
    /// What that baud carries with 8N1: baud / 10 bytes per second.
    pub capacity_bytes_per_second: f64,
    /// Peak over capacity, percent.
    pub peak_percent: f64,
    /// Bytes lost (output not drained, input refused, overruns), from the board.
    pub dropped: (u64, u64, u64),
}

/// The run-time budget.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunReport {
    /// Why it ended.
    pub end: RunEnd,
    /// Cycles run.
    pub cycles: u64,
    /// Emulated seconds.
    pub seconds: f64,
    /// The stack.
    pub stack: StackReport,
    /// The step marker, when one was given.
    pub steps: Option<StepReport>,
    /// Percentage of batch ends at which the core was awake.
    pub awake_percent: f64,
    /// The UART.
    pub uart: UartReport,
    /// EEPROM writes completed (each wears one cell; the datasheet gives 100,000 per cell).
    pub eeprom_writes: u64,
    /// Watchdog resets during the run (a healthy firmware has none).
    pub watchdog_resets: u64,
}

/// Run `image` as `config` says; `end_of_globals` is the first data address past `.noinit` (the static
/// report's `ram_end_of_globals`).
pub fn run(image: &Image, end_of_globals: u32, config: &RunConfig) -> Result<RunReport, BudgetError> {
    if !(config.seconds > 0.0 && config.seconds.is_finite()) {
        return Err(BudgetError::NoRunLimit);
    }
    let mut board = Atmega328p::with_clock(config.clock_hz);
    let emu = |cycle: u64| move |source| BudgetError::Emulator { cycle, source };
    board.load_flash(&image.flash).map_err(emu(0))?;
    if let Some(eeprom) = &image.eeprom {
        board.load_eeprom(eeprom).map_err(emu(0))?;
    }
    let ramend = u32::from(RAMEND);
    let sram_start = u32::from(SRAM_START);
    let paint_from = end_of_globals.max(sram_start);
    if paint_from <= ramend {
        let sram = board.io_mut().sram_mut();
        sram[(paint_from - sram_start) as usize..].fill(PAINT);
    }

    let limit = (config.seconds * board.clock_hz() as f64).min(u64::MAX as f64) as u64;
    let batch = config.batch_cycles.max(1);
    let window = (board.clock_hz() / UART_WINDOWS_PER_SECOND).max(1);
    let mut steps = StepTracker { mark: config.step_mark, ..StepTracker::default() };
    let mut uart = UartTracker::default();
    let mut min_sp = board.cpu().sp;
    let (mut samples, mut awake) = (0u64, 0u64);
    let resets_before = board.watchdog_resets();
    let mut host = HostScript::new(config);
    let end = loop {
        let now = board.cycles();
        if let Some(slice) = host.due(now, board.uart_input_pending()) {
            match config.uart_input_baud {
                None => board.push_uart_input(slice),
                Some(baud) => board.push_uart_input_at_baud(slice, baud).map_err(emu(now))?,
            }
        }
        let target = now.saturating_add(batch).min(limit);
        let stop = match config.until_pc_bytes {
            None => board.run_until(target),
            Some(pc) => board.run_until_pc(pc, target),
        }
        .map_err(emu(now))?;
        min_sp = min_sp.min(board.cpu().sp);
        samples += 1;
        awake += u64::from(board.sleep_mode().is_none());
        if let Some((port, bit)) = config.step_pin {
            for change in board.pin_changes().filter(|c| c.port == port && c.bit == bit) {
                steps.edge(change.cycle, change.high);
            }
        } else {
            board.pin_changes().for_each(drop);
        }
        if stop == RunStop::SleepingInterruptsOff {
            board.flush_uart_tx();
        }
        for (cycle, _) in board.uart_output() {
            uart.byte(cycle / window);
        }
        match stop {
            RunStop::SleepingInterruptsOff => break RunEnd::SleepCli,
            RunStop::PcReached => break RunEnd::Symbol,
            _ if board.cycles() >= limit => break RunEnd::Time,
            _ => {}
        }
    };

    let cycles = board.cycles();
    let seconds = cycles as f64 / board.clock_hz() as f64;
    let stack = stack_report(board.sram(), paint_from, end_of_globals, min_sp, samples);
    let step_report = config.step_pin.map(|pin| steps.report(pin, config.period_cycles, cycles));
    let baud = board.uart_baud();
    let capacity = baud / BITS_PER_BYTE_8N1;
    let average = if seconds > 0.0 { uart.total as f64 / seconds } else { 0.0 };
    // A run shorter than one window has no busiest window: its average is its peak.
    let peak = if cycles < window { average } else { uart.peak as f64 * UART_WINDOWS_PER_SECOND as f64 };
    Ok(RunReport {
        end,
        cycles,
        seconds,
        stack,
        steps: step_report,
        awake_percent: percent(awake, samples),
        uart: UartReport {
            bytes_out: uart.total,
            bytes_in: host.fed as u64,
            bytes_per_second: average,
            peak_bytes_per_second: peak,
            baud,
            capacity_bytes_per_second: capacity,
            peak_percent: if capacity > 0.0 { peak * 100.0 / capacity } else { 0.0 },
            dropped: board.uart_dropped(),
        },
        eeprom_writes: board.eeprom_writes(),
        watchdog_resets: board.watchdog_resets() - resets_before,
    })
}

pub(super) fn percent(part: u64, whole: u64) -> f64 {
    if whole == 0 { 0.0 } else { part as f64 * 100.0 / whole as f64 }
}

/// Read the paint back.
fn stack_report(sram: &[u8], paint_from: u32, end_of_globals: u32, min_sp: u16, samples: u64) -> StackReport {
    let ramend = u32::from(RAMEND);
    let sram_start = u32::from(SRAM_START);
    let painted = sram.get((paint_from.min(ramend + 1) - sram_start) as usize..).unwrap_or(&[]);
    let untouched = painted.iter().take_while(|&&b| b == PAINT).count() as u32;
    let lowest_written = paint_from.saturating_add(untouched);
    let peak_bytes = (ramend + 1).saturating_sub(lowest_written);
    let peak_bytes_sampled = ramend.saturating_sub(u32::from(min_sp));
    StackReport {
        end_of_globals,
        ramend,
        peak_bytes,
        margin_bytes: untouched,
        min_sp_sampled: min_sp,
        peak_bytes_sampled,
        samples,
        overflow: untouched == 0 || u32::from(min_sp) < end_of_globals,
    }
}

/// The scripted host: which bytes are due, and how many went.
#[derive(Debug)]
pub(super) struct HostScript<'a> {
    bytes: &'a [u8],
    pub(super) fed: usize,
    next: u64,
    every: Option<u64>,
}

impl<'a> HostScript<'a> {
    fn new(config: &'a RunConfig) -> Self {
        Self::from_parts(&config.uart_input, config.uart_input_at, config.uart_input_every)
    }

    /// `bytes` from cycle `at` on, all at once or one frame `every` cycles.
    pub(super) fn from_parts(bytes: &'a [u8], at: u64, every: Option<u64>) -> Self {
        Self { bytes, fed: 0, next: at, every: every.filter(|&e| e > 0) }
    }

    /// The bytes to hand the board now, if any: paced, one frame when its time has come; unpaced, a
    /// slice whenever the board's backlog is short.
    pub(super) fn due(&mut self, now: u64, pending: usize) -> Option<&'a [u8]> {
        if now < self.next || self.fed >= self.bytes.len() || pending >= UART_INPUT_SLICE {
            return None;
        }
        let rest = &self.bytes[self.fed..];
        let len = match self.every {
            Some(every) => {
                self.next = self.next.saturating_add(every);
                // One frame, its delimiter included; a frame longer than a slice is cut (and counted
                // as sent), which only a malformed script has.
                rest.iter().position(|&b| b == FRAME_DELIMITER).map_or(rest.len(), |i| i + 1)
            }
            None => rest.len(),
        }
        .min(UART_INPUT_SLICE);
        self.fed += len;
        Some(&rest[..len])
    }
}

/// Edges of the step-marker pin, turned into step lengths and periods.
#[derive(Debug, Default)]
pub(super) struct StepTracker {
    pub(super) mark: StepMark,
    last_edge: Option<u64>,
    last_rise: Option<u64>,
    high: bool,
    steps: Vec<u64>,
    periods: Vec<u64>,
    step_count: u64,
    period_count: u64,
    step_min: u64,
    step_max: u64,
    period_min: u64,
    period_max: u64,
    inside: u64,
}

impl StepTracker {
    /// A tracker for the `mark` convention.
    pub(super) fn new(mark: StepMark) -> Self {
        Self { mark, ..Self::default() }
    }

    pub(super) fn edge(&mut self, cycle: u64, high: bool) {
        if high == self.high {
            return;
        }
        self.high = high;
        if self.mark == StepMark::Toggle {
            if let Some(prev) = self.last_edge {
                let s = cycle - prev;
                keep(&mut self.steps, &mut self.step_count, &mut self.step_min, &mut self.step_max, s);
            }
            self.last_edge = Some(cycle);
            return;
        }
        if high {
            if let Some(prev) = self.last_rise {
                let p = cycle - prev;
                keep(&mut self.periods, &mut self.period_count, &mut self.period_min, &mut self.period_max, p);
            }
            self.last_rise = Some(cycle);
        } else if let Some(rise) = self.last_rise {
            let s = cycle - rise;
            self.inside += s;
            keep(&mut self.steps, &mut self.step_count, &mut self.step_min, &mut self.step_max, s);
        }
    }

    fn report(&mut self, pin: (Port, u8), period: Option<u64>, cycles: u64) -> StepReport {
        let letter = match pin.0 {
            Port::B => 'B',
            Port::C => 'C',
            Port::D => 'D',
        };
        self.report_named(format!("P{letter}{}", pin.1), period, cycles)
    }

    /// The report, for a pin named `pin` (`PB5`, `RB4`).
    pub(super) fn report_named(&mut self, pin: String, period: Option<u64>, cycles: u64) -> StepReport {
        let step_cycles = CycleStats::of(&mut self.steps, self.step_count, self.step_min, self.step_max);
        let period_cycles =
            CycleStats::of(&mut self.periods, self.period_count, self.period_min, self.period_max);
        StepReport {
            pin,
            mark: self.mark,
            worst_step_percent: period
                .filter(|&p| p > 0)
                .zip(step_cycles)
                .map(|(p, s)| s.max as f64 * 100.0 / p as f64),
            step_cycles,
            period_cycles,
            control_period_cycles: period,
            duty_percent: (self.mark == StepMark::Pulse).then(|| percent(self.inside, cycles)),
        }
    }
}

fn keep(values: &mut Vec<u64>, count: &mut u64, min: &mut u64, max: &mut u64, v: u64) {
    *min = if *count == 0 { v } else { (*min).min(v) };
    *max = (*max).max(v);
    *count += 1;
    if values.len() < MAX_STEP_SAMPLES {
        values.push(v);
    }
}

/// UART bytes, total and per window.
#[derive(Debug, Default)]
pub(super) struct UartTracker {
    pub(super) total: u64,
    window: u64,
    in_window: u64,
    pub(super) peak: u64,
}

impl UartTracker {
    pub(super) fn byte(&mut self, window: u64) {
        if window != self.window {
            self.window = window;
            self.in_window = 0;
        }
        self.in_window += 1;
        self.peak = self.peak.max(self.in_window);
        self.total += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_use_nearest_rank() {
        let mut v: Vec<u64> = (1..=100).rev().collect();
        let s = CycleStats::of(&mut v, 100, 1, 100).unwrap();
        assert_eq!((s.min, s.median, s.p99, s.max), (1, 50, 99, 100));
        assert_eq!(CycleStats::of(&mut [], 0, 0, 0), None);
    }

    #[test]
    fn steps_are_rise_to_fall_and_periods_rise_to_rise() {
        let mut t = StepTracker::default();
        for (c, h) in [(100, true), (130, false), (300, true), (340, false), (340, false), (500, true)] {
            t.edge(c, h);
        }
        let r = t.report((Port::B, 5), Some(200), 1000);
        let s = r.step_cycles.unwrap();
        assert_eq!((s.count, s.min, s.max), (2, 30, 40));
        let p = r.period_cycles.unwrap();
        assert_eq!((p.count, p.min, p.max), (2, 200, 200));
        assert_eq!(r.worst_step_percent, Some(20.0));
        assert_eq!(r.duty_percent, Some(7.0));
    }

    #[test]
    fn a_paced_script_sends_one_frame_a_period() {
        let mut config = RunConfig::new(1.0);
        config.uart_input = vec![1, 2, 0, 3, 0, 4, 5];
        config.uart_input_at = 100;
        config.uart_input_every = Some(50);
        let mut host = HostScript::new(&config);
        assert_eq!(host.due(99, 0), None);
        assert_eq!(host.due(100, 0), Some(&[1u8, 2, 0][..]));
        assert_eq!(host.due(120, 0), None);
        assert_eq!(host.due(150, 0), Some(&[3u8, 0][..]));
        assert_eq!(host.due(200, 0), Some(&[4u8, 5][..]), "a last frame without its delimiter still goes");
        assert_eq!(host.due(250, 0), None);
        assert_eq!(host.fed, 7);
        config.uart_input_every = None;
        let mut host = HostScript::new(&config);
        assert_eq!(host.due(100, UART_INPUT_SLICE), None, "waits while the board's backlog is long");
        assert_eq!(host.due(100, 0).map(<[u8]>::len), Some(7));
    }

    #[test]
    fn toggle_marks_make_every_edge_a_step() {
        let mut t = StepTracker { mark: StepMark::Toggle, ..StepTracker::default() };
        for (c, h) in [(100, true), (300, false), (520, true), (520, true), (700, false)] {
            t.edge(c, h);
        }
        let r = t.report((Port::D, 2), Some(200), 1000);
        let s = r.step_cycles.unwrap();
        assert_eq!((s.count, s.min, s.median, s.max), (3, 180, 200, 220));
        assert_eq!(r.period_cycles, None);
        assert_eq!(r.worst_step_percent, Some(110.0), "a step that overran its period shows above 100 %");
        assert_eq!(r.duty_percent, None);
        assert_eq!(r.pin, "PD2");
    }

    #[test]
    fn paint_read_back_finds_the_lowest_written_byte() {
        let mut sram = vec![0u8; 2048];
        let paint_from = 0x100 + 500;
        sram[500..].fill(PAINT);
        // The stack went down to 0x8FF - 99 = 0x89C: 100 bytes.
        for b in &mut sram[2048 - 100..] {
            *b = 0x11;
        }
        let r = stack_report(&sram, paint_from, paint_from, 0x8FF - 40, 3);
        assert_eq!(r.peak_bytes, 100);
        assert_eq!(r.margin_bytes, 2048 - 500 - 100);
        assert_eq!(r.peak_bytes_sampled, 40);
        assert!(!r.overflow);
        sram[500] = 0;
        assert!(stack_report(&sram, paint_from, paint_from, 0x8FF, 1).overflow);
    }
}
