//! Alice in a maze: the body, its wheels, its sensors with their noise, and a trace of its path. Both
//! fronts (the wired one behind an MCU, the direct one for learners) drive this.

use super::drive::{BODY_RADIUS_MM, Body, WheelDrive};
use super::geometry::Vec2;
use super::ir::{self, SENSORS, Sensor};
use super::maze::{Maze, Pose};
use crate::rng::Rng;

/// Standard deviation of a sensor reading's noise, volts: phototransistor and amplifier noise plus
/// ambient flicker, a few ADC steps (one 10-bit step is 4.9 mV; one 8-bit step 19.5 mV).
pub const SENSOR_NOISE_V: f64 = 0.02;
/// Points the path trace keeps at most; when full, every other point is dropped and points are taken
/// half as often, so a run of any length keeps its whole path at a coarser grain.
pub const TRAIL_POINTS: usize = 8192;
/// Distance between two trace points at first, mm.
const TRAIL_START_MM: f64 = 2.0;

/// Sub-streams of the seed (see [`Rng::fork`]).
const STREAM_SENSORS: u64 = 1;
const STREAM_WHEELS: u64 = 2;

/// The path a robot took, thinned as it grows (bounded by [`TRAIL_POINTS`]).
#[derive(Debug, Clone)]
pub struct Trail {
    points: Vec<Vec2>,
    spacing_mm: f64,
}

impl Trail {
    fn new(start: Vec2) -> Self {
        Self {
            points: vec![start],
            spacing_mm: TRAIL_START_MM,
        }
    }

    fn record(&mut self, p: Vec2) {
        let far = self
            .points
            .last()
            .is_none_or(|last| p.minus(*last).length() >= self.spacing_mm);
        if !far {
            return;
        }
        if self.points.len() >= TRAIL_POINTS {
            let kept: Vec<Vec2> = self.points.iter().step_by(2).copied().collect();
            self.points = kept;
            self.spacing_mm *= 2.0;
        }
        self.points.push(p);
    }

    /// The points, oldest first.
    pub fn points(&self) -> &[Vec2] {
        &self.points
    }
}

/// Alice in a maze.
#[derive(Debug, Clone)]
pub struct Alice {
    maze: Maze,
    body: Body,
    left: WheelDrive,
    right: WheelDrive,
    sensor_noise: Rng,
    wheel_jitter: Rng,
    trail: Trail,
    /// Seconds driven with both wheels forward.
    forward_s: f64,
    /// Seconds driven with the wheels turning opposite ways (spinning in place).
    spin_s: f64,
    seconds: f64,
}

impl Alice {
    /// Alice at the maze's start, motors off; `seed` drives the sensor noise and the wheel jitter.
    pub fn new(maze: Maze, seed: u64) -> Self {
        let root = Rng::new(seed);
        let start = maze.start;
        Self {
            maze,
            body: Body::new(start),
            left: WheelDrive::Stop,
            right: WheelDrive::Stop,
            sensor_noise: root.fork(STREAM_SENSORS),
            wheel_jitter: root.fork(STREAM_WHEELS),
            trail: Trail::new(start.position),
            forward_s: 0.0,
            spin_s: 0.0,
            seconds: 0.0,
        }
    }

    /// Back to the start pose (the experimenter putting the robot down again); counters and noise
    /// streams go on.
    pub fn put_at_start(&mut self) {
        self.body.pose = self.maze.start;
        self.body.in_contact = false;
        self.trail.record(self.maze.start.position);
    }

    /// The maze.
    pub fn maze(&self) -> &Maze {
        &self.maze
    }

    /// Where the robot is.
    pub fn pose(&self) -> Pose {
        self.body.pose
    }

    /// The body (contacts, distance).
    pub fn body(&self) -> &Body {
        &self.body
    }

    /// The path so far.
    pub fn trail(&self) -> &Trail {
        &self.trail
    }

    /// Set the motors.
    pub fn set_motors(&mut self, left: WheelDrive, right: WheelDrive) {
        self.left = left;
        self.right = right;
    }

