//! Qbot's legs: where each foot is, in the body frame, for the four joint angles.
//!
//! The body frame has x forward, y to the left, and "reach" measured down from the plane of the hips.
//! Joint angles are in degrees from the vertical, positive when the foot swings forward.
//!
//! * **Hind legs** (channels 0 and 1): one link each, [`HIND_LINK_M`] long, on a hip
//!   [`HIND_HIP_DROP_M`] below the hip plane (the chassis is a wedge, deeper at the back). The foot is
//!   `L sin a` ahead of the hip and `L cos a` below it, so a hind foot swept either way from the
//!   vertical is shorter and carries less of the body.
//! * **Front legs** (channels 2 and 3): a parallel (five-bar) mechanism per leg, as the thesis built
//!   them (its Fig. 3.7): two coaxial motors at the shoulder, motor A driving the front upper link and
//!   motor B the rear one, both [`FRONT_UPPER_M`] long, each knee joined to the foot by a lower link
//!   [`FRONT_LOWER_M`] long. Moving A and B together swings the foot; spreading them apart folds the
//!   knees and lifts the foot. Both front legs get the same two angles (the thesis' lateral
//!   symmetry: each front channel drives the left and the right servo of its link).
//! * **The longer front-left leg** (the thesis' sixth experiment, its Fig. 4.7): the front-left leg's
//!   rear upper link (motor B's) replaced by a piece [`LONG_UPPER_M`] long; that foot then stands
//!   about 2 cm further forward and a little lower than the right one for the same angles.

/// Channels, in the order of the action's bits (bit 0 = channel 0).
pub const CHANNELS: usize = 4;
/// Channel of the hind-left hip.
pub const HIND_LEFT: usize = 0;
/// Channel of the hind-right hip.
pub const HIND_RIGHT: usize = 1;
/// Channel of the front legs' motor A (front upper links).
pub const FRONT_A: usize = 2;
/// Channel of the front legs' motor B (rear upper links).
pub const FRONT_B: usize = 3;

/// Collision-free range of each channel's joint, degrees (min, max): the hind links clear the
/// chassis within +-24 degrees; the front motors keep their upper links at least 8 degrees apart
/// (A never behind 4, B never ahead of -4) so the five-bar cannot pass its singular, folded-flat
/// pose, and within 44 degrees of the vertical so the links clear the chassis.
pub const JOINT_RANGE_DEG: [(f64, f64); CHANNELS] =
    [(-24.0, 24.0), (-24.0, 24.0), (4.0, 44.0), (-44.0, -4.0)];

/// Half the distance between the front and the hind hips, m.
pub const HALF_LENGTH_M: f64 = 0.08;
/// Half the distance between the left and the right hips, m.
pub const HALF_WIDTH_M: f64 = 0.05;
/// Hind link, hip to foot, m.
pub const HIND_LINK_M: f64 = 0.07;
/// How far the hind hips sit below the hip plane of the front shoulders, m.
pub const HIND_HIP_DROP_M: f64 = 0.035;
/// Front upper links (motor to knee), m.
pub const FRONT_UPPER_M: f64 = 0.04;
/// Front lower links (knee to foot), m.
pub const FRONT_LOWER_M: f64 = 0.07;
/// The long piece that replaces the front-left leg's rear upper link in the sixth experiment, m.
pub const LONG_UPPER_M: f64 = 0.06;
/// The chest skid: the front underside of the chassis, which takes the load when the front feet
/// are lifted above it (x ahead of the body centre, reach below the hip plane), m.
pub const CHEST_X_M: f64 = 0.09;
/// How far below the hip plane the chest skid is, m.
pub const CHEST_REACH_M: f64 = 0.099;

/// Which legs the robot has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Legs {
    /// The robot as built: both front legs alike.
    #[default]
    Symmetric,
    /// The sixth experiment: the front-left leg's rear upper link much longer.
    LongFrontLeft,
}

/// Where one contact point is: x forward and y left of the body centre, reach below the hip plane, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Forward of the body centre, m.
    pub x: f64,
    /// Left of the body centre, m.
    pub y: f64,
    /// Below the hip plane, m.
    pub reach: f64,
}

/// The four feet, in order hind-left, hind-right, front-left, front-right.
pub const FEET: usize = 4;

