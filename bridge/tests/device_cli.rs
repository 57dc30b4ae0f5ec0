//! `tether identify`, `ping` and `ports` as a user runs them.

use std::process::Command;

fn tether(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tether"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .args(args)
        .env_remove("RUST_BACKTRACE")
        .env_remove("RUST_LIB_BACKTRACE")
        .output()
        .expect("run tether");
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

const ALICE: &str = "emulated:atmega328p:firmware/images/atmega328p/io-server-alice.elf";

#[test]
fn identify_prints_the_identity() {
    let (ok, out, err) = tether(&["identify", "--device", ALICE]);
    assert!(ok, "{err}");
    assert!(out.contains("firmware   io-srv-alice 0.1.0"), "{out}");
    assert!(out.contains("mcu        Atmega328p at 16000000 Hz"), "{out}");
    assert!(out.contains("implements pin-io, servo, robot (0x0007)"), "{out}");
}

#[test]
fn ping_prints_statistics_next_to_the_wire_limit_and_is_deterministic() {
    let args = ["ping", "--count", "50", "--profile", "hc05", "--seed", "5", "--device", ALICE];
    let (ok, out, err) = tether(&args);
    assert!(ok, "{err}");
    assert!(out.contains("50 pings to"), "{out}");
    assert!(out.contains("round trip  min "), "{out}");
    assert!(out.contains("at 117647 baud, 10 bit-times a byte"), "{out}");
    assert_eq!(tether(&args).1, out, "same seed, same figures");
}

#[test]
fn device_errors_say_what_to_do() {
    let (ok, _, err) = tether(&["identify", "--port", "/dev/tether-no-such-port"]);
    assert!(!ok);
    assert!(err.contains("no such port /dev/tether-no-such-port; ports present:"), "{err}");
    let (ok, _, err) = tether(&["identify", "--device", "emulated:stm32:x.hex"]);
    assert!(!ok);
    assert!(err.contains("no emulator for that MCU"), "{err}");
    // The PIC runs its image: hello prints its line, then nothing answers.
    let (ok, _, err) = tether(&["identify", "--device", "emulated:pic16f877:firmware/pic14/hello/hello.hex"]);
    assert!(!ok);
    assert!(err.contains("no Identity from emulated:pic16f877:") && err.contains("received "), "{err}");
    let (ok, _, err) = tether(&["identify", "--device", "emulated:pic16f877:x.hex", "--world", "alice-moon"]);
    assert!(!ok);
    assert!(err.contains("no such world; the worlds are alice-x-maze, alice-h-maze"), "{err}");
    let (ok, _, err) = tether(&["identify"]);
    assert!(!ok);
    assert!(err.contains("name a device"), "{err}");
    let (ok, _, err) = tether(&["identify", "--device", "emulated:atmega328p:bridge/tests/fixtures/echo.elf"]);
    assert!(!ok);
    assert!(err.contains("no Identity from") && err.contains("received "), "{err}");
}

#[test]
fn ports_lists_without_failing() {
    let (ok, out, err) = tether(&["ports"]);
    assert!(ok, "{err}");
    assert!(!out.is_empty());
}

#[test]
fn monitor_prints_one_reading_per_interval_when_piped() {
    let (ok, out, err) = tether(&["monitor", "--count", "3", "--interval-ms", "50", "--device", ALICE]);
    assert!(ok, "{err}");
    let readings: Vec<&str> = out.lines().filter(|l| l.starts_with("t ")).collect();
    assert_eq!(readings.len(), 3, "{out}");
    assert!(readings.iter().all(|l| l.contains("sensors [0, 0, 0, 0]  encoders [0, 0]")), "{out}");
}

#[test]
fn an_image_for_another_machine_is_refused_by_name() {
    // The tether binary itself is an ELF for this PC, not for an AVR.
    let exe = env!("CARGO_BIN_EXE_tether");
    let (ok, _, err) = tether(&["identify", "--device", &format!("emulated:atmega328p:{exe}")]);
    assert!(!ok);
    assert!(err.contains("not an AVR (83)"), "{err}");
}

#[test]
fn a_hex_built_for_the_other_mcu_is_refused_with_the_device_to_use() {
    let (ok, _, err) =
        tether(&["identify", "--device", "emulated:atmega328p:firmware/images/pic16f877/compact-q.hex"]);
    assert!(!ok);
    assert!(err.contains("looks like an image for the PIC16F877") && err.contains("emulated:pic16f877:"), "{err}");
    let (ok, _, err) =
        tether(&["identify", "--device", "emulated:pic16f877:firmware/images/atmega328p/io-server-alice.hex"]);
    assert!(!ok);
    assert!(err.contains("looks like an image for the ATmega328P") && err.contains("emulated:atmega328p:"), "{err}");
    // The right pairing still identifies.
    let (ok, out, err) =
        tether(&["identify", "--device", "emulated:atmega328p:firmware/images/atmega328p/io-server-alice.hex"]);
    assert!(ok && out.contains("atmega328p"), "{out}{err}");
}
