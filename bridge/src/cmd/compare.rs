//! `tether compare`: learners side by side over seeds, training then testing, into one figure.
use anyhow::{Result, bail};
use std::path::PathBuf;
use tether_bridge::experiment::compare::{Plan, run_into};
use tether_bridge::experiment::overrides::{self, Assignment};
use tether_bridge::experiment::{Kind, load_file, rundir};

/// Run two or more experiments side by side: each for --seeds seeds (its seed and the ones after it),
/// --episodes training episodes, then --test-episodes greedy episodes without learning in its world
/// changed by --test-set (e.g. world.arena=test, the e-puck's 110 x 100 cm test arena).
///
/// The output folder (--out, default runs/compare-seed0-<UTC time>) gets episodes.csv, mean.csv (each
/// episode's steps and world score averaged over the seeds), steps.png (their moving mean, the end of
/// training marked), compare.txt (the table printed) and rules-<name>.txt of a learner that writes its
/// rules (relational-q), first seed.
///
/// Example, 004's Figure 6 (tabular against relational Q-learning):
/// tether compare experiments/epuck-episodic.toml experiments/epuck-relational.toml --seeds 10
/// --episodes 10000 --test-episodes 1000 --set world.episode_steps=800 --test-set world.arena=test
#[derive(Debug, clap::Args)]
pub struct Cmd {
    /// The experiment files (direct ones), two or more; their names must differ.
    #[arg(value_name = "FILE", num_args = 2..)]
    files: Vec<PathBuf>,
    /// Seeds per experiment.
    #[arg(long, default_value_t = 10)]
    seeds: u64,
    /// Training episodes per run.
    #[arg(long, default_value_t = 10_000)]
    episodes: u64,
    /// Test episodes per run, after training (greedy, no learning).
    #[arg(long, default_value_t = 1_000)]
    test_episodes: u64,
    /// Change a key of every experiment (repeatable), as `tether train --set`.
    #[arg(long, value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Change a key for the test phase only (repeatable): world.arena=test.
    #[arg(long, value_name = "KEY=VALUE")]
    test_set: Vec<String>,
    /// Episodes in the plot's moving mean.
    #[arg(long, default_value_t = 100)]
    window: usize,
    /// Runs at once (default: the machine's cores).
    #[arg(long, short)]
    jobs: Option<usize>,
    /// The output folder.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

fn assignments(args: &[String]) -> Result<Vec<Assignment>> {
    Ok(args
        .iter()
        .map(|s| overrides::parse_assignment(s))
        .collect::<Result<_, _>>()?)
}

impl Cmd {
    /// Run it.
    pub fn run(self) -> Result<()> {
        let set = assignments(&self.set)?;
        let mut contestants = Vec::new();
        for path in &self.files {
            let origin = path.display().to_string();
            let exp = overrides::apply(&load_file(path)?, &set, &origin)?;
            if exp.body.kind != Kind::Direct {
                bail!(
                    "{origin} is an on-device experiment: compare runs host learners against simulated worlds"
                );
            }
            if contestants
                .iter()
                .any(|e: &tether_bridge::experiment::Experiment| e.body.name == exp.body.name)
            {
                bail!(
                    "two experiments are named {:?}: give them different names (--set name=... changes all)",
                    exp.body.name
                );
            }
            contestants.push(exp);
        }
        if self.seeds == 0 || self.episodes == 0 {
            bail!("--seeds and --episodes must be at least 1");
        }
        let plan = Plan {
            train: self.episodes,
            test: self.test_episodes,
            seeds: self.seeds,
            test_set: assignments(&self.test_set)?,
            window: self.window.max(1),
            jobs: self
                .jobs
                .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
        };
        let dir = self
            .out
            .unwrap_or_else(|| rundir::default_dir("compare", 0));
        println!("output folder {}", dir.display());
        print!("{}", run_into(&contestants, &plan, &dir)?);
        Ok(())
    }
}
