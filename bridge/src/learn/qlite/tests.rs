//! One test per mechanism of Q-lite (eqs. 3.1 to 3.5), then learning, resuming and bad input.

use super::*;
use tether_emulator::world::Env;
use tether_emulator::world::frozen_lake::FrozenLake;

const EPS: f64 = 1e-12;

#[test]
fn delta_is_the_relative_change_of_e_to_the_value() {
    // |1 - e^q / e^p| for a few pairs, against the formula computed directly.
    for (p, q) in [(0.0, 0.1), (0.5, 0.2), (-3.0, -3.0), (2.0, 7.0)] {
        let direct = (1.0 - f64::exp(q) / f64::exp(p)).abs();
        assert!(
            (delta(p, q) - direct).abs() < 1e-9 * direct.max(1.0),
            "{p} -> {q}"
        );
    }
    assert_eq!(delta(1.0, 1.0), 0.0);
    // Rises are unbounded, falls stay under 1: the formula is asymmetric.
    assert!(delta(0.0, 1.0) > 1.7 && delta(1.0, 0.0) < 0.64);
    // Where e^q would overflow, the ratio is still computed; a huge jump saturates, never inf.
    assert!((delta(800.0, 800.5) - (0.5f64).exp_m1()).abs() < EPS);
    assert_eq!(delta(0.0, 1e6), f64::MAX);
}

#[test]
fn weights_follow_eq_3_2_and_the_noise_breaks_ties() {
    let q = [0.0, 1.0, 2.0, -1.0];
    let noise = [1e-3, 0.0, 2e-3, 5e-4];
    let tau: f64 = 0.5;
    let terms: Vec<f64> = q
        .iter()
        .zip(&noise)
        .map(|(q, n)| (1.0 + tau).powf(*q) + n)
        .collect();
    let total: f64 = terms.iter().sum();
    let w = weights(&q, tau, &noise);
    for (w, t) in w.iter().zip(&terms) {
        assert!((w - t / total).abs() < EPS);
    }
    assert!((w.iter().sum::<f64>() - 1.0).abs() < EPS);
    // tau = 0: every power is 1, the weights are equal but for the noise, whose largest wins.
    let w = weights(&[0.3, 0.9, 0.1], 0.0, &[1e-7, 3e-7, 2e-7]);
    assert_eq!(largest(&w), 1);
    assert!(w.iter().all(|w| (w - 1.0 / 3.0).abs() < 1e-6));
    // Large values and a large tau stay finite (the common factor is taken out).
    let w = weights(&[500.0, 499.0], 1e6, &[0.0, 0.0]);
    assert!(w.iter().all(|w| w.is_finite()) && w[0] > 0.999);
    let w = weights(&[-500.0, -501.0], 1e6, &[1e-7, 1e-7]);
    assert!(
        (w[0] - 0.5).abs() < 1e-9,
        "both powers vanish under the noise: {w:?}"
    );
}

#[test]
fn zeta_is_one_minus_the_largest_weight_and_the_potential_mixes_mean_and_max() {
    assert!((zeta(&[0.25, 0.25, 0.5]) - 0.5).abs() < EPS);
    assert_eq!(zeta(&[1.0, 0.0]), 0.0);
    let values = [1.0, 2.0, 6.0];
    assert!((potential(&values, 0.0) - 6.0).abs() < EPS);
    assert!((potential(&values, 1.0) - 3.0).abs() < EPS);
    assert!((potential(&values, 0.25) - (0.25 * 3.0 + 0.75 * 6.0)).abs() < EPS);
}

#[test]
fn tau_is_the_largest_delta_of_the_state() {
    let mut l = QLiteLearner::new(2, 3, QLiteConfig { alpha: 0.5 }, 1).unwrap();
    let t = |action, reward| Transition {
        state: 0,
        action,
        reward,
        next_state: 1,
        terminal: true,
    };
    l.learn(&t(0, 1.0)).unwrap(); // Q 0 -> 0.5
    l.learn(&t(2, -4.0)).unwrap(); // Q 0 -> -2
    assert!((l.delta_table().get(0, 0) - delta(0.0, 0.5)).abs() < EPS);
    assert!((l.delta_table().get(0, 2) - delta(0.0, -2.0)).abs() < EPS);
    assert_eq!(l.delta_table().get(0, 1), 0.0);
    // 1 - e^-2 = 0.86 beats e^0.5 - 1 = 0.65.
    assert!((l.tau(0) - delta(0.0, -2.0)).abs() < EPS);
    assert_eq!(l.tau(1), 0.0);
}

