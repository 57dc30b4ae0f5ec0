//! The evaluation phase: the learned policy run for a number of episodes without learning.

use super::error::ExperimentError;
use super::rundir::CsvLog;
use super::summary::EvalFigures;
use super::agent::Agent;
use tether_emulator::world::Env;

/// Steps after which an episode is cut as if by a time limit, for worlds that have none: a greedy
/// policy that walks into a corner must not run forever.
pub const EPISODE_STEP_CAP: u64 = 1_000_000;

/// Run `episodes` episodes of the learned policy (`greedy`: without exploring; else the learning
/// policy, still without learning), logging each to `log`.
pub fn evaluate(
    env: &mut dyn Env,
    learner: &mut Agent,
    episodes: u64,
    greedy: bool,
    mut log: Option<&mut CsvLog>,
) -> Result<EvalFigures, ExperimentError> {
    let mut stats = Stats::default();
    for episode in 1..=episodes {
        let mut obs = env.reset();
        let (mut length, mut ret) = (0u64, 0.0);
        let success = loop {
            let action = if greedy {
                learner.exploit(&obs)?
            } else {
                learner.select(&obs)?
            };
            let step = env.step(action)?;
            // No learning here, but learners whose state is a history (PAS) follow the step.
            learner.advance(&obs, action)?;
            length += 1;
            ret += step.reward;
            let end = step.terminated || step.truncated || length >= EPISODE_STEP_CAP;
            let success = step.terminated && step.reward > 0.0;
            obs = step.observation;
            if end {
                break success;
            }
        };
        learner.end_episode()?;
        if let Some(log) = log.as_deref_mut() {
            log.line(format_args!(
                "{episode},{length},{ret},{}",
                u8::from(success)
            ))?;
        }
        stats.add(ret, length, success);
    }
    Ok(stats.figures(greedy))
}

/// Running figures of the episodes (no per-episode memory, however many there are).
#[derive(Debug, Default)]
struct Stats {
    n: u64,
    wins: u64,
    length: u64,
    sum: f64,
    /// Welford's running mean and sum of squared deviations, for the standard deviation.
    mean: f64,
    m2: f64,
}

impl Stats {
    fn add(&mut self, ret: f64, length: u64, success: bool) {
        self.n += 1;
        self.wins += u64::from(success);
        self.length = self.length.saturating_add(length);
        self.sum += ret;
        let delta = ret - self.mean;
        self.mean += delta / self.n as f64;
        self.m2 += delta * (ret - self.mean);
    }

    fn figures(&self, greedy: bool) -> EvalFigures {
        let n = self.n.max(1) as f64;
        EvalFigures {
            episodes: self.n,
            greedy,
            success_rate: self.wins as f64 / n,
            mean_return: self.sum / n,
            std_return: (self.m2 / n).sqrt(),
            mean_length: self.length as f64 / n,
        }
    }
}
