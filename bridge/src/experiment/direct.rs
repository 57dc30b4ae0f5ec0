//! The runner of `direct` experiments: a host learner against an [`Env`], episode by episode, into a run
//! directory (or into memory, for sweeps). Deterministic for a seed: the world, the learner and the
//! evaluation each draw from their own stream of the experiment's seed.

use super::checkpoint::Checkpoint;
use super::config::{Experiment, StepLog};
use super::curve::{Curve, EpisodeRecord};
use super::error::ExperimentError;
use super::agent::{Agent, Input, Label};
use super::eval::{EPISODE_STEP_CAP, evaluate};
use super::monitor::{Monitor, Progress};
use super::rundir::{self, CsvLog, write_atomic};
use super::summary::{Summary, TrainFigures};
use super::{load, plot, registry};
use crate::learn::Rng;
use std::path::{Path, PathBuf};
use tether_emulator::world::Env;

/// Stream of the experiment's seed that drives the world during learning.
pub const WORLD_STREAM: u64 = 1;
/// Stream that drives the learner's exploration.
pub const LEARNER_STREAM: u64 = 2;
/// Stream that drives the world during evaluation.
pub const EVAL_STREAM: u64 = 3;

/// The seed of one consumer of an experiment's randomness.
pub fn derived_seed(seed: u64, stream: u64) -> u64 {
    Rng::new(seed).fork(stream).next_u64()
}

/// A world and the learner that lives in it.
pub type Pair = (Box<dyn Env>, Agent);

/// The world and learner of an experiment, built for its seed.
pub fn build(exp: &Experiment, world_stream: u64) -> Result<Pair, ExperimentError> {
    let seed = exp.body.seed;
    let world =
        registry::world(&exp.world.name).ok_or_else(|| unknown("world", &exp.world.name))?;
    let learner = registry::learner(&exp.learner.name)
        .ok_or_else(|| unknown("learner", &exp.learner.name))?;
    let world_seed = derived_seed(seed, world_stream);
    let env = world.build(&exp.world.params, world_seed)?;
    // The width of a world's sensor readings shows in an observation: a twin of the world (same seed)
    // is reset for it, so the run's own world is left untouched.
    let input = match env.state_count() {
        Some(states) => Input::States(states),
        None => {
            let mut twin = world.build(&exp.world.params, world_seed)?;
            let first = twin.reset();
            Input::of(twin.as_ref(), &first)
        }
    };
    let agent = learner.build_agent(
        &exp.learner.params,
        input,
        env.action_count(),
        derived_seed(seed, LEARNER_STREAM),
    )?;
    Ok((env, agent))
}

fn unknown(what: &'static str, name: &str) -> ExperimentError {
    ExperimentError::BadParams {
        what,
        name: name.into(),
        message: "no such entry in the registry".into(),
    }
}

/// The files a run appends to.
#[derive(Debug)]
struct Files {
    dir: PathBuf,
    steps: CsvLog,
    curve: CsvLog,
}

/// A direct run in progress.
#[derive(Debug)]
pub struct DirectRun {
    exp: Experiment,
    env: Box<dyn Env>,
    learner: Agent,
    steps: u64,
    episodes: u64,
    complete: bool,
    curve: Curve,
    files: Option<Files>,
}

impl DirectRun {
    /// A run that keeps its records in memory only (a sweep's cell).
    pub fn in_memory(exp: &Experiment) -> Result<Self, ExperimentError> {
        let (env, learner) = build(exp, WORLD_STREAM)?;
        Ok(Self {
            exp: exp.clone(),
            env,
            learner,
            steps: 0,
            episodes: 0,
            complete: false,
            curve: Curve::new(exp.body.log.window),
            files: None,
        })
    }

    /// A fresh run into `dir` (created; one holding a run is refused), its `config.toml` written first.
    pub fn create(exp: &Experiment, dir: &Path) -> Result<Self, ExperimentError> {
        let mut run = Self::in_memory(exp)?;
        rundir::create(dir)?;
        write_atomic(&dir.join(rundir::CONFIG), exp.to_toml()?.as_bytes())?;
        run.files = Some(Files {
            dir: dir.into(),
            steps: CsvLog::create(&dir.join(rundir::STEPS), rundir::STEPS_HEADER)?,
            curve: CsvLog::create(&dir.join(rundir::CURVE), rundir::CURVE_HEADER)?,
        });
        // A first checkpoint at episode 0, so a run killed before its first periodic one resumes too.
        run.checkpoint()?;
        Ok(run)
    }

