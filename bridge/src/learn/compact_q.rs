//! Compact Q-Learning (Asadpour and Siegwart, seed paper 000_2777f31e0e014d2d, section 3.3), the host
//! twin of the `compact-q` firmware (firmware/compact-q): unsigned one-byte cells, roulette selection,
//! `Q(x, a) += r + f(x, a, y)` with the step discount function, and the firmware's own PRNG, so that for
//! the same seed and the same states the host's table equals the device's bit for bit (the test
//! `tests/tests/compact_q_twin.rs` runs the firmware in the emulator and compares).
//!
//! # The algorithm, exactly as the firmware computes it (cq_learn.c)
//!
//! * Cells `Q(x, a)` are bytes in `0..=q_max` (240 in the paper), initialised to `q_init`.
//! * Selection (learning): `T = actions + sum_a Q(x, a)`; draw `r` uniformly in `0..T` by masking a
//!   PRNG output with the smallest `2^k - 1 >= T - 1` and drawing again while `r >= T` (no division on
//!   the PIC); take the first action whose partial sum `sum_{k <= a} (Q(x, k) + 1)` is above `r`. So
//!   `P(a | x) = (Q(x, a) + 1) / T`, the paper's equation (7).
//! * Greedy (exploiting): the first action with the largest cell. No PRNG draw.
//! * Update after reward `r` in `{-1, 0, +1}` and next state `y`: `v = max_b Q(y, b)`;
//!   `f = gamma_high` if `v >= v_high`, else `gamma_low` if `v >= v_low`, else 0, and `f = 0` when
//!   `Q(x, a) >= theta_q`; `Q(x, a) = clamp(Q(x, a) + f + r, 0, q_max)` (paper's 2 / 64, 1 / 32, 100).
//! * PRNG: xorshift16 with shifts (7, 9, 8): `x ^= x << 7; x ^= x >> 9; x ^= x << 8` in 16 bits (period
//!   65,535). A 32-bit seed `s` gives `x = (s ^ (s >> 16)) & 0xFFFF`, or 0xACE1 if that is 0.

use crate::learn::saved;
use super::{LearnError, Learner, QTable, Transition, check_bounds};
use serde::{Deserialize, Serialize};
use tether_protocol::LearnParams;

/// The PRNG state a seed that folds to 0 gives (0 is xorshift's fixed point).
pub const ZERO_SEED_STATE: u16 = 0xACE1;

/// The firmware's PRNG: xorshift16 (7, 9, 8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Xorshift16(u16);

impl Xorshift16 {
    /// The state a 32-bit seed gives: `(seed ^ (seed >> 16)) & 0xFFFF`, or [`ZERO_SEED_STATE`].
    pub fn from_seed(seed: u32) -> Self {
        let folded = (seed ^ (seed >> 16)) as u16;
        Self::from_state(folded)
    }

    /// A generator in `state` (0 becomes [`ZERO_SEED_STATE`], as the firmware's PolicyLoad does).
    pub fn from_state(state: u16) -> Self {
        Self(if state == 0 { ZERO_SEED_STATE } else { state })
    }

    /// The current state (what the firmware's PolicySave writes to EEPROM).
    pub fn state(&self) -> u16 {
        self.0
    }

    /// One step; returns the new state.
    pub fn next_u16(&mut self) -> u16 {
        let mut x = self.0;
        x ^= x << 7;
        x ^= x >> 9;
        x ^= x << 8;
        self.0 = x;
        x
    }
}

/// Parameters, as `LearnParams` carries them to the device and as in the experiment file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CompactQConfig {
    /// Initial value of every cell.
    pub q_init: u8,
    /// Ceiling of a cell (240 in the paper).
    pub q_max: u8,
    /// A cell at or above this gets no discounted future term (100 in the paper).
    pub theta_q: u8,
    /// `v(y)` at or above this gives `gamma_high` (64).
    pub v_high: u8,
    /// Future term when `v(y) >= v_high` (2).
    pub gamma_high: u8,
    /// `v(y)` at or above this, below `v_high`, gives `gamma_low` (32).
    pub v_low: u8,
    /// Future term when `v_low <= v(y) < v_high` (1).
    pub gamma_low: u8,
}

