//! Images that take no input: float-q-ops (firmware/float-q/fq_ops.c) and float-q-bench (fq_bench.c)
//! never enable their USART and read no pin; the first times sdcc's float helpers and `expf` between
//! toggles of a marker pin, for ever, the second runs float learning steps back to back, toggling the
//! marker after each. What they take is nothing, so what is tested is that nothing from outside changes
//! them: while a hostile stream arrives on RX (random bytes and frames, at 19200 baud) and every input pin
//! and ADC channel is driven with random levels and voltages, the time between consecutive marker
//! toggles repeats exactly, loop after loop (float-q-ops), or every toggle comes at the cycle it comes at
//! in an undisturbed run of the same image (float-q-bench, whose steps differ from one another), and the
//! chip never resets, overflows its hardware stack or stores outside its data.

use tether_emulator::board::{Pin, PinEdge, PortName};
use tether_emulator::rng::Rng;

use super::chip::Chip;

/// What an image without input does that the harness can watch.
#[derive(Debug, Clone, Copy)]
pub struct QuietSpec {
    /// The marker pin it toggles.
    pub marker: Pin,
    /// Toggles in one loop of its program; 0: no loop repeats, compare with an undisturbed run.
    pub toggles_per_loop: usize,
    /// Cycles of one byte of line noise (the UART's rate were it on).
    pub byte_cycles: u64,
    /// Input pins driven at random (none the firmware drives).
    pub inputs: &'static [Pin],
    /// ADC channels set at random.
    pub adc_channels: u8,
}

/// float-q-ops: RB4 toggled 10 times a loop (fq_ops.c's `main`).
pub const FLOAT_Q_OPS: QuietSpec = QuietSpec {
    marker: Pin::new(PortName::B, 4),
    toggles_per_loop: 10,
    byte_cycles: 520,
    inputs: &[
        Pin::new(PortName::A, 0),
        Pin::new(PortName::A, 4),
        Pin::new(PortName::C, 0),
        Pin::new(PortName::C, 3),
        Pin::new(PortName::C, 7),
        Pin::new(PortName::D, 0),
        Pin::new(PortName::D, 5),
        Pin::new(PortName::E, 1),
    ],
    adc_channels: 8,
};

/// float-q-bench: RB4 toggled after each learning step (fq_bench.c's `step_done`).
pub const FLOAT_Q_BENCH: QuietSpec = QuietSpec {
    toggles_per_loop: 0,
    ..FLOAT_Q_OPS
};

/// One unit of disturbance: 1-40 random bytes and a 0 pushed into the UART, one input pin set at random,
/// one ADC channel set to a random voltage; the bytes sent and the cycle their line time ends.
fn disturb(chip: &mut Chip, spec: &QuietSpec, rng: &mut Rng) -> (u64, u64) {
    let n = 1 + rng.below(40) as usize;
    let mut noise: Vec<u8> = (0..n).map(|_| rng.next_u64() as u8).collect();
    noise.push(0);
    chip.board().push_uart_input(&noise);
    let pin = spec.inputs[rng.below(spec.inputs.len() as u64) as usize];
    chip.board().set_pin(pin, rng.below(2) == 0).expect("an input pin");
    let ch = rng.below(u64::from(spec.adc_channels)) as u8;
    chip.board().set_adc_voltage(ch, rng.unit() * 5.0).expect("an ADC channel");
    (noise.len() as u64, chip.cycles() + noise.len() as u64 * spec.byte_cycles)
}

