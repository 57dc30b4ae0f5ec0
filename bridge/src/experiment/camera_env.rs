//! The Qbot world rewarded by the camera pipeline instead of its own exact displacement: after each
//! step the world's LED pose goes to `tether-camera` over iceoryx2, and the step's reward is the LED's
//! progress as `tether-reward` measured it in the frames, times the world's `reward_per_m`.
//!
//! The iceoryx2 ports are not `Send` and an [`Env`] must be, so one thread owns the [`CameraLink`] and
//! the wrapper talks to it over channels: one request (the poses to show) and one answer (the camera's
//! displacement, or why there is none) per step.
//!
//! Poses are stamped with emulated time (steps x `step_s`, plus two steps at each reset), so what is
//! asked of the pipeline is the same in every run of a seed. A stale or missing stream pauses the run
//! (the source reports it, and this prints it); after the timeout the step fails with
//! [`EnvError::Reward`] and the run stops rather than learn from a guessed reward.
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::thread::JoinHandle;
use std::time::Duration;

use tether_emulator::world::qbot::QbotEnv;
use tether_emulator::world::{Env, EnvError, Observation, Step};

use crate::reward::clock::seconds_to_ns;
use crate::reward::source::DEFAULT_STALE_AFTER;
use crate::reward::{CameraLink, HealthEvent, RewardConfig, RewardSource, Services, WaitMode};

/// The camera process' binary.
pub const CAMERA_BIN: &str = "tether-camera";
/// The reward process' binary.
pub const REWARD_BIN: &str = "tether-reward";
/// The folder cargo puts test executables in, one below the binaries.
const CARGO_DEPS_DIR: &str = "deps";
/// Node names of this process' ends of the pipeline (`<NODE_PREFIX>-world`, `<NODE_PREFIX>-reward`).
const NODE_PREFIX: &str = "tether-train";
/// Emulated steps a reset takes: the jump back to the start, then the still baseline frame (so the
/// baseline frame's motion blur does not smear across the jump).
const RESET_TICKS: u64 = 2;

/// Runs of this process so far, for unique service prefixes.
static RUNS: AtomicU64 = AtomicU64::new(0);

/// How a [`CameraEnv`] reaches the camera pipeline.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraSetup {
    /// iceoryx2 service prefix; `None` for one unique to this run.
    pub prefix: Option<String>,
    /// Start `tether-camera --sim` and `tether-reward` (found next to this executable) as children,
    /// killed when the world is dropped.
    pub spawn: bool,
    /// Give up on a step's reward after this long.
    pub timeout: Duration,
    /// Seed of the simulated camera's noise.
    pub seed: u64,
}

/// One position of the LED to show the camera, at an emulated time.
#[derive(Debug, Clone, Copy)]
struct Shot {
    t_ns: u64,
    x_m: f64,
    y_m: f64,
}

/// What the wrapper asks the link thread for each step.
#[derive(Debug, Clone, Copy)]
struct Request {
    /// After a reset: the jump to the start and the still frame the step's baseline is taken from.
    baseline: Option<[Shot; 2]>,
    /// The LED at the step's end.
    end: Shot,
}

/// A [`QbotEnv`] whose displacement reward comes from the camera pipeline.
#[derive(Debug)]
pub struct CameraEnv {
    inner: QbotEnv,
    requests: Option<Sender<Request>>,
    answers: Receiver<Result<f64, String>>,
    thread: Option<JoinHandle<()>>,
    children: Vec<Child>,
    /// The reward and camera programs, until they are started.
    programs: Option<(PathBuf, PathBuf)>,
    seed: u64,
    reward_config: RewardConfig,
    prefix: String,
    clock_ns: u64,
    step_ns: u64,
    need_baseline: bool,
}

