//! A sweep's tables: `summary.csv` (a row per cell), `points.csv` (a row per grid point, mean and
//! standard deviation over the seeds), `sweep.json` (what the sweep was, which cells the table holds),
//! the printed table, and the merge of shards' tables.

use super::run::CellResult;
use super::{Axis, Shard, Sweep};
use crate::experiment::error::ExperimentError;
use crate::experiment::rundir::write_atomic;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A row per cell.
pub const SUMMARY_CSV: &str = "summary.csv";
/// A row per grid point.
pub const POINTS_CSV: &str = "points.csv";
/// The sweep's description.
pub const SWEEP_JSON: &str = "sweep.json";

/// The columns of `summary.csv` after `cell,point,seed` and the axes.
pub const FIGURES: [&str; 7] = [
    "steps",
    "episodes",
    "train_mean_return",
    "train_success_rate",
    "eval_success_rate",
    "eval_mean_return",
    "target_reached",
];
const TRAIN_MEAN_RETURN: usize = 2;
const TRAIN_SUCCESS_RATE: usize = 3;
const EVAL_SUCCESS_RATE: usize = 4;
const EVAL_MEAN_RETURN: usize = 5;
const TARGET_REACHED: usize = 6;

/// What a sweep was and which of its cells a table holds: shards merge only when all but `shard` and
/// `done` agree.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepInfo {
    /// The experiment's name.
    pub name: String,
    /// The base experiment, resolved (TOML).
    pub experiment: String,
    /// The grid.
    pub axes: Vec<Axis>,
    /// Seeds per point.
    pub seeds: u64,
    /// Cells in the whole sweep.
    pub cells: usize,
    /// The shard this table is of.
    pub shard: Shard,
    /// The cells it holds.
    pub done: Vec<usize>,
}

/// One row of `summary.csv`, as text (so a merge copies it unchanged).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Row {
    /// The cell's number.
    pub cell: usize,
    /// Every field, the cell's number first.
    pub fields: Vec<String>,
}

/// A sweep's table: its description and its rows, in cell order.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The description.
    pub info: SweepInfo,
    /// The rows.
    pub rows: Vec<Row>,
}

impl Table {
    /// The table of a sweep's results.
    pub fn of(
        sweep: &Sweep,
        shard: Shard,
        results: &[CellResult],
    ) -> Result<Self, ExperimentError> {
        let rows = results
            .iter()
            .map(|r| {
                let s = &r.summary;
                let mut fields = vec![
                    r.cell.index.to_string(),
                    r.cell.point.to_string(),
                    r.cell.seed.to_string(),
                ];
                fields.extend(r.cell.values.iter().map(ToString::to_string));
                let eval = |f: fn(&crate::experiment::summary::EvalFigures) -> f64| {
                    s.eval.as_ref().map_or(String::new(), |e| f(e).to_string())
                };
                fields.extend([
                    s.steps.to_string(),
                    s.episodes.to_string(),
                    s.train.mean_return.to_string(),
                    s.train.success_rate.to_string(),
                    eval(|e| e.success_rate),
                    eval(|e| e.mean_return),
                    s.target
                        .as_ref()
                        .map_or(String::new(), |t| u8::from(t.reached).to_string()),
                ]);
                Row {
                    cell: r.cell.index,
                    fields,
                }
            })
            .collect();
        let info = SweepInfo {
            name: sweep.base.body.name.clone(),
            experiment: sweep.base.to_toml()?,
            axes: sweep.axes.clone(),
            seeds: sweep.seeds,
            cells: sweep.cells().len(),
            shard,
            done: results.iter().map(|r| r.cell.index).collect(),
        };
        Ok(Self { info, rows })
    }

    fn header(&self) -> String {
        let mut h = vec!["cell".to_string(), "point".into(), "seed".into()];
        h.extend(self.info.axes.iter().map(|a| a.key.clone()));
        h.extend(FIGURES.iter().map(|f| f.to_string()));
        h.iter().map(|f| csv_field(f)).collect::<Vec<_>>().join(",")
    }

    /// Write `summary.csv`, `points.csv` and `sweep.json` into `dir` (created).
    pub fn write(&self, dir: &Path) -> Result<(), ExperimentError> {
        std::fs::create_dir_all(dir).map_err(ExperimentError::io("creating", dir))?;
        let mut text = self.header() + "\n";
        for row in &self.rows {
            text += &row
                .fields
                .iter()
                .map(|f| csv_field(f))
                .collect::<Vec<_>>()
                .join(",");
            text += "\n";
        }
        write_atomic(&dir.join(SUMMARY_CSV), text.as_bytes())?;
        write_atomic(&dir.join(POINTS_CSV), self.points_csv().as_bytes())?;
        let info = serde_json::to_vec_pretty(&self.info)
            .map_err(|e| ExperimentError::run_dir(dir, e.to_string()))?;
        write_atomic(&dir.join(SWEEP_JSON), &info)
    }

