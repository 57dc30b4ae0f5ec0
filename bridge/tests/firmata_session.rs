//! A Firmata session over the in-process emulated ATmega328P running the committed
//! io-server-firmata image: the handshake, analog reporting of a voltage the test sets, a servo
//! pulse seen on the pin, digital writes and reads, and garbage on the link counted, not fatal.

use std::path::PathBuf;
use std::time::Duration;
use tether_bridge::firmata_session::{FirmataConfig, FirmataSession, FirmataSessionError};
use tether_bridge::link::{EmulatedLink, FaultConfig, FaultyLink, Link, LinkError, LinkProfile, Reconnect, Unplug};
use tether_emulator::board::{Pin, PinEdge, PortName};
use tether_protocol::firmata::PinMode;

const IMAGE: &str = "firmware/images/atmega328p/io-server-firmata.elf";
/// The chip's clock, for pulse widths from edge cycles.
const CYCLES_PER_US: f64 = 16.0;
/// Servo edges come at the interrupt's latency: io-server's tests allow 2 us.
const SERVO_TOLERANCE_US: f64 = 2.0;

fn image() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(IMAGE)
}

fn open() -> FirmataSession<EmulatedLink> {
    let link =
        EmulatedLink::open_image(image(), LinkProfile::Uart, 1).expect("the committed image loads");
    FirmataSession::open(link, FirmataConfig::default()).expect("handshake")
}

/// The widths of the complete high pulses on `pin` among `edges`, in microseconds.
fn pulse_widths_us(edges: &[PinEdge], pin: Pin) -> Vec<f64> {
    let mut rise = None;
    let mut widths = Vec::new();
    for e in edges.iter().filter(|e| e.pin == pin) {
        match (e.high, rise) {
            (true, _) => rise = Some(e.cycle),
            (false, Some(r)) => {
                widths.push((e.cycle - r) as f64 / CYCLES_PER_US);
                rise = None;
            }
            (false, None) => {}
        }
    }
    widths
}

/// The ADC reading for `volts` against a 5 V reference.
fn adc_counts(volts: f64) -> f64 {
    (volts / 5.0 * 1023.0).min(1023.0)
}

#[test]
fn handshake_takes_the_boot_reports() {
    let s = open();
    let info = s.info();
    assert_eq!(info.protocol, (2, 5));
    assert_eq!(info.firmware, "io-server-firmata");
    assert_eq!(info.firmware_version, (2, 5));
    // The reports came by themselves right after reset: no query was needed.
    assert!(
        s.link().now() < Duration::from_millis(50),
        "{:?}",
        s.link().now()
    );
    assert_eq!(s.stats().bytes_written, 0, "nothing asked");
    assert_eq!(s.stats().malformed, 0);
    assert_eq!(
        s.link().baud(),
        Some(57_143),
        "UBRR0 34 with U2X0 at 16 MHz"
    );
}

#[test]
fn handshake_asks_when_the_boot_reports_were_missed() {
    let mut link = EmulatedLink::open_image(image(), LinkProfile::Uart, 1).expect("image");
    // Let the boot reports come and go, as on a board that did not reset when the port opened.
    link.pause(Duration::from_millis(100));
    link.discard_input().expect("discard");
    let config = FirmataConfig {
        version_wait: Duration::from_millis(100),
        ..FirmataConfig::default()
    };
    let s = FirmataSession::open(link, config).expect("handshake by query");
    assert_eq!(s.info().firmware, "io-server-firmata");
    assert!(s.stats().bytes_written > 0, "it asked");
}

#[test]
fn no_firmata_board_is_a_typed_error() {
    // io-server speaks tether's protocol at another baud: what arrives is no Firmata report.
    let link = EmulatedLink::open_image(
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../firmware/images/atmega328p/io-server-alice.elf"),
        LinkProfile::Uart,
        1,
    )
    .expect("image");
    let config = FirmataConfig {
        version_wait: Duration::from_millis(50),
        handshake_timeout: Duration::from_millis(300),
        ..FirmataConfig::default()
    };
    match FirmataSession::open(link, config) {
        Err(FirmataSessionError::NoHandshake { asked, .. }) => assert!(asked >= 1),
        other => panic!("{:?}", other.map(|s| s.info().clone())),
    }
}

