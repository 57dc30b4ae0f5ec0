//! `tether-camera-bench`: latency of the camera reward from a frame's publication to the bridge.
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use clap::Parser;
use tether_bridge::reward::clock::monotonic_ns;
use tether_bridge::reward::services::node;
use tether_bridge::reward::{
    CameraReward, FRAME_PIXELS, Frame, FrameSource, Pose, RewardConfig, RewardSample, RewardSource,
    Services,
};
use tether_camera::Calibration;
use tether_camera::cli::Wait;
use tether_camera::render::{SimCamera, SimConfig};
use tether_camera::reward::RewardTracker;
use tether_camera::stats::quantile;
use tether_camera::track::Tracker;

/// Longest wait for the reward process to come up.
const START_TIMEOUT: Duration = Duration::from_secs(60);
/// Pause between start-up probes.
const PROBE: Duration = Duration::from_millis(10);
/// Nanoseconds in a microsecond.
const NS_PER_US: f64 = 1e3;

/// Measure the camera reward's latency: from a frame's publication to its reward sample's arrival in the
/// bridge, through a real tether-reward process (threshold, centroid, publish) over iceoryx2.
///
/// For each wait mode, starts tether-reward (found next to this program) with that mode, publishes
/// --frames frames one at a time (the LED alternating between two positions, pre-rendered so rendering
/// is not timed), and waits for each frame's sample with the bridge's CameraReward in the same mode.
/// Prints median and p99 of three spans: frame published -> sample published by tether-reward (IPC and
/// tracking), sample published -> received by the bridge (IPC), and the whole.
///
/// Run it in release: cargo build --release -p tether-camera && target/release/tether-camera-bench
#[derive(Debug, Parser)]
#[command(name = "tether-camera-bench", version)]
struct Args {
    /// Frames measured per mode.
    #[arg(long, default_value_t = 5000)]
    frames: usize,
    /// Frames sent first and not measured.
    #[arg(long, default_value_t = 200)]
    warmup: usize,
    /// Wait modes to measure (both by default).
    #[arg(long, value_enum, num_args = 1.., default_values_t = [Wait::Busy, Wait::Blocking])]
    wait: Vec<Wait>,
}

/// Kills the reward process when the benchmark ends, however it ends.
struct Reward(Child);

