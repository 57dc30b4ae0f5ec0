//! The paper's perceptions (Table 1): a raw reading becomes one of seven levels; the six front
//! sensors are grouped in pairs (left: ps5, ps6; front: ps7, ps0; right: ps1, ps2), each pair seen
//! through its more active sensor; the back sensors (ps3, ps4) are not used. The three levels pack into
//! one state index `left * 49 + front * 7 + right`, 343 states.

use super::body::SENSORS;

/// Highest reading that is still [`Level::Nowhere`].
pub const NOWHERE_MAX: f64 = 50.0;
/// Upper bounds of the levels below [`Level::Crashed`] (Table 1), in level order.
const UPPER: [f64; 6] = [NOWHERE_MAX, 300.0, 500.0, 1000.0, 2000.0, 3000.0];
/// Number of levels.
pub const LEVELS: usize = 7;
/// Number of states: three groups of [`LEVELS`] each.
pub const STATES: usize = LEVELS * LEVELS * LEVELS;
/// The sensor pairs, in group order left, front, right.
pub const GROUPS: [[usize; 2]; 3] = [[5, 6], [7, 0], [1, 2]];

/// A perception level (Table 1), nearest last.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Level {
    /// 0-50.
    Nowhere,
    /// 51-300.
    Feel,
    /// 301-500.
    VeryFar,
    /// 501-1000.
    Far,
    /// 1001-2000.
    Near,
    /// 2001-3000.
    VeryNear,
    /// 3001-4095.
    Crashed,
}

impl Level {
    /// Every level, in order.
    pub const ALL: [Level; LEVELS] = [
        Level::Nowhere,
        Level::Feel,
        Level::VeryFar,
        Level::Far,
        Level::Near,
        Level::VeryNear,
        Level::Crashed,
    ];

    /// The level of a reading (readings are whole counts; a fraction rounds up into the next band).
    pub fn of(reading: f64) -> Level {
        let band = UPPER.iter().take_while(|&&upper| reading > upper).count();
        Level::ALL[band]
    }

    /// Position in [`Level::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The paper's name (`VERYFAR`).
    pub fn name(self) -> &'static str {
        match self {
            Level::Nowhere => "NOWHERE",
            Level::Feel => "FEEL",
            Level::VeryFar => "VERYFAR",
            Level::Far => "FAR",
            Level::Near => "NEAR",
            Level::VeryNear => "VERYNEAR",
            Level::Crashed => "CRASHED",
        }
    }
}

/// The (left, front, right) levels of eight readings.
pub fn groups(readings: &[f64; SENSORS]) -> [Level; 3] {
    GROUPS.map(|[a, b]| Level::of(readings[a].max(readings[b])))
}

/// The packed state index of eight readings, in `0..STATES`.
pub fn state_of(readings: &[f64; SENSORS]) -> usize {
    let [l, f, r] = groups(readings);
    (l.index() * LEVELS + f.index()) * LEVELS + r.index()
}

/// The (left, front, right) levels a state index packs (the inverse of [`state_of`]'s packing);
/// `None` past [`STATES`].
pub fn unpack(state: usize) -> Option<[Level; 3]> {
    (state < STATES).then(|| {
        [
            Level::ALL[state / (LEVELS * LEVELS)],
            Level::ALL[state / LEVELS % LEVELS],
            Level::ALL[state % LEVELS],
        ]
    })
}
