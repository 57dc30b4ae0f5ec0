//! The bridge's side of the camera: a [`RewardSource`] that turns reward samples from shared memory into
//! the reward of each learner step, and refuses to hand out garbage.
//!
//! A step's reward is the LED's forward progress between the first usable sample at or after the previous
//! step's end and the first usable sample at or after this step's end (the thesis' difference of the
//! LED's horizontal position, through the calibration into metres). Positions rather than summed
//! per-frame displacements make dropped frames harmless: nothing accumulates.
//!
//! When no usable sample comes within [`RewardConfig::stale_after`], the source reports the stream stale
//! (a [`HealthEvent`], a `tracing` warning, the callback) and keeps waiting: the learner is paused, not fed.
//! After [`RewardConfig::timeout`] it gives up with [`RewardError::Timeout`]. When samples come back (a
//! restarted reward or camera process) it reports [`HealthEvent::Resumed`] and goes on.
use std::collections::VecDeque;
use std::fmt;
use std::time::{Duration, Instant};

use super::clock::monotonic_ns;
use super::error::RewardError;
use super::health::{HealthEvent, StaleReason};
use super::payload::RewardSample;
use super::services::{Inbox, IpcNode, Services, node};

/// Where a learner loop gets the reward of a step from.
pub trait RewardSource {
    /// The reward for the step that ended at `step_end_ns` (the pipeline's clock: the world's time in
    /// simulation). Blocks until it is known, or fails rather than guess.
    fn reward_for_step(&mut self, step_end_ns: u64) -> Result<StepReward, RewardError>;
}

/// How a source waits for samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WaitMode {
    /// Spin on the subscriber: lowest latency, burns a core while waiting.
    BusyPoll,
    /// Sleep on the topic's event until the reward process notifies.
    Blocking,
}

/// When a source calls the stream stale and when it gives up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RewardConfig {
    /// Report the stream stale (and the learner paused) after waiting this long for one step's sample;
    /// the step's length is a good value, since a camera lagging more than a step is the problem to flag.
    pub stale_after: Duration,
    /// Fail with [`RewardError::Timeout`] after waiting this long for one step's sample.
    pub timeout: Duration,
    /// Spin or sleep.
    pub wait: WaitMode,
}

/// Default [`RewardConfig::stale_after`]: the thesis' 0.5 s step.
pub const DEFAULT_STALE_AFTER: Duration = Duration::from_millis(500);
/// Default [`RewardConfig::timeout`]: long enough to restart a crashed process by hand.
pub const DEFAULT_TIMEOUT: Duration = Duration::from_secs(60);
/// Longest single sleep in blocking mode, so publisher liveness and deadlines are re-checked.
const WAIT_SLICE: Duration = Duration::from_millis(50);
/// Longest wait for another process' cleanup of a dead node (see [`CameraReward::publishers`]).
const CLEANUP_WAIT: Duration = Duration::from_millis(200);
/// Samples kept while looking for a step's end; older ones are dropped (and counted) beyond this.
const MAX_PENDING: usize = 1024;
/// Health events kept for [`CameraReward::health_events`].
const MAX_EVENTS: usize = 256;

impl Default for RewardConfig {
    fn default() -> Self {
        Self {
            stale_after: DEFAULT_STALE_AFTER,
            timeout: DEFAULT_TIMEOUT,
            wait: WaitMode::Blocking,
        }
    }
}

/// The reward of one step and the sample that closed it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReward {
    /// Forward progress of the LED in metres since the previous step's end (0 for the first step, which
    /// only sets the baseline).
    pub reward_m: f64,
    /// Whether this was the first step, which only set the baseline.
    pub baseline: bool,
    /// The sample at the step's end.
    pub sample: RewardSample,
    /// From the frame's publication to this sample's arrival here (`CLOCK_MONOTONIC`).
    pub latency: Duration,
    /// How long the learner was paused on a stale stream for this step, if it was.
    pub paused: Option<Duration>,
}

/// Counters of a [`CameraReward`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SourceStats {
    /// Samples received.
    pub received: u64,
    /// Samples without the LED, skipped.
    pub invalid: u64,
    /// Samples lost between the reward process and here (gaps in its sequence numbers).
    pub lost: u64,
    /// Frames the reward process reported skipped.
    pub frames_skipped: u64,
    /// Times the reward process' sequence started again at 0 (a restart).
    pub restarts: u64,
    /// Samples dropped here because too many were pending.
    pub overflowed: u64,
}

