//! DDQN's speed on the quadruped-sized network (4 inputs, 64-64 hidden, 16 actions, batch 64): whole
//! training steps per second (store a transition, sample a batch, double-DQN targets, Huber loss,
//! backward, gradient-norm clipping, Adam, target update) and batch-1 action selection (forward +
//! argmax). tools/ddqn_torch_bench.py measures the same in PyTorch; tools/ddqn-bench.sh runs both
//! side by side and prints the ratios (docs/BENCHMARKS.md).
//!
//! `cargo bench -p tether-bridge --bench ddqn` (set RAYON_NUM_THREADS=1 for one thread). Prints one
//! line of JSON.

use std::hint::black_box;
use std::time::Instant;
use tether_bridge::learn::ddqn::{Ddqn, DdqnConfig, TargetUpdate};
use tether_bridge::learn::{FeatureLearner, FeatureTransition, Rng, Schedule};

const INPUTS: usize = 4;
const ACTIONS: usize = 16;
const WARMUP: u64 = 500;
const STEPS: u64 = 5_000;
const SELECTS: u64 = 50_000;

fn observation(rng: &mut Rng) -> Vec<f64> {
    (0..INPUTS).map(|_| rng.unit()).collect()
}

fn main() {
    let config = DdqnConfig {
        hidden: vec![64, 64],
        batch: 64,
        buffer: 10_000,
        learning_starts: 0,
        train_freq: 1,
        target: TargetUpdate::Hard { period: 250 },
        epsilon: Schedule::Constant { value: 0.1 },
        ..DdqnConfig::default()
    };
    let mut learner = Ddqn::new(INPUTS, ACTIONS, config, 1).expect("a learner");
    let mut rng = Rng::new(2);
    let mut obs = observation(&mut rng);
    let step = |learner: &mut Ddqn, rng: &mut Rng, obs: &mut Vec<f64>| {
        let action = learner.select(obs).expect("an action");
        let next = observation(rng);
        let t = FeatureTransition {
            observation: obs,
            action,
            reward: rng.unit(),
            next_observation: &next,
            terminal: rng.chance(0.01),
        };
        learner.learn(&t).expect("an update");
        *obs = next;
    };
    for _ in 0..WARMUP {
        step(&mut learner, &mut rng, &mut obs);
    }
    let t0 = Instant::now();
    for _ in 0..STEPS {
        step(&mut learner, &mut rng, &mut obs);
    }
    let train = STEPS as f64 / t0.elapsed().as_secs_f64();
    let probe = observation(&mut rng);
    let t0 = Instant::now();
    for _ in 0..SELECTS {
        black_box(learner.greedy(black_box(&probe)).expect("an action"));
    }
    let select_us = t0.elapsed().as_secs_f64() * 1e6 / SELECTS as f64;
    println!(
        "{{\"impl\": \"candle\", \"train_steps_per_s\": {train:.0}, \"select_us\": {select_us:.2}, \"updates\": {}}}",
        learner.updates()
    );
}
