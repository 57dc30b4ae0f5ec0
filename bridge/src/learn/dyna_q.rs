//! Dyna-Q (Sutton 1990, 1991), the baseline the PAS world model is an alternative to: tabular
//! Q-learning plus a model of "what-causes-what" (state, action -> reward, next state) learned from
//! real steps, and `n` planning updates per real step on (state, action) pairs drawn uniformly from
//! those experienced, as in Sutton and Barto's tabular Dyna-Q.
//!
//! States are the interface's states, or, with [`DynaQConfig::history`] > 0, the same
//! perception-action sequences the PAS learner keys on ([`super::pas::sequence`]), so the two world
//! models can be compared on the same state. Exploration is epsilon-greedy over all actions (no percept
//! constraint), ties broken at random. [`Learner::table`] is the dense table for `history = 0`, and the
//! projection on the most recent state (mean over visited sequences ending in it) otherwise.

use crate::learn::saved;
use super::pas::model::{Outcome, SavedExperience, WorldModel};
use super::pas::sequence::{MAX_DEPTH, MAX_SYMBOL, Sequence, current};
use super::{LearnError, Learner, QTable, Rng, Schedule, Transition, check_bounds};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Parameters, as in the experiment file (every field has a default).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DynaQConfig {
    /// Learning rate alpha in (0, 1] (real and planning updates).
    pub alpha: f64,
    /// Discount gamma in [0, 1].
    pub gamma: f64,
    /// Epsilon of the epsilon-greedy choice over the steps.
    pub epsilon: Schedule,
    /// Planning updates from the model per real step (0 is plain Q-learning).
    pub planning_steps: usize,
    /// Past (state, action) pairs in the state (0: the interface's state alone; at most 7, and then
    /// states and actions must be at most 15).
    pub history: usize,
    /// Initial value of every cell.
    pub init: f64,
}

impl Default for DynaQConfig {
    fn default() -> Self {
        Self {
            alpha: 0.5,
            gamma: 0.9,
            epsilon: Schedule::Constant { value: 0.1 },
            planning_steps: 10,
            history: 0,
            init: 0.0,
        }
    }
}

/// The largest number of planning steps accepted per real step.
pub const MAX_PLANNING_STEPS: usize = 100_000;

/// Dyna-Q.
#[derive(Debug, Clone)]
pub struct DynaQ {
    config: DynaQConfig,
    states: usize,
    actions: usize,
    values: BTreeMap<u64, Vec<f64>>,
    model: WorldModel,
    sequence: Sequence,
    rng: Rng,
    steps: u64,
}

#[derive(Serialize, Deserialize)]
struct Saved {
    learner: String,
    config: DynaQConfig,
    states: usize,
    actions: usize,
    values: Vec<(u64, Vec<f64>)>,
    model: Vec<SavedExperience>,
    history: Vec<(u8, u8)>,
    rng: u64,
    steps: u64,
}

const NAME: &str = "dyna-q";

impl DynaQ {
    /// A learner for `states` x `actions`; `seed` drives exploration and the planning draws.
    pub fn new(
        states: usize,
        actions: usize,
        config: DynaQConfig,
        seed: u64,
    ) -> Result<Self, LearnError> {
        let bad = |name, value: f64, why| Err(LearnError::BadParameter { name, value, why });
        if !(config.alpha > 0.0 && config.alpha <= 1.0) {
            return bad("alpha", config.alpha, "the learning rate must be in (0, 1]");
        }
        if !(0.0..=1.0).contains(&config.gamma) {
            return bad("gamma", config.gamma, "the discount must be in [0, 1]");
        }
        let (lo, hi) = config.epsilon.range();
        if !(lo >= 0.0 && hi <= 1.0) {
            return bad(
                "epsilon",
                if lo < 0.0 { lo } else { hi },
                "epsilon must stay in [0, 1]",
            );
        }
        if config.planning_steps > MAX_PLANNING_STEPS {
            return bad(
                "planning_steps",
                config.planning_steps as f64,
                "at most 100000 per real step",
            );
        }
        if !config.init.is_finite() {
            return bad(
                "init",
                config.init,
                "the initial value must be a finite number",
            );
        }
        if states == 0 || actions == 0 {
            return bad(
                "states",
                states as f64,
                "a table needs at least one state and one action",
            );
        }
        if config.history > MAX_DEPTH {
            return bad(
                "history",
                config.history as f64,
                "a sequence holds at most 7 past pairs",
            );
        }
        if config.history > 0 && (states > MAX_SYMBOL + 1 || actions > MAX_SYMBOL + 1) {
            return bad(
                "history",
                config.history as f64,
                "sequence states need at most 15 states and 15 actions",
            );
        }
        Ok(Self {
            config,
            states,
            actions,
            values: BTreeMap::new(),
            model: WorldModel::default(),
            sequence: Sequence::new(config.history),
            rng: Rng::new(seed),
            steps: 0,
        })
    }

