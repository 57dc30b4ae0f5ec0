//! Relational Q-learning on the e-puck (004_97e26140aa8600e7.txt) with the settings of
//! experiments/epuck-relational.toml, fixed seed: it learns to wander (greedy steps per episode against
//! a random policy's), and a run of the file writes its rules. (That the symmetry knowledge needs fewer
//! leaves than the plain language is the unit test in bridge/src/learn/relational/tests.rs.)

use tether_bridge::learn::relational::{RelationalQ, RelationalQConfig};
use tether_bridge::learn::{Learner, Transition};
use tether_emulator::world::epuck::{ACTIONS, EPuckEnv, STATES};
use tether_emulator::world::{Env, Observation};

const EPISODE_STEPS: u64 = 3000;

fn file_config() -> RelationalQConfig {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../experiments/epuck-relational.toml"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let table: toml::Table = text.parse().unwrap();
    let mut learner = table["learner"].as_table().unwrap().clone();
    learner.remove("name");
    toml::Value::Table(learner).try_into().unwrap()
}

fn discrete(o: &Observation) -> usize {
    o.discrete()
        .expect("the e-puck's observations are discrete")
}

/// Steps of one episode, learning or greedy.
fn episode(env: &mut EPuckEnv, q: &mut RelationalQ, learn: bool) -> u64 {
    let mut s = discrete(&env.reset());
    let mut steps = 0;
    loop {
        let a = if learn {
            q.select(s).unwrap()
        } else {
            q.exploit(s).unwrap()
        };
        let step = env.step(a).unwrap();
        let next = discrete(&step.observation);
        if learn {
            q.learn(&Transition {
                state: s,
                action: a,
                reward: step.reward,
                next_state: next,
                terminal: step.terminated,
            })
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
    let curve: Vec<u64> = (0..episodes)
        .map(|_| episode(&mut env, &mut q, true))
        .collect();
    let tests = 20;
    let tested: u64 = (0..tests).map(|_| episode(&mut env, &mut q, false)).sum();
    (q, curve, tested as f64 / tests as f64)
}

/// Random motor pairs in the same world (the tabular test's baseline: about 811 steps an episode).
fn random_steps(seed: u64, episodes: usize) -> f64 {
    let mut env = EPuckEnv::new(seed).with_episode_steps(EPISODE_STEPS);
    let mut dice = tether_emulator::rng::Rng::new(seed ^ 0x5EED);
    let mut total = 0;
    for _ in 0..episodes {
        env.reset();
        loop {
            let step = env.step(dice.below(ACTIONS as u64) as usize).unwrap();
            total += 1;
            if step.terminated || step.truncated {
                break;
            }
        }
    }
    total as f64 / episodes as f64
}

#[test]
fn the_relational_learner_learns_to_wander_and_writes_its_rules() {
    const SEED: u64 = 1;
    const EPISODES: usize = 150;
    let (q, curve, tested) = run(file_config(), SEED, EPISODES);
    let first = curve[..20].iter().sum::<u64>() as f64 / 20.0;
    let random = random_steps(SEED, 20);
    let text = q.rules_text();
    eprintln!(
        "{text}\nsteps/episode: first 20 training {first:.0}, greedy {tested:.0}, random {random:.0}"
    );
    assert!(
        tested > 2.0 * random,
        "greedy {tested:.0} vs random {random:.0}"
    );
    assert!(tested > first, "no progress: {first:.0} -> {tested:.0}");
    assert!(q.leaves() > 8, "the tree did not grow: {}", q.leaves());
    assert!(
        text.contains("Table 2") && text.contains("FEEL NOWHERE NOWHERE"),
        "{text}"
    );
}

#[test]
fn a_run_of_the_experiment_file_writes_rules_txt_and_its_summary_lines() {
    use tether_bridge::experiment::direct::DirectRun;
    use tether_bridge::experiment::monitor::Silent;
    use tether_bridge::experiment::overrides::{apply, parse_assignment};
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../experiments/epuck-relational.toml"
    );
    let exp = tether_bridge::experiment::load_file(path.as_ref()).unwrap();
    let set: Vec<_> = [
        "budget.episodes=3",
        "eval.episodes=1",
        "world.episode_steps=200",
        "log.plots=false",
    ]
    .iter()
    .map(|s| parse_assignment(s).unwrap())
    .collect();
    let exp = apply(&exp, &set, "test").unwrap();
    let dir = std::env::temp_dir().join(format!("tether-epuck-relational-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut run = DirectRun::create(&exp, &dir).unwrap();
    assert!(run.learn(&mut Silent, None).unwrap());
    let summary = run.finish(&mut Silent).unwrap();
    let rules = std::fs::read_to_string(dir.join("rules.txt")).unwrap();
    assert!(
        rules.starts_with("relational-q: ") && rules.contains("opposite_action_to_sensor"),
        "{rules}"
    );
    assert!(
        summary
            .notes
            .iter()
            .any(|n| n.starts_with("relational-q tree: ")),
        "{:?}",
        summary.notes
    );
    assert!(
        summary
            .notes
            .iter()
            .any(|n| n.starts_with("FEEL NOWHERE NOWHERE")),
        "{:?}",
        summary.notes
    );
    let _ = std::fs::remove_dir_all(&dir);
}
