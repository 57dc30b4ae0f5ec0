//! Named tensors in safetensors files, and the mapping of candle's errors onto [`LearnError`].

use crate::learn::LearnError;
use candle_core::{Device, Tensor};
use std::collections::HashMap;
use std::path::Path;

/// Tensors by name, as a safetensors file holds them.
pub type Named = HashMap<String, Tensor>;

/// The learner's name in errors.
pub const LEARNER: &str = "ddqn";

/// A candle error as a [`LearnError`].
pub fn be(e: candle_core::Error) -> LearnError {
    LearnError::Backend {
        learner: LEARNER,
        reason: e.to_string(),
    }
}

/// A saved learner that does not fit.
pub fn bad_save(reason: String) -> LearnError {
    LearnError::BadSave {
        learner: LEARNER,
        reason,
    }
}

/// Write `tensors` to `path` atomically (a temporary file renamed over it), so a run killed mid-write
/// leaves the previous file whole.
pub fn save(tensors: &Named, path: &Path) -> Result<(), LearnError> {
    let tmp = path.with_extension("safetensors.tmp");
    candle_core::safetensors::save(tensors, &tmp).map_err(|e| LearnError::Backend {
        learner: LEARNER,
        reason: format!("writing {}: {e}", tmp.display()),
    })?;
    std::fs::rename(&tmp, path).map_err(|e| LearnError::Backend {
        learner: LEARNER,
        reason: format!("renaming {}: {e}", tmp.display()),
    })
}

/// Read the tensors of `path` onto `device`.
pub fn load(path: &Path, device: &Device) -> Result<Named, LearnError> {
    candle_core::safetensors::load(path, device).map_err(|e| {
        bad_save(format!(
            "reading {}: {e} (a damaged file: start the run again)",
            path.display()
        ))
    })
}

/// The one `u64` a tensor of one `i64` holds (the counters stamped into each file), if it is one.
pub fn stamp(tensors: &Named, name: &str) -> Option<u64> {
    let t = tensors.get(name)?;
    let v = t.flatten_all().ok()?.to_vec1::<i64>().ok()?;
    match v.as_slice() {
        [x] => u64::try_from(*x).ok(),
        _ => None,
    }
}

/// A tensor of one `i64` holding `value` (saturating at `i64::MAX`).
pub fn stamp_tensor(value: u64, device: &Device) -> Result<Tensor, LearnError> {
    Tensor::new(&[i64::try_from(value).unwrap_or(i64::MAX)], device).map_err(be)
}
