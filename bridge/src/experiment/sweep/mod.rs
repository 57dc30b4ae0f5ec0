//! Sweeps: an experiment run over a grid of parameter values and a number of seeds, the cells in
//! parallel on the machine's cores, one slice of the cells per shard (for Slurm job arrays, Kubernetes
//! indexed Jobs), and one summary table that merges across shards.
//!
//! The cells are numbered in a fixed order (the first axis slowest, the seeds fastest), so shard `i/n`
//! (cells `i, i+n, i+2n, ...`) is the same set on every machine, and merged shards give the very table of
//! an unsharded sweep.

pub mod run;
pub mod table;

use super::config::Experiment;
use super::error::ExperimentError;
use super::overrides::{self, Assignment};
use serde::{Deserialize, Serialize};

/// The most cells one sweep may have (a grid past this is a typo, and its table would not fit memory).
pub const MAX_CELLS: usize = 100_000;

/// One parameter of the grid and the values it takes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// The key, as `--set` takes it.
    pub key: String,
    /// Its values, in order.
    pub values: Vec<toml::Value>,
}

/// A whole sweep: the experiment, the axes, the seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The experiment every cell starts from.
    pub base: Experiment,
    /// The grid.
    pub axes: Vec<Axis>,
    /// Seeds per grid point: the experiment's seed and the ones after it.
    pub seeds: u64,
}

/// One run of the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// Its number in the sweep's order, from 0.
    pub index: usize,
    /// Its grid point's number, from 0.
    pub point: usize,
    /// The value of each axis.
    pub values: Vec<toml::Value>,
    /// Its seed.
    pub seed: u64,
}

/// A slice of the cells: `index` of `count` (from 0, as `SLURM_ARRAY_TASK_ID` with `--array=0-(n-1)` and
/// `JOB_COMPLETION_INDEX` count).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, `0..count`.
    pub index: usize,
    /// Shards in all.
    pub count: usize,
}

