//! Qbot's body: four servos slewing to their targets, the feet they place, and the pose on the floor
//! that the loaded feet push along.

use super::contact::{self, MAX_CONTACTS};
use super::geometry::{self, CHANNELS, CHEST_REACH_M, CHEST_X_M, FEET, HALF_WIDTH_M, Legs, Point};
use crate::rng::Rng;

/// Servo speed, degrees a second: the MG995's 0.16 s per 60 degrees at 6 V.
pub const SERVO_DEG_PER_S: f64 = 375.0;
/// Grip of a rubber foot on the floor (friction coefficient).
pub const FOOT_GRIP: f64 = 0.8;
/// Grip of the PLA chest skid on the floor: it slides far more easily than a foot.
pub const CHEST_GRIP: f64 = 0.25;
/// Physics step while a servo moves, s.
pub const PHYSICS_DT_S: f64 = 2e-3;
/// A tiny resistance of the body to moving at all (air, cables), against the grip of the loaded
/// contacts, so that the motion is defined when nothing grips; dimensionless, on the same scale as
/// load x grip.
const BODY_DRAG: f64 = 1e-6;
/// Resistance to turning, m^2 (the same drag at the radius of the feet).
const TURN_DRAG_M2: f64 = 1e-6 * 0.01;

/// Where the robot is on the floor: the LED on its back (at the body centre) and its heading.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Pose {
    /// Along the rig (the camera's horizontal axis, the reward's direction), m.
    pub x: f64,
    /// Across the rig (towards the camera positive), m.
    pub y: f64,
    /// Heading from the +x axis, radians, counter-clockwise.
    pub heading: f64,
}

/// What a [`Body`] carries from one moment to the next, for a checkpoint.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BodyState {
    /// Joint angles, degrees.
    pub angle: [f64; CHANNELS],
    /// Servo targets, degrees.
    pub target: [f64; CHANNELS],
    /// The pose on the floor.
    pub pose: Pose,
    /// The last loads (kept when a solve fails).
    pub loads: Vec<f64>,
    /// The footing noise generator's state.
    pub noise: u64,
    /// Solves that found no support.
    pub tips: u64,
    /// Forward odometer, m.
    pub odometer: f64,
}

/// The robot: joints, servo targets, pose, and the noise of its footing.
#[derive(Debug, Clone)]
pub struct Body {
    legs: Legs,
    angle: [f64; CHANNELS],
    target: [f64; CHANNELS],
    pose: Pose,
    loads: Vec<f64>,
    noise: Rng,
    /// Standard deviation of the relative slip noise of each physics step of motion.
    slip_noise: f64,
    /// Solves in which no set of contacts held the body (the last loads were kept).
    tips: u64,
    /// Metres moved forward in the body's own frame, whatever its heading.
    odometer: f64,
}

impl Body {
    /// A robot with `legs`, joints at `deg`, at the origin facing +x; `noise` draws the footing
    /// noise, of relative size `slip_noise` (0 for an exact, noise-free robot).
    pub fn new(legs: Legs, deg: [f64; CHANNELS], noise: Rng, slip_noise: f64) -> Self {
        let mut body = Self {
            legs,
            angle: deg,
            target: deg,
            pose: Pose::default(),
            loads: vec![0.0; MAX_CONTACTS],
            noise,
            slip_noise: slip_noise.max(0.0),
            tips: 0,
            odometer: 0.0,
        };
        body.loads = body
            .solve(&deg)
            .unwrap_or_else(|| vec![0.25, 0.25, 0.25, 0.25, 0.0]);
        body
    }

    /// Everything that changes as the robot moves, for a checkpoint.
    pub fn state(&self) -> BodyState {
        BodyState {
            angle: self.angle,
            target: self.target,
            pose: self.pose,
            loads: self.loads.clone(),
            noise: self.noise.state(),
            tips: self.tips,
            odometer: self.odometer,
        }
    }

    /// Continue from `state` (as [`Body::state`] wrote it); `None` (and no change) for one that
    /// cannot be this robot's: angles outside the joint ranges, values that are no numbers.
    pub fn restore(&mut self, state: &BodyState) -> Option<()> {
        let in_range = |a: &[f64; CHANNELS]| {
            a.iter()
                .zip(geometry::JOINT_RANGE_DEG)
                .all(|(v, (lo, hi))| (lo..=hi).contains(v))
        };
        let p = state.pose;
        let finite = [p.x, p.y, p.heading, state.odometer]
            .iter()
            .all(|v| v.is_finite());
        if !(in_range(&state.angle) && in_range(&state.target) && finite)
            || state.loads.len() != MAX_CONTACTS
            || !state.loads.iter().all(|l| l.is_finite())
        {
            return None;
        }
        self.angle = state.angle;
        self.target = state.target;
        self.pose = state.pose;
        self.loads = state.loads.clone();
        self.noise = Rng::from_state(state.noise);
        self.tips = state.tips;
        self.odometer = state.odometer;
        Some(())
    }

    /// Command a channel's joint to `deg` (clamped into its collision-free range).
    pub fn command(&mut self, channel: usize, deg: f64) {
        if let (Some(t), Some(&(lo, hi))) = (
            self.target.get_mut(channel),
            geometry::JOINT_RANGE_DEG.get(channel),
        ) {
            *t = deg.clamp(lo, hi);
        }
    }

