//! A run directory: the files a run writes, written so a crash never leaves one half-written.
//!
//! | file | what |
//! |---|---|
//! | `config.toml` | the experiment, every default filled in (`tether train config.toml` runs it again) |
//! | `steps.csv` | a line per step (or per episode end): step, episode, t, state, action, reward, next_state, terminated, truncated |
//! | `curve.csv` | a line per episode: the learning curve with its moving averages |
//! | `checkpoint.json` | everything `--resume` needs: counters, the learner's and the world's saved state, the CSVs' lengths |
//! | `table.json` | the learned values (states x actions), as of the last checkpoint |
//! | `eval.csv` | a line per episode of the evaluation phase |
//! | `summary.json` | the figures, and the target's |
//! | `curve.png`, `table.png` | the learning curve; the table as a heat map with the greedy action marked |
//! | `minutes.csv`, `minutes.png` | runs with emulated time: the reward per emulated minute ([`super::minutes`]) |
//!
//! JSON and TOML files are replaced atomically (a temporary file in the same folder, synced, renamed
//! over the old one). The CSVs are appended to; a checkpoint records their lengths, and a resumed run cuts
//! them back to those lengths before it continues, so they end as an unbroken run's would.

use super::error::ExperimentError;
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The resolved experiment.
pub const CONFIG: &str = "config.toml";
/// The per-step log.
pub const STEPS: &str = "steps.csv";
/// The per-episode learning curve.
pub const CURVE: &str = "curve.csv";
/// The state to resume from.
pub const CHECKPOINT: &str = "checkpoint.json";
/// The learned table.
pub const TABLE: &str = "table.json";
/// The evaluation episodes.
pub const EVAL: &str = "eval.csv";
/// The figures.
pub const SUMMARY: &str = "summary.json";
/// The learning curve's plot.
pub const CURVE_PNG: &str = "curve.png";
/// The table's heat map.
pub const TABLE_PNG: &str = "table.png";
/// What the learner learned, as rules (learners that can say it: relational-q).
pub const RULES: &str = "rules.txt";

/// Header of `steps.csv`.
pub const STEPS_HEADER: &str = "step,episode,t,state,action,reward,next_state,terminated,truncated";
/// Header of `curve.csv`.
pub const CURVE_HEADER: &str = "episode,end_step,length,return,success,mean_return,success_rate";
/// Header of `eval.csv`.
pub const EVAL_HEADER: &str = "episode,length,return,success";

/// Write `bytes` to `path` so that readers see the old file or the new one, never a part.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ExperimentError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp"));
    let io = ExperimentError::io("writing", &tmp);
    let mut file = File::create(&tmp).map_err(io)?;
    file.write_all(bytes)
        .and_then(|()| file.sync_all())
        .map_err(ExperimentError::io("writing", &tmp))?;
    std::fs::rename(&tmp, path).map_err(ExperimentError::io("renaming into place", path))
}

/// A CSV file appended to line by line.
#[derive(Debug)]
pub struct CsvLog {
    path: PathBuf,
    out: BufWriter<File>,
}

impl CsvLog {
    /// A new file with its header line.
    pub fn create(path: &Path, header: &str) -> Result<Self, ExperimentError> {
        let file = File::create(path).map_err(ExperimentError::io("creating", path))?;
        let mut log = Self {
            path: path.into(),
            out: BufWriter::new(file),
        };
        log.line(format_args!("{header}"))?;
        Ok(log)
    }

    /// An existing file cut back to `len` bytes (what the checkpoint recorded), to append to.
    pub fn resume(path: &Path, len: u64) -> Result<Self, ExperimentError> {
        let file = OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(ExperimentError::io("opening", path))?;
        let have = file
            .metadata()
            .map_err(ExperimentError::io("reading", path))?
            .len();
        if have < len {
            return Err(ExperimentError::run_dir(
                path.parent().unwrap_or(Path::new(".")),
                format!(
                    "{} has {have} bytes, the checkpoint counted {len}: it was cut; start the run again",
                    path.display()
                ),
            ));
        }
        file.set_len(len)
            .map_err(ExperimentError::io("truncating", path))?;
        let mut out = BufWriter::new(file);
        use std::io::Seek;
        out.seek(std::io::SeekFrom::End(0))
            .map_err(ExperimentError::io("seeking", path))?;
        Ok(Self {
            path: path.into(),
            out,
        })
    }