impl Shard {
    /// The whole sweep as one shard.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// `i/n`.
    pub fn parse(text: &str) -> Result<Self, ExperimentError> {
        let bad = |reason: &str| ExperimentError::BadOverride {
            arg: format!("--shard {text}"),
            reason: reason.into(),
        };
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| bad("expected i/n, for example 0/4"))?;
        let (index, count) = (i.trim().parse::<usize>(), n.trim().parse::<usize>());
        match (index, count) {
            (Ok(index), Ok(count)) if count > 0 && index < count => Ok(Self { index, count }),
            (Ok(_), Ok(_)) => Err(bad("need 0 <= i < n")),
            _ => Err(bad("i and n must be whole numbers")),
        }
    }

    /// Whether `cell` belongs to this shard.
    pub fn has(&self, cell: usize) -> bool {
        cell % self.count == self.index
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Sweep {
    /// The sweep of `base`: the command line's axes (`KEY=V1,V2`) if any are given, else the `[sweep]`
    /// table's grid; the command line's seeds, else the table's, else 1.
    pub fn new(
        base: Experiment,
        cli_axes: Vec<(String, Vec<toml::Value>)>,
        cli_seeds: Option<u64>,
    ) -> Result<Self, ExperimentError> {
        let spec = base.body.sweep.clone().unwrap_or_default();
        let mut axes: Vec<Axis> = Vec::new();
        for (key, value) in spec.grid {
            let values = match value {
                toml::Value::Array(values) => values,
                one => vec![one],
            };
            axes.push(Axis { key, values });
        }
        if !cli_axes.is_empty() {
            // The command line states the whole grid: mixing it with the file's would make axes that
            // overwrite each other (temperature and temperature.end).
            axes = cli_axes
                .into_iter()
                .map(|(key, values)| Axis { key, values })
                .collect();
        }
        let seeds = cli_seeds.or(spec.seeds).unwrap_or(1);
        let sweep = Self { base, axes, seeds };
        let bad = |reason: String| ExperimentError::BadOverride {
            arg: "the sweep".into(),
            reason,
        };
        if seeds == 0 {
            return Err(bad("--seeds must be at least 1".into()));
        }
        if let Some(axis) = sweep.axes.iter().find(|a| a.values.is_empty()) {
            return Err(bad(format!("axis {} has no values", axis.key)));
        }
        let cells = sweep
            .axes
            .iter()
            .try_fold(seeds as usize, |n, a| n.checked_mul(a.values.len()));
        if cells.is_none_or(|n| n > MAX_CELLS) {
            return Err(bad(format!(
                "more than {MAX_CELLS} cells: make the grid smaller or shard it into sweeps"
            )));
        }
        if i64::try_from(sweep.base.body.seed.saturating_add(seeds)).is_err() {
            return Err(bad("the seeds run past the largest TOML integer".into()));
        }
        Ok(sweep)
    }

    /// Grid points (value combinations).
    pub fn points(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// Every cell, in the sweep's order.
    pub fn cells(&self) -> Vec<Cell> {
        let mut cells = Vec::with_capacity(self.points() * self.seeds as usize);
        for point in 0..self.points() {
            let mut rest = point;
            let mut values = vec![toml::Value::Boolean(false); self.axes.len()];
            for (i, axis) in self.axes.iter().enumerate().rev() {
                values[i] = axis.values[rest % axis.values.len()].clone();
                rest /= axis.values.len();
            }
            for k in 0..self.seeds {
                let index = cells.len();
                cells.push(Cell {
                    index,
                    point,
                    values: values.clone(),
                    seed: self.base.body.seed + k,
                });
            }
        }
        cells
    }

    /// The experiment of one cell, checked as a file is.
    pub fn experiment(&self, cell: &Cell) -> Result<Experiment, ExperimentError> {
        let mut changes: Vec<Assignment> = self
            .axes
            .iter()
            .zip(&cell.values)
            .map(|(axis, value)| Assignment {
                key: axis.key.clone(),
                value: value.clone(),
            })
            .collect();
        let seed = i64::try_from(cell.seed).map_err(|_| ExperimentError::BadOverride {
            arg: format!("seed={}", cell.seed),
            reason: "past the largest TOML integer".into(),
        })?;
        changes.push(Assignment {
            key: "seed".into(),
            value: toml::Value::Integer(seed),
        });
        overrides::apply(&self.base, &changes, &format!("sweep cell {}", cell.index))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::defaults::lake_experiment as default_experiment;

    #[test]
    fn cells_run_through_the_grid_with_the_seeds_fastest() {
        let axes = vec![
            (
                "alpha".to_string(),
                vec![toml::Value::Float(0.1), toml::Value::Float(0.5)],
            ),
            (
                "world.slippery".to_string(),
                vec![toml::Value::Boolean(true), toml::Value::Boolean(false)],
            ),
        ];
        let mut base = default_experiment().unwrap();
        base.body.sweep = None;
        let sweep = Sweep::new(base, axes, Some(2)).unwrap();
        let cells = sweep.cells();
        assert_eq!(cells.len(), 8);
        assert_eq!((cells[1].point, cells[1].seed), (0, 2));
        assert_eq!(
            cells[2].values,
            vec![toml::Value::Float(0.1), toml::Value::Boolean(false)]
        );
        assert_eq!(
            cells[7].values,
            vec![toml::Value::Float(0.5), toml::Value::Boolean(false)]
        );
        let exp = sweep.experiment(&cells[7]).unwrap();
        assert_eq!(exp.learner.params["alpha"].as_float(), Some(0.5));
        assert_eq!(exp.world.params["slippery"].as_bool(), Some(false));
        assert_eq!(exp.body.seed, 2);
        let shard = Shard::parse("1/3").unwrap();
        assert_eq!(
            (0..8).filter(|c| shard.has(*c)).collect::<Vec<_>>(),
            vec![1, 4, 7]
        );
        assert!(
            Shard::parse("3/3").is_err()
                && Shard::parse("x").is_err()
                && Shard::parse("0/0").is_err()
        );
    }

    #[test]
    fn the_files_sweep_table_is_the_default_grid() {
        let sweep = Sweep::new(default_experiment().unwrap(), Vec::new(), None).unwrap();
        assert_eq!((sweep.points(), sweep.seeds), (9, 10));
        let overridden = Sweep::new(
            default_experiment().unwrap(),
            vec![("alpha".into(), vec![toml::Value::Float(0.2)])],
            Some(1),
        )
        .unwrap();
        assert_eq!(overridden.points(), 1);
    }
}
