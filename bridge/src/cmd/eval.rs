//! `tether eval`: run a saved policy.
use anyhow::Result;
use std::path::PathBuf;
use tether_bridge::experiment::direct::{self, EVAL_STREAM};
use tether_bridge::experiment::{checkpoint::Checkpoint, eval, load_file, rundir};

/// Run the policy saved in a run directory, without learning, and print its figures.
///
/// Reads DIR/config.toml and the learner saved in DIR/checkpoint.json (the last checkpoint: the end of
/// learning for a finished run), runs --episodes episodes (default: the experiment's eval.episodes) on
/// the world seeded from --seed (default: the experiment's seed, which gives the evaluation the run
/// itself printed) and prints success rate, mean return and episode length. Writes nothing.
#[derive(Debug, clap::Args)]
pub struct Cmd {
    /// The run directory.
    #[arg(value_name = "DIR")]
    dir: PathBuf,
    /// Episodes to run.
    #[arg(long)]
    episodes: Option<u64>,
    /// Seed of the world during the evaluation.
    #[arg(long)]
    seed: Option<u64>,
    /// Keep exploring as the learner does while learning (default: greedy).
    #[arg(long)]
    explore: bool,
    /// Print the figures as JSON.
    #[arg(long)]
    json: bool,
}

impl Cmd {
    /// Run it.
    pub fn run(self) -> Result<()> {
        let mut exp = load_file(&self.dir.join(rundir::CONFIG))?;
        if exp.body.kind == tether_bridge::experiment::Kind::OnDevice {
            anyhow::bail!(
                "{} is an on-device run: its policy is on the chip (and in table.json, summary.json and \
                 minutes.csv's test minutes). Run its test phase again with `tether train` on the same \
                 experiment, or `PolicyLoad` it on the device",
                self.dir.display()
            );
        }
        let ck = Checkpoint::read(&self.dir)?;
        if let Some(seed) = self.seed {
            exp.body.seed = seed;
        }
        let (mut env, mut learner) = direct::build(&exp, EVAL_STREAM)?;
        learner.load(&self.dir, &ck.learner)?;
        let episodes = self.episodes.unwrap_or(exp.body.eval.episodes);
        let greedy = !self.explore;
        let figures = eval::evaluate(env.as_mut(), &mut learner, episodes, greedy, None)?;
        if self.json {
            println!("{}", serde_json::to_string_pretty(&figures)?);
        } else {
            println!(
                "{}: {} after {} episodes ({} steps){} on {} (seed {})",
                exp.body.name,
                exp.learner.name,
                ck.episodes,
                ck.steps,
                if ck.complete {
                    ""
                } else {
                    ", learning not finished"
                },
                exp.world.name,
                exp.body.seed
            );
            println!(
                "  {} {} episodes: success rate {:.3}, mean return {:.3} (sd {:.3}), mean length {:.1}",
                figures.episodes,
                if greedy { "greedy" } else { "exploring" },
                figures.success_rate,
                figures.mean_return,
                figures.std_return,
                figures.mean_length
            );
        }
        Ok(())
    }
}
