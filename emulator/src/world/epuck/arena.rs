//! The arenas: the training arena, a 1000 x 600 mm walled box (the paper's Figure 5a, 100 x 60 cm), and
//! the "more complex" test arena of 1100 x 1000 mm (Figure 5b, 110 x 100 cm).
//!
//! The figures' pictures are not in the text; what is assumed: for training, the outer walls and one
//! rectangular block of 200 x 100 mm in the middle, so that the robot meets corners and a free-standing
//! obstacle and a straight line across the box always ends at a wall; for the test, the outer walls, two
//! blocks and a 20 mm thick wall jutting out of the left side, so that it also meets a corridor, a
//! dead end's corners and obstacles of other proportions than it was trained among.

use crate::world::alice::geometry::{Segment, Vec2, clearance, outline};

/// Width of the training arena (x), mm.
pub const TRAINING_WIDTH_MM: f64 = 1000.0;
/// Depth of the training arena (y), mm.
pub const TRAINING_DEPTH_MM: f64 = 600.0;
/// The central block's size (x, y), mm.
const BLOCK_MM: (f64, f64) = (200.0, 100.0);
/// Width of the test arena (x), mm.
pub const TEST_WIDTH_MM: f64 = 1100.0;
/// Depth of the test arena (y), mm.
pub const TEST_DEPTH_MM: f64 = 1000.0;
/// The test arena's solid parts (lower-left and upper-right corners, mm): two blocks and a thin wall
/// from the left side.
const TEST_BLOCKS: [((f64, f64), (f64, f64)); 3] = [
    ((250.0, 250.0), (450.0, 350.0)),
    ((700.0, 500.0), (800.0, 800.0)),
    ((0.0, 650.0), (400.0, 670.0)),
];

/// Walls the robot moves among.
#[derive(Debug, Clone, PartialEq)]
pub struct Arena {
    /// Every wall segment.
    pub walls: Vec<Segment>,
    /// Width (x), mm: the box spans `0..width`.
    pub width: f64,
    /// Depth (y), mm: the box spans `0..depth`.
    pub depth: f64,
    /// Solid blocks inside the box (lower-left and upper-right corners): no robot starts in one.
    pub blocks: Vec<(Vec2, Vec2)>,
}

/// The outline of the rectangle from `lo` to `hi`.
fn rectangle(lo: Vec2, hi: Vec2) -> Vec<Segment> {
    outline(&[lo, Vec2::new(hi.x, lo.y), hi, Vec2::new(lo.x, hi.y)])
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
        let blocks = vec![(
            Vec2::new(bx, by),
            Vec2::new(bx + BLOCK_MM.0, by + BLOCK_MM.1),
        )];
        Self {
            walls,
            width: w,
            depth: d,
            blocks,
        }
    }

    /// The 110 x 100 cm test arena.
    pub fn test() -> Self {
        let mut arena = Self::open_box(TEST_WIDTH_MM, TEST_DEPTH_MM);
        for ((x0, y0), (x1, y1)) in TEST_BLOCKS {
            let (lo, hi) = (Vec2::new(x0, y0), Vec2::new(x1, y1));
            arena.walls.extend(rectangle(lo, hi));
            arena.blocks.push((lo, hi));
        }
        arena
    }

    /// The arena called `name`: `training` or `test`.
    pub fn by_name(name: &str) -> Option<Self> {
        match name {
            "training" => Some(Self::training()),
            "test" => Some(Self::test()),
            _ => None,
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
            blocks: Vec::new(),
        }
    }

    /// Whether `p` is inside the outer box and at least `margin` from every wall and not inside a block.
    pub fn is_free(&self, p: Vec2, margin: f64) -> bool {
        let inside = p.x > 0.0 && p.x < self.width && p.y > 0.0 && p.y < self.depth;
        inside && clearance(&self.walls, p) >= margin && !self.in_block(p)
    }

    /// Whether `p` lies inside a solid block.
    fn in_block(&self, p: Vec2) -> bool {
        self.blocks
            .iter()
            .any(|(lo, hi)| p.x > lo.x && p.x < hi.x && p.y > lo.y && p.y < hi.y)
    }
}
