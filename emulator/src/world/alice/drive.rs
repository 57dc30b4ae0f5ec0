//! Alice's body and wheels: differential drive from two bi-directional watch motors, and what happens
//! at a wall (the robot stops against it; each new contact is counted).
//!
//! Alice is 22 x 21 x 20 mm and drives at up to 40 mm/s (paper, section 4). The body is taken as a
//! disc of [`BODY_RADIUS_MM`] = 11 mm, so it can always turn in place, even against a wall, as the
//! real robot, whose wheels sit under its middle, nearly can. The wheels are [`WHEEL_BASE_MM`] = 18 mm
//! apart (assumed: the width less the wheels' own): spinning in place at full speed turns it about
//! 51 degrees in one 200 ms learning cycle, and a forward cycle moves it 8 mm.
//!
//! Each wheel's speed carries a seeded multiplicative jitter (watch motors stepping unevenly, wheels
//! slipping), so two forward runs drift apart by a fraction of a degree, as real robots do.

use super::geometry::{Segment, Vec2, clearance};
use super::maze::Pose;
use crate::rng::Rng;

/// Radius of the disc taken as Alice's body, mm.
pub const BODY_RADIUS_MM: f64 = 11.0;
/// Distance between the wheels' contact points, mm.
pub const WHEEL_BASE_MM: f64 = 18.0;
/// Full wheel speed, mm/s (the paper's "up to 40 mm/s").
pub const MAX_SPEED_MM_S: f64 = 40.0;
/// Standard deviation of the per-step relative wheel-speed jitter.
pub const WHEEL_JITTER: f64 = 0.1;
/// Halvings of a blocked step to find how far the robot gets before it touches the wall (1/256 of
/// a step: under 1 um).
const CONTACT_BISECTIONS: u32 = 8;
/// How far from the wall the body must get before a contact has ended, mm.
pub const CONTACT_RELEASE_MM: f64 = 0.5;
/// The longest physics step, s: 5 ms, 0.2 mm at full speed and 1.3 degrees spinning, below any
/// distance that matters (a contact is found to a fraction of that by bisection).
pub const PHYSICS_STEP_S: f64 = 5e-3;

/// What one motor does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum WheelDrive {
    /// Stopped (both direction pins low, or both high).
    #[default]
    Stop,
    /// Turning the wheel forward.
    Forward,
    /// Turning it backward.
    Backward,
}

impl WheelDrive {
    /// From a motor's two direction pins, as an H-bridge takes them: one high drives that way, none or
    /// both stop the motor.
    pub fn from_pins(forward: bool, backward: bool) -> Self {
        match (forward, backward) {
            (true, false) => WheelDrive::Forward,
            (false, true) => WheelDrive::Backward,
            _ => WheelDrive::Stop,
        }
    }

    /// -1, 0 or +1.
    pub fn sign(self) -> f64 {
        match self {
            WheelDrive::Stop => 0.0,
            WheelDrive::Forward => 1.0,
            WheelDrive::Backward => -1.0,
        }
    }
}

/// Alice's body: its pose, and what it has done.
#[derive(Debug, Clone)]
pub struct Body {
    /// Where it is.
    pub pose: Pose,
    /// Contacts with a wall so far: each time a move is blocked after a free one.
    pub contacts: u64,
    /// Seconds spent pushing against a wall.
    pub contact_s: f64,
    /// Distance its centre has travelled, mm.
    pub distance_mm: f64,
    /// Touching a wall now (its last attempted move was blocked).
    pub in_contact: bool,
}

impl Body {
    /// A body at `pose`, with nothing done yet.
    pub fn new(pose: Pose) -> Self {
        Self {
            pose,
            contacts: 0,
            contact_s: 0.0,
            distance_mm: 0.0,
            in_contact: false,
        }
    }

    /// Drive for `seconds` with the two wheels as given, in physics steps of at most
    /// [`PHYSICS_STEP_S`], against `walls`. `jitter` draws the wheel-speed noise.
    pub fn drive(
        &mut self,
        walls: &[Segment],
        left: WheelDrive,
        right: WheelDrive,
        seconds: f64,
        jitter: &mut Rng,
    ) {
        if !seconds.is_finite() || seconds <= 0.0 {
            return;
        }
        let steps = (seconds / PHYSICS_STEP_S).ceil().max(1.0);
        let dt = seconds / steps;
        for _ in 0..steps as u64 {
            self.step(walls, left, right, dt, jitter);
        }
    }