    /// Append one line.
    pub fn line(&mut self, args: std::fmt::Arguments<'_>) -> Result<(), ExperimentError> {
        self.out
            .write_fmt(args)
            .and_then(|()| self.out.write_all(b"\n"))
            .map_err(ExperimentError::io("writing", &self.path))
    }

    /// Flush to the file and give its length (for the checkpoint).
    pub fn flush(&mut self) -> Result<u64, ExperimentError> {
        self.out
            .flush()
            .map_err(ExperimentError::io("writing", &self.path))?;
        let file = self.out.get_ref();
        file.sync_data()
            .map_err(ExperimentError::io("syncing", &self.path))?;
        Ok(file
            .metadata()
            .map_err(ExperimentError::io("reading", &self.path))?
            .len())
    }
}

/// The default run directory of an experiment: `runs/<name>-seed<seed>-<UTC time>`, with `-2`, `-3`
/// ... after it when runs started within the same second.
pub fn default_dir(name: &str, seed: u64) -> PathBuf {
    let base = format!(
        "{name}-seed{seed}-{}",
        utc_stamp(std::time::SystemTime::now())
    );
    let runs = PathBuf::from("runs");
    (1..)
        .map(|n| {
            runs.join(if n == 1 {
                base.clone()
            } else {
                format!("{base}-{n}")
            })
        })
        .find(|dir| !dir.exists())
        .unwrap_or_else(|| runs.join(base))
}

/// `YYYYMMDDTHHMMSSZ` for a time (civil date from days since 1970, Howard Hinnant's algorithm).
pub fn utc_stamp(t: std::time::SystemTime) -> String {
    const SECONDS_PER_DAY: u64 = 86_400;
    let secs = t
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (days, rest) = ((secs / SECONDS_PER_DAY) as i64, secs % SECONDS_PER_DAY);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}{month:02}{day:02}T{:02}{:02}{:02}Z",
        rest / 3600,
        rest / 60 % 60,
        rest % 60
    )
}

/// Make a fresh run directory; one that holds a run already is refused (resume it, or pick another).
pub fn create(dir: &Path) -> Result<(), ExperimentError> {
    if dir.join(CONFIG).exists() {
        return Err(ExperimentError::run_dir(
            dir,
            "it holds a run already: continue it with `tether train --resume DIR`, or give another --out",
        ));
    }
    std::fs::create_dir_all(dir).map_err(ExperimentError::io("creating", dir))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utc_stamps_match_known_dates() {
        let at = |s| std::time::UNIX_EPOCH + std::time::Duration::from_secs(s);
        assert_eq!(utc_stamp(at(0)), "19700101T000000Z");
        assert_eq!(utc_stamp(at(951_782_400)), "20000229T000000Z");
        assert_eq!(utc_stamp(at(1_700_000_000)), "20231114T221320Z");
    }

    #[test]
    fn a_resumed_log_is_cut_back_to_the_checkpoint() {
        let dir = std::env::temp_dir().join(format!("tether-csvlog-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("x.csv");
        let mut log = CsvLog::create(&path, "a,b").unwrap();
        log.line(format_args!("1,2")).unwrap();
        let len = log.flush().unwrap();
        log.line(format_args!("3,4")).unwrap();
        log.flush().unwrap();
        drop(log);
        let mut log = CsvLog::resume(&path, len).unwrap();
        log.line(format_args!("5,6")).unwrap();
        log.flush().unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "a,b\n1,2\n5,6\n");
        assert!(CsvLog::resume(&path, 1000).is_err());
        write_atomic(&dir.join("y.json"), b"{}").unwrap();
        assert_eq!(std::fs::read(dir.join("y.json")).unwrap(), b"{}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
