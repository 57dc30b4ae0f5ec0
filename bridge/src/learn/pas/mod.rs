//! The PAS learner of Holland & Snaith (001_ee37ad2118b7b94f.txt): Q-learning over
//! perception-action-sequence states, for FRANK III's eight percepts and four actions.
//!
//! * **State** ([`sequence`]): the [`Learner`] interface hands over the current percept (`0..8`); the
//!   learner keeps the last [`PasConfig::depth`] (percept, action) pairs itself (forgotten at the end of
//!   a trial) and keys its table on them plus the current percept. Depth 4 with the action now chosen
//!   makes the paper's "last five perceptions and the last five actions".
//! * **Sparse table**: a map from the packed key to the four actions' values; only visited states
//!   exist (the paper's well-trained robot saw about 200 of the 1,419,857 possible).
//! * **Consistent actions** ([`consistent`]): only the actions that fit the current percept are chosen.
//! * **Null initialisation**: an untried action has no value at all. When it is first chosen its update
//!   starts from its estimate (below) or, lacking one, from [`PasConfig::init`].
//! * **Threshold choice**: if every value of the state (tried or estimated) is below
//!   [`PasConfig::threshold`] the choice is stochastic (a softmax with [`PasConfig::temperature`],
//!   untried actions counted at `init`), otherwise deterministic (the best value, first of equals).
//! * **Generalisation** ([`similar`]): an untried action's estimate is the mean value of the same action
//!   in the tried states that share the most recent elements, at least [`PasConfig::similarity`]
//!   (the paper: six); if it is the best of the state's values the action is chosen.
//! * **World model** ([`model`]): experiences indexed by their result; when a real update changes a
//!   value by more than [`PasConfig::significance`], every experience that led to the changed state is
//!   re-updated from the model, recursively, at most [`PasConfig::model_updates`] per real step.
//!
//! [`Learner::table`] gives the projection on the most recent percept: row `p`, column `a` is the mean
//! value of action `a` over the tried states whose current percept is `p` (0 where none).
//!
//! The trait has no call for "the robot moved but do not learn": an evaluation loop that uses only
//! [`Learner::greedy`] must call [`PasLearner::advance`] after each step, so the sequence state follows.

pub mod consistent;
pub mod model;
pub mod sequence;
pub mod similar;

use crate::learn::saved;
use super::{LearnError, Learner, QTable, Rng, Transition, check_bounds, q::QLearner};
use model::{Outcome, SavedExperience, WorldModel};
use sequence::{MAX_DEPTH, Sequence, current};
use serde::{Deserialize, Serialize};
use similar::Similar;
use std::collections::{BTreeMap, VecDeque};
use tether_emulator::world::holland_maze::{ACTIONS, PERCEPTS, Percept};

/// Parameters, as in the experiment file (every field has a default).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PasConfig {
    /// Learning rate alpha in (0, 1].
    pub alpha: f64,
    /// Discount gamma in [0, 1].
    pub gamma: f64,
    /// Past (percept, action) pairs in a state, `0..=7` (the paper: 4 before the current percept).
    pub depth: usize,
    /// Values at or above it make the choice deterministic.
    pub threshold: f64,
    /// Softmax temperature of the stochastic choice (> 0).
    pub temperature: f64,
    /// The value an untried action without an estimate starts its first update from.
    pub init: f64,
    /// Estimate untried actions by averaging similar states.
    pub generalise: bool,
    /// The fewest shared most-recent elements that make a state similar (the paper: 6).
    pub similarity: usize,
    /// Only choose actions consistent with the current percept (the paper); false allows all four.
    pub constrain: bool,
    /// Re-update predecessors through the result-indexed world model.
    pub world_model: bool,
    /// Learning rate of the model's re-updates in (0, 1] (1: a full backup from the remembered outcome,
    /// right for a world that repeats its outcomes; lower it for a noisy one).
    pub model_alpha: f64,
    /// A value change larger than this is significant (triggers and continues a model sweep).
    pub significance: f64,
    /// At most this many model re-updates per real step.
    pub model_updates: usize,
}

