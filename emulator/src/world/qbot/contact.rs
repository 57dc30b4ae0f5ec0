//! How the body's weight is shared among the points it stands on: a rigid chassis on a compliant
//! floor, in quasi-static balance.
//!
//! Each contact point is a spring of stiffness [`CONTACT_STIFFNESS_N_PER_M`] that pushes only while it
//! is pressed into the floor. The chassis takes the height `z` and the small pitch and roll at which
//! the springs' forces carry its weight and their moments balance it about its centre of mass: the
//! minimum of the (convex) energy `sum k/2 max(0, reach_i - z - pitch x_i - roll y_i)^2 + W z_cm`. With four
//! feet and three unknowns the loads are not fixed by statics alone; the compliance shares them, so
//! a longer leg (or the shorter leg of a pair) takes more (or less) of the weight, and a foot the
//! chassis is lifted off carries nothing. The solution is found exactly, by trying which points touch.

use super::geometry::Point;

/// Stiffness of one contact (a foot's rubber pad and the floor), N/m: a foot pressed 1 mm carries
/// 3 N, half the robot's weight.
pub const CONTACT_STIFFNESS_N_PER_M: f64 = 3000.0;
/// The robot's weight, N (0.6 kg: six MG995 servos, an Uno, the PLA chassis).
pub const WEIGHT_N: f64 = 0.6 * 9.81;
/// Centre of mass ahead of the body centre, m (the servos of the front legs weigh more).
pub const COM_X_M: f64 = 0.005;
/// Most contact points a solve takes (four feet and the chest).
pub const MAX_CONTACTS: usize = 5;
/// A load smaller than this (N) is "not touching" when checking a guess of which points touch.
const LOAD_TOLERANCE_N: f64 = 1e-9;

/// The share of the weight each of `points` carries (summing to 1), or `None` when no set of points
/// can hold the centre of mass (the robot would tip over: impossible in the joint ranges, and the
/// caller keeps the last loads).
pub fn loads(points: &[Point]) -> Option<Vec<f64>> {
    let n = points.len().min(MAX_CONTACTS);
    let points = &points[..n];
    let w = WEIGHT_N / CONTACT_STIFFNESS_N_PER_M;
    // Largest sets first: the usual case is every foot down.
    let mut sets: Vec<u32> = (1u32..(1 << n)).filter(|s| s.count_ones() >= 3).collect();
    sets.sort_by_key(|s| std::cmp::Reverse(s.count_ones()));
    for set in sets {
        let Some((z, pitch, roll)) = solve(points, set, w) else {
            continue;
        };
        let press: Vec<f64> = points
            .iter()
            .map(|p| p.reach - z - pitch * p.x - roll * p.y)
            .collect();
        let consistent = press.iter().enumerate().all(|(i, &d)| {
            let touching = set >> i & 1 == 1;
            if touching {
                d * CONTACT_STIFFNESS_N_PER_M > -LOAD_TOLERANCE_N
            } else {
                d <= LOAD_TOLERANCE_N
            }
        });
        if consistent {
            let f: Vec<f64> = press
                .iter()
                .enumerate()
                .map(|(i, &d)| if set >> i & 1 == 1 { d.max(0.0) } else { 0.0 })
                .collect();
            let total: f64 = f.iter().sum();
            return (total > 0.0).then(|| f.iter().map(|x| x / total).collect());
        }
    }
    None
}

/// Height, pitch and roll of the chassis if exactly the points of `set` touch (springs pressed by
/// `w` = weight / stiffness in all): the 3x3 normal equations of force and moment balance.
fn solve(points: &[Point], set: u32, w: f64) -> Option<(f64, f64, f64)> {
    let mut m = [[0.0f64; 3]; 3];
    let mut b = [0.0f64; 3];
    for (i, p) in points.iter().enumerate() {
        if set >> i & 1 == 0 {
            continue;
        }
        let v = [1.0, p.x, p.y];
        for r in 0..3 {
            for c in 0..3 {
                m[r][c] += v[r] * v[c];
            }
            b[r] += v[r] * p.reach;
        }
    }
    let com = [1.0, COM_X_M, 0.0];
    for r in 0..3 {
        b[r] -= w * com[r];
    }
    solve3(m, b).map(|x| (x[0], x[1], x[2]))
}

/// `m x = b` by Cramer's rule; `None` when `m` is (near) singular (points in a line).
pub fn solve3(m: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |a: &[[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(&m);
    let scale: f64 = m
        .iter()
        .flatten()
        .map(|v| v.abs())
        .fold(0.0, f64::max)
        .powi(3);
    if !d.is_finite() || d.abs() <= 1e-12 * scale.max(f64::MIN_POSITIVE) {
        return None;
    }
    let mut x = [0.0; 3];
    for (c, xc) in x.iter_mut().enumerate() {
        let mut a = m;
        for r in 0..3 {
            a[r][c] = b[r];
        }
        *xc = det(&a) / d;
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64, reach: f64) -> Point {
        Point { x, y, reach }
    }

    #[test]
    fn level_feet_share_by_moments_and_a_short_foot_unloads() {
        let square = [
            p(-0.08, 0.05, 0.1),
            p(-0.08, -0.05, 0.1),
            p(0.08, 0.05, 0.1),
            p(0.08, -0.05, 0.1),
        ];
        let l = loads(&square).unwrap();
        assert!((l.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        // The centre of mass 5 mm ahead of the centre: the front carries (80 + 5) / 160 of it.
        assert!((l[2] + l[3] - 85.0 / 160.0).abs() < 1e-9, "{l:?}");
        assert!((l[0] - l[1]).abs() < 1e-12);
        // The hind-right foot 5 mm shorter: the robot rests on the other diagonal.
        let mut short = square;
        short[1].reach -= 0.005;
        let l = loads(&short).unwrap();
        assert!(l[1] < 1e-9, "{l:?}");
        assert!(l[0] > 0.4 && l[3] > l[2], "{l:?}");
        // Moments balance whatever the set: sum of load * x is the centre of mass.
        let mx: f64 = l.iter().zip(&short).map(|(f, q)| f * q.x).sum();
        assert!(
            (mx - COM_X_M).abs() < 1e-9
                && l.iter()
                    .zip(&short)
                    .map(|(f, q)| f * q.y)
                    .sum::<f64>()
                    .abs()
                    < 1e-9
        );
        // Two points cannot hold it.
        assert!(loads(&square[..2]).is_none());
    }
}
