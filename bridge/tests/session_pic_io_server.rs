//! A session over the in-process emulated PIC16F877 running the committed io-server image
//! (firmware/images/pic16f877/io-server-alice.hex, 19200 baud): the handshake, every request the
//! firmware implements through the session's calls, refusals as typed errors, and Observe / Act
//! with Alice's X-maze wired to the PIC's pins.

use std::collections::HashMap;
use std::path::PathBuf;
use std::time::Duration;
use tether_bridge::link::{DeviceSpec, EmulatedLink, Link, LinkProfile};
use tether_bridge::session::{Report, Session, SessionConfig, SessionError};
use tether_emulator::board::{McuKind, Pin, PortName};
use tether_emulator::world::alice::{AlicePins, AliceWired, Maze, MazeKind};
use tether_protocol::message::caps;
use tether_protocol::{Body, ErrorCode, LearnParams, Mcu, PROTOCOL_VERSION, PinMode, ServoValue};

const IMAGE: &str = "firmware/images/pic16f877/io-server-alice.hex";

fn image() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(IMAGE)
}

fn session() -> Session<EmulatedLink> {
    let link = EmulatedLink::open(McuKind::Pic16f877, image(), LinkProfile::Uart, 1)
        .expect("the committed image loads");
    Session::open(link, SessionConfig::default()).expect("handshake")
}

#[test]
fn handshake_takes_the_boot_identity_of_the_pic() {
    let s = session();
    let info = s.info();
    assert_eq!(info.protocol_version, PROTOCOL_VERSION);
    assert_eq!(info.firmware, "io-srv-alice");
    assert_eq!(info.mcu, Mcu::Pic16f877);
    assert_eq!(
        (
            info.clock_hz,
            info.flash_bytes,
            info.ram_bytes,
            info.eeprom_bytes
        ),
        (4_000_000, 14_336, 368, 256)
    );
    assert_eq!(info.max_frame, 26);
    assert!(info.has(caps::PIN_IO | caps::SERVO | caps::ROBOT));
    assert!(!info.has(caps::LEARNER));
    assert_eq!(s.stats().frames, 1, "the boot Identity came unasked");
    assert_eq!(s.link().baud(), Some(19_231), "SPBRG 12 with BRGH at 4 MHz");
    // Through a device spec, as the CLI opens it.
    let spec = DeviceSpec::emulated(
        &format!("emulated:pic16f877:{}", image().display()),
        LinkProfile::Uart,
        1,
    )
    .unwrap();
    let mut link = spec.open_emulated().unwrap().expect("emulated");
    assert_eq!(link.mcu(), McuKind::Pic16f877);
    link.pause(Duration::from_millis(50));
}

#[test]
fn every_request_io_server_implements() {
    let mut s = session();
    let again = s.identify().expect("identify");
    assert_eq!(&again, s.info());
    let pong = s.ping().expect("ping");
    // An 8-byte Ping and a 14-byte Pong at 19,231 baud: 11.4 ms of wire, plus the firmware's
    // decode, clock read and encode (about 3.5 ms at 1 us an instruction).
    assert!(
        pong.round_trip > Duration::from_millis(11) && pong.round_trip < Duration::from_millis(17),
        "{pong:?}"
    );

    // RD2 = pin 26 (8 x port D + 2).
    s.set_pin_mode(26, PinMode::Output).expect("pin mode");
    s.digital_write(26, true).expect("write high");
    assert!(
        s.link()
            .board()
            .pin_level(Pin::new(PortName::D, 2))
            .expect("RD2")
    );
    s.digital_write(26, false).expect("write low");
    assert!(
        !s.link()
            .board()
            .pin_level(Pin::new(PortName::D, 2))
            .expect("RD2")
    );
    s.set_pin_mode(27, PinMode::Input).expect("pin mode");
    for high in [true, false] {
        s.link_mut()
            .board_mut()
            .set_pin(Pin::new(PortName::D, 3), high)
            .expect("RD3");
        assert_eq!(s.digital_read(27).expect("read"), high);
    }
    s.link_mut()
        .board_mut()
        .set_adc_voltage(6, 2.5)
        .expect("AN6");
    let counts = s.analog_read(6).expect("analog read");
    assert!(counts.abs_diff(512) <= 1, "{counts}");
    s.set_pin_mode(17, PinMode::Pwm).expect("pwm mode on RC1");
    s.analog_write(17, 128).expect("pwm");
    s.servo_config(24, 1_000, 2_000).expect("servo config");
    s.servo_write(24, ServoValue::Angle(90))
        .expect("servo write");
    assert_eq!(s.capabilities().expect("capabilities").len(), 35);
    for (ch, v) in [0.4, 1.9, 3.1, 4.6].into_iter().enumerate() {
        s.link_mut()
            .board_mut()
            .set_adc_voltage(ch as u8, v)
            .expect("ADC");
    }
    let obs = s.observe().expect("observe");
    assert_eq!(obs.sensors.len(), 4);
    assert_eq!(obs.encoders, vec![0, 0]);
    let done = s.act(2).expect("act");
    assert_eq!(done.action, 2);
    let b = |bit| {
        s.link()
            .board()
            .pin_level(Pin::new(PortName::B, bit))
            .expect("RB")
    };
    assert_eq!(
        [b(0), b(1), b(2), b(3)],
        [true, false, false, true],
        "turn right: left forward, right back"
    );

    s.sampling_interval(50).expect("interval");
    s.report_analog(0, true).expect("report on");
    s.report_digital(3, true).expect("report port on");
    s.poll(Duration::from_millis(260)).expect("poll");
    s.report_analog(0, false).expect("report off");
    s.report_digital(3, false).expect("report port off");
    let reports = s.take_reports();
    let analog = reports
        .iter()
        .filter(|r| matches!(r, Report::Analog { channel: 0, .. }))
        .count();
    let digital = reports
        .iter()
        .filter(|r| matches!(r, Report::DigitalPort { port: 3, .. }))
        .count();
    assert!(
        (4..=7).contains(&analog),
        "{analog} analog reports in ~260 ms at 50 ms: {reports:?}"
    );
    assert!(
        digital >= 1,
        "the port is reported when turned on: {reports:?}"
    );
    let counters = s
        .request(Body::RewardStatsRead { first_minute: 0 })
        .expect("counters");
    assert!(
        matches!(
            counters,
            Body::RewardStats {
                first_minute: 0,
                total_minutes: 11,
                ..
            }
        ),
        "{counters:?}"
    );
    let st = *s.stats();
    assert_eq!(
        (
            st.crc_errors,
            st.framing_errors,
            st.late_replies,
            st.mismatched_replies,
            st.retries
        ),
        (0, 0, 0, 0, 0)
    );
    assert_eq!(st.requests_timed_out, 0);
}

