//! The run-time budget of a PIC16F877 image: run it in the emulator and measure what it takes.
//!
//! The PIC's return stack is not in RAM but in 8 hardware levels that wrap silently on the chip when a
//! 9th call is made; the emulator counts every level in use, so the report gives the deepest nesting
//! reached (calls and interrupts together) and every overflow, which on silicon would have lost a return
//! address. Steps, the UART and the EEPROM are measured as for the ATmega328P ([`super::runtime`]): a
//! step-marker pin's edges (pulse or toggle), bytes per second against the firmware's own baud, and
//! EEPROM writes. Time is in instruction cycles (4 oscillator clocks; 1 us at Alice's 4 MHz).

use super::BudgetError;
use super::runtime::{
    BITS_PER_BYTE_8N1, HostScript, RunEnd, StepMark, StepReport, StepTracker, UART_WINDOWS_PER_SECOND,
    UartReport, UartTracker, percent,
};
use crate::board::{Board, Pin};
use crate::image::pic14::PicImage;
use crate::pic14::{Pic16f877, RunStop};
use serde::Serialize;

/// Levels of the PIC16F877's hardware return stack.
pub const HARDWARE_STACK_LEVELS: u8 = 8;

/// What to run and what to watch.
#[derive(Debug, Clone, PartialEq)]
pub struct PicRunConfig {
    /// Oscillator frequency in Hz (4 MHz on Alice).
    pub clock_hz: u64,
    /// Stop after this many emulated seconds.
    pub seconds: f64,
    /// Stop earlier when the PC reaches this word address (a label from the map).
    pub until_pc: Option<u16>,
    /// The step-marker pin.
    pub step_pin: Option<Pin>,
    /// How the firmware marks steps.
    pub step_mark: StepMark,
    /// The control period in instruction cycles, to compare steps with.
    pub period_cycles: Option<u64>,
    /// Bytes a scripted host sends to the firmware's RX.
    pub uart_input: Vec<u8>,
    /// When the host starts, in instruction cycles.
    pub uart_input_at: u64,
    /// One frame every this many cycles instead of all at once.
    pub uart_input_every: Option<u64>,
    /// Instruction cycles between two looks at the pins and the UART.
    pub batch_cycles: u64,
}

/// The hardware stack over the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct HardwareStack {
    /// Levels the chip has (8).
    pub levels: u8,
    /// The deepest nesting reached (calls and interrupts).
    pub peak_depth: u8,
    /// Levels never used at the peak.
    pub margin_levels: u8,
    /// Calls made with all 8 levels in use: each lost the oldest return address on silicon.
    pub overflows: u64,
    /// Returns with nothing on the stack.
    pub underflows: u64,
}

/// The run-time budget of a PIC image.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PicRunReport {
    /// Why it ended.
    pub end: RunEnd,
    /// Instruction cycles run.
    pub cycles: u64,
    /// Emulated seconds.
    pub seconds: f64,
    /// The hardware stack.
    pub stack: HardwareStack,
    /// The step marker, when one was given.
    pub steps: Option<StepReport>,
    /// Percentage of batch ends at which the core was awake (not in SLEEP).
    pub awake_percent: f64,
    /// The UART.
    pub uart: UartReport,
    /// EEPROM writes completed.
    pub eeprom_writes: u64,
    /// Watchdog resets during the run.
    pub watchdog_resets: u64,
}

