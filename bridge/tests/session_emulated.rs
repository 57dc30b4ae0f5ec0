//! A session over the in-process emulated ATmega328P running the committed io-server image: the
//! handshake, every request the firmware implements, refusals, timeouts and the link profiles.

use std::path::PathBuf;
use std::time::Duration;
use tether_bridge::link::{EmulatedLink, FaultConfig, FaultyLink, Link, LinkProfile};
use tether_bridge::session::{Report, Session, SessionConfig, SessionError};
use tether_emulator::board::{Pin, PortName};
use tether_protocol::message::caps;
use tether_protocol::{ErrorCode, LearnParams, Mcu, PROTOCOL_VERSION, PinMode, ServoValue};

fn image(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join(name)
}

fn alice(profile: LinkProfile) -> Session<EmulatedLink> {
    let link = EmulatedLink::open_image(image("firmware/images/atmega328p/io-server-alice.elf"), profile, 1)
        .expect("the committed image loads");
    Session::open(link, SessionConfig::default()).expect("handshake")
}

#[test]
fn handshake_takes_the_boot_identity_and_its_limits() {
    let s = alice(LinkProfile::Uart);
    let info = s.info();
    assert_eq!(info.protocol_version, PROTOCOL_VERSION);
    assert_eq!(info.firmware, "io-srv-alice");
    assert_eq!(info.mcu, Mcu::Atmega328p);
    assert_eq!(info.clock_hz, 16_000_000);
    assert_eq!(info.max_frame, 66);
    assert!(info.has(caps::PIN_IO | caps::SERVO | caps::ROBOT));
    assert!(!info.has(caps::LEARNER));
    // The boot Identity came by itself within ~2 ms of emulated time: no request was needed.
    assert!(s.link().now() < Duration::from_millis(5), "{:?}", s.link().now());
    assert_eq!(s.stats().frames, 1);
    assert_eq!(s.link().baud(), Some(117_647), "UBRR0 16 with U2X0 at 16 MHz");
}

#[test]
fn every_request_io_server_implements() {
    let mut s = alice(LinkProfile::Uart);
    let again = s.identify().expect("identify");
    assert_eq!(&again, s.info());

    let pong = s.ping().expect("ping");
    // A 7-8 byte Ping and an 11-13 byte Pong at 117,647 baud: 1.5-1.8 ms of wire, plus the firmware.
    assert!(pong.round_trip > Duration::from_micros(1_500) && pong.round_trip < Duration::from_millis(3), "{pong:?}");

    s.set_pin_mode(12, PinMode::Output).expect("pin mode");
    s.digital_write(12, true).expect("write high");
    assert!(s.link().board().pin_level(Pin::new(PortName::B, 4)).expect("PB4"));
    s.digital_write(12, false).expect("write low");
    assert!(!s.link().board().pin_level(Pin::new(PortName::B, 4)).expect("PB4"));

    s.set_pin_mode(11, PinMode::Input).expect("pin mode");
    for high in [true, false] {
        s.link_mut().board_mut().set_pin(Pin::new(PortName::B, 3), high).expect("PB3");
        assert_eq!(s.digital_read(11).expect("read"), high);
    }

    s.link_mut().board_mut().set_adc_voltage(2, 2.5).expect("ADC2");
    let counts = s.analog_read(2).expect("analog read");
    assert!(counts.abs_diff(511) <= 1, "{counts}");

    // PWM on D11 (OC2A; D3 is the right wheel's encoder input on Alice).
    s.set_pin_mode(11, PinMode::Pwm).expect("pwm mode");
    s.analog_write(11, 128).expect("pwm");

    s.servo_config(9, 1_000, 2_000).expect("servo config");
    s.servo_write(9, ServoValue::Angle(90)).expect("servo write");

    let pins = s.capabilities().expect("capabilities");
    assert_eq!(pins.len(), 20);

    for (ch, v) in [0.4, 1.9, 3.1, 4.6].into_iter().enumerate() {
        s.link_mut().board_mut().set_adc_voltage(ch as u8, v).expect("ADC");
    }
    let obs = s.observe().expect("observe");
    assert_eq!(obs.sensors.len(), 4);
    assert_eq!(obs.encoders, vec![0, 0]);
    let done = s.act(2).expect("act");
    assert_eq!(done.action, 2);
    assert!(s.link().board().pin_level(Pin::new(PortName::D, 5)).expect("PD5"), "left enable on");
    assert!(!s.link().board().pin_level(Pin::new(PortName::D, 7)).expect("PD7"), "right backwards");

    s.sampling_interval(20).expect("interval");
    s.report_analog(0, true).expect("report on");
    s.report_digital(1, true).expect("report port on");
    s.poll(Duration::from_millis(105)).expect("poll");
    s.report_analog(0, false).expect("report off");
    s.report_digital(1, false).expect("report port off");
    let reports = s.take_reports();
    let analog = reports.iter().filter(|r| matches!(r, Report::Analog { channel: 0, .. })).count();
    let digital = reports.iter().filter(|r| matches!(r, Report::DigitalPort { port: 1, .. })).count();
    assert!((4..=7).contains(&analog), "{analog} analog reports in ~105 ms at 20 ms: {reports:?}");
    assert!(digital >= 1, "the port is reported when turned on: {reports:?}");

    // io-server answers RewardStatsRead with its counters (it has no learner).
    let counters = s.request(tether_protocol::Body::RewardStatsRead { first_minute: 0 }).expect("counters");
    assert!(matches!(counters, tether_protocol::Body::RewardStats { first_minute: 0, .. }), "{counters:?}");

    let st = *s.stats();
    assert_eq!((st.crc_errors, st.framing_errors, st.late_replies, st.mismatched_replies, st.retries), (0, 0, 0, 0, 0));
    assert_eq!(st.requests_timed_out, 0);
}

