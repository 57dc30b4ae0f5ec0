//! `tether-camera`: publishes camera frames into iceoryx2 shared memory.
use std::collections::VecDeque;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use clap::Parser;
use tether_bridge::reward::clock::monotonic_ns;
use tether_bridge::reward::services::node;
use tether_bridge::reward::{FRAME_PIXELS, Frame, FrameSource, Pose, Services};
use tether_camera::cli::{CalibrationArgs, ServiceArgs};
use tether_camera::parent::ParentWatch;
use tether_camera::render::{
    DEFAULT_BACKGROUND, DEFAULT_LED_PEAK, DEFAULT_LED_SIGMA_PX, DEFAULT_NOISE_SIGMA, SimCamera,
    SimConfig,
};
use tether_camera::v4l2::V4l2Camera;

/// Longest sleep while waiting for poses, so a quiet world does not stall due frames.
const IDLE_WAIT: Duration = Duration::from_millis(100);
/// Poses held for their lag at most; a world far faster than the lag drops the oldest.
const MAX_QUEUED: usize = 4096;
/// Nanoseconds in a millisecond.
const NS_PER_MS: f64 = 1e6;

/// Publish 160 x 120 grey camera frames into iceoryx2 shared memory, for tether-reward.
///
/// With a camera: captures from --device (V4L2, YUYV or GREY, binned to 160 x 120) and stamps each frame
/// with CLOCK_MONOTONIC; the bridge then asks for rewards at CLOCK_MONOTONIC step ends.
///
/// With --sim: renders one frame from every pose the world publishes on <SERVICE>/pose (see
/// tether_bridge::reward::PosePublisher): the LED as a saturated Gaussian blob on a noisy background,
/// smeared along the path during the exposure, published --lag-ms of wall time after the pose came (the
/// camera's lag), stamped with the pose's world time. The pixels are deterministic for a --seed.
///
/// Runs until killed. Killing it (even with kill -9) and starting it again is safe: the reward process
/// and the bridge reconnect, and iceoryx2 reclaims the dead process' shared memory.
#[derive(Debug, Parser)]
#[command(
    name = "tether-camera",
    version,
    after_help = "Examples:\n  \
    tether-camera --sim --seed 7            render the simulated robot (with tether-reward beside it)\n  \
    tether-camera --device /dev/video0      a real camera looking across the robot's track\n  \
    tether camera --sim                     this and tether-reward together, restarted if they crash"
)]
struct Args {
    /// Render frames from the simulated robot's pose instead of capturing from a camera.
    #[arg(long)]
    sim: bool,
    /// The V4L2 device to capture from (without --sim).
    #[arg(long, default_value = "/dev/video0")]
    device: PathBuf,
    #[command(flatten)]
    service: ServiceArgs,
    #[command(flatten)]
    calibration: CalibrationArgs,
    /// Seed of the simulated sensor noise.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The simulated camera's lag: wall-clock milliseconds from a pose's arrival to its frame's publication.
    #[arg(long, default_value_t = 30.0)]
    lag_ms: f64,
    /// Simulated exposure in milliseconds of the world's time (motion blur).
    #[arg(long, default_value_t = 16.0)]
    exposure_ms: f64,
    /// Simulated sensor noise (standard deviation, grey levels).
    #[arg(long, default_value_t = DEFAULT_NOISE_SIGMA)]
    noise: f64,
    /// Exit when the process that started this one exits (`tether camera` passes it).
    #[arg(long)]
    exit_with_parent: bool,
}

fn main() -> Result<()> {
    let args = Args::parse();
    let parent = ParentWatch::new(args.exit_with_parent);
    let services = Services::new(&args.service.service)?;
    let calibration = args.calibration.calibration()?;
    let node = node("tether-camera")?;
    let frames = services.outbox::<Frame>(&node)?;
    if args.sim {
        for (name, value) in [
            ("--lag-ms", args.lag_ms),
            ("--exposure-ms", args.exposure_ms),
            ("--noise", args.noise),
        ] {
            anyhow::ensure!(
                value.is_finite() && value >= 0.0,
                "{name} {value}: give a finite number >= 0"
            );
        }
        let poses = services.inbox::<Pose>(&node)?;
        let camera = SimCamera::new(SimConfig {
            seed: args.seed,
            calibration,
            background: DEFAULT_BACKGROUND,
            noise_sigma: args.noise,
            led_sigma_px: DEFAULT_LED_SIGMA_PX,
            led_peak: DEFAULT_LED_PEAK,
            exposure_ns: (args.exposure_ms * NS_PER_MS) as u64,
        });
        eprintln!(
            "tether-camera: rendering poses from {} into {} (seed {}, lag {} ms)",
            poses.name(),
            frames.name(),
            args.seed,
            args.lag_ms
        );
        simulate(
            camera,
            &poses,
            &frames,
            Duration::from_secs_f64(args.lag_ms / 1e3),
            parent,
        )
    } else {
        let mut camera = V4l2Camera::open(&args.device)?;
        eprintln!(
            "tether-camera: capturing {} ({:?}) into {}",
            args.device.display(),
            camera.layout(),
            frames.name()
        );
        capture(&mut camera, &frames, parent)
    }
}

fn simulate(
    mut camera: SimCamera,
    poses: &tether_bridge::reward::Inbox<Pose>,
    frames: &tether_bridge::reward::Outbox<Frame>,
    lag: Duration,
    parent: ParentWatch,
) -> Result<()> {
    let mut queue: VecDeque<(Pose, Instant)> = VecDeque::new();
    let (mut seq, mut dropped) = (0u64, 0u64);
    while !parent.orphaned() {
        while let Some(pose) = poses.receive()? {
            if queue.len() == MAX_QUEUED {
                queue.pop_front();
                dropped += 1;
                eprintln!("tether-camera: {dropped} poses dropped (the world outpaces the lag)");
            }
            queue.push_back((*pose, Instant::now() + lag));
        }
        while let Some(&(pose, due)) = queue.front() {
            if due > Instant::now() {
                break;
            }
            queue.pop_front();
            frames.send_with(|f| {
                camera.render(&pose, &mut f.pixels);
                f.seq = seq;
                f.capture_ns = pose.time_ns;
                f.pose_seq = pose.seq;
                f.source = FrameSource::Simulated as u8;
                f.published_ns = monotonic_ns();
            })?;
            seq += 1;
        }
        let wait = queue.front().map_or(IDLE_WAIT, |&(_, due)| {
            due.saturating_duration_since(Instant::now())
        });
        // A restarted tether-reward gets the newest frame even while the world waits for its reward.
        frames.keep_connected()?;
        poses.wait(wait.min(IDLE_WAIT))?;
    }
    Ok(())
}

fn capture(
    camera: &mut V4l2Camera,
    frames: &tether_bridge::reward::Outbox<Frame>,
    parent: ParentWatch,
) -> Result<()> {
    let mut pixels = Box::new([0u8; FRAME_PIXELS]);
    for seq in 0u64.. {
        if parent.orphaned() {
            break;
        }
        let capture_ns = camera.capture(&mut pixels).context("capturing a frame")?;
        frames.send_with(|f| {
            f.pixels.copy_from_slice(&pixels[..]);
            f.seq = seq;
            f.capture_ns = capture_ns;
            f.pose_seq = u64::MAX;
            f.source = FrameSource::V4l2 as u8;
            f.published_ns = monotonic_ns();
        })?;
    }
    Ok(())
}