impl Drop for Reward {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Latencies of one mode, in microseconds.
struct Spans {
    to_reward: Vec<f64>,
    to_bridge: Vec<f64>,
    total: Vec<f64>,
}

fn main() -> Result<()> {
    let args = Args::parse();
    let dir = std::env::current_exe()?
        .parent()
        .map(PathBuf::from)
        .context("no folder of this program")?;
    let reward_bin = dir.join("tether-reward");
    if !reward_bin.is_file() {
        bail!(
            "no {}: build it with `cargo build --release -p tether-camera`",
            reward_bin.display()
        );
    }
    let frames = render_two();
    println!(
        "| wait | frames | frame -> tether-reward median / p99 (us) | -> bridge median / p99 (us) | total median / p99 (us) |"
    );
    println!("|---|---|---|---|---|");
    for &mode in &args.wait {
        let mut spans = measure(&reward_bin, mode, &frames, args.warmup, args.frames)?;
        let row = |v: &mut Vec<f64>| -> String {
            format!(
                "{:.1} / {:.1}",
                quantile(v, 0.5).unwrap_or(f64::NAN),
                quantile(v, 0.99).unwrap_or(f64::NAN)
            )
        };
        println!(
            "| {mode:?} | {} | {} | {} | {} |",
            args.frames,
            row(&mut spans.to_reward),
            row(&mut spans.to_bridge),
            row(&mut spans.total)
        );
    }
    let mut tracking = track_alone(&frames, args.frames);
    println!(
        "\nthe threshold-and-centroid scan alone (in this process, {} frames): median {:.1} us, p99 {:.1} us",
        args.frames,
        quantile(&mut tracking, 0.5).unwrap_or(f64::NAN),
        quantile(&mut tracking, 0.99).unwrap_or(f64::NAN)
    );
    Ok(())
}

/// What tether-reward spends on a frame besides IPC: the tracker over the same frames.
fn track_alone(pixels: &[Box<[u8; FRAME_PIXELS]>; 2], count: usize) -> Vec<f64> {
    let mut tracker = RewardTracker::new(Tracker::default(), Calibration::default());
    let mut frame = Box::new(Frame::default());
    let mut sample = RewardSample::default();
    (0..count)
        .map(|i| {
            frame.pixels.copy_from_slice(&pixels[i % 2][..]);
            frame.seq = i as u64;
            let started = Instant::now();
            tracker.sample(std::hint::black_box(&frame), &mut sample);
            std::hint::black_box(&sample);
            started.elapsed().as_nanos() as f64 / NS_PER_US
        })
        .collect()
}

/// Two frames with the LED 5 cm apart, so every sample moves.
fn render_two() -> [Box<[u8; FRAME_PIXELS]>; 2] {
    let mut camera = SimCamera::new(SimConfig::default());
    let mut out = [Box::new([0u8; FRAME_PIXELS]), Box::new([0u8; FRAME_PIXELS])];
    for (i, frame) in out.iter_mut().enumerate() {
        let pose = Pose {
            seq: i as u64,
            time_ns: 0,
            led_x_m: 0.2 + 0.05 * i as f64,
            led_y_m: 0.0,
        };
        camera.render(&pose, frame);
    }
    out
}

fn measure(
    reward_bin: &std::path::Path,
    mode: Wait,
    pixels: &[Box<[u8; FRAME_PIXELS]>; 2],
    warmup: usize,
    count: usize,
) -> Result<Spans> {
    let prefix = format!("tether-bench/{}/{mode:?}", std::process::id());
    let services = Services::new(&prefix)?;
    let node = node("tether-bench-camera")?;
    let outbox = services.outbox::<Frame>(&node)?;
    let config = RewardConfig {
        stale_after: Duration::from_secs(5),
        timeout: Duration::from_secs(30),
        wait: mode.into(),
    };
    let mut source = CameraReward::connect(&services, "tether-bench-bridge", config)?;
    let wait = match mode {
        Wait::Busy => "busy",
        Wait::Blocking => "blocking",
    };
    let _reward = Reward(
        Command::new(reward_bin)
            .args(["--service", &prefix, "--wait", wait, "--exit-with-parent"])
            .stderr(Stdio::null())
            .spawn()
            .with_context(|| format!("starting {}", reward_bin.display()))?,
    );
    let send = |seq: u64| {
        outbox.send_with(|f| {
            f.pixels.copy_from_slice(&pixels[(seq % 2) as usize][..]);
            f.seq = seq;
            f.capture_ns = seq + 1;
            f.source = FrameSource::Simulated as u8;
            f.published_ns = monotonic_ns();
        })
    };
    let started = Instant::now();
    let mut seq = 0u64;
    loop {
        send(seq)?;
        seq += 1;
        std::thread::sleep(PROBE);
        if source.poll()?.is_some() {
            break;
        }
        if started.elapsed() > START_TIMEOUT {
            bail!("tether-reward did not answer within {START_TIMEOUT:?}");
        }
    }
    let mut spans = Spans {
        to_reward: Vec::new(),
        to_bridge: Vec::new(),
        total: Vec::new(),
    };
    for i in 0..warmup + count {
        send(seq)?;
        let step = source.reward_for_step(seq + 1)?;
        seq += 1;
        if i >= warmup {
            let s = step.sample;
            spans
                .to_reward
                .push(s.published_ns.saturating_sub(s.frame_published_ns) as f64 / NS_PER_US);
            let arrived = s.frame_published_ns + step.latency.as_nanos() as u64;
            spans
                .to_bridge
                .push(arrived.saturating_sub(s.published_ns) as f64 / NS_PER_US);
            spans.total.push(step.latency.as_nanos() as f64 / NS_PER_US);
        }
    }
    Ok(spans)
}