impl Default for CompactQConfig {
    /// The paper's section 5.
    fn default() -> Self {
        Self {
            q_init: 0,
            q_max: 240,
            theta_q: 100,
            v_high: 64,
            gamma_high: 2,
            v_low: 32,
            gamma_low: 1,
        }
    }
}

impl CompactQConfig {
    /// The parameters of a device's `LearnStart` (its shape, period and seed are the caller's).
    pub fn from_learn_params(p: &LearnParams) -> Self {
        Self {
            q_init: p.q_init,
            q_max: p.q_max,
            theta_q: p.theta_q,
            v_high: p.v_high,
            gamma_high: p.gamma_high,
            v_low: p.v_low,
            gamma_low: p.gamma_low,
        }
    }

    /// The `LearnStart` parameters that make the `compact-q` firmware learn as this config does:
    /// `states` x `actions` (15 x 3 on Alice), one cycle every `period_ms`, PRNG seeded from `seed`.
    pub fn learn_params(&self, states: u8, actions: u8, period_ms: u16, seed: u32) -> LearnParams {
        LearnParams {
            states,
            actions,
            q_init: self.q_init,
            q_max: self.q_max,
            theta_q: self.theta_q,
            v_high: self.v_high,
            gamma_high: self.gamma_high,
            v_low: self.v_low,
            gamma_low: self.gamma_low,
            period_ms,
            seed,
        }
    }
}

/// Compact integer Q-learning, bit-identical to the `compact-q` firmware.
#[derive(Debug, Clone)]
pub struct CompactQ {
    config: CompactQConfig,
    states: usize,
    actions: usize,
    cells: Vec<u8>,
    rng: Xorshift16,
}

#[derive(Serialize, Deserialize)]
struct Saved {
    learner: String,
    config: CompactQConfig,
    states: usize,
    actions: usize,
    cells: Vec<u8>,
    rng: u16,
}

const NAME: &str = "compact-q";
/// The largest action count: `actions + actions * 255` must fit the firmware's 16-bit roulette total.
const MAX_ACTIONS: usize = 255;

impl CompactQ {
    /// A learner for `states` x `actions` with `config`, its PRNG seeded from `seed` as the firmware's
    /// LearnStart does.
    pub fn new(
        states: usize,
        actions: usize,
        config: CompactQConfig,
        seed: u32,
    ) -> Result<Self, LearnError> {
        if states == 0 {
            return Err(LearnError::BadParameter {
                name: "states",
                value: 0.0,
                why: "at least one state",
            });
        }
        if actions == 0 || actions > MAX_ACTIONS {
            return Err(LearnError::BadParameter {
                name: "actions",
                value: actions as f64,
                why: "1..=255 actions (the roulette total is 16 bits)",
            });
        }
        if config.q_init > config.q_max {
            return Err(LearnError::BadParameter {
                name: "q_init",
                value: f64::from(config.q_init),
                why: "q_init must not exceed q_max",
            });
        }
        Ok(Self {
            config,
            states,
            actions,
            cells: vec![config.q_init; states * actions],
            rng: Xorshift16::from_seed(seed),
        })
    }

    /// The paper's learner: 15 states, 3 actions, its parameters.
    pub fn paper(seed: u32) -> Self {
        Self {
            config: CompactQConfig::default(),
            states: 15,
            actions: 3,
            cells: vec![0; 45],
            rng: Xorshift16::from_seed(seed),
        }
    }

    /// The cells, row-major (`state * actions + action`), as QTableRead returns them.
    pub fn cells(&self) -> &[u8] {
        &self.cells
    }

    /// The parameters.
    pub fn config(&self) -> &CompactQConfig {
        &self.config
    }

    /// The PRNG.
    pub fn rng(&self) -> Xorshift16 {
        self.rng
    }

