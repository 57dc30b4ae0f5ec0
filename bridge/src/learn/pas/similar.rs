//! Generalisation by averaging: the estimated value of an untried (state, action) is the mean value of
//! the same action over the tried states most similar to it, similarity being the number of most recent
//! elements two keys share (see [`super::sequence`]).
//!
//! For each similarity level `n` from the full key length minus one down to the configured minimum
//! (the paper: "all the states with the last six elements the same"), the index keeps, per prefix of
//! `n` elements and per action, the sum and count of the tried values. A lookup walks the levels from
//! the most similar down and answers with the first that has data, so an estimate costs one map lookup
//! per level and an update one per level, however many states there are.

use super::sequence::prefix;
use std::collections::HashMap;

/// Sum (in fixed point, see [`FIXED_ONE`]) and count of tried values for one prefix, per action.
type Sums = Vec<(i128, u32)>;

/// Sums are kept in fixed point with this many units per 1.0: integer sums do not depend on the order
/// of the updates, so an index rebuilt from a saved table equals the one that was learned, and a
/// reloaded learner estimates (and so continues) exactly as the original; 2^-32 is far below any value
/// difference that matters.
pub const FIXED_ONE: f64 = 4_294_967_296.0;

fn fixed(v: f64) -> i128 {
    // Values are finite (the learner checks rewards and parameters); `as` saturates in any case.
    (v * FIXED_ONE).round() as i128
}

/// The averaging index.
#[derive(Debug, Clone, Default)]
pub struct Similar {
    /// `levels[i]` holds prefixes of `min + i` elements.
    levels: Vec<HashMap<u64, Sums>>,
    min: usize,
    actions: usize,
}

impl Similar {
    /// An index for keys of `elements` elements, averaging over states sharing at least `min` of them
    /// (`min` >= 1; `min` >= `elements` leaves it empty, so nothing is ever estimated).
    pub fn new(elements: usize, min: usize, actions: usize) -> Self {
        let min = min.max(1);
        let count = elements.saturating_sub(min);
        Self {
            levels: vec![HashMap::new(); count],
            min,
            actions,
        }
    }

    /// A tried value changed from `old` (None: it was untried) to `new`.
    pub fn update(&mut self, key: u64, action: usize, old: Option<f64>, new: f64) {
        for (i, level) in self.levels.iter_mut().enumerate() {
            let sums = level
                .entry(prefix(key, self.min + i))
                .or_insert_with(|| vec![(0, 0); self.actions]);
            let Some(cell) = sums.get_mut(action) else {
                return;
            };
            match old {
                Some(v) => cell.0 += fixed(new) - fixed(v),
                None => {
                    cell.0 += fixed(new);
                    cell.1 += 1;
                }
            }
        }
    }

    /// The estimate for `action` in the state `key` and the similarity it came from, if any tried state
    /// shares at least the minimum number of elements.
    pub fn estimate(&self, key: u64, action: usize) -> Option<(f64, usize)> {
        for (i, level) in self.levels.iter().enumerate().rev() {
            if let Some(&(sum, count)) = level
                .get(&prefix(key, self.min + i))
                .and_then(|s| s.get(action))
                && count > 0
            {
                return Some((sum as f64 / FIXED_ONE / f64::from(count), self.min + i));
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_most_similar_level_with_data_answers() {
        // Keys of 5 elements, averaging from 2 shared elements up to 4.
        let mut idx = Similar::new(5, 2, 4);
        idx.update(0x54321, 1, None, 1.0);
        idx.update(0x94321, 1, None, 3.0);
        idx.update(0x99921, 1, None, -8.0);
        // Shares 4 elements with the first two: their mean, at level 4.
        assert_eq!(idx.estimate(0x74321, 1), Some((2.0, 4)));
        // Shares only 2 with any: all three.
        assert_eq!(idx.estimate(0x77721, 1), Some(((1.0 + 3.0 - 8.0) / 3.0, 2)));
        // Nothing shares 2 elements, or the action was never tried.
        assert_eq!(idx.estimate(0x77711, 1), None);
        assert_eq!(idx.estimate(0x74321, 2), None);
        // A changed value moves the sums, not the counts.
        idx.update(0x54321, 1, Some(1.0), 5.0);
        assert_eq!(idx.estimate(0x74321, 1), Some((4.0, 4)));
        assert_eq!(Similar::new(5, 5, 4).estimate(0x54321, 1), None);
    }
}