#[test]
fn refusals_are_typed_errors() {
    let mut s = session();
    let err = s.analog_read(8).unwrap_err();
    assert!(
        matches!(
            err,
            SessionError::Device {
                request: "AnalogRead",
                code: ErrorCode::OutOfRange
            }
        ),
        "{err:?}"
    );
    let err = s.act(4).unwrap_err();
    assert!(
        matches!(
            err,
            SessionError::Device {
                code: ErrorCode::OutOfRange,
                ..
            }
        ),
        "{err:?}"
    );
    let err = s.digital_write(22, true).unwrap_err();
    assert!(
        matches!(
            err,
            SessionError::Device {
                code: ErrorCode::OutOfRange,
                ..
            }
        ),
        "RC6 is the USART's: {err:?}"
    );
    let params = LearnParams {
        states: 4,
        actions: 4,
        q_init: 10,
        q_max: 240,
        theta_q: 100,
        v_high: 64,
        gamma_high: 2,
        v_low: 32,
        gamma_low: 1,
        period_ms: 200,
        seed: 1,
    };
    assert!(matches!(
        s.learn_start(params).unwrap_err(),
        SessionError::Unsupported { .. }
    ));
    let err = s.request(Body::LearnStop).unwrap_err();
    assert!(
        matches!(
            err,
            SessionError::Device {
                code: ErrorCode::UnknownMessage,
                ..
            }
        ),
        "{err:?}"
    );
}

#[test]
fn observe_and_act_drive_alice_in_the_x_maze() {
    let world = AliceWired::new(
        Maze::new(MazeKind::X),
        AlicePins::for_mcu(McuKind::Pic16f877),
        5,
    );
    let link = EmulatedLink::with_world(
        McuKind::Pic16f877,
        image(),
        Box::new(world),
        LinkProfile::Uart,
        1,
    )
    .expect("image");
    let mut s = Session::open(link, SessionConfig::default()).expect("handshake");
    let metrics = |s: &Session<EmulatedLink>| -> HashMap<&'static str, f64> {
        s.link()
            .world()
            .expect("a world")
            .metrics()
            .into_iter()
            .collect()
    };
    let y0 = metrics(&s)["y_mm"];
    let first = s.observe().expect("observe");
    s.act(0).expect("straight ahead");
    s.link_mut().pause(Duration::from_secs(1));
    let m = metrics(&s);
    assert!(
        (37.0..42.0).contains(&(m["y_mm"] - y0)),
        "40 mm in a second: {m:?}"
    );
    // Steps of 200 ms, as compact-q's learning cycle: observe, act; each Act toggles the marker.
    let mut last = first;
    for i in 0..10u8 {
        let obs = s.observe().expect("observe");
        assert!(obs.millis >= last.millis, "device time goes on");
        s.act(if obs.sensors[0] > 400 { 1 } else { 0 })
            .expect("act");
        s.link_mut().pause(Duration::from_millis(200));
        last = obs;
        let _ = i;
    }
    s.act(3).expect("stop");
    let m = metrics(&s);
    assert_eq!(
        m["steps"], 12.0,
        "the world saw one step-marker toggle per Act: {m:?}"
    );
    assert!(m["forward_s"] > 1.0, "{m:?}");
    assert_eq!(s.stats().requests_timed_out, 0);
}
