//! float-q's learner on the emulated PIC16F877 with float-q's own float helpers and exp: the
//! committed image `float-q-bench` (firmware/float-q/fq_bench.c: fq_learn.c, fq_float.asm, a
//! 20-line loop, no protocol) runs learning steps back to back; after each, at `step_done`, this
//! compares the device's float table with the Rust twin of fq_learn.c's definition (fq_twin) bit
//! for bit, and measures the cycles of one step (update + Boltzmann selection) against Alice's
//! 200 ms learning cycle.

use tether_emulator::image::pic14::parse_hex;
use tether_emulator::pic14::{Pic16f877, RunStop};
use tether_emulator::power_on_ram::PowerOnRam;
use tether_tests::{gplink_symbol as symbol, repo_root};

mod fq_twin;

use fq_twin::{ACTIONS, STATES, Twin};

/// fq_bench.c's parameters: beta 0.2, tau 0.5, every cell 0, seed 0x2777.
const BETA_PCT: u8 = 20;
const TAU_PCT: u8 = 50;
const SEED: u16 = 0x2777;
/// Steps compared (every one of them, cell by cell).
const STEPS: usize = 2_000;
/// Emulated cycles one step may take at most.
const STEP_LIMIT: u64 = 200_000;
/// Alice's learning cycle, 200 ms, in cycles of the 4 MHz PIC (1 us each).
const CYCLE_PERIOD: u64 = 200_000;
/// Bytes of one action's row (15 floats), one array per action on the device.
const ROW_BYTES: u16 = 60;

/// The device's table, `q[state][action]`, from its three row arrays.
fn device_table(board: &Pic16f877, rows: &[u16; ACTIONS]) -> [[u32; ACTIONS]; STATES] {
    std::array::from_fn(|s| {
        std::array::from_fn(|a| {
            let at = rows[a] + 4 * s as u16;
            u32::from_le_bytes(std::array::from_fn(|i| board.register(at + i as u16)))
        })
    })
}

/// Runs `STEPS` steps from power-on RAM `ram`, checking the table after each; returns each
/// step's cycles and the hardware stack peak.
fn run(ram: PowerOnRam) -> (Vec<u64>, u8) {
    let hex = repo_root().join("firmware/images/pic16f877/float-q-bench.hex");
    let bytes = std::fs::read(&hex)
        .unwrap_or_else(|e| panic!("{}: {e} (make -C firmware/float-q bench)", hex.display()));
    let img = parse_hex(&bytes).expect("the image parses");
    let map = std::fs::read_to_string(hex.with_extension("map")).expect("the map");
    let done = symbol(&map, "_step_done", "program");
    let rows = [
        symbol(&map, "_fq_q0", "data"),
        symbol(&map, "_fq_q1", "data"),
        symbol(&map, "_fq_q2", "data"),
    ];
    let mut board = Pic16f877::new();
    board.load_flash(&img.words).expect("the image fits");
    board.set_config(img.config.expect("a configuration word"));
    board.fill_power_on_ram(ram);
    let mut twin = Twin::new(BETA_PCT, TAU_PCT, 0, SEED);
    let (mut x, mut a) = (0, 0);
    let mut at = Vec::with_capacity(STEPS);
    for step in 1..=STEPS {
        if step > 1 {
            board.run_for(1).expect("runs");
        }
        let limit = board.cycles() + STEP_LIMIT;
        assert_eq!(
            board.run_until_pc(done, limit).expect("runs"),
            RunStop::PcReached,
            "step {step}"
        );
        at.push(board.cycles());
        (x, a) = twin.bench_step(x, a);
        let want: [[u32; ACTIONS]; STATES] =
            std::array::from_fn(|s| std::array::from_fn(|b| twin.q[s][b].to_bits()));
        assert_eq!(
            device_table(&board, &rows),
            want,
            "the table after step {step} ({ram} RAM)"
        );
    }
    assert!(
        rows.windows(2)
            .all(|w| w[1] >= w[0] + ROW_BYTES || w[1] + ROW_BYTES <= w[0])
    );
    let cycles = at.windows(2).map(|w| w[1] - w[0]).collect();
    (cycles, board.stack_report().peak_depth)
}

#[test]
fn the_learner_on_the_pic_is_its_rust_twin_bit_for_bit() {
    let (mut cycles, peak) = run(PowerOnRam::Zero);
    cycles.sort_unstable();
    let (min, med, max) = (
        cycles[0],
        cycles[cycles.len() / 2],
        cycles[cycles.len() - 1],
    );
    let p99 = cycles[cycles.len() * 99 / 100];
    println!(
        "float-q-bench: {STEPS} steps equal the Rust twin's table bit for bit; one learning step \
         (update + Boltzmann selection) {min} / {med} / {p99} / {max} cycles (min / median / p99 / \
         max), {:.1} % of the 200 ms cycle at most; hardware stack peak {peak} of 8",
        100.0 * max as f64 / CYCLE_PERIOD as f64
    );
    // The float step fits Alice's cycle with room to spare (sdcc's expf alone, three calls, took
    // more than the whole 200 ms).
    assert!(max < CYCLE_PERIOD / 2, "{max} cycles");
    assert!(
        peak <= 7,
        "stack peak {peak}: leave the interrupt its level"
    );
    // The learner learned: forward is the greedy action in the open states.
    let mut twin = Twin::new(BETA_PCT, TAU_PCT, 0, SEED);
    twin.run(STEPS);
    let open_forward = (0..STATES)
        .filter(|s| s & 1 == 0 && *s != 14)
        .filter(|&s| twin.greedy(s) == 0)
        .count();
    assert!(
        open_forward >= 6,
        "{open_forward} open states prefer forward"
    );
}

