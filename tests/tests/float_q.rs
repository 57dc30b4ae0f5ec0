//! float-q (firmware/float-q), the float Q-learning the seed paper 000_2777f31e0e014d2d compares
//! Compact Q-Learning against, does not fit the PIC16F877 with sdcc 4.2.0 (its Makefile's `check`
//! shows the failed links). What fits is sdcc's float helpers and expf alone, the committed
//! `float-q-ops` image: this times each operation one float-q learning step is made of, on the
//! emulated chip, between two toggles of RB4.

use tether_emulator::image::pic14::parse_hex;
use tether_emulator::pic14::{Pic16f877, Port, RunStop};
use tether_tests::repo_root;

/// RB4: the image toggles it between operations.
const MARKER_BIT: u8 = 4;
/// Toggles in one pass of the image's loop: an empty pair, then one after each of 8 operations.
const MARKS_PER_LOOP: usize = 10;
/// The operations, in the image's order (fq_ops.c), after the empty interval.
const OPS: [&str; 8] = [
    "a + b (___fsadd)",
    "a * b (___fsmul)",
    "a / b (___fsdiv)",
    "a < b (___fslt)",
    "(float) u8 (___uchar2fs)",
    "expf(-0.35)",
    "expf(-3.0)",
    "expf(-20.0)",
];
/// Emulated cycles to run: three passes of the loop take well under this.
const RUN_CYCLES: u64 = 2_000_000;
/// Hardware stack levels of the PIC16F877.
const HW_STACK_LEVELS: u8 = 8;
/// The image's two float operands (fq_ops.c), kept in RAM.
const OPERANDS: [(&str, f32); 2] = [("_fa", 0.9), ("_fb", 1.7)];

/// A data symbol's address in a gplink map (`name 0xADDR data ...`).
fn data_symbol(map: &str, name: &str) -> u16 {
    map.lines()
        .find_map(|line| {
            let mut f = line.split_whitespace();
            match (f.next(), f.next(), f.next()) {
                (Some(n), Some(a), Some("data")) if n == name => a
                    .strip_prefix("0x")
                    .and_then(|h| u16::from_str_radix(h, 16).ok()),
                _ => None,
            }
        })
        .unwrap_or_else(|| panic!("{name} in the map"))
}

/// Cycles of each interval between consecutive toggles.
fn intervals(marks: &[u64]) -> Vec<u64> {
    marks.windows(2).map(|w| w[1] - w[0]).collect()
}

#[test]
fn float_operations_cost_on_the_pic() {
    let hex = repo_root().join("firmware/images/pic16f877/float-q-ops.hex");
    let bytes = std::fs::read(&hex)
        .unwrap_or_else(|e| panic!("{}: {e} (make -C firmware/float-q ops)", hex.display()));
    let img = parse_hex(&bytes).expect("the image parses");
    let mut board = Pic16f877::new();
    board.load_flash(&img.words).expect("the image fits");
    board.set_config(img.config.expect("a configuration word"));
    let stop = board.run_until(RUN_CYCLES).expect("runs");
    assert_eq!(stop, RunStop::CycleLimit);
    let marks: Vec<u64> = board
        .pin_changes()
        .filter(|c| c.port == Port::B && c.bit == MARKER_BIT)
        .map(|c| c.cycle)
        .collect();
    // float-q's QTableRead gives cells as sdcc keeps them in RAM, which is IEEE-754 binary32
    // little-endian: the operands' bytes show it.
    let map = std::fs::read_to_string(hex.with_extension("map")).expect("the map");
    for (name, value) in OPERANDS {
        let at = data_symbol(&map, name);
        let bytes: Vec<u8> = (0..4).map(|i| board.register(at + i)).collect();
        assert_eq!(bytes, value.to_le_bytes(), "{name} in RAM");
    }
    let report = board.stack_report();
    assert_eq!(report.overflows, 0, "hardware stack overflowed");
    assert!(report.peak_depth <= HW_STACK_LEVELS);

    // Two whole passes: the loop's first toggle is marks[0] (RB4 was cleared, then toggled).
    assert!(
        marks.len() > 2 * MARKS_PER_LOOP,
        "{} toggles in {RUN_CYCLES} cycles",
        marks.len()
    );
    let all = intervals(&marks);
    let first = &all[..MARKS_PER_LOOP - 1];
    let second = &all[MARKS_PER_LOOP..2 * MARKS_PER_LOOP - 1];
    assert_eq!(first, second, "the same operands cost the same each pass");
    let base = first[0];
    let cost: Vec<u64> = first[1..].iter().map(|c| c - base).collect();
    println!("float-q's operations on the emulated PIC16F877 (4 MHz, 1 us a cycle), sdcc 4.2.0:");
    println!("  toggle overhead {base} cycles (subtracted)");
    for (name, c) in OPS.iter().zip(&cost) {
        println!("  {name:26} {c:>7} cycles");
    }
    println!(
        "  hardware stack peak {} of {HW_STACK_LEVELS}",
        report.peak_depth
    );
    // Each operation calls a library routine: far more than the toggle's few cycles.
    for (name, c) in OPS.iter().zip(&cost) {
        assert!(*c > base, "{name}: {c} cycles");
    }
    // expf is made of several multiplies, adds and a divide: dearer than any one of them.
    let (fsmul, fsdiv) = (cost[1], cost[2]);
    for c in &cost[5..] {
        assert!(
            *c > fsmul && *c > fsdiv,
            "expf {c} vs fsmul {fsmul}, fsdiv {fsdiv}"
        );
    }
}
