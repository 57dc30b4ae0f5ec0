//! The learners an experiment file can name in `[learner] name = ...`: one line each in [`LEARNERS`].

use super::registry::{LearnerEntry, LearnerSpec};
use crate::learn::compact_q::{CompactQ, CompactQConfig};
use crate::learn::crawler::{CrawlerConfig, CrawlerLearner};
use crate::learn::ddqn::{Ddqn, DdqnConfig};
use super::agent::{Agent, Input};
use super::error::ExperimentError;
use crate::learn::dyna_q::{DynaQ, DynaQConfig};
use crate::learn::episodic_q::{EpisodicQ, EpisodicQConfig};
use crate::learn::pas::{PasConfig, PasLearner};
use crate::learn::q::{QConfig, QLearner};
use crate::learn::qlite::{QLiteConfig, QLiteLearner};
use crate::learn::relational::{RelationalQ, RelationalQConfig};
use crate::learn::{LearnError, Learner};

/// Every learner a file can name, in the order `tether train --list` shows them.
pub static LEARNERS: &[LearnerEntry] = &[
    LearnerEntry::of::<QConfig>(),
    LearnerEntry::of::<QLiteConfig>(),
    LearnerEntry::of::<CompactQConfig>(),
    LearnerEntry::of::<PasConfig>(),
    LearnerEntry::of::<DynaQConfig>(),
    LearnerEntry::of::<CrawlerConfig>(),
    LearnerEntry::of::<EpisodicQConfig>(),
    LearnerEntry::of::<RelationalQConfig>(),
    LearnerEntry::of::<DdqnConfig>(),
];

impl LearnerSpec for RelationalQConfig {
    const NAME: &'static str = "relational-q";
    const ABOUT: &'static str = "relational Q-learning (004): Q-values in a logical decision tree grown by TG, background knowledge in [learner.knowledge], episodic backward updates; the e-puck only";
    fn build(&self, states: usize, actions: usize, seed: u64) -> Result<Box<dyn Learner>, LearnError> {
        Ok(Box::new(RelationalQ::new(states, actions, self.clone(), seed)?))
    }
}

impl LearnerSpec for DdqnConfig {
    const NAME: &'static str = "ddqn";
    const ABOUT: &'static str = "Dueling Double DQN (candle) on sensor readings (one-hot states): hidden, lr, gamma, batch, buffer, \
         learning_starts, train_freq, target (hard period | soft tau), huber_delta, max_grad_norm, epsilon, save_replay, device";
    fn build_agent(&self, input: Input, actions: usize, seed: u64) -> Result<Agent, ExperimentError> {
        let (width, one_hot) = match input {
            Input::States(n) => (n, Some(n)),
            Input::Features(n) => (n, None),
        };
        Ok(Agent::Features { learner: Box::new(Ddqn::new(width, actions, self.clone(), seed)?), one_hot })
    }
}

impl LearnerSpec for EpisodicQConfig {
    const NAME: &'static str = "episodic-q";
    const ABOUT: &'static str =
        "Q-learning updated backwards from each episode's end (004, Figure 3): alpha, gamma, init, exploration, max_buffer";
    fn build(&self, states: usize, actions: usize, seed: u64) -> Result<Box<dyn Learner>, LearnError> {
        Ok(Box::new(EpisodicQ::new(states, actions, *self, seed)?))
    }
}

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

impl LearnerSpec for QLiteConfig {
    const NAME: &'static str = "q-lite";
    const ABOUT: &'static str = "Q-lite (002, eqs 3.1-3.5): its one parameter, alpha in (0, 1]";
    fn build(&self, states: usize, actions: usize, seed: u64) -> Result<Box<dyn Learner>, LearnError> {
        Ok(Box::new(QLiteLearner::new(states, actions, *self, seed)?))
    }
}

impl LearnerSpec for CompactQConfig {
    const NAME: &'static str = "compact-q";
    const ABOUT: &'static str =
        "compact integer Q-learning (000) on the host, bit-identical to the firmware: q_init, q_max, theta_q, v_high...";
    fn build(&self, states: usize, actions: usize, seed: u64) -> Result<Box<dyn Learner>, LearnError> {
        // The firmware's PRNG takes a 32-bit seed (LearnParams.seed).
        Ok(Box::new(CompactQ::new(states, actions, *self, (seed & u64::from(u32::MAX)) as u32)?))
    }
}

impl LearnerSpec for PasConfig {
    const NAME: &'static str = "pas";
    const ABOUT: &'static str =
        "perception-action sequences with generalisation and a world model (001): 8 percepts x 4 actions";
    fn build(&self, states: usize, actions: usize, seed: u64) -> Result<Box<dyn Learner>, LearnError> {
        let learner = PasLearner::new(*self, seed)?;
        check_shape(&learner, states, actions)?;
        Ok(Box::new(learner))
    }
}

impl LearnerSpec for DynaQConfig {
    const NAME: &'static str = "dyna-q";
    const ABOUT: &'static str = "Dyna-Q (Sutton): alpha, gamma, epsilon schedule, planning_steps, history";
    fn build(&self, states: usize, actions: usize, seed: u64) -> Result<Box<dyn Learner>, LearnError> {
        Ok(Box::new(DynaQ::new(states, actions, *self, seed)?))
    }
}

impl LearnerSpec for CrawlerConfig {
    const NAME: &'static str = "crawler";
    const ABOUT: &'static str =
        "the Qbert crawler's learner (003): 4 x 4, learning_actions random then greedy, repeated no-move penalty";
    fn build(&self, states: usize, actions: usize, seed: u64) -> Result<Box<dyn Learner>, LearnError> {
        let learner = CrawlerLearner::new(*self, seed)?;
        check_shape(&learner, states, actions)?;
        Ok(Box::new(learner))
    }
}

/// A learner of a fixed shape must meet a world of that shape.
fn check_shape(learner: &dyn Learner, states: usize, actions: usize) -> Result<(), LearnError> {
    let (s, a) = learner.shape();
    if (s, a) != (states, actions) {
        return Err(LearnError::BadParameter {
            name: "shape",
            value: states as f64,
            why: "this learner has a fixed shape that the world does not have (PAS: 8 x 4, crawler: 4 x 4)",
        });
    }
    Ok(())
}