#[test]
fn analog_read_follows_the_voltage() {
    let mut s = open();
    s.link_mut()
        .board_mut()
        .set_adc_voltage(2, 3.3)
        .expect("ADC2");
    let v = s.analog_read(2).expect("a report of A2");
    assert!(
        (f64::from(v) - adc_counts(3.3)).abs() <= 1.0,
        "3.3 V read as {v}"
    );
    s.link_mut()
        .board_mut()
        .set_adc_voltage(2, 1.0)
        .expect("ADC2");
    s.sampling_interval(50).expect("interval");
    // The next report may have been sampled before the change; the one after is the new voltage.
    s.analog_read(2).expect("report");
    let v = s.analog_read(2).expect("report");
    assert!(
        (f64::from(v) - adc_counts(1.0)).abs() <= 1.0,
        "1.0 V read as {v}"
    );
    assert_eq!(s.latest_analog(2), Some(v));
    // Off: no more reports, so a poll reads nothing new for A2.
    s.report_analog(2, false).expect("off");
    s.poll(Duration::from_millis(60)).expect("poll");
    assert_eq!(
        s.poll(Duration::from_millis(200)).expect("poll"),
        0,
        "reports after turning them off"
    );
    assert_eq!(s.stats().malformed, 0);
}

#[test]
fn servo_write_sets_the_pulse_width() {
    const PIN: u8 = 9; // D9 = PB1
    let mut s = open();
    s.servo_config(PIN, 544, 2400).expect("servo config");
    s.servo_write(PIN, 90).expect("servo write");
    s.poll(Duration::from_millis(50))
        .expect("past the frame the write lands in");
    let mut edges: Vec<PinEdge> = Vec::new();
    s.link_mut().board_mut().drain_pin_edges(&mut edges);
    edges.clear();
    s.poll(Duration::from_millis(100))
        .expect("five 20 ms frames");
    s.link_mut().board_mut().drain_pin_edges(&mut edges);
    let widths = pulse_widths_us(&edges, Pin::new(PortName::B, 1));
    let want = 544.0 + (2400.0 - 544.0) / 2.0;
    assert!(
        (4..=6).contains(&widths.len()),
        "{} pulses in 100 ms",
        widths.len()
    );
    for w in &widths {
        assert!(
            (w - want).abs() <= SERVO_TOLERANCE_US,
            "pulse {w} us, want {want} us"
        );
    }
    assert_eq!(s.pin_state(PIN).expect("pin state").0, PinMode::Servo);
}

#[test]
fn digital_write_and_read_back() {
    let d13 = Pin::new(PortName::B, 5);
    let mut s = open();
    s.set_pin_mode(13, PinMode::Output).expect("mode");
    s.digital_write(13, true).expect("write");
    s.poll(Duration::from_millis(5)).expect("poll");
    assert_eq!(
        s.link().board().pin_level(d13).ok(),
        Some(true),
        "D13 high on the pin"
    );
    assert_eq!(
        s.pin_state(13).expect("state"),
        (PinMode::Output, 1),
        "D13 high by pin state"
    );
    s.write_port(1, 0).expect("port write");
    s.poll(Duration::from_millis(5)).expect("poll");
    assert_eq!(s.link().board().pin_level(d13).ok(), Some(false), "D13 low");
    assert_eq!(s.pin_state(13).expect("state").1, 0);

    // An input with the pull-up reads high; an outside low on it reads low.
    s.set_pin_mode(4, PinMode::InputPullup).expect("mode");
    assert!(s.digital_read(4).expect("read D4"), "D4 pulled up");
    s.link_mut()
        .board_mut()
        .set_pin(Pin::new(PortName::D, 4), false)
        .expect("drive PD4");
    s.poll(Duration::from_millis(20))
        .expect("the change's report");
    assert!(!s.digital_read(4).expect("read D4"), "D4 driven low");
    assert_eq!(s.stats().malformed, 0);
}

#[test]
fn capabilities_and_mapping() {
    let mut s = open();
    let caps = s.capabilities().expect("capabilities");
    assert_eq!(caps.len(), 20);
    assert_eq!(caps.resolution(9, PinMode::Servo), Some(14));
    assert_eq!(caps.resolution(14, PinMode::Analog), Some(10));
    let map = s.analog_mapping().expect("mapping");
    assert_eq!(map.pin_of_channel(0), Some(14));
}

/// A link that hands the host `garbage` before the next bytes the board sends: malformed
/// input as a noisy wire or a wrong firmware produces it.
struct Noisy {
    inner: EmulatedLink,
    garbage: Vec<u8>,
}

