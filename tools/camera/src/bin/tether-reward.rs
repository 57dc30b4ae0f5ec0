//! `tether-reward`: finds the LED in each frame and publishes reward samples.
use std::time::Duration;

use anyhow::Result;
use clap::Parser;
use tether_bridge::reward::clock::monotonic_ns;
use tether_bridge::reward::services::node;
use tether_bridge::reward::{Frame, RewardSample, Services};
use tether_camera::cli::{CalibrationArgs, ServiceArgs, Wait};
use tether_camera::parent::ParentWatch;
use tether_camera::reward::RewardTracker;
use tether_camera::track::{DEFAULT_MAX_FRACTION, DEFAULT_MIN_PIXELS, DEFAULT_THRESHOLD, Tracker};

/// Longest sleep between checks when no frame comes.
const IDLE_WAIT: Duration = Duration::from_millis(100);
/// Spins between connection updates in busy mode (an update walks the service's port list).
const BUSY_SPINS_PER_UPDATE: u64 = 1 << 16;

/// Find the robot's LED in each camera frame and publish reward samples for the bridge.
///
/// Subscribes to <SERVICE>/frames (from tether-camera), keeps the pixels at or above --threshold (the
/// LED's light), takes the centroid of that mask (the thesis' OpenCV masking and moments), maps it to
/// metres with the calibration, and publishes a RewardSample on <SERVICE>/rewards: sequence number, the
/// frame's time, centroid, position, forward displacement since the previous valid frame, and a valid
/// flag (clear when the mask has fewer than --min-pixels or more than --max-fraction of the frame).
///
/// Runs until killed; a restart (even after kill -9) picks up the newest frame and goes on. The bridge
/// reads rewards from positions, so the restart loses nothing but the samples it missed.
#[derive(Debug, Parser)]
#[command(
    name = "tether-reward",
    version,
    after_help = "Examples:\n  \
    tether-reward                           beside tether-camera, default services and calibration\n  \
    tether-reward --threshold 230 --metres-per-pixel 0.004   a brighter room, a closer camera\n  \
    tether-reward --wait busy               lowest latency, one core spinning"
)]
struct Args {
    #[command(flatten)]
    service: ServiceArgs,
    #[command(flatten)]
    calibration: CalibrationArgs,
    /// Grey level (0-255) at and above which a pixel is the LED's light.
    #[arg(long, default_value_t = DEFAULT_THRESHOLD)]
    threshold: u8,
    /// Fewest mask pixels that count as the LED.
    #[arg(long, default_value_t = DEFAULT_MIN_PIXELS)]
    min_pixels: u32,
    /// Largest share of the frame the mask may cover before the frame counts as over-exposed.
    #[arg(long, default_value_t = DEFAULT_MAX_FRACTION)]
    max_fraction: f64,
    /// Sleep until a frame comes, or spin.
    #[arg(long, value_enum, default_value_t)]
    wait: Wait,
    /// Exit when the process that started this one exits (`tether camera` passes it).
    #[arg(long)]
    exit_with_parent: bool,
}

fn main() -> Result<()> {
    let args = Args::parse();
    let parent = ParentWatch::new(args.exit_with_parent);
    let services = Services::new(&args.service.service)?;
    let tracker = Tracker::new(args.threshold, args.min_pixels, args.max_fraction)?;
    let mut rewards_of = RewardTracker::new(tracker, args.calibration.calibration()?);
    let node = node("tether-reward")?;
    let frames = services.inbox::<Frame>(&node)?;
    let rewards = services.outbox::<RewardSample>(&node)?;
    eprintln!(
        "tether-reward: tracking the LED in {} into {} ({:?} wait)",
        frames.name(),
        rewards.name(),
        args.wait
    );
    for spin in 0u64.. {
        if spin % BUSY_SPINS_PER_UPDATE == 0 && parent.orphaned() {
            break;
        }
        while let Some(frame) = frames.receive()? {
            rewards.send_with(|sample| {
                rewards_of.sample(&frame, sample);
                sample.published_ns = monotonic_ns();
            })?;
        }
        match args.wait {
            Wait::Blocking => {
                if parent.orphaned() {
                    break;
                }
                // A restarted bridge gets the newest sample even when no frame comes.
                rewards.keep_connected()?;
                frames.wait(IDLE_WAIT)?;
            }
            Wait::Busy => {
                if spin % BUSY_SPINS_PER_UPDATE == 0 {
                    rewards.keep_connected()?;
                }
                std::hint::spin_loop();
            }
        }
    }
    Ok(())
}
