//! Qbot as a whole: gaits walk, paddling and random actions do not.

use super::*;
use crate::world::Env;

fn exact(legs: Legs) -> QbotConfig {
    QbotConfig {
        slip_noise: 0.0,
        legs,
        ..QbotConfig::default()
    }
}

/// Action of step `t` of a period-3 gait: motor j goes up, up, down two, starting at phase `phase[j]`.
fn gait_action(t: usize, phase: &[usize; 4]) -> usize {
    (0..4)
        .map(|j| usize::from((t + phase[j]) % 3 != 2) << j)
        .sum()
}

fn distance(config: QbotConfig, steps: usize, mut policy: impl FnMut(usize) -> usize) -> f64 {
    let mut env = QbotEnv::new(config, 1).unwrap();
    env.reset();
    for t in 0..steps {
        env.step(policy(t)).unwrap();
    }
    env.pose().x
}

/// Every period-3 gait of the up, up, down-two rhythm (81 phase sets), by distance: run with
/// `cargo test -p tether-emulator --lib qbot::tests::rank_gaits -- --ignored --nocapture`.
#[test]
#[ignore = "a survey, prints the gaits"]
fn rank_gaits() {
    let mut all = Vec::new();
    for code in 0..81 {
        let phase = [code % 3, code / 3 % 3, code / 9 % 3, code / 27];
        let d = distance(exact(Legs::Symmetric), 60, |t| gait_action(t, &phase));
        all.push((d, phase));
    }
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (d, p) in &all {
        println!("{p:?} {d:.4}");
    }
}

/// The hand-written gait: the hind legs in step with each other, the front pair's two motors a third
/// of a cycle apart (motor A leading B), so the front feet trace lift, swing, lower, push.
pub const GAIT: [usize; 4] = [1, 1, 0, 2];

/// Metres the LED moves along the rig over `steps` steps, counting only from step `from` (after the
/// motors have left the centre), and the heading at the end.
fn progress(
    config: QbotConfig,
    seed: u64,
    from: usize,
    steps: usize,
    mut policy: impl FnMut(usize) -> usize,
) -> (f64, f64) {
    let mut env = QbotEnv::new(config, seed).unwrap();
    env.reset();
    let mut start = 0.0;
    for t in 0..steps {
        if t == from {
            start = env.pose().x;
        }
        env.step(policy(t)).unwrap();
    }
    (env.pose().x - start, env.pose().heading)
}

/// One emulated minute at the thesis' half-second step.
const MINUTE: usize = 120;

#[test]
fn the_coordinated_gait_walks_forward_and_keeps_its_heading() {
    for noise in [0.0, 0.05] {
        let config = QbotConfig {
            slip_noise: noise,
            ..QbotConfig::default()
        };
        let (d, heading) = progress(config, 1, 0, MINUTE, |t| gait_action(t, &GAIT));
        // 0.46 m a minute noise-free (the thesis' DDQN gait did about 1 m a minute).
        assert!(d > 0.35, "{d} m in a minute (noise {noise})");
        assert!(heading.abs() < 0.05, "heading {heading}");
        // Other phases walk backwards (the best of them as fast as the gait forwards).
        let (back, _) = progress(config, 1, 0, MINUTE, |t| gait_action(t, &[0, 2, 0, 1]));
        assert!(back < -0.1, "{back}");
    }
}

/// Metres the LED moved between step `from` and the last step at which the motors stood where they
/// stood at `from` (a closed loop in joint space), over `steps` steps.
fn loop_progress(
    config: QbotConfig,
    from: usize,
    steps: usize,
    mut policy: impl FnMut(usize) -> usize,
) -> f64 {
    let mut env = QbotEnv::new(config, 1).unwrap();
    env.reset();
    let mut at = (Positions([0; 4]), 0.0);
    let mut closed = 0.0;
    for t in 0..steps {
        if t == from {
            at = (env.positions(), env.pose().x);
        }
        if t > from && env.positions() == at.0 {
            closed = env.pose().x - at.1;
        }
        env.step(policy(t)).unwrap();
    }
    closed
}

