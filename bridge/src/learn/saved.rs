//! A learner's state as the JSON that [`Learner::save`](super::Learner::save) returns and
//! [`Learner::load`](super::Learner::load) reads: one place for the encoding, for the check that a saved
//! state names the learner reading it, and for the error either gives.

use super::LearnError;
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// The error a load of `learner` gives for a saved state that does not fit, from the reason.
pub(crate) fn bad_save(learner: &'static str) -> impl Fn(String) -> LearnError + Copy {
    move |reason| LearnError::BadSave { learner, reason }
}

/// `saved` (a learner's `Saved` struct, with a `learner` field) as JSON.
pub(crate) fn encode<T: Serialize>(learner: &'static str, saved: &T) -> Result<Value, LearnError> {
    serde_json::to_value(saved).map_err(|e| bad_save(learner)(e.to_string()))
}

/// Reads `saved` as `learner`'s `Saved` struct, first checking that its `learner` field names it (a state
/// saved by another learner is refused by name, not by the first field that fails to parse).
pub(crate) fn decode<'a, T: Deserialize<'a>>(
    learner: &'static str,
    saved: &'a Value,
) -> Result<T, LearnError> {
    let bad = bad_save(learner);
    if let Some(name) = saved.get("learner").and_then(Value::as_str)
        && name != learner
    {
        return Err(bad(format!("it was saved by {name:?}")));
    }
    T::deserialize(saved).map_err(|e| bad(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct Saved {
        learner: String,
        steps: u64,
    }

    #[test]
    fn round_trips_and_refuses_another_learner_by_name() {
        let saved = Saved { learner: "q".into(), steps: 7 };
        let json = encode("q", &saved).unwrap();
        assert_eq!(decode::<Saved>("q", &json).unwrap(), saved);
        let err = decode::<Saved>("qlite", &json).unwrap_err().to_string();
        assert_eq!(err, "cannot load the saved qlite: it was saved by \"q\"");
        let damaged = serde_json::json!({"learner": "q", "steps": "many"});
        let err = decode::<Saved>("q", &damaged).unwrap_err().to_string();
        assert!(err.starts_with("cannot load the saved q: invalid type"), "{err}");
    }
}
