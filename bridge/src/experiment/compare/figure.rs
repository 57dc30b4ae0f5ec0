//! `steps.png`: the seeds' mean steps per episode of each contestant, as a moving mean, over training
//! and test, the end of training marked by a dashed line (the layout of 004's Figure 6).

use super::Plan;
use crate::experiment::error::ExperimentError;
use crate::experiment::fonts::{self, FAMILY, LABEL_PX};
use plotters::prelude::*;
use std::path::Path;

/// The image's size.
const SIZE: (u32, u32) = (1000, 600);
/// Caption and label sizes in pixels.
const CAPTION_PX: u32 = 22;
/// A colour per contestant, in order.
const COLOURS: [RGBColor; 4] = [
    RGBColor(200, 40, 40),
    RGBColor(30, 80, 200),
    RGBColor(30, 150, 60),
    RGBColor(120, 60, 160),
];

/// Draw the figure.
pub fn steps(
    path: &Path,
    names: &[&str],
    means: &[Vec<(f64, Option<f64>)>],
    plan: &Plan,
) -> Result<(), ExperimentError> {
    let err = |e: &dyn std::fmt::Display| ExperimentError::Plot {
        path: path.into(),
        reason: e.to_string(),
    };
    let text = fonts::available();
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let curves: Vec<Vec<f64>> = means
        .iter()
        .map(|m| super::moving(&m.iter().map(|x| x.0).collect::<Vec<_>>(), plan.window))
        .collect();
    let x_max = curves.iter().map(Vec::len).max().unwrap_or(1).max(1) as f64;
    let y_max = curves.iter().flatten().copied().fold(1.0f64, f64::max) * 1.05;
    let mut chart = ChartBuilder::on(&root);
    chart
        .margin(12)
        .margin_right(36)
        .x_label_area_size(if text { 40 } else { 5 })
        .y_label_area_size(if text { 60 } else { 5 });
    if text {
        let title = format!(
            "steps per episode, mean of {} seeds, moving mean of {} (test after episode {})",
            plan.seeds, plan.window, plan.train
        );
        chart.caption(title, (FAMILY, CAPTION_PX));
    }
    let mut chart = chart
        .build_cartesian_2d(0.0..x_max, 0.0..y_max)
        .map_err(|e| err(&e))?;
    if text {
        chart
            .configure_mesh()
            .x_desc("episode")
            .y_desc("steps per episode")
            .label_style((FAMILY, LABEL_PX))
            .draw()
            .map_err(|e| err(&e))?;
    }
    let split = plan.train as f64;
    chart
        .draw_series(DashedLineSeries::new(
            [(split, 0.0), (split, y_max)],
            6,
            4,
            BLACK.stroke_width(1),
        ))
        .map_err(|e| err(&e))?;
    for (i, (name, curve)) in names.iter().zip(&curves).enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let series = chart
            .draw_series(LineSeries::new(
                curve.iter().enumerate().map(|(x, y)| (x as f64 + 1.0, *y)),
                colour.stroke_width(2),
            ))
            .map_err(|e| err(&e))?;
        if text {
            series.label(name.to_string()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
        }
    }
    if text {
        fonts::draw_legend(&mut chart, SeriesLabelPosition::LowerRight).map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))
}
