//! The two arenas of the compact Q-learning paper (Asadpour & Siegwart 2004, section 5): the X-maze
//! (cross maze) and the H-maze, as wall segments.
//!
//! # What the paper gives, and what is assumed
//!
//! The text we have of the paper (`000_2777f31e0e014d2d.txt`) carries the figures' captions but not
//! their drawings, so no dimension could be read off Figs. 3 and 4. What the text says, and what
//! follows from it here:
//!
//! * Two mazes shaped as their names say: a cross (Fig. 3 "Cross-maze") and an H (Fig. 4). Both are
//!   drawn as closed outlines of straight walls.
//! * "The cross-maze is simpler and walls are at larger distance to each other": the X-maze's
//!   corridors are [`X_CORRIDOR_MM`] = 100 mm wide, about four and a half of Alice's 22 mm bodies, so
//!   a robot on the corridor's axis sees neither side wall with its 45-degree sensors (they look about
//!   60 mm to the wall, under the obstacle level) and only the end walls stop it. Its arms reach
//!   [`X_ARM_MM`] = 150 mm beyond the central square: 400 mm from end to end, 50 forward steps of 8 mm.
//! * "The H-maze is composed of very narrow parts ... The narrow space between the walls is a very
//!   important limit for movements ... the robot goes beyond the threshold distance several times
//!   (especially at sidewalls)": its corridors are [`H_CORRIDOR_MM`] = 50 mm wide, about two bodies, so
//!   on the axis each 45-degree sensor sees its side wall just under the obstacle level and a few
//!   millimetres off the axis over it. The legs are [`H_LEG_MM`] = 300 mm long, the cross bar joins
//!   them at mid height and is [`H_BAR_MM`] = 150 mm long between them.
//! * "the robots are placed in the same initial position at each learning or testing phase": each maze
//!   has one start pose (the X-maze's centre heading north; the bottom of the H's left leg heading
//!   north, up the leg).
//!
//! The numbers are assumptions within those constraints, named here so a reader with the figures can
//! change them in one place.

use super::geometry::{Segment, Vec2, outline};
use std::f64::consts::FRAC_PI_2;

/// Width of the X-maze's corridors, mm.
pub const X_CORRIDOR_MM: f64 = 100.0;
/// Length of each X-maze arm beyond the central square, mm.
pub const X_ARM_MM: f64 = 150.0;
/// Width of the H-maze's legs and cross bar, mm.
pub const H_CORRIDOR_MM: f64 = 50.0;
/// Length of each H-maze leg, mm.
pub const H_LEG_MM: f64 = 300.0;
/// Length of the H-maze's cross bar between the legs, mm.
pub const H_BAR_MM: f64 = 150.0;
/// Where the H-maze's robot starts, above the bottom wall of the left leg, mm.
const H_START_ABOVE_MM: f64 = 40.0;

/// A robot's place: centre and heading (radians counter-clockwise from east).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Centre of the body, mm.
    pub position: Vec2,
    /// Heading, radians.
    pub heading: f64,
}

/// Which maze.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum MazeKind {
    /// The cross-shaped maze of Figs. 3 and 5.
    X,
    /// The H-shaped maze of Figs. 4 and 6.
    H,
}

impl MazeKind {
    /// Its name on the command line and in experiment files: `x-maze`, `h-maze`.
    pub const fn name(self) -> &'static str {
        match self {
            MazeKind::X => "x-maze",
            MazeKind::H => "h-maze",
        }
    }

    /// The kind for a name (`x-maze`, `cross-maze`, `h-maze`; `alice-` in front is accepted).
    pub fn from_name(name: &str) -> Option<Self> {
        match name.strip_prefix("alice-").unwrap_or(name) {
            "x-maze" | "cross-maze" | "x" => Some(MazeKind::X),
            "h-maze" | "h" => Some(MazeKind::H),
            _ => None,
        }
    }
}

/// A maze: its walls and the start pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Maze {
    /// Which one.
    pub kind: MazeKind,
    /// The walls.
    pub walls: Vec<Segment>,
    /// Where the robot is put at the start of every phase.
    pub start: Pose,
}

impl Maze {
    /// The maze of `kind`.
    pub fn new(kind: MazeKind) -> Self {
        match kind {
            MazeKind::X => Self::x_maze(),
            MazeKind::H => Self::h_maze(),
        }
    }

    /// The cross: four arms of [`X_CORRIDOR_MM`] width around a central square, centred on (0, 0).
    pub fn x_maze() -> Self {
        let h = X_CORRIDOR_MM / 2.0;
        let e = h + X_ARM_MM;
        let p = Vec2::new;
        let corners = [
            p(-h, -e),
            p(h, -e),
            p(h, -h),
            p(e, -h),
            p(e, h),
            p(h, h),
            p(h, e),
            p(-h, e),
            p(-h, h),
            p(-e, h),
            p(-e, -h),
            p(-h, -h),
        ];
        Self {
            kind: MazeKind::X,
            walls: outline(&corners),
            start: Pose {
                position: p(0.0, 0.0),
                heading: FRAC_PI_2,
            },
        }
    }

