//! Plane geometry for the mazes: points, wall segments, rays against segments, and the distance from a
//! point to a segment (for the robot's round body touching a wall). Millimetres throughout.

/// A point or a vector in the maze's plane, in millimetres (x east, y north).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vec2 {
    /// East.
    pub x: f64,
    /// North.
    pub y: f64,
}

impl Vec2 {
    /// A point from its coordinates.
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    /// The unit vector at `angle` radians counter-clockwise from east.
    pub fn from_angle(angle: f64) -> Self {
        Self::new(angle.cos(), angle.sin())
    }

    /// `self + other`.
    pub fn plus(self, other: Vec2) -> Vec2 {
        Vec2::new(self.x + other.x, self.y + other.y)
    }

    /// `self - other`.
    pub fn minus(self, other: Vec2) -> Vec2 {
        Vec2::new(self.x - other.x, self.y - other.y)
    }

    /// `self * k`.
    pub fn scale(self, k: f64) -> Vec2 {
        Vec2::new(self.x * k, self.y * k)
    }

    /// Dot product.
    pub fn dot(self, other: Vec2) -> f64 {
        self.x * other.x + self.y * other.y
    }

    /// The z component of the cross product (positive when `other` is counter-clockwise of `self`).
    pub fn cross(self, other: Vec2) -> f64 {
        self.x * other.y - self.y * other.x
    }

    /// Length.
    pub fn length(self) -> f64 {
        self.x.hypot(self.y)
    }
}

/// A straight wall from `a` to `b`; walls have no thickness (the robot's radius keeps it off them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// One end.
    pub a: Vec2,
    /// The other end.
    pub b: Vec2,
}

/// Below this a ray is taken as parallel to a wall (no hit): far smaller than any length the mazes use.
const PARALLEL_EPSILON: f64 = 1e-12;

impl Segment {
    /// A wall between two points.
    pub const fn new(a: Vec2, b: Vec2) -> Self {
        Self { a, b }
    }

    /// Distance along the ray from `origin` in unit direction `dir` to this wall, if the ray meets it
    /// at or ahead of its origin.
    pub fn ray_hit(&self, origin: Vec2, dir: Vec2) -> Option<f64> {
        let edge = self.b.minus(self.a);
        let denom = dir.cross(edge);
        if denom.abs() < PARALLEL_EPSILON {
            return None;
        }
        let to_a = self.a.minus(origin);
        // origin + t * dir = a + u * edge, solved for t (along the ray) and u (along the wall).
        let t = to_a.cross(edge) / denom;
        let u = to_a.cross(dir) / denom;
        (t >= 0.0 && (0.0..=1.0).contains(&u)).then_some(t)
    }

    /// The shortest distance from `p` to any point of this wall.
    pub fn distance_to(&self, p: Vec2) -> f64 {
        let edge = self.b.minus(self.a);
        let len2 = edge.dot(edge);
        let t = if len2 > 0.0 {
            (p.minus(self.a).dot(edge) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        p.minus(self.a.plus(edge.scale(t))).length()
    }
}

/// The nearest wall hit by a ray, as a distance (`None` if the ray leaves every wall behind).
pub fn cast(walls: &[Segment], origin: Vec2, dir: Vec2) -> Option<f64> {
    walls
        .iter()
        .filter_map(|w| w.ray_hit(origin, dir))
        .min_by(f64::total_cmp)
}

/// The shortest distance from `p` to any wall (infinite with no walls).
pub fn clearance(walls: &[Segment], p: Vec2) -> f64 {
    walls
        .iter()
        .map(|w| w.distance_to(p))
        .fold(f64::INFINITY, f64::min)
}

/// The closed outline through `corners`, as walls (the last corner joins the first).
pub fn outline(corners: &[Vec2]) -> Vec<Segment> {
    corners
        .iter()
        .zip(corners.iter().cycle().skip(1))
        .map(|(&a, &b)| Segment::new(a, b))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const EPS: f64 = 1e-9;

    #[test]
    fn a_ray_meets_a_wall_where_it_crosses_and_misses_beside_or_behind() {
        let wall = Segment::new(Vec2::new(10.0, -5.0), Vec2::new(10.0, 5.0));
        let east = Vec2::new(1.0, 0.0);
        assert!((wall.ray_hit(Vec2::new(0.0, 0.0), east).unwrap() - 10.0).abs() < EPS);
        // At 45 degrees from (0, 0) the ray crosses x = 10 at y = 10: past the wall's end.
        assert_eq!(
            wall.ray_hit(
                Vec2::new(0.0, 0.0),
                Vec2::from_angle(std::f64::consts::FRAC_PI_4)
            ),
            None
        );
        // From (0, 1) at 0.3 rad it crosses x = 10 at y = 1 + 10 tan 0.3, inside the wall.
        let d = wall
            .ray_hit(Vec2::new(0.0, 1.0), Vec2::from_angle(0.3))
            .unwrap();
        assert!((d - 10.0 / 0.3f64.cos()).abs() < EPS);
        // Behind the origin, and parallel to the wall: no hit.
        assert_eq!(wall.ray_hit(Vec2::new(20.0, 0.0), east), None);
        assert_eq!(wall.ray_hit(Vec2::new(0.0, 0.0), Vec2::new(0.0, 1.0)), None);
    }

    #[test]
    fn cast_takes_the_nearest_wall_and_a_box_surrounds_its_centre() {
        let walls = outline(&[
            Vec2::new(0.0, 0.0),
            Vec2::new(100.0, 0.0),
            Vec2::new(100.0, 50.0),
            Vec2::new(0.0, 50.0),
        ]);
        assert_eq!(walls.len(), 4);
        let centre = Vec2::new(30.0, 20.0);
        assert!((cast(&walls, centre, Vec2::new(1.0, 0.0)).unwrap() - 70.0).abs() < EPS);
        assert!((cast(&walls, centre, Vec2::new(-1.0, 0.0)).unwrap() - 30.0).abs() < EPS);
        assert!((cast(&walls, centre, Vec2::new(0.0, 1.0)).unwrap() - 30.0).abs() < EPS);
        assert!((cast(&walls, centre, Vec2::new(0.0, -1.0)).unwrap() - 20.0).abs() < EPS);
        for k in 0..64 {
            assert!(
                cast(&walls, centre, Vec2::from_angle(f64::from(k) * 0.1)).is_some(),
                "ray {k} escaped"
            );
        }
        assert!((clearance(&walls, centre) - 20.0).abs() < EPS);
        // Past a wall's end the nearest point is the end itself.
        let wall = Segment::new(Vec2::new(0.0, 0.0), Vec2::new(10.0, 0.0));
        assert!((wall.distance_to(Vec2::new(13.0, 4.0)) - 5.0).abs() < EPS);
    }
}
