//! Tabular Q-learning on the e-puck (004_97e26140aa8600e7.txt, section 4), with the settings of
//! experiments/epuck-tabular.toml: after a short training run with Boltzmann selection on a decreasing
//! temperature, the greedy policy survives far more steps per episode (the paper's Figure 6 measure)
//! and earns more of equation 9's reward per step than a random choice of motor pairs.

use tether_bridge::learn::q::{Exploration, QConfig, QLearner};
use tether_bridge::learn::{Learner, Schedule, Transition};
use tether_emulator::rng::Rng;
use tether_emulator::world::epuck::{ACTIONS, EPuckEnv, STATES};
use tether_emulator::world::{Env, Observation};

const SEED: u64 = 1;
const TRAIN_EPISODES: usize = 400;
const TEST_EPISODES: usize = 50;
/// Episodes are cut later than equation 8's 800 steps, so that steps per episode separate a policy
/// that avoids walls from a random walk's luck (at 800, a random walk survives most of an episode).
const EPISODE_STEPS: u64 = 3000;

/// How the actions of an episode are chosen.
enum Policy<'a> {
    /// The learner's exploring choice, and it learns from every step.
    Learning(&'a mut QLearner),
    /// The learner's greedy choice, no learning.
    Greedy(&'a QLearner),
    /// A uniformly random motor pair.
    Random(&'a mut Rng),
}

fn discrete(o: &Observation) -> usize {
    o.discrete()
        .expect("the e-puck's observations are discrete")
}

/// Steps and return of one episode.
fn episode(env: &mut EPuckEnv, policy: &mut Policy<'_>) -> (u64, f64) {
    let mut s = discrete(&env.reset());
    let (mut steps, mut total) = (0, 0.0);
    loop {
        let a = match policy {
            Policy::Learning(q) => q.select(s).unwrap(),
            Policy::Greedy(q) => q.greedy(s).unwrap(),
            Policy::Random(dice) => dice.below(ACTIONS as u64) as usize,
        };
        let step = env.step(a).unwrap();
        let next = discrete(&step.observation);
        if let Policy::Learning(q) = policy {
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
        total += step.reward;
        s = next;
        if step.terminated || step.truncated {
            return (steps, total);
        }
    }
}

/// Mean steps per episode and mean reward per step.
fn measure(runs: &[(u64, f64)]) -> (f64, f64) {
    let steps: u64 = runs.iter().map(|r| r.0).sum();
    let reward: f64 = runs.iter().map(|r| r.1).sum();
    (steps as f64 / runs.len() as f64, reward / steps as f64)
}

#[test]
fn learning_survives_longer_and_earns_more_than_random() {
    let config = QConfig {
        alpha: 0.2,
        gamma: 0.9,
        init: 0.0,
        exploration: Exploration::Boltzmann {
            temperature: Schedule::Exponential {
                start: 0.5,
                end: 0.01,
                rate: 0.99998,
            },
        },
    };
    let mut q = QLearner::new(STATES, ACTIONS, config, SEED).unwrap();
    let mut env = EPuckEnv::new(SEED).with_episode_steps(EPISODE_STEPS);
    let training: Vec<_> = (0..TRAIN_EPISODES)
        .map(|_| episode(&mut env, &mut Policy::Learning(&mut q)))
        .collect();
    let tested: Vec<_> = (0..TEST_EPISODES)
        .map(|_| episode(&mut env, &mut Policy::Greedy(&q)))
        .collect();
    let mut dice = Rng::new(SEED ^ 0x5EED);
    let mut random_env = EPuckEnv::new(SEED).with_episode_steps(EPISODE_STEPS);
    let random: Vec<_> = (0..TEST_EPISODES)
        .map(|_| episode(&mut random_env, &mut Policy::Random(&mut dice)))
        .collect();

    // What the greedy policy does where it sees nothing: equation 9 pays |speed|, so reversing is paid
    // as well as going forward (printed, for the report: a finding about the reward, not asserted).
    let nowhere = 0;
    let (l, r) = EPuckEnv::motors_for(q.greedy(nowhere).unwrap()).unwrap();
    let feel_front = tether_emulator::world::epuck::LEVELS; // left NOWHERE, front FEEL, right NOWHERE
    let (fl, fr) = EPuckEnv::motors_for(q.greedy(feel_front).unwrap()).unwrap();
    eprintln!("greedy motors: nothing seen ({l}, {r}); FEEL in front ({fl}, {fr})");
    let (first_steps, first_reward) = measure(&training[..TEST_EPISODES]);
    let (learned_steps, learned_reward) = measure(&tested);
    let (random_steps, random_reward) = measure(&random);
    eprintln!(
        "steps/episode: first {TEST_EPISODES} training {first_steps:.1}, greedy {learned_steps:.1}, random {random_steps:.1}; \
         reward/step: first training {first_reward:.3}, greedy {learned_reward:.3}, random {random_reward:.3}"
    );
    assert!(
        learned_steps > 2.0 * random_steps,
        "greedy {learned_steps:.1} vs random {random_steps:.1} steps"
    );
    assert!(
        learned_steps > first_steps,
        "no progress over training: {first_steps:.1} -> {learned_steps:.1}"
    );
    assert!(
        learned_reward > random_reward,
        "reward/step greedy {learned_reward:.3} vs random {random_reward:.3}"
    );
}