    /// The H: two legs of [`H_LEG_MM`] joined at mid height by a bar of [`H_BAR_MM`]; the lower left
    /// corner at (0, 0).
    pub fn h_maze() -> Self {
        let w = H_CORRIDOR_MM;
        let right = 2.0 * w + H_BAR_MM;
        let top = H_LEG_MM;
        let (bar_lo, bar_hi) = ((H_LEG_MM - w) / 2.0, (H_LEG_MM + w) / 2.0);
        let p = Vec2::new;
        let corners = [
            p(0.0, 0.0),
            p(w, 0.0),
            p(w, bar_lo),
            p(right - w, bar_lo),
            p(right - w, 0.0),
            p(right, 0.0),
            p(right, top),
            p(right - w, top),
            p(right - w, bar_hi),
            p(w, bar_hi),
            p(w, top),
            p(0.0, top),
        ];
        let start = Pose {
            position: p(w / 2.0, H_START_ABOVE_MM),
            heading: FRAC_PI_2,
        };
        Self {
            kind: MazeKind::H,
            walls: outline(&corners),
            start,
        }
    }

    /// The smallest box holding every wall: (lower left, upper right).
    pub fn bounds(&self) -> (Vec2, Vec2) {
        let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
        let mut hi = Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for w in &self.walls {
            for q in [w.a, w.b] {
                lo = Vec2::new(lo.x.min(q.x), lo.y.min(q.y));
                hi = Vec2::new(hi.x.max(q.x), hi.y.max(q.y));
            }
        }
        (lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::super::geometry::{cast, clearance};
    use super::*;

    #[test]
    fn rays_from_the_x_maze_centre_hit_the_arm_ends_and_the_corners() {
        let m = Maze::x_maze();
        let c = Vec2::new(0.0, 0.0);
        let end = X_CORRIDOR_MM / 2.0 + X_ARM_MM;
        for k in 0..4 {
            let d = cast(&m.walls, c, Vec2::from_angle(f64::from(k) * FRAC_PI_2)).unwrap();
            assert!((d - end).abs() < 1e-9, "arm {k}: {d}");
        }
        // At 45 degrees the ray meets the inner corner of two arms.
        let d = cast(&m.walls, c, Vec2::from_angle(std::f64::consts::FRAC_PI_4)).unwrap();
        assert!((d - (X_CORRIDOR_MM / 2.0) * 2f64.sqrt()).abs() < 1e-9);
        // Across the north arm, half-way along: the side walls are half a corridor away.
        let q = Vec2::new(0.0, X_CORRIDOR_MM / 2.0 + X_ARM_MM / 2.0);
        assert!(
            (cast(&m.walls, q, Vec2::new(1.0, 0.0)).unwrap() - X_CORRIDOR_MM / 2.0).abs() < 1e-9
        );
        assert!(
            (clearance(&m.walls, m.start.position) - X_CORRIDOR_MM / 2.0 * 2f64.sqrt()).abs()
                < 1e-9
        );
        let (lo, hi) = m.bounds();
        assert_eq!((lo.x, hi.y), (-end, end));
    }

    #[test]
    fn the_h_maze_is_closed_and_its_bar_joins_the_legs() {
        let m = Maze::h_maze();
        assert_eq!(m.walls.len(), 12);
        // From the middle of the left leg at bar height, east runs the length of the bar and the right leg.
        let q = Vec2::new(H_CORRIDOR_MM / 2.0, H_LEG_MM / 2.0);
        let d = cast(&m.walls, q, Vec2::new(1.0, 0.0)).unwrap();
        assert!((d - (H_CORRIDOR_MM * 1.5 + H_BAR_MM)).abs() < 1e-9, "{d}");
        // Below the bar the left leg is closed to the east by the bar's lower wall's leg.
        let low = Vec2::new(H_CORRIDOR_MM / 2.0, 20.0);
        assert!(
            (cast(&m.walls, low, Vec2::new(1.0, 0.0)).unwrap() - H_CORRIDOR_MM / 2.0).abs() < 1e-9
        );
        // No ray from inside escapes.
        for k in 0..360 {
            assert!(
                cast(
                    &m.walls,
                    m.start.position,
                    Vec2::from_angle(f64::from(k).to_radians())
                )
                .is_some()
            );
        }
        assert_eq!(MazeKind::from_name("alice-h-maze"), Some(MazeKind::H));
        assert_eq!(MazeKind::from_name("cross-maze"), Some(MazeKind::X));
        assert_eq!(MazeKind::from_name("t-maze"), None);
    }
}
