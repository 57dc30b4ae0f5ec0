//! Dueling Double DQN on CartPole-v1 through the experiment runner: a short run learns far beyond a
//! random policy, two runs of one seed are equal to the bit (networks included), and a run paused and
//! resumed from its checkpoint (networks, optimiser and replay buffer in safetensors files) ends as an
//! unbroken one. The full run (mean return near 500) is in docs/REPRODUCTION.md.

use std::path::{Path, PathBuf};
use tether_bridge::experiment::direct::DirectRun;
use tether_bridge::experiment::load::load_str;
use tether_bridge::experiment::monitor::Silent;
use tether_bridge::learn::ddqn::files::{ONLINE, REPLAY};
use tether_emulator::rng::Rng;
use tether_emulator::world::Env;
use tether_emulator::world::cartpole::CartPole;

/// The short run's experiment: a faster variant of experiments/cartpole-ddqn.toml (64-64, lr 2.5e-3,
/// hard target updates every 100 updates, epsilon over 8k steps), checkpoints every 5 episodes. `{budget}`, `{replay}` are filled in per test.
const SHORT: &str = r#"
name = "cartpole-ddqn-short"
seed = 1
kind = "direct"

[world]
name = "cartpole"

[learner]
name = "ddqn"
hidden = [64, 64]
lr = 2.5e-3
gamma = 0.99
batch = 64
buffer = 20000
learning_starts = 500
target = { kind = "hard", period = 100 }
epsilon = { kind = "linear", start = 1.0, end = 0.02, steps = 8000 }
save_replay = REPLAY

[budget]
steps = BUDGET

[eval]
episodes = 10

[log]
steps = "episode-ends"
window = 20
checkpoint_every = 5
"#;

/// Steps of the learning test (about 40 s of CPU in a debug build).
const LEARN_STEPS: u64 = 25_000;
/// Steps of the determinism and resume tests: enough for hundreds of updates.
const SMALL_STEPS: u64 = 1_500;

fn experiment(budget: u64, replay: bool) -> tether_bridge::experiment::config::Experiment {
    let text = SHORT
        .replace("BUDGET", &budget.to_string())
        .replace("REPLAY", &replay.to_string());
    load_str(&text, "ddqn_cartpole.rs").unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tether-ddqn-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir.join("run")
}

/// Mean return of a uniformly random policy (CartPole's: about 22).
fn random_return(episodes: u64) -> f64 {
    let (mut env, mut dice) = (CartPole::new(99), Rng::new(98));
    let mut total = 0.0;
    for _ in 0..episodes {
        env.reset();
        loop {
            let s = env.step(dice.below(2) as usize).unwrap();
            total += s.reward;
            if s.terminated || s.truncated {
                break;
            }
        }
    }
    total / episodes as f64
}

#[test]
fn a_short_run_learns_far_beyond_a_random_policy() {
    let exp = experiment(LEARN_STEPS, true);
    let mut run = DirectRun::in_memory(&exp).unwrap();
    assert!(run.learn(&mut Silent, None).unwrap());
    let summary = run.finish(&mut Silent).unwrap();
    let eval = summary.eval.expect("an evaluation phase");
    let random = random_return(200);
    eprintln!(
        "after {} steps ({} episodes): greedy mean return {:.1} over {} episodes (random {random:.1}), last {} training episodes {:.1}",
        summary.steps,
        summary.episodes,
        eval.mean_return,
        eval.episodes,
        summary.train.window,
        summary.train.mean_return
    );
    assert!((15.0..30.0).contains(&random), "random policy: {random}");
    assert!(
        eval.mean_return > MIN_RETURN,
        "greedy mean return {} after {LEARN_STEPS} steps",
        eval.mean_return
    );
}

/// What the short run must reach (the fixed seed reaches more; a random policy about 22).
const MIN_RETURN: f64 = 150.0;

fn bytes(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()))
}

fn unbroken(name: &str, replay: bool) -> PathBuf {
    let dir = scratch(name);
    let mut run = DirectRun::create(&experiment(SMALL_STEPS, replay), &dir).unwrap();
    assert!(run.learn(&mut Silent, None).unwrap());
    dir
}

#[test]
fn two_runs_of_a_seed_are_equal_networks_included() {
    let (a, b) = (unbroken("same-a", true), unbroken("same-b", true));
    assert_eq!(bytes(&a, "curve.csv"), bytes(&b, "curve.csv"));
    assert_eq!(bytes(&a, ONLINE), bytes(&b, ONLINE));
    assert_eq!(bytes(&a, REPLAY), bytes(&b, REPLAY));
    // And the seed matters.
    let mut other = experiment(SMALL_STEPS, true);
    other.body.seed = 2;
    let c = scratch("same-c");
    DirectRun::create(&other, &c)
        .unwrap()
        .learn(&mut Silent, None)
        .unwrap();
    assert_ne!(bytes(&a, ONLINE), bytes(&c, ONLINE));
}

#[test]
fn a_paused_run_resumed_with_its_replay_buffer_ends_as_an_unbroken_one() {
    let whole = unbroken("whole", true);
    let dir = scratch("paused");
    let mut run = DirectRun::create(&experiment(SMALL_STEPS, true), &dir).unwrap();
    assert!(
        !run.learn(&mut Silent, Some(12)).unwrap(),
        "paused before the budget"
    );
    drop(run);
    let mut run = DirectRun::resume(&dir).unwrap();
    assert!(run.learn(&mut Silent, None).unwrap());
    assert_eq!(bytes(&whole, "curve.csv"), bytes(&dir, "curve.csv"));
    assert_eq!(bytes(&whole, ONLINE), bytes(&dir, ONLINE));

    // Without the buffer the run resumes too (and refills it before learning again), but not identically.
    let dir = scratch("paused-no-replay");
    let mut run = DirectRun::create(&experiment(SMALL_STEPS, false), &dir).unwrap();
    run.learn(&mut Silent, Some(12)).unwrap();
    assert!(!dir.join(REPLAY).exists());
    let mut run = DirectRun::resume(&dir).unwrap();
    assert!(run.learn(&mut Silent, None).unwrap());
    assert_ne!(bytes(&whole, ONLINE), bytes(&dir, ONLINE));

    // Networks of another moment than checkpoint.json are refused.
    let dir2 = scratch("mismatch");
    let mut run = DirectRun::create(&experiment(SMALL_STEPS, true), &dir2).unwrap();
    run.learn(&mut Silent, Some(12)).unwrap();
    std::fs::copy(whole.join(ONLINE), dir2.join(ONLINE)).unwrap();
    let err = DirectRun::resume(&dir2).unwrap_err().to_string();
    assert!(err.contains("do not belong together"), "{err}");
}
