//! The names an experiment file may give its world and its learner, and how each is built.
//!
//! A world or learner joins with a parameter type (its `[world]` / `[learner]` table less `name`,
//! `#[serde(deny_unknown_fields)]`, defaults with `#[serde(default)]`) that implements [`WorldSpec`] or
//! [`LearnerSpec`], and one line in [`super::worlds::WORLDS`] or [`super::learners::LEARNERS`]:
//!
//! ```text
//! WorldEntry::of::<TaxiSpec>(),
//! ```
//!
//! The entry parses the parameters with the file's spans intact, so a wrong key or value is reported at
//! its line, and writes them back with every default filled in for the run's `config.toml`.

use super::agent::{Agent, Input};
use super::error::ExperimentError;
use crate::learn::{LearnError, Learner};
use serde::Serialize;
use serde::de::DeserializeOwned;
use tether_emulator::world::{Env, EnvError};
use toml::de::ValueDeserializer;

/// A world's parameters, as its `[world]` table gives them.
pub trait WorldSpec: Serialize + DeserializeOwned {
    /// The name the file gives (`frozen-lake`).
    const NAME: &'static str;
    /// One line for `tether train --list`.
    const ABOUT: &'static str;
    /// The world, its randomness seeded by `seed`.
    fn build(&self, seed: u64) -> Result<Box<dyn Env>, EnvError>;
}

/// A learner's parameters, as its `[learner]` table gives them.
pub trait LearnerSpec: Serialize + DeserializeOwned {
    /// The name the file gives (`q-learning`).
    const NAME: &'static str;
    /// One line for `tether train --list`.
    const ABOUT: &'static str;
    /// The tabular learner for a world of `states` x `actions`, its randomness seeded by `seed`. Learners
    /// over feature vectors leave it out and give [`LearnerSpec::build_agent`] instead.
    fn build(
        &self,
        states: usize,
        actions: usize,
        seed: u64,
    ) -> Result<Box<dyn Learner>, LearnError> {
        let _ = (states, actions, seed);
        Err(LearnError::BadParameter {
            name: "name",
            value: 0.0,
            why: "this learner takes feature vectors, not discrete states",
        })
    }

    /// The learner for a world whose observations are `input`, with `actions` actions. By default a
    /// tabular learner ([`LearnerSpec::build`]), which a world of sensor readings cannot feed.
    fn build_agent(&self, input: Input, actions: usize, seed: u64) -> Result<Agent, ExperimentError> {
        match input {
            Input::States(states) => Ok(Agent::Tabular(self.build(states, actions, seed)?)),
            Input::Features(_) => Err(ExperimentError::Unsupported {
                kind: "direct",
                reason: format!(
                    "learner {} is tabular and the world gives sensor readings: use a network learner \
                     (ddqn) or a world that discretises them",
                    Self::NAME
                ),
            }),
        }
    }
}

