//! Learners on the host: one small interface ([`Learner`]: select an action, learn from a transition,
//! save / load), many algorithms behind it, each taking its parameters from the experiment file.
//!
//! Tabular learners see discrete states (`0..states`); turning a robot's observation into a state is
//! the task's job, not the learner's. Network learners ([`FeatureLearner`], [`ddqn`]) see vectors of
//! sensor readings instead. Every learner owns its own seeded [`Rng`], and its saved state
//! includes that generator, so a run resumed from a checkpoint continues exactly as an unbroken one.

pub mod compact_q;
pub mod crawler;
pub mod ddqn;
pub mod dyna_q;
pub mod episodic_q;
pub mod features;
pub mod pas;
pub mod q;
pub mod qlite;
pub mod relational;
mod saved;
pub mod schedule;
pub mod table;

pub use features::{FeatureLearner, FeatureTransition};
pub use schedule::Schedule;
pub use table::QTable;
pub use tether_emulator::rng::Rng;

/// One step of experience.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition {
    /// State the action was taken in.
    pub state: usize,
    /// Action taken.
    pub action: usize,
    /// Reward received.
    pub reward: f64,
    /// State reached.
    pub next_state: usize,
    /// The episode ended in `next_state` (a terminal state: no bootstrapping from it).
    pub terminal: bool,
}

/// The interface every host-side learner implements.
pub trait Learner: Send + std::fmt::Debug {
    /// A short name for logs and run directories (`q-learning`, `compact-q`).
    fn name(&self) -> &'static str;
    /// Number of states and actions the learner was built for.
    fn shape(&self) -> (usize, usize);
    /// The action to take in `state` while learning (exploring as the learner's policy says).
    fn select(&mut self, state: usize) -> Result<usize, LearnError>;
    /// The action the learned policy takes in `state` (exploiting, no exploration).
    fn greedy(&self, state: usize) -> Result<usize, LearnError>;
    /// The action to take in `state` when exploiting what was learned (a test phase): the greedy one,
    /// unless the learner breaks ties its own way (compact-q chooses by roulette where no single action
    /// is best, as its firmware does). Draws from the learner's generator only in such a case.
    fn exploit(&mut self, state: usize) -> Result<usize, LearnError> {
        self.greedy(state)
    }
    /// Learn from one transition.
    fn learn(&mut self, t: &Transition) -> Result<(), LearnError>;
    /// `action` was taken in `state` without learning from it (an evaluation step, after
    /// [`Learner::greedy`]). Learners whose state is a history of percepts and actions (PAS, Dyna-Q on
    /// sequences) follow the step here; for the others it does nothing.
    fn advance(&mut self, state: usize, action: usize) -> Result<(), LearnError> {
        check_bounds(self.shape(), state, Some(action))
    }
    /// The episode ended (learners that update backwards from an episode's end do it here).
    fn end_episode(&mut self) -> Result<(), LearnError> {
        Ok(())
    }
    /// Everything needed to continue later: values, counters, the generator's state.
    fn save(&self) -> Result<serde_json::Value, LearnError>;
    /// Continue from what [`Learner::save`] wrote; a save of another learner or shape is an error.
    fn load(&mut self, saved: &serde_json::Value) -> Result<(), LearnError>;
    /// The values as a states x actions table, for heat maps and reports (None for learners without
    /// one, such as a network).
    fn table(&self) -> Option<QTable>;
    /// What was learned, written for a reader (a relational learner's tree as rules); None for
    /// learners whose table says it all.
    fn rules(&self) -> Option<Rules> {
        None
    }
}

/// What a learner learned, written for a reader ([`Learner::rules`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rules {
    /// The whole account (a run directory's `rules.txt`).
    pub text: String,
    /// A few lines of it for the run's summary.
    pub summary: Vec<String>,
}

/// What a learner refuses.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LearnError {
    /// A state outside `0..states`.
    #[error("state {state} is out of range: the learner has states 0..{states}")]
    BadState {
        /// State given.
        state: usize,
        /// Number of states.
        states: usize,
    },
    /// An action outside `0..actions`.
    #[error("action {action} is out of range: the learner has actions 0..{actions}")]
    BadAction {
        /// Action given.
        action: usize,
        /// Number of actions.
        actions: usize,
    },
    /// A parameter outside what the algorithm can use.
    #[error("parameter {name} = {value} is invalid: {why}")]
    BadParameter {
        /// The parameter's name as in the experiment file.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The valid range and why.
        why: &'static str,
    },
    /// Background knowledge or a language bias that does not parse or does not fit the vocabulary.
    #[error("background knowledge {text:?}: {reason}")]
    BadKnowledge {
        /// The fact, rule, type or mode (its first 80 characters).
        text: String,
        /// What is wrong with it.
        reason: String,
    },
    /// An input vector of the wrong width, or with a number that is not finite.
    #[error("input of width {width} (or with a non-finite value): the learner takes {expected} finite numbers")]
    BadInput {
        /// Width given.
        width: usize,
        /// Width the learner was built for.
        expected: usize,
    },
    /// The numerical backend (candle) or the files of a network learner failed.
    #[error("{learner}: {reason}")]
    Backend {
        /// This learner's name.
        learner: &'static str,
        /// What failed, and where.
        reason: String,
    },
    /// A saved learner that does not fit this one (another algorithm, another shape, a damaged file).
    #[error("cannot load the saved {learner}: {reason}")]
    BadSave {
        /// This learner's name.
        learner: &'static str,
        /// What did not fit.
        reason: String,
    },
}

/// Check that a transition fits a `(states, actions)` shape (its state, action and next state) and that
/// its reward is finite: what every tabular learner's `learn` checks first.
pub fn check_transition(shape: (usize, usize), t: &Transition) -> Result<(), LearnError> {
    check_bounds(shape, t.state, Some(t.action))?;
    check_bounds(shape, t.next_state, None)?;
    if !t.reward.is_finite() {
        return Err(LearnError::BadParameter { name: "reward", value: t.reward, why: "rewards must be finite" });
    }
    Ok(())
}

/// Check that `state` and `action` fit a `(states, actions)` shape.
pub fn check_bounds(shape: (usize, usize), state: usize, action: Option<usize>) -> Result<(), LearnError> {
    if state >= shape.0 {
        return Err(LearnError::BadState { state, states: shape.0 });
    }
    match action {
        Some(action) if action >= shape.1 => Err(LearnError::BadAction { action, actions: shape.1 }),
        _ => Ok(()),
    }
}
