//! PAS in maze 1 (Holland & Snaith, 001_ee37ad2118b7b94f.txt): "in the initial trials the robot ...
//! consistently learn[ed] over the course of twenty or thirty trials to reach the goal state in around
//! 15 steps (we believe the practical minimum number of steps for this maze to be 13)".
//!
//! Each learner runs trials in maze 1 ([`HollandMaze`], start heading random per trial, a trial ends at
//! a reinforcement: N1, N2 or P, or at the step cap), for several fixed seeds. A trial's steps are the
//! learner's decisions. Figures for docs/REPRODUCTION.md: `cargo test -p tether-bridge --test pas_maze1
//! -- --nocapture`.

use tether_bridge::learn::dyna_q::{DynaQ, DynaQConfig};
use tether_bridge::learn::pas::{PasConfig, PasLearner};
use tether_bridge::learn::q::{Exploration, QConfig, QLearner};
use tether_bridge::learn::{Learner, Schedule, Transition};
use tether_emulator::world::Env;
use tether_emulator::world::holland_maze::{HollandMaze, MazeConfig};

/// Trials per run.
const TRIALS: usize = 60;
/// Seeds per learner.
const SEEDS: [u64; 8] = [1, 2, 3, 4, 5, 6, 7, 8];

/// How a trial ended.
#[derive(Debug, Clone, Copy, PartialEq)]
enum End {
    Positive,
    Negative,
    Cap,
}

fn trial(learner: &mut dyn Learner, env: &mut HollandMaze) -> (u32, End) {
    let mut s = env.reset().discrete().expect("discrete percepts");
    let mut steps = 0;
    loop {
        let a = learner.select(s).unwrap();
        let out = env.step(a).unwrap();
        let next = out.observation.discrete().unwrap();
        learner
            .learn(&Transition {
                state: s,
                action: a,
                reward: out.reward,
                next_state: next,
                terminal: out.terminated,
            })
            .unwrap();
        steps += 1;
        s = next;
        if out.terminated || out.truncated {
            learner.end_episode().unwrap();
            let end = if out.truncated {
                End::Cap
            } else if out.reward > 0.0 {
                End::Positive
            } else {
                End::Negative
            };
            return (steps, end);
        }
    }
}

fn run(make: &dyn Fn(u64) -> Box<dyn Learner>, seed: u64) -> Vec<(u32, End)> {
    let mut learner = make(seed);
    let mut env = HollandMaze::new(MazeConfig::default(), seed ^ 0x5eed).unwrap();
    (0..TRIALS)
        .map(|_| trial(learner.as_mut(), &mut env))
        .collect()
}

/// What a window of trials shows, over all seeds.
#[derive(Debug, Clone, Copy)]
struct Window {
    /// Share of the trials that reached P.
    at_p: f64,
    /// Mean steps of the trials that reached P (NaN if none did).
    steps_at_p: f64,
    /// All steps of the window over the number of times P was reached: the robot's cost of a goal,
    /// failed trials included (infinite if P was never reached).
    steps_per_goal: f64,
}

fn summary(runs: &[Vec<(u32, End)>], range: std::ops::Range<usize>) -> Window {
    let picked: Vec<(u32, End)> = runs
        .iter()
        .flat_map(|r| r[range.clone()].iter().copied())
        .collect();
    let wins: Vec<u32> = picked
        .iter()
        .filter(|t| t.1 == End::Positive)
        .map(|t| t.0)
        .collect();
    let all: f64 = picked.iter().map(|t| f64::from(t.0)).sum();
    let won: f64 = wins.iter().map(|&s| f64::from(s)).sum();
    Window {
        at_p: wins.len() as f64 / picked.len() as f64,
        steps_at_p: if wins.is_empty() {
            f64::NAN
        } else {
            won / wins.len() as f64
        },
        steps_per_goal: if wins.is_empty() {
            f64::INFINITY
        } else {
            all / wins.len() as f64
        },
    }
}

fn pas(config: PasConfig) -> impl Fn(u64) -> Box<dyn Learner> {
    move |seed| Box::new(PasLearner::new(config, seed).unwrap())
}

