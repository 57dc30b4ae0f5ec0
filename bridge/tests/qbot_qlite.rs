//! The thesis' Q-lite experiments on the emulated Qbot (002_1399245238a6bee6.txt, section 4.3): Q-lite
//! on the binned motor positions for 30 emulated minutes, then one minute of its greedy policy, the
//! figure being the LED's distance along the rig per emulated minute. The thesis saw Q-lite fail to
//! learn a satisfactory gait in half an hour, where its Dueling DQN reached about 1 m a minute.

use tether_bridge::learn::qlite::{QLiteConfig, QLiteLearner};
use tether_bridge::learn::{Learner, Transition};
use tether_emulator::rng::Rng;
use tether_emulator::world::qbot::{Legs, QbotConfig, QbotEnv};
use tether_emulator::world::{Env, Observation};

/// Emulated seconds of training: the thesis' half hour.
const TRAIN_S: f64 = 30.0 * 60.0;
/// Emulated seconds of the test.
const TEST_S: f64 = 60.0;

fn state(o: &Observation) -> usize {
    o.discrete().expect("discrete observations")
}

/// What one run gives.
#[derive(Debug, Clone)]
struct Figures {
    /// Metres along the rig in each emulated minute of training.
    train_m_per_min: Vec<f64>,
    /// Metres along the rig in the minute of the greedy test.
    test_m_per_min: f64,
}

/// Q-lite with `alpha` on the world of `config`, seed `seed`.
fn qlite(config: QbotConfig, alpha: f64, seed: u64) -> Figures {
    let mut env = QbotEnv::new(config, seed).unwrap();
    let states = env.state_count().unwrap();
    let mut q = QLiteLearner::new(states, 16, QLiteConfig { alpha }, seed).unwrap();
    let per_min = (60.0 / config.step_s).round() as usize;
    let total = (TRAIN_S / config.step_s).round() as usize;
    let mut s = state(&env.reset());
    let mut train = Vec::new();
    let mut minute_moved = 0.0;
    for t in 0..total {
        let a = q.select(s).unwrap();
        let before = env.pose().x;
        let step = env.step(a).unwrap();
        minute_moved += env.pose().x - before;
        let next = state(&step.observation);
        q.learn(&Transition {
            state: s,
            action: a,
            reward: step.reward,
            next_state: next,
            terminal: false,
        })
        .unwrap();
        s = next;
        if step.truncated {
            q.end_episode().unwrap();
            s = state(&env.reset());
        }
        if (t + 1) % per_min == 0 {
            train.push(minute_moved);
            minute_moved = 0.0;
        }
    }
    // The test minute from the start of the rig (episodic) or from where it is (continuous).
    s = state(&env.reset());
    let mut moved = 0.0;
    for _ in 0..per_min {
        let a = q.greedy(s).unwrap();
        let before = env.pose().x;
        let step = env.step(a).unwrap();
        moved += env.pose().x - before;
        s = state(&step.observation);
        if step.truncated {
            s = state(&env.reset());
        }
    }
    Figures {
        train_m_per_min: train,
        test_m_per_min: moved,
    }
}

/// Metres a minute of uniformly random actions.
fn random(config: QbotConfig, seed: u64) -> f64 {
    let mut env = QbotEnv::new(config, seed).unwrap();
    env.reset();
    let mut dice = Rng::new(seed ^ 0x5EED);
    let per_min = (TEST_S / config.step_s).round() as usize;
    let mut moved = 0.0;
    for _ in 0..per_min {
        let before = env.pose().x;
        let step = env.step(dice.below(16) as usize).unwrap();
        moved += env.pose().x - before;
        if step.truncated {
            env.reset();
        }
    }
    moved
}

/// The thesis' first experiment: 5 positions, half a second a step, 120-step episodes, no penalty.
fn first() -> QbotConfig {
    QbotConfig::default()
}

/// The fifth: 9 positions, a quarter second a step, one continuous run, the range-limit penalty.
fn fifth() -> QbotConfig {
    QbotConfig {
        positions: 9,
        step_s: 0.25,
        continuous: true,
        limit_penalty: 2.0,
        episode_steps: 240,
        ..first()
    }
}

/// The sixth: the fifth with the longer front-left leg.
fn sixth() -> QbotConfig {
    QbotConfig {
        legs: Legs::LongFrontLeft,
        ..fifth()
    }
}

/// The first emulated minute of training in which the robot went more than 0.1 m along the rig.
fn first_walking_minute(f: &Figures) -> usize {
    f.train_m_per_min
        .iter()
        .position(|&m| m > 0.1)
        .map_or(usize::MAX, |i| i + 1)
}

const SEEDS: [u64; 3] = [1, 2, 3];

