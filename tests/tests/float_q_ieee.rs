//! float-q's own IEEE-754 binary32 helpers (firmware/float-q/fq_float.asm) and its exp
//! (fq_exp.c) on the emulated PIC16F877, against Rust's f32 bit for bit: the committed image
//! `float-q-ieee` (fq_check.c) reads two operands over the UART, computes every operation float-q
//! uses and stops at `done`, where this reads the results from RAM. The operands are seeded random
//! pairs shaped to reach every path (equal exponents, cancellation, far-apart exponents, overflow,
//! underflow, ties), then exp against a Rust twin of its definition (the same f32 operations) and
//! that twin against f64's exp.

use tether_emulator::image::pic14::parse_hex;
use tether_emulator::pic14::{Pic16f877, Port, RunStop};
use tether_emulator::rng::Rng;
use tether_tests::{gplink_symbol as symbol, repo_root};

mod fq_twin;

use fq_twin::fq_exp;

/// RB4: the image toggles it before the first operation and after each.
const MARKER_BIT: u8 = 4;
/// The operations between toggles, in the image's order (fq_check.c).
const OPS: [&str; 15] = [
    "a + b (___fsadd)",
    "a - b (___fssub)",
    "a * b (___fsmul)",
    "a / b (___fsdiv)",
    "a < b (___fslt)",
    "b < a (___fslt)",
    "(float) u8 (___uchar2fs)",
    "(float) i8 (___schar2fs)",
    "(float) u16 (___uint2fs)",
    "(float) i16 (___sint2fs)",
    "(u8) a (___fs2uchar)",
    "(i8) a (___fs2schar)",
    "(u16) a (___fs2uint)",
    "(i16) a (___fs2sint)",
    "fq_exp(a)",
];
/// Toggles a pass makes: the empty pair, then one after each operation.
const MARKS_PER_PASS: usize = OPS.len() + 2;
/// Emulated cycles one pass may take at most (8 UART bytes at 19200 baud, about 4,200 cycles, and
/// the operations).
const PASS_CYCLES: u64 = 200_000;
/// Random operand pairs checked.
const PAIRS: usize = 3_000;
/// The seed of the operand stream.
const SEED: u64 = 0xF10A_7E57;
/// Hardware stack levels of the PIC16F877.
const HW_STACK_LEVELS: u8 = 8;
/// exp's largest error against f64, in units in the last place of f32 (measured: see the test).
const EXP_MAX_ULP: f64 = 2.0;

/// The device's results of one pass.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Results {
    add: u32,
    sub: u32,
    mul: u32,
    div: u32,
    u8f: u32,
    i8f: u32,
    u16f: u32,
    i16f: u32,
    exp: u32,
    lt_ab: u8,
    lt_ba: u8,
    fu8: u8,
    fi8: u8,
    fu16: u16,
    fi16: u16,
}

/// The emulated chip running `float-q-ieee`.
struct Device {
    board: Pic16f877,
    done: u16,
    fr: u16,
    ir: u16,
    ir16: u16,
}

impl Device {
    fn new() -> Self {
        let hex = repo_root().join("firmware/images/pic16f877/float-q-ieee.hex");
        let bytes = std::fs::read(&hex)
            .unwrap_or_else(|e| panic!("{}: {e} (make -C firmware/float-q ieee)", hex.display()));
        let img = parse_hex(&bytes).expect("the image parses");
        let mut board = Pic16f877::new();
        board.load_flash(&img.words).expect("the image fits");
        board.set_config(img.config.expect("a configuration word"));
        let map = std::fs::read_to_string(hex.with_extension("map")).expect("the map");
        Device {
            board,
            done: symbol(&map, "_done", "program"),
            fr: symbol(&map, "_fr", "data"),
            ir: symbol(&map, "_ir", "data"),
            ir16: symbol(&map, "_ir16", "data"),
        }
    }

    fn u32_at(&self, at: u16) -> u32 {
        u32::from_le_bytes(std::array::from_fn(|i| self.board.register(at + i as u16)))
    }

    /// One pass: a and b in, the results and the toggles' cycles out.
    fn pass(&mut self, a: f32, b: f32) -> (Results, Vec<u64>) {
        // Leave `done` (where the last pass stopped) before sending: the image reads on from there.
        if self.board.cycles() > 0 {
            self.board.run_for(1).expect("runs");
        }
        let mut bytes = a.to_le_bytes().to_vec();
        bytes.extend_from_slice(&b.to_le_bytes());
        self.board.push_uart_input(&bytes);
        let limit = self.board.cycles() + PASS_CYCLES;
        let stop = self.board.run_until_pc(self.done, limit).expect("runs");
        assert_eq!(
            stop,
            RunStop::PcReached,
            "no pass done for a = {a:e}, b = {b:e}"
        );
        let marks: Vec<u64> = self
            .board
            .pin_changes()
            .filter(|c| c.port == Port::B && c.bit == MARKER_BIT)
            .map(|c| c.cycle)
            .collect();
        let f = |i: u16| self.u32_at(self.fr + 4 * i);
        let ir = |i: u16| self.board.register(self.ir + i);
        let ir16 = |i: u16| {
            u16::from_le_bytes([
                self.board.register(self.ir16 + 2 * i),
                self.board.register(self.ir16 + 2 * i + 1),
            ])
        };
        let r = Results {
            add: f(0),
            sub: f(1),
            mul: f(2),
            div: f(3),
            u8f: f(4),
            i8f: f(5),
            u16f: f(6),
            i16f: f(7),
            exp: f(8),
            lt_ab: ir(0),
            lt_ba: ir(1),
            fu8: ir(2),
            fi8: ir(3),
            fu16: ir16(0),
            fi16: ir16(1),
        };
        (r, marks)
    }
}