/// Run `image` as `config` says.
pub fn run(image: &PicImage, config: &PicRunConfig) -> Result<PicRunReport, BudgetError> {
    if !(config.seconds > 0.0 && config.seconds.is_finite()) {
        return Err(BudgetError::NoRunLimit);
    }
    let emu = |cycle: u64| move |source| BudgetError::Emulator { cycle, source };
    let mut board = Pic16f877::with_clock(config.clock_hz);
    board.load_flash(&image.words).map_err(emu(0))?;
    if let Some(word) = image.config {
        board.set_config(word);
    }
    if let Some(eeprom) = &image.eeprom {
        board.load_eeprom(eeprom).map_err(emu(0))?;
    }
    let hz = Board::cycle_hz(&board);
    let limit = (config.seconds * hz as f64).min(u64::MAX as f64) as u64;
    let batch = config.batch_cycles.max(1);
    let window = (hz / UART_WINDOWS_PER_SECOND).max(1);
    let mut steps = StepTracker::new(config.step_mark);
    let mut uart = UartTracker::default();
    let mut host = HostScript::from_parts(&config.uart_input, config.uart_input_at, config.uart_input_every);
    let (mut samples, mut awake) = (0u64, 0u64);
    let mut edges = Vec::new();
    let mut out = Vec::new();
    let end = loop {
        let now = board.cycles();
        if let Some(slice) = host.due(now, board.uart_input_pending()) {
            board.push_uart_input(slice);
        }
        let target = now.saturating_add(batch).min(limit);
        let stop = match config.until_pc {
            None => board.run_until(target),
            Some(pc) => board.run_until_pc(pc, target),
        }
        .map_err(emu(now))?;
        samples += 1;
        awake += u64::from(!board.io().asleep());
        edges.clear();
        Board::drain_pin_edges(&mut board, &mut edges);
        if let Some(pin) = config.step_pin {
            for e in edges.iter().filter(|e| e.pin == pin) {
                steps.edge(e.cycle, e.high);
            }
        }
        out.clear();
        Board::drain_uart_output(&mut board, &mut out);
        for (cycle, _) in &out {
            uart.byte(cycle / window);
        }
        match stop {
            RunStop::PcReached => break RunEnd::Symbol,
            _ if board.cycles() >= limit => break RunEnd::Time,
            _ => {}
        }
    };
    let cycles = board.cycles();
    let seconds = cycles as f64 / hz as f64;
    let s = board.stack_report();
    let stack = HardwareStack {
        levels: HARDWARE_STACK_LEVELS,
        peak_depth: s.peak_depth,
        margin_levels: HARDWARE_STACK_LEVELS.saturating_sub(s.peak_depth),
        overflows: s.overflows,
        underflows: s.underflows,
    };
    let baud = board.uart_baud();
    let capacity = baud / BITS_PER_BYTE_8N1;
    let average = if seconds > 0.0 { uart.total as f64 / seconds } else { 0.0 };
    let peak = if cycles < window { average } else { uart.peak as f64 * UART_WINDOWS_PER_SECOND as f64 };
    Ok(PicRunReport {
        end,
        cycles,
        seconds,
        stack,
        steps: config.step_pin.map(|pin| steps.report_named(format!("R{}{}", pin.port.letter(), pin.bit), config.period_cycles, cycles)),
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
        watchdog_resets: board.watchdog_resets(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::image::pic14::parse_hex;

    fn table1() -> PicImage {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../firmware/pic14/table1/table1.hex");
        parse_hex(&std::fs::read(path).unwrap()).unwrap()
    }

    #[test]
    fn the_table1_program_nests_calls_within_the_hardware_stack() {
        let config = PicRunConfig {
            clock_hz: 4_000_000,
            seconds: 0.5,
            until_pc: None,
            step_pin: None,
            step_mark: StepMark::Pulse,
            period_cycles: None,
            uart_input: Vec::new(),
            uart_input_at: 0,
            uart_input_every: None,
            batch_cycles: 1000,
        };
        let r = run(&table1(), &config).unwrap();
        assert_eq!(r.end, RunEnd::Time);
        // main -> report -> put_u16 -> __moduint and the float routines' own helpers: a few levels, never 8.
        assert!((2..HARDWARE_STACK_LEVELS).contains(&r.stack.peak_depth), "{:?}", r.stack);
        assert_eq!((r.stack.overflows, r.watchdog_resets), (0, 0));
        // Eight lines of about 14 characters and "end".
        assert!((100..200).contains(&r.uart.bytes_out), "{}", r.uart.bytes_out);
        assert!((r.uart.baud - 19_231.0).abs() < 1.0);
        let zero = PicRunConfig { seconds: 0.0, ..config };
        assert!(matches!(run(&table1(), &zero), Err(BudgetError::NoRunLimit)));
    }
}
