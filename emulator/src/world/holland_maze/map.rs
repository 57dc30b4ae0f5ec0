//! The maze as a grid of cells, and Holland & Snaith's maze 1 drawn on it.
//!
//! The paper's figure of maze 1 is not in the text we have, so the layout is ours, built from what the
//! text says of it: a start S, two sites of negative reward N1 and N2 and one of positive reward P, alleys
//! too narrow to turn in that force the robot to choice points, and "in theory ... a minimum of eight
//! steps, only two of which would involve any choice". We read the two choices as two T-junctions, each
//! with a negative site at the end of its wrong arm; the two junctions ask for opposite turns, which is
//! what makes one percept (`WALL_AHEAD`) ambiguous without the sequence memory the paper adds:
//!
//! ```text
//!   ##########      P  positive site          the robot's route, from S facing north:
//!   #P...+..2#      1  N1 (negative)           up the alley to the first T (wall ahead),
//!   #####.####      2  N2 (negative)           right, along to the corner, left, up to the
//!   #####.####      S  start                   second T (wall ahead), left, along to P
//!   #1..+.####      +  the two T-junctions     (the wrong turns end at N1 and N2)
//!   ####.#####      #  wall
//!   ####.#####
//!   ####S#####
//!   ##########
//! ```
//!
//! One cell is one robot width; walls are whole cells, and the outside of the map counts as wall.

use super::percept::Percept;
use crate::world::EnvError;

/// Maze 1, row by row (north at the top).
pub const MAZE_1: [&str; 9] = [
    "##########",
    "#P...+..2#",
    "#####.####",
    "#####.####",
    "#1..+.####",
    "####.#####",
    "####.#####",
    "####S#####",
    "##########",
];

/// What a cell is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cell {
    /// A wall (the sensors see it near from the next cell).
    Wall,
    /// Open floor.
    Open,
    /// The start (open floor).
    Start,
    /// A site of negative reward (N1, N2); entering it is a reinforcement.
    Negative,
    /// The site of positive reward (P); entering it ends the trial.
    Positive,
}

/// A heading on the grid, clockwise from north.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Heading {
    /// Up the map.
    North = 0,
    /// Right.
    East = 1,
    /// Down.
    South = 2,
    /// Left.
    West = 3,
}

impl Heading {
    /// All four, clockwise from north.
    pub const ALL: [Heading; 4] = [Heading::North, Heading::East, Heading::South, Heading::West];

    /// A quarter turn to the left.
    pub fn left(self) -> Self {
        Self::ALL[(self as usize + 3) % 4]
    }

    /// A quarter turn to the right.
    pub fn right(self) -> Self {
        Self::ALL[(self as usize + 1) % 4]
    }

    /// The (column, row) step of one cell this way.
    fn delta(self) -> (isize, isize) {
        match self {
            Heading::North => (0, -1),
            Heading::East => (1, 0),
            Heading::South => (0, 1),
            Heading::West => (-1, 0),
        }
    }
}

/// Where the robot is and which way it faces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Pose {
    /// Column (0 at the west edge).
    pub col: usize,
    /// Row (0 at the north edge).
    pub row: usize,
    /// Facing.
    pub heading: Heading,
}

/// A maze: a rectangle of cells with one start.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Maze {
    cells: Vec<Vec<Cell>>,
    start: (usize, usize),
}

/// The largest map side accepted, so a bad map cannot allocate without bound.
pub const MAX_SIDE: usize = 256;

const NAME: &str = "holland-maze";

impl Maze {
    /// Maze 1 (see the module docs).
    pub fn maze_1() -> Self {
        // MAZE_1 is a constant checked by a test; parsing it cannot fail.
        match Self::parse(&MAZE_1) {
            Ok(maze) => maze,
            Err(_) => unreachable!("MAZE_1 is a valid map (tested)"),
        }
    }

