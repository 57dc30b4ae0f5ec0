//! The `on-device` kind: the learner runs on the microcontroller (compact-q on Alice's PIC16F877), the
//! host supervises it over the protocol ([`crate::onboard`]) and keeps the record.
//!
//! The device is `[device] link = "emulated"` (the default: the image in the emulator, wired to the
//! world `[world] name` names, time emulated, the run deterministic for its seed) or a serial port
//! (`link = "/dev/ttyUSB0"`, `baud`): the same session, the real robot in its real maze.
//!
//! A run: `LearnStart` with the `[learner]` parameters and the experiment's seed; `budget.minutes` of
//! learning, each minute's reward sum (the device's own EEPROM record, read with `RewardStatsRead`) into
//! `minutes.csv`; `LearnStop` (and `PolicySave`), the robot put back at its start as the paper's
//! experimenter did, `eval.minutes` of exploiting; the device's Q-table into `table.json`; `minutes.png`
//! (the paper's learning curve, with its figure as a reference line), `table.png`, `summary.json`.
//! An on-device run is not resumable: the learning state is on the chip, not in a host checkpoint (the
//! device's own PolicySave / PolicyLoad keep a learned table across power cycles).

use super::config::{Experiment, Kind};
use super::device_learner::{ACTIONS, DeviceLearner, STATES};
use super::error::ExperimentError;
use super::minutes::{MINUTES, MINUTES_HEADER, MINUTES_PNG, MinuteCurve};
use super::monitor::{Monitor, Progress};
use super::rundir::{self, CsvLog, write_atomic};
use super::summary::{EvalFigures, Summary, TrainFigures};
use super::{Budget, plot};
use crate::learn::QTable;
use crate::link::{EmulatedLink, Link, LinkProfile, TtyLink};
use crate::onboard::{self, CLOSE_GRACE, Minute, Phase};
use crate::session::{Session, SessionConfig};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Duration;
use tether_emulator::board::McuKind;
use tether_emulator::world::{WIRED_WORLDS, wired_world};

/// The firmware image of the default experiment, embedded so `tether train` runs from anywhere.
const DEFAULT_IMAGE: &str = "firmware/images/pic16f877/compact-q.hex";
const DEFAULT_IMAGE_BYTES: &[u8] = include_bytes!("../../../firmware/images/pic16f877/compact-q.hex");
/// Where a run directory keeps the image it ran (a copy: the run records exactly what ran).
const IMAGE_COPY: &str = "firmware.hex";
/// Learning cycles a minute at the default period (the paper's maximum reward per minute).
const MINUTE: Duration = Duration::from_secs(60);
/// Minutes of the moving mean in `minutes.csv` and the summary's "settled" figure.
const WINDOW: usize = 5;
/// Serial baud of the real PIC16F877 running compact-q (SPBRG 12, BRGH 1).
const DEFAULT_BAUD: u32 = 19_200;

/// `[world]` of an on-device experiment: a world wired to the emulated board by name, no parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WiredWorldSpec {}

/// Resolve `[world]` and `[learner]` of an on-device experiment: the parameters with every default.
pub fn resolve_params(
    world: &str,
    world_params: toml::Table,
    learner: &str,
    learner_params: toml::Table,
) -> Result<(toml::Table, toml::Table), String> {
    if !WIRED_WORLDS.contains(&world) {
        return Err(format!("no wired world is called `{world}`: use one of {}", WIRED_WORLDS.join(", ")));
    }
    let _: WiredWorldSpec = toml::Value::Table(world_params)
        .try_into()
        .map_err(|e| format!("[world] {world}: {e}"))?;
    let spec = DeviceLearner::from_params(learner, learner_params)?;
    Ok((toml::Table::try_from(WiredWorldSpec {}).unwrap_or_default(), spec.table()))
}

/// An on-device run in progress.
pub struct OnDeviceRun {
    exp: Experiment,
    dir: PathBuf,
    session: Session<Box<dyn Link>>,
    spec: DeviceLearner,
    minutes: Vec<Minute>,
    curve: MinuteCurve,
    csv: CsvLog,
    started: bool,
    complete: bool,
    table: Option<Vec<u8>>,
}

