//! Gymnasium's Taxi-v3 (Dietterich's taxi domain as Gymnasium builds it, `is_rainy` and
//! `fickle_passenger` off, their defaults), with the same transition table (checked against gymnasium
//! from PyPI by an oracle test), the same initial-state distribution and the same 200-step limit.
//!
//! ```text
//! +---------+   R(0,0) G(0,4) Y(4,0) B(4,3) are the four landmarks (passenger locations and
//! |R: | : :G|   destinations). A `|` is a wall: East and West cannot cross it; `:` is open.
//! | : | : : |   North and South are only stopped by the grid's edge.
//! | : : : : |
//! | | : | : |   state = ((row * 5 + col) * 5 + passenger) * 4 + destination
//! |Y| : |B: |   passenger 0..=3 waits at that landmark, 4 is in the taxi
//! +---------+   actions 0 South, 1 North, 2 East, 3 West, 4 Pickup, 5 Dropoff
//! ```
//!
//! Rewards: -1 a step; +20 for dropping the passenger at the destination (the episode ends);
//! -10 for a pickup where the passenger is not (or when already aboard) and for a dropoff with no
//! passenger aboard or off the landmarks. A dropoff at a landmark that is not the destination leaves
//! the passenger there for -1, as Gymnasium does. An episode starts with the taxi anywhere, the
//! passenger at a landmark and the destination at another one, all 300 such states equally likely.

use super::env::{Env, EnvError, Observation, Outcome, Step};
use crate::rng::Rng;

/// Gymnasium's map: row `r` of the grid is text row `r + 1`, cell `c` is at text column `2c + 1`, and the
/// wall (or opening) East of it at `2c + 2`.
pub const MAP: [&str; 7] = [
    "+---------+",
    "|R: | : :G|",
    "| : | : : |",
    "| : : : : |",
    "| | : | : |",
    "|Y| : |B: |",
    "+---------+",
];
/// The landmarks R, G, Y, B as (row, col), in Gymnasium's order (the passenger and destination index).
pub const LANDMARKS: [(usize, usize); 4] = [(0, 0), (0, 4), (4, 0), (4, 3)];
/// Gymnasium's `max_episode_steps` for Taxi-v3.
pub const TIME_LIMIT: u32 = 200;
/// Number of states: 25 taxi positions x 5 passenger locations x 4 destinations.
pub const STATES: usize = SIDE * SIDE * PASSENGER_PLACES * LANDMARKS.len();
/// Number of actions.
pub const ACTIONS: usize = 6;
/// The passenger index meaning "in the taxi".
pub const IN_TAXI: usize = LANDMARKS.len();

const SIDE: usize = 5;
const PASSENGER_PLACES: usize = LANDMARKS.len() + 1;
const SOUTH: usize = 0;
const NORTH: usize = 1;
const EAST: usize = 2;
const WEST: usize = 3;
const PICKUP: usize = 4;
const DROPOFF: usize = 5;
const STEP_REWARD: f64 = -1.0;
const DELIVERY_REWARD: f64 = 20.0;
const ILLEGAL_REWARD: f64 = -10.0;

/// A Taxi-v3 state, decoded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TaxiState {
    /// Taxi row, 0 (top) ..= 4.
    pub row: usize,
    /// Taxi column, 0 (left) ..= 4.
    pub col: usize,
    /// Where the passenger is: a landmark index 0..=3, or [`IN_TAXI`].
    pub passenger: usize,
    /// The destination landmark index 0..=3.
    pub destination: usize,
}

impl TaxiState {
    /// Gymnasium's `encode`.
    pub fn encode(self) -> usize {
        ((self.row * SIDE + self.col) * PASSENGER_PLACES + self.passenger) * LANDMARKS.len()
            + self.destination
    }

    /// Gymnasium's `decode` (None for an index outside `0..STATES`).
    pub fn decode(state: usize) -> Option<Self> {
        if state >= STATES {
            return None;
        }
        let destination = state % LANDMARKS.len();
        let rest = state / LANDMARKS.len();
        let passenger = rest % PASSENGER_PLACES;
        let cell = rest / PASSENGER_PLACES;
        Some(Self {
            row: cell / SIDE,
            col: cell % SIDE,
            passenger,
            destination,
        })
    }

