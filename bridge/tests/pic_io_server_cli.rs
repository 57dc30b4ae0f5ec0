//! The `tether` CLI on the committed PIC16F877 io-server image: `identify` over the emulated link,
//! and `budget` (static and `--run`) within the chip's limits.

use std::path::Path;
use std::process::{Command, Output};

const IMAGE: &str = "firmware/images/pic16f877/io-server-alice.hex";

fn tether(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tether"))
        .args(args)
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join(".."))
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("running tether")
}

fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "status {:?}, stderr {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).expect("UTF-8")
}

#[test]
fn identify_names_the_pic_io_server() {
    let text = ok(&tether(&[
        "identify",
        "--device",
        &format!("emulated:pic16f877:{IMAGE}"),
    ]));
    for want in [
        "io-srv-alice 0.1.0",
        "Pic16f877 at 4000000 Hz",
        "flash 14336 B, RAM 368 B, EEPROM 256 B",
        "max frame  26 B",
        "pin-io, servo, robot",
    ] {
        assert!(text.contains(want), "{want:?} in {text}");
    }
}

#[test]
fn budget_fits_the_chip_with_its_stack() {
    let text = ok(&tether(&["budget", "--mcu", "pic16f877", IMAGE]));
    assert!(text.starts_with("Program uses "), "{text}");
    let out = tether(&[
        "budget",
        "--mcu",
        "pic16f877",
        "--run",
        "--seconds",
        "1",
        "--json",
        "--max-flash",
        "100%",
        "--max-ram",
        "100%",
        IMAGE,
    ]);
    let v: serde_json::Value = serde_json::from_str(&ok(&out)).expect("JSON");
    let words = v["static"]["program_words"]["used"]
        .as_u64()
        .expect("words");
    let ram = v["static"]["ram"]["used"].as_u64().expect("RAM");
    println!(
        "io-server on the PIC16F877: {words} words, {ram} bytes; run {}",
        v["run"]["stack"]
    );
    assert!(words <= 8_192 && ram <= 368, "{words} words, {ram} bytes");
    assert_eq!(v["run"]["stack"]["overflows"], 0);
    assert!(v["run"]["stack"]["peak_depth"].as_u64().expect("peak") <= 8);
    assert_eq!(v["run"]["watchdog_resets"], 0);
    assert_eq!(v["over"].as_array().map(Vec::len), Some(0));
}
