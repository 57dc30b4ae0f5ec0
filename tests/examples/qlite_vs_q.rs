//! The full-length Q-lite vs Q-learning comparison of paper 002 (section 4.2, figures 4.2 to 4.4):
//! for each task and learning rate, the greedy policy's success rate and mean return after each
//! chunk of training episodes, printed as a table for docs/REPRODUCTION.md.
//!
//! `cargo run --release -p tether-tests --example qlite_vs_q [TASK] [SEEDS]` (TASK: frozen-lake,
//! taxi, copy or all; SEEDS: how many seeds to average, default 5).

#[path = "../tests/qlite_dev/mod.rs"]
mod qlite_dev;

use qlite_dev::{Task, curve, q_learner, qlite_learner};

/// Learning rates, as the paper's legends vary alpha.
const ALPHAS: [f64; 3] = [0.05, 0.1, 0.5];

fn plan(task: Task) -> (usize, usize, usize) {
    // (episodes a chunk, chunks, evaluation episodes)
    match task {
        Task::FrozenLake => (1000, 20, 2000),
        Task::Taxi => (250, 20, 300),
        Task::Copy => (1000, 20, 400),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map(String::as_str).unwrap_or("all");
    let seeds: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(5);
    if let Some(scale) = args.get(3).and_then(|s| s.parse::<f64>().ok()) {
        qlite_dev::NOISE.with(|n| n.set(scale));
    }
    let tasks: Vec<Task> = match which {
        "frozen-lake" => vec![Task::FrozenLake],
        "taxi" => vec![Task::Taxi],
        "copy" => vec![Task::Copy],
        _ => vec![Task::FrozenLake, Task::Taxi, Task::Copy],
    };
    for task in tasks {
        let (chunk, chunks, eval) = plan(task);
        println!(
            "## {} ({} seeds; greedy policy after each {chunk} episodes, {eval} evaluation episodes)",
            task.name(),
            seeds
        );
        println!(
            "learner alpha | episodes | steps (mean) | success | mean return | training return"
        );
        for (name, make) in [
            ("q-learning", q_learner as fn(Task, f64, u64) -> _),
            ("q-lite", qlite_learner),
        ] {
            for alpha in ALPHAS {
                let mut sums = vec![(0.0, 0.0, 0.0, 0.0); chunks];
                let mut episodes = vec![0; chunks];
                for seed in 0..seeds {
                    let mut learner = make(task, alpha, seed);
                    for (i, p) in curve(learner.as_mut(), task, seed, chunk, chunks, eval)
                        .iter()
                        .enumerate()
                    {
                        sums[i].0 += p.steps as f64;
                        sums[i].1 += p.success;
                        sums[i].2 += p.mean_return;
                        sums[i].3 += p.training_return;
                        episodes[i] = p.episodes;
                    }
                }
                let n = seeds as f64;
                for (i, s) in sums.iter().enumerate() {
                    if i % 4 == 3 || i == chunks - 1 {
                        println!(
                            "{name} {alpha} | {} | {:.0} | {:.3} | {:.2} | {:.2}",
                            episodes[i],
                            s.0 / n,
                            s.1 / n,
                            s.2 / n,
                            s.3 / n
                        );
                    }
                }
            }
        }
        println!();
    }
}