    /// A state an episode can start in: the passenger waits at a landmark that is not the destination.
    pub fn is_initial(self) -> bool {
        self.passenger < LANDMARKS.len() && self.passenger != self.destination
    }
}

/// Taxi-v3.
#[derive(Debug, Clone)]
pub struct Taxi {
    rng: Rng,
    /// The states an episode can start in, in index order (Gymnasium's support of
    /// `initial_state_distrib`).
    initial: Vec<usize>,
    state: usize,
    steps: u32,
    over: bool,
}

impl Taxi {
    /// The taxi world; `seed` drives the initial states.
    pub fn new(seed: u64) -> Self {
        let initial = (0..STATES).filter(|&s| Self::initial(s)).collect();
        Self {
            rng: Rng::new(seed),
            initial,
            state: 0,
            steps: 0,
            over: true,
        }
    }

    /// True when the map has an opening (`:`) East of cell (row, col), so the taxi may drive East
    /// from it (and West from the cell beyond). The outer wall counts as a wall.
    fn open_east(row: usize, col: usize) -> bool {
        MAP[row + 1].as_bytes()[2 * col + 2] == b':'
    }

    /// The one outcome of `action` in `state` (Taxi-v3 without rain is deterministic); None for an
    /// index out of range.
    pub fn outcome(state: usize, action: usize) -> Option<Outcome> {
        let s = TaxiState::decode(state)?;
        if action >= ACTIONS {
            return None;
        }
        let mut next = s;
        let mut reward = STEP_REWARD;
        let mut terminated = false;
        let here = (s.row, s.col);
        match action {
            SOUTH => next.row = (s.row + 1).min(SIDE - 1),
            NORTH => next.row = s.row.saturating_sub(1),
            EAST if Self::open_east(s.row, s.col) => next.col = s.col + 1,
            WEST if s.col > 0 && Self::open_east(s.row, s.col - 1) => next.col = s.col - 1,
            PICKUP => {
                if s.passenger < LANDMARKS.len() && LANDMARKS[s.passenger] == here {
                    next.passenger = IN_TAXI;
                } else {
                    reward = ILLEGAL_REWARD;
                }
            }
            DROPOFF => {
                let at = LANDMARKS.iter().position(|&l| l == here);
                match at {
                    Some(i) if s.passenger == IN_TAXI && i == s.destination => {
                        next.passenger = i;
                        reward = DELIVERY_REWARD;
                        terminated = true;
                    }
                    Some(i) if s.passenger == IN_TAXI => next.passenger = i,
                    _ => reward = ILLEGAL_REWARD,
                }
            }
            _ => {} // East or West into a wall: the taxi stays, -1 all the same.
        }
        Some((1.0, next.encode(), reward, terminated))
    }

    /// Gymnasium's `P[state][action]` (one outcome with probability 1); empty for an index out of range.
    pub fn transitions(&self, state: usize, action: usize) -> Vec<Outcome> {
        Self::outcome(state, action).into_iter().collect()
    }

    /// Gymnasium's `initial_state_distrib`: 1/300 on each state with the passenger at a landmark other
    /// than the destination, 0 elsewhere.
    pub fn initial_distribution() -> Vec<f64> {
        let initial = (0..STATES).filter(|&s| Self::initial(s)).count();
        (0..STATES)
            .map(|s| {
                if Self::initial(s) {
                    1.0 / initial as f64
                } else {
                    0.0
                }
            })
            .collect()
    }

    fn initial(state: usize) -> bool {
        TaxiState::decode(state).is_some_and(TaxiState::is_initial)
    }

    /// The current state, decoded.
    pub fn current(&self) -> TaxiState {
        // `state` is always one this world produced, so it decodes; the fallback is never taken.
        TaxiState::decode(self.state).unwrap_or(TaxiState {
            row: 0,
            col: 0,
            passenger: 0,
            destination: 0,
        })
    }
}

