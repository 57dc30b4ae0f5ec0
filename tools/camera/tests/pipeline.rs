//! The camera reward end to end: a scripted pose path published from this test (the world), the real
//! `tether-camera --sim` and `tether-reward` binaries as child processes over iceoryx2, and the bridge's
//! `CameraReward` turning their samples into step rewards. Each is killed with SIGKILL mid-run and
//! restarted; the bridge must report the stream stale, pause, and resume with correct rewards.
//!
//! Every test uses its own service prefix (pid + test name), so parallel tests never share memory.
//! Nothing asserts how fast anything is: timeouts are generous and only content is checked.
use std::cell::RefCell;
use std::process::{Child, Command, Stdio};
use std::rc::Rc;
use std::time::{Duration, Instant};

use tether_bridge::reward::{
    CameraLink, CameraReward, HealthEvent, PosePublisher, RewardConfig, RewardError, RewardSource,
    Services, StaleReason, WaitMode,
};

/// Seconds to nanoseconds.
const NS: u64 = 1_000_000_000;
/// The scripted path starts at this world time; the warm-up's still poses come before it.
const PATH_START_NS: u64 = 100 * NS;
/// World time of one learner step (the thesis' 0.25 s step).
const STEP_NS: u64 = NS / 4;
/// Poses the world publishes per step (frames for motion blur; the last is at the step's end).
const POSES_PER_STEP: u64 = 5;
/// Forward progress per step: 3 cm, 3 pixels at the default calibration.
const STEP_M: f64 = 0.03;
/// Where the robot's LED starts.
const START_X_M: f64 = 0.0;
/// Steps of the path (the LED stays in view: 0.0 + 36 * 0.03 = 1.08 m < 1.4 m).
const STEPS: u64 = 36;
/// Step at whose start the reward process is killed.
const KILL_REWARD_AT: u64 = 12;
/// Step at whose start the camera process is killed.
const KILL_CAMERA_AT: u64 = 24;
/// How far a step's reward may be from the path's: the binary mask's centroid moves in sub-pixel jumps,
/// noise flips edge pixels, and a restarted camera renders its first frame without motion blur.
const TOLERANCE_M: f64 = 0.006;
/// Generous limits: a loaded 2-core machine may be slow, never wrong.
const STALE_AFTER: Duration = Duration::from_secs(2);
const TIMEOUT: Duration = Duration::from_secs(120);

fn prefix(test: &str) -> String {
    format!("tether-test/{}/{test}", std::process::id())
}

/// A child process killed when dropped, so a failing test leaves nothing running.
struct Proc(Child);

