//! The figures of a run, against the experiment's target: `summary.json` and the printed summary.

use super::config::{Experiment, Kind, Metric};
use serde::{Deserialize, Serialize};

/// The evaluation phase's figures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EvalFigures {
    /// Episodes run.
    pub episodes: u64,
    /// The learned policy was followed without exploring.
    pub greedy: bool,
    /// Share of episodes that ended in success.
    pub success_rate: f64,
    /// Mean return.
    pub mean_return: f64,
    /// Standard deviation of the returns (population).
    pub std_return: f64,
    /// Mean episode length in steps.
    pub mean_length: f64,
}

/// The learning phase's figures over its last episodes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrainFigures {
    /// Episodes in the window (at most `log.window`).
    pub window: usize,
    /// Mean return over the window.
    pub mean_return: f64,
    /// Success rate over the window.
    pub success_rate: f64,
}

/// The target and how the run did against it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TargetResult {
    /// The figure.
    pub metric: Metric,
    /// The source's value.
    pub value: f64,
    /// Where it comes from.
    pub source: String,
    /// How far below still counts.
    pub tolerance: f64,
    /// This run's value (none when the figure was not measured, e.g. no evaluation phase).
    pub ours: Option<f64>,
    /// `ours >= value - tolerance`.
    pub reached: bool,
}

/// Everything a run reports. Deterministic for a seed (no wall-clock figures), so sweeps merge exactly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The experiment's name.
    pub name: String,
    /// How it ran.
    pub kind: Kind,
    /// Its seed.
    pub seed: u64,
    /// The world's registered name.
    pub world: String,
    /// The learner's registered name.
    pub learner: String,
    /// Learning reached its budget (false for a paused run).
    pub complete: bool,
    /// Steps of learning.
    pub steps: u64,
    /// Episodes of learning.
    pub episodes: u64,
    /// The end of the learning curve.
    pub train: TrainFigures,
    /// The test phase.
    pub eval: Option<EvalFigures>,
    /// The target.
    pub target: Option<TargetResult>,
    /// Lines a runner adds for the reader (the on-device runner's curve against the paper's).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

impl Summary {
    /// The value of `metric` in this run.
    pub fn metric(&self, metric: Metric) -> Option<f64> {
        match metric {
            Metric::EvalSuccessRate => self.eval.map(|e| e.success_rate),
            Metric::EvalMeanReturn => self.eval.map(|e| e.mean_return),
            Metric::TrainSuccessRate => Some(self.train.success_rate),
            Metric::TrainMeanReturn => Some(self.train.mean_return),
        }
    }

    /// Fill in the target's result from the experiment's `[target]`.
    pub fn judge(&mut self, exp: &Experiment) {
        self.target = exp.body.target.as_ref().map(|t| {
            let ours = self.metric(t.metric);
            TargetResult {
                metric: t.metric,
                value: t.value,
                source: t.source.clone(),
                tolerance: t.tolerance,
                ours,
                reached: ours.is_some_and(|v| v >= t.value - t.tolerance),
            }
        });
    }

    /// The summary as printed after a run.
    pub fn report(&self) -> String {
        let paused = if self.complete { "" } else { " (paused: continue with --resume)" };
        let mut out;
        if self.kind == Kind::OnDevice {
            // On a device the record is a reward sum per emulated minute, not episodes.
            out = format!(
                "{}: {} on {} (seed {}), {} minutes of learning ({} learning cycles){paused}\n",
                self.name, self.learner, self.world, self.seed, self.episodes, self.steps
            );
            out += &format!(
                "  learning, last {} minutes: mean reward {:.1} a minute\n",
                self.train.window, self.train.mean_return
            );
            if let Some(e) = self.eval {
                out += &format!(
                    "  test phase, {} minutes exploiting the learned table: mean reward {:.1} a minute (sd {:.1})\n",
                    e.episodes, e.mean_return, e.std_return
                );
            }
        } else {
            out = format!(
                "{}: {} on {} (seed {}), {} episodes, {} steps{paused}\n",
                self.name, self.learner, self.world, self.seed, self.episodes, self.steps
            );
            let t = self.train;
            out += &format!(
                "  learning, last {} episodes: mean return {:.3}, success rate {:.3}\n",
                t.window, t.mean_return, t.success_rate
            );
            if let Some(e) = self.eval {
                out += &format!(
                    "  evaluation, {} {} episodes: success rate {:.3}, mean return {:.3} (sd {:.3}), mean length {:.1}\n",
                    e.episodes,
                    if e.greedy { "greedy" } else { "exploring" },
                    e.success_rate,
                    e.mean_return,
                    e.std_return,
                    e.mean_length
                );
            }
        }
        for note in &self.notes {
            out += &format!("  {note}\n");
        }
        if let Some(t) = &self.target {
            let ours = t
                .ours
                .map_or("not measured".to_string(), |v| format!("{v:.3}"));
            let share = match t.ours {
                Some(v) if t.value != 0.0 => format!(" ({:.0} % of it)", 100.0 * v / t.value),
                _ => String::new(),
            };
            out += &format!(
                "  target {} {:.3}{}: ours {ours}{share}: {}\n",
                t.metric.as_str(),
                t.value,
                if t.source.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", t.source)
                },
                if t.reached { "reached" } else { "not reached" }
            );
        }
        out
    }
}
