//! The "Shown by" for io-server-firmata: a real Firmata client, pyFirmata from PyPI
//! (tests/firmata/pyfirmata_check.py), over a pseudo-terminal in front of the emulated board running
//! the committed image. The test sets A0's voltage, the script reads A0 and moves a servo on D9,
//! and the test checks what the script printed against the voltage and the pulse widths it
//! measured on PB1. Needs python3 with pyFirmata and pySerial: `.ci/run` installs them and runs this
//! with `--ignored` ($TETHER_PYTHON names its venv's python3); without them it fails, naming the
//! pip command.

mod firmata_dev;

use std::fs::File;
use std::io::{ErrorKind, Read, Write};
use std::os::fd::{AsFd, AsRawFd};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use firmata_dev::{CHUNK, adc_counts, new_board, pulse_widths_us};
use nix::fcntl::{FcntlArg, FdFlag, OFlag, fcntl};
use nix::sys::termios::{SetArg, cfmakeraw, tcgetattr, tcsetattr};
use tether_emulator::avr::RunStop;
use tether_emulator::avr::peripherals::gpio::PinChange;
use tether_tests::repo_root;

/// The voltage the test puts on A0.
const A0_VOLTS: f64 = 2.0;
/// The angle the script writes to the servo on D9.
const ANGLE: u32 = 120;
/// pyFirmata's servo_config defaults (the Arduino Servo library's range).
const SERVO_MIN_US: f64 = 544.0;
const SERVO_MAX_US: f64 = 2400.0;
/// The servo interrupt's latency varies with the instruction it waits for: io-server's tests
/// allow 2 us too.
const SERVO_TOLERANCE_US: f64 = 2.0;
/// The script takes ~7 s (pyFirmata's 5 s setup wait, 1 s of servo pulses); past this it has hung.
const SCRIPT_LIMIT: Duration = Duration::from_secs(60);
const CLOCK_HZ: f64 = 16_000_000.0;

/// How long after the script opens the port the board starts, as a bootloader delays it.
const BOOT_DELAY: Duration = Duration::from_millis(300);

