//! `tether sweep`: an experiment over a grid of parameters and seeds, in parallel, into one table.
use anyhow::{Result, bail};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use tether_bridge::experiment::overrides::{self, Assignment};
use tether_bridge::experiment::sweep::table::Table;
use tether_bridge::experiment::sweep::{Shard, Sweep, run};
use tether_bridge::experiment::{load_file, rundir};

/// Run an experiment over a grid of parameters and seeds, the cells in parallel, into one summary table.
///
/// The grid is --grid KEY=V1,V2,... (repeatable; keys as `tether train --set` takes them: alpha,
/// temperature, learner.gamma, world.slippery), or without --grid the file's [sweep.grid] table. Each grid point
/// runs --seeds seeds (the experiment's seed and the ones after it). Every cell is a full run of the
/// experiment (learning, then the evaluation phase); cells run --jobs at a time (default: every core).
///
/// The output folder (--out, default runs/<name>-sweep-<UTC time>) gets summary.csv (a row per cell:
/// its values, seed, and figures), points.csv (a row per grid point: mean and standard deviation over
/// the seeds) and sweep.json; the table is printed, the best eval success rate marked with *.
///
/// Across machines: --shard i/n runs cells i, i+n, i+2n, ... only (Slurm: --array=0-3 and
/// --shard $SLURM_ARRAY_TASK_ID/4; Kubernetes indexed Jobs: --shard $JOB_COMPLETION_INDEX/4), each
/// shard into its own --out; then `tether sweep --merge DIR... --out MERGED` checks the shards are of
/// one sweep and every cell is there, and writes and prints the same table an unsharded sweep gives.
///
/// Example, the paper's grid: tether sweep experiments/frozen-lake-q.toml --grid alpha=0.01,0.1,0.5
/// --grid temperature=0.1,0.5,1 --seeds 10
#[derive(Debug, clap::Args)]
pub struct Cmd {
    /// The experiment file (a direct one: host learners against simulated worlds).
    #[arg(value_name = "FILE")]
    file: Option<PathBuf>,
    /// An axis of the grid: KEY=V1,V2,... (repeatable; given, these make the whole grid and the file's
    /// [sweep.grid] is not used).
    #[arg(long = "grid", value_name = "KEY=V1,V2,...")]
    grid: Vec<String>,
    /// Seeds per grid point (default: the file's sweep.seeds, else 1).
    #[arg(long)]
    seeds: Option<u64>,
    /// Cells run at once (default: the machine's cores).
    #[arg(long, short)]
    jobs: Option<usize>,
    /// Run only this shard of the cells: i/n, from 0/n to (n-1)/n.
    #[arg(long, value_name = "i/n")]
    shard: Option<String>,
    /// The output folder.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Change a key of the base experiment (repeatable), as `tether train --set`.
    #[arg(long, value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Keep every cell's run directory (OUT/cells/<cell>/: CSVs, checkpoint, plots).
    #[arg(long)]
    keep_runs: bool,
    /// Merge the tables in these shards' output folders (into --out) instead of running.
    #[arg(long, num_args = 1.., value_name = "DIR", conflicts_with_all = ["file", "grid", "seeds", "shard", "set", "keep_runs"])]
    merge: Vec<PathBuf>,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
}

impl Cmd {
    /// Run it.
    pub fn run(self) -> Result<()> {
        if !self.merge.is_empty() {
            return self.merge();
        }
        let Some(path) = &self.file else {
            anyhow::bail!(
                "give an experiment file: a sweep runs a host learner's grid, e.g. \
                 `tether sweep experiments/alice-float-q.toml` (the paper's beta x tau grid) or \
                 experiments/frozen-lake-q.toml"
            )
        };
        let (exp, origin) = (load_file(path)?, path.display().to_string());
        if exp.body.kind != tether_bridge::experiment::Kind::Direct {
            anyhow::bail!(
                "{origin} is an on-device experiment: its learner runs on the MCU, one run at a time \
                 (`tether train {origin} --seed N`); sweep a direct experiment instead"
            );
        }
        let changes: Vec<Assignment> = self
            .set
            .iter()
            .map(|s| overrides::parse_assignment(s))
            .collect::<Result<_, _>>()?;
        let exp = overrides::apply(&exp, &changes, &origin)?;
        let axes = self
            .grid
            .iter()
            .map(|g| overrides::parse_axis(g))
            .collect::<Result<Vec<_>, _>>()?;
        let sweep = Sweep::new(exp, axes, self.seeds)?;
        let shard = match &self.shard {
            Some(s) => Shard::parse(s)?,
            None => Shard::ALL,
        };
        let jobs = self
            .jobs
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
        let out = self.out.clone().unwrap_or_else(|| {
            let stamp = rundir::utc_stamp(std::time::SystemTime::now());
            let suffix = if shard == Shard::ALL {
                stamp
            } else {
                format!("shard{}of{}", shard.index, shard.count)
            };
            PathBuf::from("runs").join(format!("{}-sweep-{suffix}", sweep.base.body.name))
        });
        if out
            .join(tether_bridge::experiment::sweep::table::SUMMARY_CSV)
            .exists()
        {
            bail!(
                "{} holds a sweep's table already: give another --out",
                out.display()
            );
        }
        let cells = run::prepare(&sweep, shard)?;
        let total = cells.len();
        println!(
            "sweep {}: {} cells of {} ({} points x {} seeds), shard {shard}, {jobs} at a time, into {}",
            sweep.base.body.name,
            total,
            sweep.cells().len(),
            sweep.points(),
            sweep.seeds,
            out.display()
        );
        let bar = ProgressBar::hidden();
        if !self.quiet && std::io::stdout().is_terminal() {
            bar.set_draw_target(ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template(
                "{elapsed_precise} [{bar:30}] {pos}/{len} cells  {per_sec}",
            ) {
                bar.set_style(style.progress_chars("=> "));
            }
        }
        bar.set_length(total as u64);
        std::fs::create_dir_all(&out)?;
        let keep = self.keep_runs.then_some(out.as_path());
        let results = run::run(cells, jobs, keep, &|_| bar.inc(1))?;
        bar.finish_and_clear();
        let table = Table::of(&sweep, shard, &results)?;
        table.write(&out)?;
        print!("{}", table.report());
        Ok(())
    }

    fn merge(self) -> Result<()> {
        let tables = self
            .merge
            .iter()
            .map(|d| Table::read(d))
            .collect::<Result<Vec<_>, _>>()?;
        let merged = Table::merge(tables)?;
        let out = self.out.unwrap_or_else(|| {
            PathBuf::from("runs").join(format!("{}-sweep-merged", merged.info.name))
        });
        merged.write(&out)?;
        println!(
            "merged {} shard tables into {}",
            self.merge.len(),
            out.display()
        );
        print!("{}", merged.report());
        Ok(())
    }
}
