//! Alice driven directly by a learner ([`Env`]), no firmware: the same robot, maze and sensors as the
//! wired front, stepped one 200 ms learning cycle at a time, for fast host-side sweeps.
//!
//! * Actions (the paper's three, as compact-q's `hal_motors` drives them): 0 forward (both wheels
//!   forward), 1 turn left (left wheel back, right forward), 2 turn right (left forward, right back),
//!   held for one cycle of [`CYCLE_S`] = 200 ms.
//! * Observation: the four sensor voltages after the cycle, [`Observation::Sensors`] in channel order
//!   (front, front-left, front-right, rear). [`state_of`](super::ir::state_of) turns them into compact-q's
//!   16 states.
//! * Reward (paper, eq. 11, with compact-q's thresholds): -1 when a front sensor reads "too close"
//!   after the cycle (8-bit ADC >= 154, about 10 mm), else +1 for a forward move, else 0. A maximum of
//!   300 a minute.
//! * The task goes on forever (safe wandering has no goal): steps never terminate or truncate; a
//!   runner decides how many minutes to run. [`Env::reset`] puts the robot back at the maze's start,
//!   as the experimenter does before each phase.

use super::drive::WheelDrive;
use super::ir::{self, SENSORS};
use super::maze::{Maze, MazeKind};
use super::robot::Alice;
use crate::world::{Env, EnvError, Observation, Step};

/// One learning cycle, s (the paper's 5 Hz).
pub const CYCLE_S: f64 = 0.2;
/// Learning cycles in a minute (300: the paper's maximum reward per minute).
pub const CYCLES_PER_MINUTE: u64 = 300;
/// Action: both wheels forward.
pub const FORWARD: usize = 0;
/// Action: spin left in place.
pub const TURN_LEFT: usize = 1;
/// Action: spin right in place.
pub const TURN_RIGHT: usize = 2;
/// Number of actions.
pub const ACTIONS: usize = 3;

/// Alice in a maze as an [`Env`].
#[derive(Debug, Clone)]
pub struct AliceEnv {
    alice: Alice,
    readings: [f64; SENSORS],
    steps: u64,
    hits: u64,
}

impl AliceEnv {
    /// Alice at the start of the maze of `kind`; `seed` drives the sensor noise and wheel jitter.
    pub fn new(kind: MazeKind, seed: u64) -> Self {
        let mut alice = Alice::new(Maze::new(kind), seed);
        let readings = alice.read_sensors();
        Self {
            alice,
            readings,
            steps: 0,
            hits: 0,
        }
    }

    /// The robot (pose, trail, contacts).
    pub fn alice(&self) -> &Alice {
        &self.alice
    }

    /// The last readings, channel order.
    pub fn readings(&self) -> [f64; SENSORS] {
        self.readings
    }

    /// Cycles stepped since construction.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Cycles that ended "too close" (reward -1) since construction.
    pub fn hits(&self) -> u64 {
        self.hits
    }

    /// The wheel directions an action drives (compact-q's `hal_motors`).
    pub fn motors_for(action: usize) -> Option<(WheelDrive, WheelDrive)> {
        match action {
            FORWARD => Some((WheelDrive::Forward, WheelDrive::Forward)),
            TURN_LEFT => Some((WheelDrive::Backward, WheelDrive::Forward)),
            TURN_RIGHT => Some((WheelDrive::Forward, WheelDrive::Backward)),
            _ => None,
        }
    }

    /// The paper's reward for `action` ending with `readings`.
    pub fn reward(action: usize, readings: &[f64; SENSORS]) -> f64 {
        if ir::too_close(readings) {
            -1.0
        } else if action == FORWARD {
            1.0
        } else {
            0.0
        }
    }
}

impl Env for AliceEnv {
    fn name(&self) -> &'static str {
        match self.alice.maze().kind {
            MazeKind::X => "alice-x-maze",
            MazeKind::H => "alice-h-maze",
        }
    }

    fn action_count(&self) -> usize {
        ACTIONS
    }

    fn state_count(&self) -> Option<usize> {
        None
    }

    fn reset(&mut self) -> Observation {
        self.alice.set_motors(WheelDrive::Stop, WheelDrive::Stop);
        self.alice.put_at_start();
        self.readings = self.alice.read_sensors();
        Observation::Sensors(self.readings.to_vec())
    }

    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        let (left, right) = Self::motors_for(action).ok_or(EnvError::BadAction {
            env: self.name(),
            action,
            count: ACTIONS,
        })?;
        self.alice.set_motors(left, right);
        self.alice.advance(CYCLE_S);
        self.readings = self.alice.read_sensors();
        let reward = Self::reward(action, &self.readings);
        self.steps += 1;
        if reward < 0.0 {
            self.hits += 1;
        }
        Ok(Step {
            observation: Observation::Sensors(self.readings.to_vec()),
            reward,
            terminated: false,
            truncated: false,
        })
    }
}
