//! Reproduction of 003_a4ae4521bd628815.txt (Qbert) with the host learner on the direct crawler world:
//! after the paper's 400 random actions the greedy policy is a forward-moving cycle on every surface,
//! gradient and sled, and its Q-values are lower uphill and with heavier sleds (the paper's Figure 7).

use tether_bridge::learn::crawler::{CrawlerConfig, CrawlerLearner};
use tether_bridge::learn::{Learner, Transition};
use tether_emulator::rng::Rng;
use tether_emulator::world::Env;
use tether_emulator::world::crawler::task::{LEARNING_ACTIONS, policy_cycle};
use tether_emulator::world::crawler::{Conditions, CrawlerEnv, Surface};

/// Seeds of each condition (a run is a learner seed and a world seed).
const SEEDS: [u64; 3] = [1, 2, 3];
/// Greedy actions run after learning to measure the policy's speed.
const EXPLOIT_ACTIONS: usize = 120;

struct Outcome {
    policy: [usize; 4],
    /// Q of the greedy action in each state.
    values: [f64; 4],
    /// Mean reward (counts a second) of the greedy policy.
    speed: f64,
    /// Mean reward of random actions in the same world.
    random: f64,
}

fn run(c: Conditions, seed: u64) -> Outcome {
    let mut env = CrawlerEnv::new(c, seed).unwrap();
    let mut learner = CrawlerLearner::new(CrawlerConfig::default(), seed).unwrap();
    let mut s = env.reset().discrete().unwrap();
    for _ in 0..LEARNING_ACTIONS {
        let a = learner.select(s).unwrap();
        let step = env.step(a).unwrap();
        let next = step.observation.discrete().unwrap();
        learner
            .learn(&Transition { state: s, action: a, reward: step.reward, next_state: next, terminal: false })
            .unwrap();
        s = next;
    }
    assert!(learner.done());
    let table = learner.table().unwrap();
    let policy: [usize; 4] = learner.policy().try_into().unwrap();
    let values = [0, 1, 2, 3].map(|s| table.get(s, policy[s]));
    let mut speed = 0.0;
    for _ in 0..EXPLOIT_ACTIONS {
        let step = env.step(learner.select(s).unwrap()).unwrap();
        speed += step.reward;
        s = step.observation.discrete().unwrap();
    }
    let mut env = CrawlerEnv::new(c, seed).unwrap();
    env.reset();
    let mut dice = Rng::new(seed ^ 0xD1CE);
    let random = (0..EXPLOIT_ACTIONS).map(|_| env.step(dice.below(4) as usize).unwrap().reward).sum::<f64>();
    Outcome { policy, values, speed: speed / EXPLOIT_ACTIONS as f64, random: random / EXPLOIT_ACTIONS as f64 }
}

/// A forward-moving cycle gains at least this many encoder counts a second.
const CRAWLS: f64 = 15.0;

/// Mean over the seeds of the greedy Q-values summed over the four states (the paper's Figure 7 row).
fn table_value(outcomes: &[Outcome]) -> f64 {
    outcomes.iter().map(|o| o.values.iter().sum::<f64>()).sum::<f64>() / outcomes.len() as f64
}

fn conditions() -> Vec<(String, Conditions)> {
    let mut v: Vec<(String, Conditions)> =
        Surface::ALL.iter().map(|s| (s.name().to_owned(), Conditions::flat(*s))).collect();
    v.push(("incline 6 deg (concrete)".into(), Conditions::hill(6.0)));
    v.push(("decline 6 deg (concrete)".into(), Conditions::hill(-6.0)));
    for g in [20.0, 50.0, 80.0, 200.0] {
        v.push((format!("sled {g} g (linoleum, plastic feet)"), Conditions::sled(g)));
    }
    v
}

#[test]
fn the_learned_policy_crawls_everywhere_with_lower_values_uphill_and_with_heavier_sleds() {
    let mut values = Vec::new();
    println!(
        "| condition | learned policies (seeds {SEEDS:?}) | greedy Q per state (seed 1) | sum of greedy Q | speed (counts/s) | random (counts/s) |"
    );
    for (name, c) in conditions() {
        let outcomes: Vec<Outcome> = SEEDS.iter().map(|seed| run(c, *seed)).collect();
        for (o, seed) in outcomes.iter().zip(SEEDS) {
            // The paper's cycle: reach and stroke the right arm while the left one anchors.
            assert_eq!((o.policy[0], o.policy[2]), (2, 3), "{name}, seed {seed}: policy {:?}", o.policy);
            for start in 0..4 {
                let mut cycle = policy_cycle(&o.policy, start);
                cycle.sort_unstable();
                assert_eq!(cycle, vec![0, 2], "{name}, seed {seed}: {:?} from {start} settles in {cycle:?}", o.policy);
            }
            assert!(
                o.speed > CRAWLS && o.speed > 2.0 * o.random,
                "{name}, seed {seed}: speed {} random {}",
                o.speed,
                o.random
            );
        }
        let v = table_value(&outcomes);
        let policies: Vec<String> = outcomes.iter().map(|o| format!("{:?}", o.policy)).collect();
        let first = &outcomes[0];
        println!(
            "| {name} | {} | {:?} | {v:.0} | {:.0} | {:.0} |",
            policies.join(" "),
            first.values.map(|x| x.round() as i64),
            outcomes.iter().map(|o| o.speed).sum::<f64>() / outcomes.len() as f64,
            outcomes.iter().map(|o| o.random).sum::<f64>() / outcomes.len() as f64
        );
        values.push(v);
    }
    let [lino, carpet, concrete, track, turf, up, down, s20, s50, s80, s200] = values[..] else { unreachable!() };
    // The paper: linoleum highest, turf by far the lowest, carpet / track / concrete between.
    for other in [carpet, concrete, track] {
        assert!(turf < 0.5 * other && other < lino, "surfaces {values:?}");
    }
    // Uphill lower than flat (concrete), downhill higher.
    assert!(up < concrete && concrete < down, "incline {up}, flat {concrete}, decline {down}");
    // Heavier sleds, lower values.
    assert!(s20 > s50 && s50 > s80 && s80 > s200, "sleds {s20} {s50} {s80} {s200}");
}

#[test]
fn suspended_the_robot_learns_only_punishments() {
    // The paper's control: hung in the air, nothing but the no-move penalties: a table of values <= 0
    // with no forward-moving policy to speak of.
    for seed in SEEDS {
        let o = run(Conditions::suspended(), seed);
        assert_eq!((o.speed, o.random), (0.0, 0.0));
        let mut env = CrawlerEnv::new(Conditions::suspended(), seed).unwrap();
        let mut learner = CrawlerLearner::new(CrawlerConfig::default(), seed).unwrap();
        let mut s = env.reset().discrete().unwrap();
        for _ in 0..LEARNING_ACTIONS {
            let a = learner.select(s).unwrap();
            let step = env.step(a).unwrap();
            let next = step.observation.discrete().unwrap();
            learner
                .learn(&Transition { state: s, action: a, reward: step.reward, next_state: next, terminal: false })
                .unwrap();
            s = next;
        }
        let table = learner.table().unwrap();
        assert!(table.values.iter().all(|v| *v <= 0.0), "seed {seed}: {table:?}");
        assert!(table.values.iter().filter(|v| **v < 0.0).count() >= 4, "seed {seed}: {table:?}");
        assert!(learner.penalties() > 0);
    }
}
