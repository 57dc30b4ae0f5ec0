//! The evaluation phase: the learned policy run for a number of episodes without learning.

use super::curve::EpisodeRecord;
use super::error::ExperimentError;
use super::rundir::CsvLog;
use super::summary::EvalFigures;
use crate::learn::Learner;
use tether_emulator::world::{Env, Observation};

/// Steps after which an episode is cut as if by a time limit, for worlds that have none: a greedy
/// policy that walks into a corner must not run forever.
pub const EPISODE_STEP_CAP: u64 = 1_000_000;

/// The discrete state of an observation; worlds with sensor readings need a task to discretise them.
pub fn discrete(env: &dyn Env, obs: &Observation) -> Result<usize, ExperimentError> {
    obs.discrete().ok_or_else(|| ExperimentError::Unsupported {
        kind: "direct",
        reason: format!(
            "world {} gives sensor readings; a tabular learner needs discrete states",
            env.name()
        ),
    })
}

/// Run `episodes` episodes of the learned policy (`greedy`: without exploring; else the learning
/// policy, still without learning), logging each to `log`.
pub fn evaluate(
    env: &mut dyn Env,
    learner: &mut dyn Learner,
    episodes: u64,
    greedy: bool,
    mut log: Option<&mut CsvLog>,
) -> Result<EvalFigures, ExperimentError> {
    let mut records = Vec::new();
    for episode in 1..=episodes {
        let first = env.reset();
        let mut state = discrete(env, &first)?;
        let (mut length, mut ret) = (0u64, 0.0);
        let success = loop {
            let action = if greedy {
                learner.greedy(state)?
            } else {
                learner.select(state)?
            };
            let step = env.step(action)?;
            length += 1;
            ret += step.reward;
            state = discrete(env, &step.observation)?;
            if step.terminated || step.truncated || length >= EPISODE_STEP_CAP {
                break step.terminated && step.reward > 0.0;
            }
        };
        if let Some(log) = log.as_deref_mut() {
            log.line(format_args!(
                "{episode},{length},{ret},{}",
                u8::from(success)
            ))?;
        }
        records.push(EpisodeRecord {
            episode,
            end_step: 0,
            length,
            ret,
            success,
        });
    }
    Ok(figures(&records, greedy))
}

fn figures(records: &[EpisodeRecord], greedy: bool) -> EvalFigures {
    let n = records.len().max(1) as f64;
    let mean = records.iter().map(|r| r.ret).sum::<f64>() / n;
    let var = records.iter().map(|r| (r.ret - mean).powi(2)).sum::<f64>() / n;
    EvalFigures {
        episodes: records.len() as u64,
        greedy,
        success_rate: records.iter().filter(|r| r.success).count() as f64 / n,
        mean_return: mean,
        std_return: var.sqrt(),
        mean_length: records.iter().map(|r| r.length as f64).sum::<f64>() / n,
    }
}