    /// Read a table that [`Table::write`] wrote.
    pub fn read(dir: &Path) -> Result<Self, ExperimentError> {
        let info_path = dir.join(SWEEP_JSON);
        let info = std::fs::read(&info_path).map_err(ExperimentError::io("reading", &info_path))?;
        let info: SweepInfo = serde_json::from_slice(&info)
            .map_err(|e| ExperimentError::run_dir(dir, format!("sweep.json is damaged: {e}")))?;
        let path = dir.join(SUMMARY_CSV);
        let text = std::fs::read_to_string(&path).map_err(ExperimentError::io("reading", &path))?;
        let width = 3 + info.axes.len() + FIGURES.len();
        let mut rows = Vec::new();
        for (i, line) in text.lines().enumerate().skip(1) {
            let fields = split_csv(line);
            let cell = fields.first().and_then(|c| c.parse().ok());
            match cell {
                Some(cell) if fields.len() == width => rows.push(Row { cell, fields }),
                _ => {
                    return Err(ExperimentError::run_dir(
                        dir,
                        format!("summary.csv line {} is not a sweep row", i + 1),
                    ));
                }
            }
        }
        Ok(Self { info, rows })
    }

    /// One table of shards' tables: the same sweep, each cell once, every cell present.
    pub fn merge(tables: Vec<Table>) -> Result<Self, ExperimentError> {
        let bad = |reason: String| ExperimentError::Merge { reason };
        let mut tables = tables.into_iter();
        let mut merged = tables.next().ok_or_else(|| bad("no tables given".into()))?;
        for t in tables {
            let same = t.info.name == merged.info.name
                && t.info.experiment == merged.info.experiment
                && t.info.axes == merged.info.axes
                && t.info.seeds == merged.info.seeds;
            if !same {
                return Err(bad(format!(
                    "shard {} is of another sweep than shard {} (experiment, grid or seeds differ)",
                    t.info.shard, merged.info.shard
                )));
            }
            merged.rows.extend(t.rows);
        }
        merged.rows.sort_by_key(|r| r.cell);
        // A cell given twice with the same row (a shard's folder named twice, overlapping reruns) is
        // kept once; two different rows for one cell mean the runs were not of the same sweep.
        merged.rows.dedup();
        if let Some(w) = merged.rows.windows(2).find(|w| w[0].cell == w[1].cell) {
            return Err(bad(format!(
                "cell {} has two different rows: the same cell ran differently",
                w[0].cell
            )));
        }
        let missing: Vec<usize> = (0..merged.info.cells)
            .filter(|c| merged.rows.binary_search_by_key(c, |r| r.cell).is_err())
            .collect();
        if !missing.is_empty() {
            let shown: Vec<String> = missing.iter().take(10).map(ToString::to_string).collect();
            return Err(bad(format!(
                "{} of {} cells are missing (cells {}{}): a shard has not run or was not given",
                missing.len(),
                merged.info.cells,
                shown.join(", "),
                if missing.len() > shown.len() {
                    ", ..."
                } else {
                    ""
                }
            )));
        }
        merged.info.shard = Shard::ALL;
        merged.info.done = merged.rows.iter().map(|r| r.cell).collect();
        Ok(merged)
    }

    /// Per grid point: the axes' values, then mean and standard deviation over the seeds.
    fn points(&self) -> Vec<Point> {
        let axes = self.info.axes.len();
        let mut points: Vec<Point> = Vec::new();
        for row in &self.rows {
            let point: usize = row.fields[1].parse().unwrap_or(usize::MAX);
            let figure = |k: usize| row.fields[3 + axes + k].parse::<f64>().ok();
            if points.last().is_none_or(|p| p.point != point) {
                points.push(Point {
                    point,
                    values: row.fields[3..3 + axes].to_vec(),
                    ..Point::default()
                });
            }
            if let Some(p) = points.last_mut() {
                p.seeds += 1;
                for (k, column) in [
                    EVAL_SUCCESS_RATE,
                    EVAL_MEAN_RETURN,
                    TRAIN_SUCCESS_RATE,
                    TRAIN_MEAN_RETURN,
                ]
                .iter()
                .enumerate()
                {
                    if let Some(v) = figure(*column) {
                        p.samples[k].push(v);
                    }
                }
                p.reached += usize::from(figure(TARGET_REACHED) == Some(1.0));
            }
        }
        points
    }

