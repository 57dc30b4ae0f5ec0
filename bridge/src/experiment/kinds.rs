//! The extension point for kinds of experiments: [`Run`] is what `tether train` drives, and
//! [`create`] / [`resume`] pick the runner from the experiment's [`Kind`].
//!
//! To add a kind: a variant of [`Kind`] (its name in the file), a runner that implements [`Run`] (as
//! [`DirectRun`] and [`OnDeviceRun`] do), and its arms in [`create`] and [`resume`].

use super::config::{Experiment, Kind};
use super::direct::DirectRun;
use super::on_device::OnDeviceRun;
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

impl Run for OnDeviceRun {
    fn experiment(&self) -> &Experiment {
        OnDeviceRun::experiment(self)
    }
    fn is_complete(&self) -> bool {
        false
    }
    fn learn(&mut self, monitor: &mut dyn Monitor, _pause_after: Option<u64>) -> Result<bool, ExperimentError> {
        // The learning state lives on the chip: there is no host checkpoint to pause at.
        OnDeviceRun::learn(self, monitor)
    }
    fn summary(&self) -> Summary {
        OnDeviceRun::summary(self)
    }
    fn finish(&mut self, monitor: &mut dyn Monitor) -> Result<Summary, ExperimentError> {
        OnDeviceRun::finish(self, monitor)
    }
}

/// A fresh run of `exp` into `dir`, by the runner of its kind.
pub fn create(exp: &Experiment, dir: &Path) -> Result<Box<dyn Run>, ExperimentError> {
    match exp.body.kind {
        Kind::Direct => Ok(Box::new(DirectRun::create(exp, dir)?)),
        Kind::OnDevice => Ok(Box::new(OnDeviceRun::create(exp, dir)?)),
    }
}

/// The run in `dir` at its last checkpoint, by the runner of its kind.
pub fn resume(dir: &Path) -> Result<Box<dyn Run>, ExperimentError> {
    let exp = load::load_file(&dir.join(rundir::CONFIG))?;
    match exp.body.kind {
        Kind::Direct => Ok(Box::new(DirectRun::resume(dir)?)),
        Kind::OnDevice => Err(ExperimentError::Unsupported {
            kind: Kind::OnDevice.as_str(),
            reason: "an on-device run cannot be resumed: its learning state is on the chip, not in a host \
                     checkpoint; start it again (the device's PolicySave / PolicyLoad keep a learned table)"
                .into(),
        }),
    }
}
