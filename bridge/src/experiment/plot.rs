//! The run's PNG plots: the learning curve with its moving averages, and the learned table as a heat
//! map with each state's greedy action marked.

use super::config::Experiment;
use super::curve::Curve;
use super::error::ExperimentError;
use super::fonts::{self, FAMILY, LABEL_PX};
use crate::learn::QTable;
use plotters::prelude::*;
use std::path::Path;

/// Size of the learning curve's image.
const CURVE_SIZE: (u32, u32) = (1000, 700);
/// Caption and label sizes in pixels.
const CAPTION_PX: u32 = 22;
/// The heat map's cell width and its image's most height for the cells.
const CELL_WIDTH: u32 = 90;
const MAX_CELLS_HEIGHT: u32 = 1200;
const MAX_CELL_HEIGHT: u32 = 40;
/// Room around the heat map's cells for labels and the colour bar.
const HEAT_MARGIN: (u32, u32) = (300, 120);
/// Width of the colour bar's panel (the bar and its value labels).
const BAR_WIDTH: u32 = 140;

fn plot_err(path: &Path) -> impl Fn(&dyn std::fmt::Display) -> ExperimentError + '_ {
    move |e| ExperimentError::Plot {
        path: path.into(),
        reason: e.to_string(),
    }
}

/// `curve.png`: the return of each episode with its moving mean (top) and the moving success rate
/// (bottom), over the episodes of learning.
pub fn learning_curve(path: &Path, curve: &Curve, exp: &Experiment) -> Result<(), ExperimentError> {
    let err = plot_err(path);
    let text = fonts::available();
    let window = exp.body.log.window;
    let root = BitMapBackend::new(path, CURVE_SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (top, bottom) = root.split_vertically(CURVE_SIZE.1 * 3 / 5);
    let (series, every_episode) = curve.series();
    let moving: Vec<(f64, f64, f64)> = series
        .iter()
        .map(|p| (p.episode as f64, p.mean_return, p.success_rate))
        .collect();
    let x_max = (curve.episodes() as f64).max(1.0);
    let (lo, hi) = series.iter().fold((0.0f64, 0.0f64), |(lo, hi), p| {
        (lo.min(p.ret), hi.max(p.ret))
    });
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (lo - 1.0, hi + 1.0)
    };
    let pad = (hi - lo) * 0.05;

    let mut chart = ChartBuilder::on(&top);
    chart
        .margin(12).margin_right(36)
        .x_label_area_size(if text { 30 } else { 5 })
        .y_label_area_size(if text { 60 } else { 5 });
    if text {
        let title = format!(
            "{}: {} on {} (seed {})",
            exp.body.name, exp.learner.name, exp.world.name, exp.body.seed
        );
        chart.caption(title, (FAMILY, CAPTION_PX));
    }
    let mut chart = chart
        .build_cartesian_2d(0.0..x_max, (lo - pad)..(hi + pad))
        .map_err(|e| err(&e))?;
    // Without a font the axes carry no labels, and plotters cannot draw a mesh without them.
    if text {
        let episode = |x: &f64| format!("{x:.0}");
        chart
            .configure_mesh()
            .y_desc("return")
            .x_label_formatter(&episode)
            .label_style((FAMILY, LABEL_PX))
            .draw()
            .map_err(|e| err(&e))?;
    }
    if every_episode {
        let raw = series.iter().map(|r| {
            Circle::new(
                (r.episode as f64, r.ret),
                1,
                RGBColor(170, 170, 170).filled(),
            )
        });
        chart.draw_series(raw).map_err(|e| err(&e))?;
    }
    let mean = chart
        .draw_series(LineSeries::new(
            moving.iter().map(|p| (p.0, p.1)),
            BLUE.stroke_width(2),
        ))
        .map_err(|e| err(&e))?;
    if text {
        mean.label(format!("mean return, last {window} episodes"))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
        fonts::draw_legend(&mut chart, SeriesLabelPosition::UpperLeft).map_err(|e| err(&e))?;
    }

    let mut chart = ChartBuilder::on(&bottom);
    chart
        .margin(12).margin_right(36)
        .x_label_area_size(if text { 40 } else { 5 })
        .y_label_area_size(if text { 60 } else { 5 });
    let mut chart = chart
        .build_cartesian_2d(0.0..x_max, 0.0..1.0)
        .map_err(|e| err(&e))?;
    if text {
        let y = format!("success rate ({window})");
        let episode = |x: &f64| format!("{x:.0}");
        chart
            .configure_mesh()
            .x_desc("episode")
            .y_desc(y)
            .x_label_formatter(&episode)
            .label_style((FAMILY, LABEL_PX))
            .draw()
            .map_err(|e| err(&e))?;
    }
    if let Some(target) = exp
        .body
        .target
        .as_ref()
        .filter(|t| t.metric.as_str().ends_with("success_rate"))
    {
        let line = [(0.0, target.value), (x_max, target.value)];
        chart
            .draw_series(DashedLineSeries::new(line, 6, 4, BLACK.stroke_width(1)))
            .map_err(|e| err(&e))?;
    }
    chart
        .draw_series(LineSeries::new(
            moving.iter().map(|p| (p.0, p.2)),
            RED.stroke_width(2),
        ))
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}