    /// The parameters.
    pub fn config(&self) -> &DynaQConfig {
        &self.config
    }

    /// Table rows (visited states or sequences).
    pub fn states_seen(&self) -> usize {
        self.values.len()
    }

    fn key(&self, state: usize) -> u64 {
        if self.config.history == 0 {
            state as u64
        } else {
            self.sequence.key(state)
        }
    }

    /// The value of `action` in the state `key` (`init` if never updated).
    pub fn value(&self, key: u64, action: usize) -> f64 {
        self.values
            .get(&key)
            .and_then(|r| r.get(action).copied())
            .unwrap_or(self.config.init)
    }

    fn max(&self, key: u64) -> f64 {
        (0..self.actions)
            .map(|a| self.value(key, a))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    fn update(&mut self, key: u64, action: usize, outcome: Outcome) {
        let old = self.value(key, action);
        let future = if outcome.terminal {
            0.0
        } else {
            self.max(outcome.next)
        };
        let new = old + self.config.alpha * (outcome.reward + self.config.gamma * future - old);
        let (init, actions) = (self.config.init, self.actions);
        let row = self
            .values
            .entry(key)
            .or_insert_with(|| vec![init; actions]);
        if let Some(cell) = row.get_mut(action) {
            *cell = new;
        }
    }

    /// Follow a step without learning from it (evaluation with `history` > 0).
    pub fn advance(&mut self, state: usize, action: usize) -> Result<(), LearnError> {
        check_bounds(self.shape(), state, Some(action))?;
        self.sequence.push(state, action);
        Ok(())
    }
}

impl Learner for DynaQ {
    fn name(&self) -> &'static str {
        NAME
    }
    fn advance(&mut self, state: usize, action: usize) -> Result<(), LearnError> {
        // The inherent method: follow the step in the sequence state.
        DynaQ::advance(self, state, action)
    }
    fn shape(&self) -> (usize, usize) {
        (self.states, self.actions)
    }
    fn select(&mut self, state: usize) -> Result<usize, LearnError> {
        check_bounds(self.shape(), state, None)?;
        if self.rng.chance(self.config.epsilon.at(self.steps)) {
            return Ok(self.rng.below(self.actions as u64) as usize);
        }
        let key = self.key(state);
        let best = self.max(key);
        let ties: Vec<usize> = (0..self.actions)
            .filter(|&a| self.value(key, a) == best)
            .collect();
        Ok(ties[self.rng.below(ties.len() as u64) as usize])
    }
    fn greedy(&self, state: usize) -> Result<usize, LearnError> {
        check_bounds(self.shape(), state, None)?;
        let key = self.key(state);
        let best = self.max(key);
        Ok((0..self.actions)
            .find(|&a| self.value(key, a) == best)
            .unwrap_or(0))
    }
    fn learn(&mut self, t: &Transition) -> Result<(), LearnError> {
        crate::learn::check_transition(self.shape(), t)?;
        let key = self.key(t.state);
        let next = if self.config.history == 0 {
            t.next_state as u64
        } else {
            self.sequence.next_key(t.state, t.action, t.next_state)
        };
        let outcome = Outcome {
            reward: t.reward,
            next,
            terminal: t.terminal,
        };
        self.update(key, t.action, outcome);
        self.model.record(key, t.action, outcome);
        for _ in 0..self.config.planning_steps {
            let i = self.rng.below(self.model.len() as u64) as usize;
            if let Some((s, a, o)) = self.model.nth(i) {
                self.update(s, a, o);
            }
        }
        self.sequence.push(t.state, t.action);
        if t.terminal {
            self.sequence.clear();
        }
        self.steps += 1;
        Ok(())
    }
    fn end_episode(&mut self) -> Result<(), LearnError> {
        self.sequence.clear();
        Ok(())
    }
    fn save(&self) -> Result<serde_json::Value, LearnError> {
        let saved = Saved {
            learner: NAME.into(),
            config: self.config,
            states: self.states,
            actions: self.actions,
            values: self.values.iter().map(|(k, r)| (*k, r.clone())).collect(),
            model: self.model.saved(),
            history: self.sequence.pairs().collect(),
            rng: self.rng.state(),
            steps: self.steps,
        };
        saved::encode(NAME, &saved)
    }
    fn load(&mut self, saved: &serde_json::Value) -> Result<(), LearnError> {
        let bad = saved::bad_save(NAME);
        let s: Saved = saved::decode(NAME, saved)?;
        if (s.states, s.actions) != self.shape() {
            return Err(bad(format!(
                "it is {} x {}, this learner {} x {}",
                s.states, s.actions, self.states, self.actions
            )));
        }
        let mut fresh =
            Self::new(s.states, s.actions, s.config, 0).map_err(|e| bad(e.to_string()))?;
        if s.history.len() > s.config.history
            || s.history
                .iter()
                .any(|&(st, a)| usize::from(st) >= s.states || usize::from(a) >= s.actions)
        {
            return Err(bad(
                "its history does not fit its depth, states and actions".into(),
            ));
        }
        for (key, row) in s.values {
            if row.len() != s.actions || row.iter().any(|v| !v.is_finite()) {
                return Err(bad(format!("state {key:#x} has a bad row")));
            }
            fresh.values.insert(key, row);
        }
        fresh.model = WorldModel::restore(s.model, s.actions).map_err(bad)?;
        for (st, a) in s.history {
            fresh.sequence.push(st.into(), a.into());
        }
        fresh.rng = Rng::from_state(s.rng);
        fresh.steps = s.steps;
        *self = fresh;
        Ok(())
    }
    fn table(&self) -> Option<QTable> {
        let mut table = QTable::new(self.states, self.actions, self.config.init);
        if self.config.history == 0 {
            for (key, row) in &self.values {
                for (a, v) in row.iter().enumerate() {
                    if (*key as usize) < self.states {
                        table.set(*key as usize, a, *v);
                    }
                }
            }
            return Some(table);
        }
        let mut counts = vec![0u32; self.states];
        let mut rows = vec![vec![0.0; self.actions]; self.states];
        for (key, row) in &self.values {
            let s = current(*key).min(self.states - 1);
            counts[s] += 1;
            for (sum, v) in rows[s].iter_mut().zip(row) {
                *sum += v;
            }
        }
        for (s, (row, n)) in rows.iter().zip(&counts).enumerate() {
            if *n > 0 {
                for (a, sum) in row.iter().enumerate() {
                    table.set(s, a, sum / f64::from(*n));
                }
            }
        }
        Some(table)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A corridor of `n` states, action 1 steps right, action 0 stays; reward 1 at the end.
    fn corridor_episode(l: &mut DynaQ, n: usize) -> usize {
        let mut s = 0;
        for steps in 1..=10_000 {
            let a = l.select(s).unwrap();
            let next = if a == 1 { s + 1 } else { s };
            let done = next == n;
            l.learn(&Transition {
                state: s,
                action: a,
                reward: f64::from(u8::from(done)),
                next_state: next.min(n - 1),
                terminal: done,
            })
            .unwrap();
            if done {
                return steps;
            }
            s = next;
        }
        10_000
    }

    #[test]
    fn planning_carries_the_reward_back_without_new_steps() {
        let config = |planning_steps| DynaQConfig {
            planning_steps,
            epsilon: Schedule::Constant { value: 0.0 },
            ..DynaQConfig::default()
        };
        let mut plain = DynaQ::new(8, 2, config(0), 1).unwrap();
        let mut dyna = DynaQ::new(8, 2, config(200), 1).unwrap();
        corridor_episode(&mut plain, 8);
        corridor_episode(&mut dyna, 8);
        assert_eq!(
            plain.value(0, 1),
            0.0,
            "one-step Q-learning: only the last state knows"
        );
        assert!(
            dyna.value(0, 1) > 0.0,
            "planning reached the start: {}",
            dyna.value(0, 1)
        );
        assert_eq!(
            corridor_episode(&mut dyna, 8),
            8,
            "the second trial walks straight"
        );
    }

    #[test]
    fn sequence_states_and_the_projected_table() {
        let config = DynaQConfig {
            history: 2,
            planning_steps: 5,
            ..DynaQConfig::default()
        };
        let mut l = DynaQ::new(8, 4, config, 2).unwrap();
        l.advance(3, 1).unwrap();
        let deep = l.key(5);
        l.end_episode().unwrap();
        assert_ne!(l.key(5), deep);
        l.learn(&Transition {
            state: 5,
            action: 2,
            reward: 1.0,
            next_state: 6,
            terminal: true,
        })
        .unwrap();
        let t = l.table().unwrap();
        // The real update and five planning replays of the one experience: 1 - 0.5^6.
        assert_eq!(t.get(5, 2), 1.0 - 0.5f64.powi(6));
        assert!(
            DynaQ::new(16, 4, config, 0).is_err(),
            "sequence states hold at most 15 symbols"
        );
    }

    #[test]
    fn save_load_and_bad_input() {
        let mut l = DynaQ::new(8, 2, DynaQConfig::default(), 3).unwrap();
        corridor_episode(&mut l, 8);
        let saved = l.save().unwrap();
        let mut copy = DynaQ::new(
            8,
            2,
            DynaQConfig {
                alpha: 0.9,
                ..DynaQConfig::default()
            },
            9,
        )
        .unwrap();
        copy.load(&saved).unwrap();
        assert_eq!(corridor_episode(&mut l, 8), corridor_episode(&mut copy, 8));
        assert_eq!(l.save().unwrap(), copy.save().unwrap());
        assert!(matches!(
            copy.load(
                &DynaQ::new(9, 2, DynaQConfig::default(), 0)
                    .unwrap()
                    .save()
                    .unwrap()
            ),
            Err(LearnError::BadSave { .. })
        ));
        assert!(matches!(l.select(8), Err(LearnError::BadState { .. })));
        assert!(matches!(
            l.learn(&Transition {
                state: 0,
                action: 2,
                reward: 0.0,
                next_state: 0,
                terminal: false
            }),
            Err(LearnError::BadAction { .. })
        ));
        assert!(
            DynaQ::new(
                8,
                2,
                DynaQConfig {
                    planning_steps: MAX_PLANNING_STEPS + 1,
                    ..DynaQConfig::default()
                },
                0
            )
            .is_err()
        );
        assert!(
            DynaQ::new(
                8,
                2,
                DynaQConfig {
                    alpha: 2.0,
                    ..DynaQConfig::default()
                },
                0
            )
            .is_err()
        );
        assert!(serde_json::from_value::<DynaQConfig>(serde_json::json!({"planning": 5})).is_err());
        let c: DynaQConfig = serde_json::from_value(
            serde_json::json!({"planning_steps": 5, "epsilon": {"kind": "constant", "value": 0.2}}),
        )
        .unwrap();
        assert_eq!(
            (c.planning_steps, c.epsilon),
            (5, Schedule::Constant { value: 0.2 })
        );
    }
}
