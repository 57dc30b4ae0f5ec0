//! Relational Q-learning on the e-puck (004_97e26140aa8600e7.txt): the learner of
//! experiments/epuck-relational.toml against the same learner without its background knowledge
//! (the plain modes only), fixed seeds.

use tether_bridge::learn::relational::{KnowledgeConfig, RelationalQ, RelationalQConfig};
use tether_bridge::learn::{Learner, Transition};
use tether_emulator::world::epuck::{ACTIONS, EPuckEnv, STATES};
use tether_emulator::world::{Env, Observation};

const EPISODE_STEPS: u64 = 3000;

fn file_config() -> RelationalQConfig {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../experiments/epuck-relational.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let table: toml::Table = text.parse().unwrap();
    let mut learner = table["learner"].as_table().unwrap().clone();
    learner.remove("name");
    toml::Value::Table(learner).try_into().unwrap()
}

fn discrete(o: &Observation) -> usize {
    o.discrete().expect("the e-puck's observations are discrete")
}

/// Steps of one episode, learning or greedy.
fn episode(env: &mut EPuckEnv, q: &mut RelationalQ, learn: bool) -> u64 {
    let mut s = discrete(&env.reset());
    let mut steps = 0;
    loop {
        let a = if learn { q.select(s).unwrap() } else { q.exploit(s).unwrap() };
        let step = env.step(a).unwrap();
        let next = discrete(&step.observation);
        if learn {
            q.learn(&Transition { state: s, action: a, reward: step.reward, next_state: next, terminal: step.terminated })
                .unwrap();
        }
        steps += 1;
        s = next;
        if step.terminated || step.truncated {
            q.end_episode().unwrap();
            return steps;
        }
    }
}

fn run(config: RelationalQConfig, seed: u64, episodes: usize) -> (RelationalQ, Vec<u64>, f64) {
    let mut q = RelationalQ::new(STATES, ACTIONS, config, seed).unwrap();
    let mut env = EPuckEnv::new(seed).with_episode_steps(EPISODE_STEPS);
    let curve: Vec<u64> = (0..episodes).map(|_| episode(&mut env, &mut q, true)).collect();
    let tests = 20;
    let tested: u64 = (0..tests).map(|_| episode(&mut env, &mut q, false)).sum();
    (q, curve, tested as f64 / tests as f64)
}

#[test]
fn probe() {
    for seed in 1..=6 {
        for (name, config) in [
            ("with", file_config()),
            ("without", RelationalQConfig { knowledge: KnowledgeConfig::default(), ..file_config() }),
        ] {
            let (q, curve, tested) = run(config, seed, 150);
            let mean = |c: &[u64]| c.iter().sum::<u64>() as f64 / c.len() as f64;
            eprintln!(
                "seed {seed} {name}: leaves {} first50 {:.0} mid {:.0} last50 {:.0} test {tested:.0}",
                q.leaves(),
                mean(&curve[..50]),
                mean(&curve[50..100]),
                mean(&curve[100..]),
            );
            if seed == 2 {
                eprintln!("{}", q.rules_text().lines().take(40).collect::<Vec<_>>().join("\n"));
            }
        }
    }
}
