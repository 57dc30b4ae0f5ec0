//! The direct interface: a world stepped by a learner's action, with no MCU in between.

/// One possible outcome of an action in a world with a known model, as Gymnasium's `P[s][a]` lists
/// it: (probability, next state, reward, terminated).
pub type Outcome = (f64, usize, f64, bool);

/// What a world shows after a reset or a step.
#[derive(Debug, Clone, PartialEq)]
pub enum Observation {
    /// A discrete state index in `0..Env::state_count()` (grid worlds, the Gymnasium toy tasks).
    Discrete(usize),
    /// Raw sensor readings (for example IR voltages, servo angles), which a task discretises.
    Sensors(Vec<f64>),
}

impl Observation {
    /// The discrete index, if the observation is one.
    pub fn discrete(&self) -> Option<usize> {
        match self {
            Observation::Discrete(s) => Some(*s),
            Observation::Sensors(_) => None,
        }
    }
}

/// The result of one step.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// What the world shows now.
    pub observation: Observation,
    /// The reward for the step.
    pub reward: f64,
    /// The episode ended in a terminal state (a goal, a hole); the next step needs a reset.
    pub terminated: bool,
    /// The episode was cut by a time limit, not by the world.
    pub truncated: bool,
}

/// A world driven directly by a learner.
pub trait Env: Send + std::fmt::Debug {
    /// A short name for logs and run directories (`frozen-lake-4x4`).
    fn name(&self) -> &'static str;
    /// Number of actions; actions are `0..action_count()`.
    fn action_count(&self) -> usize;
    /// Number of discrete states, for worlds whose observations are [`Observation::Discrete`].
    fn state_count(&self) -> Option<usize>;
    /// Start a new episode. The world's randomness continues its own seeded sequence, so a run of
    /// many episodes is reproducible from the seed it was built with.
    fn reset(&mut self) -> Observation;
    /// Apply `action` (out-of-range actions are an error, never a panic) and advance one step.
    fn step(&mut self, action: usize) -> Result<Step, EnvError>;
    /// What carries over from one episode to the next (the generator's state, counters), for a
    /// checkpoint between episodes: a run resumed from it continues exactly as an unbroken one. `None`
    /// for a world that cannot be saved; runs of it cannot be resumed.
    fn save(&self) -> Option<serde_json::Value> {
        None
    }
    /// The world's own score of the episode so far, beside the return, for runners to report: 004's
    /// e-puck gives its trial's fitness (equations 7-8, `S + Delta`). `None` for worlds without one.
    fn score(&self) -> Option<f64> {
        None
    }
    /// Continue from what [`Env::save`] wrote (between episodes; the next call is a reset).
    fn load(&mut self, saved: &serde_json::Value) -> Result<(), EnvError> {
        let _ = saved;
        Err(EnvError::BadConfig { env: self.name(), reason: "this world cannot be restored from a checkpoint".into() })
    }
}

/// The checkpoint of a world whose only state between episodes is its generator (a reset puts the
/// rest back where it starts): `{"world": NAME, "rng": STATE}`.
pub fn rng_checkpoint(world: &str, rng: &crate::rng::Rng) -> serde_json::Value {
    serde_json::json!({ "world": world, "rng": rng.state() })
}

/// The generator of a checkpoint [`rng_checkpoint`] wrote for `world`; another world's, or a damaged
/// one, is an error.
pub fn rng_from_checkpoint(world: &'static str, saved: &serde_json::Value) -> Result<crate::rng::Rng, EnvError> {
    let bad = |reason: &str| EnvError::BadConfig { env: world, reason: reason.into() };
    if saved.get("world").and_then(|w| w.as_str()) != Some(world) {
        return Err(bad("the checkpoint is of another world (or of this one with other parameters)"));
    }
    let state = saved.get("rng").and_then(|r| r.as_u64()).ok_or_else(|| bad("the checkpoint has no generator state"))?;
    Ok(crate::rng::Rng::from_state(state))
}

/// What a direct world refuses.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum EnvError {
    /// An action outside `0..action_count()`.
    #[error("action {action} is out of range: {env} has actions 0..{count}")]
    BadAction {
        /// The world.
        env: &'static str,
        /// Action given.
        action: usize,
        /// Number of actions.
        count: usize,
    },
    /// A step after the episode ended without a reset in between.
    #[error("{env}: the episode has ended; call reset before stepping again")]
    EpisodeOver {
        /// The world.
        env: &'static str,
    },
    /// The device behind a world (an emulated board over its link) failed to answer as it should.
    #[error("{env}: the device failed: {reason}")]
    Device {
        /// The world.
        env: &'static str,
        /// What went wrong.
        reason: String,
    },
    /// The reward source a world's reward comes from (the camera pipeline) gave none for a step: the run
    /// stops rather than learn from a guessed reward.
    #[error("{env}: no reward for the step: {reason}")]
    Reward {
        /// The world.
        env: &'static str,
        /// What the source said.
        reason: String,
    },
    /// A world configuration that cannot be built.
    #[error("{env}: {reason}")]
    BadConfig {
        /// The world.
        env: &'static str,
        /// What is wrong and what to do.
        reason: String,
    },
}
