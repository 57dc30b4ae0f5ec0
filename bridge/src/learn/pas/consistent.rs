//! The actions consistent with a percept (section 4 of the paper): only actions that make sense for
//! what the sensors see, plus STOP where a single action is left (so the infra-red avoidance can free a
//! robot that an unsensed obstacle would otherwise freeze), and LEFT and RIGHT in a TRAP.
//!
//! | percept           | consistent actions   |
//! |-------------------|----------------------|
//! | FREE_SPACE        | AHEAD, LEFT, RIGHT   |
//! | WALL_AHEAD        | LEFT, RIGHT          |
//! | CORNER_PORT       | RIGHT, STOP          |
//! | CORNER_STARBOARD  | LEFT, STOP           |
//! | WALL_PORT         | AHEAD, RIGHT         |
//! | WALL_STARBOARD    | AHEAD, LEFT          |
//! | CORRIDOR          | AHEAD, STOP          |
//! | TRAP              | LEFT, RIGHT          |
//!
//! Seventeen (percept, action) pairs in all, so sequences of five such pairs number 17^5 = 1,419,857:
//! the paper's "theoretical maximum number of states" with consistent actions. In our encoding
//! ([`super::sequence`]) that is the number of (state, action) cells of depth-4 keys (four past pairs
//! and the current percept, 17^4 x 8 = 668,168 keys) with the action chosen now.

use tether_emulator::world::holland_maze::{Action, Percept};

/// The consistent actions for `percept`, in index order.
pub fn consistent(percept: Percept) -> &'static [Action] {
    use Action::*;
    match percept {
        Percept::FreeSpace => &[Ahead, Left, Right],
        Percept::WallAhead => &[Left, Right],
        Percept::CornerPort => &[Right, Stop],
        Percept::CornerStarboard => &[Left, Stop],
        Percept::WallPort => &[Ahead, Right],
        Percept::WallStarboard => &[Ahead, Left],
        Percept::Corridor => &[Ahead, Stop],
        Percept::Trap => &[Left, Right],
    }
}

/// The number of consistent (percept, action) pairs.
pub fn pair_count() -> usize {
    Percept::ALL.iter().map(|p| consistent(*p).len()).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seventeen_pairs_give_the_papers_1_419_857_sequences() {
        assert_eq!(pair_count(), 17);
        assert_eq!(pair_count().pow(5), 1_419_857);
        // No action leads into a sensed wall, and STOP is there only where one move is left.
        for p in Percept::ALL {
            let (left, ahead, right) = p.sensors();
            let acts = consistent(p);
            assert!(!(ahead && acts.contains(&Action::Ahead)), "{p:?}");
            let moves = acts.iter().filter(|a| **a != Action::Stop).count();
            assert_eq!(acts.contains(&Action::Stop), moves == 1, "{p:?}");
            if left && right && !ahead {
                assert_eq!(acts, [Action::Ahead, Action::Stop]);
            }
        }
    }
}
