//! The e-puck driven through the emulated ATmega328P running the committed io-server-epuck image
//! (`epuck-wired`): the firmware turns each Act into PWM duties and direction pins, the wired world
//! reads them off the pins and puts the IR readings on the ADC, the host scales the 10-bit readings
//! back. For a seeded action sequence it agrees with the direct `epuck` world step for step (the same
//! poses, readings to one ADC step, states but where a reading is within one step of a threshold),
//! and relational Q-learning learns through it.

use tether_bridge::experiment::epuck_wired::EPuckWiredEnv;
use tether_bridge::experiment::worlds::EPuckSettings;
use tether_bridge::learn::relational::{RelationalQ, RelationalQConfig};
use tether_bridge::learn::{Learner, Transition};
use tether_emulator::rng::Rng;
use tether_emulator::world::epuck::perception::{GROUPS, groups};
use tether_emulator::world::epuck::wired::ADC_STEP;
use tether_emulator::world::epuck::{ACTIONS, Arena, EPuckEnv, STATES, Speed, state_of};
use tether_emulator::world::{Env, Observation};

/// Table 1's thresholds (the upper bounds of the levels below CRASHED).
const THRESHOLDS: [f64; 6] = [50.0, 300.0, 500.0, 1000.0, 2000.0, 3000.0];

fn settings(episode_steps: u64) -> EPuckSettings {
    EPuckSettings { arena: Arena::training(), speed: Speed::Absolute, zone: None, episode_steps }
}

fn discrete(o: &Observation) -> usize {
    o.discrete().expect("the e-puck's observations are discrete")
}

/// Whether `r` lies within one ADC step above a threshold: its reading rounded down to the ADC's
/// step falls on the other side.
fn near_threshold(r: f64) -> bool {
    THRESHOLDS.iter().any(|&t| r > t && r - t < ADC_STEP)
}

#[test]
fn wired_and_direct_agree_step_for_step_on_a_seeded_action_sequence() {
    const SEED: u64 = 7;
    const STEPS: usize = 6000;
    let mut direct = EPuckEnv::new(SEED).with_episode_steps(3000);
    let mut wired = EPuckWiredEnv::new(settings(3000), SEED).expect("the committed image boots");
    let mut dice = Rng::new(SEED ^ 0xAC7);
    let (mut differ, mut states, mut episodes) = (0, 0, 0);
    let mut seen = std::collections::BTreeSet::new();
    let mut reset = true;
    for t in 0..STEPS {
        if reset {
            let (d, w) = (direct.reset(), wired.reset());
            episodes += 1;
            states += 1;
            differ += usize::from(d != w);
        }
        let a = dice.below(ACTIONS as u64) as usize;
        let d = direct.step(a).expect("direct step");
        let w = wired.step(a).expect("wired step");
        let world = wired.world().expect("the e-puck world");
        // The same motion: the duties read off the pins are the action's speeds exactly.
        assert_eq!(world.robot().position(), direct.robot().position(), "step {t}: pose");
        assert_eq!(world.robot().heading(), direct.robot().heading(), "step {t}: heading");
        assert_eq!(Some(world.speeds()), EPuckEnv::motors_for(a), "step {t}: speeds");
        // The readings, to one ADC step: the firmware converts r / 4, rounded down.
        let (dr, wr) = (direct.readings(), wired.readings());
        for (i, (x, y)) in dr.iter().zip(wr).enumerate() {
            assert_eq!(y, (x / ADC_STEP).floor() * ADC_STEP, "step {t}: ps{i} {x} read as {y}");
        }
        // A state differs only where the group's reading is within one step above a threshold.
        states += 1;
        let (ds, ws) = (discrete(&d.observation), discrete(&w.observation));
        assert_eq!(ds, state_of(&dr));
        if ds != ws {
            differ += 1;
            let (dg, wg) = (groups(&dr), groups(&wr));
            for (g, pair) in GROUPS.iter().enumerate() {
                let r = dr[pair[0]].max(dr[pair[1]]);
                assert!(dg[g] == wg[g] || near_threshold(r), "step {t}: group {g} {:?} vs {:?}, reading {r}", dg[g], wg[g]);
            }
        }
        seen.insert(ds);
        assert!((d.reward - w.reward).abs() < 2.0 * ADC_STEP / 4095.0, "step {t}: reward {} vs {}", d.reward, w.reward);
        // The same contacts: a crash differs only with a level (CRASHED against VERYNEAR).
        assert!(d.terminated == w.terminated || ds != ws, "step {t}: termination {} vs {}", d.terminated, w.terminated);
        reset = d.terminated || d.truncated || w.terminated || w.truncated;
    }
    assert_eq!(wired.missed_steps(), 0, "one Act in every world step");
    eprintln!("{states} states ({episodes} episodes, {} distinct), {differ} differ", seen.len());
    assert!(episodes >= 5 && seen.len() > 30, "the sequence saw too little: {episodes} episodes, {} states", seen.len());
    assert!(differ * 50 <= states, "{differ} of {states} states differ");
}

