//! `tether train experiments/qbot-ddqn.toml`: the thesis' comparison (002, ch. 4) in emulation. After
//! 30 emulated minutes, the Dueling Double DQN on the four motor positions walks several times as far
//! in its greedy minute as Q-lite on the 5-bin states of the same world (qbot-qlite.toml), and the run
//! directory holds its learning curve and its networks as safetensors.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const DDQN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../experiments/qbot-ddqn.toml");
const QLITE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../experiments/qbot-qlite.toml"
);
/// Camera points a metre along the rig (the world's `reward_per_m` default, the thesis' scale).
const POINTS_PER_M: f64 = 400.0;

fn train(file: &str, out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tether"))
        .args(["train", file, "-q", "--out"])
        .arg(out)
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("running tether")
}

fn greedy_minute_m(out: &Output, dir: &Path) -> f64 {
    assert!(
        out.status.success(),
        "stderr {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    let summary: serde_json::Value = serde_json::from_str(&text).expect("summary.json parses");
    summary["eval"]["mean_return"]
        .as_f64()
        .expect("eval.mean_return")
        / POINTS_PER_M
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tether-qbot-ddqn-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn ddqn_learns_a_faster_gait_than_qlite_and_saves_its_networks() {
    let (ddqn_dir, qlite_dir) = (scratch("ddqn"), scratch("qlite"));
    let ddqn = greedy_minute_m(&train(DDQN, &ddqn_dir), &ddqn_dir);
    let qlite = greedy_minute_m(&train(QLITE, &qlite_dir), &qlite_dir);
    println!(
        "greedy minute after 30 emulated minutes, seed 1: ddqn {ddqn:.3} m, q-lite {qlite:.3} m"
    );
    // Seed 1 measures 0.60 m against 0.14 m; the hand-written gait of the world's tests walks 0.46 m.
    assert!(ddqn > 0.4, "ddqn walked {ddqn:.3} m in its greedy minute");
    assert!(
        ddqn > 2.5 * qlite,
        "ddqn {ddqn:.3} m against q-lite {qlite:.3} m"
    );
    for file in [
        "ddqn-online.safetensors",
        "ddqn-target.safetensors",
        "curve.csv",
        "curve.png",
    ] {
        assert!(ddqn_dir.join(file).is_file(), "{file} in the run directory");
    }
    let _ = std::fs::remove_dir_all(&ddqn_dir);
    let _ = std::fs::remove_dir_all(&qlite_dir);
}