#[test]
fn refusals_are_typed_errors() {
    let mut s = alice(LinkProfile::Uart);
    let err = s.analog_read(8).unwrap_err();
    assert!(matches!(err, SessionError::Device { request: "AnalogRead", code: ErrorCode::OutOfRange }), "{err:?}");
    let err = s.act(4).unwrap_err();
    assert!(matches!(err, SessionError::Device { code: ErrorCode::OutOfRange, .. }), "{err:?}");
    // The learner calls are checked against the Identity and not even sent.
    let written = s.stats().bytes_written;
    let params = LearnParams {
        states: 4, actions: 4, q_init: 10, q_max: 240, theta_q: 100, v_high: 64, gamma_high: 2, v_low: 32,
        gamma_low: 1, period_ms: 200, seed: 1,
    };
    for err in [s.learn_start(params).unwrap_err(), s.learn_stop().unwrap_err(), s.policy_save().unwrap_err()] {
        assert!(matches!(err, SessionError::Unsupported { .. }), "{err:?}");
    }
    assert!(matches!(s.qtable_read(0, 8).unwrap_err(), SessionError::Unsupported { capability: caps::LEARNER, .. }));
    assert_eq!(s.stats().bytes_written, written);
    // Sent anyway, the firmware says it does not know the message.
    let err = s.request(tether_protocol::Body::LearnStop).unwrap_err();
    assert!(matches!(err, SessionError::Device { code: ErrorCode::UnknownMessage, .. }), "{err:?}");
    assert_eq!(s.stats().device_errors, 3);
}

#[test]
fn a_link_that_loses_every_byte_times_out_after_its_retries() {
    let link = EmulatedLink::open_image(image("firmware/images/atmega328p/io-server-alice.elf"), LinkProfile::Uart, 1)
        .expect("image");
    let mut s = Session::open(FaultyLink::new(link, FaultConfig::none(3)), SessionConfig::default()).expect("handshake");
    let mut cfg = FaultConfig::none(3);
    cfg.drop = 1.0;
    s.link_mut().set_config(cfg);
    let before = s.link().now();
    let err = s.ping().unwrap_err();
    assert!(matches!(err, SessionError::Timeout { request: "Ping", attempts: 4, .. }), "{err:?}");
    // Four attempts of 500 ms on the emulated clock, to the microsecond step of the board.
    let waited = s.link().now() - before;
    assert!(waited >= Duration::from_secs(2) && waited < Duration::from_millis(2_001), "{waited:?}");
    assert_eq!((s.stats().retries, s.stats().requests_timed_out), (3, 1));
    // The line comes back: the next request simply works.
    s.link_mut().set_config(FaultConfig::none(4));
    s.ping().expect("ping after the line came back");
}

#[test]
fn firmware_that_is_not_tethers_gives_no_identity_with_what_it_sent() {
    let link = EmulatedLink::open_image(image("bridge/tests/fixtures/echo.elf"), LinkProfile::Uart, 1).expect("image");
    let err = Session::open(link, SessionConfig::default()).unwrap_err();
    let SessionError::NoIdentity { asked, received, waited, .. } = &err else { panic!("{err:?}") };
    assert_eq!(*asked, 6, "asked at 0.25, 0.75, ... 2.75 s");
    assert_eq!(*waited, Duration::from_secs(3));
    assert!(!received.is_empty(), "the echo firmware sent our requests back");
    assert!(err.to_string().contains("received"), "{err}");
}

#[test]
fn profiles_give_their_round_trips_on_the_emulated_clock() {
    let median = |profile| {
        let mut s = alice(profile);
        let mut rtts: Vec<Duration> = (0..21).map(|_| s.ping().expect("ping").round_trip).collect();
        rtts.sort();
        rtts[10]
    };
    let uart = median(LinkProfile::Uart);
    let cdc = median(LinkProfile::UsbCdc);
    let ftdi = median(LinkProfile::Ftdi);
    let hc05 = median(LinkProfile::Hc05);
    assert!(uart < Duration::from_millis(3), "uart {uart:?}");
    assert!(cdc >= Duration::from_millis(4) && cdc < Duration::from_millis(8), "usb-cdc {cdc:?}");
    assert!(ftdi >= Duration::from_millis(16) && ftdi < Duration::from_millis(20), "ftdi {ftdi:?}");
    assert!(hc05 >= Duration::from_millis(100) && hc05 < Duration::from_millis(155), "hc05 {hc05:?}");
}

#[test]
fn the_same_seed_gives_the_same_run() {
    let run = || {
        let mut s = alice(LinkProfile::Hc05);
        let rtts: Vec<Duration> = (0..10).map(|_| s.ping().expect("ping").round_trip).collect();
        (rtts, s.link().now())
    };
    assert_eq!(run(), run());
}