    /// Continue from a device's saved policy: its cells and PRNG state (the EEPROM's layout,
    /// firmware/compact-q/README.md).
    pub fn restore(&mut self, cells: &[u8], rng_state: u16) -> Result<(), LearnError> {
        if cells.len() != self.cells.len() {
            return Err(LearnError::BadSave {
                learner: NAME,
                reason: format!(
                    "{} cells given, the table has {}",
                    cells.len(),
                    self.cells.len()
                ),
            });
        }
        self.cells.copy_from_slice(cells);
        self.rng = Xorshift16::from_state(rng_state);
        Ok(())
    }

    fn row(&self, state: usize) -> &[u8] {
        &self.cells[state * self.actions..(state + 1) * self.actions]
    }

    /// Roulette selection (callers check the bounds).
    fn roulette(&mut self, state: usize) -> usize {
        let row_sum: u32 = self.row(state).iter().map(|&q| u32::from(q)).sum();
        let total = self.actions as u32 + row_sum;
        let mut mask: u32 = 1;
        while mask < total - 1 {
            mask = (mask << 1) | 1;
        }
        let r = loop {
            let r = u32::from(self.rng.next_u16()) & mask;
            if r < total {
                break r;
            }
        };
        let mut acc = 0u32;
        let last = self.actions - 1;
        for (a, &q) in self.row(state)[..last].iter().enumerate() {
            acc += u32::from(q) + 1;
            if r < acc {
                return a;
            }
        }
        last
    }

    /// The first action with the largest cell.
    fn first_max(&self, state: usize) -> usize {
        let row = self.row(state);
        let mut best = 0;
        for (a, &q) in row.iter().enumerate() {
            if q > row[best] {
                best = a;
            }
        }
        best
    }

    /// The update of `Q(x, a)` after reward `r` (-1, 0 or +1) and next state `y` (`None`: terminal, no
    /// future term; the firmware has no terminal states). Callers check the bounds.
    fn update(&mut self, x: usize, a: usize, r: i8, y: Option<usize>) {
        let c = &self.config;
        let q = self.cells[x * self.actions + a];
        let mut t = i32::from(q);
        if let Some(y) = y
            && q < c.theta_q
        {
            let v = self.row(y).iter().copied().max().unwrap_or(0);
            if v >= c.v_high {
                t += i32::from(c.gamma_high);
            } else if v >= c.v_low {
                t += i32::from(c.gamma_low);
            }
        }
        t = (t + i32::from(r)).clamp(0, i32::from(c.q_max));
        self.cells[x * self.actions + a] = t as u8;
    }
}

/// The reward as the algorithm takes it: -1, 0 or +1 exactly.
fn integer_reward(reward: f64) -> Result<i8, LearnError> {
    if reward == 1.0 {
        Ok(1)
    } else if reward == 0.0 {
        Ok(0)
    } else if reward == -1.0 {
        Ok(-1)
    } else {
        Err(LearnError::BadParameter {
            name: "reward",
            value: reward,
            why: "compact Q-learning takes -1, 0 or +1",
        })
    }
}

