//! The Gymnasium worlds against gymnasium itself: every entry of FrozenLake-v1's (slippery and not)
//! and Taxi-v3's transition tables `P[s][a]`, their initial-state distributions and their step limits,
//! compared with what gymnasium from PyPI builds (tests/gym/gym_tables.py prints them as JSON).
//! Needs python3 with gymnasium: `.ci/run` installs gymnasium==1.2.3 in target/gym-venv and runs this
//! with `--ignored` ($TETHER_PYTHON names the venv's python3); without it the test fails, naming the
//! pip command.

use std::process::Command;

use serde_json::Value;
use tether_emulator::world::Outcome;
use tether_emulator::world::frozen_lake::{self, FrozenLake};
use tether_emulator::world::taxi::{self, Taxi};
use tether_tests::repo_root;

/// The gymnasium release the tables were checked against (FACTS.md).
const GYMNASIUM_VERSION: &str = "1.2.3";

/// The Python that runs the script: $TETHER_PYTHON (.ci/run's venv), else python3 from PATH.
fn python() -> String {
    std::env::var("TETHER_PYTHON").unwrap_or_else(|_| "python3".to_owned())
}

fn gymnasium_tables() -> Value {
    let script = repo_root().join("tests/gym/gym_tables.py");
    let out = Command::new(python())
        .arg(&script)
        .output()
        .unwrap_or_else(|e| panic!("running {}: {e}", python()));
    assert!(
        out.status.success(),
        "{} {} failed ({}): is gymnasium installed? python3 -m pip install gymnasium=={GYMNASIUM_VERSION}\n{}",
        python(),
        script.display(),
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("the script prints JSON")
}

/// A probability the script wrote as Python's repr, read back bit for bit.
fn probability(v: &Value) -> f64 {
    v.as_str()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("a probability string, got {v}"))
}

fn outcome(v: &Value) -> Outcome {
    let o = v.as_array().expect("an outcome is a list");
    (
        probability(&o[0]),
        o[1].as_u64().expect("a next state") as usize,
        o[2].as_f64().expect("a reward"),
        o[3].as_bool().expect("a terminated flag"),
    )
}

/// Compares gymnasium's `P` with ours, entry by entry, exactly; returns how many outcomes it checked.
fn compare_table(name: &str, theirs: &Value, ours: impl Fn(usize, usize) -> Vec<Outcome>) -> usize {
    let rows = theirs.as_array().expect("P is a list of states");
    let mut checked = 0;
    for (s, row) in rows.iter().enumerate() {
        for (a, outcomes) in row
            .as_array()
            .expect("a state's actions")
            .iter()
            .enumerate()
        {
            let theirs: Vec<Outcome> = outcomes
                .as_array()
                .expect("outcomes")
                .iter()
                .map(outcome)
                .collect();
            let mine = ours(s, a);
            // Bitwise on the probabilities: f64 equality would also accept -0.0 for 0.0, nothing else.
            let same = theirs.len() == mine.len()
                && theirs.iter().zip(&mine).all(|(t, m)| {
                    t.0.to_bits() == m.0.to_bits() && t.1 == m.1 && t.2 == m.2 && t.3 == m.3
                });
            assert!(
                same,
                "{name}: P[{s}][{a}] is {mine:?} here, gymnasium has {theirs:?}"
            );
            checked += theirs.len();
        }
    }
    checked
}

fn initial(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("a distribution")
        .iter()
        .map(probability)
        .collect()
}

#[test]
#[ignore = "oracle: gymnasium from PyPI, run from .ci/run"]
fn transition_tables_initial_states_and_limits_equal_gymnasiums() {
    let g = gymnasium_tables();
    assert_eq!(
        g["gymnasium"], GYMNASIUM_VERSION,
        "the tables were checked against gymnasium {GYMNASIUM_VERSION}"
    );

    for (key, slippery) in [
        ("frozen_lake_slippery", true),
        ("frozen_lake_not_slippery", false),
    ] {
        let lake = FrozenLake::new(slippery, 0);
        let table = &g[key]["table"];
        assert_eq!(table.as_array().map(Vec::len), Some(16), "{key}: 16 states");
        let n = compare_table(key, table, |s, a| lake.transitions(s, a));
        assert_eq!(
            n,
            if slippery { 11 * 4 * 3 + 5 * 4 } else { 16 * 4 },
            "{key}: outcomes compared"
        );
        // The episode always starts on S, state 0.
        let mut start = vec![0.0; 16];
        start[0] = 1.0;
        assert_eq!(
            initial(&g[key]["initial"]),
            start,
            "{key}: initial-state distribution"
        );
        assert_eq!(
            g[key]["max_episode_steps"],
            frozen_lake::TIME_LIMIT,
            "{key}: step limit"
        );
    }

    let world = Taxi::new(0);
    let table = &g["taxi"]["table"];
    assert_eq!(table.as_array().map(Vec::len), Some(taxi::STATES));
    let n = compare_table("taxi", table, |s, a| world.transitions(s, a));
    assert_eq!(n, taxi::STATES * taxi::ACTIONS);
    let theirs = initial(&g["taxi"]["initial"]);
    let ours = Taxi::initial_distribution();
    assert!(
        theirs
            .iter()
            .zip(&ours)
            .all(|(t, o)| t.to_bits() == o.to_bits())
            && theirs.len() == ours.len(),
        "taxi: the initial-state distributions differ"
    );
    assert_eq!(g["taxi"]["max_episode_steps"], taxi::TIME_LIMIT);
    // gymnasium's resets land only on states the distribution allows, and on (nearly) all of them.
    let reached: Vec<usize> = g["taxi"]["reset_states"]
        .as_array()
        .expect("reset states")
        .iter()
        .map(|v| v.as_u64().expect("a state") as usize)
        .collect();
    assert!(
        reached.iter().all(|&s| ours[s] > 0.0),
        "gymnasium reset into a state we give no weight"
    );
    assert!(
        reached.len() > 290,
        "5000 gymnasium resets reached only {} of the 300 initial states",
        reached.len()
    );
}