impl std::fmt::Debug for OnDeviceRun {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OnDeviceRun").field("dir", &self.dir).field("minutes", &self.minutes.len()).finish()
    }
}

fn device_err(e: impl std::fmt::Display) -> ExperimentError {
    ExperimentError::Device { reason: e.to_string() }
}

impl OnDeviceRun {
    /// A fresh run of `exp` into `dir`: the run directory, the device opened and its handshake done.
    pub fn create(exp: &Experiment, dir: &Path) -> Result<Self, ExperimentError> {
        let spec = DeviceLearner::from_params(&exp.learner.name, exp.learner.params.clone()).map_err(|message| {
            ExperimentError::BadParams { what: "learner", name: exp.learner.name.clone(), message }
        })?;
        rundir::create(dir)?;
        write_atomic(&dir.join(rundir::CONFIG), exp.to_toml()?.as_bytes())?;
        let link = open_link(exp, dir)?;
        let config = SessionConfig { timeout: Duration::from_millis(500), ..SessionConfig::default() };
        let session = Session::open(link, config).map_err(device_err)?;
        let firmware = &session.info().firmware;
        if firmware != spec.firmware() {
            return Err(device_err(format!(
                "the device runs `{firmware}`, the experiment's learner is `{}`: give [device] image = \
                 the {} image (firmware/images/pic16f877/{}.hex), or flash it, or choose learner `{firmware}`",
                exp.learner.name,
                spec.firmware(),
                spec.firmware()
            )));
        }
        Ok(Self {
            exp: exp.clone(),
            dir: dir.into(),
            session,
            spec,
            minutes: Vec::new(),
            curve: MinuteCurve::new(WINDOW),
            csv: CsvLog::create(&dir.join(MINUTES), &format!("{MINUTES_HEADER},phase"))?,
            started: false,
            complete: false,
            table: None,
        })
    }

    /// The experiment.
    pub fn experiment(&self) -> &Experiment {
        &self.exp
    }

    fn learn_minutes(&self) -> u64 {
        self.exp.body.budget.minutes.map_or(0, |m| m.max(0.0).round() as u64)
    }

    fn test_minutes(&self) -> u64 {
        self.exp.body.eval.minutes.map_or(0, |m| m.max(0.0).round() as u64)
    }

    fn progress(&self, phase: Phase) -> Progress {
        let logged: Vec<&Minute> = self.minutes.iter().filter(|m| m.phase == phase).collect();
        let total = if phase == Phase::Learn { self.learn_minutes() } else { self.test_minutes() };
        Progress {
            steps: self.minutes.len() as u64 * self.cycles_per_minute(),
            episodes: logged.len() as u64,
            budget: Budget { episodes: Some(total), ..Budget::default() },
            last_return: logged.last().map(|m| f64::from(m.reward_sum)),
            mean_return: self.curve.mean_at(self.curve.sums().len()),
            success_rate: 0.0,
        }
    }

    fn cycles_per_minute(&self) -> u64 {
        MINUTE.as_millis() as u64 / u64::from(self.spec.period_ms().max(1))
    }

    /// Run one phase's minutes, each read from the device as it closes.
    fn phase(&mut self, phase: Phase, count: u64, monitor: &mut dyn Monitor) -> Result<(), ExperimentError> {
        monitor.start(&self.progress(phase));
        for _ in 0..count {
            self.session.poll(MINUTE).map_err(device_err)?;
            self.read_minutes(phase, monitor)?;
        }
        // A minute closes on the device a moment after the host's clock says so (the LearnStart's own
        // time on the wire): wait a second for the last one, so it is counted in its own phase.
        self.session.poll(CLOSE_GRACE).map_err(device_err)?;
        self.read_minutes(phase, monitor)?;
        monitor.finish(&self.progress(phase));
        Ok(())
    }