#[test]
fn the_learner_does_not_depend_on_power_on_ram() {
    // fq_bench.c sets every parameter it uses before the first step: any RAM gives the same.
    for ram in [PowerOnRam::Fill(0xFF), PowerOnRam::Seeded(3)] {
        run(ram);
    }
}

/// Steps gpsim runs for its second opinion (a `run` to the `step_done` breakpoint each).
const GPSIM_STEPS: usize = 300;

/// gpsim 0.31 on the committed image's .cod, `steps` times to `step_done`: (cycles, RAM by address).
fn gpsim_steps(steps: usize) -> (u64, std::collections::HashMap<u16, u8>) {
    let cod = repo_root().join("firmware/images/pic16f877/float-q-bench.cod");
    let script = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("float_q_bench.stc");
    let mut s = format!("load {}\nbreak e _step_done\n", cod.display());
    s.push_str(&"run\n".repeat(steps));
    s.push_str("cycles\ndump\nquit\n");
    std::fs::write(&script, s).expect("the gpsim script");
    let out = std::process::Command::new("gpsim")
        .arg("-i")
        .arg("-c")
        .arg(&script)
        .output()
        .expect("gpsim runs (installed?)");
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        text.matches("Hit a Breakpoint").count(),
        steps,
        "gpsim reached step_done {steps} times"
    );
    // "**gpsim> 326477 = 0x0004FB4D" is the cycles command's answer.
    let cycles = text
        .lines()
        .find_map(|l| {
            let rest = l.split("**gpsim> ").nth(1)?;
            let (n, hex) = rest.split_once(" = 0x")?;
            u64::from_str_radix(hex.trim(), 16)
                .ok()
                .filter(|_| n.parse::<u64>().is_ok())
        })
        .expect("gpsim's cycle count");
    // The dump: "0020:  cc cc 4c be ..." 16 registers a line, "--" where none is.
    let mut ram = std::collections::HashMap::new();
    for line in text.lines() {
        let Some((addr, rest)) = line.split_once(":  ") else {
            continue;
        };
        let Ok(base) = u16::from_str_radix(addr.trim(), 16) else {
            continue;
        };
        for (i, b) in rest.split_whitespace().take(16).enumerate() {
            if let Ok(v) = u8::from_str_radix(b, 16) {
                ram.insert(base + i as u16, v);
            }
        }
    }
    (cycles, ram)
}

#[test]
#[ignore = "oracle: gpsim"]
fn gpsim_agrees_on_the_table_and_the_cycles() {
    let hex = repo_root().join("firmware/images/pic16f877/float-q-bench.hex");
    let img = parse_hex(&std::fs::read(&hex).expect("the image")).expect("the image parses");
    let map = std::fs::read_to_string(hex.with_extension("map")).expect("the map");
    let done = symbol(&map, "_step_done", "program");
    let rows = [
        symbol(&map, "_fq_q0", "data"),
        symbol(&map, "_fq_q1", "data"),
        symbol(&map, "_fq_q2", "data"),
    ];
    let mut board = Pic16f877::new();
    board.load_flash(&img.words).expect("the image fits");
    board.set_config(img.config.expect("a configuration word"));
    for step in 1..=GPSIM_STEPS {
        if step > 1 {
            board.run_for(1).expect("runs");
        }
        let limit = board.cycles() + STEP_LIMIT;
        assert_eq!(
            board.run_until_pc(done, limit).expect("runs"),
            RunStop::PcReached
        );
    }
    let (g_cycles, g_ram) = gpsim_steps(GPSIM_STEPS);
    let ours = device_table(&board, &rows);
    let theirs: [[u32; ACTIONS]; STATES] = std::array::from_fn(|s| {
        std::array::from_fn(|a| {
            let at = rows[a] + 4 * s as u16;
            u32::from_le_bytes(std::array::from_fn(|i| g_ram[&(at + i as u16)]))
        })
    });
    println!(
        "after {GPSIM_STEPS} steps: tether {} cycles, gpsim {g_cycles}; tables equal: {}",
        board.cycles(),
        ours == theirs
    );
    assert_eq!(ours, theirs, "the table in tether's emulator and in gpsim");
    assert_eq!(
        board.cycles(),
        g_cycles,
        "cycles to the {GPSIM_STEPS}th step_done"
    );
}
