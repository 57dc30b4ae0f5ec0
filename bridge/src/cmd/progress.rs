//! The progress bar of long runs (indicatif): episodes against the budget, steps per second, the recent
//! reward. Hidden when stdout is not a terminal or with --quiet.
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};
use tether_bridge::experiment::monitor::{Monitor, Progress};

/// Redraws per second at most (the message is rebuilt only this often).
const REFRESH: Duration = Duration::from_millis(100);

/// A progress bar over a run.
#[derive(Debug)]
pub struct Bar {
    bar: ProgressBar,
    started: Instant,
    steps_at_start: u64,
    last_message: Option<Instant>,
}

impl Bar {
    /// A bar, hidden when `quiet` or when stdout is not a terminal.
    pub fn new(quiet: bool) -> Self {
        let bar = ProgressBar::hidden();
        if !quiet && std::io::stdout().is_terminal() {
            bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        Self {
            bar,
            started: Instant::now(),
            steps_at_start: 0,
            last_message: None,
        }
    }

    fn message(&mut self, at: &Progress, force: bool) {
        let now = Instant::now();
        if !force && self.last_message.is_some_and(|t| now - t < REFRESH) {
            return;
        }
        self.last_message = Some(now);
        let secs = (now - self.started).as_secs_f64().max(1e-9);
        let rate = (at.steps - self.steps_at_start) as f64 / secs;
        let last = at
            .last_return
            .map_or("-".to_string(), |r| format!("{r:.2}"));
        self.bar.set_message(format!(
            "{} steps, {rate:.0} steps/s, return {last} (mean {:.3}), success {:.3}",
            at.steps, at.mean_return, at.success_rate
        ));
    }
}

impl Monitor for Bar {
    fn start(&mut self, at: &Progress) {
        let (len, unit) = match (at.budget.episodes, at.budget.steps) {
            (Some(e), _) => (e, "episodes"),
            (None, Some(s)) => (s, "steps"),
            (None, None) => (0, "episodes"),
        };
        let template = format!("{{elapsed_precise}} [{{bar:30}}] {{pos}}/{{len}} {unit}  {{msg}}");
        if let Ok(style) = ProgressStyle::with_template(&template) {
            self.bar.set_style(style.progress_chars("=> "));
        }
        self.bar.set_length(len);
        self.bar.set_position(if unit == "steps" {
            at.steps
        } else {
            at.episodes
        });
        (self.started, self.steps_at_start) = (Instant::now(), at.steps);
        self.message(at, true);
    }
    fn episode(&mut self, at: &Progress) {
        let by_steps = at.budget.episodes.is_none();
        self.bar
            .set_position(if by_steps { at.steps } else { at.episodes });
        self.message(at, false);
    }
    fn finish(&mut self, at: &Progress) {
        self.message(at, true);
        self.bar.finish_and_clear();
    }
    fn phase(&mut self, name: &str) {
        self.bar.set_message(name.to_string());
    }
}