impl Link for Noisy {
    fn read(&mut self, buf: &mut [u8], timeout: Duration) -> Result<usize, LinkError> {
        if self.garbage.is_empty() {
            return self.inner.read(buf, timeout);
        }
        let n = self.garbage.len().min(buf.len());
        buf[..n].copy_from_slice(&self.garbage[..n]);
        self.garbage.drain(..n);
        Ok(n)
    }
    fn write(&mut self, bytes: &[u8]) -> Result<(), LinkError> {
        self.inner.write(bytes)
    }
    fn now(&self) -> Duration {
        self.inner.now()
    }
    fn pause(&mut self, duration: Duration) {
        self.inner.pause(duration)
    }
    fn discard_input(&mut self) -> Result<(), LinkError> {
        self.inner.discard_input()
    }
    fn reopen(&mut self) -> Result<(), LinkError> {
        self.inner.reopen()
    }
    fn describe(&self) -> String {
        self.inner.describe()
    }
    fn baud(&self) -> Option<u32> {
        self.inner.baud()
    }
}

#[test]
fn garbage_on_the_link_is_counted_not_fatal() {
    let inner = EmulatedLink::open_image(image(), LinkProfile::Uart, 1).expect("image");
    let mut s = FirmataSession::open(
        Noisy {
            inner,
            garbage: Vec::new(),
        },
        FirmataConfig::default(),
    )
    .expect("handshake");
    // Stray data bytes, an unknown command, a sysex cut by an analog message that is itself
    // cut, a port value above eight bits, an end-of-sysex outside one.
    let junk = [
        0x11, 0x22, 0xF1, 0x33, 0xF0, 0x79, 0x01, 0xE0, 0x91, 0x05, 0x7F, 0xF7,
    ];
    s.link_mut().garbage.extend_from_slice(&junk);
    let caps = s.capabilities().expect("still answers");
    assert_eq!(caps.len(), 20);
    let st = s.stats();
    assert_eq!(st.malformed, 6, "{:?}, last {:?}", st, s.last_error());
    assert!(st.skipped >= 1, "{st:?}");
    // And again, the same way, after the garbage.
    assert_eq!(
        s.analog_mapping().expect("mapping").pin_of_channel(0),
        Some(14)
    );
    assert_eq!(s.stats().malformed, 6);
}

#[test]
fn random_bytes_on_the_link_are_dropped() {
    const BYTES: usize = 20_000;
    let inner = EmulatedLink::open_image(image(), LinkProfile::Uart, 1).expect("image");
    let mut s = FirmataSession::open(
        Noisy {
            inner,
            garbage: Vec::new(),
        },
        FirmataConfig::default(),
    )
    .expect("handshake");
    let mut state = 0x2545_F491_4F6C_DD1Du64; // xorshift64, fixed seed: the same stream every run
    let junk: Vec<u8> = (0..BYTES)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 24) as u8
        })
        .collect();
    let before = s.stats().bytes_read;
    s.link_mut().garbage = junk;
    // Read all of it before asking, so no random sysex can pass for the answer.
    s.poll(Duration::from_millis(10)).expect("poll");
    assert!(s.link().garbage.is_empty());
    let st = s.stats();
    assert!(st.malformed > 1_000, "{st:?}");
    assert_eq!(st.bytes_read as usize, before as usize + BYTES, "{st:?}");
    assert_eq!(s.capabilities().expect("still answers").len(), 20);
    assert_eq!(
        s.info().firmware,
        "io-server-firmata",
        "the handshake's info stays"
    );
}

#[test]
fn a_faulty_wire_costs_retries_not_the_session() {
    let inner = EmulatedLink::open_image(image(), LinkProfile::Uart, 1).expect("image");
    let faults = FaultConfig {
        drop: 0.01,
        corrupt: 0.01,
        duplicate: 0.01,
        ..FaultConfig::none(7)
    };
    let config = FirmataConfig {
        timeout: Duration::from_millis(50),
        retries: 5,
        ..FirmataConfig::default()
    };
    let mut s = FirmataSession::open(FaultyLink::new(inner, faults), config).expect("handshake");
    s.set_pin_mode(13, PinMode::Output).expect("mode");
    let mut answered = 0;
    for _ in 0..30 {
        if s.pin_state(13).is_ok() {
            answered += 1;
        }
    }
    let st = s.stats();
    assert!(answered >= 25, "{answered} of 30 answered: {st:?}");
    assert!(
        st.malformed > 0 && st.retries > 0,
        "the faults showed: {st:?}"
    );
    println!("{answered} of 30 pin state queries answered through 1 % faults: {st:?}");
}

