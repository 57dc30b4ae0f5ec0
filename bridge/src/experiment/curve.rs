//! The learning curve in bounded memory: the last `window` episodes for the moving averages, and a
//! thinned series for the plot (every episode while there are few, then every 2nd, 4th, ...), whatever
//! the run's length. `curve.csv` has every episode and is read back, streaming, on resume.

use super::error::ExperimentError;
use std::collections::VecDeque;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

/// Points of the plotted series past which it is thinned to every other point.
pub const MAX_POINTS: usize = 4000;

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

/// A plotted point: an episode, its return and the moving averages at it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    /// Episode number.
    pub episode: u64,
    /// Its return.
    pub ret: f64,
    /// Mean return over the window ending at it.
    pub mean_return: f64,
    /// Success rate over the window ending at it.
    pub success_rate: f64,
}

/// The learning curve so far.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    window: usize,
    recent: VecDeque<EpisodeRecord>,
    points: Vec<CurvePoint>,
    /// Episodes between two kept points (a power of two).
    stride: u64,
    last: Option<CurvePoint>,
}

impl Curve {
    /// An empty curve with moving averages over `window` episodes.
    pub fn new(window: usize) -> Self {
        let window = window.max(1);
        Self {
            window,
            recent: VecDeque::with_capacity(window),
            points: Vec::new(),
            stride: 1,
            last: None,
        }
    }

    /// Add the next episode; returns its point (with the moving averages).
    pub fn push(&mut self, r: EpisodeRecord) -> CurvePoint {
        if self.recent.len() == self.window {
            self.recent.pop_front();
        }
        self.recent.push_back(r);
        let (mean_return, success_rate) = self.figures();
        let point = CurvePoint {
            episode: r.episode,
            ret: r.ret,
            mean_return,
            success_rate,
        };
        if r.episode % self.stride == 0 {
            self.points.push(point);
            if self.points.len() >= 2 * MAX_POINTS {
                self.stride *= 2;
                let stride = self.stride;
                self.points.retain(|p| p.episode % stride == 0);
            }
        }
        self.last = Some(point);
        point
    }

    /// Mean return and success rate over the window. The sum runs in episode order over the window's
    /// records each time, so a resumed run's figures are an unbroken run's.
    pub fn figures(&self) -> (f64, f64) {
        if self.recent.is_empty() {
            return (0.0, 0.0);
        }
        let n = self.recent.len() as f64;
        let ret: f64 = self.recent.iter().map(|r| r.ret).sum();
        let wins = self.recent.iter().filter(|r| r.success).count() as f64;
        (ret / n, wins / n)
    }

    /// Episodes in the window now (at most `window`).
    pub fn in_window(&self) -> usize {
        self.recent.len()
    }

    /// Episodes recorded.
    pub fn episodes(&self) -> u64 {
        self.last.map_or(0, |p| p.episode)
    }

    /// The last episode's point.
    pub fn last(&self) -> Option<CurvePoint> {
        self.last
    }

    /// The series to plot, in order, the last episode included; and whether it holds every episode.
    pub fn series(&self) -> (Vec<CurvePoint>, bool) {
        let mut points = self.points.clone();
        if let Some(last) = self
            .last
            .filter(|l| points.last().is_none_or(|p| p.episode != l.episode))
        {
            points.push(last);
        }
        (points, self.stride == 1)
    }

    /// The `curve.csv` line of an episode and its point.
    pub fn csv_line(r: &EpisodeRecord, p: &CurvePoint) -> String {
        format!(
            "{},{},{},{},{},{},{}",
            r.episode,
            r.end_step,
            r.length,
            r.ret,
            u8::from(r.success),
            p.mean_return,
            p.success_rate
        )
    }

    /// The curve of a `curve.csv` this runner wrote, replayed up to byte `len` (the checkpoint's
    /// length), line by line.
    pub fn read_csv(path: &Path, len: u64, window: usize) -> Result<Self, ExperimentError> {
        let file = std::fs::File::open(path).map_err(ExperimentError::io("reading", path))?;
        let mut curve = Self::new(window);
        let mut read = 0u64;
        for (i, line) in BufReader::new(file.take(len)).lines().enumerate() {
            let line = line.map_err(ExperimentError::io("reading", path))?;
            read += line.len() as u64 + 1;
            if i == 0 {
                continue;
            }
            let record = parse(&line)
                .ok_or_else(|| damaged(path, &format!("line {} is not a curve line", i + 1)))?;
            if record.episode != curve.episodes() + 1 {
                return Err(damaged(
                    path,
                    &format!(
                        "line {} is episode {}, not the next one",
                        i + 1,
                        record.episode
                    ),
                ));
            }
            curve.push(record);
        }
        if read != len {
            return Err(damaged(path, "shorter than its checkpoint says"));
        }
        Ok(curve)
    }
}

fn parse(line: &str) -> Option<EpisodeRecord> {
    let f: Vec<&str> = line.split(',').collect();
    let int = |k: usize| f.get(k).and_then(|v| v.parse::<u64>().ok());
    Some(EpisodeRecord {
        episode: int(0)?,
        end_step: int(1)?,
        length: int(2)?,
        ret: f.get(3)?.parse().ok()?,
        success: int(4)? == 1,
    })
}

fn damaged(path: &Path, why: &str) -> ExperimentError {
    ExperimentError::run_dir(
        path.parent().unwrap_or(Path::new(".")),
        format!(
            "{} is damaged ({why}): start the run again with another --out",
            path.display()
        ),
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
        let mut curve = Curve::new(2);
        assert_eq!(curve.figures(), (0.0, 0.0));
        let p = curve.push(rec(1, 0.0));
        assert_eq!(Curve::csv_line(&rec(1, 0.0), &p), "1,3,3,0,0,0,0");
        for e in 2..=5 {
            curve.push(rec(e, if e > 3 { 1.0 } else { 0.0 }));
        }
        assert_eq!(curve.figures(), (1.0, 1.0));
        assert_eq!((curve.in_window(), curve.episodes()), (2, 5));
    }

    #[test]
    fn a_long_curve_is_thinned_but_keeps_its_ends() {
        let mut curve = Curve::new(10);
        let n = 10 * MAX_POINTS as u64 + 3;
        for e in 1..=n {
            curve.push(rec(e, (e % 2) as f64));
        }
        let (series, every) = curve.series();
        assert!(!every);
        assert!(
            series.len() < 2 * MAX_POINTS && series.len() >= MAX_POINTS,
            "{}",
            series.len()
        );
        assert_eq!(series.last().unwrap().episode, n);
        assert!(series.windows(2).all(|w| w[0].episode < w[1].episode));
    }
}