impl Default for PasConfig {
    fn default() -> Self {
        Self {
            alpha: 0.5,
            gamma: 0.9,
            depth: 4,
            threshold: 0.05,
            temperature: 0.2,
            init: 0.0,
            generalise: true,
            similarity: 6,
            constrain: true,
            world_model: true,
            model_alpha: 1.0,
            significance: 1e-3,
            model_updates: 64,
        }
    }
}

/// The largest [`PasConfig::model_updates`] accepted.
pub const MAX_MODEL_UPDATES: usize = 100_000;

/// What [`PasLearner::decide`] settles.
enum Choice {
    /// This action.
    Fixed(usize),
    /// Sample from these actions with these values.
    Sample(Vec<usize>, Vec<f64>),
}

/// The values of one state: `None` is the paper's null character (never tried).
type Row = [Option<f64>; ACTIONS];

/// The PAS learner (shape 8 percepts x 4 actions).
#[derive(Debug, Clone)]
pub struct PasLearner {
    config: PasConfig,
    values: BTreeMap<u64, Row>,
    similar: Similar,
    model: WorldModel,
    history: Sequence,
    rng: Rng,
    steps: u64,
    model_steps: u64,
}

#[derive(Serialize, Deserialize)]
struct Saved {
    learner: String,
    config: PasConfig,
    values: Vec<(u64, Row)>,
    model: Vec<SavedExperience>,
    history: Vec<(u8, u8)>,
    rng: u64,
    steps: u64,
    model_steps: u64,
}

const NAME: &str = "pas";
const ALL_ACTIONS: [usize; ACTIONS] = [0, 1, 2, 3];

impl PasLearner {
    /// A learner with `config`; `seed` drives its stochastic choices.
    pub fn new(config: PasConfig, seed: u64) -> Result<Self, LearnError> {
        let bad = |name, value: f64, why| Err(LearnError::BadParameter { name, value, why });
        if !(config.alpha > 0.0 && config.alpha <= 1.0) {
            return bad("alpha", config.alpha, "the learning rate must be in (0, 1]");
        }
        if !(config.model_alpha > 0.0 && config.model_alpha <= 1.0) {
            return bad(
                "model_alpha",
                config.model_alpha,
                "the model's learning rate must be in (0, 1]",
            );
        }
        if !(0.0..=1.0).contains(&config.gamma) {
            return bad("gamma", config.gamma, "the discount must be in [0, 1]");
        }
        if config.depth > MAX_DEPTH {
            return bad(
                "depth",
                config.depth as f64,
                "a sequence holds at most 7 past pairs",
            );
        }
        if !(config.temperature > 0.0 && config.temperature.is_finite()) {
            return bad(
                "temperature",
                config.temperature,
                "the temperature must be above 0 and finite",
            );
        }
        for (name, value) in [("threshold", config.threshold), ("init", config.init)] {
            if !value.is_finite() {
                return bad(name, value, "must be a finite number");
            }
        }
        if !(config.significance >= 0.0 && config.significance.is_finite()) {
            return bad(
                "significance",
                config.significance,
                "must be a finite number >= 0",
            );
        }
        if config.model_updates > MAX_MODEL_UPDATES {
            return bad(
                "model_updates",
                config.model_updates as f64,
                "at most 100000 re-updates per step (the bound is what keeps a sweep finite)",
            );
        }
        let history = Sequence::new(config.depth);
        Ok(Self {
            similar: Similar::new(history.elements(), config.similarity, ACTIONS),
            config,
            values: BTreeMap::new(),
            model: WorldModel::default(),
            history,
            rng: Rng::new(seed),
            steps: 0,
            model_steps: 0,
        })
    }

    /// The parameters.
    pub fn config(&self) -> &PasConfig {
        &self.config
    }

    /// States (sequences) visited so far: the table's rows.
    pub fn states_seen(&self) -> usize {
        self.values.len()
    }

    /// Experiences in the world model.
    pub fn model_len(&self) -> usize {
        self.model.len()
    }

    /// Model re-updates done so far.
    pub fn model_steps(&self) -> u64 {
        self.model_steps
    }

    /// The key of the state with `percept` now after the current history.
    pub fn key(&self, percept: usize) -> u64 {
        self.history.key(percept)
    }

