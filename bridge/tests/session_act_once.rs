//! Exactly-once Act across retries (the wire rule in tether-protocol's message docs): the session
//! retries a request with the seq of its first attempt, and io-server answers a repeated Act with that
//! seq by re-sending its ActDone without acting again. Over the emulated io-server-qbot with bytes
//! dropped on the link (replies lost), every Act the session reports done stepped the quadruped
//! exactly once: its step marker (D13) toggled once, and its grid positions moved as one step moves
//! them.

use std::path::PathBuf;
use std::time::Duration;
use tether_bridge::link::{EmulatedLink, FaultConfig, FaultyLink, LinkProfile};
use tether_bridge::session::{Session, SessionConfig, SessionError};
use tether_emulator::board::{Pin, PinEdge, PortName};

/// Acts in the run.
const ACTS: usize = 300;
/// Grid positions per motor (robots/qbot.h).
const POSITIONS: u16 = 5;
/// The step marker, D13 = PB5.
const MARKER: Pin = Pin::new(PortName::B, 5);

fn qbot() -> EmulatedLink {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../firmware/images/atmega328p/io-server-qbot.elf");
    EmulatedLink::open_image(path, LinkProfile::Uart, 1).expect("image")
}

/// One Act on the host's copy of the grid (robot.c, ROBOT_KIND_QUAD): bit j of the action moves motor
/// j up one or down two, clamped; the fifth sensor is the mask of the motors clamped.
fn step(pos: &mut [u16], action: u8) {
    let mut mask = 0;
    for (j, p) in pos.iter_mut().take(4).enumerate() {
        if action >> j & 1 == 1 {
            if *p + 1 < POSITIONS {
                *p += 1;
            } else {
                mask |= 1 << j;
            }
        } else if *p >= 2 {
            *p -= 2;
        } else {
            *p = 0;
            mask |= 1 << j;
        }
    }
    pos[4] = mask;
}

fn marker_toggles(s: &mut Session<FaultyLink<EmulatedLink>>) -> usize {
    let mut edges: Vec<PinEdge> = Vec::new();
    s.link_mut().inner_mut().board_mut().drain_pin_edges(&mut edges);
    edges.iter().filter(|e| e.pin == MARKER).count()
}

#[test]
fn a_retried_act_steps_the_robot_once() {
    let cfg = FaultConfig { drop: 0.02, ..FaultConfig::none(11) };
    let link = FaultyLink::new(qbot(), cfg);
    let config = SessionConfig { timeout: Duration::from_millis(30), retries: 6, ..SessionConfig::default() };
    let mut s = Session::open(link, config).expect("handshake through the faults");
    let mut pos = loop {
        match s.observe() {
            Ok(o) => break o.sensors,
            Err(SessionError::Timeout { .. }) => continue,
            Err(e) => panic!("{e}"),
        }
    };
    assert_eq!(pos, [2, 2, 2, 2, 0], "robot_init's middle positions");
    marker_toggles(&mut s);
    let (mut done, mut lost) = (0, 0);
    for i in 0..ACTS {
        let action = (i * 7 % 16) as u8;
        match s.act(action) {
            Ok(d) => {
                assert_eq!(d.action, action);
                assert_eq!(marker_toggles(&mut s), 1, "Act {i}: the step marker toggled once");
                step(&mut pos, action);
                done += 1;
            }
            // Every attempt's reply lost: the device acted once or not at all; the next Observe says.
            Err(SessionError::Timeout { .. }) => {
                assert!(marker_toggles(&mut s) <= 1, "Act {i}: stepped more than once");
                lost += 1;
                pos.clear();
            }
            Err(e) => panic!("Act {i}: {e}"),
        }
        let seen = loop {
            match s.observe() {
                Ok(o) => break o.sensors,
                Err(SessionError::Timeout { .. }) => continue,
                Err(e) => panic!("{e}"),
            }
        };
        if !pos.is_empty() {
            assert_eq!(seen, pos, "Act {i} ({action:#06b}): the grid after one step");
        }
        pos = seen;
    }
    let st = *s.stats();
    println!("{done} Acts done, {lost} timed out; {st:?}");
    assert!(done >= ACTS * 95 / 100, "{done} of {ACTS}");
    // Replies were lost and the Acts retried, so repeats happened, and none acted twice (above).
    assert!(st.retries > 20, "{st:?}");
    assert!(st.crc_errors + st.framing_errors > 0, "replies were damaged: {st:?}");
    // One seq per request: every retry's reply is the request's, none late or twice (drops only).
    assert_eq!((st.late_replies, st.duplicate_replies), (0, 0), "{st:?}");
    assert_eq!(st.mismatched_replies, 0, "{st:?}");
    assert_eq!(st.device_errors, 0, "{st:?}");
}