    fn points_csv(&self) -> String {
        let mut h = vec!["point".to_string()];
        h.extend(self.info.axes.iter().map(|a| csv_field(&a.key)));
        h.push("seeds".into());
        for f in [
            "eval_success_rate",
            "eval_mean_return",
            "train_success_rate",
            "train_mean_return",
        ] {
            h.push(format!("{f}_mean"));
            h.push(format!("{f}_sd"));
        }
        h.push("target_reached".into());
        let mut text = h.join(",") + "\n";
        for p in self.points() {
            let mut f = vec![p.point.to_string()];
            f.extend(p.values.iter().map(|v| csv_field(v)));
            f.push(p.seeds.to_string());
            for s in &p.samples {
                let (m, sd) = mean_sd(s);
                f.push(m.map_or(String::new(), |m| m.to_string()));
                f.push(sd.map_or(String::new(), |sd| sd.to_string()));
            }
            f.push(p.reached.to_string());
            text += &(f.join(",") + "\n");
        }
        text
    }

    /// The printed table: a line per grid point, the best eval success rate marked.
    pub fn report(&self) -> String {
        let points = self.points();
        let keys: Vec<&str> = self.info.axes.iter().map(|a| a.key.as_str()).collect();
        let widths: Vec<usize> = keys
            .iter()
            .enumerate()
            .map(|(i, k)| {
                points
                    .iter()
                    .map(|p| p.values[i].len())
                    .chain([k.len()])
                    .max()
                    .unwrap_or(1)
            })
            .collect();
        let best = points
            .iter()
            .filter_map(|p| mean_sd(&p.samples[0]).0.map(|m| (p.point, m)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(point, _)| point);
        let mut out = format!(
            "{}: {} cells ({} points x {} seeds){}\n",
            self.info.name,
            self.rows.len(),
            points.len(),
            self.info.seeds,
            if self.info.shard == Shard::ALL {
                String::new()
            } else {
                format!(", shard {}", self.info.shard)
            }
        );
        let mut head = String::from("   ");
        for (k, w) in keys.iter().zip(&widths) {
            head += &format!("{k:>w$}  ");
        }
        head += "seeds  eval success (sd)  eval return (sd)  train success  reached";
        out += &head;
        out += "\n";
        for p in &points {
            let mut line = String::from(if Some(p.point) == best { " * " } else { "   " });
            for (v, w) in p.values.iter().zip(&widths) {
                line += &format!("{v:>w$}  ");
            }
            let show = |s: &[f64]| match mean_sd(s) {
                (Some(m), Some(sd)) => format!("{m:.3} ({sd:.3})"),
                _ => "-".into(),
            };
            line += &format!(
                "{:>5}  {:>17}  {:>16}  {:>13}  {:>7}",
                p.seeds,
                show(&p.samples[0]),
                show(&p.samples[1]),
                mean_sd(&p.samples[2])
                    .0
                    .map_or("-".into(), |m| format!("{m:.3}")),
                format!("{}/{}", p.reached, p.seeds)
            );
            out += line.trim_end();
            out += "\n";
        }
        out
    }
}

/// A grid point's figures over its seeds: eval success, eval return, train success, train return.
#[derive(Debug, Default)]
struct Point {
    point: usize,
    values: Vec<String>,
    seeds: usize,
    samples: [Vec<f64>; 4],
    reached: usize,
}

fn mean_sd(s: &[f64]) -> (Option<f64>, Option<f64>) {
    if s.is_empty() {
        return (None, None);
    }
    let n = s.len() as f64;
    let mean = s.iter().sum::<f64>() / n;
    (
        Some(mean),
        Some((s.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt()),
    )
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The fields of a CSV line as [`csv_field`] writes them.
fn split_csv(line: &str) -> Vec<String> {
    let (mut fields, mut field, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => fields.push(std::mem::take(&mut field)),
            c => field.push(c),
        }
    }
    fields.push(field);
    fields
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_fields_round_trip() {
        for fields in [vec!["1", "a,b", "say \"x\""], vec!["", "", ""]] {
            let line = fields
                .iter()
                .map(|f| csv_field(f))
                .collect::<Vec<_>>()
                .join(",");
            assert_eq!(split_csv(&line), fields);
        }
        assert_eq!(mean_sd(&[1.0, 3.0]), (Some(2.0), Some(1.0)));
    }
}
