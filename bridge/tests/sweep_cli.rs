//! `tether sweep` as a user runs it: a 2 x 2 grid x 2 seeds gives one row per cell, the same table on
//! one thread or two, and shards that merge into exactly the unsharded table (and refuse to merge when
//! a shard is missing or of another sweep).

mod common;

use common::{ok, tether};
use std::path::{Path, PathBuf};

/// A small sweep of the default experiment: 2 x 2 points, 2 seeds, short runs.
const GRID: [&str; 10] = [
    "--grid",
    "alpha=0.1,0.5",
    "--grid",
    "world.slippery=true,false",
    "--seeds",
    "2",
    "--set",
    "budget.episodes=300",
    "--set",
    "eval.episodes=100",
];



/// The direct experiment these sweeps run.
const LAKE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../experiments/frozen-lake-q.toml");

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tether-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn sweep(out: &Path, extra: &[&str]) -> String {
    let mut args = vec!["sweep", LAKE, "-q", "--out", out.to_str().unwrap()];
    args.extend(GRID);
    args.extend(extra);
    ok(&tether(&args))
}

fn read(path: PathBuf) -> String {
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn a_two_by_two_grid_of_two_seeds_gives_eight_rows_and_four_points() {
    let root = scratch("grid");
    let text = sweep(&root.join("one"), &["--jobs", "1"]);
    let table = read(root.join("one/summary.csv"));
    let lines: Vec<&str> = table.lines().collect();
    assert_eq!(lines.len(), 9, "{table}");
    assert_eq!(
        lines[0],
        "cell,point,seed,alpha,world.slippery,steps,episodes,train_mean_return,train_success_rate,\
         eval_success_rate,eval_mean_return,target_reached"
    );
    for (i, line) in lines[1..].iter().enumerate() {
        assert!(
            line.starts_with(&format!("{i},{},{},", i / 2, 1 + i % 2)),
            "{line}"
        );
    }
    assert!(
        lines[3].contains(",0.1,false,") && lines[8].contains(",0.5,false,"),
        "{table}"
    );
    assert_eq!(read(root.join("one/points.csv")).lines().count(), 5);
    assert!(text.contains("8 cells (4 points x 2 seeds)"), "{text}");
    // The not-slippery lake is learned by every cell with alpha 0.5: its eval success rate is 1.
    let rate = |line: &str| line.split(',').nth(9).unwrap().parse::<f64>().unwrap();
    assert_eq!(rate(lines[7]), 1.0, "{table}");
    assert_eq!(rate(lines[8]), 1.0, "{table}");
    // Two threads: the same table, whatever order the cells finish in.
    sweep(&root.join("two"), &["--jobs", "2"]);
    assert_eq!(table, read(root.join("two/summary.csv")));
}

#[test]
fn shards_merge_into_the_unsharded_table() {
    let root = scratch("shards");
    sweep(&root.join("all"), &[]);
    let shards: Vec<PathBuf> = (0..3).map(|i| root.join(format!("shard{i}"))).collect();
    for (i, dir) in shards.iter().enumerate() {
        let text = sweep(dir, &["--shard", &format!("{i}/3")]);
        assert!(text.contains(&format!("shard {i}/3")), "{text}");
    }
    assert_eq!(read(shards[0].join("summary.csv")).lines().count(), 1 + 3);
    let merged = root.join("merged");
    let mut args = vec!["sweep", "--merge"];
    args.extend(shards.iter().map(|s| s.to_str().unwrap()));
    args.extend(["--out", merged.to_str().unwrap()]);
    let text = ok(&tether(&args));
    assert!(text.contains("8 cells (4 points x 2 seeds)"), "{text}");
    for f in ["summary.csv", "points.csv"] {
        assert_eq!(read(root.join("all").join(f)), read(merged.join(f)), "{f}");
    }

    // A shard missing, or a shard of another sweep: refused, saying why.
    let out = tether(&[
        "sweep",
        "--merge",
        shards[0].to_str().unwrap(),
        shards[1].to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("2 of 8 cells are missing"));
    let other = root.join("other");
    let mut args = vec![
        "sweep",
        LAKE,
        "-q",
        "--out",
        other.to_str().unwrap(),
        "--shard",
        "2/3",
    ];
    args.extend(GRID);
    args.extend(["--set", "gamma=0.9"]);
    ok(&tether(&args));
    let out = tether(&[
        "sweep",
        "--merge",
        shards[0].to_str().unwrap(),
        shards[1].to_str().unwrap(),
        other.to_str().unwrap(),
        "--out",
        root.join("bad").to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("another sweep"));
}

#[test]
fn bad_sweeps_are_errors_before_anything_runs() {
    let root = scratch("bad");
    for (args, says) in [
        (vec!["--grid", "alpah=0.1,0.2"], "alpah"),
        (vec!["--grid", "alpha=0.1,7"], "learner.alpha"),
        (vec!["--shard", "3/3"], "0 <= i < n"),
        (vec!["--seeds", "0"], "at least 1"),
    ] {
        let mut all = vec!["sweep", LAKE, "-q", "--out", root.to_str().unwrap()];
        all.extend(args.iter().copied());
        let out = tether(&all);
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
    }
    assert!(!root.join("summary.csv").exists());
}