    /// The run in `dir`, at its last checkpoint; its CSVs are cut back to it.
    pub fn resume(dir: &Path) -> Result<Self, ExperimentError> {
        let exp = load::load_file(&dir.join(rundir::CONFIG))?;
        let ck = Checkpoint::read(dir)?;
        let mut run = Self::in_memory(&exp)?;
        run.learner.load(dir, &ck.learner)?;
        match &ck.world {
            Some(saved) => run.env.load(saved)?,
            None if ck.episodes > 0 => {
                return Err(ExperimentError::run_dir(
                    dir,
                    format!(
                        "world {} cannot be saved, so its run cannot be resumed exactly: start it again",
                        exp.world.name
                    ),
                ));
            }
            None => {}
        }
        run.curve = Curve::read_csv(&dir.join(rundir::CURVE), ck.curve_csv, exp.body.log.window)?;
        if run.curve.episodes() != ck.episodes {
            return Err(ExperimentError::run_dir(
                dir,
                "curve.csv and checkpoint.json disagree on the episodes: start the run again",
            ));
        }
        (run.steps, run.episodes, run.complete) = (ck.steps, ck.episodes, ck.complete);
        run.files = Some(Files {
            dir: dir.into(),
            steps: CsvLog::resume(&dir.join(rundir::STEPS), ck.steps_csv)?,
            curve: CsvLog::resume(&dir.join(rundir::CURVE), ck.curve_csv)?,
        });
        Ok(run)
    }

    /// The experiment.
    pub fn experiment(&self) -> &Experiment {
        &self.exp
    }

    /// Learning has reached its budget.
    pub fn is_complete(&self) -> bool {
        self.complete
    }

    /// The learner.
    pub fn learner(&self) -> &Agent {
        &self.learner
    }

    fn budget_reached(&self) -> bool {
        let b = self.exp.body.budget;
        b.steps.is_some_and(|n| self.steps >= n) || b.episodes.is_some_and(|n| self.episodes >= n)
    }

    /// Learn until the budget is reached, or for `pause_after` more episodes at most (then checkpoint
    /// and return, to be continued by [`DirectRun::resume`]). Returns whether learning is complete.
    pub fn learn(
        &mut self,
        monitor: &mut dyn Monitor,
        pause_after: Option<u64>,
    ) -> Result<bool, ExperimentError> {
        let started_at = self.episodes;
        monitor.start(&self.progress());
        while !self.complete {
            if self.budget_reached() {
                self.complete = true;
                break;
            }
            if pause_after.is_some_and(|n| self.episodes - started_at >= n) {
                break;
            }
            if !self.episode()? {
                self.complete = true;
                break;
            }
            monitor.episode(&self.progress());
            if self.episodes % self.exp.body.log.checkpoint_every == 0 {
                self.checkpoint()?;
            }
        }
        self.checkpoint()?;
        monitor.finish(&self.progress());
        Ok(self.complete)
    }

    /// One episode; false when the step budget cut it short (it is not recorded).
    fn episode(&mut self) -> Result<bool, ExperimentError> {
        let step_budget = self.exp.body.budget.steps;
        let log_all = self.exp.body.log.steps == StepLog::All;
        let episode = self.episodes + 1;
        let mut obs = self.env.reset();
        let (mut length, mut ret) = (0u64, 0.0);
        loop {
            if step_budget.is_some_and(|n| self.steps >= n) {
                return Ok(false);
            }
            let action = self.learner.select(&obs)?;
            let step = self.env.step(action)?;
            self.learner.learn(&obs, action, step.reward, &step.observation, step.terminated)?;
            self.steps += 1;
            length += 1;
            ret += step.reward;
            let cut = length >= EPISODE_STEP_CAP;
            let done = step.terminated || step.truncated || cut;
            if let Some(f) = self.files.as_mut().filter(|_| log_all || done) {
                f.steps.line(format_args!(
                    "{},{episode},{length},{},{action},{},{},{},{}",
                    self.steps,
                    Label(&obs),
                    step.reward,
                    Label(&step.observation),
                    u8::from(step.terminated),
                    u8::from(step.truncated || cut)
                ))?;
            }
            obs = step.observation;
            if done {
                self.learner.end_episode()?;
                self.episodes = episode;
                let success = step.terminated && step.reward > 0.0;
                let record = EpisodeRecord {
                    episode,
                    end_step: self.steps,
                    length,
                    ret,
                    success,
                };
                let point = self.curve.push(record);
                if let Some(f) = self.files.as_mut() {
                    f.curve
                        .line(format_args!("{}", Curve::csv_line(&record, &point)))?;
                }
                return Ok(true);
            }
        }
    }

