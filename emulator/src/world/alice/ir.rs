//! Alice's four active infrared proximity sensors: where they sit on the body, and the voltage a
//! sensor gives for the distance to the wall it faces.
//!
//! # The curve
//!
//! An active IR proximity sensor (an IR LED beside a phototransistor, both facing out, as on Alice and
//! in reflective parts like Vishay's TCRT1000 / TCRT5000) reads the light a surface sends back. Far
//! from the wall the light returned from a diffuse surface falls with the square of the distance; near
//! contact the emitter's and detector's cones stop overlapping fully and the phototransistor saturates,
//! so the reading flattens (the datasheets' "relative collector current vs. distance" curves peak a few
//! millimetres out, then fall off like 1/d^2). We model the falling part, which is all the robot can
//! reach (its body keeps the sensor face at or outside the wall):
//!
//! ```text
//! V(d) = V_DARK + (V_SAT - V_DARK) / (1 + (d / D_HALF)^2)
//! ```
//!
//! with a 5 V supply, `V_SAT` = 4.5 V (the phototransistor's load resistor at saturation), `V_DARK` =
//! 0.1 V (ambient light and dark current), and `D_HALF` = 14 mm. `D_HALF` is chosen, not measured: it
//! places compact-q's thresholds (firmware/compact-q/pins_*.h: 8-bit ADC 77 = 1.50 V "obstacle", 154 =
//! 3.01 V "too close") at about 20 mm and 10 mm from the sensor face, one to two and a half of Alice's
//! 8 mm forward steps, and gives a range (reading above 0.3 V) of about 6 cm: "a few centimetres", as
//! Alice's sensors are described. The reading is monotone in distance.
//!
//! A sensor's beam is a cone, not a line: [`BEAM_RAYS`] rays spread over +-[`BEAM_HALF_ANGLE`] are
//! cast and their curve values averaged with Gaussian weights, so a wall seen at a slant or at the
//! edge of the cone gives a partial reading. The angle of incidence is not modelled (a matte wall at a
//! slant returns somewhat less than this model says).

use super::geometry::{Segment, Vec2, cast};

/// Supply and ADC reference: readings lie in 0..VDD.
pub const VDD_V: f64 = 5.0;
/// Reading at contact (saturated phototransistor).
pub const V_SAT: f64 = 4.5;
/// Reading with nothing in range (ambient light, dark current).
pub const V_DARK: f64 = 0.1;
/// Distance at which the reflected part of the reading has fallen to half, mm.
pub const D_HALF_MM: f64 = 14.0;
/// Rays cast per sensor across its cone.
pub const BEAM_RAYS: usize = 5;
/// Half the cone's opening, radians (20 degrees).
pub const BEAM_HALF_ANGLE: f64 = 20.0 * std::f64::consts::PI / 180.0;
/// Standard deviation of the Gaussian weight across the cone, radians (12 degrees).
const BEAM_SIGMA: f64 = 12.0 * std::f64::consts::PI / 180.0;
/// Beyond this a ray's wall contributes nothing above the dark level (the curve is within 1 mV of it).
pub const MAX_RANGE_MM: f64 = 1000.0;

/// ADC reading (top 8 of 10 bits) at or above which compact-q sees an obstacle: the state bit is 1.
pub const OBSTACLE_ADC8: u8 = 77;
/// ADC reading (top 8 of 10 bits) of a front sensor at or above which compact-q takes the robot as
/// hitting the wall (reward -1).
pub const HIT_ADC8: u8 = 154;

/// The four sensors, in ADC-channel and state-bit order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Sensor {
    /// Straight ahead (AN0).
    Front = 0,
    /// 45 degrees left of ahead (AN1).
    FrontLeft = 1,
    /// 45 degrees right of ahead (AN2).
    FrontRight = 2,
    /// Straight behind (AN3).
    Rear = 3,
}

/// Number of sensors.
pub const SENSORS: usize = 4;

impl Sensor {
    /// All four, in channel order.
    pub const ALL: [Sensor; SENSORS] = [
        Sensor::Front,
        Sensor::FrontLeft,
        Sensor::FrontRight,
        Sensor::Rear,
    ];

    /// Where the sensor looks, radians counter-clockwise from the robot's heading. It sits on the rim
    /// of the body at the same angle.
    pub fn angle(self) -> f64 {
        use std::f64::consts::{FRAC_PI_4, PI};
        match self {
            Sensor::Front => 0.0,
            Sensor::FrontLeft => FRAC_PI_4,
            Sensor::FrontRight => -FRAC_PI_4,
            Sensor::Rear => PI,
        }
    }

    /// Whether it faces forward (front, front-left, front-right): those decide "too close".
    pub fn is_front(self) -> bool {
        self != Sensor::Rear
    }
}

/// The noiseless reading for a wall `distance_mm` from the sensor face (`None`: nothing in range).
pub fn volts_at(distance_mm: Option<f64>) -> f64 {
    match distance_mm {
        Some(d) if d < MAX_RANGE_MM => {
            let x = d.max(0.0) / D_HALF_MM;
            V_DARK + (V_SAT - V_DARK) / (1.0 + x * x)
        }
        _ => V_DARK,
    }
}

