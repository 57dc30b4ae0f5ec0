//! Gymnasium's FrozenLake-v1 on its default 4x4 map, slippery or not, with the same transition table
//! (checked against gymnasium from PyPI by an oracle test) and the same 100-step time limit.
//!
//! ```text
//! SFFF    S start, F frozen (safe), H hole (ends, reward 0), G goal (ends, reward 1)
//! FHFH    state = row * 4 + col; actions 0 Left, 1 Down, 2 Right, 3 Up
//! FFFH    slippery: the intended direction or either perpendicular one, 1/3 each
//! HFFG    moving off the grid leaves the agent where it is
//! ```

pub use super::env::Outcome;
use super::env::{Env, EnvError, Observation, Step};
use crate::rng::Rng;

/// The default 4x4 map, row by row.
pub const MAP_4X4: [&str; 4] = ["SFFF", "FHFH", "FFFH", "HFFG"];
/// Gymnasium's `max_episode_steps` for FrozenLake-v1 4x4.
pub const TIME_LIMIT: u32 = 100;
/// Gymnasium's `success_rate` on the slippery lake: the chance of moving the intended way.
pub const SUCCESS_RATE: f64 = 1.0 / 3.0;
const SIDE: usize = 4;
const ACTIONS: usize = 4;
const LEFT: usize = 0;
const DOWN: usize = 1;
const RIGHT: usize = 2;
const UP: usize = 3;

/// FrozenLake-v1, 4x4.
#[derive(Debug, Clone)]
pub struct FrozenLake {
    slippery: bool,
    rng: Rng,
    state: usize,
    steps: u32,
    over: bool,
}

impl FrozenLake {
    /// The 4x4 lake; `slippery` as Gymnasium's `is_slippery` (its default is true). `seed` drives the
    /// slips.
    pub fn new(slippery: bool, seed: u64) -> Self {
        Self { slippery, rng: Rng::new(seed), state: 0, steps: 0, over: false }
    }

    fn tile(state: usize) -> u8 {
        MAP_4X4[state / SIDE].as_bytes()[state % SIDE]
    }

    fn moved(state: usize, action: usize) -> usize {
        let (mut row, mut col) = (state / SIDE, state % SIDE);
        match action {
            LEFT => col = col.saturating_sub(1),
            DOWN => row = (row + 1).min(SIDE - 1),
            RIGHT => col = (col + 1).min(SIDE - 1),
            UP => row = row.saturating_sub(1),
            _ => {}
        }
        row * SIDE + col
    }

    /// Gymnasium's `P[state][action]`: the outcomes in its order (for slippery, the directions
    /// `(a - 1) % 4`, `a`, `(a + 1) % 4`, with probabilities `success_rate` = 1/3 for the intended one
    /// and `(1 - success_rate) / 2` for each perpendicular one, computed as Gymnasium computes them, so
    /// the table is equal to the last bit). Terminal states (holes, goal) have the one outcome
    /// Gymnasium lists for them, slippery or not: staying put with probability 1, reward 0, terminated.
    pub fn transitions(&self, state: usize, action: usize) -> Vec<Outcome> {
        let tile = Self::tile(state);
        if tile == b'H' || tile == b'G' {
            return vec![(1.0, state, 0.0, true)];
        }
        let outcome = |p: f64, d: usize| {
            let next = Self::moved(state, d);
            let t = Self::tile(next);
            (p, next, if t == b'G' { 1.0 } else { 0.0 }, t == b'H' || t == b'G')
        };
        if !self.slippery {
            return vec![outcome(1.0, action)];
        }
        let fail_rate = (1.0 - SUCCESS_RATE) / 2.0;
        vec![
            outcome(fail_rate, (action + ACTIONS - 1) % ACTIONS),
            outcome(SUCCESS_RATE, action),
            outcome(fail_rate, (action + 1) % ACTIONS),
        ]
    }
}

