//! Float Q-learning on Alice's direct front, with the paper's state abstraction (one bit per sensor,
//! compact-q's obstacle threshold): the task a learner on the host sweeps without firmware is
//! learnable, and learning beats the random baseline by far.

use tether_bridge::learn::q::{Exploration, QConfig, QLearner};
use tether_bridge::learn::{Learner, Schedule, Transition};
use tether_emulator::rng::Rng;
use tether_emulator::world::alice::{ACTIONS, AliceEnv, CYCLES_PER_MINUTE, MazeKind, state_of};
use tether_emulator::world::{Env, Observation};

/// compact-q's 16 states.
const STATES: usize = 16;

fn state(o: &Observation) -> usize {
    match o {
        Observation::Sensors(v) if v.len() == 4 => state_of(&[v[0], v[1], v[2], v[3]]),
        other => panic!("Alice observes four sensors, not {other:?}"),
    }
}

/// Per-minute reward sums of `learn_minutes` of learning then `test_minutes` greedy, the paper's
/// protocol (the robot is put back at the start for the test phase).
fn run(
    kind: MazeKind,
    learner: &mut QLearner,
    seed: u64,
    learn_minutes: u64,
    test_minutes: u64,
) -> (Vec<f64>, Vec<f64>) {
    let mut env = AliceEnv::new(kind, seed);
    let mut s = state(&env.reset());
    let mut learning = Vec::new();
    let mut sum = 0.0;
    for k in 1..=learn_minutes * CYCLES_PER_MINUTE {
        let a = learner.select(s).unwrap();
        let step = env.step(a).unwrap();
        let next = state(&step.observation);
        learner
            .learn(&Transition {
                state: s,
                action: a,
                reward: step.reward,
                next_state: next,
                terminal: false,
            })
            .unwrap();
        sum += step.reward;
        s = next;
        if k % CYCLES_PER_MINUTE == 0 {
            learning.push(sum);
            sum = 0.0;
        }
    }
    let mut s = state(&env.reset());
    let mut testing = Vec::new();
    for k in 1..=test_minutes * CYCLES_PER_MINUTE {
        let step = env.step(learner.greedy(s).unwrap()).unwrap();
        s = state(&step.observation);
        sum += step.reward;
        if k % CYCLES_PER_MINUTE == 0 {
            testing.push(sum);
            sum = 0.0;
        }
    }
    (learning, testing)
}

fn random_per_minute(kind: MazeKind, seed: u64, minutes: u64) -> f64 {
    let mut env = AliceEnv::new(kind, seed);
    env.reset();
    let mut dice = Rng::new(seed ^ 0x5EED);
    let total: f64 = (0..minutes * CYCLES_PER_MINUTE)
        .map(|_| {
            env.step(dice.below(ACTIONS as u64) as usize)
                .unwrap()
                .reward
        })
        .sum();
    total / minutes as f64
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn boltzmann_q_learning_with_the_papers_parameters_learns_safe_wandering_in_the_x_maze() {
    // The paper's best float settings (section 6): beta 0.2, gamma 0.9, temperature 0.5.
    let config = QConfig {
        alpha: 0.2,
        gamma: 0.9,
        init: 0.0,
        exploration: Exploration::Boltzmann {
            temperature: Schedule::Constant { value: 0.5 },
        },
    };
    let mut learner = QLearner::new(STATES, ACTIONS, config, 11).unwrap();
    let (learning, testing) = run(MazeKind::X, &mut learner, 3, 20, 10);
    let random = random_per_minute(MazeKind::X, 3, 10);
    println!(
        "x-maze: random {random:.1} / min; learning {learning:?}; test mean {:.1}",
        mean(&testing)
    );
    assert!(
        mean(&learning[15..]) > random + 100.0,
        "late learning {:?} vs random {random}",
        &learning[15..]
    );
    assert!(mean(&testing) > 200.0, "test phase {testing:?}");
}