fn dyna(config: DynaQConfig) -> impl Fn(u64) -> Box<dyn Learner> {
    move |seed| Box::new(DynaQ::new(8, 4, config, seed).unwrap())
}

fn q_learning(seed: u64) -> Box<dyn Learner> {
    let config = QConfig {
        alpha: 0.5,
        gamma: 0.9,
        init: 0.0,
        exploration: Exploration::EpsilonGreedy {
            epsilon: Schedule::Constant { value: 0.1 },
        },
    };
    Box::new(QLearner::new(8, 4, config, seed).unwrap())
}

/// Windows of trials: the first ten, trials 21-30 (the paper's "twenty or thirty trials") and 31-60.
const WINDOWS: [std::ops::Range<usize>; 3] = [0..10, 20..30, 30..60];

fn measure(name: &str, make: &dyn Fn(u64) -> Box<dyn Learner>) -> [Window; 3] {
    let runs: Vec<_> = SEEDS.iter().map(|&s| run(make, s)).collect();
    let w = WINDOWS.map(|r| summary(&runs, r));
    let cell = |w: &Window| {
        format!(
            "{:3.0} % {:5.1} {:6.1}",
            w.at_p * 100.0,
            w.steps_at_p,
            w.steps_per_goal
        )
    };
    println!(
        "| {name:<36} | {} | {} | {} |",
        cell(&w[0]),
        cell(&w[1]),
        cell(&w[2])
    );
    w
}

#[test]
fn pas_learns_maze_1_in_tens_of_trials_and_the_baselines_do_not() {
    println!(
        "trials:                                  1-10 (at P, steps at P, steps per goal) | 21-30 | 31-60"
    );
    let full = measure(
        "PAS (generalisation + world model)",
        &pas(PasConfig::default()),
    );
    let no_model = measure(
        "PAS, no world model",
        &pas(PasConfig {
            world_model: false,
            ..PasConfig::default()
        }),
    );
    let no_gen = measure(
        "PAS, no generalisation",
        &pas(PasConfig {
            generalise: false,
            ..PasConfig::default()
        }),
    );
    let plain = measure(
        "PAS, neither",
        &pas(PasConfig {
            generalise: false,
            world_model: false,
            ..PasConfig::default()
        }),
    );
    let short = measure(
        "PAS, depth 3 (4 percepts)",
        &pas(PasConfig {
            depth: 3,
            similarity: 5,
            ..PasConfig::default()
        }),
    );
    let free = measure(
        "PAS, all 4 actions (no constraint)",
        &pas(PasConfig {
            constrain: false,
            ..PasConfig::default()
        }),
    );
    let dyna_pas = measure(
        "Dyna-Q on PAS states (n = 10)",
        &dyna(DynaQConfig {
            history: 4,
            ..DynaQConfig::default()
        }),
    );
    let dyna_pas50 = measure(
        "Dyna-Q on PAS states (n = 50)",
        &dyna(DynaQConfig {
            history: 4,
            planning_steps: 50,
            ..DynaQConfig::default()
        }),
    );
    let dyna_p = measure("Dyna-Q on percepts (n = 10)", &dyna(DynaQConfig::default()));
    let q = measure("Q-learning on percepts", &q_learning);

    // The paper: over twenty or thirty trials, to the goal in around 15 steps (13 the practical minimum;
    // ours is 9 to 11 by start heading). PAS: from trial 31 on, nearly every trial reaches P, in at most
    // 15 steps on average, and a goal costs at most 16 steps with the failures counted.
    let late = full[2];
    assert!(late.at_p >= 0.95, "{late:?}");
    assert!((9.0..=15.0).contains(&late.steps_at_p), "{late:?}");
    assert!(late.steps_per_goal <= 16.0, "{late:?}");
    // It learned: at first most trials end at N1 or N2, and a goal costs several times more.
    let first = full[0];
    assert!(first.at_p <= 0.5, "{first:?}");
    assert!(
        first.steps_per_goal >= 3.0 * late.steps_per_goal,
        "{first:?} vs {late:?}"
    );
    // By trials 21-30 the world model has made most of the difference.
    assert!(
        full[1].at_p >= no_model[1].at_p + 0.2,
        "{:?} vs {:?}",
        full[1],
        no_model[1]
    );
    // Four percepts of memory are not enough to tell the two junctions apart reliably.
    assert!(short[2].at_p <= late.at_p - 0.3, "{:?}", short[2]);
    // Percept-only learners cannot: both T-junctions look the same (WALL_AHEAD) and need opposite turns.
    for w in [dyna_p[2], q[2]] {
        assert!(w.at_p <= 0.35, "{w:?}");
    }
    // Dyna-Q on the same sequence states, exploring epsilon-greedily over all four actions and planning
    // from random remembered experiences, is far behind by trials 21-30.
    for w in [dyna_pas[1], dyna_pas50[1]] {
        assert!(full[1].at_p >= w.at_p + 0.3, "{:?} vs {w:?}", full[1]);
    }
    let _ = (no_gen, plain, free);
}

