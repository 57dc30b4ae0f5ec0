//! The camera reward as an experiment's reward source: Qbot runs with `reward = "camera"` over the real
//! `tether-camera --sim` and `tether-reward` processes (started by the world as children, found next to
//! this test's executable), checked step by step against the world's own exact displacement reward, and
//! a run with no pipeline at all failing with the error that says what is missing.
use tether_bridge::experiment::direct::DirectRun;
use tether_bridge::experiment::monitor::Silent;
use tether_bridge::experiment::{Experiment, ExperimentError, load_str, registry};
use tether_emulator::rng::Rng;
use tether_emulator::world::{Env, EnvError};

/// The camera experiment shipped in experiments/.
const CAMERA_TOML: &str = include_str!("../../../experiments/qbot-qlite-camera.toml");
/// Steps compared one by one (a few emulated seconds, enough for many gait motions).
const COMPARED_STEPS: u64 = 60;
/// Steps per episode of the short runs: the LED stays well inside the 1.6 m view.
const SHORT_EPISODE: &str = "episode_steps = 30";
/// How far a step's camera reward may be from the exact one, in metres of LED travel: the binary
/// mask's centroid on the 1 cm pixels of the 160 x 120 frame moves in sub-pixel jumps and noise flips
/// edge pixels (the pipeline test allows the same).
const TOLERANCE_M: f64 = 0.006;

fn experiment(edits: &[(&str, &str)]) -> Experiment {
    let mut text = CAMERA_TOML.replace("episode_steps = 120", SHORT_EPISODE);
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replace(from, to);
    }
    load_str(&text, "qbot-qlite-camera.toml (test)").unwrap()
}

fn world(exp: &Experiment, reward: &str, seed: u64) -> Box<dyn Env> {
    let mut params = exp.world.params.clone();
    params.insert("reward".into(), reward.into());
    registry::world("qbot")
        .unwrap()
        .build(&params, seed)
        .unwrap()
}

#[test]
fn camera_rewards_match_the_worlds_exact_displacement() {
    let exp = experiment(&[]);
    let per_m = exp.world.params["reward_per_m"].as_float().unwrap();
    let mut exact = world(&exp, "world", 3);
    let mut camera = world(&exp, "camera", 3);
    let mut actions = Rng::new(11);
    let (mut sum_exact, mut sum_camera, mut worst) = (0.0, 0.0, 0.0_f64);
    let mut measured = 0;
    for episode in 0..2 {
        assert_eq!(exact.reset(), camera.reset());
        for k in 0..COMPARED_STEPS / 2 {
            let a = actions.below(exact.action_count() as u64) as usize;
            let e = exact.step(a).unwrap();
            let c = camera
                .step(a)
                .unwrap_or_else(|err| panic!("episode {episode} step {k}: {err}"));
            assert_eq!(e.observation, c.observation);
            let off = (c.reward - e.reward).abs() / per_m;
            worst = worst.max(off);
            assert!(
                off < TOLERANCE_M,
                "episode {episode} step {k}: camera {} exact {}",
                c.reward,
                e.reward
            );
            // The camera measured it: a reward equal to the world's to the bit would be the world's own.
            measured += usize::from(c.reward != e.reward);
            sum_exact += e.reward;
            sum_camera += c.reward;
        }
    }
    eprintln!(
        "camera vs exact over {COMPARED_STEPS} steps: {sum_camera:.2} vs {sum_exact:.2} points, worst step {:.2} mm",
        worst * 1e3
    );
    assert!(
        measured as u64 > COMPARED_STEPS / 2,
        "only {measured} steps differ from the exact reward"
    );
    // The steps moved the robot: the comparison is not of zeros.
    assert!(sum_exact.abs() / per_m > 0.02, "{sum_exact}");
    assert!(
        (sum_camera - sum_exact).abs() / per_m < 2.0 * TOLERANCE_M,
        "{sum_camera} vs {sum_exact}"
    );
}

#[test]
fn a_short_qlite_run_learns_from_the_camera() {
    let exp = experiment(&[("episodes = 30", "episodes = 2")]);
    let mut run = DirectRun::in_memory(&exp).unwrap();
    assert!(run.learn(&mut Silent, None).unwrap());
    let summary = run.summary();
    assert_eq!(summary.episodes, 2, "{summary:?}");
    assert_eq!(summary.steps, 60, "{summary:?}");
    assert!(summary.train.mean_return.is_finite(), "{summary:?}");
}

#[test]
fn no_reward_process_stops_the_run_with_a_clear_error() {
    let prefix = format!("tether-test/{}/absent", std::process::id());
    let exp = experiment(&[
        (
            "spawn_camera = true",
            &format!("spawn_camera = false\ncamera_prefix = \"{prefix}\""),
        ),
        ("camera_timeout_s = 60.0", "camera_timeout_s = 1.0"),
    ]);
    let mut run = DirectRun::in_memory(&exp).unwrap();
    let err = run.learn(&mut Silent, None).unwrap_err();
    assert!(
        matches!(err, ExperimentError::Env(EnvError::Reward { .. })),
        "{err:?}"
    );
    let text = err.to_string();
    assert!(
        text.contains("no reward publisher") && text.contains("tether-reward"),
        "{text}"
    );
}

#[test]
fn bad_reward_settings_are_refused_before_anything_starts() {
    let build = |edits: &[(&str, &str)]| {
        let mut text = CAMERA_TOML.to_owned();
        for (from, to) in edits {
            text = text.replace(from, to);
        }
        match load_str(&text, "bad") {
            Ok(_) => panic!("{edits:?} was accepted"),
            Err(err) => err.to_string(),
        }
    };
    let text = build(&[("reward = \"camera\"", "reward = \"sonar\"")]);
    assert!(text.contains("use world or camera"), "{text}");
    let text = build(&[(
        "reward = \"camera\"",
        "reward = \"camera\"\ncamera_lag_s = 0.3",
    )]);
    assert!(text.contains("camera_lag_s must be 0"), "{text}");
    let text = build(&[("camera_timeout_s = 60.0", "camera_timeout_s = -1.0")]);
    assert!(text.contains("camera_timeout_s -1"), "{text}");
    let text = build(&[("spawn_camera = true", "spawn_cameras = true")]);
    assert!(text.contains("spawn_cameras"), "{text}");
}
