//! Rust twins of float-q's definitions (firmware/float-q): its exp (fq_exp.h, fq_float.asm's
//! `_fq_exp`) and its learner (fq_learn.c), in the same f32 operations in the same order, so that
//! the C learner on the host, the PIC images and these agree bit for bit.
#![allow(dead_code)]

/// States and actions of Alice's table.
pub const STATES: usize = 15;
/// Actions.
pub const ACTIONS: usize = 3;
const GAMMA: f32 = 0.9;
const HUNDREDTH: f32 = 0.01;
const DRAW_SCALE: f32 = 1.0 / 65536.0;
const EXP_FLOOR: f32 = -80.0;
const RAND_ZERO_SEED: u16 = 0xACE1;

/// fq_exp.h's definition: Cody-Waite reduction, Cephes' polynomial, 2^n by the exponent field.
pub fn fq_exp(x: f32) -> f32 {
    const MIN: f32 = -87.0;
    const MAX: f32 = 88.0;
    const LOG2E: f32 = std::f32::consts::LOG2_E;
    const LN2_HI: f32 = 0.693_359_4;
    const LN2_LO: f32 = -2.121_944_4e-4;
    const P: [f32; 6] = [
        1.987_569_1e-4,
        1.398_199_9e-3,
        8.333_452e-3,
        4.166_579_6e-2,
        1.666_666_5e-1,
        // Cephes' 5.0000001201e-1, which is 0.5 in binary32.
        0.5,
    ];
    const EXP_SHIFT: u32 = 23;
    const EXP_MASK: u32 = 0xFF;
    if x < MIN {
        return 0.0;
    }
    let x = if x > MAX { MAX } else { x };
    let t = x * LOG2E;
    let t = if t < 0.0 { t - 0.5 } else { t + 0.5 };
    let n = t as i8;
    let t = f32::from(n);
    let r = x - t * LN2_HI;
    let r = r - t * LN2_LO;
    let mut p = P[0] * r + P[1];
    for c in &P[2..] {
        p = p * r + c;
    }
    let y = p * (r * r) + r;
    let y = y + 1.0;
    let bits = y.to_bits();
    let e = ((bits >> EXP_SHIFT) & EXP_MASK) as u8;
    let e = e.wrapping_add(n as u8);
    if e == 0 {
        return 0.0;
    }
    f32::from_bits((bits & !(EXP_MASK << EXP_SHIFT)) | (u32::from(e) << EXP_SHIFT))
}

/// fq_learn.c's definition: compact-q's xorshift16, the float update, Boltzmann selection.
pub struct Twin {
    /// The table, `q[state][action]`.
    pub q: [[f32; ACTIONS]; STATES],
    rand: u16,
    beta_pct: u8,
    tau_pct: u8,
}

impl Twin {
    /// Every cell `q_init`, the PRNG seeded as `cq_seed`.
    pub fn new(beta_pct: u8, tau_pct: u8, q_init: u8, seed: u16) -> Self {
        Self {
            q: [[f32::from(q_init); ACTIONS]; STATES],
            rand: if seed == 0 { RAND_ZERO_SEED } else { seed },
            beta_pct,
            tau_pct,
        }
    }

    /// `cq_rand`.
    pub fn next(&mut self) -> u16 {
        let mut x = self.rand;
        x ^= x << 7;
        x ^= x >> 9;
        x ^= x << 8;
        self.rand = x;
        x
    }

    fn max(row: &[f32; ACTIONS]) -> f32 {
        let mut m = row[0];
        for &v in &row[1..] {
            if v > m {
                m = v;
            }
        }
        m
    }

    /// `cq_greedy`.
    pub fn greedy(&self, s: usize) -> usize {
        let row = &self.q[s];
        let mut best = 0;
        let mut v = row[0];
        for (a, &q) in row.iter().enumerate().skip(1) {
            if q > v {
                best = a;
                v = q;
            }
        }
        best
    }

    fn weight(d: f32, k: f32) -> f32 {
        let d = d * k;
        if d < EXP_FLOOR { 0.0 } else { fq_exp(d) }
    }

    /// `cq_select`.
    pub fn select(&mut self, s: usize) -> usize {
        if self.tau_pct == 0 {
            return self.greedy(s);
        }
        let row = self.q[s];
        let m = Self::max(&row);
        let k = 100.0 / f32::from(self.tau_pct);
        let w0 = Self::weight(row[0] - m, k);
        let w1 = Self::weight(row[1] - m, k);
        let u = f32::from(self.next()) * DRAW_SCALE * (w0 + w1 + Self::weight(row[2] - m, k));
        if u < w0 {
            0
        } else if u < w0 + w1 {
            1
        } else {
            2
        }
    }

    /// `cq_update`.
    pub fn update(&mut self, x: usize, a: usize, r: i8, y: usize) {
        let v = Self::max(&self.q[y]);
        let q = self.q[x][a];
        let step = f32::from(self.beta_pct) * HUNDREDTH * (f32::from(r) + GAMMA * v - q);
        self.q[x][a] = q + step;
    }

    /// One step of fq_bench.c's (and host_learn.c's) loop from `(x, a)`: the next `(x, a)`.
    pub fn bench_step(&mut self, x: usize, a: usize) -> (usize, usize) {
        let mut y = usize::from(self.next() & 0x0F);
        if y == 15 {
            y = 7;
        }
        let r: i8 = if y & 1 != 0 {
            -1
        } else if a == 0 {
            1
        } else {
            0
        };
        self.update(x, a, r, y);
        (y, self.select(y))
    }

    /// The table as QTableRead gives it: cells row-major, each f32 little-endian.
    pub fn bytes(&self) -> Vec<u8> {
        self.q
            .iter()
            .flatten()
            .flat_map(|v| v.to_le_bytes())
            .collect()
    }

    /// host_learn.c's loop; returns the table bytes and the selection counts.
    pub fn run(&mut self, steps: usize) -> (Vec<u8>, [u64; ACTIONS]) {
        let (mut x, mut a) = (0usize, 0usize);
        let mut count = [0u64; ACTIONS];
        for _ in 0..steps {
            (x, a) = self.bench_step(x, a);
            count[a] += 1;
        }
        (self.bytes(), count)
    }
}