impl CameraEnv {
    /// Wraps `inner` (whose `camera_lag_s` must be 0: the pipeline's lag is the real one) for the pipeline
    /// `setup` describes; the processes (if asked) and the link start with the first step.
    pub fn new(inner: QbotEnv, setup: &CameraSetup) -> Result<Self, EnvError> {
        let env = inner.name();
        let config = *inner.config();
        if config.camera_lag_s != 0.0 {
            return Err(EnvError::BadConfig {
                env,
                reason: "camera_lag_s must be 0 with reward = \"camera\": the camera pipeline's own lag applies".into(),
            });
        }
        let prefix = setup.prefix.clone().unwrap_or_else(|| {
            format!(
                "tether-run/{}/{}",
                std::process::id(),
                RUNS.fetch_add(1, Ordering::Relaxed)
            )
        });
        // Checked now (a bad prefix or a missing program is a configuration error at load time); the
        // processes and the link start with the first step, so checking a file starts nothing.
        Services::new(&prefix).map_err(|e| EnvError::BadConfig {
            env,
            reason: e.to_string(),
        })?;
        let programs = if setup.spawn {
            Some((locate(REWARD_BIN)?, locate(CAMERA_BIN)?))
        } else {
            None
        };
        let (_, answers) = channel();
        Ok(Self {
            inner,
            requests: None,
            answers,
            thread: None,
            children: Vec::new(),
            programs,
            seed: setup.seed,
            reward_config: RewardConfig {
                stale_after: DEFAULT_STALE_AFTER.min(setup.timeout),
                timeout: setup.timeout,
                wait: WaitMode::Blocking,
            },
            prefix,
            clock_ns: 0,
            step_ns: seconds_to_ns(config.step_s),
            need_baseline: true,
        })
    }

    /// Starts the processes (if asked) and the link thread, once.
    fn connect(&mut self) -> Result<(), EnvError> {
        let env = self.inner.name();
        let services = Services::new(&self.prefix).map_err(|e| EnvError::Reward {
            env,
            reason: e.to_string(),
        })?;
        if let Some((reward, camera)) = self.programs.take() {
            let prefix = self.prefix.as_str();
            let seed = self.seed.to_string();
            self.children.push(start(
                &reward,
                &["--exit-with-parent", "--service", prefix],
            )?);
            self.children.push(start(
                &camera,
                &[
                    "--exit-with-parent",
                    "--sim",
                    "--service",
                    prefix,
                    "--seed",
                    &seed,
                ],
            )?);
        }
        let (requests, inbox) = channel();
        let (outbox, answers) = channel();
        let config = self.reward_config;
        let thread = std::thread::Builder::new()
            .name("camera-reward".into())
            .spawn(move || serve(&services, config, &inbox, &outbox))
            .map_err(|e| EnvError::Reward {
                env,
                reason: format!("starting the camera link's thread: {e}"),
            })?;
        self.requests = Some(requests);
        self.answers = answers;
        self.thread = Some(thread);
        Ok(())
    }

    /// The iceoryx2 service prefix the run's pipeline uses.
    pub fn prefix(&self) -> &str {
        &self.prefix
    }

    fn shot(&mut self, ticks: u64) -> Shot {
        self.clock_ns = self
            .clock_ns
            .saturating_add(self.step_ns.saturating_mul(ticks));
        let pose = self.inner.pose();
        Shot {
            t_ns: self.clock_ns,
            x_m: pose.x,
            y_m: pose.y,
        }
    }

    /// The camera's displacement for the step just taken, in metres.
    fn ask(&mut self, request: Request) -> Result<f64, EnvError> {
        if self.thread.is_none() {
            self.connect()?;
        }
        let env = self.inner.name();
        let gone = || EnvError::Reward {
            env,
            reason: "the camera link's thread is gone".into(),
        };
        self.requests
            .as_ref()
            .ok_or_else(gone)?
            .send(request)
            .map_err(|_| gone())?;
        let answer = self.answers.recv().map_err(|_| gone())?;
        answer.map_err(|reason| EnvError::Reward { env, reason })
    }
}

impl Env for CameraEnv {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn action_count(&self) -> usize {
        self.inner.action_count()
    }
    fn state_count(&self) -> Option<usize> {
        self.inner.state_count()
    }
    fn reset(&mut self) -> Observation {
        // The baseline is taken with the first step (a reset cannot fail; a step can say why).
        self.need_baseline = true;
        self.inner.reset()
    }
    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        let baseline = if self.need_baseline {
            let jump = self.shot(RESET_TICKS - 1);
            Some([jump, self.shot(1)])
        } else {
            None
        };
        let before = self.inner.camera_x();
        let mut step = self.inner.step(action)?;
        let per_m = self.inner.config().reward_per_m;
        // What the world pays beside the displacement (the range-limit penalty) stays as it is.
        let rest = step.reward - (self.inner.camera_x() - before) * per_m;
        let end = self.shot(1);
        let moved_m = self.ask(Request { baseline, end })?;
        self.need_baseline = false;
        step.reward = moved_m * per_m + rest;
        Ok(step)
    }
    fn save(&self) -> Option<serde_json::Value> {
        self.inner.save()
    }
    fn load(&mut self, saved: &serde_json::Value) -> Result<(), EnvError> {
        self.need_baseline = true;
        self.inner.load(saved)
    }
}

