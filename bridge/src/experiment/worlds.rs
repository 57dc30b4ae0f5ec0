//! The worlds an experiment file can name in `[world] name = ...`: one line each in [`WORLDS`].

use super::registry::{WorldEntry, WorldSpec};
use serde::{Deserialize, Serialize};
use tether_emulator::world::frozen_lake::FrozenLake;
use tether_emulator::world::{Env, EnvError};

/// Every world a file can name, in the order `tether train --list` shows them.
pub static WORLDS: &[WorldEntry] = &[WorldEntry::of::<FrozenLakeSpec>()];

/// `frozen-lake`: Gymnasium's FrozenLake-v1 on the 4x4 map, 100-step limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrozenLakeSpec {
    /// The ice is slippery (Gymnasium's `is_slippery`, default true): the intended move or either
    /// perpendicular one, a third each.
    #[serde(default = "slippery_default")]
    pub slippery: bool,
}

fn slippery_default() -> bool {
    true
}

impl WorldSpec for FrozenLakeSpec {
    const NAME: &'static str = "frozen-lake";
    const ABOUT: &'static str =
        "Gymnasium FrozenLake-v1 4x4 (16 states, 4 actions); slippery = true | false";
    fn build(&self, seed: u64) -> Result<Box<dyn Env>, EnvError> {
        Ok(Box::new(FrozenLake::new(self.slippery, seed)))
    }
}