    fn read_minutes(&mut self, phase: Phase, monitor: &mut dyn Monitor) -> Result<(), ExperimentError> {
        let mut fresh = Vec::new();
        onboard::read_new_minutes(&mut self.session, phase, &mut self.minutes, &mut |m: &Minute| fresh.push(*m))
            .map_err(device_err)?;
        for m in fresh {
            let line = self.curve.push(f64::from(m.reward_sum));
            let phase = if m.phase == Phase::Learn { "learn" } else { "test" };
            self.csv.line(format_args!("{line},{phase}"))?;
            monitor.episode(&self.progress(m.phase));
        }
        self.csv.flush()?;
        Ok(())
    }

    /// Learn for the budget's minutes.
    pub fn learn(&mut self, monitor: &mut dyn Monitor) -> Result<bool, ExperimentError> {
        if !self.started {
            let seed = (self.exp.body.seed & u64::from(u32::MAX)) as u32;
            let params = self.spec.learn_params(seed);
            self.session.learn_start(params).map_err(device_err)?;
            self.started = true;
            self.phase(Phase::Learn, self.learn_minutes(), monitor)?;
            self.complete = true;
        }
        Ok(self.complete)
    }

    /// Stop learning, put the robot back at its start, exploit for the test minutes, read the table.
    pub fn finish(&mut self, monitor: &mut dyn Monitor) -> Result<Summary, ExperimentError> {
        monitor.phase("test phase");
        self.session.learn_stop().map_err(device_err)?;
        self.session.policy_save().map_err(device_err)?;
        put_robot_at_start(self.session.link_mut());
        self.phase(Phase::Test, self.test_minutes(), monitor)?;
        let table = onboard::read_table(&mut self.session).map_err(device_err)?;
        let values = self.spec.values(&table).ok_or_else(|| {
            device_err(format!(
                "the device's table is {} bytes, not the {} cells of `{}`",
                table.len(),
                usize::from(STATES) * usize::from(ACTIONS),
                self.exp.learner.name
            ))
        })?;
        let q = QTable { states: usize::from(STATES), actions: usize::from(ACTIONS), values };
        write_atomic(
            &self.dir.join(rundir::TABLE),
            serde_json::to_string_pretty(&serde_json::json!({"device_cells": table, "table": q}))
                .map_err(|e| device_err(format!("table.json: {e}")))?
                .as_bytes(),
        )?;
        self.table = Some(table);
        let summary = self.summary();
        write_atomic(
            &self.dir.join(rundir::SUMMARY),
            serde_json::to_string_pretty(&summary).map_err(|e| device_err(format!("summary.json: {e}")))?.as_bytes(),
        )?;
        if self.exp.body.log.plots {
            monitor.phase("plots");
            let reference = self.exp.body.target.as_ref().map(|t| (t.value, t.source.as_str()));
            self.curve.plot(&self.dir.join(MINUTES_PNG), &format!("{}: reward per minute", self.exp.body.name), reference)?;
            if q.values.len() == q.states * q.actions {
                plot::table_heatmap(&self.dir.join(rundir::TABLE_PNG), &q, &self.exp)?;
            }
        }
        Ok(summary)
    }

