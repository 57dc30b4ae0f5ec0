//! `tether train` and `tether eval` as a user runs them: the run directory's files, byte-identical
//! reruns for a seed, a resumed run equal to an unbroken one (paused, and killed), errors that name the
//! key, and the default experiment learning the slippery lake.

mod common;

use common::{ok, tether};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// Files every finished run directory holds.
const RUN_FILES: [&str; 9] = [
    "config.toml",
    "steps.csv",
    "curve.csv",
    "checkpoint.json",
    "table.json",
    "eval.csv",
    "summary.json",
    "curve.png",
    "table.png",
];
/// Files that must be the same, byte for byte, for the same seed (the plots aside: the font may differ).
const DETERMINISTIC: [&str; 7] = [
    "config.toml",
    "steps.csv",
    "curve.csv",
    "eval.csv",
    "table.json",
    "summary.json",
    "checkpoint.json",
];
/// A short run of the default experiment.
const SHORT: [&str; 6] = [
    "--set",
    "budget.episodes=600",
    "--set",
    "eval.episodes=200",
    "--set",
    "log.checkpoint_every=100",
];

/// The direct experiment these tests run (the default, `tether train` with no file, is the on-device
/// main job: see `the_default_runs_compact_q_on_the_emulated_pic`).
const LAKE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../experiments/frozen-lake-q.toml");



fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tether-train-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn train(out: &Path, extra: &[&str]) -> String {
    let mut args = vec!["train", LAKE, "-q", "--out", out.to_str().unwrap()];
    args.extend(SHORT);
    args.extend(extra);
    ok(&tether(&args))
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap()
}