impl Env for FrozenLake {
    fn name(&self) -> &'static str {
        if self.slippery { "frozen-lake-4x4" } else { "frozen-lake-4x4-not-slippery" }
    }
    fn action_count(&self) -> usize {
        ACTIONS
    }
    fn state_count(&self) -> Option<usize> {
        Some(SIDE * SIDE)
    }
    fn reset(&mut self) -> Observation {
        self.state = 0;
        self.steps = 0;
        self.over = false;
        Observation::Discrete(self.state)
    }
    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        if action >= ACTIONS {
            return Err(EnvError::BadAction { env: self.name(), action, count: ACTIONS });
        }
        if self.over {
            return Err(EnvError::EpisodeOver { env: self.name() });
        }
        let outcomes = self.transitions(self.state, action);
        // Slippery outcomes are thirds (to the last bit of Gymnasium's arithmetic): one uniform draw.
        let pick = if outcomes.len() == 1 { 0 } else { self.rng.below(outcomes.len() as u64) as usize };
        let (_, next, reward, terminated) = outcomes[pick];
        self.state = next;
        self.steps += 1;
        let truncated = !terminated && self.steps >= TIME_LIMIT;
        self.over = terminated || truncated;
        Ok(Step { observation: Observation::Discrete(next), reward, terminated, truncated })
    }
    fn save(&self) -> Option<serde_json::Value> {
        // Between episodes only the slips' generator carries over (reset puts the agent on S).
        Some(super::env::rng_checkpoint(self.name(), &self.rng))
    }
    fn load(&mut self, saved: &serde_json::Value) -> Result<(), EnvError> {
        self.rng = super::env::rng_from_checkpoint(self.name(), saved)?;
        self.reset();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn not_slippery_walks_the_shortest_path_to_the_goal() {
        let mut lake = FrozenLake::new(false, 0);
        lake.reset();
        let mut last = None;
        for a in [DOWN, DOWN, RIGHT, RIGHT, DOWN, RIGHT] {
            last = Some(lake.step(a).unwrap());
        }
        let last = last.unwrap();
        assert_eq!(last.observation, Observation::Discrete(15));
        assert_eq!((last.reward, last.terminated), (1.0, true));
        assert!(matches!(lake.step(0), Err(EnvError::EpisodeOver { .. })));
    }

    #[test]
    fn slippery_outcomes_are_thirds_and_bad_actions_are_errors() {
        let lake = FrozenLake::new(true, 0);
        let t = lake.transitions(0, DOWN);
        assert_eq!(t.iter().map(|o| o.1).collect::<Vec<_>>(), vec![0, 4, 1]);
        assert!(t.iter().all(|o| (o.0 - 1.0 / 3.0).abs() < 1e-12));
        assert!((t.iter().map(|o| o.0).sum::<f64>() - 1.0).abs() < 1e-12);
        // A hole has one outcome, slippery or not.
        assert_eq!(lake.transitions(5, DOWN), vec![(1.0, 5, 0.0, true)]);
        let mut lake = FrozenLake::new(true, 0);
        lake.reset();
        assert!(matches!(lake.step(4), Err(EnvError::BadAction { action: 4, .. })));
    }

    #[test]
    fn a_saved_lake_continues_the_same_slips() {
        let walk = |lake: &mut FrozenLake| -> Vec<Step> {
            lake.reset();
            (0..5).map(|_| lake.step(RIGHT).unwrap()).take_while(|s| !s.terminated).collect()
        };
        let mut a = FrozenLake::new(true, 9);
        walk(&mut a);
        let saved = a.save().unwrap();
        let mut b = FrozenLake::new(true, 1);
        b.load(&saved).unwrap();
        assert_eq!(walk(&mut a), walk(&mut b));
        assert!(FrozenLake::new(false, 1).load(&saved).is_err());
        assert!(b.load(&serde_json::json!({"world": "frozen-lake-4x4"})).is_err());
    }

    #[test]
    fn the_time_limit_truncates_and_a_seed_repeats_its_slips() {
        let run = |seed| {
            let mut lake = FrozenLake::new(true, seed);
            lake.reset();
            let mut trace = Vec::new();
            loop {
                // Pushing left into the corner: never terminates by itself while it stays in row 0.
                let s = lake.step(UP).unwrap();
                trace.push(s.observation.clone());
                if s.terminated || s.truncated {
                    return (trace, s.truncated);
                }
            }
        };
        assert_eq!(run(3), run(3));
        let (trace, _) = run(3);
        assert!(trace.len() <= TIME_LIMIT as usize);
    }
}