#[test]
fn one_motor_alone_goes_nowhere_whatever_its_rhythm() {
    let exact = exact(Legs::Symmetric);
    let gait = progress(exact, 1, 0, MINUTE, |t| gait_action(t, &GAIT)).0;
    for legs in [Legs::Symmetric, Legs::LongFrontLeft] {
        for j in 0..4 {
            // The other motors pinned at an end of their range (after two steps), motor j paddling
            // randomly, or in the gait's rhythm; measured over whole loops of motor j.
            for pinned_high in [false, true] {
                let rest = if pinned_high { 15 & !(1 << j) } else { 0 };
                let mut dice = crate::rng::Rng::new(9 + j as u64);
                let config = QbotConfig { legs, ..exact };
                let random = loop_progress(config, 3, MINUTE, |_| {
                    rest | usize::from(dice.chance(0.5)) << j
                });
                let rhythm =
                    loop_progress(config, 3, MINUTE, |t| rest | usize::from(t % 3 != 2) << j);
                for d in [random, rhythm] {
                    assert!(
                        d.abs() < 1e-3 * gait,
                        "motor {j} ({legs:?}, others high {pinned_high}): {d} m vs the gait's {gait}"
                    );
                }
            }
        }
    }
    // The gait itself closes a loop every three steps, and gains on each.
    let looped = loop_progress(exact, 3, MINUTE, |t| gait_action(t, &GAIT));
    assert!(looped > 0.8 * gait, "{looped} vs {gait}");
}

#[test]
fn random_actions_do_not_walk() {
    let config = QbotConfig::default();
    let gait = progress(config, 1, 0, MINUTE, |t| gait_action(t, &GAIT)).0;
    let mut dice = crate::rng::Rng::new(5);
    let runs: Vec<f64> = (0..8)
        .map(|s| progress(config, s, 0, MINUTE, |_| dice.below(16) as usize).0)
        .collect();
    let mean = runs.iter().sum::<f64>() / runs.len() as f64;
    assert!(mean.abs() < 0.1 * gait, "random: {runs:?}, gait {gait}");
    assert!(
        runs.iter().all(|d| d.abs() < 0.3 * gait),
        "random: {runs:?}, gait {gait}"
    );
}

#[test]
fn the_longer_front_left_leg_still_walks_with_a_gait() {
    let config = QbotConfig {
        legs: Legs::LongFrontLeft,
        ..QbotConfig::default()
    };
    let (d, heading) = progress(config, 1, 0, MINUTE, |t| gait_action(t, &GAIT));
    assert!(d > 0.1, "{d} m in a minute, heading {heading}");
}

#[test]
fn a_seed_gives_the_same_run_another_seed_another_and_rewards_are_camera_points() {
    let config = QbotConfig::default();
    let run = |seed| {
        let mut env = QbotEnv::new(config, seed).unwrap();
        env.reset();
        let mut total = 0.0;
        for t in 0..60 {
            let step = env.step(gait_action(t, &GAIT)).unwrap();
            total += step.reward;
        }
        (env.pose(), total)
    };
    let (a, ra) = run(3);
    assert_eq!(run(3), (a, ra));
    assert_ne!(run(4).0, a);
    assert!(
        (ra - a.x * task::POINTS_PER_M).abs() < 1e-9,
        "no penalty by default: {ra} vs {}",
        a.x
    );
    // With the penalty, pushing every motor against its lower end costs four times the penalty a step.
    let mut env = QbotEnv::new(
        QbotConfig {
            limit_penalty: 2.0,
            slip_noise: 0.0,
            ..config
        },
        1,
    )
    .unwrap();
    env.reset();
    env.step(0).unwrap();
    let step = env.step(0).unwrap();
    assert_eq!(env.positions(), Positions([0; 4]));
    assert!((step.reward + 8.0).abs() < 1e-9, "{}", step.reward);
    assert_eq!(step.observation, crate::world::Observation::Discrete(0));
    assert!(env.step(16).is_err());
    // 120 steps make an episode; a reset puts the robot back, unless the run is continuous.
    for t in 0..117 {
        assert!(!env.step(gait_action(t, &GAIT)).unwrap().truncated);
    }
    assert!(env.step(0).unwrap().truncated);
    env.reset();
    assert_eq!(env.pose().x, 0.0);
    let mut cont = QbotEnv::new(
        QbotConfig {
            continuous: true,
            observation: ObservationKind::Sensors,
            ..config
        },
        1,
    )
    .unwrap();
    assert_eq!(
        cont.reset(),
        crate::world::Observation::Sensors(vec![0.5; 4])
    );
    for t in 0..120 {
        cont.step(gait_action(t, &GAIT)).unwrap();
    }
    let x = cont.pose().x;
    cont.reset();
    assert_eq!(cont.pose().x, x);
    assert_eq!(cont.state_count(), None);
}