impl Drop for Proc {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn camera(prefix: &str) -> Proc {
    let child = Command::new(env!("CARGO_BIN_EXE_tether-camera"))
        .args([
            "--sim",
            "--service",
            prefix,
            "--seed",
            "7",
            "--lag-ms",
            "20",
        ])
        .stdin(Stdio::null())
        .spawn()
        .unwrap();
    Proc(child)
}

fn reward(prefix: &str) -> Proc {
    let child = Command::new(env!("CARGO_BIN_EXE_tether-reward"))
        .args(["--service", prefix])
        .stdin(Stdio::null())
        .spawn()
        .unwrap();
    Proc(child)
}

/// Where the scripted robot's LED is at world time `t_ns` (forward at constant speed, bobbing a little).
fn led_at(t_ns: u64) -> (f64, f64) {
    let steps = (t_ns - PATH_START_NS) as f64 / STEP_NS as f64;
    (START_X_M + STEP_M * steps, 0.01 * (steps * 2.0).sin())
}

#[derive(Default)]
struct Pipeline {
    camera: Option<Proc>,
    reward: Option<Proc>,
    /// Which process the test killed and the health callback must restart.
    killed: Option<&'static str>,
    events: Vec<HealthEvent>,
}

/// Publishes still poses until the first sample makes it through both processes; returns the next
/// free world time.
fn warm_up(world: &mut PosePublisher, source: &mut CameraReward) -> u64 {
    let started = Instant::now();
    let mut t = PATH_START_NS - 10 * NS;
    loop {
        world.publish(t, START_X_M, 0.0).unwrap();
        std::thread::sleep(Duration::from_millis(50));
        if source.poll().unwrap().is_some() {
            return t;
        }
        assert!(
            started.elapsed() < TIMEOUT,
            "no reward sample from the pipeline within {TIMEOUT:?}"
        );
        t += 1_000_000;
    }
}

#[test]
fn rewards_follow_the_path_and_survive_killed_processes() {
    let prefix = prefix("follow");
    let services = Services::new(&prefix).unwrap();
    let config = RewardConfig {
        stale_after: STALE_AFTER,
        timeout: TIMEOUT,
        wait: WaitMode::Blocking,
    };
    let mut link = CameraLink::connect(&services, "test", config).unwrap();
    let state = Rc::new(RefCell::new(Pipeline::default()));
    {
        let state = Rc::clone(&state);
        let prefix = prefix.clone();
        // The supervisor's part: restart the killed process once the bridge has said the stream is stale.
        link.reward.on_health(Box::new(move |event| {
            let mut s = state.borrow_mut();
            s.events.push(*event);
            if matches!(event, HealthEvent::Stale { .. }) {
                match s.killed.take() {
                    Some("reward") => s.reward = Some(reward(&prefix)),
                    Some("camera") => s.camera = Some(camera(&prefix)),
                    _ => {}
                }
            }
        }));
    }
    state.borrow_mut().camera = Some(camera(&prefix));
    state.borrow_mut().reward = Some(reward(&prefix));
    warm_up(&mut link.pose, &mut link.reward);

    // The path's start: the first reward only sets the baseline.
    let (x, y) = led_at(PATH_START_NS);
    link.pose.publish(PATH_START_NS, x, y).unwrap();
    let first = link.reward_for_step(PATH_START_NS).unwrap();
    assert!(first.baseline && first.reward_m == 0.0);
    assert!(
        (first.sample.position_m[0] - START_X_M).abs() < TOLERANCE_M,
        "{first:?}"
    );

    let mut rewards = Vec::new();
    for k in 1..=STEPS {
        if k == KILL_REWARD_AT || k == KILL_CAMERA_AT {
            let which = if k == KILL_REWARD_AT {
                "reward"
            } else {
                "camera"
            };
            let mut s = state.borrow_mut();
            let proc = if which == "reward" {
                s.reward.take()
            } else {
                s.camera.take()
            };
            let mut proc = proc.unwrap();
            proc.0.kill().unwrap(); // SIGKILL: no chance to clean up its shared memory
            proc.0.wait().unwrap();
            s.killed = Some(which);
        }
        let end = PATH_START_NS + k * STEP_NS;
        for j in 1..=POSES_PER_STEP {
            let t = end - STEP_NS + j * STEP_NS / POSES_PER_STEP;
            let (x, y) = led_at(t);
            link.pose.publish(t, x, y).unwrap();
        }
        let step = link
            .reward_for_step(end)
            .unwrap_or_else(|e| panic!("step {k}: {e}"));
        assert!(
            step.sample.is_valid() && step.sample.frame_ns >= end,
            "step {k}: {step:?}"
        );
        let (x, y) = led_at(end);
        assert!(
            (step.sample.position_m[0] - x).abs() < TOLERANCE_M,
            "step {k}: x {x}, {step:?}"
        );
        assert!(
            (step.sample.position_m[1] - y).abs() < TOLERANCE_M,
            "step {k}: y {y}, {step:?}"
        );
        if step.sample.has_displacement() && step.sample.frames_skipped == 0 {
            let per_frame = STEP_M / POSES_PER_STEP as f64;
            assert!(
                (step.sample.displacement_m - per_frame).abs() < TOLERANCE_M,
                "step {k}: {step:?}"
            );
        }
        rewards.push((k, step.reward_m, step.paused));
    }
    for &(k, r, _) in &rewards {
        assert!(
            (r - STEP_M).abs() < TOLERANCE_M,
            "step {k}: reward {r} m, the path moved {STEP_M} m; all: {rewards:?}"
        );
    }
    let total: f64 = rewards.iter().map(|r| r.1).sum();
    assert!(
        (total - STEP_M * STEPS as f64).abs() < TOLERANCE_M,
        "total {total}"
    );

    // Both kills were seen as stale, with the right diagnosis, then resumed, on the killed steps.
    let s = state.borrow();
    let stale_on = |k: u64| PATH_START_NS + k * STEP_NS;
    assert!(
        s.events.contains(&HealthEvent::Stale {
            step_end_ns: stale_on(KILL_REWARD_AT),
            reason: StaleReason::PublisherGone
        }),
        "{:?}",
        s.events
    );
    assert!(
        s.events.iter().any(
            |e| matches!(e, HealthEvent::Stale { step_end_ns, reason: StaleReason::Lagging { .. } }
            if *step_end_ns == stale_on(KILL_CAMERA_AT))
        ),
        "{:?}",
        s.events
    );
    for k in [KILL_REWARD_AT, KILL_CAMERA_AT] {
        assert!(
            s.events.iter().any(|e| matches!(e, HealthEvent::Resumed { step_end_ns, .. } if *step_end_ns == stale_on(k))),
            "no resume on step {k}: {:?}",
            s.events
        );
        assert!(
            rewards[(k - 1) as usize].2.is_some(),
            "step {k} was not paused: {rewards:?}"
        );
    }
    assert!(s.killed.is_none(), "a killed process was never restarted");
    let stats = link.reward.stats();
    assert!(stats.restarts >= 1, "{stats:?}");
    drop(s);
    // Kill the children before this process' nodes go, so those nodes reclaim the children's memory.
    let (camera, reward) = {
        let mut s = state.borrow_mut();
        (s.camera.take(), s.reward.take())
    };
    drop((camera, reward));
    drop(link);
}

#[test]
fn no_reward_process_is_a_timeout_that_says_so() {
    let services = Services::new(&prefix("nobody")).unwrap();
    let config = RewardConfig {
        stale_after: Duration::from_millis(100),
        timeout: Duration::from_millis(300),
        wait: WaitMode::BusyPoll,
    };
    let mut source = CameraReward::connect(&services, "test-bridge", config).unwrap();
    match source.reward_for_step(NS) {
        Err(RewardError::Timeout {
            reason: StaleReason::PublisherGone,
            step_end_ns: NS,
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    let events: Vec<_> = source.health_events().copied().collect();
    assert_eq!(
        events,
        [HealthEvent::Stale {
            step_end_ns: NS,
            reason: StaleReason::PublisherGone
        }]
    );
    let text = source.reward_for_step(NS).unwrap_err().to_string();
    assert!(
        text.contains("tether-reward") && text.contains("tether camera --sim"),
        "{text}"
    );
}

#[test]
fn a_dark_scene_is_reported_as_led_not_visible() {
    // The LED is off screen: the reward process publishes samples, all without it.
    let prefix = prefix("dark");
    let services = Services::new(&prefix).unwrap();
    let mut world = PosePublisher::connect(&services, "test-world").unwrap();
    let config = RewardConfig {
        stale_after: Duration::from_millis(100),
        timeout: Duration::from_millis(500),
        wait: WaitMode::Blocking,
    };
    let mut source = CameraReward::connect(&services, "test-bridge", config).unwrap();
    let _camera = camera(&prefix);
    let _reward = reward(&prefix);
    let started = Instant::now();
    let mut t = NS;
    // Publish until a sample made it through (content, not time, says the pipeline is up); it stays
    // pending in the source, so asking for its step finds it, without the LED.
    let seen = loop {
        world.publish(t, -5.0, 0.0).unwrap();
        std::thread::sleep(Duration::from_millis(50));
        if let Some(s) = source.poll().unwrap() {
            break s;
        }
        assert!(started.elapsed() < TIMEOUT, "no sample from the pipeline");
        t += 1_000_000;
    };
    assert!(!seen.is_valid(), "{seen:?}");
    let err = source.reward_for_step(seen.frame_ns).unwrap_err();
    assert!(
        matches!(
            err,
            RewardError::Timeout {
                reason: StaleReason::LedNotVisible,
                ..
            }
        ),
        "{err}"
    );
    assert!(
        err.to_string().contains("the LED is not in the frames"),
        "{err}"
    );
    assert!(source.stats().invalid >= 1, "{:?}", source.stats());
}
