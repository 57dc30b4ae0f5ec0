//! The experiment `tether train` runs when given no file, embedded in the binary so a fresh clone runs it
//! from anywhere. To change the default, point both constants at another file under `experiments/`.

/// The default experiment's text.
pub const DEFAULT_EXPERIMENT: &str = include_str!("../../../experiments/alice-compact-q.toml");

/// The name messages give it.
pub const DEFAULT_ORIGIN: &str = "experiments/alice-compact-q.toml (embedded default)";

/// The default experiment, read and checked.
pub fn default_experiment() -> Result<super::Experiment, super::ExperimentError> {
    super::load::load_str(DEFAULT_EXPERIMENT, DEFAULT_ORIGIN)
}

/// experiments/frozen-lake-q.toml: the direct experiment (about a second) the unit tests vary.
#[cfg(test)]
pub(crate) const LAKE_EXPERIMENT: &str = include_str!("../../../experiments/frozen-lake-q.toml");

/// [`LAKE_EXPERIMENT`], read and checked.
#[cfg(test)]
pub(crate) fn lake_experiment() -> Result<super::Experiment, super::ExperimentError> {
    super::load::load_str(LAKE_EXPERIMENT, "experiments/frozen-lake-q.toml")
}
