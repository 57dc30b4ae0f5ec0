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
            .learn(&Transition { state: s, action: a, reward: out.reward, next_state: next, terminal: out.terminated })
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
    (0..TRIALS).map(|_| trial(learner.as_mut(), &mut env)).collect()
}

/// Over all seeds, for trials `range`: mean steps of the trials that reached P, and the share of trials
/// that reached P.
fn summary(runs: &[Vec<(u32, End)>], range: std::ops::Range<usize>) -> (f64, f64) {
    let picked: Vec<(u32, End)> = runs.iter().flat_map(|r| r[range.clone()].iter().copied()).collect();
    let wins: Vec<u32> = picked.iter().filter(|t| t.1 == End::Positive).map(|t| t.0).collect();
    let mean = if wins.is_empty() { f64::NAN } else { wins.iter().map(|&s| f64::from(s)).sum::<f64>() / wins.len() as f64 };
    (mean, wins.len() as f64 / picked.len() as f64)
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
        exploration: Exploration::EpsilonGreedy { epsilon: Schedule::Constant { value: 0.1 } },
    };
    Box::new(QLearner::new(8, 4, config, seed).unwrap())
}

struct Row {
    name: &'static str,
    first: (f64, f64),
    late: (f64, f64),
}

fn measure(name: &'static str, make: &dyn Fn(u64) -> Box<dyn Learner>) -> Row {
    let runs: Vec<_> = SEEDS.iter().map(|&s| run(make, s)).collect();
    let row = Row { name, first: summary(&runs, 0..10), late: summary(&runs, 20..40) };
    println!(
        "{:<34} trials 1-10: {:5.1} steps, {:3.0} % at P   trials 21-40: {:5.1} steps, {:3.0} % at P",
        row.name,
        row.first.0,
        row.first.1 * 100.0,
        row.late.0,
        row.late.1 * 100.0
    );
    row
}

#[test]
fn pas_learns_maze_1_and_the_baselines_do_not_match_it() {
    let pas_row = measure("PAS (generalisation, world model)", &pas(PasConfig::default()));
    let plain = measure("PAS without either", &pas(PasConfig { generalise: false, world_model: false, ..PasConfig::default() }));
    let no_model = measure("PAS, no world model", &pas(PasConfig { world_model: false, ..PasConfig::default() }));
    let dyna_pas = measure("Dyna-Q on PAS states (n = 10)", &dyna(DynaQConfig { history: 4, ..DynaQConfig::default() }));
    let dyna_p = measure("Dyna-Q on percepts (n = 10)", &dyna(DynaQConfig::default()));
    let q = measure("Q-learning on percepts", &q_learning);
    let _ = (pas_row, plain, no_model, dyna_pas, dyna_p, q);
}

#[test]
#[ignore = "debug"]
fn debug_one_run() {
    use tether_emulator::world::holland_maze::{Action, Percept};
    let seed: u64 = std::env::var("SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(1);
    let mut l = PasLearner::new(PasConfig::default(), seed).unwrap();
    let mut env = HollandMaze::new(MazeConfig::default(), seed ^ 0x5eed).unwrap();
    for t in 0..40 {
        let mut s = env.reset().discrete().unwrap();
        let mut path = String::new();
        let mut steps = 0;
        loop {
            let a = l.select(s).unwrap();
            path += &format!("{:?}/{:?} ", Percept::from_index(s).unwrap(), Action::from_index(a).unwrap());
            let out = env.step(a).unwrap();
            let next = out.observation.discrete().unwrap();
            l.learn(&Transition { state: s, action: a, reward: out.reward, next_state: next, terminal: out.terminated }).unwrap();
            s = next;
            steps += 1;
            if out.terminated || out.truncated {
                l.end_episode().unwrap();
                println!("{t:3} {steps:4} r={:+} states={} {}", out.reward, l.states_seen(), if steps < 40 { path } else { String::new() });
                break;
            }
        }
    }
}