impl Drop for CameraEnv {
    fn drop(&mut self) {
        // The children go before this process' nodes, so those nodes reclaim the children's memory.
        for child in &mut self.children {
            let _ = child.kill();
            let _ = child.wait();
        }
        self.requests = None;
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

/// The link thread: owns the iceoryx2 ports, answers each request with the camera's displacement.
fn serve(
    services: &Services,
    config: RewardConfig,
    inbox: &Receiver<Request>,
    outbox: &Sender<Result<f64, String>>,
) {
    let mut link = match CameraLink::connect(services, NODE_PREFIX, config) {
        Ok(link) => link,
        Err(e) => {
            while inbox.recv().is_ok() {
                if outbox.send(Err(e.to_string())).is_err() {
                    return;
                }
            }
            return;
        }
    };
    link.reward.on_health(Box::new(|event| match event {
        HealthEvent::Stale { step_end_ns, reason } => {
            eprintln!("camera reward: waiting for the sample of the step ending at {step_end_ns} ns ({reason}); the learner is paused")
        }
        HealthEvent::Resumed { paused, .. } => eprintln!("camera reward: back after {paused:?}; the learner goes on"),
    }));
    while let Ok(request) = inbox.recv() {
        if outbox
            .send(displacement(&mut link, request).map_err(|e| e.to_string()))
            .is_err()
        {
            return;
        }
    }
}

fn displacement(
    link: &mut CameraLink,
    request: Request,
) -> Result<f64, crate::reward::RewardError> {
    if let Some(shots) = request.baseline {
        link.reward.reset_baseline();
        for shot in shots {
            link.pose.publish(shot.t_ns, shot.x_m, shot.y_m)?;
        }
        link.reward_for_step(shots[1].t_ns)?;
    }
    let end = request.end;
    link.pose.publish(end.t_ns, end.x_m, end.y_m)?;
    Ok(link.reward_for_step(end.t_ns)?.reward_m)
}

/// `name` next to this executable (or one folder up from cargo's `deps`, for tests), or an error that
/// says how to build it.
pub fn locate(name: &str) -> Result<PathBuf, EnvError> {
    let exe = std::env::current_exe()
        .map_err(|e| not_built(name, &format!("this executable's path is unknown: {e}")))?;
    let dir = exe.parent().unwrap_or(Path::new("."));
    sibling(dir, name)
}

/// `name` in `dir`, or in its parent when `dir` is cargo's `deps`.
fn sibling(dir: &Path, name: &str) -> Result<PathBuf, EnvError> {
    let mut dirs = vec![dir];
    if dir.file_name().is_some_and(|n| n == CARGO_DEPS_DIR) {
        dirs.extend(dir.parent());
    }
    dirs.iter()
        .map(|d| d.join(name))
        .find(|p| p.is_file())
        .ok_or_else(|| not_built(name, &format!("no {}", dir.join(name).display())))
}

fn not_built(name: &str, why: &str) -> EnvError {
    EnvError::BadConfig {
        env: tether_emulator::world::qbot::NAME,
        reason: format!(
            "{name} is not built: {why} (build it with `cargo build -p tether-camera`, with --release if this \
             tether is a release build), or set spawn_camera = false and run `tether camera --sim` yourself"
        ),
    }
}

fn start(path: &Path, args: &[&str]) -> Result<Child, EnvError> {
    Command::new(path)
        .args(args)
        .stdin(Stdio::null())
        .spawn()
        .map_err(|e| EnvError::Reward {
            env: tether_emulator::world::qbot::NAME,
            reason: format!("starting {}: {e}", path.display()),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_program_says_how_to_build_it() {
        let err = sibling(Path::new("/nonexistent-tether-dir/deps"), CAMERA_BIN)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("tether-camera is not built")
                && err.contains("cargo build -p tether-camera"),
            "{err}"
        );
        let here = std::env::current_exe().unwrap();
        let (dir, name) = (
            here.parent().unwrap(),
            here.file_name().unwrap().to_str().unwrap(),
        );
        assert_eq!(sibling(dir, name).unwrap(), here);
    }
}
