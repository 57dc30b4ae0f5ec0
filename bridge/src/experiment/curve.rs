//! The learning curve: one record per episode, its moving averages, and `curve.csv` read back on resume.

use super::error::ExperimentError;
use std::path::Path;

/// One finished episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpisodeRecord {
    /// Episode number, from 1.
    pub episode: u64,
    /// Steps taken in the run when it ended.
    pub end_step: u64,
    /// Its steps.
    pub length: u64,
    /// Sum of its rewards.
    pub ret: f64,
    /// It ended in success: terminated by the world (not cut by a time limit) with a positive last
    /// reward (FrozenLake's goal, Taxi's correct drop-off).
    pub success: bool,
}

/// Mean return and success rate of the last `window` records of `records` (all of them if fewer). The
/// sum runs in episode order over the window each time, so the figures are the same whether the records
/// came from one run or from a resumed one.
pub fn window_figures(records: &[EpisodeRecord], window: usize) -> (f64, f64) {
    let last = &records[records.len().saturating_sub(window)..];
    if last.is_empty() {
        return (0.0, 0.0);
    }
    let n = last.len() as f64;
    let ret: f64 = last.iter().map(|r| r.ret).sum();
    let wins = last.iter().filter(|r| r.success).count() as f64;
    (ret / n, wins / n)
}

/// The `curve.csv` line of the last record (its moving averages over `window`).
pub fn csv_line(records: &[EpisodeRecord], window: usize) -> Option<String> {
    let r = records.last()?;
    let (mean, rate) = window_figures(records, window);
    Some(format!(
        "{},{},{},{},{},{mean},{rate}",
        r.episode,
        r.end_step,
        r.length,
        r.ret,
        u8::from(r.success)
    ))
}

/// The records of a `curve.csv` this runner wrote, up to byte `len` (the checkpoint's length).
pub fn read_csv(path: &Path, len: u64) -> Result<Vec<EpisodeRecord>, ExperimentError> {
    let text = std::fs::read_to_string(path).map_err(ExperimentError::io("reading", path))?;
    let text = usize::try_from(len)
        .ok()
        .and_then(|n| text.get(..n))
        .ok_or_else(|| damaged(path, "shorter than its checkpoint says"))?;
    let mut records = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let parse = |k: usize| f.get(k).and_then(|v| v.parse::<u64>().ok());
        let record = (|| {
            Some(EpisodeRecord {
                episode: parse(0)?,
                end_step: parse(1)?,
                length: parse(2)?,
                ret: f.get(3)?.parse().ok()?,
                success: parse(4)? == 1,
            })
        })()
        .ok_or_else(|| damaged(path, &format!("line {} is not a curve line", i + 1)))?;
        records.push(record);
    }
    Ok(records)
}

fn damaged(path: &Path, why: &str) -> ExperimentError {
    ExperimentError::run_dir(
        path.parent().unwrap_or(Path::new(".")),
        format!("{} is damaged ({why})", path.display()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(episode: u64, ret: f64) -> EpisodeRecord {
        EpisodeRecord {
            episode,
            end_step: episode * 3,
            length: 3,
            ret,
            success: ret > 0.0,
        }
    }

    #[test]
    fn the_window_covers_the_last_episodes() {
        let records: Vec<_> = (1..=5)
            .map(|e| rec(e, if e > 3 { 1.0 } else { 0.0 }))
            .collect();
        assert_eq!(window_figures(&records, 2), (1.0, 1.0));
        assert_eq!(window_figures(&records, 10), (0.4, 0.4));
        assert_eq!(window_figures(&[], 10), (0.0, 0.0));
        assert_eq!(csv_line(&records[..1], 2).unwrap(), "1,3,3,0,0,0,0");
    }
}