#[test]
fn q_lite_learns_a_slow_gait_on_five_bins_and_sooner_at_a_quarter_second() {
    let slow: Vec<Figures> = SEEDS.iter().map(|&s| qlite(first(), 0.1, s)).collect();
    let fast_config = QbotConfig {
        step_s: 0.25,
        episode_steps: 240,
        ..first()
    };
    let fast: Vec<Figures> = SEEDS.iter().map(|&s| qlite(fast_config, 0.1, s)).collect();
    let randoms: Vec<f64> = SEEDS.iter().map(|&s| random(first(), s)).collect();
    for (f, r) in slow.iter().zip(&randoms) {
        // About 0.14 m a minute after half an hour (a third of the hand-written gait's 0.46), where
        // random actions make a few centimetres either way.
        assert!(
            f.test_m_per_min > 0.1 && f.test_m_per_min > 2.0 * r.abs(),
            "{f:?} vs random {r}"
        );
        assert!(f.test_m_per_min < 0.6, "{f:?}");
    }
    // Twice the actions a minute find a gait in fewer emulated minutes (6 to 8 at 0.5 s, 1 to 4 at 0.25 s).
    let minutes = |v: &[Figures]| v.iter().map(first_walking_minute).sum::<usize>();
    assert!(
        minutes(&fast) < minutes(&slow),
        "{:?} vs {:?}",
        fast.iter().map(first_walking_minute).collect::<Vec<_>>(),
        slow.iter().map(first_walking_minute).collect::<Vec<_>>()
    );
}

#[test]
fn nine_bins_at_a_quarter_second_leave_q_lite_far_behind_in_half_an_hour() {
    let five: f64 = SEEDS
        .iter()
        .map(|&s| qlite(first(), 0.1, s).test_m_per_min)
        .sum::<f64>()
        / 3.0;
    let nine: Vec<f64> = SEEDS
        .iter()
        .map(|&s| qlite(fifth(), 0.1, s).test_m_per_min)
        .collect();
    let long: Vec<f64> = SEEDS
        .iter()
        .map(|&s| qlite(sixth(), 0.1, s).test_m_per_min)
        .collect();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    // 6,561 states are too many for a table in 7,200 steps: a few centimetres a minute.
    assert!(
        mean(&nine) < 0.5 * five,
        "nine bins {nine:?} vs five bins {five}"
    );
    assert!(
        mean(&long) < 0.5 * five,
        "long leg {long:?} vs five bins {five}"
    );
}

#[test]
#[ignore = "the survey behind docs/REPRODUCTION.md's Qbot table (about a minute in release)"]
fn survey() {
    let quarter = QbotConfig {
        step_s: 0.25,
        episode_steps: 240,
        ..first()
    };
    let settings: [(&str, QbotConfig); 8] = [
        ("1st: 5 bins, 0.5 s, episodic", first()),
        ("5 bins, 0.25 s, episodic", quarter),
        (
            "5 bins, 0.25 s, episodic, camera lag 0.3 s",
            QbotConfig {
                camera_lag_s: 0.3,
                ..quarter
            },
        ),
        (
            "9 bins, 0.5 s, episodic",
            QbotConfig {
                positions: 9,
                ..first()
            },
        ),
        ("5th: 9 bins, 0.25 s, continuous, penalty", fifth()),
        (
            "5th + camera lag 0.3 s",
            QbotConfig {
                camera_lag_s: 0.3,
                ..fifth()
            },
        ),
        (
            "5 bins, 0.25 s, continuous, penalty",
            QbotConfig {
                positions: 5,
                ..fifth()
            },
        ),
        ("6th: 5th + long front-left leg", sixth()),
    ];
    for (name, config) in settings {
        for alpha in [0.1, 0.5] {
            let runs: Vec<Figures> = (1..=5).map(|seed| qlite(config, alpha, seed)).collect();
            let test: Vec<f64> = runs.iter().map(|f| f.test_m_per_min).collect();
            let last5: Vec<f64> = runs
                .iter()
                .map(|f| f.train_m_per_min[25..].iter().sum::<f64>() / 5.0)
                .collect();
            let first_good: Vec<Option<usize>> = runs
                .iter()
                .map(|f| {
                    f.train_m_per_min
                        .iter()
                        .position(|&m| m > 0.1)
                        .map(|i| i + 1)
                })
                .collect();
            let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
            println!(
                "{name} | alpha {alpha} | test m/min {:.3} {:?} | train last 5 min {:.3} | first minute over 0.1 m {:?}",
                mean(&test),
                test.iter()
                    .map(|m| (m * 1000.0).round() / 1000.0)
                    .collect::<Vec<_>>(),
                mean(&last5),
                first_good
            );
        }
        let r: Vec<f64> = (1..=5).map(|s| random(config, s)).collect();
        println!(
            "{name} | random m/min {:?}",
            r.iter()
                .map(|m| (m * 1000.0).round() / 1000.0)
                .collect::<Vec<_>>()
        );
    }
}
