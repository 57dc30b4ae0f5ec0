//! float-q (firmware/float-q), the float Q-learning the seed paper 000_2777f31e0e014d2d compares
//! Compact Q-Learning against. With libsdcc's float helpers nothing of it fits the PIC16F877 but
//! those helpers and expf alone, the committed `float-q-ops` image: this times each operation one
//! float-q learning step is made of with them, on the emulated chip, between two toggles of RB4
//! (float_q_ieee.rs times float-q's own helpers), and checks the C learner on the host against
//! its Rust twin.

use tether_emulator::image::pic14::parse_hex;
use tether_emulator::pic14::{Pic16f877, Port, RunStop};
use tether_emulator::power_on_ram::PowerOnRam;
use tether_tests::repo_root;

mod fq_twin;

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

/// The image's results, written every pass (fq_ops.c): the last `fr` and `lt`.
const RESULTS: [(&str, u16); 2] = [("_fr", 4), ("_lt", 1)];

/// The image run from power-on RAM `ram`: every marker toggle's cycle, and the result bytes.
fn ops_run(ram: PowerOnRam) -> (Vec<u64>, Vec<u8>) {
    let hex = repo_root().join("firmware/images/pic16f877/float-q-ops.hex");
    let bytes = std::fs::read(&hex).expect("the committed image");
    let img = parse_hex(&bytes).expect("the image parses");
    let mut board = Pic16f877::new();
    board.load_flash(&img.words).expect("the image fits");
    board.set_config(img.config.expect("a configuration word"));
    board.fill_power_on_ram(ram);
    assert_eq!(board.run_until(RUN_CYCLES).expect("runs"), RunStop::CycleLimit);
    let marks = board
        .pin_changes()
        .filter(|c| c.port == Port::B && c.bit == MARKER_BIT)
        .map(|c| c.cycle)
        .collect();
    let map = std::fs::read_to_string(hex.with_extension("map")).expect("the map");
    let results = RESULTS
        .iter()
        .flat_map(|&(name, len)| {
            let at = data_symbol(&map, name);
            (0..len).map(move |i| at + i)
        })
        .map(|addr| board.register(addr))
        .collect();
    (marks, results)
}

#[test]
fn float_operations_do_not_depend_on_power_on_ram() {
    // sdcc's pic14 start-up copies fa, fb and ub and clears nothing: the helpers' temporaries start
    // as whatever the chip holds. Each operation must cost and give the same from any RAM.
    let want = ops_run(PowerOnRam::Zero);
    assert!(want.0.len() > 2 * MARKS_PER_LOOP);
    for ram in [
        PowerOnRam::Fill(0xFF),
        PowerOnRam::Fill(0xA5),
        PowerOnRam::Seeded(1),
        PowerOnRam::Seeded(2),
    ] {
        assert_eq!(ops_run(ram), want, "float-q-ops from {ram} RAM against cleared RAM");
    }
}

/// The learner's C source (firmware/float-q/fq_learn.c, with fq_exp.c, the C form of the PIC's
/// exp) built for the host with the system C compiler, and checked against the twin of its
/// definition (fq_twin); float_q_ieee.rs and float_q_bench.rs check the PIC against the same twin.
mod host_learner {
    use std::path::PathBuf;
    use std::process::Command;

    use tether_tests::repo_root;

    use super::fq_twin::Twin;

    fn build() -> PathBuf {
        let dir = repo_root().join("firmware/float-q");
        let exe = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("float_q_host_learn");
        let out = Command::new("cc")
            .args([
                "-std=c99",
                "-Wall",
                "-Wextra",
                "-Werror",
                "-pedantic",
                "-O1",
                "-o",
            ])
            .arg(&exe)
            .arg(dir.join("test/host_learn.c"))
            .arg(dir.join("fq_learn.c"))
            .arg(dir.join("fq_exp.c"))
            .output()
            .unwrap_or_else(|e| {
                panic!("no C compiler: running `cc` failed ({e}); install gcc and rerun")
            });
        assert!(
            out.status.success(),
            "fq_learn.c does not compile warning-free:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        exe
    }

    fn run_c(
        exe: &PathBuf,
        beta: u8,
        tau: u8,
        q_init: u8,
        seed: u16,
        steps: usize,
    ) -> (Vec<u8>, [u64; 3]) {
        let out = Command::new(exe)
            .args([
                beta.to_string(),
                tau.to_string(),
                q_init.to_string(),
                seed.to_string(),
                steps.to_string(),
            ])
            .output()
            .expect("host_learn runs");
        assert!(out.status.success());
        let text = String::from_utf8(out.stdout).expect("text");
        let mut lines = text.lines();
        let hex = lines.next().expect("the table line");
        let bytes: Vec<u8> = (0..hex.len() / 2)
            .map(|i| u8::from_str_radix(&hex[2 * i..2 * i + 2], 16).expect("hex"))
            .collect();
        let counts: Vec<u64> = lines
            .next()
            .expect("the counts line")
            .split_whitespace()
            .map(|c| c.parse().expect("a count"))
            .collect();
        (bytes, [counts[0], counts[1], counts[2]])
    }

    #[test]
    fn the_c_learner_is_its_definition() {
        let exe = build();
        // (beta %, tau %, q_init, seed): the defaults, a hot and a cold temperature, greedy (tau 0),
        // no learning (beta 0), a seed that folds to 0.
        let cases = [
            (20, 50, 0, 0x2777),
            (20, 255, 0, 7),
            (50, 5, 1, 8),
            (20, 0, 0, 9),
            (0, 50, 3, 0),
        ];
        const STEPS: usize = 3_000;
        for (beta, tau, q_init, seed) in cases {
            let (c_bytes, c_counts) = run_c(&exe, beta, tau, q_init, seed, STEPS);
            let (bytes, counts) = Twin::new(beta, tau, q_init, seed).run(STEPS);
            assert_eq!(c_bytes.len(), 180, "QTableRead's 180 bytes");
            assert_eq!(
                c_bytes, bytes,
                "table, beta {beta} % tau {tau} % seed {seed}"
            );
            assert_eq!(
                c_counts, counts,
                "selections, beta {beta} % tau {tau} % seed {seed}"
            );
            if beta == 0 {
                let init = f32::from(q_init).to_le_bytes();
                assert!(
                    c_bytes.chunks(4).all(|c| c == init),
                    "beta 0 learns nothing"
                );
            }
        }
        // Learning moves the table: the default run's cells are no longer all q_init.
        let (bytes, _) = run_c(&exe, 20, 50, 0, 0x2777, STEPS);
        assert!(bytes.chunks(4).any(|c| c != 0f32.to_le_bytes()));
        // Colder is greedier: at tau 0.05 the greedy action dominates more than at 2.55.
        let spread = |c: [u64; 3]| *c.iter().max().expect("3") as f64 / STEPS as f64;
        let (_, hot) = run_c(&exe, 20, 255, 0, 7, STEPS);
        let (_, cold) = run_c(&exe, 20, 5, 0, 7, STEPS);
        assert!(spread(cold) > spread(hot), "cold {cold:?} hot {hot:?}");
    }
}
