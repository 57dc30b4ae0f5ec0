//! Fault injection between the session and the emulated io-server: dropped, corrupted, duplicated and
//! delayed bytes, frames cut mid-way, the device unplugged. Every request completes with the right
//! answer or times out, nothing is mismatched, the counts add up, and a seed gives the same run.

use std::path::PathBuf;
use std::time::Duration;
use tether_bridge::link::{EmulatedLink, FaultConfig, FaultCounts, FaultyLink, Link, LinkProfile, Reconnect, Unplug};
use tether_bridge::session::{Session, SessionConfig, SessionError, SessionStats};
use tether_emulator::board::{Pin, PortName};

const REQUESTS: usize = 400;
/// ADC voltages on channels 0..4, so every analog reading names the channel it came from.
const VOLTS: [f64; 4] = [0.5, 1.5, 2.5, 3.5];

fn alice() -> EmulatedLink {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../firmware/images/atmega328p/io-server-alice.elf");
    let mut link = EmulatedLink::open_image(path, LinkProfile::Uart, 1).expect("image");
    for (ch, v) in VOLTS.iter().enumerate() {
        link.board_mut().set_adc_voltage(ch as u8, *v).expect("ADC");
    }
    link
}

fn quick() -> SessionConfig {
    SessionConfig { timeout: Duration::from_millis(40), retries: 4, ..SessionConfig::default() }
}

fn faults(seed: u64) -> FaultConfig {
    FaultConfig {
        seed,
        drop: 0.003,
        corrupt: 0.003,
        duplicate: 0.003,
        delay: 0.003,
        max_delay: Duration::from_millis(60),
        cut: 0.002,
        max_cut: 24,
        unplugs: Vec::new(),
    }
}

/// What one request gave: Ok with a check that it answered what was asked, or a timeout.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Outcome {
    Ok(u32),
    TimedOut,
}

/// Runs `REQUESTS` mixed requests, checking every answer; returns the outcomes and counts.
fn run(seed: u64) -> (Vec<Outcome>, SessionStats, FaultCounts, FaultCounts) {
    let link = FaultyLink::new(alice(), faults(seed));
    let mut s = Session::open(link, quick()).expect("handshake through the faults");
    s.set_pin_mode(11, tether_protocol::PinMode::Input).expect("pin mode");
    let mut outcomes = Vec::new();
    for i in 0..REQUESTS {
        let result: Result<u32, SessionError> = match i % 5 {
            0 => s.ping().map(|p| p.device_time_us),
            1 => {
                let ch = (i / 5 % 4) as u8;
                s.analog_read(ch).map(|v| {
                    let want = VOLTS[ch as usize] / 5.0 * 1023.0;
                    assert!((f64::from(v) - want).abs() <= 1.5, "request {i}: ADC{ch} read {v}, want {want:.0}");
                    u32::from(v)
                })
            }
            2 => {
                let high = i % 2 == 0;
                s.link_mut().inner_mut().board_mut().set_pin(Pin::new(PortName::B, 3), high).expect("PB3");
                s.digital_read(11).map(|v| {
                    assert_eq!(v, high, "request {i}: D11 read back wrong");
                    u32::from(v)
                })
            }
            3 => {
                let action = (i / 5 % 4) as u8;
                s.act(action).map(|done| {
                    assert_eq!(done.action, action, "request {i}: ActDone for another action");
                    u32::from(action)
                })
            }
            _ => s.observe().map(|o| {
                assert_eq!(o.sensors.len(), 4, "request {i}");
                u32::from(o.sensors[2])
            }),
        };
        outcomes.push(match result {
            Ok(v) => Outcome::Ok(v),
            Err(SessionError::Timeout { .. }) => Outcome::TimedOut,
            Err(e) => panic!("request {i}: neither an answer nor a timeout: {e}"),
        });
    }
    let stats = *s.stats();
    let link = s.into_link();
    (outcomes, stats, link.to_host_counts(), link.to_device_counts())
}

