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

/// Intel HEX of `bytes` from address 0, plus optional extra records.
fn hex(bytes: &[u8], extra: &[(u16, &[u8])]) -> String {
    let record = |addr: u16, data: &[u8]| {
        let mut b = vec![data.len() as u8, (addr >> 8) as u8, addr as u8, 0];
        b.extend_from_slice(data);
        let sum = b.iter().fold(0u8, |a, x| a.wrapping_add(*x)).wrapping_neg();
        format!(
            ":{}\n",
            b.iter()
                .chain([sum].iter())
                .map(|x| format!("{x:02X}"))
                .collect::<String>()
        )
    };
    let mut out = record(0, bytes);
    for (addr, data) in extra {
        out += &record(*addr, data);
    }
    out + ":00000001FF\n"
}

#[test]
fn emulate_wires_alice_to_either_mcu_and_reports_where_she_went() {
    let dir = std::env::temp_dir().join(format!("tether-world-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Both motors forward (port B bits 0 and 2), then spin: PIC16F877 and ATmega328P.
    let pic: Vec<u8> = [0x1683u16, 0x0186, 0x1283, 0x3005, 0x0086, 0x2805]
        .iter()
        .flat_map(|w| w.to_le_bytes())
        .collect();
    let avr: Vec<u8> = [0xE10Fu16, 0xB904, 0xE005, 0xB905, 0xCFFF]
        .iter()
        .flat_map(|w| w.to_le_bytes())
        .collect();
    let config = 0x3F71u16.to_le_bytes();
    std::fs::write(dir.join("pic.hex"), hex(&pic, &[(0x2007 * 2, &config)])).unwrap();
    std::fs::write(dir.join("avr.hex"), hex(&avr, &[])).unwrap();
    for (mcu, image, cycles) in [
        ("pic16f877", "pic.hex", "2000000"),
        ("atmega328p", "avr.hex", "32000000"),
    ] {
        let image = dir.join(image);
        let (ok, _, err) = tether(&[
            "emulate",
            "--mcu",
            mcu,
            "--image",
            image.to_str().unwrap(),
            "--max-cycles",
            cycles,
            "--world",
            "alice-x-maze",
        ]);
        assert!(ok, "{mcu}: {err}");
        // Two seconds at 40 mm/s from the centre.
        let y: f64 = err
            .split("y_mm ")
            .nth(1)
            .and_then(|rest| rest.split(',').next())
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{mcu}: {err}"));
        assert!(
            err.contains("tether: alice-x-maze: ") && (79.0..81.0).contains(&y),
            "{mcu}: {err}"
        );
        assert!(err.contains("contacts 0.0"), "{mcu}: {err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
