//! The experiment file's sections as types: what `config.toml` in a run directory holds, every default
//! filled in. The world's and the learner's own parameters are not typed here: each registered world and
//! learner parses its own (see [`super::registry`]), and they are kept as TOML tables.

use super::error::ExperimentError;
use serde::{Deserialize, Serialize};

/// Episodes of the greedy evaluation phase when the file names none.
pub const DEFAULT_EVAL_EPISODES: u64 = 1000;
/// Episodes in the moving averages of the learning curve and the train figures of the summary.
pub const DEFAULT_WINDOW: usize = 100;
/// Episodes between two checkpoints.
pub const DEFAULT_CHECKPOINT_EVERY: u64 = 1000;

/// How an experiment runs: the extension point for new kinds of runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// The learner on the host drives a world directly (an [`tether_emulator::world::Env`]), no MCU in
    /// between: episodes, fast sweeps.
    #[default]
    Direct,
    /// The learner runs on the (emulated or real) microcontroller named in `[device]`; the host supervises
    /// it over the protocol: `LearnStart`, emulated minutes of learning with `RewardStats` read each
    /// minute, then `LearnStop` and the test phase. Budget and evaluation are in emulated minutes.
    OnDevice,
}

impl Kind {
    /// The name as written in the file.
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Direct => "direct",
            Kind::OnDevice => "on-device",
        }
    }
}

/// A registered world or learner and its parameters, every default filled in.
#[derive(Debug, Clone, PartialEq)]
pub struct Choice {
    /// The registered name (`frozen-lake`, `q-learning`).
    pub name: String,
    /// Its parameters as the entry resolved them (the `[world]` / `[learner]` table less `name`).
    pub params: toml::Table,
}

/// When the learning phase ends: the first limit reached. At least one is set.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Budget {
    /// Steps (actions taken) in all.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<u64>,
    /// Episodes ended (by the world or its time limit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub episodes: Option<u64>,
    /// Emulated minutes (kinds with emulated time only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub minutes: Option<f64>,
}

/// The evaluation (test) phase after learning.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Eval {
    /// Episodes of the phase (direct kinds); 0 skips it.
    #[serde(default = "default_eval_episodes")]
    pub episodes: u64,
    /// Emulated minutes of the phase (kinds with emulated time).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub minutes: Option<f64>,
    /// Act on the learned policy without exploring (the papers' test phase); false keeps the learning
    /// policy's exploration, without learning.
    #[serde(default = "yes")]
    pub greedy: bool,
}

impl Default for Eval {
    fn default() -> Self {
        Self {
            episodes: DEFAULT_EVAL_EPISODES,
            minutes: None,
            greedy: true,
        }
    }
}

fn default_eval_episodes() -> u64 {
    DEFAULT_EVAL_EPISODES
}
fn yes() -> bool {
    true
}

/// A figure of the summary that a target is stated for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Metric {
    /// Share of evaluation episodes that ended in success (terminated with a positive last reward).
    #[serde(rename = "eval.success_rate")]
    EvalSuccessRate,
    /// Mean return of the evaluation episodes.
    #[serde(rename = "eval.mean_return")]
    EvalMeanReturn,
    /// Success rate over the last `log.window` learning episodes.
    #[serde(rename = "train.success_rate")]
    TrainSuccessRate,
    /// Mean return over the last `log.window` learning episodes.
    #[serde(rename = "train.mean_return")]
    TrainMeanReturn,
}

impl Metric {
    /// The name as written in the file and the summary.
    pub fn as_str(self) -> &'static str {
        match self {
            Metric::EvalSuccessRate => "eval.success_rate",
            Metric::EvalMeanReturn => "eval.mean_return",
            Metric::TrainSuccessRate => "train.success_rate",
            Metric::TrainMeanReturn => "train.mean_return",
        }
    }
}

/// The figure the experiment should reach: a paper's number, a known optimum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Target {
    /// Which figure.
    pub metric: Metric,
    /// Its value in the source.
    pub value: f64,
    /// Where the value comes from (a paper and its figure, a known optimum).
    #[serde(default)]
    pub source: String,
    /// How far below `value` still counts as reached.
    #[serde(default)]
    pub tolerance: f64,
}

/// What the per-step log keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StepLog {
    /// Every step (a line per action).
    #[default]
    All,
    /// The last step of each episode only, for long runs.
    EpisodeEnds,
}