/// Waits until `child` has `tty` open (one of its /proc/<pid>/fd links names it).
fn wait_until_opened(child: &mut std::process::Child, tty: &Path) {
    let fds = PathBuf::from(format!("/proc/{}/fd", child.id()));
    let started = Instant::now();
    loop {
        let open = std::fs::read_dir(&fds)
            .map(|dir| dir.flatten().any(|e| std::fs::read_link(e.path()).is_ok_and(|l| l == tty)))
            .unwrap_or(false);
        if open {
            return;
        }
        if let Some(status) = child.try_wait().expect("waiting on python3") {
            let mut err = String::new();
            if let Some(mut e) = child.stderr.take() {
                let _ = e.read_to_string(&mut err);
            }
            panic!("pyfirmata_check.py exited ({status}) before opening {}:\n{err}", tty.display());
        }
        assert!(started.elapsed() < SCRIPT_LIMIT, "pyfirmata_check.py never opened {}", tty.display());
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// The Python that runs the script: $TETHER_PYTHON (.ci/run's venv), else python3 from PATH.
fn python() -> String {
    std::env::var("TETHER_PYTHON").unwrap_or_else(|_| "python3".to_owned())
}

fn pyfirmata_present() -> bool {
    Command::new(python())
        .args(["-c", "import pyfirmata, serial"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// The value after `key ` on the script's output.
fn field<'a>(out: &'a str, key: &str) -> &'a str {
    out.lines()
        .find_map(|l| l.strip_prefix(key).and_then(|r| r.strip_prefix(' ')))
        .unwrap_or_else(|| panic!("no `{key}` line in the script's output:\n{out}"))
}

#[test]
#[ignore = "oracle: needs pyFirmata from PyPI, run from .ci/run"]
fn pyfirmata_reads_analog_and_moves_a_servo() {
    assert!(
        pyfirmata_present(),
        "{} cannot import pyfirmata and serial: python3 -m pip install pyfirmata pyserial",
        python()
    );
    let pair = nix::pty::openpty(None, None).expect("a pseudo-terminal");
    let mut termios = tcgetattr(pair.slave.as_fd()).expect("the pty's settings");
    cfmakeraw(&mut termios);
    tcsetattr(pair.slave.as_fd(), SetArg::TCSANOW, &termios).expect("a raw pty");
    let path = nix::unistd::ttyname(pair.slave.as_fd()).expect("the pty's name");
    fcntl(pair.master.as_raw_fd(), FcntlArg::F_SETFL(OFlag::O_NONBLOCK)).expect("non-blocking master");
    // openpty(3) leaves both ends inheritable: python3 would hold the slave open from its start
    // (and wait_until_opened would see it at once) and keep the master alive past our end.
    for fd in [pair.master.as_raw_fd(), pair.slave.as_raw_fd()] {
        fcntl(fd, FcntlArg::F_SETFD(FdFlag::FD_CLOEXEC)).expect("close-on-exec pty");
    }
    let mut master = File::from(pair.master);

    let script = repo_root().join("tests/firmata/pyfirmata_check.py");
    let mut child = Command::new(python())
        .arg(&script)
        .arg(&path)
        .arg(ANGLE.to_string())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("python3 starts");

    // An Uno resets when its port is opened (DTR), and pyFirmata counts on it: it reads the boot
    // reports after its 5 s wait, and pySerial empties the input queue when it opens the port. So
    // the board is powered on only once the script holds the pty open, after the time a bootloader
    // takes (a fraction of a real one's ~1 s).
    wait_until_opened(&mut child, &path);
    std::thread::sleep(BOOT_DELAY);
    let mut board = new_board();
    board.set_adc_voltage(0, A0_VOLTS).expect("ADC0 exists");

    // The board runs at the pace of real time (the script's waits are real), bytes both ways
    // through the pty's master; every pin change is kept for the servo measurement.
    let started = Instant::now();
    let mut pins: Vec<PinChange> = Vec::new();
    let mut pending: Vec<u8> = Vec::new();
    let mut buf = [0u8; 512];
    let status = loop {
        if let Some(status) = child.try_wait().expect("waiting on python3") {
            break status;
        }
        if started.elapsed() > SCRIPT_LIMIT {
            let _ = child.kill();
            panic!("pyfirmata_check.py still running after {SCRIPT_LIMIT:?}");
        }
        loop {
            match master.read(&mut buf) {
                Ok(0) => break,
                Ok(n) => board.push_uart_input(&buf[..n]),
                Err(e) if e.kind() == ErrorKind::WouldBlock => break,
                Err(e) if e.raw_os_error() == Some(nix::libc::EIO) => break, // no reader yet / closed
                Err(e) => panic!("reading the pty: {e}"),
            }
        }
        let until = board.cycles() + CHUNK;
        assert_eq!(board.run_until(until).expect("the core runs"), RunStop::CycleLimit);
        pending.extend(board.uart_output().map(|(_, b)| b));
        pins.extend(board.pin_changes());
        while !pending.is_empty() {
            match master.write(&pending) {
                Ok(n) => {
                    pending.drain(..n);
                }
                Err(e) if e.kind() == ErrorKind::WouldBlock => break,
                Err(e) => panic!("writing the pty: {e}"),
            }
        }
        let emulated = Duration::from_secs_f64(board.cycles() as f64 / CLOCK_HZ);
        if let Some(ahead) = emulated.checked_sub(started.elapsed()) {
            std::thread::sleep(ahead.min(Duration::from_millis(5)));
        }
    };
    let mut out = String::new();
    let mut err = String::new();
    child.stdout.take().expect("piped").read_to_string(&mut out).expect("the script's stdout");
    child.stderr.take().expect("piped").read_to_string(&mut err).expect("the script's stderr");
    println!("pyfirmata_check.py printed:\n{out}{err}");
    assert!(status.success(), "pyfirmata_check.py failed ({status}):\n{out}\n{err}");

    assert_eq!(field(&out, "version"), "2.5");
    assert_eq!(field(&out, "firmware"), "io-server-firmata");
    // pyFirmata reports analog inputs as value / 1023, rounded to 4 places.
    let a0: f64 = field(&out, "a0").parse().expect("a0 is a number");
    let want = adc_counts(A0_VOLTS) / 1023.0;
    assert!((a0 - want).abs() <= 1.5 / 1023.0, "A0 at {A0_VOLTS} V: pyFirmata read {a0}, want {want:.4}");
    assert_eq!(field(&out, "servo9"), ANGLE.to_string());

    // The pulses on D9: centred on SERVO_CONFIG, 0 degrees, then the angle for the script's second
    // of hold, until exit() sets the pin back to output (which may cut the last pulse short). The
    // most frequent width is the angle's.
    let widths = pulse_widths_us(&pins, 9);
    assert!(!widths.is_empty(), "no servo pulses on D9");
    // Widths are whole cycles, so equal pulses compare equal.
    let count_of = |w: f64| widths.iter().filter(|x| **x == w).count();
    let last = widths.iter().copied().max_by_key(|w| count_of(*w)).expect("non-empty");
    let run = count_of(last);
    let want_us = SERVO_MIN_US + (SERVO_MAX_US - SERVO_MIN_US) * f64::from(ANGLE) / 180.0;
    assert!((last - want_us).abs() <= SERVO_TOLERANCE_US, "{ANGLE} deg: pulses of {last} us, want {want_us:.1} us");
    // The script holds the angle 1 s of real time = 50 frames at the paced 1x; 10 leave room for a
    // machine where the emulator runs slower than real time.
    assert!(run >= 10, "only {run} pulses of {last} us (the script holds the angle for 1 s = 50 frames)");
    println!("A0 {A0_VOLTS} V -> pyFirmata {a0}; servo {ANGLE} deg -> {run} pulses of {last} us on D9");
}
