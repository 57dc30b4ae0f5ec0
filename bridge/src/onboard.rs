//! Supervising a learner that runs on the device (compact-q on Alice's PIC16F877, crawler-q on the
//! Qbert's ATmega328P): the host only starts it, lets it learn, stops it so it exploits, and reads
//! what it logged. The learning itself happens on the chip, at the chip's own control period.
//!
//! A run is two phases on the link's clock (emulated time over an emulated link, so the run is as
//! deterministic as the firmware): `learn_minutes` of learning after `LearnStart`, then `LearnStop`
//! and `test_minutes` of exploiting. The device keeps one reward sum per minute (the papers' learning
//! curve); the host reads them after each minute with `RewardStatsRead`, so a progress display can
//! show the curve as it grows, and reads the whole Q-table at the end with `QTableRead`.

use crate::link::Link;
use crate::session::{Session, SessionError};
use std::time::Duration;
use tether_protocol::LearnParams;

/// Cells per `QTableRead` (the protocol's bound).
const TABLE_CHUNK: u8 = 32;
/// How long the host waits after a phase's last minute for the device to close it.
pub const CLOSE_GRACE: Duration = Duration::from_secs(1);
/// One minute on the link's clock.
const MINUTE: Duration = Duration::from_secs(60);

/// What to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OnboardPlan {
    /// The learner's parameters, sent with `LearnStart`.
    pub params: LearnParams,
    /// Minutes of learning.
    pub learn_minutes: u16,
    /// Minutes of exploiting the learned policy after `LearnStop`.
    pub test_minutes: u16,
    /// Save the learned table to the device's EEPROM (`PolicySave`) when learning stops.
    pub save_policy: bool,
}

/// Which phase a minute belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Learning (exploring).
    Learn,
    /// Exploiting after `LearnStop`.
    Test,
}

/// One minute of the device's log.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Minute {
    /// Minute index since `LearnStart` (0-based).
    pub minute: u16,
    /// The phase it ran in.
    pub phase: Phase,
    /// The device's reward sum for the minute.
    pub reward_sum: i16,
}

/// What a supervised run produced.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OnboardOutcome {
    /// Every minute logged, in order.
    pub minutes: Vec<Minute>,
    /// The device's Q-table after the run, as its raw cells (states x actions, row-major).
    pub table: Vec<u8>,
}

impl OnboardOutcome {
    /// Mean reward per minute over a phase's minutes from `skip` on (None if there are none).
    pub fn mean(&self, phase: Phase, skip: usize) -> Option<f64> {
        let sums: Vec<f64> =
            self.minutes.iter().filter(|m| m.phase == phase).skip(skip).map(|m| f64::from(m.reward_sum)).collect();
        (!sums.is_empty()).then(|| sums.iter().sum::<f64>() / sums.len() as f64)
    }
}

/// Run `plan` on the device behind `session`; `on_minute` sees each minute as it is read.
pub fn run<L: Link>(
    session: &mut Session<L>,
    plan: &OnboardPlan,
    mut on_minute: impl FnMut(&Minute),
) -> Result<OnboardOutcome, SessionError> {
    session.learn_start(plan.params)?;
    let mut minutes = Vec::new();
    for phase in [Phase::Learn, Phase::Test] {
        let count = if phase == Phase::Learn { plan.learn_minutes } else { plan.test_minutes };
        for _ in 0..count {
            session.poll(MINUTE)?;
            read_new_minutes(session, phase, &mut minutes, &mut on_minute)?;
        }
        // A minute closes on the device a moment after the host's clock says so (LearnStart's own time
        // on the wire): a second's grace, so the phase's last minute is counted in it.
        session.poll(CLOSE_GRACE)?;
        read_new_minutes(session, phase, &mut minutes, &mut on_minute)?;
        if phase == Phase::Learn {
            session.learn_stop()?;
            if plan.save_policy {
                session.policy_save()?;
            }
        }
    }
    let table = read_table(session)?;
    Ok(OnboardOutcome { minutes, table })
}

/// Read the sums of minutes the host has not seen yet (those past `minutes`), labelling them with
/// `phase`, appending them to `minutes` and showing each to `on_minute`.
pub fn read_new_minutes<L: Link>(
    session: &mut Session<L>,
    phase: Phase,
    minutes: &mut Vec<Minute>,
    on_minute: &mut impl FnMut(&Minute),
) -> Result<(), SessionError> {
    loop {
        let first = u16::try_from(minutes.len()).unwrap_or(u16::MAX);
        let stats = session.reward_stats(first)?;
        if stats.sums.is_empty() || stats.first_minute != first {
            return Ok(());
        }
        for (i, sum) in stats.sums.iter().enumerate() {
            let m = Minute { minute: first + i as u16, phase, reward_sum: *sum };
            on_minute(&m);
            minutes.push(m);
        }
        if u16::try_from(minutes.len()).unwrap_or(u16::MAX) >= stats.total_minutes {
            return Ok(());
        }
    }
}

/// Read the whole Q-table, chunk by chunk.
pub fn read_table<L: Link>(session: &mut Session<L>) -> Result<Vec<u8>, SessionError> {
    let mut table = Vec::new();
    loop {
        let offset = u16::try_from(table.len()).unwrap_or(u16::MAX);
        let chunk = session.qtable_read(offset, TABLE_CHUNK)?;
        table.extend_from_slice(&chunk.values);
        if chunk.values.is_empty() || table.len() >= usize::from(chunk.total) {
            table.truncate(usize::from(chunk.total));
            return Ok(table);
        }
    }
}
