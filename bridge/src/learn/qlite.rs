//! Q-lite, the single-parameter Q-learning variant of paper 002 (section 3, "Explicit Methods",
//! equations 3.1 to 3.5), as the paper gives it. Its one parameter is the learning rate alpha; there
//! is no discount and no exploration rate.
//!
//! Beside the Q table it keeps a table Delta of how much each value moved at its last update, and
//! decides from both:
//!
//! * **Delta** (eq. 3.1): after `Q(s,a)` goes from `p` to `q`, `Delta(s,a) = |1 - e^q / e^p|`
//!   (computed as `|expm1(q - p)|`, which is the same number without overflowing `e^q`).
//! * **tau**: `tau(s) = max_a Delta(s,a)`, the instability of the state's estimates.
//! * **weights** (eq. 3.2): `w_i = ((1 + tau)^{q_i} + n_i) / sum_j ((1 + tau)^{q_j} + n_j)`, with `n` a
//!   white noise vector drawn afresh for each decision, "arbitrarily small".
//! * **zeta** (eq. 3.3): `zeta = 1 - max(w)`, how random the decision is.
//! * **decision**: if `zeta > tau` the action with the largest weight, otherwise a sample from the
//!   weights.
//! * **potential** (eq. 3.4): the same procedure on the next state's values gives its `zeta'`, and
//!   `potential = zeta' V(s') + (1 - zeta') max_a' Q(s',a')`, with `V(s')` the average of the next
//!   state's action values (the paper: "the value of the state more closely resembles the average of
//!   all its action values").
//! * **update** (eq. 3.5): `Q(s,a) += alpha (R + potential - Q(s,a))`.
//!
//! What the paper leaves open, and what is chosen here (each a named constant or a documented rule):
//!
//! * Where the noise sits in eq. 3.2. The extracted text reads `(1 + tau)qi + ni`; the noise is read
//!   as added to the power, not inside the exponent, because only then does it do what the paper
//!   says it is for: with no reward yet every value is 0 and every Delta 0, so `(1 + tau)^q = 1` for
//!   every action, and the noise alone "disrupts the max operation" and keeps the agent exploring
//!   under sparse rewards. Inside the exponent it would be multiplied by `ln(1 + 0) = 0` and do nothing.
//! * The noise's size and law: uniform on `[0, NOISE_SCALE)` ([`NOISE_SCALE`] = 1e-6), non-negative
//!   so that every weight stays positive and eq. 3.2 stays a probability distribution.
//! * Initial values: Q and Delta start at 0 (the paper initialises Delta without saying to what; 0 is
//!   "unchanged").
//! * A terminal next state has potential 0 (nothing follows it), as in Q-learning.
//! * `zeta == tau` takes the "otherwise" branch (a sample), as the paper's wording orders the cases.
//! * Delta saturates at `f64::MAX` rather than becoming infinite when a value jumps by more than ~709.
//! * The greedy (evaluation) policy is `argmax_a Q(s,a)`, the first of equals.
//! * Eq. 3.2's sum runs `j = 0..k` over "the k available actions": read as each action once.
//!
//! `learn` draws the next state's noise from the learner's own generator, so a run is reproducible
//! for a seed given the same order of `select` and `learn` calls, and a saved learner (which includes
//! the generator's state) continues exactly.
//!
//! The weights are computed with a common factor taken out (`e^{-c}` with `c` the largest exponent
//! or noise logarithm), which leaves eq. 3.2's value unchanged and keeps `(1 + tau)^q` finite for
//! large values.

use crate::learn::saved;
use super::{LearnError, Learner, QTable, Rng, Transition, check_bounds};
use serde::{Deserialize, Serialize};

/// The noise vector's scale: each `n_i` is uniform on `[0, NOISE_SCALE)`. The paper calls it
/// "arbitrarily small" and gives no value; 1e-6 is small against the powers `(1 + tau)^q` of rewards
/// of order 1 to 20 (FrozenLake, Taxi, Copy) while still breaking exact ties.
pub const NOISE_SCALE: f64 = 1e-6;

/// Parameters, as in the experiment file: Q-lite has one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QLiteConfig {
    /// Learning rate alpha in (0, 1] (eq. 3.5).
    pub alpha: f64,
}

impl Default for QLiteConfig {
    fn default() -> Self {
        Self { alpha: 0.1 }
    }
}

