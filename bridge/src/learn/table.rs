//! A dense states x actions table of values.

use serde::{Deserialize, Serialize};

/// Values for every (state, action), row-major by state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QTable {
    /// Number of states (rows).
    pub states: usize,
    /// Number of actions (columns).
    pub actions: usize,
    /// `values[state * actions + action]`.
    pub values: Vec<f64>,
}

impl QTable {
    /// A table filled with `init`.
    pub fn new(states: usize, actions: usize, init: f64) -> Self {
        Self { states, actions, values: vec![init; states * actions] }
    }

    /// The value of (state, action); callers check the bounds first.
    pub fn get(&self, state: usize, action: usize) -> f64 {
        self.values[state * self.actions + action]
    }

    /// Set the value of (state, action).
    pub fn set(&mut self, state: usize, action: usize, value: f64) {
        self.values[state * self.actions + action] = value;
    }

    /// One state's row.
    pub fn row(&self, state: usize) -> &[f64] {
        &self.values[state * self.actions..(state + 1) * self.actions]
    }

    /// The largest value in a state's row.
    pub fn max(&self, state: usize) -> f64 {
        self.row(state).iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }

    /// The action with the largest value in a state (the first of equals, so ties are deterministic).
    pub fn argmax(&self, state: usize) -> usize {
        let row = self.row(state);
        let mut best = 0;
        for (a, v) in row.iter().enumerate() {
            if *v > row[best] {
                best = a;
            }
        }
        best
    }
}