fn file_config() -> RelationalQConfig {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../experiments/epuck-relational-wired.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let table: toml::Table = text.parse().unwrap();
    let mut learner = table["learner"].as_table().unwrap().clone();
    learner.remove("name");
    toml::Value::Table(learner).try_into().unwrap()
}

/// Steps and reward of one episode, learning or greedy.
fn episode(env: &mut dyn Env, q: &mut RelationalQ, learn: bool) -> (u64, f64) {
    let mut s = discrete(&env.reset());
    let (mut steps, mut reward) = (0, 0.0);
    loop {
        let a = if learn { q.select(s).unwrap() } else { q.exploit(s).unwrap() };
        let step = env.step(a).unwrap();
        let next = discrete(&step.observation);
        if learn {
            let t = Transition { state: s, action: a, reward: step.reward, next_state: next, terminal: step.terminated };
            q.learn(&t).unwrap();
        }
        steps += 1;
        reward += step.reward;
        s = next;
        if step.terminated || step.truncated {
            q.end_episode().unwrap();
            return (steps, reward);
        }
    }
}

/// Mean steps and reward per step of `episodes` episodes of random motor pairs.
fn random_policy(env: &mut dyn Env, seed: u64, episodes: usize) -> (f64, f64) {
    let mut dice = Rng::new(seed ^ 0x5EED);
    let (mut steps, mut reward) = (0u64, 0.0);
    for _ in 0..episodes {
        env.reset();
        loop {
            let step = env.step(dice.below(ACTIONS as u64) as usize).unwrap();
            steps += 1;
            reward += step.reward;
            if step.terminated || step.truncated {
                break;
            }
        }
    }
    (steps as f64 / episodes as f64, reward / steps as f64)
}

/// Train `episodes` episodes, then test `tests` greedy ones: (mean steps, reward per step) of the tests.
fn learn(env: &mut dyn Env, seed: u64, episodes: usize, tests: usize) -> (f64, f64, usize) {
    let mut q = RelationalQ::new(STATES, ACTIONS, file_config(), seed).unwrap();
    for _ in 0..episodes {
        episode(env, &mut q, true);
    }
    let (mut steps, mut reward) = (0, 0.0);
    for _ in 0..tests {
        let (n, r) = episode(env, &mut q, false);
        steps += n;
        reward += r;
    }
    (steps as f64 / tests as f64, reward / steps as f64, q.leaves())
}

#[test]
fn relational_q_learns_through_the_firmware() {
    const SEED: u64 = 1;
    const EPISODE_STEPS: u64 = 1000;
    const EPISODES: usize = 60;
    const TESTS: usize = 10;
    let mut wired = EPuckWiredEnv::new(settings(EPISODE_STEPS), SEED).unwrap();
    let (random_steps, random_reward) = random_policy(&mut wired, SEED, TESTS);
    let mut wired = EPuckWiredEnv::new(settings(EPISODE_STEPS), SEED).unwrap();
    let (steps, reward, leaves) = learn(&mut wired, SEED, EPISODES, TESTS);
    let mut direct = EPuckEnv::new(SEED).with_episode_steps(EPISODE_STEPS);
    let (d_steps, d_reward, d_leaves) = learn(&mut direct, SEED, EPISODES, TESTS);
    eprintln!(
        "wired: greedy {steps:.0} steps/episode, {reward:.3} reward/step, {leaves} leaves; direct {d_steps:.0}, {d_reward:.3}, {d_leaves}; random {random_steps:.0}, {random_reward:.3}; missed {}",
        wired.missed_steps()
    );
    assert_eq!(wired.missed_steps(), 0);
    assert!(reward > 2.0 * random_reward, "greedy {reward:.3} a step vs random {random_reward:.3}");
    // Equation 9's gain: 0.487 a step against 0.178 (seeds 2-4: 0.46-0.49 against 0.18-0.19).
    // Wall avoidance: seed 1's greedy policy lasts 972 steps of 1000 against random pairs' 763 (seeds
    // 2-4: 871-1000 against 538-764).
    assert!(steps > 1.1 * random_steps, "greedy {steps:.0} steps vs random {random_steps:.0}");
}
