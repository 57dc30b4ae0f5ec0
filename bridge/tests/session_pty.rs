//! A session over a pseudo-terminal: `tether emulate --pty` runs the io-server image in real time and
//! the session opens the pty with TtyLink, the code path of a real serial port. Then the emulator is
//! killed and restarted behind a stable name (as udev's /dev/serial/by-id does for a replugged
//! board), and the session reconnects and goes on.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::Duration;
use tether_bridge::link::{Link, LinkError, Reconnect, TtyLink};
use tether_bridge::session::{Session, SessionConfig, SessionError};
use tether_protocol::PinMode;

fn image() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../firmware/images/atmega328p/io-server-alice.elf")
}

/// An emulator on a pty, killed when dropped.
struct Emulator {
    child: Child,
    pty: PathBuf,
}

impl Emulator {
    fn start() -> Self {
        let mut child = Command::new(env!("CARGO_BIN_EXE_tether"))
            // 10 minutes of emulated time at most: the run ends even if the test is killed.
            .args(["emulate", "--pty", "--max-cycles", "9600000000", "--image"])
            .arg(image())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("tether emulate");
        let mut stderr = BufReader::new(child.stderr.take().expect("stderr"));
        let mut line = String::new();
        stderr.read_line(&mut line).expect("the pty line");
        let pty = line.trim().strip_prefix("tether: USART0 on ").unwrap_or_else(|| panic!("{line:?}")).into();
        Self { child, pty }
    }
}

impl Drop for Emulator {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn config() -> SessionConfig {
    // Real time here: generous timeouts, since the machine may be busy.
    SessionConfig { timeout: Duration::from_secs(1), retries: 3, ..SessionConfig::default() }
}

#[test]
fn every_request_over_a_pty_with_the_real_serial_code() {
    let emu = Emulator::start();
    let link = TtyLink::open(&emu.pty, 115_200).expect("open the pty");
    let mut s = Session::open(link, SessionConfig { reconnect: Reconnect::OFF, ..config() }).expect("handshake over the pty");
    assert_eq!(s.info().firmware, "io-srv-alice");
    assert_eq!(s.identify().expect("identify").firmware, "io-srv-alice");
    for _ in 0..10 {
        s.ping().expect("ping");
    }
    s.set_pin_mode(12, PinMode::Output).expect("pin mode");
    s.digital_write(12, true).expect("digital write");
    s.set_pin_mode(11, PinMode::InputPullup).expect("pull-up");
    assert!(s.digital_read(11).expect("digital read"), "a pulled-up input with nothing attached reads high");
    assert_eq!(s.analog_read(0).expect("analog read"), 0, "no voltage on A0");
    s.servo_config(9, 1_000, 2_000).expect("servo");
    assert_eq!(s.capabilities().expect("capabilities").len(), 20);
    assert_eq!(s.observe().expect("observe").sensors.len(), 4);
    assert_eq!(s.act(3).expect("act").action, 3);
    let st = *s.stats();
    assert_eq!((st.crc_errors, st.framing_errors, st.mismatched_replies, st.requests_timed_out), (0, 0, 0, 0), "{st:?}");

    // The emulator ends: with reconnecting off, the next request says the device is gone.
    drop(emu);
    let err = s.ping().unwrap_err();
    assert!(matches!(err, SessionError::Link(LinkError::Gone { .. })), "{err:?}");
}

/// `ln -sfn target link`, atomically.
fn point(link: &Path, target: &Path) {
    let tmp = link.with_extension("new");
    let _ = std::fs::remove_file(&tmp);
    std::os::unix::fs::symlink(target, &tmp).expect("symlink");
    std::fs::rename(&tmp, link).expect("rename the symlink");
}

#[test]
fn the_board_goes_away_and_comes_back_under_its_stable_name() {
    let dir = std::env::temp_dir().join(format!("tether-replug-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let stable = dir.join("usb-tether-io-server");
    let first = Emulator::start();
    point(&stable, &first.pty);
    let link = TtyLink::open(&stable, 115_200).expect("open by the stable name");
    assert_eq!(link.reopen_path(), stable.as_path());
    let mut s = Session::open(link, config()).expect("handshake");
    s.act(0).expect("act before the unplug");

    // Unplug: the emulator dies. Replug: a new one, on a new pty, behind the same name.
    drop(first);
    let second = Emulator::start();
    point(&stable, &second.pty);
    let done = s.act(1).expect("the session reconnects and the request completes");
    assert_eq!(done.action, 1);
    assert_eq!(s.stats().reconnects, 1, "{:?}", s.stats());
    s.ping().expect("and the run goes on");
    drop(second);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_dead_pty_is_gone_not_a_hang() {
    let emu = Emulator::start();
    let mut link = TtyLink::open(&emu.pty, 115_200).expect("open");
    drop(emu);
    let mut buf = [0u8; 16];
    // Drain what the emulator sent before dying, then the hang-up shows.
    let err = loop {
        match link.read(&mut buf, Duration::from_secs(5)) {
            Ok(0) => panic!("a dead pty timed out instead of hanging up"),
            Ok(_) => continue,
            Err(e) => break e,
        }
    };
    assert!(matches!(err, LinkError::Gone { .. }), "{err:?}");
    let err = Session::open(link, SessionConfig { reconnect: Reconnect::OFF, ..config() }).unwrap_err();
    assert!(matches!(err, SessionError::Link(LinkError::Gone { .. })), "{err:?}");
}