/// The noiseless reading of a sensor on the rim (radius `rim_mm`) of a body at `centre` heading
/// `heading`, looking at `sensor.angle()` from the heading.
pub fn reading(walls: &[Segment], centre: Vec2, heading: f64, rim_mm: f64, sensor: Sensor) -> f64 {
    let axis = heading + sensor.angle();
    let origin = centre.plus(Vec2::from_angle(axis).scale(rim_mm));
    let (mut sum, mut weights) = (0.0, 0.0);
    for k in 0..BEAM_RAYS {
        let spread = (k as f64 / (BEAM_RAYS - 1) as f64) * 2.0 - 1.0; // -1 ..= 1
        let off = spread * BEAM_HALF_ANGLE;
        let w = (-0.5 * (off / BEAM_SIGMA).powi(2)).exp();
        sum += w * volts_at(cast(walls, origin, Vec2::from_angle(axis + off)));
        weights += w;
    }
    sum / weights
}

/// What the PIC16F877's (and the ATmega328P's) 10-bit ADC reads for `volts` against a 5 V reference,
/// keeping its top 8 bits, as compact-q's `hal_adc8` does.
pub fn adc8(volts: f64) -> u8 {
    let code = (volts / VDD_V * 1024.0).floor().clamp(0.0, 1023.0) as u16;
    (code >> 2) as u8
}

/// compact-q's state: bit `i` set when sensor `i` (channel order) reads an obstacle. 0..16.
pub fn state_of(readings: &[f64; SENSORS]) -> usize {
    readings
        .iter()
        .enumerate()
        .filter(|(_, v)| adc8(**v) >= OBSTACLE_ADC8)
        .map(|(i, _)| 1usize << i)
        .sum()
}

/// Whether a front sensor reads "too close" (compact-q's punishment).
pub fn too_close(readings: &[f64; SENSORS]) -> bool {
    Sensor::ALL
        .iter()
        .any(|s| s.is_front() && adc8(readings[*s as usize]) >= HIT_ADC8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_curve_falls_with_distance_and_puts_the_thresholds_near_20_and_10_mm() {
        let mut last = f64::INFINITY;
        for tenth in 0..2000 {
            let v = volts_at(Some(f64::from(tenth) / 10.0));
            assert!(v < last, "not falling at {} mm", f64::from(tenth) / 10.0);
            assert!((V_DARK..=V_SAT).contains(&v));
            last = v;
        }
        assert_eq!(volts_at(Some(0.0)), V_SAT);
        assert_eq!(volts_at(None), V_DARK);
        assert!(
            adc8(volts_at(Some(19.5))) >= OBSTACLE_ADC8
                && adc8(volts_at(Some(21.0))) < OBSTACLE_ADC8
        );
        assert!(adc8(volts_at(Some(9.5))) >= HIT_ADC8 && adc8(volts_at(Some(10.5))) < HIT_ADC8);
        assert!(
            volts_at(Some(60.0)) > 0.3 && volts_at(Some(70.0)) < 0.3,
            "range about 6 cm"
        );
    }

    #[test]
    fn the_adc_and_the_state_bits_match_compact_q() {
        assert_eq!(adc8(0.0), 0);
        assert_eq!(adc8(5.0), 255);
        assert_eq!(adc8(-1.0), 0);
        // 77 * 4 / 1024 * 5 V is the lowest voltage reading 77.
        assert_eq!(adc8(77.0 * 4.0 / 1024.0 * 5.0), 77);
        assert_eq!(adc8(77.0 * 4.0 / 1024.0 * 5.0 - 1e-6), 76);
        let r = [3.2, 1.6, 0.2, 1.0];
        assert_eq!(state_of(&r), 0b0011);
        assert!(too_close(&r));
        assert!(
            !too_close(&[0.2, 0.2, 0.2, 4.5]),
            "the rear sensor never punishes"
        );
    }

    #[test]
    fn a_sensor_facing_a_wall_reads_more_when_closer_and_nothing_when_facing_away() {
        let walls = [Segment::new(
            Vec2::new(100.0, -500.0),
            Vec2::new(100.0, 500.0),
        )];
        let front = |x: f64| reading(&walls, Vec2::new(x, 0.0), 0.0, 11.0, Sensor::Front);
        assert!(front(80.0) > front(70.0) && front(70.0) > front(60.0));
        assert!(front(89.0) > 4.0, "touching: {}", front(89.0));
        let rear = reading(&walls, Vec2::new(80.0, 0.0), 0.0, 11.0, Sensor::Rear);
        assert!((rear - V_DARK).abs() < 1e-12);
        // A front-left sensor sees a wall on the left that the front sensor does not.
        let left_wall = [Segment::new(
            Vec2::new(-500.0, 20.0),
            Vec2::new(500.0, 20.0),
        )];
        let fl = reading(
            &left_wall,
            Vec2::new(0.0, 0.0),
            0.0,
            11.0,
            Sensor::FrontLeft,
        );
        let fr = reading(
            &left_wall,
            Vec2::new(0.0, 0.0),
            0.0,
            11.0,
            Sensor::FrontRight,
        );
        assert!(fl > 1.0 && (fr - V_DARK).abs() < 1e-12, "fl {fl} fr {fr}");
    }
}
