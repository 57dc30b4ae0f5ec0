//! Learners side by side (004's Figure 6: steps per episode of tabular against relational Q-learning
//! over 10,000 training and 1,000 test episodes, averaged over 10 runs): each experiment file is a
//! contestant, run for every seed, trained for a number of episodes and then tested greedily, no
//! longer learning, for more episodes in its world changed by `test_set` (the e-puck's test arena:
//! `world.arena=test`). Runs are independent and deterministic for their seeds; they run in parallel.
//!
//! The output folder gets `episodes.csv` (every episode of every run), `mean.csv` (each episode's
//! steps and world score averaged over the seeds, a column pair per contestant), `steps.png` (the
//! moving mean of those steps, the end of training marked), `compare.txt` (the figures below, also
//! returned) and, for a learner that writes rules, `rules-<name>.txt` of its first seed.

mod figure;

use super::config::Experiment;
use super::direct::{EVAL_STREAM, WORLD_STREAM, build};
use super::error::ExperimentError;
use super::agent::Agent;
use super::eval::EPISODE_STEP_CAP;
use super::overrides::{self, Assignment};
use super::rundir::{self, write_atomic};
use crate::learn::Rules;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;
use tether_emulator::world::Env;

/// How near its final level a curve must come to count as settled (a fraction of that level).
const SETTLED: f64 = 0.1;

/// The report's file name in the output folder.
pub const REPORT: &str = "compare.txt";

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Training episodes per run.
    pub train: u64,
    /// Test episodes per run.
    pub test: u64,
    /// Seeds per contestant: the file's seed and the ones after it.
    pub seeds: u64,
    /// Changes to the world for the test phase (`world.arena=test`).
    pub test_set: Vec<Assignment>,
    /// Episodes in the plot's moving mean.
    pub window: usize,
    /// Runs at once.
    pub jobs: usize,
}

/// One episode of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Episode {
    /// Steps.
    pub steps: u64,
    /// Return.
    pub ret: f64,
    /// The world's own score at the episode's end ([`Env::score`]), if it has one.
    pub score: Option<f64>,
}

/// One contestant's run for one seed.
#[derive(Debug, Clone)]
pub struct RunRecord {
    /// The experiment's name.
    pub name: String,
    /// The seed.
    pub seed: u64,
    /// Training, then test episodes.
    pub episodes: Vec<Episode>,
    /// What the learner wrote of itself at the end.
    pub rules: Option<Rules>,
}

/// A contestant's figures over its seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct Figures {
    /// The experiment's name.
    pub name: String,
    /// The learner's registered name.
    pub learner: String,
    /// Mean steps per episode over the first tenth of training.
    pub first_tenth: f64,
    /// Mean steps per episode over the last tenth of training.
    pub last_tenth: f64,
    /// Mean steps per episode over the test.
    pub test: f64,
    /// Mean world score over the last tenth of training and over the test, where the world has one.
    pub score: Option<(f64, f64)>,
    /// The first training episode where the moving mean (over the plan's window) of the seeds' mean
    /// steps, once its window is full, comes within 10 % of its level over the last tenth, from above
    /// or below: how fast it settles (a curve that falls, as a learner that learns to crash does,
    /// settles too).
    pub settled_at: Option<u64>,
}