#[test]
fn stable_states_decide_by_the_largest_weight_unstable_ones_sample() {
    // Untouched table: tau 0, zeta ~ 1 - 1/k > 0, so deterministic, and the noise makes it uniform.
    let mut l = QLiteLearner::new(1, 4, QLiteConfig::default(), 3).unwrap();
    let mut counts = [0u32; 4];
    for _ in 0..4000 {
        let d = l.decide(0).unwrap();
        assert!(d.deterministic && d.tau == 0.0 && (d.zeta - 0.75).abs() < 1e-5);
        counts[d.action] += 1;
    }
    assert!(
        counts.iter().all(|&c| (850..1150).contains(&c)),
        "{counts:?}"
    );

    // A state whose values just jumped: tau is large, the weights sharpen but zeta <= tau, so the
    // action is sampled from the weights.
    let mut l = QLiteLearner::new(2, 2, QLiteConfig { alpha: 1.0 }, 5).unwrap();
    l.learn(&Transition {
        state: 0,
        action: 0,
        reward: 1.0,
        next_state: 1,
        terminal: true,
    })
    .unwrap();
    l.learn(&Transition {
        state: 0,
        action: 1,
        reward: 0.8,
        next_state: 1,
        terminal: true,
    })
    .unwrap();
    // tau = e - 1 = 1.718; weights 2.718^1 : 2.718^0.8 = 0.55 : 0.45; zeta = 0.45 < tau.
    let mut first = 0;
    for _ in 0..4000 {
        let d = l.decide(0).unwrap();
        assert!(!d.deterministic && d.zeta < d.tau);
        assert!((d.weights[0] - 1.0 / (1.0 + (-0.2f64).exp())).abs() < 1e-5);
        first += usize::from(d.action == 0);
    }
    let expected = 4000.0 / (1.0 + (-0.2f64).exp());
    assert!(
        (first as f64 - expected).abs() < 150.0,
        "{first} vs {expected}"
    );
}

#[test]
fn the_update_bootstraps_from_the_potential_and_not_from_a_terminal_state() {
    let alpha = 0.5;
    let mut l = QLiteLearner::new(3, 2, QLiteConfig { alpha }, 9).unwrap();
    // Make state 1's values 2 and 4 (terminal transitions, so no potential): Q = alpha * r each time.
    for (action, reward) in [(0, 4.0), (1, 8.0)] {
        l.learn(&Transition {
            state: 1,
            action,
            reward,
            next_state: 2,
            terminal: true,
        })
        .unwrap();
    }
    assert_eq!(l.q.row(1), &[2.0, 4.0]);
    // The zeta the learner will draw for state 1 is that of the same procedure: replay its dice.
    let mut replay = l.clone();
    let zeta_next = replay.decide(1).unwrap().zeta;
    l.learn(&Transition {
        state: 0,
        action: 1,
        reward: 1.0,
        next_state: 1,
        terminal: false,
    })
    .unwrap();
    let expected = alpha * (1.0 + zeta_next * 3.0 + (1.0 - zeta_next) * 4.0);
    assert!(
        (l.q.get(0, 1) - expected).abs() < EPS,
        "{} vs {expected}",
        l.q.get(0, 1)
    );
    assert!((l.delta_table().get(0, 1) - delta(0.0, expected)).abs() < EPS);
    assert_eq!(l.steps(), 3);
}

fn run_lake(l: &mut QLiteLearner, lake: &mut FrozenLake, episodes: usize) {
    for _ in 0..episodes {
        let mut s = lake.reset().discrete().unwrap();
        loop {
            let a = l.select(s).unwrap();
            let step = lake.step(a).unwrap();
            let next = step.observation.discrete().unwrap();
            l.learn(&Transition {
                state: s,
                action: a,
                reward: step.reward,
                next_state: next,
                terminal: step.terminated,
            })
            .unwrap();
            s = next;
            if step.terminated || step.truncated {
                break;
            }
        }
    }
}

