//! The crawler's body, arms and wheel: a quasi-static contact model advanced in small time steps.
//!
//! See the parent module for the assumptions; every coefficient is a named constant here or in
//! [`super::surface`].

use super::surface::Conditions;
use crate::rng::Rng;

/// Gravity, m/s^2.
pub const G: f64 = 9.81;
/// The paper's robot without sled, kg.
pub const ROBOT_MASS_KG: f64 = 0.915;
/// Share of the robot's weight on each foot (the rest on the trailing wheel).
pub const FOOT_LOAD_SHARE: f64 = 0.35;
/// Share of the robot's weight on the trailing wheel.
pub const WHEEL_LOAD_SHARE: f64 = 1.0 - 2.0 * FOOT_LOAD_SHARE;
/// Shoulder-to-foot length of an arm projected on the ground, m: a sweep from -30 to +30 degrees moves
/// the foot 5 cm along the body.
pub const ARM_LENGTH_M: f64 = 0.05;
/// Servo speed under load, degrees per second (a 0.15 kg servo: about 0.2 s per 60 degrees).
pub const SERVO_SLEW_DEG_PER_S: f64 = 300.0;
/// A folded knee unloads its foot: the drag of a foot the body slides over, as a share of its grip.
pub const FOLD_DRAG_SHARE: f64 = 0.1;
/// A foot swept forward drags harder than one slid over: its share of the foot's grip.
pub const REACH_DRAG_SHARE: f64 = 0.6;
/// Largest share of an unanchored reach that drags the body back.
pub const BACKDRAG_MAX: f64 = 0.9;
/// How much a downhill pull lengthens a stroke, per unit of (pull / grip): the body rolls on after the
/// foot's push. Calibrated so that the 6 degree decline gives about the paper's 1.7 times the flat speed.
pub const GLIDE_GAIN: f64 = 4.0;
/// Exponent of the slip law: a stroke keeps `1 - (load / grip)^SLIP_EXPONENT` of its sweep, so feet
/// far from their grip barely slip and slip fast near it.
pub const SLIP_EXPONENT: i32 = 3;
/// A stroke never carries the body more than this many sweeps (a downhill glide has limits).
pub const STROKE_GAIN_MAX: f64 = 2.5;
/// Footing factor limits: a stroke on bad ground may push the robot back a little (the paper's turf).
pub const FOOTING_RANGE: (f64, f64) = (-0.4, 1.6);
/// Lateral offset of the encoder wheel towards the right arm, as the share by which a one-sided stroke's
/// yaw makes it roll more (right stroke) or less (left stroke) than the body's centre.
pub const ENCODER_YAW_SHARE: f64 = 0.1;
/// Servo angle (degrees) each arm starts at: the servos' centre.
pub const START_ANGLE_DEG: f64 = 90.0;

/// The two arms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Arm {
    /// Left arm, servo on pin 9 (PB1), mounted so that a larger servo angle swings it back.
    Left = 0,
    /// Right arm, servo on pin 10 (PB2), mirror-mounted: a larger servo angle swings it forward.
    Right = 1,
}

impl Arm {
    /// Arm forward angle (degrees, + forward of the shoulder, - behind) for a servo angle.
    pub fn forward_deg(self, servo_deg: f64) -> f64 {
        match self {
            Arm::Left => 90.0 - servo_deg,
            Arm::Right => servo_deg - 90.0,
        }
    }

    /// Foot position along the body relative to the shoulder, m, for a servo angle.
    pub fn foot_m(self, servo_deg: f64) -> f64 {
        ARM_LENGTH_M * self.forward_deg(servo_deg).to_radians().sin()
    }
}

/// The body's state: arm angles, their targets, and how far it went.
#[derive(Debug, Clone)]
pub struct Body {
    conditions: Conditions,
    rng: Rng,
    /// Servo angles now, degrees (left, right).
    angle: [f64; 2],
    /// Commanded servo angles, degrees.
    target: [f64; 2],
    /// Footing factor of each arm's current sweep (drawn when a new command starts a sweep).
    footing: [f64; 2],
    /// Travel of the body's centre, m (forward positive).
    distance_m: f64,
    /// Travel seen by the encoder wheel, m.
    wheel_m: f64,
}

impl Body {
    /// A body at rest, arms at [`START_ANGLE_DEG`]; `rng` draws the footing of each stroke.
    pub fn new(conditions: Conditions, rng: Rng) -> Self {
        Self {
            conditions,
            rng,
            angle: [START_ANGLE_DEG; 2],
            target: [START_ANGLE_DEG; 2],
            footing: [1.0; 2],
            distance_m: 0.0,
            wheel_m: 0.0,
        }
    }

    /// The conditions the body moves in.
    pub fn conditions(&self) -> &Conditions {
        &self.conditions
    }