/// One decision and the quantities it came from (for logs and tests).
#[derive(Debug, Clone, PartialEq)]
pub struct Decision {
    /// The action chosen.
    pub action: usize,
    /// The weights of eq. 3.2.
    pub weights: Vec<f64>,
    /// zeta of eq. 3.3.
    pub zeta: f64,
    /// tau of the state.
    pub tau: f64,
    /// True when `zeta > tau` chose the largest weight; false when the action was sampled.
    pub deterministic: bool,
}

/// Q-lite.
#[derive(Debug, Clone)]
pub struct QLiteLearner {
    config: QLiteConfig,
    q: QTable,
    delta: QTable,
    noise_scale: f64,
    rng: Rng,
    steps: u64,
}

#[derive(Serialize, Deserialize)]
struct Saved {
    learner: String,
    config: QLiteConfig,
    q: QTable,
    delta: QTable,
    noise_scale: f64,
    rng: u64,
    steps: u64,
}

const NAME: &str = "q-lite";

/// Eq. 3.1: how far a value moved, `|1 - e^current / e^previous|`, saturating at `f64::MAX`.
pub fn delta(previous: f64, current: f64) -> f64 {
    (current - previous).exp_m1().abs().min(f64::MAX)
}

/// Eq. 3.2: the weights of a state's actions given their values, the state's tau and a noise vector
/// of the same length. Falls back to equal weights if the values are so extreme that no finite
/// positive total exists (which finite rewards do not produce).
pub fn weights(values: &[f64], tau: f64, noise: &[f64]) -> Vec<f64> {
    let log_base = tau.ln_1p();
    let exponents: Vec<f64> = values.iter().map(|q| q * log_base).collect();
    let top_noise = noise.iter().copied().fold(0.0, f64::max);
    let mut shift = exponents.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if top_noise > 0.0 {
        shift = shift.max(top_noise.ln());
    }
    let scale = (-shift).exp();
    let terms: Vec<f64> = exponents
        .iter()
        .zip(noise)
        .map(|(e, n)| (e - shift).exp() + n * scale)
        .collect();
    let total: f64 = terms.iter().sum();
    if !(total.is_finite() && total > 0.0) {
        return vec![1.0 / values.len() as f64; values.len()];
    }
    terms.iter().map(|t| t / total).collect()
}

/// Eq. 3.3: `zeta = 1 - max(w)`.
pub fn zeta(weights: &[f64]) -> f64 {
    1.0 - weights.iter().copied().fold(0.0, f64::max)
}

/// Eq. 3.4: `zeta V(s') + (1 - zeta) max Q(s', .)`, with V the mean of the state's values.
pub fn potential(values: &[f64], zeta: f64) -> f64 {
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    zeta * mean + (1.0 - zeta) * max
}

/// The index of the largest weight (the first of equals).
fn largest(weights: &[f64]) -> usize {
    let mut best = 0;
    for (i, w) in weights.iter().enumerate() {
        if *w > weights[best] {
            best = i;
        }
    }
    best
}

/// A sample from `weights` (which sum to 1) with the uniform draw `u` in [0, 1).
fn sample(weights: &[f64], u: f64) -> usize {
    let mut pick = u * weights.iter().sum::<f64>();
    for (i, w) in weights.iter().enumerate() {
        if pick < *w {
            return i;
        }
        pick -= w;
    }
    weights.len() - 1
}

impl QLiteLearner {
    /// A learner for `states` x `actions`; `seed` drives its noise and its sampled decisions.
    pub fn new(
        states: usize,
        actions: usize,
        config: QLiteConfig,
        seed: u64,
    ) -> Result<Self, LearnError> {
        if !(config.alpha > 0.0 && config.alpha <= 1.0) {
            return Err(LearnError::BadParameter {
                name: "alpha",
                value: config.alpha,
                why: "the learning rate must be in (0, 1]",
            });
        }
        if states == 0 || actions == 0 {
            return Err(LearnError::BadParameter {
                name: "states",
                value: states as f64,
                why: "a table needs at least one state and one action",
            });
        }
        Ok(Self {
            config,
            q: QTable::new(states, actions, 0.0),
            delta: QTable::new(states, actions, 0.0),
            noise_scale: NOISE_SCALE,
            rng: Rng::new(seed),
            steps: 0,
        })
    }

    /// The same learner with another noise scale than [`NOISE_SCALE`]: not a parameter of the
    /// algorithm (the paper fixes the noise as "arbitrarily small"), only for studying how much the
    /// unstated constant matters. Must be finite and at least 0.
    pub fn with_noise_scale(mut self, scale: f64) -> Result<Self, LearnError> {
        if !(scale.is_finite() && scale >= 0.0) {
            return Err(LearnError::BadParameter {
                name: "noise_scale",
                value: scale,
                why: "the noise scale must be finite and at least 0",
            });
        }
        self.noise_scale = scale;
        Ok(self)
    }