    fn step(
        &mut self,
        walls: &[Segment],
        left: WheelDrive,
        right: WheelDrive,
        dt: f64,
        jitter: &mut Rng,
    ) {
        if left == WheelDrive::Stop && right == WheelDrive::Stop {
            return;
        }
        let mut wheel = |d: WheelDrive| {
            if d == WheelDrive::Stop {
                0.0
            } else {
                d.sign() * MAX_SPEED_MM_S * (1.0 + WHEEL_JITTER * jitter.normal())
            }
        };
        let (vl, vr) = (wheel(left), wheel(right));
        let v = (vl + vr) / 2.0;
        let omega = (vr - vl) / WHEEL_BASE_MM;
        let heading = self.pose.heading + omega * dt;
        // Midpoint rule: move along the heading half-way through the turn.
        let next = self
            .pose
            .position
            .plus(Vec2::from_angle(self.pose.heading + omega * dt / 2.0).scale(v * dt));
        self.pose.heading = heading.rem_euclid(std::f64::consts::TAU);
        if (v * dt).abs() < f64::EPSILON {
            return;
        }
        if clearance(walls, next) < BODY_RADIUS_MM {
            // Blocked: the robot goes as far as the wall lets it, then stops against it.
            let (mut free, mut blocked) = (0.0, 1.0);
            for _ in 0..CONTACT_BISECTIONS {
                let mid = (free + blocked) / 2.0;
                if clearance(
                    walls,
                    self.pose
                        .position
                        .plus(next.minus(self.pose.position).scale(mid)),
                ) >= BODY_RADIUS_MM
                {
                    free = mid;
                } else {
                    blocked = mid;
                }
            }
            let reached = self
                .pose
                .position
                .plus(next.minus(self.pose.position).scale(free));
            self.distance_mm += reached.minus(self.pose.position).length();
            self.pose.position = reached;
            if !self.in_contact {
                self.contacts += 1;
            }
            self.in_contact = true;
            self.contact_s += dt;
        } else {
            self.distance_mm += (v * dt).abs();
            self.pose.position = next;
            // A contact ends when the robot has moved clear of the wall, not when jitter lets it creep
            // a hair closer.
            if self.in_contact && clearance(walls, next) >= BODY_RADIUS_MM + CONTACT_RELEASE_MM {
                self.in_contact = false;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::alice::geometry::outline;

    fn corridor() -> Vec<Segment> {
        let p = Vec2::new;
        outline(&[
            p(-50.0, -50.0),
            p(50.0, -50.0),
            p(50.0, 200.0),
            p(-50.0, 200.0),
        ])
    }

    #[test]
    fn forward_moves_8_mm_a_cycle_and_stops_at_the_wall_counting_one_contact() {
        let walls = corridor();
        let mut rng = Rng::new(1);
        let mut body = Body::new(Pose {
            position: Vec2::new(0.0, 0.0),
            heading: std::f64::consts::FRAC_PI_2,
        });
        body.drive(
            &walls,
            WheelDrive::Forward,
            WheelDrive::Forward,
            0.2,
            &mut rng,
        );
        assert!((body.pose.position.y - 8.0).abs() < 0.2, "{:?}", body.pose);
        assert!(body.pose.position.x.abs() < 0.5);
        assert_eq!(body.contacts, 0);
        // 200 mm to the wall: 10 s is twice what it takes.
        body.drive(
            &walls,
            WheelDrive::Forward,
            WheelDrive::Forward,
            10.0,
            &mut rng,
        );
        let gap = 200.0 - body.pose.position.y;
        assert!(
            (BODY_RADIUS_MM..BODY_RADIUS_MM + 0.1).contains(&gap),
            "stopped {gap} mm from the wall"
        );
        assert_eq!(body.contacts, 1);
        assert!(body.in_contact && body.contact_s > 4.0);
        // Turning in place against the wall is free and keeps the contact count; backing off ends it.
        body.drive(
            &walls,
            WheelDrive::Backward,
            WheelDrive::Forward,
            0.2,
            &mut rng,
        );
        assert_eq!(body.contacts, 1);
        let turned = body.pose.heading - std::f64::consts::FRAC_PI_2;
        assert!(
            (0.7..1.1).contains(&turned),
            "turned {turned} rad left in a cycle"
        );
        body.drive(
            &walls,
            WheelDrive::Backward,
            WheelDrive::Backward,
            0.2,
            &mut rng,
        );
        assert!(!body.in_contact);
        // Driving back into the wall is a second contact.
        body.drive(
            &walls,
            WheelDrive::Forward,
            WheelDrive::Forward,
            2.0,
            &mut rng,
        );
        assert_eq!(body.contacts, 2);
    }

    #[test]
    fn pins_map_to_wheel_directions_and_stopped_wheels_stay_put() {
        assert_eq!(WheelDrive::from_pins(true, false), WheelDrive::Forward);
        assert_eq!(WheelDrive::from_pins(false, true), WheelDrive::Backward);
        assert_eq!(WheelDrive::from_pins(true, true), WheelDrive::Stop);
        assert_eq!(WheelDrive::from_pins(false, false), WheelDrive::Stop);
        let mut body = Body::new(Pose {
            position: Vec2::new(0.0, 0.0),
            heading: 0.0,
        });
        body.drive(
            &corridor(),
            WheelDrive::Stop,
            WheelDrive::Stop,
            1.0,
            &mut Rng::new(0),
        );
        assert_eq!(body.pose.position, Vec2::new(0.0, 0.0));
        body.drive(
            &corridor(),
            WheelDrive::Forward,
            WheelDrive::Forward,
            f64::NAN,
            &mut Rng::new(0),
        );
        assert_eq!(body.pose.position, Vec2::new(0.0, 0.0));
    }
}