/// What the run directory records, and how often.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Log {
    /// Rows of `steps.csv`.
    #[serde(default)]
    pub steps: StepLog,
    /// Episodes in the moving averages (curve, plots, train figures).
    #[serde(default = "default_window")]
    pub window: usize,
    /// Episodes between checkpoints (`checkpoint.json`, `table.json`).
    #[serde(default = "default_checkpoint_every")]
    pub checkpoint_every: u64,
    /// Draw the PNG plots.
    #[serde(default = "yes")]
    pub plots: bool,
}

impl Default for Log {
    fn default() -> Self {
        Self {
            steps: StepLog::All,
            window: DEFAULT_WINDOW,
            checkpoint_every: DEFAULT_CHECKPOINT_EVERY,
            plots: true,
        }
    }
}

fn default_window() -> usize {
    DEFAULT_WINDOW
}
fn default_checkpoint_every() -> u64 {
    DEFAULT_CHECKPOINT_EVERY
}

/// The microcontroller behind an experiment of kind `on-device` (or a wired world): kept as written for
/// the runners that drive a device.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Device {
    /// The MCU (`atmega328p`, `pic16f877`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mcu: Option<String>,
    /// The firmware image (ELF or Intel HEX), relative to the experiment file's folder or absolute.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image: Option<String>,
    /// `emulated` or a serial port (`/dev/ttyUSB0`, a `/dev/serial/by-id/...` name).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link: Option<String>,
    /// The emulated link's profile (`uart`, `usb-cdc`, `ftdi`, `hc05`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile: Option<String>,
    /// Baud rate of a serial port.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub baud: Option<u32>,
}

/// A sweep stated in the file; `tether sweep`'s `--grid` and `--seeds` add to and override it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Seeds per grid point: the experiment's seed and the ones after it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seeds: Option<u64>,
    /// Parameter (a key as `--set` takes it: `learner.alpha`, `alpha`, `world.slippery`) to the values
    /// it takes.
    #[serde(default)]
    pub grid: toml::Table,
}

/// Every section of the file but `[world]` and `[learner]`, as deserialized.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Names the run directory and the summary.
    pub name: String,
    /// One line on what the experiment shows.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// Seed of everything random in the run (the world, the learner, the evaluation).
    #[serde(default)]
    pub seed: u64,
    /// How it runs.
    #[serde(default)]
    pub kind: Kind,
    /// When learning ends.
    #[serde(default)]
    pub budget: Budget,
    /// The test phase.
    #[serde(default)]
    pub eval: Eval,
    /// What it should reach.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<Target>,
    /// What the run directory records.
    #[serde(default)]
    pub log: Log,
    /// The device, for on-device kinds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub device: Option<Device>,
    /// A sweep of parameters and seeds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepSpec>,
}

/// A whole experiment, resolved: what a run does, and what its `config.toml` says.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment {
    /// Every section but the world and the learner.
    pub body: Body,
    /// The world and its parameters.
    pub world: Choice,
    /// The learner and its parameters.
    pub learner: Choice,
}

impl Experiment {
    /// The experiment as a TOML table in the file's order (top-level keys, `[world]`, `[learner]`,
    /// then the other sections), every default filled in.
    pub fn to_table(&self) -> Result<toml::Table, ExperimentError> {
        let body = toml::Table::try_from(&self.body).map_err(|e| ExperimentError::BadParams {
            what: "experiment",
            name: self.body.name.clone(),
            message: e.to_string(),
        })?;
        let mut out = toml::Table::new();
        let (scalars, tables): (Vec<_>, Vec<_>) =
            body.into_iter().partition(|(_, v)| !v.is_table());
        out.extend(scalars);
        for (section, choice) in [("world", &self.world), ("learner", &self.learner)] {
            let mut t = toml::Table::new();
            t.insert("name".into(), toml::Value::String(choice.name.clone()));
            t.extend(choice.params.clone());
            out.insert(section.into(), toml::Value::Table(t));
        }
        out.extend(tables);
        Ok(out)
    }

    /// The resolved experiment as TOML text (what a run's `config.toml` holds); reading it back gives the
    /// same experiment.
    pub fn to_toml(&self) -> Result<String, ExperimentError> {
        let table = self.to_table()?;
        toml::to_string(&table).map_err(|e| ExperimentError::BadParams {
            what: "experiment",
            name: self.body.name.clone(),
            message: e.to_string(),
        })
    }
}
