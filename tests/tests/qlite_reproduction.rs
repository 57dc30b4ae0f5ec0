//! Reproduction of paper 002's comparison of Q-lite with Q-learning (section 4.2, figures 4.2 to
//! 4.4) on FrozenLake-v1 (slippery 4x4), Taxi-v3 and Copy-v0, with fixed seeds. Each test trains
//! both learners on the same world seed and asserts what the greedy policies reach, with margins
//! that hold for these seeds; the figures, next to the paper's, are in docs/REPRODUCTION.md, and the
//! full-length, many-seed table comes from `cargo run --release -p tether-tests --example
//! qlite_vs_q`.
//!
//! The paper reports its comparison as curves only. What holds here: on Taxi both reach the
//! optimum and Q-lite gets there in fewer steps at the same learning rate (the paper: similar
//! results, both optimal, Q-learning slightly ahead before converging); on the slippery lake
//! Q-learning reaches the best stationary policy while Q-lite's greedy policy stays far below it
//! (the paper: Q-lite may do better under sparse rewards, which this does not reproduce); on Copy
//! Q-learning solves the curriculum, Q-lite copies about half the tapes (the paper: Q-lite may do
//! better with a non-stationary goal, not reproduced either).

mod qlite_dev;

use qlite_dev::{FROZEN_LAKE_OPTIMUM, Point, TAXI_OPTIMUM, Task, curve, q_learner, qlite_learner};

/// The world and learner seeds: each test runs all of them and judges their mean.
const SEEDS: std::ops::Range<u64> = 0..5;

/// The first point of a curve whose greedy mean return reaches `level`.
fn first_reaching(points: &[Point], level: f64) -> Option<Point> {
    points.iter().copied().find(|p| p.mean_return >= level)
}

/// The mean of `f` over the points.
fn mean(points: &[Point], f: impl Fn(&Point) -> f64) -> f64 {
    points.iter().map(f).sum::<f64>() / points.len() as f64
}

/// Trains a fresh learner per seed, returning each seed's whole curve.
fn curves(
    make: fn(Task, f64, u64) -> Box<dyn tether_bridge::learn::Learner>,
    task: Task,
    alpha: f64,
    (chunk, chunks, eval): (usize, usize, usize),
) -> Vec<Vec<Point>> {
    SEEDS
        .map(|seed| {
            curve(
                make(task, alpha, seed).as_mut(),
                task,
                seed,
                chunk,
                chunks,
                eval,
            )
        })
        .collect()
}

fn ends(curves: &[Vec<Point>]) -> Vec<Point> {
    curves.iter().map(|c| c[c.len() - 1]).collect()
}

#[test]
fn frozen_lake_q_learning_reaches_the_best_policy_and_q_lite_stays_far_below() {
    // 8 chunks of 1000 episodes, the greedy policy judged on 2000 episodes after each.
    let plan = (1000, 8, 2000);
    let q = ends(&curves(q_learner, Task::FrozenLake, 0.1, plan));
    let lite = ends(&curves(qlite_learner, Task::FrozenLake, 0.5, plan));
    let (q_success, lite_success) = (mean(&q, |p| p.success), mean(&lite, |p| p.success));
    println!(
        "q-learning {q_success:.3} after {:.0} steps; q-lite {lite_success:.3} after {:.0} steps",
        mean(&q, |p| p.steps as f64),
        mean(&lite, |p| p.steps as f64)
    );
    // 5 x 2000 evaluation episodes: a standard error under 0.01 on the mean success rate.
    assert!(
        q_success > FROZEN_LAKE_OPTIMUM - 0.03,
        "Q-learning reached {q_success}"
    );
    // A random policy succeeds about 1.5 % of the time: Q-lite learns something, not the best path.
    assert!(lite_success > 0.05, "Q-lite reached {lite_success}");
    assert!(
        lite_success < q_success - 0.3,
        "Q-lite {lite_success} vs Q-learning {q_success}"
    );
}

#[test]
fn taxi_both_reach_the_optimum_and_q_lite_gets_there_in_fewer_steps() {
    // 12 chunks of 250 episodes at alpha 0.5, the greedy policy judged on 300 episodes after each.
    let plan = (250, 12, 300);
    let level = TAXI_OPTIMUM - 1.0;
    let q = curves(q_learner, Task::Taxi, 0.5, plan);
    let lite = curves(qlite_learner, Task::Taxi, 0.5, plan);
    let reached = |c: &[Vec<Point>]| -> Vec<Point> {
        c.iter()
            .map(|c| {
                first_reaching(c, level).expect("every seed reaches the optimum's neighbourhood")
            })
            .collect()
    };
    let (q_at, lite_at) = (reached(&q), reached(&lite));
    let (q_steps, lite_steps) = (
        mean(&q_at, |p| p.steps as f64),
        mean(&lite_at, |p| p.steps as f64),
    );
    let (q_end, lite_end) = (ends(&q), ends(&lite));
    println!(
        "mean return >= {level:.2} after: q-learning {q_steps:.0} steps ({:.0} episodes), q-lite {lite_steps:.0} steps ({:.0} episodes); \
         at the end q-learning {:.2}, q-lite {:.2}",
        mean(&q_at, |p| p.episodes as f64),
        mean(&lite_at, |p| p.episodes as f64),
        mean(&q_end, |p| p.mean_return),
        mean(&lite_end, |p| p.mean_return)
    );
    for end in q_end.iter().chain(&lite_end) {
        assert!(
            end.success == 1.0,
            "a greedy policy still fails deliveries: {end:?}"
        );
    }
    assert!(mean(&q_end, |p| p.mean_return) > TAXI_OPTIMUM - 0.5);
    assert!(mean(&lite_end, |p| p.mean_return) > TAXI_OPTIMUM - 0.5);
    assert!(
        lite_steps < 0.9 * q_steps,
        "Q-lite took {lite_steps} steps, Q-learning {q_steps}"
    );
}

#[test]
fn copy_q_learning_solves_the_curriculum_and_q_lite_copies_about_half() {
    // 4 chunks of 1000 episodes; the greedy policy on a fresh world for 400 episodes, where each
    // ten tapes copied whole make the tapes one symbol longer.
    let plan = (1000, 4, 400);
    let q = ends(&curves(q_learner, Task::Copy, 0.1, plan));
    let lite = ends(&curves(qlite_learner, Task::Copy, 0.5, plan));
    let (q_success, lite_success) = (mean(&q, |p| p.success), mean(&lite, |p| p.success));
    println!(
        "tapes copied whole: q-learning {q_success:.3}, q-lite {lite_success:.3}; mean return {:.2} / {:.2}",
        mean(&q, |p| p.mean_return),
        mean(&lite, |p| p.mean_return)
    );
    assert!(
        q_success > 0.95,
        "Q-learning copied {q_success} of the tapes"
    );
    // Tapes copied whole up to the curriculum's length 30: returns of 15 and more a tape on average.
    assert!(mean(&q, |p| p.mean_return) > 15.0);
    assert!(
        (0.3..0.7).contains(&lite_success),
        "Q-lite copied {lite_success} of the tapes"
    );
}
