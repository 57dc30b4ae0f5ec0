//! CartPole-v1 against gymnasium itself: from the same initial states and the same action sequences, our
//! world and gymnasium's (tests/gym/cartpole_trajectory.py replays them) give the same trajectories: the
//! full-precision state to 1e-9 at every step, the float32 observations, rewards, terminated and truncated
//! flags. Episodes of random actions (they fall within tens of steps) and of a balancing controller (they
//! reach the 500-step limit) are both replayed. Needs python3 with gymnasium: `.ci/run` installs
//! gymnasium==1.2.3 in target/gym-venv and runs this with `--ignored` ($TETHER_PYTHON names the venv's
//! python3); without it the test fails, naming the pip command.

use std::io::Write;
use std::process::{Command, Stdio};

use serde_json::{Value, json};
use tether_emulator::rng::Rng;
use tether_emulator::world::cartpole::{self, CartPole};
use tether_emulator::world::{Env, Observation};
use tether_tests::repo_root;

/// The gymnasium release the dynamics were checked against (FACTS.md).
const GYMNASIUM_VERSION: &str = "1.2.3";
/// Largest difference allowed between the two states: the two sides' `sin` / `cos` may round their last
/// bit differently, and the difference grows along a trajectory.
const STATE_TOLERANCE: f64 = 1e-9;
/// Episodes of each kind (random actions, the balancing controller).
const EPISODES: usize = 10;

fn python() -> String {
    std::env::var("TETHER_PYTHON").unwrap_or_else(|_| "python3".to_owned())
}

/// One of our episodes: its initial state, the actions taken, and what each step gave.
struct Ours {
    state: [f64; 4],
    actions: Vec<usize>,
    states: Vec<[f64; 4]>,
    observations: Vec<Vec<f64>>,
    flags: Vec<(f64, bool, bool)>,
}

/// An episode from a fresh reset: actions from `policy` (given the state) until it ends.
fn run(env: &mut CartPole, mut policy: impl FnMut(&[f64; 4]) -> usize) -> Ours {
    env.reset();
    let state = env.state();
    let mut ours = Ours {
        state,
        actions: vec![],
        states: vec![],
        observations: vec![],
        flags: vec![],
    };
    loop {
        let a = policy(&env.state());
        let step = env.step(a).expect("an action in range");
        ours.actions.push(a);
        ours.states.push(env.state());
        let Observation::Sensors(obs) = step.observation else {
            panic!("cartpole gives sensors")
        };
        ours.observations.push(obs);
        ours.flags
            .push((step.reward, step.terminated, step.truncated));
        if step.terminated || step.truncated {
            return ours;
        }
    }
}

fn float(v: &Value) -> f64 {
    v.as_str()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("a float as a repr string, got {v}"))
}

fn gymnasium(episodes: &[Ours]) -> Value {
    let input: Vec<Value> = episodes
        .iter()
        .map(|e| json!({ "state": e.state, "actions": e.actions }))
        .collect();
    let script = repo_root().join("tests/gym/cartpole_trajectory.py");
    let mut child = Command::new(python())
        .arg(&script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("running {}: {e}", python()));
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(Value::Array(input).to_string().as_bytes())
        .expect("writing");
    let out = child.wait_with_output().expect("the script runs");
    assert!(
        out.status.success(),
        "{} {} failed ({}): is gymnasium installed? python3 -m pip install gymnasium=={GYMNASIUM_VERSION}\n{}",
        python(),
        script.display(),
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("the script prints JSON")
}

#[test]
#[ignore = "oracle: gymnasium from PyPI, run from .ci/run"]
fn trajectories_equal_gymnasiums_from_the_same_state_and_actions() {
    let mut env = CartPole::new(2026);
    let mut dice = Rng::new(7);
    let mut episodes: Vec<Ours> = (0..EPISODES)
        .map(|_| run(&mut env, |_| dice.below(2) as usize))
        .collect();
    // Push toward where the pole falls: long episodes, up to the time limit.
    episodes.extend((0..EPISODES).map(|_| run(&mut env, |s| usize::from(s[2] + 0.5 * s[3] > 0.0))));
    assert!(
        episodes
            .iter()
            .any(|e| e.actions.len() == cartpole::TIME_LIMIT as usize),
        "the controller's episodes reach the time limit"
    );

    let g = gymnasium(&episodes);
    assert_eq!(g["gymnasium"], GYMNASIUM_VERSION);
    let theirs = g["episodes"].as_array().expect("episodes");
    assert_eq!(theirs.len(), episodes.len());
    let (mut steps, mut worst) = (0, 0.0f64);
    for (n, (ours, theirs)) in episodes.iter().zip(theirs).enumerate() {
        let theirs = theirs.as_array().expect("steps");
        assert_eq!(
            theirs.len(),
            ours.actions.len(),
            "episode {n}: gymnasium's ended after another number of steps"
        );
        for (t, step) in theirs.iter().enumerate() {
            let state: Vec<f64> = step["state"]
                .as_array()
                .expect("a state")
                .iter()
                .map(float)
                .collect();
            for (a, b) in state.iter().zip(ours.states[t]) {
                worst = worst.max((a - b).abs());
                assert!(
                    (a - b).abs() <= STATE_TOLERANCE,
                    "episode {n} step {t}: state {:?} here, {state:?} there",
                    ours.states[t]
                );
            }
            let obs: Vec<f64> = step["obs"]
                .as_array()
                .expect("an observation")
                .iter()
                .map(float)
                .collect();
            for (a, b) in obs.iter().zip(&ours.observations[t]) {
                // float32 roundings of states 1e-9 apart: equal, or one float32 ulp apart at worst.
                assert!(
                    (a - b).abs() <= f64::from(f32::EPSILON) * a.abs().max(1.0),
                    "episode {n} step {t}: obs"
                );
            }
            let flags = (
                step["reward"].as_f64().expect("a reward"),
                step["terminated"] == true,
                step["truncated"] == true,
            );
            assert_eq!(
                flags, ours.flags[t],
                "episode {n} step {t}: (reward, terminated, truncated)"
            );
            steps += 1;
        }
    }
    assert!(steps > EPISODES * 100, "compared {steps} steps");
    eprintln!(
        "compared {steps} steps of {} episodes; largest state difference {worst:e}",
        episodes.len()
    );
}
