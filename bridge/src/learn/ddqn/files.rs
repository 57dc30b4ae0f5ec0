//! The learner's files in a run directory, written at every checkpoint:
//!
//! ```text
//! ddqn-online.safetensors   the online network (trunk.N.weight / .bias, value.*, advantage.*)
//! ddqn-target.safetensors   the target network, same names
//! ddqn-adam.safetensors     Adam's moments m.N / v.N, one pair per parameter in the networks' order
//! ddqn-replay.safetensors   the replay buffer (only with save_replay)
//! ```
//!
//! Each holds `stamp.steps`, the step count it was written at; checkpoint.json's learner entry holds
//! the same count with the counters and the generator, so a resume refuses files of another moment.

use super::agent::Ddqn;
use super::replay::Replay;
use super::tensors::{self, LEARNER, Named, bad_save, stamp, stamp_tensor};
use crate::learn::{FeatureLearner, LearnError, Rng};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The online network's file.
pub const ONLINE: &str = "ddqn-online.safetensors";
/// The target network's file.
pub const TARGET: &str = "ddqn-target.safetensors";
/// The optimiser's file.
pub const ADAM: &str = "ddqn-adam.safetensors";
/// The replay buffer's file.
pub const REPLAY: &str = "ddqn-replay.safetensors";
const STAMP: &str = "stamp.steps";

/// What checkpoint.json keeps of the learner.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Saved {
    learner: String,
    inputs: usize,
    actions: usize,
    hidden: Vec<usize>,
    steps: u64,
    updates: u64,
    adam_t: u64,
    rng: u64,
    refill: u64,
    replay: bool,
}

fn write(mut t: Named, steps: u64, l: &Ddqn, path: &Path) -> Result<(), LearnError> {
    t.insert(STAMP.into(), stamp_tensor(steps, &l.device)?);
    tensors::save(&t, path)
}

/// Write the files into `dir` and return checkpoint.json's entry.
pub fn save(l: &Ddqn, dir: &Path) -> Result<serde_json::Value, LearnError> {
    let (inputs, actions) = l.shape();
    write(l.online.named(), l.steps, l, &dir.join(ONLINE))?;
    write(l.target.named(), l.steps, l, &dir.join(TARGET))?;
    write(l.adam.named(), l.steps, l, &dir.join(ADAM))?;
    if l.config.save_replay {
        write(l.replay.named(&l.device)?, l.steps, l, &dir.join(REPLAY))?;
    }
    let saved = Saved {
        learner: LEARNER.into(),
        inputs,
        actions,
        hidden: l.config.hidden.clone(),
        steps: l.steps,
        updates: l.updates,
        adam_t: l.adam.t,
        rng: l.rng.state(),
        refill: l.refill,
        replay: l.config.save_replay,
    };
    serde_json::to_value(&saved).map_err(|e| bad_save(e.to_string()))
}

fn read(dir: &Path, name: &str, l: &Ddqn, steps: u64) -> Result<Named, LearnError> {
    let t = tensors::load(&dir.join(name), &l.device)?;
    match stamp(&t, STAMP) {
        Some(s) if s == steps => Ok(t),
        other => Err(bad_save(format!(
            "{name} was written at step {other:?}, checkpoint.json at step {steps}: the files do not belong together (start the run again)"
        ))),
    }
}

/// Continue from the files in `dir` and checkpoint.json's entry.
pub fn load(l: &mut Ddqn, dir: &Path, saved: &serde_json::Value) -> Result<(), LearnError> {
    let s: Saved = serde_json::from_value(saved.clone())
        .map_err(|e| bad_save(format!("checkpoint entry: {e}")))?;
    let (inputs, actions) = l.shape();
    if s.learner != LEARNER
        || s.inputs != inputs
        || s.actions != actions
        || s.hidden != l.config.hidden
    {
        return Err(bad_save(format!(
            "the checkpoint is of {} {}x{:?}x{}, this learner is {LEARNER} {inputs}x{:?}x{actions}",
            s.learner, s.inputs, s.hidden, s.actions, l.config.hidden
        )));
    }
    l.online.load_named(&read(dir, ONLINE, l, s.steps)?)?;
    l.target.load_named(&read(dir, TARGET, l, s.steps)?)?;
    let adam = read(dir, ADAM, l, s.steps)?;
    l.adam.load_named(&adam)?;
    l.adam.t = s.adam_t;
    (l.steps, l.updates, l.rng, l.refill) = (s.steps, s.updates, Rng::from_state(s.rng), s.refill);
    if l.config.save_replay && s.replay {
        l.replay = Replay::from_named(inputs, l.config.buffer, &read(dir, REPLAY, l, s.steps)?)?;
    } else {
        // Without its buffer the learner waits until it holds learning_starts transitions again.
        l.replay = Replay::new(inputs, l.config.buffer);
        l.refill = l.config.learning_starts;
    }
    Ok(())
}
