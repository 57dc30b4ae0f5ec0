//! The pipeline's clock: `CLOCK_MONOTONIC` in nanoseconds, the same in every process of the machine
//! (unlike `std::time::Instant`, whose value cannot cross a process boundary).
use nix::time::{ClockId, clock_gettime};

/// Nanoseconds since an arbitrary boot-time origin, shared by all processes on this machine.
pub fn monotonic_ns() -> u64 {
    // clock_gettime(CLOCK_MONOTONIC) cannot fail on Linux with a valid clock id; should it ever, 0 makes
    // latencies look huge rather than panicking.
    clock_gettime(ClockId::CLOCK_MONOTONIC)
        .map(|t| {
            let secs = u64::try_from(t.tv_sec()).unwrap_or(0);
            let nanos = u64::try_from(t.tv_nsec()).unwrap_or(0);
            secs.saturating_mul(NANOS_PER_SECOND).saturating_add(nanos)
        })
        .unwrap_or(0)
}

/// Nanoseconds in a second.
pub const NANOS_PER_SECOND: u64 = 1_000_000_000;

/// Seconds (as the worlds keep time) to the pipeline's nanoseconds, saturating at 0 and `u64::MAX`.
pub fn seconds_to_ns(seconds: f64) -> u64 {
    let ns = seconds * NANOS_PER_SECOND as f64;
    if ns.is_nan() || ns <= 0.0 {
        0
    } else if ns >= u64::MAX as f64 {
        u64::MAX
    } else {
        ns.round() as u64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seconds_convert_and_saturate() {
        assert_eq!(seconds_to_ns(0.25), 250_000_000);
        assert_eq!(seconds_to_ns(-1.0), 0);
        assert_eq!(seconds_to_ns(f64::NAN), 0);
        assert_eq!(seconds_to_ns(1e30), u64::MAX);
    }

    #[test]
    fn the_monotonic_clock_moves_forward() {
        let a = monotonic_ns();
        let b = monotonic_ns();
        assert!(a > 0 && b >= a);
    }
}
