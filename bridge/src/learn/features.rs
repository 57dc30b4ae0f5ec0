//! Learners over feature vectors ([`FeatureLearner`]): what a network learner (DDQN) sees instead of a
//! discrete state. A world that gives sensor readings ([`tether_emulator::world::Observation::Sensors`])
//! hands them over as they are; a world with discrete states can be fed to one as one-hot vectors.
//!
//! The tabular [`super::Learner`] stays as it is: the experiment runner holds either kind behind
//! [`crate::experiment::agent::Agent`] and drives both with one loop.

use super::LearnError;
use std::path::Path;

/// One step of experience over feature vectors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeatureTransition<'a> {
    /// Observation the action was taken on.
    pub observation: &'a [f64],
    /// Action taken.
    pub action: usize,
    /// Reward received.
    pub reward: f64,
    /// Observation reached.
    pub next_observation: &'a [f64],
    /// The episode ended in a terminal state (no bootstrapping from `next_observation`). A time limit's
    /// cut is not terminal.
    pub terminal: bool,
}

/// The interface of learners whose input is a vector of `inputs` numbers.
pub trait FeatureLearner: Send + std::fmt::Debug {
    /// A short name for logs and run directories (`ddqn`).
    fn name(&self) -> &'static str;
    /// Width of the input vector and number of actions the learner was built for.
    fn shape(&self) -> (usize, usize);
    /// The action to take on `observation` while learning (exploring as the learner's policy says).
    fn select(&mut self, observation: &[f64]) -> Result<usize, LearnError>;
    /// The action the learned policy takes on `observation` (no exploration).
    fn greedy(&mut self, observation: &[f64]) -> Result<usize, LearnError>;
    /// Learn from one transition.
    fn learn(&mut self, t: &FeatureTransition<'_>) -> Result<(), LearnError>;
    /// The episode ended.
    fn end_episode(&mut self) -> Result<(), LearnError> {
        Ok(())
    }
    /// Everything needed to continue later: small state (counters, the generator) in the returned
    /// value, bulky state (networks, optimiser moments, replay buffer) in files it writes into `dir`.
    fn save(&self, dir: &Path) -> Result<serde_json::Value, LearnError>;
    /// Continue from what [`FeatureLearner::save`] wrote into `dir` and returned.
    fn load(&mut self, dir: &Path, saved: &serde_json::Value) -> Result<(), LearnError>;
}

/// Check that an input vector has the width a learner was built for and holds only finite numbers.
pub fn check_input(shape: (usize, usize), observation: &[f64]) -> Result<(), LearnError> {
    if observation.len() != shape.0 {
        return Err(LearnError::BadInput {
            width: observation.len(),
            expected: shape.0,
        });
    }
    if observation.iter().any(|v| !v.is_finite()) {
        return Err(LearnError::BadInput {
            width: observation.len(),
            expected: shape.0,
        });
    }
    Ok(())
}
