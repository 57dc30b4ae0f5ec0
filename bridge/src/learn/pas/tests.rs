use super::*;
use tether_emulator::world::holland_maze::{Action, HollandMaze, MazeConfig};
use tether_emulator::world::{Env, Observation};

const FREE: usize = Percept::FreeSpace as usize;
const WALL_AHEAD: usize = Percept::WallAhead as usize;
const WALL_PORT: usize = Percept::WallPort as usize;
const CORRIDOR: usize = Percept::Corridor as usize;
const AHEAD: usize = Action::Ahead as usize;
const LEFT: usize = Action::Left as usize;
const RIGHT: usize = Action::Right as usize;
const STOP: usize = Action::Stop as usize;

fn step(state: usize, action: usize, reward: f64, next_state: usize, terminal: bool) -> Transition {
    Transition {
        state,
        action,
        reward,
        next_state,
        terminal,
    }
}

fn draws(l: &mut PasLearner, percept: usize) -> std::collections::BTreeMap<usize, usize> {
    let mut seen = std::collections::BTreeMap::new();
    for _ in 0..400 {
        *seen.entry(l.select(percept).unwrap()).or_insert(0) += 1;
    }
    seen
}

#[test]
fn values_start_null_and_choices_are_consistent_with_the_percept() {
    let mut l = PasLearner::new(PasConfig::default(), 1).unwrap();
    assert_eq!(l.states_seen(), 0);
    assert_eq!(
        draws(&mut l, CORRIDOR).keys().copied().collect::<Vec<_>>(),
        [AHEAD, STOP]
    );
    assert_eq!(
        draws(&mut l, WALL_AHEAD)
            .keys()
            .copied()
            .collect::<Vec<_>>(),
        [LEFT, RIGHT]
    );
    let mut free = PasLearner::new(
        PasConfig {
            constrain: false,
            ..PasConfig::default()
        },
        1,
    )
    .unwrap();
    assert_eq!(draws(&mut free, CORRIDOR).len(), ACTIONS);

    let key = l.key(CORRIDOR);
    l.learn(&step(CORRIDOR, AHEAD, 0.0, WALL_AHEAD, false))
        .unwrap();
    assert_eq!(l.states_seen(), 1);
    assert_eq!(
        l.tried(key, AHEAD),
        Some(0.0),
        "a tried action has a value, zero here"
    );
    assert_eq!(l.tried(key, STOP), None, "an untried one stays null");
}

#[test]
fn a_value_over_the_threshold_makes_the_choice_deterministic() {
    let mut l = PasLearner::new(
        PasConfig {
            world_model: false,
            ..PasConfig::default()
        },
        2,
    )
    .unwrap();
    l.learn(&step(WALL_AHEAD, RIGHT, 1.0, FREE, true)).unwrap();
    assert_eq!(
        draws(&mut l, WALL_AHEAD).into_iter().collect::<Vec<_>>(),
        [(RIGHT, 400)]
    );

    // Below the threshold (a punished LEFT at -0.5, an untried RIGHT at init 0): still stochastic, biased
    // away from the punished action (softmax at 0.2: about 8 % LEFT).
    let mut l = PasLearner::new(
        PasConfig {
            world_model: false,
            ..PasConfig::default()
        },
        2,
    )
    .unwrap();
    l.learn(&step(WALL_AHEAD, LEFT, -1.0, FREE, true)).unwrap();
    let seen = draws(&mut l, WALL_AHEAD);
    assert!((10..80).contains(&seen[&LEFT]), "{seen:?}");
    assert_eq!(
        l.greedy(WALL_AHEAD).unwrap(),
        LEFT,
        "greedy takes the only valued action"
    );
}

/// Two histories that share the last three elements (WALL_AHEAD now, AHEAD, CORRIDOR before it).
fn similar_histories(l: &mut PasLearner, first: bool) {
    l.end_episode().unwrap();
    let (p, a) = if first {
        (FREE, LEFT)
    } else {
        (WALL_PORT, RIGHT)
    };
    l.advance(p, a).unwrap();
    l.advance(CORRIDOR, AHEAD).unwrap();
}