impl Learner for CompactQ {
    fn name(&self) -> &'static str {
        NAME
    }
    fn shape(&self) -> (usize, usize) {
        (self.states, self.actions)
    }
    fn select(&mut self, state: usize) -> Result<usize, LearnError> {
        check_bounds(self.shape(), state, None)?;
        Ok(self.roulette(state))
    }
    fn greedy(&self, state: usize) -> Result<usize, LearnError> {
        check_bounds(self.shape(), state, None)?;
        Ok(self.first_max(state))
    }
    fn exploit(&mut self, state: usize) -> Result<usize, LearnError> {
        check_bounds(self.shape(), state, None)?;
        // As the firmware's cq_greedy: the largest cell when one is largest, else roulette (a state the
        // table knows nothing of is not pushed one way for ever).
        let row = self.row(state);
        let top = row.iter().copied().max().unwrap_or(0);
        if row.iter().filter(|&&q| q == top).count() > 1 {
            return Ok(self.roulette(state));
        }
        Ok(self.first_max(state))
    }
    fn learn(&mut self, t: &Transition) -> Result<(), LearnError> {
        check_bounds(self.shape(), t.state, Some(t.action))?;
        check_bounds(self.shape(), t.next_state, None)?;
        let r = integer_reward(t.reward)?;
        self.update(t.state, t.action, r, (!t.terminal).then_some(t.next_state));
        Ok(())
    }
    fn save(&self) -> Result<serde_json::Value, LearnError> {
        let saved = Saved {
            learner: NAME.into(),
            config: self.config,
            states: self.states,
            actions: self.actions,
            cells: self.cells.clone(),
            rng: self.rng.state(),
        };
        saved::encode(NAME, &saved)
    }
    fn load(&mut self, saved: &serde_json::Value) -> Result<(), LearnError> {
        let bad = saved::bad_save(NAME);
        let s: Saved = saved::decode(NAME, saved)?;
        if (s.states, s.actions) != self.shape() || s.cells.len() != s.states * s.actions {
            return Err(bad(format!(
                "its table is {} x {} ({} cells), this learner's is {} x {}",
                s.states,
                s.actions,
                s.cells.len(),
                self.states,
                self.actions
            )));
        }
        if s.config.q_init > s.config.q_max || s.cells.iter().any(|&q| q > s.config.q_max) {
            return Err(bad("a cell or q_init is above q_max".into()));
        }
        self.config = s.config;
        self.cells = s.cells;
        self.rng = Xorshift16::from_state(s.rng);
        Ok(())
    }
    fn table(&self) -> Option<QTable> {
        Some(QTable {
            states: self.states,
            actions: self.actions,
            values: self.cells.iter().map(|&q| f64::from(q)).collect(),
        })
    }
}

/// Alice's state and reward as the firmware forms them (firmware/compact-q/README.md), for hosts
/// that replay or simulate the device.
pub mod alice {
    /// A sensor reading (top 8 ADC bits) at or above this sees an obstacle.
    pub const OBSTACLE_THRESHOLD: u8 = 77;
    /// A front sensor at or above this is too close to a wall (reward -1).
    pub const HIT_THRESHOLD: u8 = 154;
    /// The straight move, the one action that earns +1.
    pub const FORWARD: usize = 0;

    /// The state of readings `[front, front-left, front-right, rear]`: bit i set when sensor i sees an
    /// obstacle; 15 (all four) folds into 7 (the three front ones), leaving 15 states.
    pub fn state(levels: [u8; 4]) -> usize {
        let bits = levels
            .iter()
            .enumerate()
            .filter(|(_, l)| **l >= OBSTACLE_THRESHOLD)
            .fold(0usize, |s, (i, _)| s | (1 << i));
        if bits == 15 { 7 } else { bits }
    }

