//! The Qbert crawler world alone (no firmware): the paper's cycle moves it forward on every surface,
//! random arm sequences do not pay, uphill and heavier sleds less.

use tether_emulator::rng::Rng;
use tether_emulator::world::crawler::task::PAPER_POLICY;
use tether_emulator::world::crawler::{Conditions, CrawlerEnv, Surface};
use tether_emulator::world::{Env, EnvError};

/// Actions of one measurement (about 2.4 emulated minutes).
const ACTIONS: usize = 200;
/// A cycle that crawls gains at least this many encoder counts a second.
const CRAWLS: f64 = 15.0;

/// Mean reward (encoder counts a second) of following `policy` from the start.
fn policy_speed(c: Conditions, policy: [usize; 4], seed: u64) -> f64 {
    let mut env = CrawlerEnv::new(c, seed).unwrap();
    let mut s = env.reset().discrete().unwrap();
    let mut sum = 0.0;
    for _ in 0..ACTIONS {
        let step = env.step(policy[s]).unwrap();
        sum += step.reward;
        s = step.observation.discrete().unwrap();
    }
    sum / ACTIONS as f64
}

/// Mean reward of uniformly random actions.
fn random_speed(c: Conditions, seed: u64) -> f64 {
    let mut env = CrawlerEnv::new(c, seed).unwrap();
    env.reset();
    let mut dice = Rng::new(seed ^ 0xD1CE);
    (0..ACTIONS).map(|_| env.step(dice.below(4) as usize).unwrap().reward).sum::<f64>() / ACTIONS as f64
}

fn all_conditions() -> Vec<(&'static str, Conditions)> {
    let mut v: Vec<_> = Surface::ALL.iter().map(|s| (s.name(), Conditions::flat(*s))).collect();
    v.push(("incline", Conditions::hill(6.0)));
    v.push(("decline", Conditions::hill(-6.0)));
    for (name, g) in [("sled-20g", 20.0), ("sled-50g", 50.0), ("sled-80g", 80.0), ("sled-200g", 200.0)] {
        v.push((name, Conditions::sled(g)));
    }
    v
}

#[test]
fn the_paper_cycle_crawls_everywhere_and_random_sequences_do_not_pay() {
    for (name, c) in all_conditions() {
        let paper = policy_speed(c, PAPER_POLICY, 1);
        let random = random_speed(c, 1);
        println!("{name:10} [2 0 3 0] {paper:7.1} counts/s, random {random:7.1}");
        assert!(paper > CRAWLS, "{name}: [2 0 3 0] makes {paper} counts/s");
        assert!(random < 0.5 * paper, "{name}: random actions {random} counts/s against the cycle's {paper}");
    }
}

#[test]
fn cycles_without_an_anchor_or_without_strokes_do_not_crawl() {
    let c = Conditions::flat(Surface::Linoleum);
    let paper = policy_speed(c, PAPER_POLICY, 2);
    // Paddling the right arm while the left one stands forward: every reach drags the body back.
    let unanchored = policy_speed(c, [1, 2, 0, 3], 2);
    assert!(unanchored < 0.3 * paper, "unanchored paddling {unanchored} against {paper}");
    // Repeating one action moves nothing after the first.
    for a in 0..4 {
        let still = policy_speed(c, [a; 4], 2);
        assert!(still.abs() < 0.05 * paper, "action {a} repeated: {still}");
    }
}

#[test]
fn uphill_is_slower_downhill_faster_and_heavier_sleds_slower() {
    let flat = policy_speed(Conditions::hill(0.0), PAPER_POLICY, 3);
    let up = policy_speed(Conditions::hill(6.0), PAPER_POLICY, 3);
    let down = policy_speed(Conditions::hill(-6.0), PAPER_POLICY, 3);
    assert!(up < 0.95 * flat && flat < 0.8 * down, "incline {up}, flat {flat}, decline {down}");
    let sleds: Vec<f64> =
        [20.0, 50.0, 80.0, 200.0].iter().map(|g| policy_speed(Conditions::sled(*g), PAPER_POLICY, 3)).collect();
    assert!(sleds.windows(2).all(|w| w[1] < w[0]), "sled speeds {sleds:?}");
    assert!(sleds[3] < 0.3 * sleds[0], "200 g barely moves: {sleds:?}");
    let lino = policy_speed(Conditions::flat(Surface::Linoleum), PAPER_POLICY, 3);
    let turf = policy_speed(Conditions::flat(Surface::Turf), PAPER_POLICY, 3);
    assert!(turf < 0.4 * lino, "turf {turf} against linoleum {lino}");
}

#[test]
fn a_seed_repeats_its_run_and_bad_input_is_an_error() {
    let run = |seed| {
        let mut env = CrawlerEnv::new(Conditions::flat(Surface::Turf), seed).unwrap();
        env.reset();
        let rewards: Vec<f64> = (0..40).map(|i| env.step([2, 3][i % 2]).unwrap().reward).collect();
        (rewards, env.counts())
    };
    assert_eq!(run(5), run(5));
    assert_ne!(run(5), run(6));
    let mut env = CrawlerEnv::new(Conditions::flat(Surface::Carpet), 0).unwrap();
    assert!(matches!(env.step(4), Err(EnvError::BadAction { action: 4, .. })));
    assert!(matches!(CrawlerEnv::new(Conditions::hill(30.0), 0), Err(EnvError::BadConfig { .. })));
    assert!(matches!(CrawlerEnv::new(Conditions::sled(500.0), 0), Err(EnvError::BadConfig { .. })));
    let mut nan = Conditions::flat(Surface::Linoleum);
    nan.slope_deg = f64::NAN;
    assert!(CrawlerEnv::new(nan, 0).is_err());
}
