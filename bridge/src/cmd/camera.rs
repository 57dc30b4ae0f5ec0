//! `tether camera`: the camera reward's two processes beside the bridge, restarted when one dies.
use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus};
use std::time::{Duration, Instant};
use tether_bridge::reward::{DEFAULT_PREFIX, Services};

/// The two programs, built by `cargo build -p tether-camera` next to `tether`.
const CAMERA_BIN: &str = "tether-camera";
const REWARD_BIN: &str = "tether-reward";
/// How often the children are checked.
const POLL: Duration = Duration::from_millis(200);
/// Wait before restarting a child that died (a crash loop must not spin).
const RESTART_DELAY: Duration = Duration::from_secs(1);
/// A child that dies this often within [`CRASH_WINDOW`] is given up on.
const MAX_QUICK_RESTARTS: u32 = 5;
/// See [`MAX_QUICK_RESTARTS`].
const CRASH_WINDOW: Duration = Duration::from_secs(30);

/// Run the camera reward pipeline: tether-camera and tether-reward over iceoryx2 shared memory.
///
/// Starts `tether-camera` (frames from a V4L2 camera, or with --sim rendered from the pose a simulated
/// world publishes) and `tether-reward` (finds the LED, publishes reward samples), both found next to
/// this executable, and restarts either when it exits or crashes; the bridge's reward source pauses the
/// learner while one is down and resumes when it is back. Ctrl-C stops all three.
///
/// A learner loop in another process then reads rewards with `tether_bridge::reward::CameraReward`
/// (or `CameraLink`, which also publishes the world's pose) on the same --service.
///
/// Options after `--` go to both programs (for example `-- --metres-per-pixel 0.004`); see
/// `tether-camera --help` and `tether-reward --help` for what each takes.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    tether camera --sim                      render the simulated robot, default services\n  \
    tether camera --device /dev/video1       a real camera\n  \
    tether camera --sim --service lab/qbot --camera-arg=--lag-ms=80   a slower camera, own services")]
pub struct Cmd {
    /// Render frames from the simulated robot's pose instead of capturing from a V4L2 camera.
    #[arg(long)]
    sim: bool,
    /// The V4L2 camera (without --sim).
    #[arg(long, default_value = "/dev/video0")]
    device: PathBuf,
    /// Prefix of the iceoryx2 services (<PREFIX>/pose, /frames, /rewards).
    #[arg(long, default_value = DEFAULT_PREFIX)]
    service: String,
    /// Seed of the simulated camera's noise.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// One more option for tether-camera only (repeatable), e.g. --camera-arg=--lag-ms=80.
    #[arg(long = "camera-arg", allow_hyphen_values = true)]
    camera_args: Vec<String>,
    /// One more option for tether-reward only (repeatable), e.g. --reward-arg=--threshold=230.
    #[arg(long = "reward-arg", allow_hyphen_values = true)]
    reward_args: Vec<String>,
    /// Do not restart a process that exits: stop everything instead.
    #[arg(long)]
    no_restart: bool,
    /// Options for both programs (calibration: --metres-per-pixel, --left-x, --top-y).
    #[arg(last = true)]
    common: Vec<String>,
}

/// One supervised program.
struct Supervised {
    name: &'static str,
    path: PathBuf,
    args: Vec<String>,
    child: Child,
    restarts: Vec<Instant>,
}

impl Supervised {
    fn start(name: &'static str, path: PathBuf, args: Vec<String>) -> Result<Self> {
        let child = spawn(&path, &args)?;
        Ok(Self {
            name,
            path,
            args,
            child,
            restarts: Vec::new(),
        })
    }

    /// Restarts the program if it exited; errors when it crashes in a loop or may not be restarted.
    fn tend(&mut self, restart: bool) -> Result<()> {
        let Some(status) = self
            .child
            .try_wait()
            .with_context(|| format!("checking on {}", self.name))?
        else {
            return Ok(());
        };
        if !restart {
            bail!(
                "{} exited ({}); stopping (--no-restart)",
                self.name,
                describe(status)
            );
        }
        let now = Instant::now();
        self.restarts
            .retain(|t| now.duration_since(*t) < CRASH_WINDOW);
        if self.restarts.len() as u32 >= MAX_QUICK_RESTARTS {
            bail!(
                "{} exited {} times within {CRASH_WINDOW:?} (last: {}); run it alone to see why: {} {}",
                self.name,
                self.restarts.len() + 1,
                describe(status),
                self.path.display(),
                self.args.join(" ")
            );
        }
        eprintln!(
            "tether camera: {} exited ({}); restarting in {RESTART_DELAY:?}",
            self.name,
            describe(status)
        );
        std::thread::sleep(RESTART_DELAY);
        self.child = spawn(&self.path, &self.args)?;
        self.restarts.push(now);
        Ok(())
    }
}

impl Drop for Supervised {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Cmd {
    /// Start both programs and keep them running.
    pub fn run(self) -> Result<()> {
        Services::new(&self.service)?;
        let dir = std::env::current_exe()
            .context("finding this executable")?
            .parent()
            .map(Path::to_path_buf)
            .context("this executable has no folder")?;
        let camera_path = sibling(&dir, CAMERA_BIN)?;
        let reward_path = sibling(&dir, REWARD_BIN)?;
        // --exit-with-parent: if this supervisor is killed, the programs go too.
        let mut camera_args = vec![
            "--exit-with-parent".to_owned(),
            "--service".to_owned(),
            self.service.clone(),
        ];
        if self.sim {
            camera_args.extend([
                "--sim".to_owned(),
                "--seed".to_owned(),
                self.seed.to_string(),
            ]);
        } else {
            camera_args.extend(["--device".to_owned(), self.device.display().to_string()]);
        }
        camera_args.extend(self.camera_args.iter().cloned());
        camera_args.extend(self.common.iter().cloned());
        let mut reward_args = vec![
            "--exit-with-parent".to_owned(),
            "--service".to_owned(),
            self.service.clone(),
        ];
        reward_args.extend(self.reward_args.iter().cloned());
        reward_args.extend(self.common.iter().cloned());
        let mut reward = Supervised::start(REWARD_BIN, reward_path, reward_args)?;
        let mut camera = Supervised::start(CAMERA_BIN, camera_path, camera_args)?;
        eprintln!(
            "tether camera: {} and {} running on {}/{{pose,frames,rewards}}; Ctrl-C stops them",
            CAMERA_BIN, REWARD_BIN, self.service
        );
        loop {
            std::thread::sleep(POLL);
            camera.tend(!self.no_restart)?;
            reward.tend(!self.no_restart)?;
        }
    }
}

/// `name` in `dir`, or an error that says how to build it.
fn sibling(dir: &Path, name: &str) -> Result<PathBuf> {
    let path = dir.join(name);
    if !path.is_file() {
        bail!(
            "{name} is not built: no {} (build it with `cargo build -p tether-camera`, with --release if this \
             tether is a release build)",
            path.display()
        );
    }
    Ok(path)
}

fn spawn(path: &Path, args: &[String]) -> Result<Child> {
    Command::new(path)
        .args(args)
        .spawn()
        .with_context(|| format!("starting {}", path.display()))
}

fn describe(status: ExitStatus) -> String {
    use std::os::unix::process::ExitStatusExt;
    match (status.code(), status.signal()) {
        (Some(code), _) => format!("exit code {code}"),
        (None, Some(signal)) => format!("killed by signal {signal}"),
        _ => status.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_program_says_how_to_build_it() {
        let err = sibling(Path::new("/nonexistent-tether-dir"), CAMERA_BIN)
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