    fn progress(&self) -> Progress {
        let (mean_return, success_rate) = self.curve.figures();
        Progress {
            steps: self.steps,
            episodes: self.episodes,
            budget: self.exp.body.budget,
            last_return: self.curve.last().map(|p| p.ret),
            mean_return,
            success_rate,
        }
    }

    /// Write `checkpoint.json` and `table.json` (no files for in-memory runs).
    fn checkpoint(&mut self) -> Result<(), ExperimentError> {
        let Some(f) = self.files.as_mut() else {
            return Ok(());
        };
        let ck = Checkpoint {
            format: super::checkpoint::FORMAT,
            episodes: self.episodes,
            steps: self.steps,
            complete: self.complete,
            learner: self.learner.save(&f.dir)?,
            world: self.env.save(),
            steps_csv: f.steps.flush()?,
            curve_csv: f.curve.flush()?,
        };
        ck.write(&f.dir)?;
        if let Some(table) = self.learner.table() {
            let text = serde_json::to_vec(&table)
                .map_err(|e| ExperimentError::run_dir(&f.dir, e.to_string()))?;
            write_atomic(&f.dir.join(rundir::TABLE), &text)?;
        }
        Ok(())
    }

    /// The summary so far (no evaluation).
    pub fn summary(&self) -> Summary {
        let (mean_return, success_rate) = self.curve.figures();
        let b = &self.exp.body;
        Summary {
            name: b.name.clone(),
            kind: b.kind,
            seed: b.seed,
            world: self.exp.world.name.clone(),
            learner: self.exp.learner.name.clone(),
            complete: self.complete,
            steps: self.steps,
            episodes: self.episodes,
            train: TrainFigures {
                window: self.curve.in_window(),
                mean_return,
                success_rate,
            },
            eval: None,
            target: None,
            notes: Vec::new(),
        }
    }

    /// After learning: the evaluation phase, `summary.json`, the plots. Returns the summary.
    pub fn finish(&mut self, monitor: &mut dyn Monitor) -> Result<Summary, ExperimentError> {
        let mut summary = self.summary();
        let eval = self.exp.body.eval;
        if eval.episodes > 0 {
            monitor.phase("evaluation");
            let (mut env, _) = build(&self.exp, EVAL_STREAM)?;
            let mut log = match &self.files {
                Some(f) => Some(CsvLog::create(
                    &f.dir.join(rundir::EVAL),
                    rundir::EVAL_HEADER,
                )?),
                None => None,
            };
            let figures = evaluate(
                env.as_mut(),
                &mut self.learner,
                eval.episodes,
                eval.greedy,
                log.as_mut(),
            )?;
            if let Some(log) = log.as_mut() {
                log.flush()?;
            }
            summary.eval = Some(figures);
        }
        summary.judge(&self.exp);
        let rules = self.learner.rules();
        if let Some(r) = &rules {
            summary.notes.extend(r.summary.iter().cloned());
        }
        if let Some(f) = &self.files {
            if let Some(r) = &rules {
                write_atomic(&f.dir.join(rundir::RULES), r.text.as_bytes())?;
            }
            let text = serde_json::to_vec_pretty(&summary)
                .map_err(|e| ExperimentError::run_dir(&f.dir, e.to_string()))?;
            write_atomic(&f.dir.join(rundir::SUMMARY), &text)?;
            if self.exp.body.log.plots {
                monitor.phase("plots");
                plot::learning_curve(&f.dir.join(rundir::CURVE_PNG), &self.curve, &self.exp)?;
                if let Some(table) = self.learner.table() {
                    plot::table_heatmap(&f.dir.join(rundir::TABLE_PNG), &table, &self.exp)?;
                }
            }
        }
        Ok(summary)
    }
}
