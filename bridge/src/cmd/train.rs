//! `tether train`: run an experiment file into a run directory.
use super::progress::Bar;
use anyhow::{Context, Result};
use std::path::PathBuf;
use tether_bridge::experiment::overrides::{self, Assignment};
use tether_bridge::experiment::{Experiment, defaults, device_learner, kinds, learners, load_file, rundir, worlds};

/// Train a learner on a world as an experiment file says, into a run directory.
///
/// FILE is an experiment (TOML; see experiments/ and `--plan`). With no FILE the embedded default runs:
/// experiments/alice-compact-q.toml, the main job: compact-q learning safe wandering in Alice's X-maze
/// on the emulated PIC16F877 (the committed firmware image), supervised over the protocol, 20 emulated
/// minutes of learning and 10 of testing, in a few seconds. An on-device run writes minutes.csv and
/// minutes.png (the device's reward sum per minute: the paper's learning curve), table.json and
/// table.png (the Q-table read back from the chip), summary.json and firmware.hex (what ran); it
/// cannot be resumed (the learning state is on the chip). `--set device.link=/dev/ttyUSB0` runs it on
/// the real robot.
///
/// The run directory of a direct experiment (--out, default runs/<name>-seed<seed>-<UTC time>/) gets config.toml (the
/// experiment with every default filled in), steps.csv (a line per step), curve.csv (a line per
/// episode, with moving averages), checkpoint.json and table.json (every log.checkpoint_every episodes,
/// written atomically), eval.csv (the greedy test phase), summary.json (the figures against the file's
/// [target]) and curve.png / table.png. The summary is printed at the end. Runs are deterministic for a
/// seed: the same seed gives the same files, byte for byte (the plots aside).
///
/// --resume DIR continues a run from its last checkpoint (after a crash, a kill, or --pause-after) and
/// ends with the same table and CSVs as an unbroken run. --set KEY=VALUE changes a key (learner.alpha=0.5;
/// bare names are looked up in [learner] then [world]; a number for a schedule makes it constant).
#[derive(Debug, clap::Args)]
pub struct Cmd {
    /// The experiment file; the embedded default without one.
    #[arg(value_name = "FILE")]
    file: Option<PathBuf>,
    /// The run directory (created; one holding a run is refused).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Continue the run in DIR from its last checkpoint.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["file", "out", "set", "seed", "plan"])]
    resume: Option<PathBuf>,
    /// Change a key of the experiment (repeatable): learner.alpha=0.5, world.slippery=false, budget.episodes=100.
    #[arg(long, value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// The seed (same as --set seed=N).
    #[arg(long)]
    seed: Option<u64>,
    /// Stop after this many more episodes, leaving a checkpoint to --resume from (batch jobs with a
    /// wall-time limit).
    #[arg(long, value_name = "EPISODES")]
    pause_after: Option<u64>,
    /// Print the resolved experiment (every key, every default) and the run it makes, and exit.
    #[arg(long)]
    plan: bool,
    /// List the worlds and learners an experiment can name, and exit.
    #[arg(long)]
    list: bool,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
}

impl Cmd {
    /// Run it.
    pub fn run(self) -> Result<()> {
        if self.list {
            list();
            return Ok(());
        }
        let mut bar = Bar::new(self.quiet);
        let mut run = match &self.resume {
            Some(dir) => {
                let run = kinds::resume(dir)?;
                println!("resuming {} at its last checkpoint", dir.display());
                run
            }
            None => {
                let exp = self.experiment()?;
                if self.plan {
                    plan(&exp)?;
                    return Ok(());
                }
                let dir = self
                    .out
                    .clone()
                    .unwrap_or_else(|| rundir::default_dir(&exp.body.name, exp.body.seed));
                let run = kinds::create(&exp, &dir)?;
                println!("run directory {}", dir.display());
                run
            }
        };
        if !run.is_complete() && !run.learn(&mut bar, self.pause_after)? {
            println!("{}", run.summary().report());
            return Ok(());
        }
        let summary = run.finish(&mut bar)?;
        print!("{}", summary.report());
        Ok(())
    }

    fn experiment(&self) -> Result<Experiment> {
        let (exp, origin) = match &self.file {
            Some(path) => (load_file(path)?, path.display().to_string()),
            None => (
                defaults::default_experiment()?,
                defaults::DEFAULT_ORIGIN.to_string(),
            ),
        };
        let mut changes: Vec<Assignment> = self
            .set
            .iter()
            .map(|s| overrides::parse_assignment(s))
            .collect::<Result<_, _>>()?;
        if let Some(seed) = self.seed {
            let seed = i64::try_from(seed)
                .context("--seed: at most 9223372036854775807 (TOML integers are 64-bit signed)")?;
            changes.push(Assignment {
                key: "seed".into(),
                value: toml::Value::Integer(seed),
            });
        }
        Ok(overrides::apply(&exp, &changes, &origin)?)
    }
}

fn plan(exp: &Experiment) -> Result<()> {
    println!(
        "# The experiment as it would run, every default filled in (this is what config.toml holds)."
    );
    println!("{}", exp.to_toml()?);
    let b = &exp.body;
    let limits: Vec<String> = [
        b.budget.episodes.map(|n| format!("{n} episodes")),
        b.budget.steps.map(|n| format!("{n} steps")),
        b.budget.minutes.map(|n| format!("{n} emulated minutes")),
    ]
    .into_iter()
    .flatten()
    .collect();
    let test = match b.eval.minutes {
        Some(m) => format!("{m} emulated minutes"),
        None => format!("{} episodes", b.eval.episodes),
    };
    println!(
        "# plan: {} ({}) learns on {} for {} (the first reached), then {test} of evaluation ({}).",
        exp.learner.name,
        b.kind.as_str(),
        exp.world.name,
        limits.join(" or "),
        if b.eval.greedy { "greedy" } else { "exploring" }
    );
    Ok(())
}

fn list() {
    println!("worlds ([world] name = ...):");
    for w in worlds::WORLDS {
        println!("  {:<16} {}", w.name, w.about);
    }
    println!("learners ([learner] name = ...):");
    for l in learners::LEARNERS {
        println!("  {:<16} {}", l.name, l.about);
    }
    println!("on the device (kind = \"on-device\", [device] image = the learner's firmware):");
    println!("  worlds: {}", tether_emulator::world::WIRED_WORLDS.join(", "));
    for (name, about) in device_learner::ABOUT {
        println!("  {name:<16} {about}");
    }
}
