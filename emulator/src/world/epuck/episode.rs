//! One episode's bookkeeping, the same for the e-puck driven directly ([`EPuckEnv`](super::EPuckEnv))
//! and the one behind its firmware (tether-bridge's `epuck-wired`): the end of a step (a crash, or the
//! cap), equation 9's reward with the zone's term, and the gains summed for equations 7-8.

use super::body::SENSORS;
use super::direct::{EPISODE_STEPS, Fitness, Speed, Zone, gain};
use super::perception::{Level, groups, state_of};
use crate::world::alice::geometry::Vec2;
use crate::world::{Observation, Step};

/// Steps, crash or cut, zone and fitness of the episode under way.
#[derive(Debug, Clone)]
pub struct Episode {
    /// Steps before an episode is cut.
    pub(super) limit: u64,
    /// How equation 9's `V` counts the wheels.
    pub(super) speed: Speed,
    /// The hidden zone, if the task has one.
    pub(super) zone: Option<Zone>,
    steps: u64,
    over: bool,
    zone_centre: Option<Vec2>,
    zone_passed: bool,
    gain_sum: f64,
}

impl Episode {
    /// Episodes cut after `limit` steps (at least 1), `V` counted as `speed` says, with or without the
    /// zone; over until the first [`Episode::start`].
    pub fn new(limit: u64, speed: Speed, zone: Option<Zone>) -> Self {
        Self {
            limit: limit.max(1),
            speed,
            zone,
            steps: 0,
            over: true,
            zone_centre: None,
            zone_passed: false,
            gain_sum: 0.0,
        }
    }

    /// Start an episode with the zone (if any) at `zone_centre`; `None` keeps where it was.
    pub fn start(&mut self, zone_centre: Option<Vec2>) {
        if zone_centre.is_some() {
            self.zone_centre = zone_centre;
        }
        self.steps = 0;
        self.over = false;
        self.zone_passed = false;
        self.gain_sum = 0.0;
    }

    /// Whether the task has a zone (a reset then draws its place).
    pub fn has_zone(&self) -> bool {
        self.zone.is_some()
    }

    /// Where the zone is this episode (none without a zone, or before the first start).
    pub fn zone_centre(&self) -> Option<Vec2> {
        self.zone_centre
    }

    /// Whether the episode has ended (a crash or the cap), or not begun.
    pub fn is_over(&self) -> bool {
        self.over
    }

    /// End the episode where it is (a loaded checkpoint wants a reset first).
    pub fn end(&mut self) {
        self.over = true;
    }

    /// Equations 7-8 for the episode so far (`S` over the trial's 800 steps, whatever the cap).
    pub fn fitness(&self) -> Fitness {
        Fitness { s: self.gain_sum / EPISODE_STEPS as f64, zone: self.zone_passed }
    }

    /// End one step driven at wheel speeds `left`, `right` (steps/s) that left the robot at `position`,
    /// reading `readings`, its body touching a wall or not: the step's observation, reward and ending.
    pub fn end_step(
        &mut self,
        (left, right): (f64, f64),
        readings: &[f64; SENSORS],
        contact: bool,
        position: Vec2,
    ) -> Step {
        self.steps += 1;
        let crashed = contact || groups(readings).contains(&Level::Crashed);
        let truncated = !crashed && self.steps >= self.limit;
        self.over = crashed || truncated;
        let t = gain(self.speed, left, right, readings);
        self.gain_sum += t;
        let mut reward = t;
        if let (Some(zone), Some(centre)) = (self.zone, self.zone_centre) {
            if position.minus(centre).length() <= zone.radius_mm && !self.zone_passed {
                self.zone_passed = true;
                reward += zone.reward;
            }
        }
        Step { observation: Observation::Discrete(state_of(readings)), reward, terminated: crashed, truncated }
    }
}
