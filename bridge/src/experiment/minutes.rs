//! Learning curves in emulated time: a reward sum per emulated minute, the papers' curves (as an
//! on-device learner's `RewardStats` reports them), for runs with emulated time. The run directory
//! keeps them in `minutes.csv` and draws them in `minutes.png`.

use super::error::ExperimentError;
use super::fonts::{self, FAMILY, LABEL_PX};
use plotters::prelude::*;
use std::path::Path;

/// The per-minute curve's file in a run directory.
pub const MINUTES: &str = "minutes.csv";
/// Its plot.
pub const MINUTES_PNG: &str = "minutes.png";
/// Header of `minutes.csv`.
pub const MINUTES_HEADER: &str = "minute,reward,mean_reward";
/// Size of the plot.
const SIZE: (u32, u32) = (1000, 500);
const CAPTION_PX: u32 = 22;

/// Reward sums per emulated minute, with a moving mean over `window` minutes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MinuteCurve {
    window: usize,
    sums: Vec<f64>,
}

impl MinuteCurve {
    /// An empty curve.
    pub fn new(window: usize) -> Self {
        Self {
            window: window.max(1),
            sums: Vec::new(),
        }
    }

    /// The next minute's reward sum; returns its `minutes.csv` line (minute from 1).
    pub fn push(&mut self, reward: f64) -> String {
        self.sums.push(reward);
        format!(
            "{},{reward},{}",
            self.sums.len(),
            self.mean_at(self.sums.len())
        )
    }

    /// The sums so far, minute 1 first.
    pub fn sums(&self) -> &[f64] {
        &self.sums
    }

    /// Mean of the `window` minutes ending at `minute` (from 1).
    pub fn mean_at(&self, minute: usize) -> f64 {
        let end = minute.min(self.sums.len());
        let part = &self.sums[end.saturating_sub(self.window)..end];
        if part.is_empty() {
            0.0
        } else {
            part.iter().sum::<f64>() / part.len() as f64
        }
    }

    /// Draw the curve: the sums as bars, the moving mean as a line, and `reference` (a paper's figure:
    /// value and label) as a dashed line.
    pub fn plot(
        &self,
        path: &Path,
        title: &str,
        reference: Option<(f64, &str)>,
    ) -> Result<(), ExperimentError> {
        let err = |e: &dyn std::fmt::Display| ExperimentError::Plot {
            path: path.into(),
            reason: e.to_string(),
        };
        let text = fonts::available();
        let root = BitMapBackend::new(path, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let minutes = self.sums.len().max(1) as f64;
        let values = self.sums.iter().copied().chain(reference.map(|r| r.0));
        let (lo, hi) = values.fold((0.0f64, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
        let (lo, hi) = if hi > lo {
            (lo, hi * 1.05)
        } else {
            (lo - 1.0, hi + 1.0)
        };
        let mut chart = ChartBuilder::on(&root);
        chart
            .margin(12)
            .margin_right(36)
            .x_label_area_size(if text { 40 } else { 5 })
            .y_label_area_size(if text { 60 } else { 5 });
        if text {
            chart.caption(title, (FAMILY, CAPTION_PX));
        }
        let mut chart = chart
            .build_cartesian_2d(0.0..minutes, lo..hi)
            .map_err(|e| err(&e))?;
        if text {
            chart
                .configure_mesh()
                .x_desc("emulated minute")
                .y_desc("reward per minute")
                .label_style((FAMILY, LABEL_PX))
                .draw()
                .map_err(|e| err(&e))?;
        }
        let bars = self.sums.iter().enumerate().map(|(i, v)| {
            Rectangle::new(
                [(i as f64 + 0.1, 0.0), (i as f64 + 0.9, *v)],
                RGBColor(150, 180, 230).filled(),
            )
        });
        chart.draw_series(bars).map_err(|e| err(&e))?;
        let mean = (1..=self.sums.len()).map(|m| (m as f64 - 0.5, self.mean_at(m)));
        chart
            .draw_series(LineSeries::new(mean, BLUE.stroke_width(2)))
            .map_err(|e| err(&e))?;
        if let Some((value, label)) = reference {
            let line = chart
                .draw_series(DashedLineSeries::new(
                    [(0.0, value), (minutes, value)],
                    6,
                    4,
                    BLACK.stroke_width(1),
                ))
                .map_err(|e| err(&e))?;
            if text {
                line.label(label)
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
                fonts::draw_legend(&mut chart, SeriesLabelPosition::LowerRight).map_err(|e| err(&e))?;
            }
        }
        root.present().map_err(|e| err(&e))
    }
}

#[cfg(test)]
mod tests {
    use super::MinuteCurve;

    #[test]
    fn minutes_keep_a_moving_mean_and_plot() {
        let mut curve = MinuteCurve::new(3);
        let lines: Vec<String> = [30.0, 90.0, 150.0, 180.0, 190.0]
            .iter()
            .map(|r| curve.push(*r))
            .collect();
        assert_eq!(lines[0], "1,30,30");
        assert_eq!(lines[3], "4,180,140");
        assert_eq!(curve.mean_at(5), (150.0 + 180.0 + 190.0) / 3.0);
        let path = std::env::temp_dir().join(format!("tether-minutes-{}.png", std::process::id()));
        curve
            .plot(&path, "rising", Some((190.0, "paper: about 190 of 300")))
            .unwrap();
        assert_eq!(&std::fs::read(&path).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
        std::fs::remove_file(&path).unwrap();
    }
}
