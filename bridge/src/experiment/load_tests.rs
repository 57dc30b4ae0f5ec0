//! The experiment file's checks: each way a file can be wrong names its line and key.

use super::defaults::{DEFAULT_EXPERIMENT, LAKE_EXPERIMENT};
use super::{ExperimentError, load_str};

fn error_of(text: &str) -> (usize, Option<String>, String) {
    match load_str(text, "t.toml") {
        Err(ExperimentError::Invalid {
            at,
            key,
            message,
            hint,
        }) => {
            assert_eq!(at.file, "t.toml");
            assert!(!hint.is_empty());
            (at.line, key, message)
        }
        other => panic!("expected an Invalid error, got {other:?}"),
    }
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn the_experiments_load_and_round_trip_through_their_resolved_form() {
    let exp = load_str(LAKE_EXPERIMENT, "lake").unwrap();
    assert_eq!(exp.world.name, "frozen-lake");
    assert_eq!(exp.learner.params["alpha"].as_float(), Some(0.1));
    let default = load_str(DEFAULT_EXPERIMENT, "default").unwrap();
    assert_eq!((default.world.name.as_str(), default.learner.name.as_str()), ("alice-x-maze", "compact-q"));
    assert_eq!(default.learner.params["theta_q"].as_integer(), Some(100));
    for exp in [exp, default] {
        let text = exp.to_toml().unwrap();
        let again = load_str(&text, "resolved").unwrap();
        assert_eq!(again, exp);
        assert_eq!(again.to_toml().unwrap(), text);
    }
}

#[test]
fn an_on_device_experiment_names_wired_worlds_and_device_learners() {
    let wrong_world = DEFAULT_EXPERIMENT.replace("name = \"alice-x-maze\"", "name = \"frozen-lake\"");
    let e = load_str(&wrong_world, "t.toml").unwrap_err().to_string();
    assert!(e.contains("no wired world is called `frozen-lake`"), "{e}");
    let wrong_key = DEFAULT_EXPERIMENT.replace("period_ms = 200", "period = 200");
    let e = load_str(&wrong_key, "t.toml").unwrap_err().to_string();
    assert!(e.contains("unknown field `period`"), "{e}");
}

#[test]
fn defaults_are_filled_in() {
    let text = "name = \"x\"\n[world]\nname = \"frozen-lake\"\n[learner]\nname = \"q-learning\"\nalpha = 0.5\ngamma = 0.9\n\
                [learner.exploration]\npolicy = \"epsilon-greedy\"\nepsilon = { kind = \"constant\", value = 0.1 }\n\
                [budget]\nepisodes = 10\n";
    let exp = load_str(text, "t.toml").unwrap();
    assert_eq!(exp.world.params["slippery"].as_bool(), Some(true));
    assert_eq!(exp.learner.params["init"].as_float(), Some(0.0));
    assert_eq!(exp.body.eval.episodes, super::config::DEFAULT_EVAL_EPISODES);
    let resolved = exp.to_toml().unwrap();
    assert!(resolved.contains("slippery = true"), "{resolved}");
    assert!(resolved.contains("checkpoint_every = 1000"), "{resolved}");
}

#[test]
fn an_unknown_key_in_a_world_is_named_at_its_line() {
    let text = LAKE_EXPERIMENT.replace("slippery = true", "slipery = true");
    let (line, key, message) = error_of(&text);
    assert_eq!(line, line_of(&text, "slipery"));
    assert_eq!(key.as_deref(), Some("world.slipery"));
    assert!(message.contains("slippery"), "{message}");
}

#[test]
fn a_wrong_type_in_the_learner_is_named_at_its_line() {
    let text = LAKE_EXPERIMENT.replace("alpha = 0.1", "alpha = \"fast\"");
    let (line, key, _) = error_of(&text);
    assert_eq!(
        (line, key.as_deref()),
        (line_of(&text, "alpha = \"fast\""), Some("learner.alpha"))
    );
}

#[test]
fn an_unknown_top_level_or_section_key_is_named() {
    let text = LAKE_EXPERIMENT.replace("seed = 1", "sead = 1");
    assert_eq!(error_of(&text).1.as_deref(), Some("sead"));
    let text = LAKE_EXPERIMENT.replace("episodes = 10000", "episode = 10000");
    let (line, key, _) = error_of(&text);
    assert_eq!(
        (line, key.as_deref()),
        (line_of(&text, "episode = 10000"), Some("budget.episode"))
    );
    let text = LAKE_EXPERIMENT.replace("policy = \"boltzmann\"", "policy = \"boltzman\"");
    assert_eq!(
        error_of(&text).1.as_deref(),
        Some("learner.exploration.policy")
    );
    // Inside an inline table of a tagged enum: the line of the typo and the full path.
    let text = LAKE_EXPERIMENT.replace("rate = 0.9999", "rat = 0.9999");
    let (line, key, _) = error_of(&text);
    assert_eq!(
        (line, key.as_deref()),
        (
            line_of(&text, "rat = 0.9999"),
            Some("learner.exploration.temperature.rat")
        )
    );
}

#[test]
fn a_missing_key_and_an_unknown_name_are_named() {
    let text = LAKE_EXPERIMENT.replace("gamma = 0.99\n", "");
    let (_, key, message) = error_of(&text);
    assert_eq!(key.as_deref(), Some("learner.gamma"), "{message}");
    let text = LAKE_EXPERIMENT.replace("name = \"frozen-lake\"", "name = \"frozen-pond\"");
    let (line, key, _) = error_of(&text);
    assert_eq!(
        (line, key.as_deref()),
        (line_of(&text, "frozen-pond"), Some("world.name"))
    );
}

#[test]
fn values_the_learner_refuses_are_named_at_their_line() {
    let text = LAKE_EXPERIMENT.replace("alpha = 0.1", "alpha = 2.0");
    let (line, key, _) = error_of(&text);
    assert_eq!(
        (line, key.as_deref()),
        (line_of(&text, "alpha = 2.0"), Some("learner.alpha"))
    );
    let text = LAKE_EXPERIMENT.replace("episodes = 10000", "minutes = 3.0");
    assert_eq!(error_of(&text).1.as_deref(), Some("budget.minutes"));
}

#[test]
fn broken_toml_is_located() {
    let text = LAKE_EXPERIMENT.replace("gamma = 0.99", "gamma = ");
    let (line, _, _) = error_of(&text);
    assert_eq!(line, line_of(&text, "gamma = "));
    assert!(matches!(
        load_str("", "t.toml"),
        Err(ExperimentError::Invalid { .. })
    ));
}

#[test]
#[ignore = "prints the messages for a look"]
fn show_messages() {
    for (from, to) in [
        ("slippery = true", "slipery = true"),
        ("alpha = 0.1", "alpha = \"fast\""),
        ("gamma = 0.99\n", ""),
        ("rate = 0.9999", "rat = 0.9999"),
        ("temperature =", "temprature ="),
        ("episodes = 10000", "episodes = -3"),
        ("alpha = 0.1", "alpha = 2.0"),
    ] {
        println!(
            "{}\n",
            load_str(&LAKE_EXPERIMENT.replace(from, to), "t.toml").unwrap_err()
        );
    }
}
