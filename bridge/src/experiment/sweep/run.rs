//! Running a sweep's cells (one shard of them) in parallel.

use super::{Cell, Shard, Sweep};
use crate::experiment::config::Experiment;
use crate::experiment::direct::DirectRun;
use crate::experiment::error::ExperimentError;
use crate::experiment::monitor::Silent;
use crate::experiment::summary::Summary;
use rayon::prelude::*;
use std::path::Path;

/// Folder of a sweep's output that holds each cell's run directory, with `keep_runs`.
pub const CELLS_DIR: &str = "cells";

/// A cell and what its run reported.
#[derive(Debug, Clone, PartialEq)]
pub struct CellResult {
    /// The cell.
    pub cell: Cell,
    /// Its run's summary.
    pub summary: Summary,
}

/// The cells of `shard` with their experiments, each checked as a file is (so a bad value fails at once,
/// not mid-sweep).
pub fn prepare(sweep: &Sweep, shard: Shard) -> Result<Vec<(Cell, Experiment)>, ExperimentError> {
    sweep
        .cells()
        .into_iter()
        .filter(|c| shard.has(c.index))
        .map(|c| {
            let exp = sweep.experiment(&c)?;
            Ok((c, exp))
        })
        .collect()
}

/// Run prepared cells on `jobs` threads; with `keep_runs`, each cell writes its run directory under
/// `keep_runs/cells/<index>/`. `done` is called as each cell finishes (from the worker threads). The
/// results come back in the sweep's order, whatever order the cells finished in.
pub fn run(
    cells: Vec<(Cell, Experiment)>,
    jobs: usize,
    keep_runs: Option<&Path>,
    done: &(dyn Fn(&CellResult) + Sync),
) -> Result<Vec<CellResult>, ExperimentError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| ExperimentError::BadOverride {
            arg: format!("--jobs {jobs}"),
            reason: e.to_string(),
        })?;
    pool.install(|| {
        cells
            .into_par_iter()
            .map(|(cell, exp)| {
                let mut run = match keep_runs {
                    Some(dir) => {
                        DirectRun::create(&exp, &dir.join(CELLS_DIR).join(cell.index.to_string()))?
                    }
                    None => DirectRun::in_memory(&exp)?,
                };
                run.learn(&mut Silent, None)?;
                let summary = run.finish(&mut Silent)?;
                let result = CellResult { cell, summary };
                done(&result);
                Ok(result)
            })
            .collect::<Result<Vec<_>, ExperimentError>>()
    })
}
