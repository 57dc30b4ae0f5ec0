//! How a session brings a device back after it went away (a cable pulled, a board reset by a
//! brown-out, a Bluetooth link dropped): reopen the same path with a doubling wait between tries,
//! for a bounded time. Both the tether-protocol session and the Firmata session use it.

use super::{Link, LinkError};
use std::time::Duration;

/// When and for how long a session reopens its link.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Reconnect {
    /// Whether to reopen the link at all when the device goes away.
    pub enabled: bool,
    /// How long reopening tries before the session gives up on the device.
    pub timeout: Duration,
    /// First wait between reopen attempts; it doubles up to `max_backoff`.
    pub backoff: Duration,
    /// Longest wait between reopen attempts.
    pub max_backoff: Duration,
}

impl Reconnect {
    /// Never reopen: a device gone is an error at once.
    pub const OFF: Reconnect = Reconnect {
        enabled: false,
        timeout: Duration::ZERO,
        backoff: Duration::ZERO,
        max_backoff: Duration::ZERO,
    };
}

impl Default for Reconnect {
    /// 30 s in all (long enough to replug a USB cable, or for an HC-05 to pair again), from 50 ms
    /// between tries up to 2 s.
    fn default() -> Self {
        Self {
            enabled: true,
            timeout: Duration::from_secs(30),
            backoff: Duration::from_millis(50),
            max_backoff: Duration::from_secs(2),
        }
    }
}

/// One run of reopen attempts, timed on the link's clock (so emulated runs stay deterministic).
#[derive(Debug)]
pub struct Backoff {
    policy: Reconnect,
    start: Duration,
    wait: Duration,
}

impl Backoff {
    /// Starts counting at the link's present time.
    pub fn start(link: &impl Link, policy: Reconnect) -> Self {
        Self {
            policy,
            start: link.now(),
            wait: policy.backoff,
        }
    }

    /// Waits before the next reopen attempt; `Err(waited)` once the policy's time is spent.
    pub fn pause(&mut self, link: &mut impl Link) -> Result<(), Duration> {
        let waited = link.now().saturating_sub(self.start);
        if waited >= self.policy.timeout {
            return Err(waited);
        }
        link.pause(self.wait);
        self.wait = (self.wait * 2).min(self.policy.max_backoff);
        Ok(())
    }
}

impl LinkError {
    /// Whether trying again later may succeed: the device is gone (and may come back), or its
    /// node is busy or not yet readable (udev recreates `/dev/ttyUSB0` with its group a moment
    /// after a replug).
    pub fn is_transient(&self) -> bool {
        self.is_gone()
            || matches!(
                self,
                LinkError::Busy { .. } | LinkError::PermissionDenied { .. }
            )
    }
}
