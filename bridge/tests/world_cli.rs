//! `tether world` as a user runs it.

use std::process::Command;

fn tether(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tether"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .args(args)
        .env_remove("RUST_BACKTRACE")
        .env_remove("RUST_LIB_BACKTRACE")
        .output()
        .expect("run tether");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// The reward printed for `minute`.
fn reward(out: &str, minute: u32) -> f64 {
    let key = format!("minute {minute:>3}: reward");
    let line = out
        .lines()
        .find(|l| l.contains(&key))
        .unwrap_or_else(|| panic!("no {key} in {out}"));
    line.split_whitespace()
        .nth(3)
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("{line}"))
}

#[test]
fn world_draws_the_path_and_prints_rewards_that_tell_the_policies_apart() {
    let reflex = [
        "world",
        "--world",
        "alice-x-maze",
        "--policy",
        "reflex",
        "--minutes",
        "1",
        "--columns",
        "50",
    ];
    let (ok, out, err) = tether(&reflex);
    assert!(ok, "{err}");
    assert!(
        out.contains('S') && out.contains('@') && out.contains('#'),
        "{out}"
    );
    assert!(out.contains("wall contacts"), "{out}");
    assert_eq!(tether(&reflex).1, out, "same seed, same run");
    let (ok, random, err) = tether(&[
        "world",
        "--world",
        "alice-x-maze",
        "--policy",
        "random",
        "--minutes",
        "1",
    ]);
    assert!(ok, "{err}");
    assert!(
        reward(&out, 1) > reward(&random, 1) + 100.0,
        "{out}\n{random}"
    );
    let (ok, _, err) = tether(&["world", "--minutes=-3"]);
    assert!(!ok && err.contains("--minutes -3"), "{err}");
    let (ok, _, err) = tether(&["world", "--world", "alice-moon"]);
    assert!(
        !ok && err.contains("the worlds are alice-x-maze and alice-h-maze"),
        "{err}"
    );
}

#[test]
fn world_runs_firmware_wired_to_the_maze() {
    let (ok, out, err) = tether(&[
        "world",
        "--world",
        "alice-h-maze",
        "--device",
        "emulated:pic16f877:firmware/pic14/hello/hello.hex",
        "--minutes",
        "0.5",
    ]);
    assert!(ok, "{err}");
    // hello drives no motor: she stays at the start, and her side sensors see the narrow leg's walls.
    assert!(
        out.contains("minute   1: at (25, 40) mm heading 90 deg, 0 mm driven, 0 wall contacts"),
        "{out}"
    );
    assert!(out.contains("0 marked cycles, world reward 0"), "{out}");
    assert!(out.contains("sensors now: Front "), "{out}");
}