#[test]
fn a_lagging_camera_pays_each_step_for_the_motion_before_it() {
    let config = QbotConfig {
        step_s: 0.25,
        camera_lag_s: 0.3,
        slip_noise: 0.0,
        ..QbotConfig::default()
    };
    let mut lagged = QbotEnv::new(config, 1).unwrap();
    let mut prompt = QbotEnv::new(
        QbotConfig {
            camera_lag_s: 0.0,
            ..config
        },
        1,
    )
    .unwrap();
    lagged.reset();
    prompt.reset();
    let (mut paid_lagged, mut paid_prompt) = (Vec::new(), Vec::new());
    for t in 0..30 {
        paid_lagged.push(lagged.step(gait_action(t, &GAIT)).unwrap().reward);
        paid_prompt.push(prompt.step(gait_action(t, &GAIT)).unwrap().reward);
    }
    assert_eq!(
        lagged.pose(),
        prompt.pose(),
        "the lag changes what is paid, not how it walks"
    );
    assert_eq!(paid_lagged[0], 0.0, "nothing seen yet");
    // The robot moves in the first ~60 ms of a step and rests after: 0.3 s late, step t is paid
    // (nearly all of) step t - 1's motion.
    for t in 2..30 {
        assert!(
            (paid_lagged[t] - paid_prompt[t - 1]).abs() < 0.05 * paid_prompt[t - 1].abs() + 0.01,
            "{t}: {paid_lagged:?} {paid_prompt:?}"
        );
    }
    assert!(
        (lagged.camera_x() - (lagged.pose().x - paid_prompt[29] / task::POINTS_PER_M)).abs() < 1e-3
    );
}

#[test]
fn a_checkpoint_between_episodes_continues_a_continuous_run_exactly() {
    let config = QbotConfig {
        continuous: true,
        camera_lag_s: 0.3,
        step_s: 0.25,
        ..QbotConfig::default()
    };
    let run = |env: &mut QbotEnv, from: usize| -> Vec<f64> {
        env.reset();
        (from..from + 50)
            .map(|t| env.step(gait_action(t, &GAIT)).unwrap().reward)
            .collect()
    };
    let mut whole = QbotEnv::new(config, 7).unwrap();
    run(&mut whole, 0);
    let saved = whole.save().unwrap();
    let second = run(&mut whole, 50);
    let mut resumed = QbotEnv::new(config, 7).unwrap();
    resumed.load(&saved).unwrap();
    assert_eq!(run(&mut resumed, 50), second);
    assert_eq!(resumed.pose(), whole.pose());
    // Another configuration's checkpoint, or a damaged one, is refused.
    let mut other = QbotEnv::new(
        QbotConfig {
            positions: 9,
            ..config
        },
        7,
    )
    .unwrap();
    assert!(other.load(&saved).is_err());
    let mut damaged = saved.clone();
    damaged["body"]["angle"][0] = serde_json::json!(90.0);
    assert!(resumed.load(&damaged).is_err());
    assert!(resumed.load(&serde_json::json!({"world": "qbot"})).is_err());
}