/// Parse the table (spans intact) into the spec, and write it back with the defaults filled in.
type Resolve = fn(ValueDeserializer<'_>) -> Result<toml::Table, toml::de::Error>;

/// Build a world from resolved parameters and a seed.
type BuildWorld = fn(&toml::Table, u64) -> Result<Box<dyn Env>, ExperimentError>;
/// Build a learner from resolved parameters, the world's input and actions, and a seed.
type BuildLearner = fn(&toml::Table, Input, usize, u64) -> Result<Agent, ExperimentError>;

/// A registered world.
#[derive(Debug, Clone, Copy)]
pub struct WorldEntry {
    /// The name the file gives.
    pub name: &'static str,
    /// One line on what it is.
    pub about: &'static str,
    resolve: Resolve,
    build: BuildWorld,
}

/// A registered learner.
#[derive(Debug, Clone, Copy)]
pub struct LearnerEntry {
    /// The name the file gives.
    pub name: &'static str,
    /// One line on what it is.
    pub about: &'static str,
    resolve: Resolve,
    build: BuildLearner,
}

fn resolve<S: Serialize + DeserializeOwned>(
    de: ValueDeserializer<'_>,
) -> Result<toml::Table, toml::de::Error> {
    let spec = S::deserialize(de)?;
    toml::Table::try_from(&spec)
        .map_err(|e| <toml::de::Error as serde::de::Error>::custom(e.to_string()))
}

fn typed<S: DeserializeOwned>(
    what: &'static str,
    name: &str,
    params: &toml::Table,
) -> Result<S, ExperimentError> {
    toml::Value::Table(params.clone())
        .try_into()
        .map_err(|e: toml::de::Error| ExperimentError::BadParams {
            what,
            name: name.to_string(),
            message: e.message().to_string(),
        })
}

fn build_world<S: WorldSpec>(
    params: &toml::Table,
    seed: u64,
) -> Result<Box<dyn Env>, ExperimentError> {
    Ok(typed::<S>("world", S::NAME, params)?.build(seed)?)
}

fn build_learner<S: LearnerSpec>(
    params: &toml::Table,
    input: Input,
    actions: usize,
    seed: u64,
) -> Result<Agent, ExperimentError> {
    typed::<S>("learner", S::NAME, params)?.build_agent(input, actions, seed)
}

impl WorldEntry {
    /// The entry of a world whose parameters are `S`.
    pub const fn of<S: WorldSpec>() -> Self {
        Self {
            name: S::NAME,
            about: S::ABOUT,
            resolve: resolve::<S>,
            build: build_world::<S>,
        }
    }

    /// Parse the `[world]` table (less `name`) and fill in the defaults.
    pub fn resolve(&self, table: ValueDeserializer<'_>) -> Result<toml::Table, toml::de::Error> {
        (self.resolve)(table)
    }

    /// Build the world from resolved parameters.
    pub fn build(&self, params: &toml::Table, seed: u64) -> Result<Box<dyn Env>, ExperimentError> {
        (self.build)(params, seed)
    }
}

impl LearnerEntry {
    /// The entry of a learner whose parameters are `S`.
    pub const fn of<S: LearnerSpec>() -> Self {
        Self {
            name: S::NAME,
            about: S::ABOUT,
            resolve: resolve::<S>,
            build: build_learner::<S>,
        }
    }

    /// Parse the `[learner]` table (less `name`) and fill in the defaults.
    pub fn resolve(&self, table: ValueDeserializer<'_>) -> Result<toml::Table, toml::de::Error> {
        (self.resolve)(table)
    }

    /// Build the learner from resolved parameters for a world of `input` and `actions`.
    pub fn build_agent(
        &self,
        params: &toml::Table,
        input: Input,
        actions: usize,
        seed: u64,
    ) -> Result<Agent, ExperimentError> {
        (self.build)(params, input, actions, seed)
    }

    /// Build a tabular learner from resolved parameters for a `states` x `actions` world (a learner
    /// over feature vectors is refused: use [`LearnerEntry::build_agent`]).
    pub fn build(
        &self,
        params: &toml::Table,
        states: usize,
        actions: usize,
        seed: u64,
    ) -> Result<Box<dyn Learner>, ExperimentError> {
        match self.build_agent(params, Input::States(states), actions, seed)? {
            Agent::Tabular(learner) => Ok(learner),
            Agent::Features { .. } => Err(ExperimentError::Unsupported {
                kind: "direct",
                reason: format!("learner {} takes feature vectors, not a table of states", self.name),
            }),
        }
    }
}

/// The registered world called `name`.
pub fn world(name: &str) -> Option<&'static WorldEntry> {
    super::worlds::WORLDS.iter().find(|e| e.name == name)
}

/// The registered learner called `name`.
pub fn learner(name: &str) -> Option<&'static LearnerEntry> {
    super::learners::LEARNERS.iter().find(|e| e.name == name)
}

/// The registered worlds' names, for messages.
pub fn world_names() -> String {
    names(super::worlds::WORLDS.iter().map(|e| e.name))
}

/// The registered learners' names, for messages.
pub fn learner_names() -> String {
    names(super::learners::LEARNERS.iter().map(|e| e.name))
}

fn names<'a>(names: impl Iterator<Item = &'a str>) -> String {
    names
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}
