//! What can go wrong with an experiment: its file, its run directory, its run.

use crate::learn::LearnError;
use std::path::PathBuf;
use tether_emulator::world::EnvError;

/// Where in an experiment file something is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file (or `<embedded default>`, or the file with the overrides applied).
    pub file: String,
    /// Line, from 1.
    pub line: usize,
    /// Column, from 1.
    pub column: usize,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.column)
    }
}

/// An error of the experiment subsystem.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExperimentError {
    /// The experiment file is not valid: bad TOML, an unknown or missing key, a wrong type or value.
    #[error("{at}: {}{message}\n  {hint}", key.as_ref().map(|k| format!("key `{k}`: ")).unwrap_or_default())]
    Invalid {
        /// Where.
        at: Location,
        /// The key (dotted path from the top of the file), when one is to blame.
        key: Option<String>,
        /// What is wrong.
        message: String,
        /// What to do about it.
        hint: String,
    },
    /// Resolved parameters that a world or learner no longer accepts (a `config.toml` edited by hand).
    #[error("the parameters of {what} `{name}`: {message}")]
    BadParams {
        /// `world` or `learner`.
        what: &'static str,
        /// The registered name.
        name: String,
        /// What is wrong.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{what} {}: {source}", path.display())]
    Io {
        /// What was being done (`reading`, `writing the checkpoint`).
        what: &'static str,
        /// The file.
        path: PathBuf,
        /// The system's error.
        source: std::io::Error,
    },
    /// A run directory that cannot be resumed or evaluated (no checkpoint, a damaged file).
    #[error("run directory {}: {reason}", dir.display())]
    RunDir {
        /// The directory.
        dir: PathBuf,
        /// What is wrong and what to do.
        reason: String,
    },
    /// A `--set` / `--grid` argument or a `[sweep]` table that cannot be applied.
    #[error("{arg}: {reason}")]
    BadOverride {
        /// The argument as given.
        arg: String,
        /// What is wrong and what to do.
        reason: String,
    },
    /// Sweep summaries that do not merge (different sweeps, overlapping or missing cells).
    #[error("merging sweep summaries: {reason}")]
    Merge {
        /// What is wrong.
        reason: String,
    },
    /// The device of an on-device run failed or does not fit the experiment (the link, its handshake,
    /// its firmware, a reply).
    #[error("the device: {reason}")]
    Device {
        /// What happened, and what to do.
        reason: String,
    },
    /// The experiment's kind has no runner in this build.
    #[error("experiments of kind `{kind}` cannot run yet: {reason}")]
    Unsupported {
        /// The kind.
        kind: &'static str,
        /// What is missing.
        reason: String,
    },
    /// The learner refused something (a parameter, a state from the world).
    #[error(transparent)]
    Learn(#[from] LearnError),
    /// The world refused something.
    #[error(transparent)]
    Env(#[from] EnvError),
    /// A plot could not be drawn.
    #[error("drawing {}: {reason}", path.display())]
    Plot {
        /// The PNG file.
        path: PathBuf,
        /// The plotting library's error.
        reason: String,
    },
}

impl ExperimentError {
    /// An I/O error with what was being done and to which file.
    pub fn io(what: &'static str, path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| ExperimentError::Io { what, path, source }
    }

    /// A run directory problem.
    pub fn run_dir(dir: impl Into<PathBuf>, reason: impl Into<String>) -> Self {
        ExperimentError::RunDir {
            dir: dir.into(),
            reason: reason.into(),
        }
    }
}
