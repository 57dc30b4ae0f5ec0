//! The Q-lite vs Q-learning comparison of paper 002 (section 4.2), shared by the reproduction test
//! (tests/qlite_reproduction.rs) and the full-length run (examples/qlite_vs_q.rs): the learners'
//! settings, training on a direct world, and the greedy policy's evaluation.

#![allow(dead_code)] // each user takes the parts it needs

use tether_bridge::learn::q::{Exploration, QConfig, QLearner};
use tether_bridge::learn::qlite::{QLiteConfig, QLiteLearner};
use tether_bridge::learn::{Learner, Schedule, Transition};
use tether_emulator::world::Env;
use tether_emulator::world::copy_task::CopyTask;
use tether_emulator::world::frozen_lake::FrozenLake;
use tether_emulator::world::taxi::Taxi;

/// The best stationary policy's success rate on slippery 4x4 FrozenLake within its 100-step limit
/// (FACTS.md).
pub const FROZEN_LAKE_OPTIMUM: f64 = 0.74;
/// Taxi-v3's optimal mean return (FACTS.md).
pub const TAXI_OPTIMUM: f64 = 7.93;

/// The three tasks of the paper's comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Task {
    /// Slippery FrozenLake-v1 4x4 (sparse rewards, stochastic transitions).
    FrozenLake,
    /// Taxi-v3 (frequent rewards).
    Taxi,
    /// Copy-v0 (frequent rewards, a goal that grows harder).
    Copy,
}

impl Task {
    /// A fresh world for the task.
    pub fn env(self, seed: u64) -> Box<dyn Env> {
        match self {
            Task::FrozenLake => Box::new(FrozenLake::new(true, seed)),
            Task::Taxi => Box::new(Taxi::new(seed)),
            Task::Copy => Box::new(CopyTask::new(seed)),
        }
    }

    /// The task's name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Task::FrozenLake => "FrozenLake-v1 4x4 slippery",
            Task::Taxi => "Taxi-v3",
            Task::Copy => "Copy-v0",
        }
    }

    /// The Q-learning baseline. The paper grid-searched alpha, gamma and epsilon for it (27 runs);
    /// these are conventional settings, with epsilon decaying linearly from 1 to 0.01, and on Copy
    /// the discount of a small grid search (gamma 0, 0.5, 0.9, 0.99; 0.9 and above leave the
    /// aliased observations' values tangled, 0.5 and below solve it).
    pub fn q_config(self, alpha: f64) -> QConfig {
        let (gamma, decay_steps) = match self {
            Task::FrozenLake => (0.99, 100_000),
            Task::Taxi => (0.99, 100_000),
            Task::Copy => (0.5, 20_000),
        };
        QConfig {
            alpha,
            gamma,
            init: 0.0,
            exploration: Exploration::EpsilonGreedy {
                epsilon: Schedule::Linear {
                    start: 1.0,
                    end: 0.01,
                    steps: decay_steps,
                },
            },
        }
    }
}

/// A Q-learner for the task.
pub fn q_learner(task: Task, alpha: f64, seed: u64) -> Box<dyn Learner> {
    let env = task.env(0);
    let states = env.state_count().unwrap_or(1);
    Box::new(
        QLearner::new(states, env.action_count(), task.q_config(alpha), seed)
            .expect("valid Q-learning settings"),
    )
}

thread_local! {
    /// The noise scale [`qlite_learner`] builds with (the example's sensitivity study changes it).
    pub static NOISE: std::cell::Cell<f64> =
        const { std::cell::Cell::new(tether_bridge::learn::qlite::NOISE_SCALE) };
}

/// A Q-lite learner for the task.
pub fn qlite_learner(task: Task, alpha: f64, seed: u64) -> Box<dyn Learner> {
    let env = task.env(0);
    let states = env.state_count().unwrap_or(1);
    let learner = QLiteLearner::new(states, env.action_count(), QLiteConfig { alpha }, seed)
        .and_then(|l| l.with_noise_scale(NOISE.with(std::cell::Cell::get)))
        .expect("valid Q-lite settings");
    Box::new(learner)
}

/// Train for `episodes`; returns the steps taken and each episode's return.
pub fn train(learner: &mut dyn Learner, env: &mut dyn Env, episodes: usize) -> (u64, Vec<f64>) {
    let mut steps = 0;
    let mut returns = Vec::with_capacity(episodes);
    for _ in 0..episodes {
        let mut s = env.reset().discrete().expect("a discrete world");
        let mut total = 0.0;
        loop {
            let a = learner.select(s).expect("a state in range");
            let step = env.step(a).expect("an action in range");
            let next = step.observation.discrete().expect("a discrete world");
            let t = Transition {
                state: s,
                action: a,
                reward: step.reward,
                next_state: next,
                terminal: step.terminated,
            };
            learner.learn(&t).expect("a transition in range");
            steps += 1;
            total += step.reward;
            s = next;
            if step.terminated || step.truncated {
                break;
            }
        }
        learner.end_episode().expect("the episode ends");
        returns.push(total);
    }
    (steps, returns)
}

/// The greedy policy over `episodes`: (mean return, fraction of episodes with a positive final
/// reward: on FrozenLake the success rate, on Taxi deliveries, on Copy tapes copied whole).
pub fn evaluate(learner: &dyn Learner, env: &mut dyn Env, episodes: usize) -> (f64, f64) {
    let (mut total, mut wins) = (0.0, 0usize);
    for _ in 0..episodes {
        let mut s = env.reset().discrete().expect("a discrete world");
        loop {
            let step = env
                .step(learner.greedy(s).expect("a state in range"))
                .expect("an action in range");
            total += step.reward;
            s = step.observation.discrete().expect("a discrete world");
            if step.terminated || step.truncated {
                wins += usize::from(step.reward > 0.0);
                break;
            }
        }
    }
    (total / episodes as f64, wins as f64 / episodes as f64)
}

/// One point of a learning curve: after `episodes` of training (`steps` steps), the greedy
/// policy's mean return and success rate.
#[derive(Debug, Clone, Copy)]
pub struct Point {
    /// Training episodes so far.
    pub episodes: usize,
    /// Training steps so far.
    pub steps: u64,
    /// Mean return of the greedy policy.
    pub mean_return: f64,
    /// Success rate of the greedy policy.
    pub success: f64,
    /// Mean training return over the last chunk (what the paper's figures plot).
    pub training_return: f64,
}

/// Train in `chunks` chunks of `chunk` episodes, evaluating the greedy policy after each on a
/// separate world (seeded `eval_seed`) for `eval_episodes`.
pub fn curve(
    learner: &mut dyn Learner,
    task: Task,
    seed: u64,
    chunk: usize,
    chunks: usize,
    eval_episodes: usize,
) -> Vec<Point> {
    let mut env = task.env(seed);
    let mut points = Vec::with_capacity(chunks);
    let (mut episodes, mut steps) = (0, 0);
    for i in 0..chunks {
        let (n, returns) = train(learner, env.as_mut(), chunk);
        episodes += chunk;
        steps += n;
        let mut eval_env = task.env(seed ^ 0xE7A1 ^ i as u64);
        // On Copy a fresh world starts at length 2 and promotes as the policy succeeds, so the
        // success rate there is the share of tapes copied whole on the way up the curriculum.
        let (mean_return, success) = evaluate(learner, eval_env.as_mut(), eval_episodes);
        let training_return = returns.iter().sum::<f64>() / returns.len() as f64;
        points.push(Point {
            episodes,
            steps,
            mean_return,
            success,
            training_return,
        });
    }
    points
}
