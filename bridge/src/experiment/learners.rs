//! The learners an experiment file can name in `[learner] name = ...`: one line each in [`LEARNERS`].

use super::registry::{LearnerEntry, LearnerSpec};
use crate::learn::q::{QConfig, QLearner};
use crate::learn::{LearnError, Learner};

/// Every learner a file can name, in the order `tether train --list` shows them.
pub static LEARNERS: &[LearnerEntry] = &[LearnerEntry::of::<QConfig>()];

impl LearnerSpec for QConfig {
    const NAME: &'static str = "q-learning";
    const ABOUT: &'static str = "float Q-learning: alpha, gamma, init, [learner.exploration] epsilon-greedy or boltzmann schedules";
    fn build(
        &self,
        states: usize,
        actions: usize,
        seed: u64,
    ) -> Result<Box<dyn Learner>, LearnError> {
        Ok(Box::new(QLearner::new(states, actions, *self, seed)?))
    }
}
