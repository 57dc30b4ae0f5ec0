//! `tether train experiments/qbot-qlite.toml`: the Qbot experiment runs from its file, writes its run
//! directory, learns a gait (Q-lite on 5 bins walks ~0.14 m a minute, 56 camera points), and a
//! continuous run paused and resumed ends as an unbroken one.

mod common;

use common::{ok, tether};
use std::path::{Path, PathBuf};

const QBOT: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../experiments/qbot-qlite.toml"
);
/// Files a direct run writes that must be the same, byte for byte, for the same seed.
const DETERMINISTIC: [&str; 6] = [
    "config.toml",
    "steps.csv",
    "curve.csv",
    "eval.csv",
    "table.json",
    "summary.json",
];



fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tether-qbot-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

fn summary(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).expect("summary.json parses")
}

#[test]
fn the_qlite_experiment_learns_a_gait_and_a_continuous_run_resumes_exactly() {
    let root = scratch("train");
    let run = root.join("run");
    ok(&tether(&[
        "train",
        QBOT,
        "-q",
        "--out",
        run.to_str().unwrap(),
        "--set",
        "log.plots=false",
    ]));
    let s = summary(&run);
    assert_eq!(s["world"], "qbot");
    assert_eq!(s["steps"], 3600, "30 emulated minutes at 0.5 s a step");
    // One greedy minute: over 40 camera points (0.1 m); random actions make a few either way.
    let eval = s["eval"]["mean_return"].as_f64().unwrap();
    assert!(eval > 40.0, "{s}");
    let config = std::fs::read_to_string(run.join("config.toml")).unwrap();
    assert!(
        config.contains("positions = 5") && config.contains("camera_lag_s = 0.0"),
        "{config}"
    );

    let args = |out: &Path| -> Vec<String> {
        [QBOT, "-q", "--out", out.to_str().unwrap()]
            .iter()
            .map(|s| s.to_string())
            .chain(
                [
                    "--set",
                    "world.continuous=true",
                    "--set",
                    "world.camera_lag_s=0.3",
                    "--set",
                    "budget.episodes=12",
                ]
                .map(String::from),
            )
            .chain(
                [
                    "--set",
                    "log.checkpoint_every=2",
                    "--set",
                    "log.plots=false",
                ]
                .map(String::from),
            )
            .collect()
    };
    let train = |extra: &[&str], out: &Path| {
        let mut a: Vec<String> = vec!["train".into()];
        a.extend(args(out));
        a.extend(extra.iter().map(|s| s.to_string()));
        ok(&tether(&a.iter().map(String::as_str).collect::<Vec<_>>()))
    };
    let (whole, parts) = (root.join("whole"), root.join("parts"));
    train(&[], &whole);
    let first = train(&["--pause-after", "5"], &parts);
    assert!(first.contains("paused"), "{first}");
    ok(&tether(&[
        "train",
        "-q",
        "--resume",
        parts.to_str().unwrap(),
    ]));
    for f in DETERMINISTIC {
        let (x, y) = (
            std::fs::read(whole.join(f)).unwrap(),
            std::fs::read(parts.join(f)).unwrap(),
        );
        assert!(
            x == y,
            "{f} differs between the unbroken and the resumed run"
        );
    }
    let _ = std::fs::remove_dir_all(&root);
}

/// The same experiment through the firmware (`world.name = qbot-wired`: io-server-qbot on the
/// emulated ATmega328P, the servos driven by its pulses) learns the same gait to within a few percent.
#[test]
fn through_the_firmware_the_experiment_learns_what_the_direct_world_learns() {
    let root = scratch("wired");
    let (direct, wired) = (root.join("direct"), root.join("wired"));
    ok(&tether(&[
        "train",
        QBOT,
        "-q",
        "--out",
        direct.to_str().unwrap(),
        "--set",
        "log.plots=false",
    ]));
    let args = [
        "train",
        QBOT,
        "-q",
        "--out",
        wired.to_str().unwrap(),
        "--set",
        "log.plots=false",
    ];
    ok(&tether(
        &[&args[..], &["--set", "world.name=qbot-wired"]].concat(),
    ));
    let (d, w) = (summary(&direct), summary(&wired));
    assert_eq!(w["world"], "qbot-wired");
    let (de, we) = (
        d["eval"]["mean_return"].as_f64().unwrap(),
        w["eval"]["mean_return"].as_f64().unwrap(),
    );
    // 56.0 and 54.5 camera points for seed 1 (0.14 m a minute).
    assert!(
        we > 40.0 && (we - de).abs() < 0.15 * de,
        "wired {we}, direct {de}"
    );
    let _ = std::fs::remove_dir_all(&root);
}