#[test]
fn an_unplugged_board_comes_back_with_its_setup() {
    const SERVO: u8 = 9; // D9 = PB1
    const MIDDLE_US: f64 = 544.0 + (2400.0 - 544.0) / 2.0;
    let inner = EmulatedLink::open_image(image(), LinkProfile::Uart, 1).expect("image");
    let mut faults = FaultConfig::none(3);
    faults.unplugs = vec![Unplug { at: Duration::from_millis(400), after: Duration::from_millis(700) }];
    let mut s = FirmataSession::open(FaultyLink::new(inner, faults), FirmataConfig::default()).expect("handshake");
    s.servo_config(SERVO, 544, 2400).expect("servo config");
    s.servo_write(SERVO, 90).expect("servo write");
    s.sampling_interval(50).expect("interval");
    s.link_mut().inner_mut().board_mut().set_adc_voltage(1, 2.0).expect("ADC1");
    let mut reads = 0;
    while s.link().now() < Duration::from_millis(2_000) {
        let v = s.analog_read(1).expect("every read completes across the unplug");
        assert!((f64::from(v) - adc_counts(2.0)).abs() <= 1.0, "2.0 V read as {v}");
        reads += 1;
    }
    assert_eq!(s.link().unplugs(), 1);
    assert_eq!(s.stats().reconnects, 1, "{:?}", s.stats());
    assert!(reads >= 15, "{reads} reads in 2 s at 50 ms");
    // The board was power-cycled by the replug and told its servo again: the pulse is back.
    let mut edges: Vec<PinEdge> = Vec::new();
    s.link_mut().inner_mut().board_mut().drain_pin_edges(&mut edges);
    edges.clear();
    s.poll(Duration::from_millis(100)).expect("five 20 ms frames");
    s.link_mut().inner_mut().board_mut().drain_pin_edges(&mut edges);
    let widths = pulse_widths_us(&edges, Pin::new(PortName::B, 1));
    assert!((4..=6).contains(&widths.len()), "{} pulses in 100 ms after the replug", widths.len());
    assert!(widths.iter().all(|w| (w - MIDDLE_US).abs() <= SERVO_TOLERANCE_US), "{widths:?}");
    assert_eq!(s.info().firmware, "io-server-firmata");
}

#[test]
fn a_board_that_never_comes_back_is_a_gone_error() {
    let inner = EmulatedLink::open_image(image(), LinkProfile::Uart, 1).expect("image");
    let mut faults = FaultConfig::none(3);
    faults.unplugs = vec![Unplug { at: Duration::from_millis(10), after: Duration::from_secs(3_600) }];
    let config = FirmataConfig {
        reconnect: Reconnect { timeout: Duration::from_secs(3), ..Reconnect::default() },
        ..FirmataConfig::default()
    };
    let mut s = FirmataSession::open(FaultyLink::new(inner, faults), config).expect("handshake");
    s.link_mut().pause(Duration::from_millis(20));
    let err = s.capabilities().unwrap_err();
    let FirmataSessionError::Gone { waited, .. } = err else { panic!("{err:?}") };
    assert!(waited >= Duration::from_secs(3) && waited < Duration::from_secs(6), "{waited:?}");
    let config = FirmataConfig { reconnect: Reconnect::OFF, ..FirmataConfig::default() };
    let inner = EmulatedLink::open_image(image(), LinkProfile::Uart, 1).expect("image");
    let mut faults = FaultConfig::none(3);
    faults.unplugs = vec![Unplug { at: Duration::from_millis(10), after: Duration::from_secs(1) }];
    let mut s = FirmataSession::open(FaultyLink::new(inner, faults), config).expect("handshake");
    s.link_mut().pause(Duration::from_millis(20));
    assert!(matches!(s.capabilities(), Err(FirmataSessionError::Link(LinkError::Gone { .. }))));
}

#[test]
fn bad_arguments_are_typed_errors() {
    let mut s = open();
    assert!(matches!(
        s.report_analog(16, true),
        Err(FirmataSessionError::Encode { .. })
    ));
    assert!(matches!(
        s.set_pin_mode(128, PinMode::Output),
        Err(FirmataSessionError::Encode { .. })
    ));
    assert!(matches!(
        s.servo_write(9, 20_000),
        Err(FirmataSessionError::Encode { .. })
    ));
}