#[test]
fn the_session_recovers_from_every_kind_of_damage() {
    let (outcomes, st, up, down) = run(2026);
    println!("{st:#?}\nto host {up:?}\nto device {down:?}");
    let ok = outcomes.iter().filter(|o| matches!(o, Outcome::Ok(_))).count();
    let timed_out = outcomes.len() - ok;
    // Every kind of fault happened both ways.
    for c in [up, down] {
        assert!(c.dropped > 0 && c.corrupted > 0 && c.duplicated > 0 && c.delayed > 0 && c.cuts > 0, "{c:?}");
    }
    // The session saw the damage and counted it, never as a wrong answer.
    assert!(st.crc_errors + st.framing_errors > 0, "{st:?}");
    assert!(st.device_frame_errors > 0, "the device reported our damaged requests: {st:?}");
    assert!(st.retries > 0);
    assert_eq!(st.mismatched_replies, 0);
    assert_eq!(st.device_errors, 0);
    assert_eq!(st.reports, 0, "no reporting was turned on: a stray AnalogValue is a late reply");
    // Counted requests add up (the pin-mode call before the loop included).
    assert_eq!(st.requests_ok + st.requests_timed_out, REQUESTS as u64 + 1);
    assert_eq!(st.requests_timed_out, timed_out as u64);
    // Retries make almost every request succeed: five attempts each at these rates.
    assert!(ok >= REQUESTS * 98 / 100, "{ok} of {REQUESTS} completed");
    // No more frames were damaged than faults reached the host.
    let damaged_frames = st.crc_errors + st.framing_errors + st.undecodable;
    assert!(damaged_frames <= up.dropped + up.corrupted + up.duplicated + up.cuts, "{st:?} {up:?}");
}

#[test]
fn a_seed_gives_the_same_run_and_another_seed_another() {
    let a = run(7);
    assert_eq!(a, run(7));
    let b = run(8);
    assert_ne!((a.1, a.2), (b.1, b.2));
}

#[test]
fn unplugged_mid_run_the_session_reconnects_and_the_run_goes_on() {
    let mut cfg = FaultConfig::none(1);
    cfg.unplugs = vec![
        Unplug { at: Duration::from_millis(300), after: Duration::from_millis(700) },
        Unplug { at: Duration::from_millis(1_500), after: Duration::from_millis(100) },
    ];
    let mut s = Session::open(FaultyLink::new(alice(), cfg), quick()).expect("handshake");
    let mut millis = Vec::new();
    while s.link().now() < Duration::from_millis(2_500) {
        let obs = s.observe().expect("every request completes across the unplugs");
        millis.push(obs.millis);
        s.link_mut().pause(Duration::from_millis(20));
    }
    assert_eq!(s.stats().reconnects, 2, "{:?}", s.stats());
    assert_eq!(s.link().unplugs(), 2);
    // The device really was power-cycled: its clock went back to 0 at each replug.
    let restarts = millis.windows(2).filter(|w| w[1] < w[0]).count();
    assert_eq!(restarts, 2, "{millis:?}");
    assert_eq!(s.info().firmware, "io-srv-alice");
}

#[test]
fn a_device_that_never_comes_back_is_a_gone_error() {
    let mut cfg = FaultConfig::none(1);
    cfg.unplugs = vec![Unplug { at: Duration::from_millis(10), after: Duration::from_secs(3_600) }];
    let config = SessionConfig { reconnect: Reconnect { timeout: Duration::from_secs(5), ..Reconnect::default() }, ..quick() };
    let mut s = Session::open(FaultyLink::new(alice(), cfg), config).expect("handshake");
    s.link_mut().pause(Duration::from_millis(20));
    let err = s.ping().unwrap_err();
    let SessionError::Gone { waited, .. } = err else { panic!("{err:?}") };
    assert!(waited >= Duration::from_secs(5) && waited < Duration::from_secs(8), "{waited:?}");
}