    /// The tried value of `action` in the state `key` (None: null, never tried).
    pub fn tried(&self, key: u64, action: usize) -> Option<f64> {
        self.values
            .get(&key)
            .and_then(|row| row.get(action).copied().flatten())
    }

    /// The value the learner acts on: tried, else the generalised estimate, else None.
    pub fn value(&self, key: u64, action: usize) -> Option<f64> {
        self.tried(key, action).or_else(|| {
            if self.config.generalise {
                self.similar.estimate(key, action).map(|(v, _)| v)
            } else {
                None
            }
        })
    }

    /// Follow a step without learning from it (evaluation): `action` was taken in `percept`.
    pub fn advance(&mut self, percept: usize, action: usize) -> Result<(), LearnError> {
        check_bounds(self.shape(), percept, Some(action))?;
        self.history.push(percept, action);
        Ok(())
    }

    fn allowed(&self, percept: usize) -> Vec<usize> {
        match Percept::from_index(percept) {
            Some(p) if self.config.constrain => consistent::consistent(p)
                .iter()
                .map(|a| a.index())
                .collect(),
            _ => ALL_ACTIONS.to_vec(),
        }
    }

    /// The best value of a state over its allowed actions.
    fn state_value(&self, key: u64) -> f64 {
        // An untried action without an estimate counts at `init`, the value its first update would
        // start from: a state with one punished action and an untried one is not a bad state.
        self.allowed(current(key))
            .into_iter()
            .map(|a| self.value(key, a).unwrap_or(self.config.init))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    fn set(&mut self, key: u64, action: usize, value: f64) {
        let row = self.values.entry(key).or_insert([None; ACTIONS]);
        let old = row[action].replace(value);
        self.similar.update(key, action, old, value);
    }

    /// One backup of (key, action) towards `reward + gamma V(next)`; the start and end values.
    fn backup(&mut self, key: u64, action: usize, outcome: Outcome, alpha: f64) -> (f64, f64) {
        let start = self.value(key, action).unwrap_or(self.config.init);
        let future = if outcome.terminal {
            0.0
        } else {
            self.state_value(outcome.next)
        };
        let end = start + alpha * (outcome.reward + self.config.gamma * future - start);
        self.set(key, action, end);
        (start, end)
    }

    /// Re-update, breadth first, the experiences that led to `changed`, and theirs when they change.
    fn sweep(&mut self, changed: u64) {
        let mut budget = self.config.model_updates;
        let mut queue = VecDeque::from([changed]);
        while let Some(state) = queue.pop_front() {
            let causes = self.model.causes(state);
            for (cause, action) in causes {
                if budget == 0 {
                    return;
                }
                let Some(outcome) = self.model.outcome(cause, action) else {
                    continue;
                };
                budget -= 1;
                self.model_steps += 1;
                let (start, end) = self.backup(cause, action, outcome, self.config.model_alpha);
                if (end - start).abs() > self.config.significance {
                    queue.push_back(cause);
                }
            }
        }
    }

    /// The choice in `percept`: a fixed action (deterministic, or not exploring), or the allowed actions
    /// with the values to sample from.
    fn decide(&self, percept: usize, explore: bool) -> Choice {
        let key = self.history.key(percept);
        let allowed = self.allowed(percept);
        let values: Vec<Option<f64>> = allowed.iter().map(|&a| self.value(key, a)).collect();
        let deterministic = values.iter().flatten().any(|v| *v >= self.config.threshold);
        if deterministic || !explore {
            let mut best: Option<(usize, f64)> = None;
            for (&a, v) in allowed.iter().zip(&values) {
                if let Some(v) = *v
                    && best.is_none_or(|(_, b)| v > b)
                {
                    best = Some((a, v));
                }
            }
            return Choice::Fixed(best.map_or(allowed[0], |(a, _)| a));
        }
        let filled = values
            .iter()
            .map(|v| v.unwrap_or(self.config.init))
            .collect();
        Choice::Sample(allowed, filled)
    }

    fn check_transition(&self, t: &Transition) -> Result<(), LearnError> {
        crate::learn::check_transition(self.shape(), t)?;
        Ok(())
    }
}

impl Learner for PasLearner {
    fn name(&self) -> &'static str {
        NAME
    }
    fn advance(&mut self, state: usize, action: usize) -> Result<(), LearnError> {
        // The inherent method: follow the step in the sequence state.
        PasLearner::advance(self, state, action)
    }
    fn shape(&self) -> (usize, usize) {
        (PERCEPTS, ACTIONS)
    }
    fn select(&mut self, state: usize) -> Result<usize, LearnError> {
        check_bounds(self.shape(), state, None)?;
        Ok(match self.decide(state, true) {
            Choice::Fixed(a) => a,
            Choice::Sample(allowed, values) => {
                allowed[QLearner::softmax_sample(&mut self.rng, &values, self.config.temperature)]
            }
        })
    }
    fn greedy(&self, state: usize) -> Result<usize, LearnError> {
        check_bounds(self.shape(), state, None)?;
        Ok(match self.decide(state, false) {
            Choice::Fixed(a) => a,
            // Not exploring always decides.
            Choice::Sample(allowed, _) => allowed[0],
        })
    }
    fn learn(&mut self, t: &Transition) -> Result<(), LearnError> {
        self.check_transition(t)?;
        let key = self.history.key(t.state);
        let next = self.history.next_key(t.state, t.action, t.next_state);
        let outcome = Outcome {
            reward: t.reward,
            next,
            terminal: t.terminal,
        };
        let (start, end) = self.backup(key, t.action, outcome, self.config.alpha);
        if self.config.world_model {
            self.model.record(key, t.action, outcome);
            if (end - start).abs() > self.config.significance {
                self.sweep(key);
            }
        }
        self.history.push(t.state, t.action);
        if t.terminal {
            self.history.clear();
        }
        self.steps += 1;
        Ok(())
    }
    fn end_episode(&mut self) -> Result<(), LearnError> {
        self.history.clear();
        Ok(())
    }
    fn save(&self) -> Result<serde_json::Value, LearnError> {
        let saved = Saved {
            learner: NAME.into(),
            config: self.config,
            values: self.values.iter().map(|(k, r)| (*k, *r)).collect(),
            model: self.model.saved(),
            history: self.history.pairs().collect(),
            rng: self.rng.state(),
            steps: self.steps,
            model_steps: self.model_steps,
        };
        saved::encode(NAME, &saved)
    }
    fn load(&mut self, saved: &serde_json::Value) -> Result<(), LearnError> {
        let bad = saved::bad_save(NAME);
        let s: Saved = saved::decode(NAME, saved)?;
        let mut fresh = Self::new(s.config, 0).map_err(|e| bad(e.to_string()))?;
        if s.history.len() > s.config.depth
            || s.history
                .iter()
                .any(|&(p, a)| usize::from(p) >= PERCEPTS || usize::from(a) >= ACTIONS)
        {
            return Err(bad(
                "its history does not fit its depth, percepts and actions".into(),
            ));
        }
        for (key, row) in s.values {
            for (a, v) in row.iter().enumerate() {
                match v {
                    Some(v) if !v.is_finite() => {
                        return Err(bad(format!("state {key:#x} has a value {v}")));
                    }
                    Some(v) => fresh.set(key, a, *v),
                    None => {}
                }
            }
        }
        fresh.model = WorldModel::restore(s.model, ACTIONS).map_err(bad)?;
        for (p, a) in s.history {
            fresh.history.push(p.into(), a.into());
        }
        fresh.rng = Rng::from_state(s.rng);
        fresh.steps = s.steps;
        fresh.model_steps = s.model_steps;
        *self = fresh;
        Ok(())
    }
    fn table(&self) -> Option<QTable> {
        let mut sums = vec![(0.0, 0u32); PERCEPTS * ACTIONS];
        for (key, row) in &self.values {
            let p = current(*key).min(PERCEPTS - 1);
            for (a, v) in row.iter().enumerate() {
                if let Some(v) = v {
                    sums[p * ACTIONS + a].0 += v;
                    sums[p * ACTIONS + a].1 += 1;
                }
            }
        }
        let values = sums
            .iter()
            .map(|&(s, n)| if n == 0 { 0.0 } else { s / f64::from(n) })
            .collect();
        Some(QTable {
            states: PERCEPTS,
            actions: ACTIONS,
            values,
        })
    }
}

#[cfg(test)]
mod tests;
