//! The result-indexed world model: "what-is-caused-by-what". Each experience (state, action) keeps the
//! reward and the state it led to, and the experiences are indexed by that result, so when a state's
//! value changes the model names every experience that could have led to it, for a re-update.
//!
//! Holland & Snaith (1992c) trigger the sweep only when a real experience changes a Q-value
//! significantly, and recurse through the predecessors of each changed experience; "limiting the number
//! of computations per update" keeps a maze with a high branching factor affordable. The recursion is
//! breadth first here (nearest predecessors first), and the learner bounds it.

use std::collections::{BTreeSet, HashMap};

/// What one (state, action) led to last time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// Reward received.
    pub reward: f64,
    /// State reached.
    pub next: u64,
    /// The episode ended there.
    pub terminal: bool,
}

/// The model: outcomes by cause, causes by result.
#[derive(Debug, Clone, Default)]
pub struct WorldModel {
    outcomes: HashMap<(u64, usize), Outcome>,
    /// Causes per result, sorted (so a sweep's order depends only on the model, not on the order it
    /// was learned in: a reloaded model sweeps as the original does).
    causes: HashMap<u64, BTreeSet<(u64, usize)>>,
    /// Every cause in the order first seen (for saving).
    order: Vec<(u64, usize)>,
}

impl WorldModel {
    /// Remember that `action` in `state` gave `outcome` (the latest outcome replaces an older one). A
    /// terminal outcome is no cause of its next state: its value does not depend on what follows.
    pub fn record(&mut self, state: u64, action: usize, outcome: Outcome) {
        match self.outcomes.insert((state, action), outcome) {
            None => self.order.push((state, action)),
            Some(old) => {
                if !old.terminal
                    && let Some(set) = self.causes.get_mut(&old.next)
                {
                    set.remove(&(state, action));
                }
            }
        }
        if !outcome.terminal {
            self.causes
                .entry(outcome.next)
                .or_default()
                .insert((state, action));
        }
    }

    /// The experiences whose result was `state`, in key order.
    pub fn causes(&self, state: u64) -> Vec<(u64, usize)> {
        self.causes
            .get(&state)
            .map(|set| set.iter().copied().collect())
            .unwrap_or_default()
    }

    /// What `action` in `state` led to.
    pub fn outcome(&self, state: u64, action: usize) -> Option<Outcome> {
        self.outcomes.get(&(state, action)).copied()
    }

    /// The `i`-th experience in the order first seen, with its latest outcome (Dyna's sampling).
    pub fn nth(&self, i: usize) -> Option<(u64, usize, Outcome)> {
        let &(s, a) = self.order.get(i)?;
        self.outcomes.get(&(s, a)).map(|o| (s, a, *o))
    }

    /// Experiences remembered.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// No experience yet.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }

    /// Every experience with its outcome, in the order first seen.
    pub fn experiences(&self) -> impl Iterator<Item = (u64, usize, Outcome)> + '_ {
        self.order
            .iter()
            .filter_map(|&(s, a)| self.outcomes.get(&(s, a)).map(|o| (s, a, *o)))
    }

    /// The model as a learner's save keeps it: `(state, action, reward, next, terminal)` in the order
    /// first seen.
    pub fn saved(&self) -> Vec<SavedExperience> {
        self.experiences()
            .map(|(s, a, o)| (s, a, o.reward, o.next, o.terminal))
            .collect()
    }

    /// A model rebuilt from [`Self::saved`]'s entries; an entry with an action outside `0..actions`
    /// or a reward that is not finite is refused, with what was wrong.
    pub fn restore(saved: Vec<SavedExperience>, actions: usize) -> Result<Self, String> {
        let mut model = Self::default();
        for (state, action, reward, next, terminal) in saved {
            if action >= actions || !reward.is_finite() {
                return Err(format!(
                    "a model entry of state {state:#x} has action {action}, reward {reward}"
                ));
            }
            model.record(state, action, Outcome { reward, next, terminal });
        }
        Ok(model)
    }
}

/// One experience as saved: `(state, action, reward, next, terminal)`.
pub type SavedExperience = (u64, usize, f64, u64, bool);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn causes_follow_the_latest_outcome() {
        let mut m = WorldModel::default();
        let to = |next| Outcome {
            reward: 0.0,
            next,
            terminal: false,
        };
        m.record(1, 0, to(5));
        m.record(2, 1, to(5));
        m.record(1, 0, to(5));
        m.record(
            0,
            3,
            Outcome {
                terminal: true,
                ..to(5)
            },
        );
        assert_eq!(
            m.causes(5),
            [(1, 0), (2, 1)],
            "sorted, and no terminal step"
        );
        m.record(1, 0, to(6));
        assert_eq!(m.causes(5), [(2, 1)]);
        assert_eq!(m.causes(6), [(1, 0)]);
        assert_eq!(m.outcome(1, 0), Some(to(6)));
        assert_eq!(m.len(), 3);
        assert_eq!(m.experiences().count(), 3);
        assert!(m.causes(9).is_empty());
    }
}