impl Env for Taxi {
    fn name(&self) -> &'static str {
        "taxi-v3"
    }
    fn action_count(&self) -> usize {
        ACTIONS
    }
    fn state_count(&self) -> Option<usize> {
        Some(STATES)
    }
    fn save(&self) -> Option<serde_json::Value> {
        // Between episodes only the generator of the initial states carries over.
        Some(super::env::rng_checkpoint(self.name(), &self.rng))
    }
    fn load(&mut self, saved: &serde_json::Value) -> Result<(), EnvError> {
        self.rng = super::env::rng_from_checkpoint(self.name(), saved)?;
        self.over = true;
        Ok(())
    }
    fn reset(&mut self) -> Observation {
        // Uniform over the initial states, in index order, as a categorical sample over
        // `initial_state_distrib` is.
        self.state = self.initial[self.rng.below(self.initial.len() as u64) as usize];
        self.steps = 0;
        self.over = false;
        Observation::Discrete(self.state)
    }
    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        if action >= ACTIONS {
            return Err(EnvError::BadAction {
                env: self.name(),
                action,
                count: ACTIONS,
            });
        }
        if self.over {
            return Err(EnvError::EpisodeOver { env: self.name() });
        }
        let Some((_, next, reward, terminated)) = Self::outcome(self.state, action) else {
            return Err(EnvError::BadAction {
                env: self.name(),
                action,
                count: ACTIONS,
            });
        };
        self.state = next;
        self.steps += 1;
        let truncated = !terminated && self.steps >= TIME_LIMIT;
        self.over = terminated || truncated;
        Ok(Step {
            observation: Observation::Discrete(next),
            reward,
            terminated,
            truncated,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(row: usize, col: usize, passenger: usize, destination: usize) -> usize {
        TaxiState {
            row,
            col,
            passenger,
            destination,
        }
        .encode()
    }

    #[test]
    fn encode_and_decode_are_inverse_over_all_500_states() {
        for s in 0..STATES {
            assert_eq!(TaxiState::decode(s).unwrap().encode(), s);
        }
        assert_eq!(TaxiState::decode(STATES), None);
        // Gymnasium's docs: taxi at (3, 1), passenger at Y (2), destination R (0) encodes to 328.
        assert_eq!(at(3, 1, 2, 0), 328);
    }

    #[test]
    fn walls_stop_east_and_west_but_not_north_and_south() {
        // (0,1) has a wall East of it: East stays, -1.
        assert_eq!(
            Taxi::outcome(at(0, 1, 0, 1), EAST),
            Some((1.0, at(0, 1, 0, 1), -1.0, false))
        );
        // (0,2) has the same wall West of it.
        assert_eq!(
            Taxi::outcome(at(0, 2, 0, 1), WEST).unwrap().1,
            at(0, 2, 0, 1)
        );
        assert_eq!(
            Taxi::outcome(at(0, 2, 0, 1), EAST).unwrap().1,
            at(0, 3, 0, 1)
        );
        // Row 4: walls East of col 0 and East of col 2.
        assert_eq!(
            Taxi::outcome(at(4, 0, 0, 1), EAST).unwrap().1,
            at(4, 0, 0, 1)
        );
        assert_eq!(
            Taxi::outcome(at(4, 3, 0, 1), WEST).unwrap().1,
            at(4, 3, 0, 1)
        );
        assert_eq!(
            Taxi::outcome(at(4, 3, 0, 1), EAST).unwrap().1,
            at(4, 4, 0, 1)
        );
        // Row 2 is open all the way; the outer walls stop the taxi.
        assert_eq!(
            Taxi::outcome(at(2, 1, 0, 1), WEST).unwrap().1,
            at(2, 0, 0, 1)
        );
        assert_eq!(
            Taxi::outcome(at(2, 0, 0, 1), WEST).unwrap().1,
            at(2, 0, 0, 1)
        );
        assert_eq!(
            Taxi::outcome(at(2, 4, 0, 1), EAST).unwrap().1,
            at(2, 4, 0, 1)
        );
        // North and South ignore the walls, stop at the edges.
        assert_eq!(
            Taxi::outcome(at(3, 1, 0, 1), SOUTH).unwrap().1,
            at(4, 1, 0, 1)
        );
        assert_eq!(
            Taxi::outcome(at(4, 1, 0, 1), SOUTH).unwrap().1,
            at(4, 1, 0, 1)
        );
        assert_eq!(
            Taxi::outcome(at(0, 1, 0, 1), NORTH).unwrap().1,
            at(0, 1, 0, 1)
        );
    }

    #[test]
    fn pickups_and_dropoffs_pay_as_gymnasium_does() {
        // Pickup at the passenger's landmark.
        assert_eq!(
            Taxi::outcome(at(4, 0, 2, 1), PICKUP),
            Some((1.0, at(4, 0, IN_TAXI, 1), -1.0, false))
        );
        // Pickup elsewhere, or with the passenger aboard: -10, nothing changes.
        assert_eq!(
            Taxi::outcome(at(4, 1, 2, 1), PICKUP),
            Some((1.0, at(4, 1, 2, 1), -10.0, false))
        );
        assert_eq!(
            Taxi::outcome(at(4, 0, IN_TAXI, 1), PICKUP).unwrap().2,
            -10.0
        );
        // Dropoff at the destination: +20, ends, the passenger is at the destination.
        assert_eq!(
            Taxi::outcome(at(0, 4, IN_TAXI, 1), DROPOFF),
            Some((1.0, at(0, 4, 1, 1), 20.0, true))
        );
        // Dropoff at another landmark: the passenger gets out there, -1.
        assert_eq!(
            Taxi::outcome(at(4, 3, IN_TAXI, 1), DROPOFF),
            Some((1.0, at(4, 3, 3, 1), -1.0, false))
        );
        // Dropoff off the landmarks, or with nobody aboard: -10.
        assert_eq!(
            Taxi::outcome(at(2, 2, IN_TAXI, 1), DROPOFF),
            Some((1.0, at(2, 2, IN_TAXI, 1), -10.0, false))
        );
        assert_eq!(Taxi::outcome(at(0, 4, 0, 1), DROPOFF).unwrap().2, -10.0);
        assert_eq!(Taxi::outcome(STATES, 0), None);
        assert_eq!(Taxi::outcome(0, ACTIONS), None);
    }

    #[test]
    fn the_initial_distribution_is_uniform_over_300_states_and_reset_samples_it() {
        let d = Taxi::initial_distribution();
        assert_eq!(d.iter().filter(|&&p| p > 0.0).count(), 300);
        assert!((d.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        let mut taxi = Taxi::new(11);
        let mut seen = vec![0u32; STATES];
        for _ in 0..30_000 {
            let s = taxi.reset().discrete().unwrap();
            assert!(d[s] > 0.0);
            seen[s] += 1;
        }
        // 100 expected per state; every one shows up, none wildly over.
        assert!(
            seen.iter()
                .zip(&d)
                .all(|(&n, &p)| (p == 0.0) == (n == 0) && n < 200)
        );
    }

    #[test]
    fn a_delivery_ends_the_episode_and_the_limit_truncates() {
        let mut taxi = Taxi::new(0);
        taxi.reset();
        assert!(matches!(
            taxi.step(ACTIONS),
            Err(EnvError::BadAction { action: 6, .. })
        ));
        let mut last = None;
        for _ in 0..TIME_LIMIT {
            // North never ends an episode by itself.
            last = Some(taxi.step(NORTH).unwrap());
        }
        let last = last.unwrap();
        assert!(last.truncated && !last.terminated);
        assert!(matches!(taxi.step(0), Err(EnvError::EpisodeOver { .. })));

        // Drive a known start to delivery: taxi (0,0), passenger at R, destination G.
        let mut taxi = Taxi::new(0);
        taxi.reset();
        taxi.state = at(0, 0, 0, 1);
        let plan = [
            PICKUP, SOUTH, SOUTH, EAST, EAST, EAST, EAST, NORTH, NORTH, DROPOFF,
        ];
        let rewards: Vec<f64> = plan.iter().map(|&a| taxi.step(a).unwrap().reward).collect();
        assert_eq!(rewards.iter().sum::<f64>(), 20.0 - 9.0);
        assert!(taxi.over);
    }
}