    /// The figures so far: "episodes" are minutes, returns are reward sums per minute.
    pub fn summary(&self) -> Summary {
        let sums = |phase: Phase| -> Vec<f64> {
            self.minutes.iter().filter(|m| m.phase == phase).map(|m| f64::from(m.reward_sum)).collect()
        };
        let learn = sums(Phase::Learn);
        let test = sums(Phase::Test);
        let tail = &learn[learn.len().saturating_sub(WINDOW)..];
        let mean = |v: &[f64]| if v.is_empty() { 0.0 } else { v.iter().sum::<f64>() / v.len() as f64 };
        let sd = |v: &[f64]| {
            let m = mean(v);
            if v.is_empty() { 0.0 } else { (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt() }
        };
        let mut s = Summary {
            name: self.exp.body.name.clone(),
            kind: Kind::OnDevice,
            seed: self.exp.body.seed,
            world: self.exp.world.name.clone(),
            learner: self.exp.learner.name.clone(),
            complete: self.complete,
            steps: learn.len() as u64 * self.cycles_per_minute(),
            episodes: learn.len() as u64,
            train: TrainFigures { window: tail.len(), mean_return: mean(tail), success_rate: 0.0 },
            eval: (!test.is_empty()).then(|| EvalFigures {
                episodes: test.len() as u64,
                greedy: true,
                success_rate: 0.0,
                mean_return: mean(&test),
                std_return: sd(&test),
                mean_length: self.cycles_per_minute() as f64,
            }),
            target: None,
            notes: Vec::new(),
        };
        s.judge(&self.exp);
        if !learn.is_empty() {
            let max = self.cycles_per_minute();
            s.notes.push(format!(
                "reward per minute (of {max} possible): first minute {:.0}, last {} minutes of learning {:.1}, test phase {}",
                learn[0],
                tail.len(),
                mean(tail),
                if test.is_empty() { "not run".to_string() } else { format!("{:.1} (sd {:.1})", mean(&test), sd(&test)) }
            ));
            if let Some(minute) = settled_minute(&learn) {
                s.notes.push(format!(
                    "the learning curve reaches 90 % of its final level at minute {minute} (the paper's X-maze: ~7)"
                ));
            }
        }
        s
    }
}

/// The first minute from which the moving mean stays within 10 % of the final mean.
fn settled_minute(sums: &[f64]) -> Option<usize> {
    let n = sums.len();
    if n < WINDOW {
        return None;
    }
    let final_mean = sums[n - WINDOW..].iter().sum::<f64>() / WINDOW as f64;
    (1..=n).find(|&i| {
        let part = &sums[i.saturating_sub(WINDOW)..i];
        part.iter().sum::<f64>() / part.len() as f64 >= 0.9 * final_mean
    })
}

/// The wired Alice back at her maze's start (what the paper's experimenter did before each phase);
/// other worlds, and real robots, stay where they are.
fn put_robot_at_start(link: &mut Box<dyn Link>) {
    let Some(emulated) = link.as_any_mut().and_then(|a| a.downcast_mut::<EmulatedLink>()) else { return };
    let Some(world) = emulated.rig_mut().world_mut() else { return };
    if let Some(alice) = world.as_any_mut().and_then(|a| a.downcast_mut::<tether_emulator::world::alice::AliceWired>()) {
        alice.alice_mut().put_at_start();
    }
}

/// Open the device `[device]` names: the emulated board with the world wired, or a serial port.
fn open_link(exp: &Experiment, dir: &Path) -> Result<Box<dyn Link>, ExperimentError> {
    let device = exp.body.device.clone().unwrap_or_default();
    let link = device.link.as_deref().unwrap_or("emulated");
    if link != "emulated" {
        let tty = TtyLink::open(link, device.baud.unwrap_or(DEFAULT_BAUD)).map_err(device_err)?;
        return Ok(Box::new(tty));
    }
    let mcu = match device.mcu.as_deref() {
        Some("pic16f877") => McuKind::Pic16f877,
        Some("atmega328p") => McuKind::Atmega328p,
        other => return Err(device_err(format!("[device] mcu {other:?}: use pic16f877 or atmega328p"))),
    };
    let image = device.image.as_deref().unwrap_or(DEFAULT_IMAGE);
    let copy = dir.join(IMAGE_COPY);
    let bytes = match std::fs::read(image) {
        Ok(bytes) => bytes,
        // The default experiment's image is built into the binary, so a run works from any folder.
        Err(_) if image == DEFAULT_IMAGE => DEFAULT_IMAGE_BYTES.to_vec(),
        Err(e) => return Err(ExperimentError::Io { what: "reading the firmware image", path: image.into(), source: e }),
    };
    write_atomic(&copy, &bytes)?;
    let profile: LinkProfile = device.profile.as_deref().unwrap_or("uart").parse().map_err(device_err)?;
    let world = wired_world(&exp.world.name, mcu, exp.body.seed)
        .ok_or_else(|| device_err(format!("no wired world is called `{}`", exp.world.name)))?;
    let link = EmulatedLink::with_world(mcu, &copy, world, profile, exp.body.seed).map_err(device_err)?;
    Ok(Box::new(link))
}
