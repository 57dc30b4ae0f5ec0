//! Tabular Q-learning with floats (Watkins): `Q(s,a) += alpha (r + gamma max Q(s',.) - Q(s,a))`, with
//! epsilon-greedy or Boltzmann (softmax with a temperature) exploration on a schedule.

use crate::learn::saved;
use super::{LearnError, Learner, QTable, Rng, Schedule, Transition, check_bounds};
use serde::{Deserialize, Serialize};

/// How the learner explores.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "policy", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Exploration {
    /// A random action with probability epsilon, else the greedy one.
    EpsilonGreedy {
        /// Epsilon over the steps.
        epsilon: Schedule,
    },
    /// Action `a` with probability proportional to `exp(Q(s,a) / T)`.
    Boltzmann {
        /// Temperature over the steps (> 0; small is nearly greedy).
        temperature: Schedule,
    },
}

/// Parameters, as in the experiment file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QConfig {
    /// Learning rate alpha in (0, 1].
    pub alpha: f64,
    /// Discount gamma in [0, 1].
    pub gamma: f64,
    /// Initial value of every cell.
    #[serde(default)]
    pub init: f64,
    /// Exploration policy.
    pub exploration: Exploration,
}

impl Default for QConfig {
    fn default() -> Self {
        Self {
            alpha: 0.1,
            gamma: 0.9,
            init: 0.0,
            exploration: Exploration::EpsilonGreedy { epsilon: Schedule::Constant { value: 0.1 } },
        }
    }
}

/// Float Q-learning.
#[derive(Debug, Clone)]
pub struct QLearner {
    config: QConfig,
    table: QTable,
    rng: Rng,
    steps: u64,
}

#[derive(Serialize, Deserialize)]
struct Saved {
    learner: String,
    config: QConfig,
    table: QTable,
    rng: u64,
    steps: u64,
}

const NAME: &str = "q-learning";

impl QLearner {
    /// A learner for `states` x `actions`; `seed` drives its exploration.
    pub fn new(states: usize, actions: usize, config: QConfig, seed: u64) -> Result<Self, LearnError> {
        let bad = |name, value, why| Err(LearnError::BadParameter { name, value, why });
        if !(config.alpha > 0.0 && config.alpha <= 1.0) {
            return bad("alpha", config.alpha, "the learning rate must be in (0, 1]");
        }
        if !(0.0..=1.0).contains(&config.gamma) {
            return bad("gamma", config.gamma, "the discount must be in [0, 1]");
        }
        if !config.init.is_finite() {
            return bad("init", config.init, "the initial value must be a finite number");
        }
        match config.exploration {
            Exploration::EpsilonGreedy { epsilon } => {
                let (lo, hi) = epsilon.range();
                if !(lo >= 0.0 && hi <= 1.0) {
                    return bad("epsilon", if lo < 0.0 { lo } else { hi }, "epsilon must stay in [0, 1]");
                }
            }
            Exploration::Boltzmann { temperature } => {
                let (lo, hi) = temperature.range();
                if !(lo > 0.0 && hi.is_finite()) {
                    return bad("temperature", lo, "the temperature must stay above 0 and finite");
                }
            }
        }
        if states == 0 || actions == 0 {
            return bad("states", states as f64, "a table needs at least one state and one action");
        }
        Ok(Self { config, table: QTable::new(states, actions, config.init), rng: Rng::new(seed), steps: 0 })
    }

    /// Transitions learned from so far (what the schedules count).
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The parameters.
    pub fn config(&self) -> &QConfig {
        &self.config
    }

    /// Sample an action from a softmax of `values / temperature` (max-subtracted, so no overflow).
    pub fn softmax_sample(rng: &mut Rng, values: &[f64], temperature: f64) -> usize {
        let top = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let weights: Vec<f64> = values.iter().map(|v| ((v - top) / temperature).exp()).collect();
        let total: f64 = weights.iter().sum();
        let mut pick = rng.unit() * total;
        for (a, w) in weights.iter().enumerate() {
            if pick < *w {
                return a;
            }
            pick -= w;
        }
        values.len() - 1
    }
}

