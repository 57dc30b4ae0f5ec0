//! The training arena: a 1000 x 600 mm walled box (the paper's Figure 5a, 100 x 60 cm).
//!
//! Figure 5a's picture is not in the text; what is assumed: the outer walls and one rectangular block
//! of 200 x 100 mm in the middle, so that the robot meets corners and a free-standing obstacle and a
//! straight line across the box always ends at a wall.

use crate::world::alice::geometry::{Segment, Vec2, clearance, outline};

/// Width of the training arena (x), mm.
pub const TRAINING_WIDTH_MM: f64 = 1000.0;
/// Depth of the training arena (y), mm.
pub const TRAINING_DEPTH_MM: f64 = 600.0;
/// The central block's size (x, y), mm.
const BLOCK_MM: (f64, f64) = (200.0, 100.0);

/// Walls the robot moves among.
#[derive(Debug, Clone, PartialEq)]
pub struct Arena {
    /// Every wall segment.
    pub walls: Vec<Segment>,
    /// Width (x), mm: the box spans `0..width`.
    pub width: f64,
    /// Depth (y), mm: the box spans `0..depth`.
    pub depth: f64,
    /// A solid block inside the box (lower-left and upper-right corners), if any: no robot starts in it.
    pub block: Option<(Vec2, Vec2)>,
}

impl Arena {
    /// The 100 x 60 cm training arena.
    pub fn training() -> Self {
        let (w, d) = (TRAINING_WIDTH_MM, TRAINING_DEPTH_MM);
        let mut walls = outline(&[
            Vec2::new(0.0, 0.0),
            Vec2::new(w, 0.0),
            Vec2::new(w, d),
            Vec2::new(0.0, d),
        ]);
        let (bx, by) = ((w - BLOCK_MM.0) / 2.0, (d - BLOCK_MM.1) / 2.0);
        walls.extend(outline(&[
            Vec2::new(bx, by),
            Vec2::new(bx + BLOCK_MM.0, by),
            Vec2::new(bx + BLOCK_MM.0, by + BLOCK_MM.1),
            Vec2::new(bx, by + BLOCK_MM.1),
        ]));
        let block = Some((
            Vec2::new(bx, by),
            Vec2::new(bx + BLOCK_MM.0, by + BLOCK_MM.1),
        ));
        Self {
            walls,
            width: w,
            depth: d,
            block,
        }
    }

    /// An empty box of `width` x `depth` mm (for tests and other arenas).
    pub fn open_box(width: f64, depth: f64) -> Self {
        let walls = outline(&[
            Vec2::new(0.0, 0.0),
            Vec2::new(width, 0.0),
            Vec2::new(width, depth),
            Vec2::new(0.0, depth),
        ]);
        Self {
            walls,
            width,
            depth,
            block: None,
        }
    }

    /// Whether `p` is inside the outer box and at least `margin` from every wall and not inside the block.
    pub fn is_free(&self, p: Vec2, margin: f64) -> bool {
        let inside = p.x > 0.0 && p.x < self.width && p.y > 0.0 && p.y < self.depth;
        inside && clearance(&self.walls, p) >= margin && !self.in_block(p)
    }

    /// Whether `p` lies inside the solid block.
    fn in_block(&self, p: Vec2) -> bool {
        self.block
            .is_some_and(|(lo, hi)| p.x > lo.x && p.x < hi.x && p.y > lo.y && p.y < hi.y)
    }
}
