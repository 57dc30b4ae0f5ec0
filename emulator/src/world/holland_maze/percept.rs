//! FRANK III's eight primitive percepts (three range sensors: left, ahead, right; wall near or not) and
//! its four sustained actions, in the paper's order, which is also their index order on the wire of
//! [`crate::world::Env`] (`Observation::Discrete(percept)`, actions `0..4`).

use serde::{Deserialize, Serialize};

/// A percept: which of the three front range sensors (port = left, ahead, starboard = right) see a
/// reflective surface near. The paper names eight and lists them in this order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum Percept {
    /// Nothing near on any side.
    FreeSpace = 0,
    /// Only ahead.
    WallAhead = 1,
    /// Ahead and left.
    CornerPort = 2,
    /// Ahead and right.
    CornerStarboard = 3,
    /// Only left.
    WallPort = 4,
    /// Only right.
    WallStarboard = 5,
    /// Left and right, clear ahead.
    Corridor = 6,
    /// Ahead, left and right.
    Trap = 7,
}

/// Number of percepts.
pub const PERCEPTS: usize = 8;

impl Percept {
    /// All percepts in index order.
    pub const ALL: [Percept; PERCEPTS] = [
        Percept::FreeSpace,
        Percept::WallAhead,
        Percept::CornerPort,
        Percept::CornerStarboard,
        Percept::WallPort,
        Percept::WallStarboard,
        Percept::Corridor,
        Percept::Trap,
    ];

    /// The percept of three wall-near readings.
    pub fn from_sensors(left: bool, ahead: bool, right: bool) -> Self {
        match (left, ahead, right) {
            (false, false, false) => Percept::FreeSpace,
            (false, true, false) => Percept::WallAhead,
            (true, true, false) => Percept::CornerPort,
            (false, true, true) => Percept::CornerStarboard,
            (true, false, false) => Percept::WallPort,
            (false, false, true) => Percept::WallStarboard,
            (true, false, true) => Percept::Corridor,
            (true, true, true) => Percept::Trap,
        }
    }

    /// The three readings (left, ahead, right) this percept stands for.
    pub fn sensors(self) -> (bool, bool, bool) {
        match self {
            Percept::FreeSpace => (false, false, false),
            Percept::WallAhead => (false, true, false),
            Percept::CornerPort => (true, true, false),
            Percept::CornerStarboard => (false, true, true),
            Percept::WallPort => (true, false, false),
            Percept::WallStarboard => (false, false, true),
            Percept::Corridor => (true, false, true),
            Percept::Trap => (true, true, true),
        }
    }

    /// The index (`0..PERCEPTS`).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The percept of an index, if it is one.
    pub fn from_index(index: usize) -> Option<Self> {
        Self::ALL.get(index).copied()
    }
}

/// A sustained action: the robot keeps doing it until the percept changes or a time-out passes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum Action {
    /// Both tracks forward.
    Ahead = 0,
    /// Turn on the spot to the left (left track back, right forward).
    Left = 1,
    /// Turn on the spot to the right.
    Right = 2,
    /// Zero speed.
    Stop = 3,
}

/// Number of actions.
pub const ACTIONS: usize = 4;

impl Action {
    /// All actions in index order.
    pub const ALL: [Action; ACTIONS] = [Action::Ahead, Action::Left, Action::Right, Action::Stop];

    /// The index (`0..ACTIONS`).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The action of an index, if it is one.
    pub fn from_index(index: usize) -> Option<Self> {
        Self::ALL.get(index).copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sensors_and_percepts_are_one_to_one_in_the_papers_order() {
        for (i, p) in Percept::ALL.iter().enumerate() {
            assert_eq!(p.index(), i);
            assert_eq!(Percept::from_index(i), Some(*p));
            let (l, a, r) = p.sensors();
            assert_eq!(Percept::from_sensors(l, a, r), *p);
        }
        assert_eq!(Percept::from_index(PERCEPTS), None);
        assert_eq!(Action::from_index(ACTIONS), None);
        assert_eq!(Percept::from_sensors(true, false, true), Percept::Corridor);
    }
}