/// Run `contestants` (each with its test-phase version) for the plan's seeds, in parallel.
pub fn run(contestants: &[Experiment], plan: &Plan) -> Result<Vec<RunRecord>, ExperimentError> {
    let mut cells = Vec::new();
    for exp in contestants {
        let test = overrides::apply(exp, &plan.test_set, &exp.body.name)?;
        for k in 0..plan.seeds {
            let mut e = exp.clone();
            e.body.seed = exp.body.seed.wrapping_add(k);
            let mut t = test.clone();
            t.body.seed = e.body.seed;
            cells.push((e, t));
        }
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(plan.jobs.max(1))
        .build()
        .map_err(|e| ExperimentError::Unsupported {
            kind: "compare",
            reason: e.to_string(),
        })?;
    pool.install(|| cells.par_iter().map(|(e, t)| run_one(e, t, plan)).collect())
}

/// One run: train, then test without learning.
fn run_one(exp: &Experiment, test: &Experiment, plan: &Plan) -> Result<RunRecord, ExperimentError> {
    let (mut env, mut learner) = build(exp, WORLD_STREAM)?;
    let mut episodes = Vec::with_capacity((plan.train + plan.test) as usize);
    for _ in 0..plan.train {
        episodes.push(episode(env.as_mut(), &mut learner, true)?);
    }
    let (mut test_env, _) = build(test, EVAL_STREAM)?;
    for _ in 0..plan.test {
        episodes.push(episode(test_env.as_mut(), &mut learner, false)?);
    }
    Ok(RunRecord {
        name: exp.body.name.clone(),
        seed: exp.body.seed,
        episodes,
        rules: learner.rules(),
    })
}

fn episode(env: &mut dyn Env, agent: &mut Agent, learn: bool) -> Result<Episode, ExperimentError> {
    let mut obs = env.reset();
    let (mut steps, mut ret) = (0u64, 0.0);
    loop {
        let action = if learn { agent.select(&obs)? } else { agent.exploit(&obs)? };
        let step = env.step(action)?;
        if learn {
            agent.learn(&obs, action, step.reward, &step.observation, step.terminated)?;
        } else {
            agent.advance(&obs, action)?;
        }
        steps += 1;
        ret += step.reward;
        obs = step.observation;
        if step.terminated || step.truncated || steps >= EPISODE_STEP_CAP {
            agent.end_episode()?;
            return Ok(Episode { steps, ret, score: env.score() });
        }
    }
}

/// Each episode's steps and score averaged over the runs of `name`.
pub fn means(records: &[RunRecord], name: &str) -> Vec<(f64, Option<f64>)> {
    let runs: Vec<&RunRecord> = records.iter().filter(|r| r.name == name).collect();
    let len = runs.iter().map(|r| r.episodes.len()).min().unwrap_or(0);
    (0..len)
        .map(|i| {
            let n = runs.len() as f64;
            let steps = runs.iter().map(|r| r.episodes[i].steps as f64).sum::<f64>() / n;
            let scores: Option<Vec<f64>> = runs.iter().map(|r| r.episodes[i].score).collect();
            (steps, scores.map(|s| s.iter().sum::<f64>() / n))
        })
        .collect()
}

/// Moving mean of `values` over `window` (the mean of what there is at the start).
pub fn moving(values: &[f64], window: usize) -> Vec<f64> {
    let w = window.max(1);
    let mut sum = 0.0;
    values
        .iter()
        .enumerate()
        .map(|(i, v)| {
            sum += v;
            if i >= w {
                sum -= values[i - w];
            }
            sum / (i + 1).min(w) as f64
        })
        .collect()
}

fn mean(xs: &[f64]) -> f64 {
    if xs.is_empty() {
        0.0
    } else {
        xs.iter().sum::<f64>() / xs.len() as f64
    }
}

/// The figures of each contestant.
pub fn figures(contestants: &[Experiment], records: &[RunRecord], plan: &Plan) -> Vec<Figures> {
    let train = plan.train as usize;
    let tenth = (train / 10).max(1);
    contestants
        .iter()
        .map(|exp| {
            let m = means(records, &exp.body.name);
            let steps: Vec<f64> = m.iter().map(|x| x.0).collect();
            let scores: Option<Vec<f64>> = m.iter().map(|x| x.1).collect();
            let split = train.min(steps.len());
            let last = mean(&steps[split.saturating_sub(tenth)..split]);
            let smooth = moving(&steps[..split], plan.window);
            let settled_at = smooth
                .iter()
                .enumerate()
                .skip(plan.window.saturating_sub(1))
                .find(|(_, s)| (*s - last).abs() <= SETTLED * last)
                .map(|(i, _)| i as u64 + 1);
            Figures {
                name: exp.body.name.clone(),
                learner: exp.learner.name.clone(),
                first_tenth: mean(&steps[..tenth.min(split)]),
                last_tenth: last,
                test: mean(&steps[split..]),
                score: scores.map(|s| {
                    (
                        mean(&s[split.saturating_sub(tenth)..split]),
                        mean(&s[split..]),
                    )
                }),
                settled_at,
            }
        })
        .collect()
}

/// The figures as a table.
pub fn report(figures: &[Figures], plan: &Plan) -> String {
    let mut out = format!(
        "{} seeds, {} training episodes, then {} test episodes (no learning{}); steps per episode, mean over the seeds\n",
        plan.seeds,
        plan.train,
        plan.test,
        if plan.test_set.is_empty() {
            String::new()
        } else {
            format!(
                ", {}",
                plan.test_set
                    .iter()
                    .map(ToString::to_string)
                    .collect::<Vec<_>>()
                    .join(" ")
            )
        }
    );
    let _ = writeln!(
        out,
        "{:<20} {:<14} {:>12} {:>12} {:>10} {:>14} {:>22}",
        "experiment",
        "learner",
        "first tenth",
        "last tenth",
        "test",
        "settled at",
        "score last tenth/test"
    );
    for f in figures {
        let conv = f.settled_at.map_or("-".into(), |e| e.to_string());
        let score = f
            .score
            .map_or("-".into(), |(a, b)| format!("{a:.3} / {b:.3}"));
        let _ = writeln!(
            out,
            "{:<20} {:<14} {:>12.1} {:>12.1} {:>10.1} {:>14} {:>22}",
            f.name, f.learner, f.first_tenth, f.last_tenth, f.test, conv, score
        );
    }
    out
}

/// Run, and write the output folder (created; an existing one is refused). Returns the report.
pub fn run_into(
    contestants: &[Experiment],
    plan: &Plan,
    dir: &Path,
) -> Result<String, ExperimentError> {
    // Refused before hours of running, not after.
    if dir.join(REPORT).exists() {
        return Err(ExperimentError::run_dir(
            dir,
            "it holds a comparison already: give another --out",
        ));
    }
    rundir::create(dir)?;
    let records = run(contestants, plan)?;
    let mut csv = String::from("experiment,seed,phase,episode,steps,return,score\n");
    for r in &records {
        for (i, e) in r.episodes.iter().enumerate() {
            let (phase, n) = if (i as u64) < plan.train {
                ("train", i + 1)
            } else {
                ("test", i + 1 - plan.train as usize)
            };
            let score = e.score.map_or(String::new(), |s| s.to_string());
            let _ = writeln!(
                csv,
                "{},{},{phase},{n},{},{},{score}",
                r.name, r.seed, e.steps, e.ret
            );
        }
    }
    write_atomic(&dir.join("episodes.csv"), csv.as_bytes())?;
    let names: Vec<&str> = contestants.iter().map(|e| e.body.name.as_str()).collect();
    let all: Vec<Vec<(f64, Option<f64>)>> = names.iter().map(|n| means(&records, n)).collect();
    let mut csv = String::from("episode,phase");
    for n in &names {
        let _ = write!(csv, ",{n}_steps,{n}_score");
    }
    csv.push('\n');
    let len = all.iter().map(Vec::len).min().unwrap_or(0);
    for i in 0..len {
        let phase = if (i as u64) < plan.train {
            "train"
        } else {
            "test"
        };
        let _ = write!(csv, "{},{phase}", i + 1);
        for m in &all {
            let _ = write!(
                csv,
                ",{},{}",
                m[i].0,
                m[i].1.map_or(String::new(), |s| s.to_string())
            );
        }
        csv.push('\n');
    }
    write_atomic(&dir.join("mean.csv"), csv.as_bytes())?;
    let figs = figures(contestants, &records, plan);
    let text = report(&figs, plan);
    let mut full = text.clone();
    // The rules of each contestant's first seed.
    let first_seed = |name: &str| {
        contestants
            .iter()
            .find(|e| e.body.name == name)
            .map(|e| e.body.seed)
    };
    for r in records
        .iter()
        .filter(|r| first_seed(&r.name) == Some(r.seed))
    {
        if let Some(rules) = &r.rules {
            write_atomic(
                &dir.join(format!("rules-{}.txt", r.name)),
                rules.text.as_bytes(),
            )?;
            let _ = writeln!(full, "\n{} (seed {}):", r.name, r.seed);
            for line in &rules.summary {
                let _ = writeln!(full, "  {line}");
            }
        }
    }
    write_atomic(&dir.join(REPORT), full.as_bytes())?;
    figure::steps(&dir.join("steps.png"), &names, &all, plan)?;
    Ok(full)
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = "name = \"x\"\nseed = 1\n[world]\nname = \"frozen-lake\"\n[learner]\nname = \"q-learning\"\n\
        alpha = 0.1\ngamma = 0.9\n[learner.exploration]\npolicy = \"epsilon-greedy\"\n\
        epsilon = { kind = \"constant\", value = 0.1 }\n[budget]\nepisodes = 1\n";

    fn record(seed: u64, steps: impl Iterator<Item = u64>) -> RunRecord {
        let episodes = steps
            .map(|s| Episode {
                steps: s,
                ret: 0.0,
                score: Some(1.0),
            })
            .collect();
        RunRecord {
            name: "x".into(),
            seed,
            episodes,
            rules: None,
        }
    }

    #[test]
    fn figures_average_the_seeds_and_find_where_the_curve_settles() {
        let exp = crate::experiment::load_str(FILE, "test").unwrap();
        let plan = Plan {
            train: 100,
            test: 10,
            seeds: 2,
            test_set: Vec::new(),
            window: 10,
            jobs: 1,
        };
        // Two seeds whose mean rises by 10 a step to 500 at episode 50, then stays; the test is at 400.
        let rise = |k: u64| {
            (1..=100)
                .map(move |e| e.min(50) * 10 + k)
                .chain(std::iter::repeat_n(400 + k, 10))
        };
        let records = [
            record(1, rise(0).map(|s| s - 5)),
            record(2, rise(0).map(|s| s + 5)),
        ];
        let f = &figures(&[exp], &records, &plan)[0];
        assert_eq!((f.last_tenth, f.test), (500.0, 400.0));
        assert_eq!(f.first_tenth, 55.0);
        // The 10-episode moving mean first reaches 450 (within 10 % of 500) at episode 50.
        assert_eq!(f.settled_at, Some(50));
        assert_eq!(f.score, Some((1.0, 1.0)));
        assert!(report(std::slice::from_ref(f), &plan).contains("q-learning"));
    }

    #[test]
    fn moving_means() {
        assert_eq!(moving(&[2.0, 4.0, 6.0, 8.0], 2), vec![2.0, 3.0, 5.0, 7.0]);
        assert_eq!(moving(&[1.0], 0), vec![1.0]);
    }
}