#[test]
fn learns_the_not_slippery_lake_and_resumes_exactly_with_its_generator() {
    let mut l = QLiteLearner::new(16, 4, QLiteConfig { alpha: 0.5 }, 2).unwrap();
    let mut lake = FrozenLake::new(false, 2);
    run_lake(&mut l, &mut lake, 300);
    // The greedy path from S reaches G.
    let mut eval = FrozenLake::new(false, 0);
    let mut s = eval.reset().discrete().unwrap();
    let mut reward = 0.0;
    for _ in 0..frozen_lake_limit() {
        let step = eval.step(l.greedy(s).unwrap()).unwrap();
        s = step.observation.discrete().unwrap();
        reward += step.reward;
        if step.terminated || step.truncated {
            break;
        }
    }
    assert_eq!(reward, 1.0);

    let mut l = l.with_noise_scale(1e-3).unwrap();
    let saved = l.save().unwrap();
    let mut copy = QLiteLearner::new(16, 4, QLiteConfig::default(), 77).unwrap();
    copy.load(&saved).unwrap();
    assert_eq!(
        (copy.noise_scale(), copy.config().alpha, copy.steps()),
        (1e-3, 0.5, l.steps())
    );
    let (mut a, mut b) = (FrozenLake::new(true, 4), FrozenLake::new(true, 4));
    run_lake(&mut l, &mut a, 30);
    run_lake(&mut copy, &mut b, 30);
    assert_eq!(l.table(), copy.table());
    assert_eq!(l.delta_table(), copy.delta_table());
}

fn frozen_lake_limit() -> u32 {
    tether_emulator::world::frozen_lake::TIME_LIMIT
}

#[test]
fn the_config_has_one_parameter_and_refuses_others() {
    // The experiment registry deserialises the learner's TOML table through this same serde derive;
    // JSON stands in for it here (the bridge does not depend on a TOML parser yet).
    let c: QLiteConfig = serde_json::from_value(serde_json::json!({"alpha": 0.3})).unwrap();
    assert_eq!(c, QLiteConfig { alpha: 0.3 });
    assert!(
        serde_json::from_value::<QLiteConfig>(serde_json::json!({"alpha": 0.3, "gamma": 0.9}))
            .is_err()
    );
    assert!(serde_json::from_value::<QLiteConfig>(serde_json::json!({})).is_err());
}

#[test]
fn bad_input_is_an_error() {
    for alpha in [0.0, -0.1, 1.5, f64::NAN] {
        assert!(matches!(
            QLiteLearner::new(4, 2, QLiteConfig { alpha }, 0),
            Err(LearnError::BadParameter { name: "alpha", .. })
        ));
    }
    assert!(QLiteLearner::new(0, 2, QLiteConfig::default(), 0).is_err());
    let mut l = QLiteLearner::new(4, 2, QLiteConfig::default(), 0).unwrap();
    assert!(matches!(l.select(4), Err(LearnError::BadState { .. })));
    assert!(matches!(l.greedy(9), Err(LearnError::BadState { .. })));
    let t = Transition {
        state: 0,
        action: 2,
        reward: 0.0,
        next_state: 1,
        terminal: false,
    };
    assert!(matches!(l.learn(&t), Err(LearnError::BadAction { .. })));
    let t = Transition {
        state: 0,
        action: 1,
        reward: f64::INFINITY,
        next_state: 1,
        terminal: false,
    };
    assert!(matches!(
        l.learn(&t),
        Err(LearnError::BadParameter { name: "reward", .. })
    ));
    let t = Transition {
        state: 0,
        action: 1,
        reward: 0.0,
        next_state: 4,
        terminal: false,
    };
    assert!(matches!(l.learn(&t), Err(LearnError::BadState { .. })));
    assert!(matches!(
        l.load(&serde_json::json!({"learner": "x"})),
        Err(LearnError::BadSave { .. })
    ));
    let other = QLiteLearner::new(5, 2, QLiteConfig::default(), 0)
        .unwrap()
        .save()
        .unwrap();
    assert!(matches!(l.load(&other), Err(LearnError::BadSave { .. })));
    let q_save = crate::learn::q::QLearner::new(4, 2, crate::learn::q::QConfig::default(), 0)
        .unwrap()
        .save()
        .unwrap();
    assert!(matches!(l.load(&q_save), Err(LearnError::BadSave { .. })));
    for scale in [-1e-6, f64::NAN, f64::INFINITY] {
        let built = QLiteLearner::new(4, 2, QLiteConfig::default(), 0)
            .unwrap()
            .with_noise_scale(scale);
        assert!(matches!(
            built,
            Err(LearnError::BadParameter {
                name: "noise_scale",
                ..
            })
        ));
    }
    let mut damaged = l.save().unwrap();
    damaged["delta"]["values"][0] = serde_json::json!(-1.0);
    assert!(matches!(l.load(&damaged), Err(LearnError::BadSave { .. })));
}
