//! The shortest route in steps (learner decisions) from S to P, by breadth-first search over poses with
//! the robot's own sustained actions: the yardstick for "steps to the goal".

use super::HollandMaze;
use super::map::{Cell, Heading, Maze, Pose};
use super::percept::Action;
use std::collections::{HashMap, VecDeque};

/// The fewest steps from S facing `heading` to P, never entering a negative site; None if P cannot be
/// reached. `timeout_ticks` as in [`super::MazeConfig`].
pub fn shortest_steps(maze: &Maze, heading: Heading, timeout_ticks: u32) -> Option<usize> {
    let (col, row) = maze.start();
    let start = Pose { col, row, heading };
    let mut seen: HashMap<Pose, usize> = HashMap::from([(start, 0)]);
    let mut queue = VecDeque::from([start]);
    while let Some(pose) = queue.pop_front() {
        let steps = seen[&pose];
        match maze.at(pose) {
            Cell::Positive => return Some(steps),
            Cell::Negative => continue,
            Cell::Wall | Cell::Open | Cell::Start => {}
        }
        for action in Action::ALL {
            let next = HollandMaze::sustain(maze, pose, action, timeout_ticks);
            if let std::collections::hash_map::Entry::Vacant(e) = seen.entry(next) {
                e.insert(steps + 1);
                queue.push_back(next);
            }
        }
    }
    None
}