    /// A maze from rows of `#` (wall), `.` or `+` (open), `S` (start, exactly one), `1` / `2` / `N`
    /// (negative sites) and `P` (positive sites).
    pub fn parse(rows: &[&str]) -> Result<Self, EnvError> {
        let bad = |reason: String| EnvError::BadConfig { env: NAME, reason };
        if rows.is_empty() || rows.len() > MAX_SIDE {
            return Err(bad(format!(
                "a map has 1..={MAX_SIDE} rows, this one {}",
                rows.len()
            )));
        }
        let mut cells = Vec::with_capacity(rows.len());
        let mut start = None;
        for (r, line) in rows.iter().enumerate() {
            if line.len() > MAX_SIDE {
                return Err(bad(format!("row {r} is longer than {MAX_SIDE} cells")));
            }
            let mut row = Vec::with_capacity(line.len());
            for (c, ch) in line.chars().enumerate() {
                row.push(match ch {
                    '#' => Cell::Wall,
                    '.' | '+' => Cell::Open,
                    'S' => {
                        if start.replace((c, r)).is_some() {
                            return Err(bad(
                                "a map has exactly one start S; this one has more".into()
                            ));
                        }
                        Cell::Start
                    }
                    '1' | '2' | 'N' => Cell::Negative,
                    'P' => Cell::Positive,
                    other => {
                        return Err(bad(format!("unknown map character {other:?} in row {r}")));
                    }
                });
            }
            cells.push(row);
        }
        let Some(start) = start else {
            return Err(bad("the map has no start S".into()));
        };
        Ok(Self { cells, start })
    }

    /// The start cell (column, row).
    pub fn start(&self) -> (usize, usize) {
        self.start
    }

    /// The cell at (column, row); outside the map is wall.
    pub fn cell(&self, col: isize, row: isize) -> Cell {
        if col < 0 || row < 0 {
            return Cell::Wall;
        }
        self.cells
            .get(row as usize)
            .and_then(|r| r.get(col as usize))
            .copied()
            .unwrap_or(Cell::Wall)
    }

    /// The cell under a pose.
    pub fn at(&self, pose: Pose) -> Cell {
        self.cell(pose.col as isize, pose.row as isize)
    }

    /// Is the next cell from `pose` towards `heading` a wall?
    fn wall(&self, pose: Pose, heading: Heading) -> bool {
        let (dc, dr) = heading.delta();
        self.cell(pose.col as isize + dc, pose.row as isize + dr) == Cell::Wall
    }

    /// What the three range sensors make of a pose (a wall in the next cell is near).
    pub fn percept(&self, pose: Pose) -> Percept {
        let h = pose.heading;
        Percept::from_sensors(
            self.wall(pose, h.left()),
            self.wall(pose, h),
            self.wall(pose, h.right()),
        )
    }

    /// The pose one cell ahead, or None if a wall is in the way.
    pub fn ahead(&self, pose: Pose) -> Option<Pose> {
        if self.wall(pose, pose.heading) {
            return None;
        }
        let (dc, dr) = pose.heading.delta();
        // Not a wall, so inside the map: the coordinates stay non-negative.
        Some(Pose {
            col: (pose.col as isize + dc) as usize,
            row: (pose.row as isize + dr) as usize,
            heading: pose.heading,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maze_1_parses_and_bad_maps_are_errors() {
        let m = Maze::maze_1();
        assert_eq!(m.start(), (4, 7));
        assert_eq!(m.cell(1, 1), Cell::Positive);
        assert_eq!(m.cell(8, 1), Cell::Negative);
        assert_eq!(m.cell(1, 4), Cell::Negative);
        assert_eq!(m.cell(-1, 0), Cell::Wall);
        assert_eq!(m.cell(100, 100), Cell::Wall);
        assert!(Maze::parse(&[]).is_err());
        assert!(Maze::parse(&["#.#"]).is_err(), "no start");
        assert!(Maze::parse(&["SS"]).is_err(), "two starts");
        assert!(Maze::parse(&["S?"]).is_err(), "unknown character");
        let long = "S".to_string() + &".".repeat(MAX_SIDE);
        assert!(Maze::parse(&[long.as_str()]).is_err());
    }

    #[test]
    fn percepts_at_the_start_and_the_junctions() {
        let m = Maze::maze_1();
        let pose = |col, row, heading| Pose { col, row, heading };
        assert_eq!(m.percept(pose(4, 7, Heading::North)), Percept::Corridor);
        assert_eq!(m.percept(pose(4, 7, Heading::South)), Percept::Trap);
        assert_eq!(
            m.percept(pose(4, 7, Heading::East)),
            Percept::CornerStarboard
        );
        assert_eq!(m.percept(pose(4, 7, Heading::West)), Percept::CornerPort);
        // Both T-junctions look the same from their approach: the ambiguity PAS states resolve.
        assert_eq!(m.percept(pose(4, 4, Heading::North)), Percept::WallAhead);
        assert_eq!(m.percept(pose(5, 1, Heading::North)), Percept::WallAhead);
        assert_eq!(m.ahead(pose(4, 4, Heading::North)), None);
        assert_eq!(
            m.ahead(pose(4, 4, Heading::East)),
            Some(pose(5, 4, Heading::East))
        );
    }
}