/// The feet for joint angles `deg` (channel order), with `legs`.
pub fn feet(deg: &[f64; CHANNELS], legs: Legs) -> [Point; FEET] {
    let hind = |a: f64, y: f64| {
        let r = a.to_radians();
        Point {
            x: -HALF_LENGTH_M + HIND_LINK_M * r.sin(),
            y,
            reach: HIND_HIP_DROP_M + HIND_LINK_M * r.cos(),
        }
    };
    let (a, b) = (deg[FRONT_A], deg[FRONT_B]);
    let left_upper = match legs {
        Legs::Symmetric => FRONT_UPPER_M,
        Legs::LongFrontLeft => LONG_UPPER_M,
    };
    let front = |upper_b: f64, y: f64| {
        let (x, reach) = five_bar(a, b, FRONT_UPPER_M, upper_b, FRONT_LOWER_M);
        Point {
            x: HALF_LENGTH_M + x,
            y,
            reach,
        }
    };
    [
        hind(deg[HIND_LEFT], HALF_WIDTH_M),
        hind(deg[HIND_RIGHT], -HALF_WIDTH_M),
        front(left_upper, HALF_WIDTH_M),
        front(FRONT_UPPER_M, -HALF_WIDTH_M),
    ]
}

/// The foot of a five-bar with coaxial motors at angles `a_deg` and `b_deg` (from the vertical,
/// forward positive), upper links `upper_a` and `upper_b`, equal lower links `lower`: the lower of
/// the two points at `lower` from both knees. Returns (forward, down) of the foot from the shoulder.
/// Knees further apart than two lower links (impossible in the joint ranges) leave the foot on the
/// line between them.
pub fn five_bar(a_deg: f64, b_deg: f64, upper_a: f64, upper_b: f64, lower: f64) -> (f64, f64) {
    let (sa, ca) = a_deg.to_radians().sin_cos();
    let (sb, cb) = b_deg.to_radians().sin_cos();
    let ka = (upper_a * sa, upper_a * ca);
    let kb = (upper_b * sb, upper_b * cb);
    let (dx, dz) = (kb.0 - ka.0, kb.1 - ka.1);
    let d = dx.hypot(dz);
    let mid = (ka.0 + dx / 2.0, ka.1 + dz / 2.0);
    if d < f64::EPSILON {
        return (mid.0, mid.1 + lower);
    }
    let h = (lower * lower - d * d / 4.0).max(0.0).sqrt();
    // The two perpendiculars to the knee-to-knee line; the foot is the one further down.
    let (px, pz) = (-dz / d, dx / d);
    let (p1, p2) = (
        (mid.0 + h * px, mid.1 + h * pz),
        (mid.0 - h * px, mid.1 - h * pz),
    );
    if p1.1 >= p2.1 { p1 } else { p2 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_symmetric_five_bar_stands_on_its_mean_angle_and_lifts_when_spread() {
        let (x, z) = five_bar(20.0, -20.0, FRONT_UPPER_M, FRONT_UPPER_M, FRONT_LOWER_M);
        assert!(x.abs() < 1e-12, "straight under the shoulder: {x}");
        let want = FRONT_UPPER_M * 20f64.to_radians().cos()
            + (FRONT_LOWER_M.powi(2) - (FRONT_UPPER_M * 20f64.to_radians().sin()).powi(2)).sqrt();
        assert!((z - want).abs() < 1e-12);
        let (_, spread) = five_bar(40.0, -40.0, FRONT_UPPER_M, FRONT_UPPER_M, FRONT_LOWER_M);
        assert!(
            spread < z - 0.01,
            "spreading the motors lifts the foot: {spread} vs {z}"
        );
        // Both motors 10 degrees forward swing the foot forward along the mean angle.
        let (xf, zf) = five_bar(30.0, -10.0, FRONT_UPPER_M, FRONT_UPPER_M, FRONT_LOWER_M);
        let r = z.hypot(x);
        assert!(
            (xf - r * 10f64.to_radians().sin()).abs() < 1e-12
                && (zf - r * 10f64.to_radians().cos()).abs() < 1e-12
        );
    }

    #[test]
    fn the_long_front_left_leg_stands_lower_and_further_forward() {
        let deg = [0.0, 0.0, 24.0, -24.0];
        let sym = feet(&deg, Legs::Symmetric);
        let long = feet(&deg, Legs::LongFrontLeft);
        assert_eq!(sym[2].reach, sym[3].reach);
        assert!(
            long[2].reach > sym[2].reach + 0.001 && long[2].x > sym[2].x + 0.015,
            "{:?} vs {:?}",
            long[2],
            sym[2]
        );
        assert_eq!(long[3], sym[3]);
        // Every corner of the joint ranges has a foot below its hip.
        for corner in 0..16 {
            let d: [f64; CHANNELS] = std::array::from_fn(|c| {
                if corner >> c & 1 == 1 {
                    JOINT_RANGE_DEG[c].1
                } else {
                    JOINT_RANGE_DEG[c].0
                }
            });
            for legs in [Legs::Symmetric, Legs::LongFrontLeft] {
                assert!(feet(&d, legs).iter().all(|p| p.reach > 0.05), "{d:?}");
            }
        }
    }
}