    /// The joint angles now, degrees.
    pub fn angles(&self) -> [f64; CHANNELS] {
        self.angle
    }

    /// The commanded joint angles, degrees.
    pub fn targets(&self) -> [f64; CHANNELS] {
        self.target
    }

    /// Where the robot is.
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// Put the robot back at the origin facing +x (the experimenter's reset), joints where they are.
    pub fn place_at_start(&mut self) {
        self.pose = Pose::default();
    }

    /// Share of the weight on the hind-left, hind-right, front-left and front-right feet and the chest.
    pub fn loads(&self) -> &[f64] {
        &self.loads
    }

    /// Metres the body has moved forward along its own heading since it was built (turns do not
    /// count against it, unlike the camera's displacement along the rig).
    pub fn odometer(&self) -> f64 {
        self.odometer
    }

    /// Physics steps in which no set of contacts could hold the body.
    pub fn tips(&self) -> u64 {
        self.tips
    }

    /// Whether any servo is still moving towards its target.
    pub fn moving(&self) -> bool {
        self.angle.iter().zip(&self.target).any(|(a, t)| a != t)
    }

    /// Advance `dt` seconds: the servos slew, and the body moves so that its loaded contacts slip as
    /// little as they can (see the module documentation of [`super`]).
    pub fn step(&mut self, dt: f64) {
        if !self.moving() {
            return;
        }
        let max = SERVO_DEG_PER_S * dt;
        let before = self.angle;
        for (a, t) in self.angle.iter_mut().zip(&self.target) {
            *a += (t - *a).clamp(-max, max);
        }
        let after = self.angle;
        let mid: [f64; CHANNELS] = std::array::from_fn(|c| (before[c] + after[c]) / 2.0);
        // Loads at the middle of the step, so that a motion and its reverse move the body by exactly
        // opposite amounts.
        match self.solve(&mid) {
            Some(l) => self.loads = l,
            None => self.tips += 1,
        }
        let (f0, f1) = (
            geometry::feet(&before, self.legs),
            geometry::feet(&after, self.legs),
        );
        let pts = self.points(&geometry::feet(&mid, self.legs));
        let mut slide = [[0.0f64; 2]; MAX_CONTACTS];
        for i in 0..FEET {
            slide[i] = [f1[i].x - f0[i].x, f1[i].y - f0[i].y];
        }
        let (dx, dy, dturn) = self.glide(&pts, &slide);
        let (dx, dy, dturn) = if self.slip_noise > 0.0 {
            let k = 1.0 + self.slip_noise * self.noise.normal();
            // One side slips more than the other: a turn of the same relative size over the
            // distance moved, across the width of the feet.
            let skew = self.slip_noise * dx.hypot(dy) / HALF_WIDTH_M * self.noise.normal();
            (dx * k, dy * k, dturn * k + skew)
        } else {
            (dx, dy, dturn)
        };
        let heading = self.pose.heading + dturn / 2.0;
        let (s, c) = heading.sin_cos();
        self.pose.x += c * dx - s * dy;
        self.pose.y += s * dx + c * dy;
        self.pose.heading += dturn;
        self.odometer += dx;
    }

    fn points(&self, feet: &[Point; FEET]) -> Vec<Point> {
        let mut v = feet.to_vec();
        v.push(Point {
            x: CHEST_X_M,
            y: 0.0,
            reach: CHEST_REACH_M,
        });
        v
    }

    fn solve(&self, deg: &[f64; CHANNELS]) -> Option<Vec<f64>> {
        contact::loads(&self.points(&geometry::feet(deg, self.legs)))
    }

    /// The body's motion (forward, left, turn) in its own frame for contacts at `pts` sliding by
    /// `slide` relative to it: the least-squares motion that keeps the loaded contacts still, each
    /// weighted by its load times its grip (a contact's world slip is the body's motion at it plus its
    /// own slide).
    fn glide(&self, pts: &[Point], slide: &[[f64; 2]; MAX_CONTACTS]) -> (f64, f64, f64) {
        let mut m = [[0.0f64; 3]; 3];
        let mut b = [0.0f64; 3];
        m[0][0] = BODY_DRAG;
        m[1][1] = BODY_DRAG;
        m[2][2] = TURN_DRAG_M2;
        for (i, p) in pts.iter().enumerate() {
            let grip = if i < FEET { FOOT_GRIP } else { CHEST_GRIP };
            let w = self.loads.get(i).copied().unwrap_or(0.0) * grip;
            // Slip of contact i: (u - r y + sx, v + r x + sy) for body motion (u, v, r).
            let rows = [
                ([1.0, 0.0, -p.y], slide[i][0]),
                ([0.0, 1.0, p.x], slide[i][1]),
            ];
            for (j, s) in rows {
                for r in 0..3 {
                    for c in 0..3 {
                        m[r][c] += w * j[r] * j[c];
                    }
                    b[r] -= w * j[r] * s;
                }
            }
        }
        contact::solve3(m, b).map_or((0.0, 0.0, 0.0), |x| (x[0], x[1], x[2]))
    }
}