/// One run trial by trial with its percepts and actions: `SEED=2 cargo test -p tether-bridge --test
/// pas_maze1 trace -- --ignored --nocapture`.
#[test]
#[ignore = "a trace to read, not a check"]
fn trace_one_run() {
    use tether_emulator::world::holland_maze::{Action, Percept};
    let seed: u64 = std::env::var("SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let mut l = PasLearner::new(PasConfig::default(), seed).unwrap();
    let mut env = HollandMaze::new(MazeConfig::default(), seed ^ 0x5eed).unwrap();
    for t in 1..=TRIALS {
        let mut s = env.reset().discrete().unwrap();
        let mut path = Vec::new();
        loop {
            let a = l.select(s).unwrap();
            path.push(format!(
                "{:?}/{:?}",
                Percept::from_index(s).unwrap(),
                Action::from_index(a).unwrap()
            ));
            let out = env.step(a).unwrap();
            let next = out.observation.discrete().unwrap();
            l.learn(&Transition {
                state: s,
                action: a,
                reward: out.reward,
                next_state: next,
                terminal: out.terminated,
            })
            .unwrap();
            s = next;
            if out.terminated || out.truncated {
                l.end_episode().unwrap();
                println!(
                    "{t:3} {:3} steps r={:+} states={:3} {}",
                    path.len(),
                    out.reward,
                    l.states_seen(),
                    path.join(" ")
                );
                break;
            }
        }
    }
}

/// PAS parameters around the defaults: `cargo test -p tether-bridge --test pas_maze1 sweep -- --ignored
/// --nocapture`.
#[test]
#[ignore = "a parameter sweep for the docs, not a check"]
fn sweep_pas_parameters() {
    let base = PasConfig::default();
    let variants: Vec<(&str, PasConfig)> = vec![
        ("default", base),
        (
            "threshold 0.2",
            PasConfig {
                threshold: 0.2,
                ..base
            },
        ),
        (
            "threshold 0.01",
            PasConfig {
                threshold: 0.01,
                ..base
            },
        ),
        (
            "temperature 0.1",
            PasConfig {
                temperature: 0.1,
                ..base
            },
        ),
        (
            "temperature 0.5",
            PasConfig {
                temperature: 0.5,
                ..base
            },
        ),
        (
            "model_alpha 0.5",
            PasConfig {
                model_alpha: 0.5,
                ..base
            },
        ),
        ("alpha 1", PasConfig { alpha: 1.0, ..base }),
        ("alpha 0.3", PasConfig { alpha: 0.3, ..base }),
        ("depth 5", PasConfig { depth: 5, ..base }),
        (
            "similarity 4",
            PasConfig {
                similarity: 4,
                ..base
            },
        ),
        (
            "model_updates 8",
            PasConfig {
                model_updates: 8,
                ..base
            },
        ),
        (
            "model_updates 512",
            PasConfig {
                model_updates: 512,
                ..base
            },
        ),
    ];
    for (name, config) in variants {
        measure(name, &pas(config));
    }
}
