//! The e-puck's body: two wheels driven in steps per second, and eight IR proximity sensors.
//!
//! * Wheels: the e-puck's steppers take speeds in -1000..1000 steps/s; 1000 steps are one turn of a
//!   41 mm wheel, so 1000 steps/s is 128.8 mm/s ([`MM_PER_STEP`] = 0.1288 mm), and the 53 mm axle turns
//!   the robot at up to 4.86 rad/s in place.
//! * Sensors: at the e-puck's angles (ps0..ps7, clockwise from front-right: 17, 49, 90, 150 degrees right,
//!   then 150, 90, 49, 17 left), on the body's rim, each a single ray. A reading falls from 4095 against
//!   the rim to [`NOWHERE_MAX`](super::perception::NOWHERE_MAX) = 50 at [`RANGE_MM`] = 80 mm (the paper:
//!   "a white paper at a maximum distance of approximately 8 cm") as `4095 exp(-d / 18 mm)`, with
//!   seeded Gaussian noise of [`NOISE_SD`] counts plus [`NOISE_FRACTION`] of the reading, and is 0 past
//!   the range.
//! * Walls: a move that would bring the rim into a wall is not made and counts as a contact.

use super::arena::Arena;
use crate::rng::Rng;
use crate::world::alice::geometry::{Vec2, cast, clearance};

/// Body diameter, mm.
pub const DIAMETER_MM: f64 = 70.0;
/// Distance between the wheels, mm.
pub const AXLE_MM: f64 = 53.0;
/// Travel per motor step, mm (a 41 mm wheel, 1000 steps a turn).
pub const MM_PER_STEP: f64 = 0.1288;
/// Fastest wheel speed, steps/s (either direction).
pub const MAX_SPEED: f64 = 1000.0;
/// Number of IR sensors.
pub const SENSORS: usize = 8;
/// Sensor directions, radians counter-clockwise from the heading, ps0..ps7.
pub const SENSOR_ANGLES: [f64; SENSORS] = [-0.30, -0.86, -1.57, -2.62, 2.62, 1.57, 0.86, 0.30];
/// The largest reading (a wall against the rim).
pub const READING_MAX: f64 = 4095.0;
/// The distance past which a sensor reads 0, mm.
pub const RANGE_MM: f64 = 80.0;
/// Decay length of the reading with distance, mm: a little under `RANGE_MM / ln(4095 / 50)` = 18.2, so
/// the reading at the range (48) is NOWHERE.
const DECAY_MM: f64 = 18.0;
/// Noise independent of the reading, counts (one standard deviation).
pub const NOISE_SD: f64 = 5.0;
/// Noise proportional to the reading (one standard deviation, as a fraction).
pub const NOISE_FRACTION: f64 = 0.03;

/// The robot: pose, wheel speeds, walls it moves among, and its noise generator.
#[derive(Debug, Clone)]
pub struct EPuck {
    arena: Arena,
    position: Vec2,
    heading: f64,
    rng: Rng,
    contact: bool,
}

impl EPuck {
    /// The robot at `position` facing `heading` (radians from +x) in `arena`; `rng` drives the noise.
    pub fn new(arena: Arena, position: Vec2, heading: f64, rng: Rng) -> Self {
        Self {
            arena,
            position,
            heading,
            rng,
            contact: false,
        }
    }

    /// The arena.
    pub fn arena(&self) -> &Arena {
        &self.arena
    }

    /// Centre, mm.
    pub fn position(&self) -> Vec2 {
        self.position
    }

    /// Heading, radians counter-clockwise from +x.
    pub fn heading(&self) -> f64 {
        self.heading
    }

    /// The noise generator (for a checkpoint).
    pub fn rng(&self) -> &Rng {
        &self.rng
    }

    /// The noise generator, mutable (for the env to draw start poses from one seeded sequence).
    pub fn rng_mut(&mut self) -> &mut Rng {
        &mut self.rng
    }

    /// Put the robot at a pose and clear its contact flag.
    pub fn place(&mut self, position: Vec2, heading: f64) {
        self.position = position;
        self.heading = heading;
        self.contact = false;
    }

    /// The last move was blocked by a wall.
    pub fn contact(&self) -> bool {
        self.contact
    }

    /// Drive the wheels at `left` and `right` steps/s (clamped to +-1000) for `dt` seconds. A move that
    /// would put the rim into a wall is not made (the robot turns in place instead) and sets
    /// [`EPuck::contact`].
    pub fn drive(&mut self, left: f64, right: f64, dt: f64) {
        let vl = left.clamp(-MAX_SPEED, MAX_SPEED) * MM_PER_STEP;
        let vr = right.clamp(-MAX_SPEED, MAX_SPEED) * MM_PER_STEP;
        let v = (vl + vr) / 2.0;
        let omega = (vr - vl) / AXLE_MM;
        // Midpoint heading: second-order accurate over one 32 ms step.
        let mid = self.heading + omega * dt / 2.0;
        let next = self.position.plus(Vec2::from_angle(mid).scale(v * dt));
        self.heading = (self.heading + omega * dt).rem_euclid(std::f64::consts::TAU);
        if clearance(&self.arena.walls, next) < DIAMETER_MM / 2.0 {
            self.contact = true;
        } else {
            self.position = next;
            self.contact = false;
        }
    }

    /// The noiseless reading of a sensor whose ray meets a wall `d` mm from the rim.
    pub fn reading_at(d: f64) -> f64 {
        if d > RANGE_MM {
            0.0
        } else {
            READING_MAX * (-d.max(0.0) / DECAY_MM).exp()
        }
    }

    /// The eight readings, ps0..ps7, each in 0..=4095 with the noise drawn.
    pub fn read_sensors(&mut self) -> [f64; SENSORS] {
        let radius = DIAMETER_MM / 2.0;
        let mut out = [0.0; SENSORS];
        for (slot, angle) in out.iter_mut().zip(SENSOR_ANGLES) {
            let dir = Vec2::from_angle(self.heading + angle);
            let origin = self.position.plus(dir.scale(radius));
            let clean = cast(&self.arena.walls, origin, dir).map_or(0.0, Self::reading_at);
            let sd = NOISE_SD + NOISE_FRACTION * clean;
            *slot = (clean + sd * self.rng.normal())
                .clamp(0.0, READING_MAX)
                .round();
        }
        out
    }
}
