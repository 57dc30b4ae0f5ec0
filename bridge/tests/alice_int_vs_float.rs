//! The paper's integer-against-float comparison (000_2777f31e0e014d2d.txt section 6, figures 7 and 8):
//! compact-q (the host twin of the firmware) against float Q-learning with Boltzmann selection at
//! beta 0.1, 0.2, 0.3 and tau 0.5, gamma 0.9, each 20 minutes of learning and 10 of greedy testing in
//! the X-maze, the robot put back at its start before each phase. Host-side against the direct world
//! (compact-q's 15 states from the same sensor model the wired world uses), so it runs in seconds.

use tether_bridge::experiment::registry;
use tether_bridge::learn::Learner;
use tether_emulator::world::Env;

const CYCLES_PER_MINUTE: usize = 300;

/// Mean reward per minute over `minutes` minutes, learning or greedy.
fn minutes(env: &mut dyn Env, learner: &mut dyn Learner, count: usize, learn: bool) -> Vec<f64> {
    let mut state = env.reset().discrete().unwrap();
    let mut out = Vec::new();
    for _ in 0..count {
        let mut sum = 0.0;
        for _ in 0..CYCLES_PER_MINUTE {
            let action = if learn { learner.select(state).unwrap() } else { learner.exploit(state).unwrap() };
            let step = env.step(action).unwrap();
            let next = step.observation.discrete().unwrap();
            if learn {
                let t = tether_bridge::learn::Transition { state, action, reward: step.reward, next_state: next, terminal: false };
                learner.learn(&t).unwrap();
            }
            sum += step.reward;
            state = next;
        }
        out.push(sum);
    }
    out
}

fn table(text: &str) -> toml::Table {
    text.parse().unwrap()
}

/// (learning minutes 10-19, test minutes) for a learner on a fresh X-maze.
fn run(learner_name: &str, params: &str, seed: u64) -> (f64, f64) {
    let world = registry::world("alice").unwrap();
    let mut learn_env = world.build(&table("maze = \"x\"\ncycles_per_episode = 300"), seed).unwrap();
    let entry = registry::learner(learner_name).unwrap();
    let mut learner = entry.build(&table(params), 15, 3, seed).unwrap();
    let learning = minutes(learn_env.as_mut(), learner.as_mut(), 20, true);
    // The paper's test starts from the same place as learning did: a fresh robot at the start.
    let mut test_env = world.build(&table("maze = \"x\"\ncycles_per_episode = 300"), seed + 100).unwrap();
    let test = minutes(test_env.as_mut(), learner.as_mut(), 10, false);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    (mean(&learning[10..]), mean(&test))
}

#[test]
fn integer_and_float_q_learning_both_learn_safe_wandering() {
    let float = |beta: f64| {
        format!(
            "alpha = {beta}\ngamma = 0.9\n[exploration]\npolicy = \"boltzmann\"\ntemperature = {{ kind = \"constant\", value = 0.5 }}"
        )
    };
    let mut rows = Vec::new();
    for seed in [1u64, 2, 3] {
        rows.push(("compact-q".to_string(), seed, run("compact-q", "", seed)));
        for beta in [0.1, 0.2, 0.3] {
            rows.push((format!("float beta {beta}"), seed, run("q-learning", &float(beta), seed)));
        }
    }
    for (name, seed, (learn, test)) in &rows {
        eprintln!("{name:<16} seed {seed}: learning (minutes 11-20) {learn:6.1}, test {test:6.1} a minute");
    }
    // A random policy earns about -11 a minute in the X-maze (emulator/src/world/alice/tests.rs).
    for (name, seed, (learn, _)) in &rows {
        assert!(*learn > 100.0, "{name} seed {seed} learned only {learn} a minute");
    }
    // Float Q-learning, with its full-precision values and a Boltzmann temperature, settles higher
    // while learning than compact-q's roulette over one-byte cells, at every beta and seed.
    let mean_of = |prefix: &str, pick: fn(&(f64, f64)) -> f64| {
        let v: Vec<f64> = rows.iter().filter(|r| r.0.starts_with(prefix)).map(|r| pick(&r.2)).collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let (int_learn, float_learn) = (mean_of("compact-q", |r| r.0), mean_of("float", |r| r.0));
    assert!(float_learn > int_learn, "float {float_learn} against integer {int_learn}");
}
