//! Qbot's learning task as the thesis frames it (its section 3.5): 16 actions, each a 4-bit number
//! whose bit `j` moves motor `j` by `c = 3b - 2` positions (one up for a 1, two down for a 0; a motor
//! never stands still), motor positions on a grid of 5 (later 9) points across each joint's
//! collision-free range, the observation those positions, and the reward the LED's displacement
//! along the rig as the camera sees it.

use super::geometry::{CHANNELS, JOINT_RANGE_DEG, Legs};
use crate::world::env::EnvError;
use serde::{Deserialize, Serialize};

/// Actions: every 4-bit number.
pub const ACTIONS: usize = 1 << CHANNELS;
/// Fewest grid positions a motor may have.
pub const MIN_POSITIONS: usize = 3;
/// Most grid positions a motor may have (the thesis' fifth experiment used 9).
pub const MAX_POSITIONS: usize = 16;
/// The thesis' camera scale: "a score of 400 points corresponds to roughly 1 meter" (its Fig. 4.5).
pub const POINTS_PER_M: f64 = 400.0;
/// Steps of one of the thesis' episodes.
pub const EPISODE_STEPS: u64 = 120;
/// Seconds a step of the first experiments (the thesis waited half a second after each action).
pub const SLOW_STEP_S: f64 = 0.5;
/// Seconds a step of the fifth and sixth experiments.
pub const FAST_STEP_S: f64 = 0.25;

/// How the world shows the motor positions to a learner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ObservationKind {
    /// One index `sum_j p_j * positions^j` in `0..positions^4`, for tabular learners.
    #[default]
    Discrete,
    /// The four positions scaled to `[0, 1]` (the thesis' float observation, for DDQN).
    Sensors,
}

/// Everything that sets up a Qbot world; the `[world]` table of an experiment file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct QbotConfig {
    /// Grid points per motor across its range (5 in the thesis' first experiments, 9 in the fifth).
    pub positions: usize,
    /// Seconds from one action to the next (0.5, or 0.25 in the fifth experiment).
    pub step_s: f64,
    /// `discrete` (state index) or `sensors` (four values in [0, 1]).
    pub observation: ObservationKind,
    /// Steps per episode (120 in the thesis).
    pub episode_steps: u64,
    /// The fifth experiment's continuous run: a new episode leaves the robot where it is instead of
    /// putting it back at the start of the rig (episodes then only cut the record).
    pub continuous: bool,
    /// Points taken off for each motor an action drives against the end of its range (the fifth
    /// experiment's range-limit penalty; 0 for the first experiments, which had none).
    pub limit_penalty: f64,
    /// Reward points per metre the LED moves along the rig (the camera's scale).
    pub reward_per_m: f64,
    /// `symmetric`, or `long-front-left` (the sixth experiment).
    pub legs: Legs,
    /// Relative noise of the footing: each motion's push varies by this standard deviation.
    pub slip_noise: f64,
    /// How late the camera shows the LED, s (0: at once). The thesis' image processing lagged more
    /// than its 0.25 s step, so part of a step's reward was the step before's motion.
    pub camera_lag_s: f64,
}

impl Default for QbotConfig {
    fn default() -> Self {
        Self {
            positions: 5,
            step_s: SLOW_STEP_S,
            observation: ObservationKind::Discrete,
            episode_steps: EPISODE_STEPS,
            continuous: false,
            limit_penalty: 0.0,
            reward_per_m: POINTS_PER_M,
            legs: Legs::Symmetric,
            slip_noise: 0.05,
            camera_lag_s: 0.0,
        }
    }
}

impl QbotConfig {
    /// What is wrong with the configuration, if anything, for an error message.
    pub fn check(&self) -> Result<(), EnvError> {
        let bad = |reason: String| {
            Err(EnvError::BadConfig {
                env: super::NAME,
                reason,
            })
        };
        if !(MIN_POSITIONS..=MAX_POSITIONS).contains(&self.positions) {
            return bad(format!(
                "positions {}: use {MIN_POSITIONS}..={MAX_POSITIONS} (the thesis: 5 or 9)",
                self.positions
            ));
        }
        if !(self.step_s.is_finite() && self.step_s > 0.0 && self.step_s <= 60.0) {
            return bad(format!(
                "step_s {}: use a time in (0, 60] s (the thesis: 0.5 or 0.25)",
                self.step_s
            ));
        }
        if self.episode_steps == 0 {
            return bad("episode_steps must be at least 1".into());
        }
        for (name, v) in [
            ("limit_penalty", self.limit_penalty),
            ("reward_per_m", self.reward_per_m),
        ] {
            if !v.is_finite() {
                return bad(format!("{name} {v} is not a number"));
            }
        }
        if !(self.camera_lag_s.is_finite() && (0.0..=10.0).contains(&self.camera_lag_s)) {
            return bad(format!("camera_lag_s {}: use 0..=10 s", self.camera_lag_s));
        }
        if !(self.slip_noise.is_finite() && (0.0..=0.5).contains(&self.slip_noise)) {
            return bad(format!("slip_noise {}: use 0..=0.5", self.slip_noise));
        }
        Ok(())
    }

    /// Discrete states: `positions^4`.
    pub fn state_count(&self) -> usize {
        self.positions.pow(CHANNELS as u32)
    }
}