fn same_files(a: &Path, b: &Path) {
    for f in DETERMINISTIC {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(
            x == y,
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

#[test]
fn a_run_writes_every_file_of_its_directory() {
    let dir = scratch("files").join("run");
    let text = train(&dir, &[]);
    for f in RUN_FILES {
        let len = std::fs::metadata(dir.join(f)).map(|m| m.len()).unwrap_or(0);
        assert!(len > 0, "{f} missing or empty");
    }
    for png in ["curve.png", "table.png"] {
        assert_eq!(
            &std::fs::read(dir.join(png)).unwrap()[..8],
            b"\x89PNG\r\n\x1a\n",
            "{png}"
        );
    }
    let s = summary(&dir);
    assert_eq!(
        (s["episodes"].as_u64(), s["complete"].as_bool()),
        (Some(600), Some(true))
    );
    let curve = std::fs::read_to_string(dir.join("curve.csv")).unwrap();
    assert_eq!(curve.lines().count(), 601);
    assert!(curve.starts_with("episode,end_step,length,return,success,mean_return,success_rate\n"));
    let steps = std::fs::read_to_string(dir.join("steps.csv")).unwrap();
    assert_eq!(
        steps.lines().count() as u64 - 1,
        s["steps"].as_u64().unwrap()
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("eval.csv"))
            .unwrap()
            .lines()
            .count(),
        201
    );
    // The resolved config runs again as a file, and says everything.
    let config = std::fs::read_to_string(dir.join("config.toml")).unwrap();
    for key in [
        "slippery = true",
        "episodes = 600",
        "checkpoint_every = 100",
        "greedy = true",
        "window = 100",
    ] {
        assert!(config.contains(key), "config.toml lacks {key}:\n{config}");
    }
    assert!(text.contains("evaluation, 200 greedy episodes"), "{text}");
    assert!(text.contains("target eval.success_rate 0.740"), "{text}");
    // A directory that holds a run is not overwritten.
    let again = tether(&["train", LAKE, "-q", "--out", dir.to_str().unwrap()]);
    assert!(!again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("--resume"));
}

#[test]
fn the_same_seed_gives_byte_identical_files_and_another_seed_does_not() {
    let root = scratch("seed");
    let (a, b, c) = (root.join("a"), root.join("b"), root.join("c"));
    train(&a, &["--seed", "5"]);
    train(&b, &["--seed", "5"]);
    train(&c, &["--seed", "6"]);
    same_files(&a, &b);
    assert_ne!(
        std::fs::read(a.join("steps.csv")).unwrap(),
        std::fs::read(c.join("steps.csv")).unwrap()
    );
}

#[test]
fn a_paused_run_resumed_ends_as_an_unbroken_one() {
    let root = scratch("pause");
    let (whole, parts) = (root.join("whole"), root.join("parts"));
    train(&whole, &[]);
    let first = train(&parts, &["--pause-after", "250"]);
    assert!(first.contains("paused"), "{first}");
    let ck: serde_json::Value =
        serde_json::from_slice(&std::fs::read(parts.join("checkpoint.json")).unwrap()).unwrap();
    assert_eq!(
        (ck["episodes"].as_u64(), ck["complete"].as_bool()),
        (Some(250), Some(false))
    );
    // A second pause that is not on a checkpoint boundary, then the rest.
    ok(&tether(&[
        "train",
        "-q",
        "--resume",
        parts.to_str().unwrap(),
        "--pause-after",
        "33",
    ]));
    ok(&tether(&[
        "train",
        "-q",
        "--resume",
        parts.to_str().unwrap(),
    ]));
    same_files(&whole, &parts);
    // Resuming a finished run redoes only its reports.
    let again = ok(&tether(&[
        "train",
        "-q",
        "--resume",
        parts.to_str().unwrap(),
    ]));
    assert!(again.contains("evaluation"), "{again}");
    same_files(&whole, &parts);
}

#[test]
fn a_killed_run_resumed_ends_as_an_unbroken_one() {
    let root = scratch("kill");
    let (whole, killed) = (root.join("whole"), root.join("killed"));
    let long = [
        "--set",
        "budget.episodes=6000",
        "--set",
        "eval.episodes=50",
        "--set",
        "log.checkpoint_every=50",
    ];
    let mut args = vec!["train", LAKE, "-q", "--out", whole.to_str().unwrap()];
    args.extend(long);
    ok(&tether(&args));
    let mut args = vec!["train", LAKE, "-q", "--out", killed.to_str().unwrap()];
    args.extend(long);
    let mut child = Command::new(env!("CARGO_BIN_EXE_tether"))
        .args(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Kill it once it has checkpointed past the start (or let it finish if it is quicker than the poll).
    let episodes = |dir: &Path| -> u64 {
        let text = std::fs::read(dir.join("checkpoint.json")).unwrap_or_default();
        serde_json::from_slice::<serde_json::Value>(&text)
            .ok()
            .and_then(|v| v["episodes"].as_u64())
            .unwrap_or(0)
    };
    while episodes(&killed) < 100 && child.try_wait().unwrap().is_none() {
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    let _ = child.kill();
    child.wait().unwrap();
    ok(&tether(&[
        "train",
        "-q",
        "--resume",
        killed.to_str().unwrap(),
    ]));
    same_files(&whole, &killed);
}

#[test]
fn eval_runs_the_saved_policy_and_prints_the_runs_figures() {
    let dir = scratch("eval").join("run");
    train(&dir, &[]);
    let s = summary(&dir);
    let out = ok(&tether(&["eval", dir.to_str().unwrap(), "--json"]));
    let figures: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        figures, s["eval"],
        "tether eval with the run's seed repeats its evaluation"
    );
    let text = ok(&tether(&[
        "eval",
        dir.to_str().unwrap(),
        "--episodes",
        "50",
        "--seed",
        "3",
    ]));
    assert!(text.contains("50 greedy episodes: success rate"), "{text}");
    let missing = tether(&["eval", dir.parent().unwrap().to_str().unwrap()]);
    assert!(!missing.status.success());
}

#[test]
fn a_malformed_experiment_is_an_error_that_names_the_file_line_and_key() {
    let root = scratch("bad");
    let text = include_str!("../../experiments/frozen-lake-q.toml");
    let cases = [
        ("alpha = 0.1", "alpha = \"fast\"", "key `learner.alpha`"),
        ("slippery = true", "slipery = true", "key `world.slipery`"),
        ("episodes = 10000", "episodes = -1", "key `budget.episodes`"),
        ("gamma = 0.99", "gamma = ", "key `learner.gamma`"),
        ("alpha = 0.1", "alpha = 3.0", "key `learner.alpha`"),
    ];
    for (from, to, key) in cases {
        let file = root.join("x.toml");
        let bad = text.replacen(from, to, 1);
        std::fs::write(&file, &bad).unwrap();
        let out = tether(&[
            "train",
            "-q",
            file.to_str().unwrap(),
            "--out",
            root.join("never").to_str().unwrap(),
        ]);
        assert!(!out.status.success(), "{to}");
        let err = String::from_utf8_lossy(&out.stderr);
        let line = bad.lines().position(|l| l.contains(to.trim())).unwrap() + 1;
        assert!(
            err.contains(&format!("{}:{line}:", file.display())),
            "{to}: {err}"
        );
        assert!(err.contains(key), "{to}: {err}");
        assert!(
            !root.join("never").exists(),
            "no run directory for a bad file"
        );
    }
    let out = tether(&["train", LAKE, "-q", "--set", "alpah=0.2"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("alpah"));
}

#[test]
fn plan_prints_the_resolved_default_and_list_the_registry() {
    let default = ok(&tether(&["train", "--plan"]));
    assert!(default.contains("name = \"alice-compact-q\""), "{default}");
    assert!(default.contains("kind = \"on-device\""), "{default}");
    let plan = ok(&tether(&["train", LAKE, "--plan"]));
    assert!(plan.contains("name = \"frozen-lake-q\""), "{plan}");
    assert!(
        plan.contains("# plan: q-learning (direct) learns on frozen-lake for 10000 episodes (the first reached), then 1000 episodes"),
        "{plan}"
    );
    let list = ok(&tether(&["train", "--list"]));
    assert!(
        list.contains("frozen-lake") && list.contains("q-learning"),
        "{list}"
    );
    assert!(list.contains("  float-q          firmware/float-q") && list.contains("alice-x-maze"), "{list}");
}

/// experiments/frozen-lake-q.toml: Q-learning reaches the goal of the slippery lake about as often as the
/// best stationary policy (0.740); a random policy does 1.5 % of the time. Seed 1 gives 0.760 over the
/// 1000 greedy evaluation episodes.
#[test]
fn q_learning_learns_the_slippery_lake_near_the_optimum() {
    let dir = scratch("default").join("run");
    let text = ok(&tether(&[
        "train",
        LAKE,
        "-q",
        "--out",
        dir.to_str().unwrap(),
        "--set",
        "log.plots=false",
    ]));
    let s = summary(&dir);
    let rate = s["eval"]["success_rate"].as_f64().unwrap();
    assert!(rate > 0.68, "eval success rate {rate}\n{text}");
    assert_eq!(s["target"]["reached"].as_bool(), Some(true), "{text}");
}

#[test]
fn plots_are_drawn_without_a_font_too() {
    let dir = scratch("nofont").join("run");
    let mut args = vec!["train", LAKE, "-q", "--out", dir.to_str().unwrap()];
    args.extend(SHORT);
    let out = Command::new(env!("CARGO_BIN_EXE_tether"))
        .args(&args)
        .env("TETHER_FONT", "none")
        .output()
        .unwrap();
    ok(&out);
    for png in ["curve.png", "table.png"] {
        assert_eq!(
            &std::fs::read(dir.join(png)).unwrap()[..8],
            b"\x89PNG\r\n\x1a\n",
            "{png}"
        );
    }
}

#[test]
fn a_damaged_run_directory_is_refused_with_what_to_do() {
    let dir = scratch("damaged").join("run");
    train(&dir, &["--pause-after", "200"]);
    let curve = dir.join("curve.csv");
    let text = std::fs::read_to_string(&curve).unwrap();
    std::fs::write(&curve, &text[..text.len() / 2]).unwrap();
    let out = tether(&["train", "-q", "--resume", dir.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("curve.csv") && err.contains("start the run again"),
        "{err}"
    );
    std::fs::write(dir.join("checkpoint.json"), b"{ not json").unwrap();
    let err = String::from_utf8_lossy(
        &tether(&["train", "-q", "--resume", dir.to_str().unwrap()]).stderr,
    )
    .into_owned();
    assert!(err.contains("checkpoint.json is damaged"), "{err}");
}

/// The main job, `tether train` with no file, shortened: compact-q learning on the emulated PIC16F877 in
/// the X-maze, supervised over the protocol; the run directory holds the device's per-minute record,
/// its table and the firmware that ran.
#[test]
fn the_default_runs_compact_q_on_the_emulated_pic() {
    let dir = scratch("main-job").join("run");
    let text = ok(&tether(&[
        "train",
        "-q",
        "--out",
        dir.to_str().unwrap(),
        "--set",
        "budget.minutes=4",
        "--set",
        "eval.minutes=2",
    ]));
    assert!(text.contains("alice-compact-q: compact-q on alice-x-maze (seed 1), 4 minutes of learning"), "{text}");
    for file in ["config.toml", "minutes.csv", "minutes.png", "table.json", "table.png", "summary.json", "firmware.hex"] {
        assert!(dir.join(file).is_file(), "{file} missing\n{text}");
    }
    let minutes = std::fs::read_to_string(dir.join("minutes.csv")).unwrap();
    let lines: Vec<&str> = minutes.lines().collect();
    assert_eq!(lines.len(), 1 + 6, "{minutes}");
    assert!(lines[1].starts_with("1,") && lines[1].ends_with(",learn") && lines[6].ends_with(",test"), "{minutes}");
    let s = summary(&dir);
    assert_eq!(s["kind"], "on-device");
    assert_eq!(s["episodes"], 4);
    let table: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("table.json")).unwrap()).unwrap();
    assert_eq!(table["device_cells"].as_array().unwrap().len(), 45);
    // The robot learned something a random walk (about -10 a minute here) does not earn.
    assert!(s["train"]["mean_return"].as_f64().unwrap() > 50.0, "{text}");
    // Not resumable, nor evaluated on the host: the learning state and the policy are on the chip.
    let again = tether(&["train", "-q", "--resume", dir.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&again.stderr).contains("cannot be resumed"));
    let eval = tether(&["eval", dir.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&eval.stderr).contains("is an on-device run"));
}

/// experiments/alice-float-q-pic.toml: the committed float-q image on the emulated PIC, beta and tau
/// from the file; its table reads as 45 binary32 cells; a learner that is not the image's is refused
/// with what to change.
#[test]
fn float_q_runs_on_the_emulated_pic_and_a_mismatched_image_is_refused() {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../experiments/alice-float-q-pic.toml");
    let dir = scratch("float-q-pic").join("run");
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    // The file names its image relative to the repository root, where a user runs it.
    let at_root = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_tether"))
            .args(args)
            .current_dir(root)
            .env("RUST_BACKTRACE", "0")
            .stdin(Stdio::null())
            .output()
            .unwrap()
    };
    let out = at_root(&["train", file, "-q", "--out", dir.to_str().unwrap(), "--set", "budget.minutes=3", "--set", "eval.minutes=1"]);
    let text = ok(&out);
    assert!(text.contains("alice-float-q-pic: float-q on alice-x-maze (seed 1), 3 minutes of learning"), "{text}");
    let table: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("table.json")).unwrap()).unwrap();
    assert_eq!(table["device_cells"].as_array().unwrap().len(), 180);
    let values: Vec<f64> = table["table"]["values"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert_eq!(values.len(), 45);
    assert!(values.iter().any(|v| v.fract() != 0.0), "float cells, not bytes: {values:?}");
    let s = summary(&dir);
    assert!(s["train"]["mean_return"].as_f64().unwrap() > 50.0, "{text}");
    let config = std::fs::read_to_string(dir.join("config.toml")).unwrap();
    assert!(config.contains("beta = 0.2") && config.contains("tau = 0.5"), "{config}");

    let wrong_dir = scratch("float-q-wrong").join("run");
    let wrong = at_root(&["train", "-q", "--out", wrong_dir.to_str().unwrap(), "--set", "device.image=firmware/images/pic16f877/float-q.hex"]);
    assert!(!wrong.status.success());
    let err = String::from_utf8_lossy(&wrong.stderr);
    assert!(err.contains("the device runs `float-q`, the experiment's learner is `compact-q`"), "{err}");
    let bad = tether(&["train", file, "--plan", "--set", "learner.tau=3"]);
    assert!(String::from_utf8_lossy(&bad.stderr).contains("tau = 3 must be 0 ..= 2.55"), "{}", String::from_utf8_lossy(&bad.stderr));
}

/// Taxi and Holland's maze save their generators between episodes too: their runs resume exactly.
#[test]
fn taxi_and_maze_runs_resume_as_unbroken_ones() {
    for (file, episodes) in [("taxi-qlite", "200"), ("holland-pas", "40")] {
        let path = format!("{}/../experiments/{file}.toml", env!("CARGO_MANIFEST_DIR"));
        let root = scratch(&format!("resume-{file}"));
        let (whole, parts) = (root.join("whole"), root.join("parts"));
        let args = |out: &Path| -> Vec<String> {
            [&path, "-q", "--out", out.to_str().unwrap(), "--set", &format!("budget.episodes={episodes}")]
                .iter()
                .map(|s| s.to_string())
                .chain(["--set", "log.checkpoint_every=10", "--set", "eval.episodes=20", "--set", "log.plots=false"].map(String::from))
                .collect()
        };
        let run = |extra: &[&str], out: &Path| {
            let mut a: Vec<String> = vec!["train".into()];
            a.extend(args(out));
            a.extend(extra.iter().map(|s| s.to_string()));
            ok(&tether(&a.iter().map(String::as_str).collect::<Vec<_>>()))
        };
        run(&[], &whole);
        let first = run(&["--pause-after", "15"], &parts);
        assert!(first.contains("paused"), "{file}: {first}");
        ok(&tether(&["train", "-q", "--resume", parts.to_str().unwrap()]));
        same_files(&whole, &parts);
    }
}