#[test]
fn untried_actions_are_estimated_from_similar_states_and_learn_from_the_estimate() {
    let config = PasConfig {
        depth: 2,
        similarity: 3,
        world_model: false,
        ..PasConfig::default()
    };
    for generalise in [true, false] {
        let mut l = PasLearner::new(
            PasConfig {
                generalise,
                ..config
            },
            3,
        )
        .unwrap();
        similar_histories(&mut l, true);
        l.learn(&step(WALL_AHEAD, RIGHT, 1.0, FREE, true)).unwrap();
        similar_histories(&mut l, false);
        let key = l.key(WALL_AHEAD);
        assert_eq!(l.tried(key, RIGHT), None);
        if generalise {
            assert_eq!(l.value(key, RIGHT), Some(0.5));
            assert_eq!(
                l.select(WALL_AHEAD).unwrap(),
                RIGHT,
                "the estimate is the best value and over the threshold"
            );
        } else {
            assert_eq!(l.value(key, RIGHT), None);
        }
        l.learn(&step(WALL_AHEAD, RIGHT, 1.0, FREE, true)).unwrap();
        // From the estimate 0.5: 0.5 + 0.5 (1 - 0.5); from null (init 0): 0.5.
        assert_eq!(
            l.tried(key, RIGHT),
            Some(if generalise { 0.75 } else { 0.5 })
        );
    }
    // States sharing fewer than `similarity` elements give no estimate.
    let mut l = PasLearner::new(
        PasConfig {
            similarity: 4,
            ..config
        },
        3,
    )
    .unwrap();
    similar_histories(&mut l, true);
    l.learn(&step(WALL_AHEAD, RIGHT, 1.0, FREE, true)).unwrap();
    similar_histories(&mut l, false);
    assert_eq!(l.value(l.key(WALL_AHEAD), RIGHT), None);
}

/// One trial down a four-step chain to a reward: FREE -> WALL_PORT -> CORRIDOR -> WALL_AHEAD -> goal.
fn chain(l: &mut PasLearner) {
    for t in [
        step(FREE, AHEAD, 0.0, WALL_PORT, false),
        step(WALL_PORT, AHEAD, 0.0, CORRIDOR, false),
        step(CORRIDOR, AHEAD, 0.0, WALL_AHEAD, false),
        step(WALL_AHEAD, RIGHT, 1.0, FREE, true),
    ] {
        l.learn(&t).unwrap();
    }
}

#[test]
fn the_world_model_carries_a_new_reward_back_along_the_chain_within_its_bound() {
    let config = PasConfig {
        depth: 0,
        generalise: false,
        model_alpha: 0.5,
        ..PasConfig::default()
    };
    let start = |l: &PasLearner| l.tried(l.key(FREE), AHEAD);
    let corridor = |l: &PasLearner| l.tried(l.key(CORRIDOR), AHEAD);

    let mut plain = PasLearner::new(
        PasConfig {
            world_model: false,
            ..config
        },
        4,
    )
    .unwrap();
    chain(&mut plain);
    assert_eq!(
        (start(&plain), corridor(&plain)),
        (Some(0.0), Some(0.0)),
        "one step back per trial"
    );

    let mut model = PasLearner::new(config, 4).unwrap();
    chain(&mut model);
    // 0.5 at the goal, then 0.5 * 0.9 * 0.5 = 0.225 one back, and so on to the start.
    assert_eq!(corridor(&model), Some(0.225));
    assert!(
        start(&model).is_some_and(|v| v > 0.0),
        "{:?}",
        start(&model)
    );
    assert_eq!(model.model_steps(), 3);
    assert_eq!(model.model_len(), 4);

    let mut bounded = PasLearner::new(
        PasConfig {
            model_updates: 1,
            ..config
        },
        4,
    )
    .unwrap();
    chain(&mut bounded);
    assert_eq!(
        (corridor(&bounded), start(&bounded)),
        (Some(0.225), Some(0.0))
    );
    assert_eq!(bounded.model_steps(), 1);
}

#[test]
fn the_table_projects_on_the_current_percept_and_episodes_reset_the_sequence() {
    let mut l = PasLearner::new(
        PasConfig {
            world_model: false,
            ..PasConfig::default()
        },
        5,
    )
    .unwrap();
    let fresh = l.key(WALL_AHEAD);
    chain(&mut l);
    assert_eq!(
        l.key(WALL_AHEAD),
        fresh,
        "a terminal step forgets the sequence"
    );
    l.advance(CORRIDOR, AHEAD).unwrap();
    assert_ne!(l.key(WALL_AHEAD), fresh);
    l.end_episode().unwrap();
    assert_eq!(l.key(WALL_AHEAD), fresh);
    let table = l.table().unwrap();
    assert_eq!((table.states, table.actions), (PERCEPTS, ACTIONS));
    assert_eq!(table.get(WALL_AHEAD, RIGHT), 0.5);
    assert_eq!(table.get(WALL_AHEAD, LEFT), 0.0);
}

