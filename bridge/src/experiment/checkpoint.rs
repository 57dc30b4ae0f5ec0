//! `checkpoint.json`: what a run needs to continue exactly where it stopped.

use super::error::ExperimentError;
use super::rundir::{self, write_atomic};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Version of the checkpoint format; another is refused.
pub const FORMAT: u32 = 1;

/// A run between two episodes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// [`FORMAT`].
    pub format: u32,
    /// Episodes finished.
    pub episodes: u64,
    /// Steps taken.
    pub steps: u64,
    /// Learning has reached its budget (what is left is the evaluation and the reports).
    pub complete: bool,
    /// [`crate::learn::Learner::save`].
    pub learner: serde_json::Value,
    /// [`tether_emulator::world::Env::save`] (none for a world that cannot be saved).
    pub world: Option<serde_json::Value>,
    /// Length in bytes of `steps.csv` at this point.
    pub steps_csv: u64,
    /// Length in bytes of `curve.csv` at this point.
    pub curve_csv: u64,
}

impl Checkpoint {
    /// Write it into `dir`, atomically.
    pub fn write(&self, dir: &Path) -> Result<(), ExperimentError> {
        let text =
            serde_json::to_vec(self).map_err(|e| ExperimentError::run_dir(dir, e.to_string()))?;
        write_atomic(&dir.join(rundir::CHECKPOINT), &text)
    }

    /// Read it from `dir`.
    pub fn read(dir: &Path) -> Result<Self, ExperimentError> {
        let path = dir.join(rundir::CHECKPOINT);
        if !path.exists() {
            return Err(ExperimentError::run_dir(
                dir,
                "no checkpoint.json: the run stopped before its first checkpoint (start it again), or this is not a run directory",
            ));
        }
        let text = std::fs::read(&path).map_err(ExperimentError::io("reading", &path))?;
        let c: Self = serde_json::from_slice(&text).map_err(|e| {
            ExperimentError::run_dir(
                dir,
                format!("checkpoint.json is damaged ({e}): start the run again with another --out"),
            )
        })?;
        if c.format != FORMAT {
            return Err(ExperimentError::run_dir(
                dir,
                format!(
                    "checkpoint format {} (this tether reads {FORMAT})",
                    c.format
                ),
            ));
        }
        Ok(c)
    }
}