/// The device flushes subnormal results to zero: where f32 gives one (or the smallest normal,
/// which rounding at the subnormal's coarser step can reach from below), the device's ±0 or
/// ±smallest normal is right; elsewhere the bits must be equal.
fn agrees(device: u32, host: f32) -> bool {
    if host.abs() <= f32::MIN_POSITIVE && host != 0.0 {
        let d = f32::from_bits(device);
        return (d == 0.0 || d.abs() == f32::MIN_POSITIVE)
            && d.is_sign_negative() == host.is_sign_negative();
    }
    device == host.to_bits()
}

/// A random normal float of sign, exponent in `exp` (biased) and random mantissa.
fn float_in(rng: &mut Rng, exp: std::ops::RangeInclusive<u32>) -> f32 {
    let span = u64::from(exp.end() - exp.start() + 1);
    let e = exp.start() + rng.below(span) as u32;
    let m = rng.next_u64() as u32 & 0x007F_FFFF;
    let s = (rng.next_u64() as u32 & 1) << 31;
    f32::from_bits(s | (e << 23) | m)
}

/// Operand pairs shaped to reach each path of the helpers.
fn pair(rng: &mut Rng) -> (f32, f32) {
    match rng.below(10) {
        // anywhere in the normal range: overflow and underflow of * and /
        0 => (float_in(rng, 1..=254), float_in(rng, 1..=254)),
        // equal exponents, and b's next to a's: cancellation in + and -
        1 => {
            let a = float_in(rng, 100..=154);
            let bits = a.to_bits() ^ (rng.next_u64() as u32 & 0x8000_00FF);
            (a, f32::from_bits(bits))
        }
        // b = a or -a, or 0
        2 => {
            let a = float_in(rng, 60..=190);
            match rng.below(3) {
                0 => (a, a),
                1 => (a, -a),
                _ => (a, 0.0),
            }
        }
        // exponents up to 30 apart: alignment with sticky bits, ties of rounding
        3 => {
            let a = float_in(rng, 110..=140);
            let d = rng.below(31) as u32;
            let b = float_in(rng, 1..=1).to_bits() & 0x807F_FFFF;
            let eb = ((a.to_bits() >> 23) & 0xFF) - d;
            (a, f32::from_bits(b | (eb << 23)))
        }
        // short mantissas: exact results and ties (few bits set)
        4 => {
            let mask = 0xFF80_0000 | (0x7F_FFFF << (23 - rng.below(8) as u32)) & 0x7F_FFFF;
            let a = f32::from_bits(float_in(rng, 120..=134).to_bits() & mask);
            let b = f32::from_bits(float_in(rng, 120..=134).to_bits() & mask);
            (a, b)
        }
        // exp's range, and integers for the conversions
        5 | 6 => {
            let a = (rng.unit() * 100.0 - 92.0) as f32;
            (a, float_in(rng, 100..=160))
        }
        7 => {
            let a = (rng.unit() * 140_000.0 - 70_000.0) as f32;
            (a, float_in(rng, 100..=160))
        }
        _ => (float_in(rng, 100..=154), float_in(rng, 100..=154)),
    }
}

/// Bits of what Rust gives for the pass's operations, as the device stores them.
fn expected(a: f32, b: f32) -> Results {
    let bits = b.to_bits();
    let lo8 = bits as u8;
    let lo16 = bits as u16;
    Results {
        add: (a + b).to_bits(),
        sub: (a - b).to_bits(),
        mul: (a * b).to_bits(),
        div: (a / b).to_bits(),
        u8f: f32::from(lo8).to_bits(),
        i8f: f32::from(lo8 as i8).to_bits(),
        u16f: f32::from(lo16).to_bits(),
        i16f: f32::from(lo16 as i16).to_bits(),
        exp: fq_exp(a).to_bits(),
        lt_ab: u8::from(a < b),
        lt_ba: u8::from(b < a),
        fu8: a as u8,
        fi8: a as i8 as u8,
        fu16: a as u16,
        fi16: a as i16 as u16,
    }
}