    /// The noise vector's scale in use.
    pub fn noise_scale(&self) -> f64 {
        self.noise_scale
    }

    /// The parameters.
    pub fn config(&self) -> &QLiteConfig {
        &self.config
    }

    /// Transitions learned from so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The Delta table (eq. 3.1).
    pub fn delta_table(&self) -> &QTable {
        &self.delta
    }

    /// tau of a state: the largest Delta of its actions (callers check the bounds).
    pub fn tau(&self, state: usize) -> f64 {
        self.delta.max(state)
    }

    /// The decision procedure on a state: fresh noise, weights, zeta, then the largest weight or a
    /// sample. Used both to act and, on the next state, to obtain the zeta of the potential.
    pub fn decide(&mut self, state: usize) -> Result<Decision, LearnError> {
        check_bounds(self.shape(), state, None)?;
        let noise: Vec<f64> = (0..self.q.actions)
            .map(|_| self.rng.unit() * self.noise_scale)
            .collect();
        let tau = self.tau(state);
        let weights = weights(self.q.row(state), tau, &noise);
        let zeta = zeta(&weights);
        let deterministic = zeta > tau;
        let action = if deterministic {
            largest(&weights)
        } else {
            sample(&weights, self.rng.unit())
        };
        Ok(Decision {
            action,
            weights,
            zeta,
            tau,
            deterministic,
        })
    }
}

impl Learner for QLiteLearner {
    fn name(&self) -> &'static str {
        NAME
    }
    fn shape(&self) -> (usize, usize) {
        (self.q.states, self.q.actions)
    }
    fn select(&mut self, state: usize) -> Result<usize, LearnError> {
        Ok(self.decide(state)?.action)
    }
    fn greedy(&self, state: usize) -> Result<usize, LearnError> {
        check_bounds(self.shape(), state, None)?;
        Ok(self.q.argmax(state))
    }
    fn learn(&mut self, t: &Transition) -> Result<(), LearnError> {
        crate::learn::check_transition(self.shape(), t)?;
        let potential = if t.terminal {
            0.0
        } else {
            let zeta = self.decide(t.next_state)?.zeta;
            potential(self.q.row(t.next_state), zeta)
        };
        let previous = self.q.get(t.state, t.action);
        let current = previous + self.config.alpha * (t.reward + potential - previous);
        self.q.set(t.state, t.action, current);
        self.delta.set(t.state, t.action, delta(previous, current));
        self.steps += 1;
        Ok(())
    }
    fn save(&self) -> Result<serde_json::Value, LearnError> {
        let saved = Saved {
            learner: NAME.into(),
            config: self.config,
            q: self.q.clone(),
            delta: self.delta.clone(),
            noise_scale: self.noise_scale,
            rng: self.rng.state(),
            steps: self.steps,
        };
        saved::encode(NAME, &saved)
    }
    fn load(&mut self, saved: &serde_json::Value) -> Result<(), LearnError> {
        let bad = saved::bad_save(NAME);
        let s: Saved = saved::decode(NAME, saved)?;
        let shape = self.shape();
        for (what, table) in [("Q", &s.q), ("Delta", &s.delta)] {
            if (table.states, table.actions) != shape
                || table.values.len() != table.states * table.actions
            {
                return Err(bad(format!(
                    "its {what} table is {} x {} with {} values, this learner's is {} x {}",
                    table.states,
                    table.actions,
                    table.values.len(),
                    shape.0,
                    shape.1
                )));
            }
        }
        if !(s.config.alpha > 0.0 && s.config.alpha <= 1.0) {
            return Err(bad(format!(
                "its alpha {} is outside (0, 1]",
                s.config.alpha
            )));
        }
        if s.q
            .values
            .iter()
            .chain(&s.delta.values)
            .any(|v| !v.is_finite())
            || s.delta.values.iter().any(|d| *d < 0.0)
        {
            return Err(bad(
                "its tables hold non-finite values or negative Deltas".into()
            ));
        }
        self.config = s.config;
        self.q = s.q;
        self.delta = s.delta;
        self.noise_scale = s.noise_scale;
        self.rng = Rng::from_state(s.rng);
        self.steps = s.steps;
        Ok(())
    }
    fn table(&self) -> Option<QTable> {
        Some(self.q.clone())
    }
}

#[cfg(test)]
mod tests;
