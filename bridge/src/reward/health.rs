//! How the bridge tells a learner loop (and its user) that the reward stream went stale and came back.
use std::fmt;
use std::time::Duration;

/// Why a reward source has no usable sample for a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum StaleReason {
    /// No process publishes reward samples (the reward process is not running, or crashed).
    PublisherGone,
    /// Samples arrive but the LED was not found in any frame since the step ended.
    LedNotVisible,
    /// The reward process runs but its samples lag: the newest describes the world before the step's end
    /// (the camera's lag is longer than the step, or the camera process is gone).
    Lagging {
        /// `frame_ns` of the newest sample seen, if any.
        newest_frame_ns: Option<u64>,
    },
}

impl fmt::Display for StaleReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::PublisherGone => f.write_str(
                "no reward publisher: is `tether-reward` running? (start both with `tether camera --sim`)",
            ),
            Self::LedNotVisible => {
                f.write_str("the LED is not in the frames: check the threshold, the exposure, the view")
            }
            Self::Lagging { newest_frame_ns: Some(ns) } => write!(
                f,
                "samples lag: the newest describes {ns} ns; is the camera process running, is its lag longer \
                 than the step?"
            ),
            Self::Lagging { newest_frame_ns: None } => f.write_str(
                "no sample yet: is the camera process running (`tether-camera`), is its lag longer than the step?",
            ),
        }
    }
}

/// A change in a reward source's health, in the order they happened.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum HealthEvent {
    /// No usable sample for the step ending at `step_end_ns` within the stale limit: the learner is paused.
    Stale {
        /// The step end being waited for.
        step_end_ns: u64,
        /// Why.
        reason: StaleReason,
    },
    /// A usable sample came after a stale period: the learner goes on.
    Resumed {
        /// The step end that was waited for.
        step_end_ns: u64,
        /// How long the learner was paused.
        paused: Duration,
    },
}