    /// The reward of `action` that led to `levels`: -1 when a front sensor is at or above
    /// [`HIT_THRESHOLD`], else +1 for [`FORWARD`], else 0.
    pub fn reward(action: usize, levels: [u8; 4]) -> i8 {
        if levels[..3].iter().any(|&l| l >= HIT_THRESHOLD) {
            -1
        } else if action == FORWARD {
            1
        } else {
            0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xorshift16_has_the_full_period_and_the_documented_seed_fold() {
        let mut g = Xorshift16::from_seed(1);
        let start = g.state();
        let mut n = 0u32;
        loop {
            g.next_u16();
            n += 1;
            if g.state() == start {
                break;
            }
            assert_ne!(g.state(), 0);
        }
        assert_eq!(n, 65_535);
        assert_eq!(Xorshift16::from_seed(0x0001_0001).state(), ZERO_SEED_STATE);
        assert_eq!(Xorshift16::from_seed(0x1234_5678).state(), 0x1234 ^ 0x5678);
        // First outputs from 1, worked by hand: x = 1 -> 0x81 -> ^ (0x81 >> 9 = 0) -> ^ 0x8100 = 0x8181.
        assert_eq!(Xorshift16::from_state(1).next_u16(), 0x8181);
    }

    #[test]
    fn roulette_follows_q_plus_one_over_the_total() {
        let mut l = CompactQ::paper(7);
        l.cells[0..3].copy_from_slice(&[0, 9, 20]);
        let mut counts = [0u32; 3];
        for _ in 0..33_000 {
            counts[l.select(0).unwrap()] += 1;
        }
        // Expected 1/33, 10/33, 22/33 of 33,000: 1,000, 10,000, 22,000.
        for (got, want) in counts.iter().zip([1_000.0, 10_000.0, 22_000.0]) {
            assert!(
                (f64::from(*got) - want).abs() < want * 0.1 + 100.0,
                "{counts:?}"
            );
        }
    }

    #[test]
    fn update_is_the_papers_rule() {
        let mut l = CompactQ::paper(1);
        let t = |state, action, reward, next_state| Transition {
            state,
            action,
            reward,
            next_state,
            terminal: false,
        };
        // v(y) = 0: only the reward counts; a punishment at 0 stays 0.
        l.learn(&t(0, 0, 1.0, 1)).unwrap();
        assert_eq!(l.cells[0], 1);
        l.learn(&t(0, 1, -1.0, 1)).unwrap();
        assert_eq!(l.cells[1], 0);
        // v(y) = 40 (32..64): +1; v(y) = 64: +2; with Q(x, a) >= 100 no future term.
        l.cells[3] = 40;
        l.learn(&t(0, 2, 0.0, 1)).unwrap();
        assert_eq!(l.cells[2], 1);
        l.cells[3] = 64;
        l.learn(&t(0, 2, 1.0, 1)).unwrap();
        assert_eq!(l.cells[2], 4);
        l.cells[2] = 100;
        l.learn(&t(0, 2, 1.0, 1)).unwrap();
        assert_eq!(l.cells[2], 101);
        // The ceiling.
        l.cells[2] = 240;
        l.learn(&t(0, 2, 1.0, 1)).unwrap();
        assert_eq!(l.cells[2], 240);
        assert!(l.learn(&t(0, 2, 0.5, 1)).is_err());
        assert!(l.learn(&t(15, 0, 1.0, 1)).is_err());
    }

    #[test]
    fn greedy_takes_the_first_largest_and_save_load_round_trips() {
        let mut l = CompactQ::paper(3);
        l.cells[3..6].copy_from_slice(&[5, 9, 9]);
        assert_eq!(l.greedy(1).unwrap(), 1);
        l.select(1).unwrap();
        let saved = l.save().unwrap();
        let mut m = CompactQ::paper(99);
        m.load(&saved).unwrap();
        assert_eq!(m.cells(), l.cells());
        assert_eq!(m.rng(), l.rng());
        assert_eq!(m.select(4).unwrap(), l.select(4).unwrap());
    }

    #[test]
    fn exploit_is_greedy_unless_the_best_is_shared_then_roulette_as_the_firmware() {
        let mut l = CompactQ::paper(5);
        l.cells[3..6].copy_from_slice(&[5, 9, 7]);
        let before = l.rng();
        assert_eq!(l.exploit(1).unwrap(), 1);
        assert_eq!(l.rng(), before, "a single best action draws nothing");
        // A row the table knows nothing of: the same draw and choice as roulette selection.
        let mut twin = l.clone();
        let chosen: Vec<usize> = (0..20).map(|_| l.exploit(0).unwrap()).collect();
        let rolled: Vec<usize> = (0..20).map(|_| twin.select(0).unwrap()).collect();
        assert_eq!(chosen, rolled);
        assert!(chosen.iter().any(|&a| a != 0), "ties are not all broken towards forward: {chosen:?}");
    }

    #[test]
    fn alice_states_and_rewards() {
        assert_eq!(alice::state([0, 0, 0, 0]), 0);
        assert_eq!(alice::state([80, 0, 0, 200]), 9);
        assert_eq!(alice::state([80, 80, 80, 80]), 7);
        assert_eq!(alice::reward(0, [0, 0, 0, 255]), 1);
        assert_eq!(alice::reward(0, [0, 154, 0, 0]), -1);
        assert_eq!(alice::reward(1, [0, 0, 0, 0]), 0);
    }
}