fn trials(l: &mut PasLearner, env: &mut HollandMaze, n: usize) -> Vec<u32> {
    (0..n)
        .map(|_| {
            let Observation::Discrete(mut s) = env.reset() else {
                unreachable!()
            };
            let mut steps = 0;
            loop {
                let a = l.select(s).unwrap();
                let out = env.step(a).unwrap();
                let next = out.observation.discrete().unwrap();
                l.learn(&step(s, a, out.reward, next, out.terminated))
                    .unwrap();
                steps += 1;
                s = next;
                if out.terminated || out.truncated {
                    l.end_episode().unwrap();
                    return steps;
                }
            }
        })
        .collect()
}

#[test]
fn save_and_load_continue_exactly() {
    let mut l = PasLearner::new(PasConfig::default(), 6).unwrap();
    let mut env = HollandMaze::new(MazeConfig::default(), 6).unwrap();
    trials(&mut l, &mut env, 10);
    // Mid-trial, so the history is saved too.
    env.reset();
    l.advance(CORRIDOR, AHEAD).unwrap();
    let saved = l.save().unwrap();
    let mut copy = PasLearner::new(
        PasConfig {
            depth: 1,
            ..PasConfig::default()
        },
        99,
    )
    .unwrap();
    copy.load(&saved).unwrap();
    assert_eq!(copy.save().unwrap(), saved);
    let (mut a, mut b) = (
        HollandMaze::new(MazeConfig::default(), 7).unwrap(),
        HollandMaze::new(MazeConfig::default(), 7).unwrap(),
    );
    assert_eq!(trials(&mut l, &mut a, 5), trials(&mut copy, &mut b, 5));
    assert_eq!(l.save().unwrap(), copy.save().unwrap());
}

#[test]
fn bad_input_is_an_error() {
    let mut l = PasLearner::new(PasConfig::default(), 0).unwrap();
    assert!(matches!(
        l.select(PERCEPTS),
        Err(LearnError::BadState { .. })
    ));
    assert!(matches!(
        l.learn(&step(0, ACTIONS, 0.0, 1, false)),
        Err(LearnError::BadAction { .. })
    ));
    assert!(matches!(
        l.learn(&step(0, 0, f64::NAN, 1, false)),
        Err(LearnError::BadParameter { .. })
    ));
    assert!(matches!(l.advance(0, 9), Err(LearnError::BadAction { .. })));
    for bad in [
        PasConfig {
            alpha: 0.0,
            ..PasConfig::default()
        },
        PasConfig {
            depth: MAX_DEPTH + 1,
            ..PasConfig::default()
        },
        PasConfig {
            temperature: 0.0,
            ..PasConfig::default()
        },
        PasConfig {
            threshold: f64::INFINITY,
            ..PasConfig::default()
        },
        PasConfig {
            significance: -1.0,
            ..PasConfig::default()
        },
        PasConfig {
            model_updates: MAX_MODEL_UPDATES + 1,
            ..PasConfig::default()
        },
    ] {
        assert!(
            matches!(
                PasLearner::new(bad, 0),
                Err(LearnError::BadParameter { .. })
            ),
            "{bad:?}"
        );
    }
    assert!(matches!(
        l.load(&serde_json::json!({"learner": "pas"})),
        Err(LearnError::BadSave { .. })
    ));
    let other = super::super::q::QLearner::new(8, 4, Default::default(), 0)
        .unwrap()
        .save()
        .unwrap();
    assert!(matches!(l.load(&other), Err(LearnError::BadSave { .. })));
    let mut damaged = l.save().unwrap();
    damaged["history"] = serde_json::json!([[9, 0]]);
    assert!(matches!(l.load(&damaged), Err(LearnError::BadSave { .. })));
}

#[test]
fn the_config_reads_with_defaults_and_rejects_unknown_keys() {
    let c: PasConfig =
        serde_json::from_value(serde_json::json!({"threshold": 0.2, "world_model": false}))
            .unwrap();
    assert_eq!((c.threshold, c.world_model, c.depth), (0.2, false, 4));
    assert!(serde_json::from_value::<PasConfig>(serde_json::json!({"treshold": 0.2})).is_err());
}
