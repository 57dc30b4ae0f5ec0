//! An ASCII picture of a maze and the path a robot took in it, for a terminal (`tether world`) or a
//! test failure message.

use super::geometry::Vec2;
use super::maze::Maze;

/// Wall character.
const WALL: char = '#';
/// Path character.
const PATH: char = '.';
/// Start character.
const START: char = 'S';
/// The robot's last position.
const ROBOT: char = '@';
/// Rows per column on a terminal: characters are about twice as tall as wide.
const ASPECT: f64 = 2.0;

/// The maze and `path` drawn `columns` characters wide (at least 8), north up.
pub fn render(maze: &Maze, path: &[Vec2], columns: usize) -> String {
    let columns = columns.max(8);
    let (lo, hi) = maze.bounds();
    let width = (hi.x - lo.x).max(1.0);
    let height = (hi.y - lo.y).max(1.0);
    let mm_per_col = width / (columns - 1) as f64;
    let rows = ((height / (mm_per_col * ASPECT)).round() as usize + 1).max(2);
    let mut grid = vec![vec![' '; columns]; rows];
    let cell = |p: Vec2| -> Option<(usize, usize)> {
        let c = ((p.x - lo.x) / mm_per_col).round();
        let r = ((hi.y - p.y) / (mm_per_col * ASPECT)).round();
        (c >= 0.0 && r >= 0.0 && (c as usize) < columns && (r as usize) < rows)
            .then_some((r as usize, c as usize))
    };
    for p in path {
        if let Some((r, c)) = cell(*p) {
            grid[r][c] = PATH;
        }
    }
    for w in &maze.walls {
        let steps = (w.b.minus(w.a).length() / (mm_per_col / 2.0))
            .ceil()
            .max(1.0) as usize;
        for k in 0..=steps {
            let p = w.a.plus(w.b.minus(w.a).scale(k as f64 / steps as f64));
            if let Some((r, c)) = cell(p) {
                grid[r][c] = WALL;
            }
        }
    }
    if let Some((r, c)) = cell(maze.start.position) {
        grid[r][c] = START;
    }
    if let Some((r, c)) = path.last().and_then(|p| cell(*p)) {
        grid[r][c] = ROBOT;
    }
    let mut out = String::with_capacity(rows * (columns + 1));
    for row in grid {
        out.push_str(row.iter().collect::<String>().trim_end());
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::alice::maze::MazeKind;

    #[test]
    fn the_picture_shows_walls_the_start_and_the_path() {
        let maze = Maze::new(MazeKind::X);
        let path = [
            maze.start.position,
            Vec2::new(0.0, 50.0),
            Vec2::new(0.0, 100.0),
        ];
        let text = render(&maze, &path, 41);
        assert!(
            text.contains(WALL)
                && text.contains(START)
                && text.contains(ROBOT)
                && text.contains(PATH)
        );
        assert!(text.lines().all(|l| l.chars().count() <= 41));
        // The cross is as tall as wide: 41 columns of 10 mm, rows of 20 mm.
        assert_eq!(text.lines().count(), 21);
    }
}