/// Feeds `frames` pieces of noise while watching the marker; returns what to print. `reference` is
/// the same image left alone, run alongside when the spec has no repeating loop.
pub fn drive(
    chip: &mut Chip,
    mut reference: Chip,
    spec: &QuietSpec,
    frames: u64,
    seed: u64,
) -> String {
    if spec.toggles_per_loop == 0 {
        return drive_against(chip, &mut reference, spec, frames, seed);
    }
    let mut rng = Rng::new(seed);
    let mut edges: Vec<PinEdge> = Vec::new();
    // Start-up, then the watches.
    let hz = chip.board().cycle_hz();
    chip.run_until(hz / 10);
    chip.board().drain_pin_edges(&mut edges);
    chip.arm_watches();
    edges.clear();
    let mut intervals: Vec<u64> = Vec::new();
    let mut last_edge: Option<u64> = None;
    let mut reference: Option<Vec<u64>> = None;
    let mut loops = 0u64;
    let mut bytes = 0u64;
    for unit in 0..frames {
        let (sent, end) = disturb(chip, spec, &mut rng);
        bytes += sent;
        chip.run_until(end);
        edges.clear();
        chip.board().drain_pin_edges(&mut edges);
        for e in edges.iter().filter(|e| e.pin == spec.marker) {
            if let Some(prev) = last_edge {
                intervals.push(e.cycle - prev);
            }
            last_edge = Some(e.cycle);
        }
        // Compare whole loops, aligned on the first loop seen.
        while intervals.len() >= spec.toggles_per_loop {
            let one: Vec<u64> = intervals.drain(..spec.toggles_per_loop).collect();
            match &reference {
                None => reference = Some(one),
                Some(r) => assert_eq!(
                    &one, r,
                    "unit {unit}: loop {loops} timed differently: the program was disturbed"
                ),
            }
            loops += 1;
        }
    }
    assert!(
        loops > 10 || frames < 1_000,
        "only {loops} loops of the marker"
    );
    let _ = chip.board().uart_input_pending();
    format!(
        "{frames} pieces of line noise ({bytes} bytes on RX, the USART off), random levels on {} input pins and voltages on \
         {} ADC channels; {loops} loops of the marker, every one timed exactly as the first ({:?} cycles between toggles)",
        spec.inputs.len(),
        spec.adc_channels,
        reference.unwrap_or_default()
    )
}

/// As [`drive`], each marker toggle compared with `reference`'s, which gets no input.
fn drive_against(
    chip: &mut Chip,
    reference: &mut Chip,
    spec: &QuietSpec,
    frames: u64,
    seed: u64,
) -> String {
    let mut rng = Rng::new(seed);
    let mut edges: Vec<PinEdge> = Vec::new();
    let mut want: Vec<PinEdge> = Vec::new();
    let hz = chip.board().cycle_hz();
    chip.run_until(hz / 10);
    reference.run_until(hz / 10);
    chip.board().drain_pin_edges(&mut edges);
    reference.board().drain_pin_edges(&mut want);
    chip.arm_watches();
    edges.clear();
    want.clear();
    let mut toggles = 0u64;
    let mut bytes = 0u64;
    for unit in 0..frames {
        let (sent, end) = disturb(chip, spec, &mut rng);
        bytes += sent;
        chip.run_until(end);
        reference.run_until(end);
        edges.clear();
        want.clear();
        chip.board().drain_pin_edges(&mut edges);
        reference.board().drain_pin_edges(&mut want);
        let got: Vec<u64> = edges
            .iter()
            .filter(|e| e.pin == spec.marker)
            .map(|e| e.cycle)
            .collect();
        let exp: Vec<u64> = want
            .iter()
            .filter(|e| e.pin == spec.marker)
            .map(|e| e.cycle)
            .collect();
        assert_eq!(
            got, exp,
            "unit {unit}: the marker moved: the program was disturbed"
        );
        toggles += got.len() as u64;
    }
    assert!(
        toggles > 10 || frames < 1_000,
        "only {toggles} toggles of the marker"
    );
    format!(
        "{frames} pieces of line noise ({bytes} bytes on RX, the USART off), random levels on {} input pins and voltages on \
         {} ADC channels; {toggles} marker toggles, every one at the cycle of an undisturbed run's",
        spec.inputs.len(),
        spec.adc_channels
    )
}