/// A colour for `t` in [0, 1]: dark blue through teal and green to yellow (close to viridis).
fn colour(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    } * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let mix = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// `table.png`: states down, actions across, each cell coloured by its value (scale on the right), and
/// a ring on each state's greedy action (the first of equal values, as the learners break ties).
pub fn table_heatmap(path: &Path, table: &QTable, exp: &Experiment) -> Result<(), ExperimentError> {
    let err = plot_err(path);
    let text = fonts::available();
    let (states, actions) = (table.states.max(1), table.actions.max(1));
    let cell_h = (MAX_CELLS_HEIGHT / states as u32).clamp(1, MAX_CELL_HEIGHT);
    let size = (
        CELL_WIDTH * actions as u32 + HEAT_MARGIN.0,
        cell_h * states as u32 + HEAT_MARGIN.1,
    );
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (cells, bar) = root.split_horizontally(size.0 - BAR_WIDTH);
    let finite = table.values.iter().copied().filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (0.0, 0.0) };
    let scale = |v: f64| if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };

    let mut chart = ChartBuilder::on(&cells);
    chart
        .margin(12)
        .x_label_area_size(if text { 40 } else { 5 })
        .y_label_area_size(if text { 60 } else { 5 });
    if text {
        chart.caption(
            format!("{}: learned values of {}", exp.body.name, exp.learner.name),
            (FAMILY, CAPTION_PX),
        );
    }
    // plotters' integer ranges include their end: 0..n-1 makes n segments.
    let (xs, ys) = (
        (0..actions as i32 - 1).into_segmented(),
        (0..states as i32 - 1).into_segmented(),
    );
    let mut chart = chart.build_cartesian_2d(xs, ys).map_err(|e| err(&e))?;
    // State 0 at the top, as a table reads.
    let row = |s: usize| (states - 1 - s) as i32;
    if text {
        let label_every = states.div_ceil(32).max(1) as i32;
        let action = |v: &SegmentValue<i32>| match v {
            SegmentValue::CenterOf(a) => a.to_string(),
            _ => String::new(),
        };
        let state = |v: &SegmentValue<i32>| match v {
            SegmentValue::CenterOf(y) if (states as i32 - 1 - y) % label_every == 0 => {
                (states as i32 - 1 - y).to_string()
            }
            _ => String::new(),
        };
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("action (ring: greedy)")
            .y_desc("state")
            .x_labels(actions + 1)
            .y_labels(states + 1)
            .x_label_formatter(&action)
            .y_label_formatter(&state)
            .label_style((FAMILY, LABEL_PX))
            .draw()
            .map_err(|e| err(&e))?;
    }
    let cell = |a: usize, s: usize| {
        let (x, y) = (a as i32, row(s));
        [
            (SegmentValue::Exact(x), SegmentValue::Exact(y)),
            (SegmentValue::Exact(x + 1), SegmentValue::Exact(y + 1)),
        ]
    };
    let rects = (0..table.states).flat_map(|s| (0..table.actions).map(move |a| (s, a)));
    chart
        .draw_series(
            rects.map(|(s, a)| Rectangle::new(cell(a, s), colour(scale(table.get(s, a))).filled())),
        )
        .map_err(|e| err(&e))?;
    let ring = (cell_h / 3).clamp(1, 10);
    chart
        .draw_series((0..table.states).map(|s| {
            let a = table.argmax(s);
            let shade = if scale(table.get(s, a)) > 0.6 {
                BLACK
            } else {
                WHITE
            };
            let centre = (
                SegmentValue::CenterOf(a as i32),
                SegmentValue::CenterOf(row(s)),
            );
            Circle::new(centre, ring, shade.stroke_width(2))
        }))
        .map_err(|e| err(&e))?;

    let mut chart = ChartBuilder::on(&bar);
    chart
        .margin(12)
        .margin_top(if text { 44 } else { 12 })
        .y_label_area_size(if text { 80 } else { 5 });
    let steps = 100;
    let mut chart = chart
        .build_cartesian_2d(0.0..1.0, 0.0..1.0)
        .map_err(|e| err(&e))?;
    if text {
        let value = |t: &f64| format!("{:.3}", lo + (hi - lo) * t);
        let none = |_: &f64| String::new();
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(2)
            .x_label_formatter(&none)
            .y_labels(5)
            .y_label_formatter(&value)
            .label_style((FAMILY, LABEL_PX))
            .draw()
            .map_err(|e| err(&e))?;
    }
    let band = |i: i32| f64::from(i) / f64::from(steps);
    chart
        .draw_series((0..steps).map(|i| {
            Rectangle::new(
                [(0.0, band(i)), (1.0, band(i + 1))],
                colour(band(i)).filled(),
            )
        }))
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}
