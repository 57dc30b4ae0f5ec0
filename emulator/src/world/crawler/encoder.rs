//! The trailing wheel's incremental encoder: 600 pulses per revolution on two channels in quadrature.
//!
//! Channel A leads B when the robot moves forward, so the Gray sequence of (A, B) runs
//! 00 -> 10 -> 11 -> 01 -> 00 forward and backward the other way: four quarter steps a pulse, 2,400 a
//! revolution. firmware/io-server's encoder.c counts every change of A on INT0 (1,200 counts a
//! revolution); its quadrature build (crawler-q) takes the direction from B at that moment: forward when
//! A and B differ just after the change.

/// Pulses per revolution of each channel (the paper's encoders).
pub const PULSES_PER_REV: u32 = 600;
/// Quarter steps (edges of A and B together) per revolution.
pub const QUARTERS_PER_REV: i64 = 4 * PULSES_PER_REV as i64;
/// Counts per revolution as encoder.c counts them (every edge of A).
pub const COUNTS_PER_REV: i64 = 2 * PULSES_PER_REV as i64;
/// Radius of the trailing wheel, m.
pub const WHEEL_RADIUS_M: f64 = 0.02;

/// Channel levels (A, B) for a quarter-step position.
pub fn levels(quarter: i64) -> (bool, bool) {
    match quarter.rem_euclid(4) {
        0 => (false, false),
        1 => (true, false),
        2 => (true, true),
        _ => (false, true),
    }
}

/// Quarter-step position of the wheel after rolling `wheel_m` metres.
pub fn quarter_of(wheel_m: f64) -> i64 {
    let revs = wheel_m / (std::f64::consts::TAU * WHEEL_RADIUS_M);
    (revs * QUARTERS_PER_REV as f64).floor() as i64
}

/// Counts encoder.c's quadrature build has after the wheel went from quarter 0 to `quarter` one step at
/// a time: one per change of A, signed by the direction.
pub fn counts_of(quarter: i64) -> i64 {
    // A changes on the steps into quarters 1 and 3 of each cycle of four (0 -> 1, 2 -> 3 forward).
    (quarter + 1).div_euclid(2)
}

/// An encoder whose outputs follow the wheel one quarter step at a time, so that no edge is lost even
/// when the wheel turns more than a step between two looks (the wired front emits at most one step a
/// tick and catches up over the next ticks).
#[derive(Debug, Clone, Default)]
pub struct Quadrature {
    /// Position the outputs show.
    shown: i64,
    /// Position of the wheel.
    wheel: i64,
}

impl Quadrature {
    /// The wheel's new position (from [`quarter_of`]).
    pub fn set_wheel(&mut self, quarter: i64) {
        self.wheel = quarter;
    }

    /// Move the outputs one quarter step towards the wheel; the new levels if they changed.
    pub fn advance(&mut self) -> Option<(bool, bool)> {
        if self.shown == self.wheel {
            return None;
        }
        self.shown += (self.wheel - self.shown).signum();
        Some(levels(self.shown))
    }

    /// The levels shown now.
    pub fn shown_levels(&self) -> (bool, bool) {
        levels(self.shown)
    }

    /// Quarter steps not yet shown.
    pub fn lag(&self) -> i64 {
        self.wheel - self.shown
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forward_is_a_leading_b_and_a_revolution_is_2400_quarters() {
        let seq: Vec<_> = (0..5).map(levels).collect();
        assert_eq!(seq, vec![(false, false), (true, false), (true, true), (false, true), (false, false)]);
        let rev = std::f64::consts::TAU * WHEEL_RADIUS_M;
        assert_eq!(quarter_of(rev * 1.000_001), QUARTERS_PER_REV);
        assert_eq!(counts_of(QUARTERS_PER_REV), COUNTS_PER_REV);
        assert_eq!(counts_of(-4), -2);
    }

    #[test]
    fn the_outputs_catch_up_one_step_at_a_time() {
        let mut q = Quadrature::default();
        q.set_wheel(3);
        assert_eq!(q.advance(), Some((true, false)));
        assert_eq!(q.advance(), Some((true, true)));
        assert_eq!(q.advance(), Some((false, true)));
        assert_eq!(q.advance(), None);
        q.set_wheel(1);
        assert_eq!(q.advance(), Some((true, true)));
        assert_eq!(q.lag(), -1);
    }
}
