//! Exploration parameters that change with the step count (epsilon, temperature).

use serde::{Deserialize, Serialize};

/// A value as a function of the number of steps taken.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Schedule {
    /// Always `value`.
    Constant {
        /// The value.
        value: f64,
    },
    /// From `start` to `end` in a straight line over `steps`, then `end`.
    Linear {
        /// Value at step 0.
        start: f64,
        /// Value from `steps` on.
        end: f64,
        /// Steps of the ramp.
        steps: u64,
    },
    /// `start * rate^step`, never below `end`.
    Exponential {
        /// Value at step 0.
        start: f64,
        /// Floor.
        end: f64,
        /// Factor per step (0 < rate <= 1).
        rate: f64,
    },
}

impl Schedule {
    /// The value after `step` steps.
    pub fn at(&self, step: u64) -> f64 {
        match *self {
            Schedule::Constant { value } => value,
            Schedule::Linear { start, end, steps } => {
                if steps == 0 || step >= steps {
                    end
                } else {
                    start + (end - start) * step as f64 / steps as f64
                }
            }
            Schedule::Exponential { start, end, rate } => (start * rate.powf(step as f64)).max(end),
        }
    }

    /// The smallest and largest value the schedule takes (to validate it once).
    pub fn range(&self) -> (f64, f64) {
        match *self {
            Schedule::Constant { value } => (value, value),
            Schedule::Linear { start, end, .. } | Schedule::Exponential { start, end, .. } => {
                (start.min(end), start.max(end))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Schedule;

    #[test]
    fn schedules_ramp_and_floor() {
        let lin = Schedule::Linear { start: 1.0, end: 0.1, steps: 10 };
        assert_eq!(lin.at(0), 1.0);
        assert!((lin.at(5) - 0.55).abs() < 1e-12);
        assert_eq!(lin.at(99), 0.1);
        let exp = Schedule::Exponential { start: 1.0, end: 0.05, rate: 0.5 };
        assert_eq!(exp.at(1), 0.5);
        assert_eq!(exp.at(100), 0.05);
    }
}