/// Runs the `tether` binary from the repository root: (success, stdout, stderr).
fn tether(args: &[&str]) -> (bool, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tether"))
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

const FIRMATA_DEVICE: &str = "emulated:atmega328p:firmware/images/atmega328p/io-server-firmata.elf";

#[test]
fn cli_identify_speaks_firmata() {
    let (ok, out, err) = tether(&[
        "identify",
        "--protocol",
        "firmata",
        "--device",
        FIRMATA_DEVICE,
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("firmware   io-server-firmata 2.5"), "{out}");
    assert!(out.contains("protocol   Firmata 2.5"), "{out}");
    assert!(out.contains("pins       20"), "{out}");
    assert!(out.contains("analog     14 15 16 17 18 19"), "{out}");
    assert!(out.contains("pwm        3 5 6 11"), "{out}");
    assert!(out.contains("0 malformed"), "{out}");
    // Without --protocol it is tether's handshake, which a Firmata board does not answer.
    let (ok, _, err) = tether(&["identify", "--device", FIRMATA_DEVICE]);
    assert!(!ok);
    assert!(err.contains("no Identity"), "{err}");
    assert!(
        err.contains("the board answers in Firmata: add --protocol firmata"),
        "{err}"
    );
}

#[test]
fn cli_monitor_speaks_firmata() {
    let args = [
        "monitor",
        "--protocol",
        "firmata",
        "--count",
        "3",
        "--interval-ms",
        "50",
        "--device",
        FIRMATA_DEVICE,
    ];
    let (ok, out, err) = tether(&args);
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 4, "{out}");
    assert!(
        lines[0].starts_with("io-server-firmata (Firmata) on emulated:"),
        "{out}"
    );
    assert!(
        lines[3].contains("analog [A0 0, A1 0, A2 0, A3 0, A4 0, A5 0]"),
        "{out}"
    );
    assert!(
        lines[3].contains("ports [00000000 00000000 00000000]"),
        "{out}"
    );
}

#[test]
fn cli_ping_is_a_version_query_round_trip() {
    let args = [
        "ping",
        "--protocol",
        "firmata",
        "--count",
        "10",
        "--device",
        FIRMATA_DEVICE,
    ];
    let (ok, out, err) = tether(&args);
    assert!(ok, "{err}");
    assert!(out.contains("10 version queries to emulated:"), "{out}");
    assert!(out.contains("0 failed (Firmata has no ping)"), "{out}");
    // 4 bytes at 57143 baud: 0.700 ms; the firmware adds a little.
    assert!(out.contains("wire limit  0.700 ms"), "{out}");
    let median: f64 = out
        .split("median ")
        .nth(1)
        .and_then(|r| r.split(" ms").next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("{out}"));
    assert!((0.7..1.5).contains(&median), "median {median} ms");
}

/// `tether emulate --pty` running io-server-firmata in real time, killed when dropped.
struct PtyEmulator {
    child: std::process::Child,
    pty: String,
}

impl PtyEmulator {
    fn start() -> Self {
        use std::io::BufRead;
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_tether"))
            // 5 minutes of emulated time at most: the run ends even if the test is killed.
            .args(["emulate", "--pty", "--max-cycles", "4800000000", "--image"])
            .arg(image())
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("tether emulate");
        let stderr = child.stderr.take().expect("stderr");
        let mut line = String::new();
        std::io::BufReader::new(stderr)
            .read_line(&mut line)
            .expect("the pty line");
        let pty = line
            .trim()
            .strip_prefix("tether: USART0 on ")
            .unwrap_or_else(|| panic!("{line:?}"))
            .to_owned();
        Self { child, pty }
    }
}

impl Drop for PtyEmulator {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[test]
fn cli_identify_over_a_pty_with_the_real_serial_code() {
    // TtyLink, as for a real port; `emulate --pty` resets the board when the port opens, as an
    // Uno does, so the boot reports come (the handshake would ask if they did not).
    let emu = PtyEmulator::start();
    let (ok, out, err) = tether(&["identify", "--protocol", "firmata", "--port", &emu.pty]);
    assert!(ok, "{err}");
    assert!(out.contains("firmware   io-server-firmata 2.5"), "{out}");
    assert!(out.contains("servo      2 3 4"), "{out}");
}