/// The motors' grid positions, `0..positions` each.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Positions(pub [usize; CHANNELS]);

impl Positions {
    /// Every motor in the middle of its range (where a reset puts them).
    pub fn middle(positions: usize) -> Self {
        Self([(positions - 1) / 2; CHANNELS])
    }

    /// Apply `action`'s bits (`c = 3b - 2` per motor), clamped to the grid; returns the new positions
    /// and how many motors were driven against an end of their range. `None` for an action outside
    /// `0..16`.
    pub fn apply(self, action: usize, positions: usize) -> Option<(Self, u32)> {
        if action >= ACTIONS {
            return None;
        }
        let mut hits = 0;
        let top = positions as i64 - 1;
        let next = std::array::from_fn(|j| {
            let b = (action >> j & 1) as i64;
            let want = self.0[j] as i64 + 3 * b - 2;
            if !(0..=top).contains(&want) {
                hits += 1;
            }
            want.clamp(0, top) as usize
        });
        Some((Self(next), hits))
    }

    /// The shortest action sequence that takes the motors from here to `goal` (each motor moves
    /// every step, so one that arrives early waits by going up, up, down two): a breadth-first search
    /// over the grid, at most `positions^4` states. Empty when already there.
    pub fn path_to(self, goal: Positions, positions: usize) -> Vec<usize> {
        let n = positions.pow(CHANNELS as u32);
        let index = |p: &Positions| p.index(positions);
        let mut came: Vec<Option<(usize, usize)>> = vec![None; n];
        let mut queue = std::collections::VecDeque::from([self]);
        let start = index(&self);
        came[start] = Some((start, 0));
        while let Some(p) = queue.pop_front() {
            if p == goal {
                break;
            }
            for a in 0..ACTIONS {
                let Some((q, _)) = p.apply(a, positions) else { continue };
                let i = index(&q);
                if came[i].is_none() {
                    came[i] = Some((index(&p), a));
                    queue.push_back(q);
                }
            }
        }
        let mut path = Vec::new();
        let mut at = index(&goal);
        while at != start {
            let Some((prev, a)) = came[at] else { return Vec::new() };
            path.push(a);
            at = prev;
        }
        path.reverse();
        path
    }

    /// The state index `sum_j p_j * positions^j`.
    pub fn index(&self, positions: usize) -> usize {
        self.0.iter().rev().fold(0, |acc, &p| acc * positions + p)
    }

    /// The positions scaled to `[0, 1]`.
    pub fn unit(&self, positions: usize) -> Vec<f64> {
        self.0
            .iter()
            .map(|&p| p as f64 / (positions - 1) as f64)
            .collect()
    }

    /// The joint angles of these positions, degrees.
    pub fn degrees(&self, positions: usize) -> [f64; CHANNELS] {
        std::array::from_fn(|j| joint_deg(j, self.0[j], positions))
    }
}

/// Joint angle of grid position `p` of `channel`, degrees: evenly across the collision-free range.
pub fn joint_deg(channel: usize, p: usize, positions: usize) -> f64 {
    let (lo, hi) = JOINT_RANGE_DEG[channel];
    lo + (hi - lo) * p as f64 / (positions - 1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bits_move_motors_up_one_or_down_two_and_the_ends_count() {
        let mid = Positions::middle(5);
        assert_eq!(mid, Positions([2; 4]));
        // 0b0101: motors 0 and 2 up one, 1 and 3 down two.
        let (p, hits) = mid.apply(0b0101, 5).unwrap();
        assert_eq!((p, hits), (Positions([3, 0, 3, 0]), 0));
        let (p, hits) = p.apply(0b0101, 5).unwrap();
        assert_eq!(
            (p, hits),
            (Positions([4, 0, 4, 0]), 2),
            "1 and 3 pushed below 0"
        );
        let (p, hits) = p.apply(0b1111, 5).unwrap();
        assert_eq!(
            (p, hits),
            (Positions([4, 1, 4, 1]), 2),
            "0 and 2 pushed above 4"
        );
        assert!(p.apply(16, 5).is_none());
        // Back to the middle from a corner, through the grid's moves.
        let path = Positions([4, 1, 4, 1]).path_to(Positions::middle(5), 5);
        let end = path.iter().fold(Positions([4, 1, 4, 1]), |p, &a| p.apply(a, 5).unwrap().0);
        assert_eq!(end, Positions::middle(5));
        assert!(path.len() <= 4, "{path:?}");
        assert!(mid.path_to(mid, 5).is_empty());
        assert_eq!(
            Positions([1, 2, 3, 4]).index(5),
            1 + 2 * 5 + 3 * 25 + 4 * 125
        );
        assert_eq!(Positions([0, 4, 2, 1]).unit(5), vec![0.0, 1.0, 0.5, 0.25]);
        assert_eq!(joint_deg(0, 0, 9), -24.0);
        assert_eq!(joint_deg(3, 8, 9), -4.0);
        assert_eq!(QbotConfig::default().state_count(), 625);
        assert!(
            QbotConfig {
                positions: 2,
                ..QbotConfig::default()
            }
            .check()
            .is_err()
        );
        assert!(
            QbotConfig {
                step_s: f64::NAN,
                ..QbotConfig::default()
            }
            .check()
            .is_err()
        );
    }
}