/// Compares one pass; returns how many results were subnormal in f32 (the device's zero
/// accepted), and panics on any other difference.
fn check(a: f32, b: f32, got: &Results) -> usize {
    let want = expected(a, b);
    let mut flushed = 0;
    for (name, g, w) in [
        ("+", got.add, a + b),
        ("-", got.sub, a - b),
        ("*", got.mul, a * b),
        ("/", got.div, a / b),
    ] {
        assert!(
            agrees(g, w),
            "a = {a:e} ({:#010x}), b = {b:e} ({:#010x}): a {name} b device {:e} ({g:#010x}), f32 {w:e} ({:#010x})",
            a.to_bits(),
            b.to_bits(),
            f32::from_bits(g),
            w.to_bits()
        );
        if w.is_subnormal() {
            flushed += 1;
        }
    }
    let exact = Results {
        add: got.add,
        sub: got.sub,
        mul: got.mul,
        div: got.div,
        ..want
    };
    assert_eq!(
        *got,
        exact,
        "a = {a:e} ({:#010x}), b = {b:e} ({:#010x})",
        a.to_bits(),
        b.to_bits()
    );
    flushed
}

#[test]
fn float_helpers_match_rust_f32_bit_for_bit() {
    let mut dev = Device::new();
    // The operands sdcc's helpers were timed on (float-q-ops: 0.9 and 1.7, expf of -0.35, -3, -20):
    // the cycles beside sdcc's, in docs/REPRODUCTION.md's Table 1.
    let fixed = [
        (0.9f32, 1.7f32),
        (-0.35, 20.0),
        (-3.0, -1.0),
        (-20.0, 300.0),
    ];
    let mut cycles: Vec<Vec<u64>> = vec![Vec::new(); OPS.len()];
    let mut printed = Vec::new();
    let mut rng = Rng::new(SEED);
    let mut flushed = 0;
    for i in 0..fixed.len() + PAIRS {
        let (a, b) = fixed.get(i).copied().unwrap_or_else(|| pair(&mut rng));
        let (r, marks) = dev.pass(a, b);
        flushed += check(a, b, &r);
        // (the board's log of pin changes is drained each pass)
        let pass = &marks[..];
        assert_eq!(pass.len(), MARKS_PER_PASS, "toggles of one pass");
        let base = pass[1] - pass[0];
        let cost: Vec<u64> = pass
            .windows(2)
            .skip(1)
            .map(|w| w[1] - w[0] - base)
            .collect();
        if i < fixed.len() {
            printed.push((a, b, cost.clone()));
        }
        for (c, v) in cycles.iter_mut().zip(cost) {
            c.push(v);
        }
    }
    let report = dev.board.stack_report();
    assert_eq!(report.overflows, 0, "hardware stack overflowed");
    println!(
        "{PAIRS} random pairs and {} fixed ones: every result equals Rust's f32 bits \
         ({flushed} subnormal f32 results, flushed to zero on the device)",
        fixed.len()
    );
    println!("cycles (1 us each at 4 MHz), toggle overhead subtracted:");
    let (a, b, c) = &printed[0];
    println!("  on a = {a}, b = {b} (float-q-ops' operands):");
    for (name, v) in OPS.iter().zip(c) {
        println!("    {name:28} {v:>6}");
    }
    for (a, _, c) in &printed[1..] {
        println!("  fq_exp({a}) {:>6}", c[OPS.len() - 1]);
    }
    println!("  over all pairs: min / median / max");
    for (name, v) in OPS.iter().zip(&mut cycles) {
        v.sort_unstable();
        println!(
            "    {name:28} {:>6} {:>6} {:>6}",
            v[0],
            v[v.len() / 2],
            v[v.len() - 1]
        );
    }
    println!(
        "  hardware stack peak {} of {HW_STACK_LEVELS}",
        report.peak_depth
    );
    assert!(
        report.peak_depth <= 3,
        "helpers are leaves: main, fq_exp, helper"
    );
}

#[test]
fn exp_twin_against_f64() {
    // Every f32 in [-87, 10] at a fixed step, and seeded random ones: the twin's error in ulps.
    let mut rng = Rng::new(SEED ^ 1);
    let mut worst = (0.0f64, 0.0f32);
    let xs = (0..=97_000)
        .map(|i| -87.0 + i as f32 * 0.001)
        .chain((0..100_000).map(|_| (rng.unit() * 97.0 - 87.0) as f32));
    for x in xs {
        let got = f64::from(fq_exp(x));
        let want = f64::from(x).exp();
        let ulp = f64::from(f32::from_bits((want as f32).to_bits() + 1) - want as f32);
        let err = (got - want).abs() / ulp;
        if err > worst.0 {
            worst = (err, x);
        }
    }
    println!(
        "fq_exp against f64 exp over [-87, 10]: at most {:.3} ulp (at x = {})",
        worst.0, worst.1
    );
    assert!(worst.0 < EXP_MAX_ULP, "{worst:?}");
    assert_eq!(fq_exp(-87.5), 0.0);
    assert_eq!(fq_exp(0.0), 1.0);
}