    /// The motors now.
    pub fn motors(&self) -> (WheelDrive, WheelDrive) {
        (self.left, self.right)
    }

    /// Let `seconds` pass with the motors as they are.
    pub fn advance(&mut self, seconds: f64) {
        if !seconds.is_finite() || seconds <= 0.0 {
            return;
        }
        self.body.drive(
            &self.maze.walls,
            self.left,
            self.right,
            seconds,
            &mut self.wheel_jitter,
        );
        self.seconds += seconds;
        match (self.left, self.right) {
            (WheelDrive::Forward, WheelDrive::Forward) => self.forward_s += seconds,
            (WheelDrive::Forward, WheelDrive::Backward)
            | (WheelDrive::Backward, WheelDrive::Forward) => {
                self.spin_s += seconds;
            }
            _ => {}
        }
        self.trail.record(self.body.pose.position);
    }

    /// The four sensors' noiseless voltages, in channel order.
    pub fn true_readings(&self) -> [f64; SENSORS] {
        let Pose { position, heading } = self.body.pose;
        Sensor::ALL.map(|s| ir::reading(&self.maze.walls, position, heading, BODY_RADIUS_MM, s))
    }

    /// The four sensors' voltages as the ADC sees them, with noise (clamped to 0..VDD), in channel order.
    pub fn read_sensors(&mut self) -> [f64; SENSORS] {
        let clean = self.true_readings();
        clean.map(|v| (v + SENSOR_NOISE_V * self.sensor_noise.normal()).clamp(0.0, ir::VDD_V))
    }

    /// Named figures: `x_mm`, `y_mm`, `heading_deg`, `distance_mm`, `contacts`, `contact_s`,
    /// `forward_s`, `spin_s`, `seconds`.
    pub fn metrics(&self) -> Vec<(&'static str, f64)> {
        let Pose { position, heading } = self.body.pose;
        vec![
            ("x_mm", position.x),
            ("y_mm", position.y),
            ("heading_deg", heading.to_degrees()),
            ("distance_mm", self.body.distance_mm),
            ("contacts", self.body.contacts as f64),
            ("contact_s", self.body.contact_s),
            ("forward_s", self.forward_s),
            ("spin_s", self.spin_s),
            ("seconds", self.seconds),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::alice::maze::MazeKind;

    fn run(seed: u64) -> (Pose, [f64; SENSORS], u64) {
        let mut a = Alice::new(Maze::new(MazeKind::X), seed);
        let mut last = [0.0; SENSORS];
        for k in 0..100 {
            let (l, r) = if k % 7 == 3 {
                (WheelDrive::Backward, WheelDrive::Forward)
            } else {
                (WheelDrive::Forward, WheelDrive::Forward)
            };
            a.set_motors(l, r);
            a.advance(0.2);
            last = a.read_sensors();
        }
        (a.pose(), last, a.body().contacts)
    }

    #[test]
    fn a_seed_repeats_its_run_and_another_seed_differs() {
        let (p1, r1, c1) = run(5);
        let (p2, r2, c2) = run(5);
        assert_eq!((p1, r1, c1), (p2, r2, c2));
        let (p3, r3, _) = run(6);
        assert!(p3 != p1 && r3 != r1);
    }

    #[test]
    fn the_trail_stays_bounded_and_keeps_the_whole_path() {
        let mut a = Alice::new(Maze::new(MazeKind::X), 1);
        a.set_motors(WheelDrive::Forward, WheelDrive::Backward);
        // Spinning in place moves nothing: one point.
        a.advance(5.0);
        assert_eq!(a.trail().points().len(), 1);
        for k in 0..20_000 {
            let (l, r) = if k % 40 < 30 {
                (WheelDrive::Forward, WheelDrive::Forward)
            } else {
                (WheelDrive::Forward, WheelDrive::Backward)
            };
            a.set_motors(l, r);
            a.advance(0.2);
        }
        let n = a.trail().points().len();
        assert!(n <= TRAIL_POINTS && n > TRAIL_POINTS / 4, "{n} points");
        assert_eq!(a.trail().points()[0], a.maze().start.position);
    }
}