impl Learner for QLearner {
    fn name(&self) -> &'static str {
        NAME
    }
    fn shape(&self) -> (usize, usize) {
        (self.table.states, self.table.actions)
    }
    fn select(&mut self, state: usize) -> Result<usize, LearnError> {
        check_bounds(self.shape(), state, None)?;
        Ok(match self.config.exploration {
            Exploration::EpsilonGreedy { epsilon } => {
                if self.rng.chance(epsilon.at(self.steps)) {
                    self.rng.below(self.table.actions as u64) as usize
                } else {
                    self.table.argmax(state)
                }
            }
            Exploration::Boltzmann { temperature } => {
                Self::softmax_sample(&mut self.rng, self.table.row(state), temperature.at(self.steps))
            }
        })
    }
    fn greedy(&self, state: usize) -> Result<usize, LearnError> {
        check_bounds(self.shape(), state, None)?;
        Ok(self.table.argmax(state))
    }
    fn learn(&mut self, t: &Transition) -> Result<(), LearnError> {
        crate::learn::check_transition(self.shape(), t)?;
        let future = if t.terminal { 0.0 } else { self.table.max(t.next_state) };
        let old = self.table.get(t.state, t.action);
        let target = t.reward + self.config.gamma * future;
        self.table.set(t.state, t.action, old + self.config.alpha * (target - old));
        self.steps += 1;
        Ok(())
    }
    fn save(&self) -> Result<serde_json::Value, LearnError> {
        let saved = Saved {
            learner: NAME.into(),
            config: self.config,
            table: self.table.clone(),
            rng: self.rng.state(),
            steps: self.steps,
        };
        saved::encode(NAME, &saved)
    }
    fn load(&mut self, saved: &serde_json::Value) -> Result<(), LearnError> {
        let bad = saved::bad_save(NAME);
        let s: Saved = saved::decode(NAME, saved)?;
        if (s.table.states, s.table.actions) != self.shape() || s.table.values.len() != s.table.states * s.table.actions {
            return Err(bad(format!(
                "its table is {} x {}, this learner's is {} x {}",
                s.table.states,
                s.table.actions,
                self.shape().0,
                self.shape().1
            )));
        }
        self.config = s.config;
        self.table = s.table;
        self.rng = Rng::from_state(s.rng);
        self.steps = s.steps;
        Ok(())
    }
    fn table(&self) -> Option<QTable> {
        Some(self.table.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tether_emulator::world::frozen_lake::FrozenLake;
    use tether_emulator::world::{Env, Observation};

    fn run_frozen_lake(learner: &mut QLearner, lake: &mut FrozenLake, episodes: usize) {
        for _ in 0..episodes {
            let Observation::Discrete(mut s) = lake.reset() else { unreachable!() };
            loop {
                let a = learner.select(s).unwrap();
                let step = lake.step(a).unwrap();
                let next = step.observation.discrete().unwrap();
                learner
                    .learn(&Transition { state: s, action: a, reward: step.reward, next_state: next, terminal: step.terminated })
                    .unwrap();
                s = next;
                if step.terminated || step.truncated {
                    break;
                }
            }
        }
    }

    fn success_rate(learner: &QLearner, lake: &mut FrozenLake, episodes: usize) -> f64 {
        let mut wins = 0;
        for _ in 0..episodes {
            let mut s = lake.reset().discrete().unwrap();
            loop {
                let step = lake.step(learner.greedy(s).unwrap()).unwrap();
                s = step.observation.discrete().unwrap();
                if step.terminated || step.truncated {
                    wins += usize::from(step.reward > 0.0);
                    break;
                }
            }
        }
        wins as f64 / episodes as f64
    }

    #[test]
    fn learns_the_not_slippery_lake_and_resumes_exactly() {
        let config = QConfig {
            alpha: 0.5,
            gamma: 0.95,
            init: 0.0,
            exploration: Exploration::EpsilonGreedy { epsilon: Schedule::Linear { start: 1.0, end: 0.05, steps: 20_000 } },
        };
        let mut learner = QLearner::new(16, 4, config, 1).unwrap();
        let mut lake = FrozenLake::new(false, 1);
        run_frozen_lake(&mut learner, &mut lake, 3000);
        assert_eq!(success_rate(&learner, &mut lake, 10), 1.0);

        // Save, continue both the original and a reloaded copy: identical tables.
        let saved = learner.save().unwrap();
        let mut copy = QLearner::new(16, 4, QConfig::default(), 99).unwrap();
        copy.load(&saved).unwrap();
        let (mut lake_a, mut lake_b) = (FrozenLake::new(false, 5), FrozenLake::new(false, 5));
        run_frozen_lake(&mut learner, &mut lake_a, 20);
        run_frozen_lake(&mut copy, &mut lake_b, 20);
        assert_eq!(learner.table(), copy.table());
    }

    #[test]
    fn boltzmann_learns_the_slippery_lake_well_above_chance() {
        let config = QConfig {
            alpha: 0.1,
            gamma: 0.99,
            init: 0.0,
            exploration: Exploration::Boltzmann { temperature: Schedule::Exponential { start: 1.0, end: 0.01, rate: 0.9995 } },
        };
        let mut learner = QLearner::new(16, 4, config, 7).unwrap();
        let mut lake = FrozenLake::new(true, 7);
        run_frozen_lake(&mut learner, &mut lake, 5000);
        // A random policy reaches the goal about 1.5 % of the time; the best policy 74 %.
        let rate = success_rate(&learner, &mut lake, 1000);
        assert!(rate > 0.5, "success rate {rate}");
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(matches!(
            QLearner::new(4, 2, QConfig { alpha: 0.0, ..QConfig::default() }, 0),
            Err(LearnError::BadParameter { name: "alpha", .. })
        ));
        let mut l = QLearner::new(4, 2, QConfig::default(), 0).unwrap();
        assert!(matches!(l.select(4), Err(LearnError::BadState { .. })));
        let t = Transition { state: 0, action: 2, reward: 0.0, next_state: 1, terminal: false };
        assert!(matches!(l.learn(&t), Err(LearnError::BadAction { .. })));
        assert!(matches!(l.load(&serde_json::json!({"learner": "x"})), Err(LearnError::BadSave { .. })));
        let other = QLearner::new(5, 2, QConfig::default(), 0).unwrap().save().unwrap();
        assert!(matches!(l.load(&other), Err(LearnError::BadSave { .. })));
    }
}
