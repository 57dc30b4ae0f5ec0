//! Perception-action-sequence (PAS) encodings: the current percept with the last few (percept, action)
//! pairs before it, packed into one `u64` key.
//!
//! Elements are counted from the most recent: element 0 is the current percept `p(t)`, then the action
//! `a(t-1)` taken before it, the percept `p(t-1)` it was taken in, `a(t-2)`, and so on; a key of depth
//! `h` pairs has `2h + 1` elements. Each element takes [`ELEMENT_BITS`] bits holding its value plus one,
//! so zero marks "before the episode began" and a sequence shorter than `h` pairs (the first steps of a
//! trial) is a key of its own. The paper's similarity of two states, "the number of consecutive elements
//! they have in common including the current perception", is then the number of low element fields two
//! keys share, and the states sharing the last `n` elements are those with the same [`prefix`] of `n`.

use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Bits per element.
pub const ELEMENT_BITS: u32 = 4;
/// The largest percept or action index an element can hold (15 values plus "empty").
pub const MAX_SYMBOL: usize = (1 << ELEMENT_BITS) - 2;
/// The deepest history a `u64` key holds: `2h + 1` elements of 4 bits in 64 bits.
pub const MAX_DEPTH: usize = 7;

/// The last `depth` (percept, action) pairs, oldest first.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Sequence {
    depth: usize,
    pairs: VecDeque<(u8, u8)>,
}

impl Sequence {
    /// An empty history of `depth` pairs (callers check `depth <= MAX_DEPTH`).
    pub fn new(depth: usize) -> Self {
        Self {
            depth: depth.min(MAX_DEPTH),
            pairs: VecDeque::with_capacity(depth.min(MAX_DEPTH)),
        }
    }

    /// Pairs kept.
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// Elements of a full key (`2 depth + 1`).
    pub fn elements(&self) -> usize {
        2 * self.depth + 1
    }

    /// Forget everything (a new trial).
    pub fn clear(&mut self) {
        self.pairs.clear();
    }

    /// The pairs, oldest first (for saving).
    pub fn pairs(&self) -> impl Iterator<Item = (u8, u8)> + '_ {
        self.pairs.iter().copied()
    }

    /// Append the pair just completed: `action` was taken in `percept` (callers check both are at most
    /// [`MAX_SYMBOL`]); the oldest pair drops out once `depth` are held.
    pub fn push(&mut self, percept: usize, action: usize) {
        if self.depth == 0 {
            return;
        }
        if self.pairs.len() == self.depth {
            self.pairs.pop_front();
        }
        self.pairs
            .push_back((percept.min(MAX_SYMBOL) as u8, action.min(MAX_SYMBOL) as u8));
    }

    /// The key of the state with `percept` now after this history.
    pub fn key(&self, percept: usize) -> u64 {
        let mut key = field(percept);
        let mut shift = ELEMENT_BITS;
        for &(p, a) in self.pairs.iter().rev() {
            key |= field(a as usize) << shift;
            key |= field(p as usize) << (shift + ELEMENT_BITS);
            shift += 2 * ELEMENT_BITS;
        }
        key
    }

    /// The key reached when `action`, taken in `percept`, leads to `next`.
    pub fn next_key(&self, percept: usize, action: usize, next: usize) -> u64 {
        let mut after = self.clone();
        after.push(percept, action);
        after.key(next)
    }
}

fn field(symbol: usize) -> u64 {
    (symbol.min(MAX_SYMBOL) as u64) + 1
}

/// The first `elements` elements of a key (all states sharing them have the same prefix).
pub fn prefix(key: u64, elements: usize) -> u64 {
    let bits = elements as u32 * ELEMENT_BITS;
    if bits >= u64::BITS {
        key
    } else {
        key & ((1u64 << bits) - 1)
    }
}

/// Element 0 of a key: the current percept.
pub fn current(key: u64) -> usize {
    ((key & ((1 << ELEMENT_BITS) - 1)) as usize).saturating_sub(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_hold_the_last_pairs_and_shorter_histories_differ() {
        let mut s = Sequence::new(2);
        assert_eq!(s.key(3), 4);
        s.push(3, 1);
        // p(t) = 5, a(t-1) = 1, p(t-1) = 3: fields 6, 2, 4.
        assert_eq!(s.key(5), 0x426);
        assert_eq!(s.next_key(5, 0, 6), {
            let mut t = s.clone();
            t.push(5, 0);
            t.key(6)
        });
        s.push(5, 0);
        s.push(6, 2);
        // Depth 2: the (3, 1) pair has dropped out.
        assert_eq!(s.pairs().collect::<Vec<_>>(), vec![(5, 0), (6, 2)]);
        assert_eq!(s.key(7), 0x61738);
        assert_eq!(current(s.key(7)), 7);
        assert_eq!(prefix(s.key(7), 3), 0x738);
        assert_eq!(prefix(u64::MAX, 16), u64::MAX);
        let mut short = Sequence::new(2);
        short.push(6, 2);
        assert_ne!(short.key(7), s.key(7));
        assert_eq!(prefix(short.key(7), 3), prefix(s.key(7), 3));
        s.clear();
        assert_eq!(s.key(7), 8);
        let mut none = Sequence::new(0);
        none.push(1, 1);
        assert_eq!(none.key(2), 3);
    }

    #[test]
    fn the_deepest_key_fits_in_64_bits() {
        let mut s = Sequence::new(MAX_DEPTH);
        for _ in 0..MAX_DEPTH {
            s.push(MAX_SYMBOL, MAX_SYMBOL);
        }
        assert_eq!(s.elements() as u32 * ELEMENT_BITS, 60);
        assert_eq!(s.key(MAX_SYMBOL), 0x0FFF_FFFF_FFFF_FFFF);
    }
}
