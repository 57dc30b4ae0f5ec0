//! The short version of 004's Figure 6 (the full one is docs/REPRODUCTION.md's command): tabular
//! against relational Q-learning from their experiment files, a few seeds and episodes, trained in the
//! 100 x 60 cm arena and tested in the 110 x 100 cm one with the hidden zone, into an output folder
//! with the figure, the means and the relational learner's rules.

use tether_bridge::experiment::compare::{Plan, run_into};
use tether_bridge::experiment::load_file;
use tether_bridge::experiment::overrides::{apply, parse_assignment};

const TRAIN: u64 = 20;
const TEST: u64 = 5;
const SEEDS: u64 = 2;

#[test]
fn compare_writes_the_figure_the_means_and_the_rules() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../experiments/");
    let set: Vec<_> = ["world.episode_steps=800", "world.zone_radius_mm=100"]
        .iter()
        .map(|s| parse_assignment(s).unwrap())
        .collect();
    let contestants: Vec<_> = ["epuck-episodic.toml", "epuck-relational.toml"]
        .iter()
        .map(|f| apply(&load_file(format!("{root}{f}").as_ref()).unwrap(), &set, f).unwrap())
        .collect();
    let plan = Plan {
        train: TRAIN,
        test: TEST,
        seeds: SEEDS,
        test_set: vec![parse_assignment("world.arena=test").unwrap()],
        window: 10,
        jobs: 2,
    };
    let dir = std::env::temp_dir().join(format!("tether-epuck-compare-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let report = run_into(&contestants, &plan, &dir).unwrap();
    eprintln!("{report}");
    assert!(report.contains("epuck-episodic") && report.contains("relational-q"));
    let mean = std::fs::read_to_string(dir.join("mean.csv")).unwrap();
    assert_eq!(mean.lines().count() as u64, 1 + TRAIN + TEST);
    assert!(mean.lines().nth(1).unwrap().starts_with("1,train,"));
    assert!(mean.lines().last().unwrap().contains(",test,"));
    let episodes = std::fs::read_to_string(dir.join("episodes.csv")).unwrap();
    assert_eq!(
        episodes.lines().count() as u64,
        1 + 2 * SEEDS * (TRAIN + TEST)
    );
    // Every episode of the e-puck has its fitness (eq. 7-8): S is at most 1 per trial, plus the zone.
    for line in episodes.lines().skip(1) {
        let score: f64 = line.rsplit(',').next().unwrap().parse().unwrap();
        assert!((0.0..=2.0).contains(&score), "{line}");
    }
    let rules = std::fs::read_to_string(dir.join("rules-epuck-relational.txt")).unwrap();
    assert!(
        rules.contains("action(A)") && rules.contains("Table 2"),
        "{rules}"
    );
    assert!(!dir.join("rules-epuck-episodic.txt").exists());
    assert!(std::fs::metadata(dir.join("steps.png")).unwrap().len() > 1000);
    // A folder that holds a comparison is not written over.
    assert!(run_into(&contestants, &plan, &dir).is_err());
    let _ = std::fs::remove_dir_all(&dir);
}
