//! The off-board camera as the reward sees it: the LED's position along the rig, as it was
//! `lag_s` seconds ago (the thesis' image-processing lag, longer than its 0.25 s step).

use std::collections::VecDeque;

/// Most samples kept: far more than a step's physics samples plus the lag need, so that a bad
/// configuration cannot grow memory.
const MAX_SAMPLES: usize = 1 << 14;

/// The LED's x over time, read back with a delay.
#[derive(Debug, Clone, Default)]
pub struct LaggedCamera {
    lag_s: f64,
    /// (emulated time s, LED x m), in time order.
    samples: VecDeque<(f64, f64)>,
}

impl LaggedCamera {
    /// A camera that shows the LED `lag_s` seconds late (0: at once).
    pub fn new(lag_s: f64) -> Self {
        Self {
            lag_s: lag_s.max(0.0),
            samples: VecDeque::new(),
        }
    }

    /// Forget the past (the robot was carried back to the start): the LED has been at `x` always.
    pub fn restart(&mut self, t: f64, x: f64) {
        self.samples.clear();
        self.samples.push_back((t, x));
    }

    /// The LED is at `x` at time `t` (not before the last sample).
    pub fn record(&mut self, t: f64, x: f64) {
        if self.samples.len() == MAX_SAMPLES {
            self.samples.pop_front();
        }
        self.samples.push_back((t, x));
        // Keep one sample at or before the oldest time still to be asked for.
        let horizon = t - self.lag_s;
        while self.samples.len() > 2 && self.samples[1].0 <= horizon {
            self.samples.pop_front();
        }
    }

    /// The samples kept, oldest first, for a checkpoint.
    pub fn samples(&self) -> Vec<(f64, f64)> {
        self.samples.iter().copied().collect()
    }

    /// Continue from samples [`LaggedCamera::samples`] wrote; `None` (and no change) for samples
    /// out of time order, too many, or no numbers.
    pub fn restore(&mut self, samples: &[(f64, f64)]) -> Option<()> {
        let ordered = samples.windows(2).all(|w| w[0].0 <= w[1].0);
        let finite = samples.iter().all(|(t, x)| t.is_finite() && x.is_finite());
        if !(ordered && finite && samples.len() <= MAX_SAMPLES) {
            return None;
        }
        self.samples = samples.iter().copied().collect();
        Some(())
    }

    /// Where the camera shows the LED at time `t`: its position at `t - lag`, interpolated.
    pub fn seen(&self, t: f64) -> f64 {
        let at = t - self.lag_s;
        let Some(&(t0, x0)) = self.samples.front() else {
            return 0.0;
        };
        if at <= t0 {
            return x0;
        }
        for w in self.samples.iter().zip(self.samples.iter().skip(1)) {
            let ((ta, xa), (tb, xb)) = (*w.0, *w.1);
            if at <= tb {
                return if tb > ta {
                    xa + (xb - xa) * (at - ta) / (tb - ta)
                } else {
                    xb
                };
            }
        }
        self.samples.back().map_or(0.0, |s| s.1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_camera_shows_the_past_interpolated() {
        let mut cam = LaggedCamera::new(0.3);
        cam.restart(0.0, 0.0);
        for i in 1..=10 {
            cam.record(i as f64 * 0.1, i as f64);
        }
        assert!((cam.seen(1.0) - 7.0).abs() < 1e-9);
        assert!((cam.seen(0.95) - 6.5).abs() < 1e-9);
        let mut early = LaggedCamera::new(0.3);
        early.restart(0.0, 0.0);
        early.record(0.1, 1.0);
        assert_eq!(early.seen(0.2), 0.0, "before the first sample");
        let now = LaggedCamera::new(0.0);
        assert_eq!(now.seen(1.0), 0.0);
        assert!(
            cam.samples.len() <= 5,
            "old samples dropped: {}",
            cam.samples.len()
        );
    }
}
