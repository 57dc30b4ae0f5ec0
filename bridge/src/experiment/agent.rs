//! What the direct runner drives: a tabular [`Learner`] over discrete states or a [`FeatureLearner`]
//! over vectors, behind one type, so learning ([`super::direct`]) and evaluation ([`super::eval`]) are
//! one loop for both. A feature learner in a world of discrete states sees them one-hot.

use super::error::ExperimentError;
use crate::learn::{FeatureLearner, FeatureTransition, Learner, QTable, Rules, Transition};
use std::borrow::Cow;
use std::fmt;
use std::path::Path;
use tether_emulator::world::{Env, Observation};

/// What a world shows a learner, as the registry builds learners for it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input {
    /// Discrete states `0..n`.
    States(usize),
    /// Vectors of `n` sensor readings.
    Features(usize),
}

impl Input {
    /// The input of `env`: its discrete states, or the width of the observation `first` (one reset's).
    pub fn of(env: &dyn Env, first: &Observation) -> Self {
        match (env.state_count(), first) {
            (Some(n), _) => Input::States(n),
            (None, Observation::Sensors(v)) => Input::Features(v.len()),
            (None, Observation::Discrete(_)) => Input::States(0),
        }
    }
}

/// A learner of either kind.
#[derive(Debug)]
pub enum Agent {
    /// A tabular learner: observations must be discrete.
    Tabular(Box<dyn Learner>),
    /// A learner over vectors; `one_hot: Some(n)` turns discrete states `0..n` into one-hot vectors.
    Features {
        /// The learner.
        learner: Box<dyn FeatureLearner>,
        /// Number of discrete states to one-hot encode, for a world of discrete states.
        one_hot: Option<usize>,
    },
}

fn not_discrete() -> ExperimentError {
    ExperimentError::Unsupported {
        kind: "direct",
        reason: "the world gives sensor readings; a tabular learner needs discrete states (use a network \
                 learner such as ddqn, or a world that discretises them)"
            .into(),
    }
}

impl Agent {
    /// The learner's name.
    pub fn name(&self) -> &'static str {
        match self {
            Agent::Tabular(l) => l.name(),
            Agent::Features { learner, .. } => learner.name(),
        }
    }

    /// The tabular learner, if this is one.
    pub fn tabular(&self) -> Option<&dyn Learner> {
        match self {
            Agent::Tabular(l) => Some(l.as_ref()),
            Agent::Features { .. } => None,
        }
    }

    fn state(obs: &Observation) -> Result<usize, ExperimentError> {
        obs.discrete().ok_or_else(not_discrete)
    }

    fn features<'a>(
        one_hot: Option<usize>,
        obs: &'a Observation,
    ) -> Result<Cow<'a, [f64]>, ExperimentError> {
        match (obs, one_hot) {
            (Observation::Sensors(v), _) => Ok(Cow::Borrowed(v)),
            (Observation::Discrete(s), Some(n)) if *s < n => {
                let mut v = vec![0.0; n];
                v[*s] = 1.0;
                Ok(Cow::Owned(v))
            }
            (Observation::Discrete(s), _) => {
                Err(ExperimentError::Learn(crate::learn::LearnError::BadState {
                    state: *s,
                    states: one_hot.unwrap_or(0),
                }))
            }
        }
    }

    /// The action to take on `obs` while learning.
    pub fn select(&mut self, obs: &Observation) -> Result<usize, ExperimentError> {
        Ok(match self {
            Agent::Tabular(l) => l.select(Self::state(obs)?)?,
            Agent::Features { learner, one_hot } => {
                learner.select(&Self::features(*one_hot, obs)?)?
            }
        })
    }

    /// The action to take on `obs` when exploiting what was learned (a test phase).
    pub fn exploit(&mut self, obs: &Observation) -> Result<usize, ExperimentError> {
        Ok(match self {
            Agent::Tabular(l) => l.exploit(Self::state(obs)?)?,
            Agent::Features { learner, one_hot } => {
                learner.greedy(&Self::features(*one_hot, obs)?)?
            }
        })
    }

    /// Learn from one step.
    pub fn learn(
        &mut self,
        obs: &Observation,
        action: usize,
        reward: f64,
        next: &Observation,
        terminal: bool,
    ) -> Result<(), ExperimentError> {
        match self {
            Agent::Tabular(l) => {
                let t = Transition {
                    state: Self::state(obs)?,
                    action,
                    reward,
                    next_state: Self::state(next)?,
                    terminal,
                };
                l.learn(&t)?;
            }
            Agent::Features { learner, one_hot } => {
                let (o, n) = (
                    Self::features(*one_hot, obs)?,
                    Self::features(*one_hot, next)?,
                );
                let t = FeatureTransition {
                    observation: &o,
                    action,
                    reward,
                    next_observation: &n,
                    terminal,
                };
                learner.learn(&t)?;
            }
        }
        Ok(())
    }

    /// `action` was taken on `obs` without learning (an evaluation step).
    pub fn advance(&mut self, obs: &Observation, action: usize) -> Result<(), ExperimentError> {
        if let Agent::Tabular(l) = self {
            l.advance(Self::state(obs)?, action)?;
        }
        Ok(())
    }

    /// The episode ended.
    pub fn end_episode(&mut self) -> Result<(), ExperimentError> {
        match self {
            Agent::Tabular(l) => l.end_episode()?,
            Agent::Features { learner, .. } => learner.end_episode()?,
        }
        Ok(())
    }

    /// What a checkpoint keeps; a feature learner writes its bulky state into `dir` beside it.
    pub fn save(&self, dir: &Path) -> Result<serde_json::Value, ExperimentError> {
        Ok(match self {
            Agent::Tabular(l) => l.save()?,
            Agent::Features { learner, .. } => learner.save(dir)?,
        })
    }

    /// Continue from what [`Agent::save`] kept (and wrote into `dir`).
    pub fn load(&mut self, dir: &Path, saved: &serde_json::Value) -> Result<(), ExperimentError> {
        match self {
            Agent::Tabular(l) => l.load(saved)?,
            Agent::Features { learner, .. } => learner.load(dir, saved)?,
        }
        Ok(())
    }

    /// The values as a table, for learners that have one.
    pub fn table(&self) -> Option<QTable> {
        self.tabular().and_then(|l| l.table())
    }

    /// What the learner learned, as readable rules, for learners that write them (relational Q).
    pub fn rules(&self) -> Option<Rules> {
        self.tabular().and_then(|l| l.rules())
    }
}

/// An observation as steps.csv writes it: the state, or the readings separated by `;`.
#[derive(Debug, Clone, Copy)]
pub struct Label<'a>(pub &'a Observation);

impl fmt::Display for Label<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Observation::Discrete(s) => write!(f, "{s}"),
            Observation::Sensors(v) => {
                for (i, x) in v.iter().enumerate() {
                    if i > 0 {
                        f.write_str(";")?;
                    }
                    write!(f, "{x}")?;
                }
                Ok(())
            }
        }
    }
}