/// Called with each [`HealthEvent`] as it happens (for a UI, a log, or a supervisor that restarts things).
pub type HealthCallback = Box<dyn FnMut(&HealthEvent)>;

/// A [`RewardSource`] fed by `tether-reward` over iceoryx2.
pub struct CameraReward {
    // Declared before the node: ports go before the node that made them.
    inbox: Inbox<RewardSample>,
    node: IpcNode,
    config: RewardConfig,
    pending: VecDeque<(RewardSample, u64)>,
    last_end: Option<RewardSample>,
    last_seq: Option<u64>,
    newest_frame_ns: Option<u64>,
    events: VecDeque<HealthEvent>,
    on_health: Option<HealthCallback>,
    stats: SourceStats,
}

impl fmt::Debug for CameraReward {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("CameraReward")
            .field("service", &self.inbox.name())
            .field("config", &self.config)
            .field("pending", &self.pending.len())
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

impl CameraReward {
    /// Subscribes to `services`' reward samples with a node of its own named `node_name`.
    pub fn connect(
        services: &Services,
        node_name: &str,
        config: RewardConfig,
    ) -> Result<Self, RewardError> {
        let node = node(node_name)?;
        let inbox = services.inbox::<RewardSample>(&node)?;
        Ok(Self {
            node,
            inbox,
            config,
            pending: VecDeque::new(),
            last_end: None,
            last_seq: None,
            newest_frame_ns: None,
            events: VecDeque::new(),
            on_health: None,
            stats: SourceStats::default(),
        })
    }

    /// Calls `callback` with every health event from now on.
    pub fn on_health(&mut self, callback: HealthCallback) {
        self.on_health = Some(callback);
    }

    /// The latest health events, oldest first (at most 256 kept).
    pub fn health_events(&self) -> impl Iterator<Item = &HealthEvent> {
        self.events.iter()
    }

    /// The counters.
    pub fn stats(&self) -> SourceStats {
        self.stats
    }

    /// The configuration.
    pub fn config(&self) -> RewardConfig {
        self.config
    }

    /// Forgets the baseline: the next step only sets it (at an episode's start, after the robot was moved).
    pub fn reset_baseline(&mut self) {
        self.last_end = None;
    }

    /// Publishers of reward samples alive now, after reclaiming those of dead processes.
    pub fn publishers(&self) -> usize {
        // Blocking, briefly: a dead node another process is cleaning up right now is waited for rather
        // than counted as alive.
        let _ = self.node.blocking_cleanup_dead_nodes(CLEANUP_WAIT);
        self.inbox.publishers()
    }

    /// Takes every sample that has arrived into the pending queue (never blocks); returns the newest.
    pub fn poll(&mut self) -> Result<Option<RewardSample>, RewardError> {
        let mut newest = None;
        while let Some(received) = self.inbox.receive()? {
            let sample = *received;
            drop(received);
            self.account(&sample);
            if self.pending.len() == MAX_PENDING {
                self.pending.pop_front();
                self.stats.overflowed += 1;
            }
            self.pending.push_back((sample, monotonic_ns()));
            newest = Some(sample);
        }
        Ok(newest)
    }

    fn account(&mut self, sample: &RewardSample) {
        self.stats.received += 1;
        self.stats.frames_skipped = self
            .stats
            .frames_skipped
            .saturating_add(u64::from(sample.frames_skipped));
        match self.last_seq {
            Some(_) if sample.seq == 0 => self.stats.restarts += 1,
            Some(last) if sample.seq > last.saturating_add(1) => {
                self.stats.lost = self.stats.lost.saturating_add(sample.seq - last - 1)
            }
            _ => {}
        }
        self.last_seq = Some(sample.seq);
        self.newest_frame_ns = Some(
            self.newest_frame_ns
                .map_or(sample.frame_ns, |n| n.max(sample.frame_ns)),
        );
    }