    /// Command a servo angle (degrees, clamped to 0..180; a non-number is ignored); a changed command
    /// starts a new sweep.
    pub fn command(&mut self, arm: Arm, servo_deg: f64) {
        if !servo_deg.is_finite() {
            return;
        }
        let deg = servo_deg.clamp(0.0, 180.0);
        let i = arm as usize;
        if (deg - self.target[i]).abs() > f64::EPSILON {
            self.target[i] = deg;
            let spread = self.conditions.surface.grip().footing_spread;
            let (lo, hi) = FOOTING_RANGE;
            self.footing[i] = (1.0 + spread * self.rng.normal()).clamp(lo, hi);
        }
    }

    /// Servo angle of an arm now, degrees.
    pub fn angle(&self, arm: Arm) -> f64 {
        self.angle[arm as usize]
    }

    /// Commanded servo angle of an arm, degrees.
    pub fn target(&self, arm: Arm) -> f64 {
        self.target[arm as usize]
    }

    /// Travel of the body's centre, m.
    pub fn distance_m(&self) -> f64 {
        self.distance_m
    }

    /// Travel seen by the encoder wheel, m.
    pub fn wheel_m(&self) -> f64 {
        self.wheel_m
    }

    /// Forget the travel so far (the arms stay where they are).
    pub fn reset_travel(&mut self) {
        self.distance_m = 0.0;
        self.wheel_m = 0.0;
    }

    /// Advance `dt` seconds: the servos slew, the feet push or drag, the body moves.
    pub fn step(&mut self, dt: f64) {
        let c = self.conditions;
        let mut du = [0.0; 2];
        for (i, arm) in [Arm::Left, Arm::Right].into_iter().enumerate() {
            let max_move = SERVO_SLEW_DEG_PER_S * dt;
            let delta = (self.target[i] - self.angle[i]).clamp(-max_move, max_move);
            let before = arm.foot_m(self.angle[i]);
            self.angle[i] += delta;
            du[i] = arm.foot_m(self.angle[i]) - before;
        }
        if c.suspended {
            return;
        }
        let slope = c.slope_deg.to_radians();
        let robot_normal = ROBOT_MASS_KG * G * slope.cos();
        let foot_grip = c.foot_mu() * FOOT_LOAD_SHARE * robot_normal;
        let grip = c.surface.grip();
        let resist = grip.rolling * WHEEL_LOAD_SHARE * robot_normal + grip.sled_mu * c.sled_kg() * G * slope.cos();
        // Gravity along the direction of travel: positive pulls forward (downhill).
        let pull = -(ROBOT_MASS_KG + c.sled_kg()) * G * slope.sin();
        let stroking = [du[0] < 0.0, du[1] < 0.0];
        let reaching = [du[0] > 0.0, du[1] > 0.0];
        let mut dx = 0.0;
        let mut dwheel = 0.0;

        // Strokes: the rigid leg plants its foot and pushes; the feet slip as the load nears their grip.
        let strokes = stroking.iter().filter(|s| **s).count();
        if strokes > 0 {
            let sweep = (0..2).filter(|i| stroking[*i]).map(|i| -du[i]).fold(0.0, f64::max);
            let footing = (0..2).filter(|i| stroking[*i]).map(|i| self.footing[i]).sum::<f64>() / strokes as f64;
            let push_grip = foot_grip * strokes as f64;
            let load = resist + FOLD_DRAG_SHARE * foot_grip * (2 - strokes) as f64 - pull;
            let gain = if load >= 0.0 {
                (1.0 - (load / push_grip).powi(SLIP_EXPONENT)).max(0.0)
            } else {
                (1.0 + GLIDE_GAIN * (-load) / push_grip).min(STROKE_GAIN_MAX)
            };
            let moved = sweep * gain * footing * c.traction();
            dx += moved;
            // A one-sided stroke yaws the body: the wheel on the right rolls more for the right arm.
            let yaw = match (stroking[0], stroking[1]) {
                (true, false) => -ENCODER_YAW_SHARE,
                (false, true) => ENCODER_YAW_SHARE,
                _ => 0.0,
            };
            dwheel += moved * (1.0 + yaw);
        }

        // Reaches: the knee folds, but the foot still drags; unless another leg stands behind its
        // shoulder (a strut against being pushed back) or pushes, the body is dragged back.
        for i in 0..2 {
            if !reaching[i] {
                continue;
            }
            let other = 1 - i;
            let other_arm = if other == 0 { Arm::Left } else { Arm::Right };
            let anchored = stroking[other] || (!reaching[other] && other_arm.forward_deg(self.angle[other]) < 0.0);
            if anchored {
                continue;
            }
            let drag = REACH_DRAG_SHARE * foot_grip;
            let share = ((drag - resist - pull) / drag).clamp(0.0, 1.0) * BACKDRAG_MAX;
            let back = du[i] * share * c.traction();
            dx -= back;
            dwheel -= back;
        }
        self.distance_m += dx;
        self.wheel_m += dwheel;
    }
}
