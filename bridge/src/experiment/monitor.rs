//! How a runner reports its progress (the command line draws a progress bar from it; sweeps stay
//! silent).

use super::config::Budget;

/// A run's counters after an episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Steps taken.
    pub steps: u64,
    /// Episodes finished.
    pub episodes: u64,
    /// The limits.
    pub budget: Budget,
    /// Return of the last episode.
    pub last_return: Option<f64>,
    /// Mean return over the moving window.
    pub mean_return: f64,
    /// Success rate over the moving window.
    pub success_rate: f64,
}

/// Told what a run is doing.
pub trait Monitor {
    /// Learning starts (or resumes) at these counters.
    fn start(&mut self, _at: &Progress) {}
    /// An episode ended.
    fn episode(&mut self, _at: &Progress) {}
    /// Learning stopped (budget reached or paused).
    fn finish(&mut self, _at: &Progress) {}
    /// A later phase starts (`evaluation`, `plots`).
    fn phase(&mut self, _name: &str) {}
}

/// A monitor that ignores everything.
#[derive(Debug, Default, Clone, Copy)]
pub struct Silent;

impl Monitor for Silent {}
