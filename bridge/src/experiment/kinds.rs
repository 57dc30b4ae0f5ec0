//! The extension point for kinds of experiments: [`Run`] is what `tether train` drives, and
//! [`create`] / [`resume`] pick the runner from the experiment's [`Kind`].
//!
//! To add a kind: a variant of [`Kind`] (its name in the file), a runner that implements [`Run`] (the
//! `on-device` one: `LearnStart` over the session, emulated minutes of learning with `RewardStatsRead`
//! each minute into the run directory's `minutes.csv` ([`super::minutes::MinuteCurve`] writes its lines
//! and draws `minutes.png`), `LearnStop`, the test phase, `QTableRead` for
//! `table.json`), and its arms in [`create`] and [`resume`].

use super::config::{Experiment, Kind};
use super::direct::DirectRun;
use super::error::ExperimentError;
use super::monitor::Monitor;
use super::summary::Summary;
use super::{load, rundir};
use std::path::Path;

/// A run of any kind, as the command line drives it.
pub trait Run: std::fmt::Debug {
    /// The experiment, resolved.
    fn experiment(&self) -> &Experiment;
    /// Learning has reached its budget.
    fn is_complete(&self) -> bool;
    /// Learn until the budget, or for `pause_after` more episodes at most (then checkpoint); returns
    /// whether learning is complete.
    fn learn(
        &mut self,
        monitor: &mut dyn Monitor,
        pause_after: Option<u64>,
    ) -> Result<bool, ExperimentError>;
    /// The figures so far.
    fn summary(&self) -> Summary;
    /// After learning: the test phase and the reports.
    fn finish(&mut self, monitor: &mut dyn Monitor) -> Result<Summary, ExperimentError>;
}

impl Run for DirectRun {
    fn experiment(&self) -> &Experiment {
        DirectRun::experiment(self)
    }
    fn is_complete(&self) -> bool {
        DirectRun::is_complete(self)
    }
    fn learn(
        &mut self,
        monitor: &mut dyn Monitor,
        pause_after: Option<u64>,
    ) -> Result<bool, ExperimentError> {
        DirectRun::learn(self, monitor, pause_after)
    }
    fn summary(&self) -> Summary {
        DirectRun::summary(self)
    }
    fn finish(&mut self, monitor: &mut dyn Monitor) -> Result<Summary, ExperimentError> {
        DirectRun::finish(self, monitor)
    }
}

/// A fresh run of `exp` into `dir`, by the runner of its kind.
pub fn create(exp: &Experiment, dir: &Path) -> Result<Box<dyn Run>, ExperimentError> {
    match exp.body.kind {
        Kind::Direct => Ok(Box::new(DirectRun::create(exp, dir)?)),
        Kind::OnDevice => Err(on_device_missing()),
    }
}

/// The run in `dir` at its last checkpoint, by the runner of its kind.
pub fn resume(dir: &Path) -> Result<Box<dyn Run>, ExperimentError> {
    let exp = load::load_file(&dir.join(rundir::CONFIG))?;
    match exp.body.kind {
        Kind::Direct => Ok(Box::new(DirectRun::resume(dir)?)),
        Kind::OnDevice => Err(on_device_missing()),
    }
}

fn on_device_missing() -> ExperimentError {
    ExperimentError::Unsupported {
        kind: Kind::OnDevice.as_str(),
        reason: "this build has no on-device runner; it comes with the on-device learner firmware and \
                 its supervision over the session (bridge/src/experiment/kinds.rs says what it does)"
            .into(),
    }
}
