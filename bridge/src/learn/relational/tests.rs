//! The relational learner's own tests: parsing of its knowledge, learning on a handmade chain of
//! transitions, save / load, and bad input refused.

use super::*;
use crate::learn::Schedule;

pub(super) fn config(knowledge: KnowledgeConfig) -> RelationalQConfig {
    RelationalQConfig {
        alpha: 0.5,
        gamma: 0.5,
        init: 0.0,
        exploration: Exploration::Boltzmann {
            temperature: Schedule::Constant { value: 0.1 },
        },
        tree: TreeConfig {
            min_samples: 20,
            min_side: 5,
            ..TreeConfig::default()
        },
        knowledge,
        max_buffer: DEFAULT_MAX_BUFFER,
    }
}

/// The knowledge of experiments/epuck-relational.toml.
pub(super) fn symmetry() -> KnowledgeConfig {
    KnowledgeConfig {
        facts: ["is_left_sensor(left_pair).", "is_right_sensor(right_pair).", "mirror(left_pair, right_pair).", "mirror(right_pair, left_pair)."]
            .map(String::from)
            .to_vec(),
        rules: [
            "side_sensor(S) :- is_left_sensor(S).",
            "side_sensor(S) :- is_right_sensor(S).",
            "opposite_action_to_sensor(S, A) :- is_left_sensor(S), turn(A, right).",
            "opposite_action_to_sensor(S, A) :- is_right_sensor(S), turn(A, left).",
        ]
        .map(String::from)
        .to_vec(),
        types: ["is_left_sensor(sensor), is_right_sensor(sensor), side_sensor(sensor), mirror(sensor, sensor), opposite_action_to_sensor(sensor, action)"]
            .map(String::from)
            .to_vec(),
        modes: PLAIN_MODES
            .iter()
            .map(|m| m.to_string())
            .chain(
                [
                    "side_sensor(S), level(S, L), at_least(L, #level), opposite_action_to_sensor(S, +action)",
                    "side_sensor(S), level(S, L), mirror(S, T), level(T, M), at_least(L, M), opposite_action_to_sensor(S, +action)",
                    "opposite_action_to_sensor(+sensor, +action)",
                ]
                .map(String::from),
            )
            .collect(),
    }
}

fn state(l: Level, f: Level, r: Level) -> usize {
    rules::state_of_levels([l, f, r])
}

use tether_emulator::world::epuck::{ACTIONS, EPuckEnv, Level, STATES};

/// Shown only the left side: a wall near on the left pays 1 for turning right (away) and nothing
/// else, nothing seen pays nothing; the right side never appears.
fn left_side_lessons(q: &mut RelationalQ) {
    let left_near = state(Level::Near, Level::Nowhere, Level::Nowhere);
    let clear = state(Level::Nowhere, Level::Nowhere, Level::Nowhere);
    let mut dice = Rng::new(3);
    for _ in 0..100 {
        for i in 0..10 {
            let action = dice.below(ACTIONS as u64) as usize;
            let (l, r) = EPuckEnv::motors_for(action).unwrap();
            let (s, reward) = if i % 2 == 0 {
                (left_near, f64::from(u8::from(l > r)))
            } else {
                (clear, 0.0)
            };
            q.learn(&Transition {
                state: s,
                action,
                reward,
                next_state: s,
                terminal: true,
            })
            .unwrap();
        }
        q.end_episode().unwrap();
    }
}

#[test]
fn what_is_learned_on_the_left_holds_on_the_right_only_with_the_symmetry_knowledge() {
    let right_near = state(Level::Nowhere, Level::Nowhere, Level::Near);
    // (300, -500) turns right, (-500, 300) left.
    let (turn_left, turn_right) = (3, 15);
    let mut with = RelationalQ::new(STATES, ACTIONS, config(symmetry()), 1).unwrap();
    left_side_lessons(&mut with);
    let text = with.rules_text();
    assert!(text.contains("opposite_action_to_sensor(S"), "{text}");
    // Never seen, yet known: turning away from a wall on the right (left) is worth what turning away
    // from one on the left was.
    assert!(with.value(right_near, turn_left) > 0.9, "{text}");
    assert!(with.value(right_near, turn_right) < 0.1, "{text}");
    let (l, r) = EPuckEnv::motors_for(with.greedy(right_near).unwrap()).unwrap();
    assert!(l < r, "greedy on the right: ({l}, {r})\n{text}");
    assert!(text.contains("Table 2"));

    let mut without =
        RelationalQ::new(STATES, ACTIONS, config(KnowledgeConfig::default()), 1).unwrap();
    left_side_lessons(&mut without);
    let text = without.rules_text();
    assert!(without.value(right_near, turn_left) < 0.1, "{text}");
}