    /// The first usable pending sample at or after `step_end_ns`, dropping what is older or unusable.
    /// Returns it with its arrival time, and whether unusable (no LED) samples were passed over.
    fn take_step_end(
        &mut self,
        step_end_ns: u64,
        led_missing: &mut bool,
    ) -> Option<(RewardSample, u64)> {
        while let Some(&(sample, arrived)) = self.pending.front() {
            self.pending.pop_front();
            if sample.frame_ns < step_end_ns {
                continue;
            }
            if !sample.is_valid() {
                self.stats.invalid += 1;
                *led_missing = true;
                continue;
            }
            return Some((sample, arrived));
        }
        None
    }

    fn classify(&self, led_missing: bool) -> StaleReason {
        if self.publishers() == 0 {
            StaleReason::PublisherGone
        } else if led_missing {
            StaleReason::LedNotVisible
        } else {
            StaleReason::Lagging {
                newest_frame_ns: self.newest_frame_ns,
            }
        }
    }

    fn report(&mut self, event: HealthEvent) {
        match event {
            HealthEvent::Stale {
                step_end_ns,
                reason,
            } => tracing::warn!(
                "camera reward stale for the step ending at {step_end_ns} ns on {}: {reason}; the learner \
                 is paused (gives up after {:?})",
                self.inbox.name(),
                self.config.timeout
            ),
            HealthEvent::Resumed { paused, .. } => {
                tracing::info!(
                    "camera reward back on {} after {paused:?}; the learner goes on",
                    self.inbox.name()
                )
            }
        }
        if self.events.len() == MAX_EVENTS {
            self.events.pop_front();
        }
        self.events.push_back(event);
        if let Some(callback) = self.on_health.as_mut() {
            callback(&event);
        }
    }

    fn wait(&self, until: Instant) -> Result<(), RewardError> {
        match self.config.wait {
            WaitMode::BusyPoll => {
                std::hint::spin_loop();
                Ok(())
            }
            WaitMode::Blocking => {
                let left = until.saturating_duration_since(Instant::now());
                self.inbox.wait(left.min(WAIT_SLICE))
            }
        }
    }
}

impl RewardSource for CameraReward {
    fn reward_for_step(&mut self, step_end_ns: u64) -> Result<StepReward, RewardError> {
        self.reward_for_step_tending(step_end_ns, &mut || Ok(()))
    }
}

impl CameraReward {
    /// [`RewardSource::reward_for_step`], calling `tend` between waits (to keep other ports of this
    /// process serving while it waits, as [`super::CameraLink`] does for its pose publisher).
    pub fn reward_for_step_tending(
        &mut self,
        step_end_ns: u64,
        tend: &mut dyn FnMut() -> Result<(), RewardError>,
    ) -> Result<StepReward, RewardError> {
        let started = Instant::now();
        let stale_at = started + self.config.stale_after;
        let give_up = started + self.config.timeout;
        let mut stale_since: Option<Instant> = None;
        let mut led_missing = false;
        loop {
            self.poll()?;
            if let Some((sample, arrived_ns)) = self.take_step_end(step_end_ns, &mut led_missing) {
                let paused = stale_since.map(|since| since.elapsed());
                if let Some(paused) = paused {
                    self.report(HealthEvent::Resumed {
                        step_end_ns,
                        paused,
                    });
                }
                let baseline = self.last_end.is_none();
                let reward_m = self
                    .last_end
                    .map_or(0.0, |prev| sample.position_m[0] - prev.position_m[0]);
                self.last_end = Some(sample);
                let latency =
                    Duration::from_nanos(arrived_ns.saturating_sub(sample.frame_published_ns));
                return Ok(StepReward {
                    reward_m,
                    baseline,
                    sample,
                    latency,
                    paused,
                });
            }
            let now = Instant::now();
            if now >= give_up {
                return Err(RewardError::Timeout {
                    step_end_ns,
                    waited: now - started,
                    reason: self.classify(led_missing),
                });
            }
            if stale_since.is_none() && now >= stale_at {
                stale_since = Some(now);
                let reason = self.classify(led_missing);
                self.report(HealthEvent::Stale {
                    step_end_ns,
                    reason,
                });
            }
            tend()?;
            self.wait(if stale_since.is_some() {
                give_up
            } else {
                stale_at
            })?;
        }
    }
}