#[test]
fn save_load_round_trips_and_bad_input_is_refused() {
    let mut q = RelationalQ::new(STATES, ACTIONS, config(symmetry()), 5).unwrap();
    let s = state(Level::Far, Level::Near, Level::Nowhere);
    for i in 0..300 {
        let a = q.select(s).unwrap();
        q.learn(&Transition {
            state: s,
            action: a,
            reward: (a % 3) as f64,
            next_state: s,
            terminal: i % 10 == 9,
        })
        .unwrap();
        if i % 10 == 9 {
            q.end_episode().unwrap();
        }
    }
    q.learn(&Transition {
        state: s,
        action: 1,
        reward: 1.0,
        next_state: s,
        terminal: false,
    })
    .unwrap();
    let saved = q.save().unwrap();
    let mut other = RelationalQ::new(STATES, ACTIONS, config(symmetry()), 9).unwrap();
    other.load(&saved).unwrap();
    assert_eq!(other.select(s).unwrap(), q.select(s).unwrap());
    other.end_episode().unwrap();
    q.end_episode().unwrap();
    assert_eq!(other.table(), q.table());
    assert_eq!(other.tree(), q.tree());
    // A damaged save is refused, not panicked on.
    let mut broken = saved.clone();
    broken["tree"]["leaf_of"] = serde_json::json!([0, 1]);
    assert!(other.load(&broken).is_err());
    let mut broken = saved.clone();
    broken["tree"]["nodes"] = serde_json::json!([]);
    assert!(other.load(&broken).is_err());
    assert!(
        other
            .load(&serde_json::json!({"learner": "q-learning"}))
            .is_err()
    );
    // Bad transitions, shapes, parameters and knowledge.
    assert!(matches!(q.select(STATES), Err(LearnError::BadState { .. })));
    assert!(
        q.learn(&Transition {
            state: 0,
            action: ACTIONS,
            reward: 0.0,
            next_state: 0,
            terminal: false
        })
        .is_err()
    );
    assert!(
        q.learn(&Transition {
            state: 0,
            action: 0,
            reward: f64::NAN,
            next_state: 0,
            terminal: false
        })
        .is_err()
    );
    assert!(RelationalQ::new(16, 4, config(symmetry()), 1).is_err());
    assert!(
        RelationalQ::new(
            STATES,
            ACTIONS,
            RelationalQConfig {
                alpha: 0.0,
                ..config(symmetry())
            },
            1
        )
        .is_err()
    );
    let mut k = symmetry();
    k.rules.push("broken(X :- y".into());
    assert!(matches!(
        RelationalQ::new(STATES, ACTIONS, config(k), 1),
        Err(LearnError::BadKnowledge { .. })
    ));
    let mut k = symmetry();
    k.modes.push("undeclared(+action)".into());
    assert!(matches!(
        RelationalQ::new(STATES, ACTIONS, config(k), 1),
        Err(LearnError::BadKnowledge { .. })
    ));
    let mut k = symmetry();
    k.facts.push("is_left_sensor(X).".into());
    assert!(matches!(
        RelationalQ::new(STATES, ACTIONS, config(k), 1),
        Err(LearnError::BadKnowledge { .. })
    ));
}

/// Both sides: a wall near on the left pays for turning right, one near on the right for turning left,
/// nothing seen pays nothing.
fn both_side_lessons(q: &mut RelationalQ, episodes: usize) {
    let left_near = state(Level::Near, Level::Nowhere, Level::Nowhere);
    let right_near = state(Level::Nowhere, Level::Nowhere, Level::Near);
    let clear = state(Level::Nowhere, Level::Nowhere, Level::Nowhere);
    let mut dice = Rng::new(11);
    for _ in 0..episodes {
        for i in 0..12 {
            let action = dice.below(ACTIONS as u64) as usize;
            let (l, r) = EPuckEnv::motors_for(action).unwrap();
            let (s, reward) = match i % 3 {
                0 => (left_near, f64::from(u8::from(l > r))),
                1 => (right_near, f64::from(u8::from(l < r))),
                _ => (clear, 0.0),
            };
            q.learn(&Transition {
                state: s,
                action,
                reward,
                next_state: s,
                terminal: true,
            })
            .unwrap();
        }
        q.end_episode().unwrap();
    }
}

#[test]
fn the_symmetry_knowledge_needs_fewer_leaves_for_the_same_lesson() {
    let mut with = RelationalQ::new(STATES, ACTIONS, config(symmetry()), 1).unwrap();
    let mut without =
        RelationalQ::new(STATES, ACTIONS, config(KnowledgeConfig::default()), 1).unwrap();
    both_side_lessons(&mut with, 200);
    both_side_lessons(&mut without, 200);
    let (a, b) = (with.leaves(), without.leaves());
    eprintln!(
        "leaves with {a}, without {b}\n{}\n{}",
        with.rules_text(),
        without.rules_text()
    );
    // One relational test says it all: "a side sensor is near and the action turns away from it".
    assert_eq!(a, 2, "{}", with.rules_text());
    assert!(b >= 4, "{}", without.rules_text());
    // Both fit the lesson: turning away from either wall is worth about 1, everything else about 0.
    for q in [&with, &without] {
        let right_near = state(Level::Nowhere, Level::Nowhere, Level::Near);
        assert!(
            q.value(right_near, 3) > 0.8 && q.value(right_near, 15) < 0.2,
            "{}",
            q.rules_text()
        );
    }
}
