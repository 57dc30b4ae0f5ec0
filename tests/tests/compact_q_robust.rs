//! Robustness of the committed compact-q images: a long stream of random bytes, corrupted frames,
//! oversize frames, well-framed payloads of random bytes (good CRC, anything inside), valid requests
//! compact-q does not take, and valid requests with out-of-range values, interleaved with checked
//! requests, all while the learner runs its 200 ms cycles. The firmware must never reset (no second
//! Identity unasked), never hang (every reply arrives), never overflow the PIC's 8-level hardware
//! stack, never lose a received byte, and answer every frame exactly as predicted.
//!
//! Every reply is predicted, not tolerated: the stream also goes through tether-protocol's
//! `Decoder<24>` (the firmware's CQ_RX_BUF), so the test knows which frame results the device sees,
//! and a model of compact-q's request handling (firmware/compact-q/cq_main.c: an index it does not
//! take is UnknownMessage before any field is looked at; the fields of those it takes are checked as
//! postcard does) says what each earns. The host waits for the replies a unit of the stream earns
//! before sending the next, as a host does on a 19200-baud link with a 32-byte receive ring.
//!
//! Frames: `COMPACT_Q_FRAMES` (default 100,000 per image, what CI runs). A longer run:
//! `COMPACT_Q_FRAMES=1000000 cargo test -p tether-tests --test compact_q_robust -- --nocapture`.

mod cq_dev;

use std::collections::VecDeque;

use cq_dev::{Dev, Mcu, paper_params};
use tether_protocol::{
    Body, Decoder, Envelope, ErrorCode, MAX_FRAME, PinMode, decode_payload, encode, encode_raw,
};

/// The firmware's decoder size (CQ_RX_BUF).
const DEVICE_BUF: usize = 24;
/// Default frame count (CI).
const DEFAULT_FRAMES: u64 = 100_000;
/// Cells of the table.
const CELLS: u16 = 45;
/// Body indexes compact-q takes.
const TAKEN: [u8; 8] = [0, 2, 25, 26, 27, 28, 29, 31];

/// splitmix64: a fixed generator so every run feeds the same stream.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn byte(&mut self) -> u8 {
        self.next() as u8
    }
}

/// What the host expects back for one frame the device decodes.
#[derive(Debug, Clone)]
enum Expect {
    /// Exactly this message.
    Exact(Envelope),
    /// A reply of this shape to this request.
    Reply(u8, Body),
}

/// What tether-protocol's `read_varint` makes of the variant index (None: undecodable).
fn index_of(rest: &[u8]) -> Option<u64> {
    let mut value = 0u64;
    for (i, &b) in rest.iter().take(5).enumerate() {
        value |= u64::from(b & 0x7F) << (7 * i);
        if b & 0x80 == 0 {
            return Some(value);
        }
    }
    None
}

/// What compact-q answers a frame with a good CRC (`payload`), per cq_main.c's `request`.
fn predict(payload: &[u8], identity: &Body, policy_saved: bool) -> Expect {
    let error = |seq, code| {
        Expect::Exact(Envelope {
            seq,
            body: Body::Error { code },
        })
    };
    let Some(&seq) = payload.first() else {
        return error(0, ErrorCode::Undecodable);
    };
    let Some(index) = index_of(&payload[1..]) else {
        return error(seq, ErrorCode::Undecodable);
    };
    if index >= 33 || !TAKEN.contains(&(index as u8)) {
        return error(seq, ErrorCode::UnknownMessage);
    }
    let env = match decode_payload(payload) {
        Ok(env) => env,
        Err(_) => return error(seq, ErrorCode::Undecodable),
    };
    let exact = |body| Expect::Exact(Envelope { seq, body });
    match env.body {
        Body::IdentityRequest => exact(identity.clone()),
        Body::LearnStart { params } => {
            let ok = params.states == 15
                && params.actions == 3
                && params.q_init <= params.q_max
                && (20..=60_000).contains(&params.period_ms);
            if ok {
                Expect::Reply(seq, env.body)
            } else {
                error(seq, ErrorCode::OutOfRange)
            }
        }
        Body::PolicyLoad if !policy_saved => error(seq, ErrorCode::OutOfRange),
        Body::LearnStop | Body::PolicySave | Body::PolicyLoad => exact(Body::Ack),
        Body::QTableRead { offset, len } if offset > CELLS || len > 32 => {
            error(seq, ErrorCode::OutOfRange)
        }
        body => Expect::Reply(seq, body),
    }
}

/// Checks a reply against its request's expectation.
fn check(got: &Envelope, want: &Expect, last_us: &mut u32) {
    match want {
        Expect::Exact(e) => assert_eq!(got, e),
        Expect::Reply(seq, request) => {
            assert_eq!(got.seq, *seq, "seq of the reply to {request:?}: {got:?}");
            match (request, &got.body) {
                (
                    Body::Ping { host_time_us },
                    Body::Pong {
                        host_time_us: echo,
                        device_time_us,
                    },
                ) => {
                    assert_eq!(echo, host_time_us);
                    // Microseconds since reset wrap after 71.6 minutes: forward in wrapping arithmetic.
                    assert!(
                        device_time_us.wrapping_sub(*last_us) < 1 << 31,
                        "device time went back: {device_time_us} after {last_us}"
                    );
                    *last_us = *device_time_us;
                }
                (
                    Body::QTableRead { offset, len },
                    Body::QTableChunk {
                        offset: o,
                        total,
                        values,
                    },
                ) => {
                    assert_eq!((o, *total), (offset, CELLS));
                    assert_eq!(
                        values.len(),
                        usize::from(*len).min(usize::from(CELLS - offset))
                    );
                    assert!(
                        values.iter().all(|&q| q <= 240),
                        "a cell above q_max: {values:?}"
                    );
                }
                (
                    Body::RewardStatsRead { first_minute },
                    Body::RewardStats {
                        first_minute: f,
                        total_minutes,
                        sums,
                    },
                ) => {
                    assert_eq!(f, first_minute);
                    let n = total_minutes.saturating_sub(*first_minute).min(12);
                    assert_eq!(sums.len(), usize::from(n));
                    assert!(sums.iter().all(|s| s.unsigned_abs() <= 300));
                }
                (Body::LearnStart { .. }, Body::Ack) => {}
                (req, rep) => panic!("{rep:?} does not answer {req:?}"),
            }
        }
    }
}

/// A valid request compact-q answers with Error(OutOfRange) or Error(UnknownMessage).
fn refused(rng: &mut Rng) -> (Body, ErrorCode) {
    let mut p = paper_params(rng.next() as u32);
    match rng.below(9) {
        0 => {
            p.states = if rng.below(2) == 0 {
                rng.below(15) as u8
            } else {
                16 + rng.below(240) as u8
            }
        }
        1 => {
            p.actions = if rng.below(2) == 0 {
                rng.below(3) as u8
            } else {
                4 + rng.below(252) as u8
            }
        }
        2 => {
            p.q_max = rng.below(255) as u8;
            p.q_init = p.q_max + 1 + rng.below(u64::from(255 - p.q_max)) as u8;
        }
        3 => p.period_ms = rng.below(20) as u16,
        4 => p.period_ms = 60_001 + rng.below(5_535) as u16,
        5 => {
            return (
                Body::QTableRead {
                    offset: 46 + rng.below(65_490) as u16,
                    len: rng.below(33) as u8,
                },
                ErrorCode::OutOfRange,
            );
        }
        6 => {
            return (
                Body::QTableRead {
                    offset: rng.below(46) as u16,
                    len: 33 + rng.below(223) as u8,
                },
                ErrorCode::OutOfRange,
            );
        }
        7 => {
            return (
                Body::SetPinMode {
                    pin: rng.byte(),
                    mode: PinMode::Output,
                },
                ErrorCode::UnknownMessage,
            );
        }
        _ => {
            let body = match rng.below(4) {
                0 => Body::Observe,
                1 => Body::Act { action: rng.byte() },
                2 => Body::CapabilityQuery,
                _ => Body::Ack,
            };
            return (body, ErrorCode::UnknownMessage);
        }
    }
    (Body::LearnStart { params: p }, ErrorCode::OutOfRange)
}

/// A valid request whose reply is checked.
fn checked(rng: &mut Rng) -> Body {
    match rng.below(4) {
        0 => Body::Ping {
            host_time_us: rng.next() as u32,
        },
        1 => Body::IdentityRequest,
        2 => Body::QTableRead {
            offset: rng.below(46) as u16,
            len: rng.below(33) as u8,
        },
        _ => Body::RewardStatsRead {
            first_minute: rng.below(4) as u16,
        },
    }
}

#[derive(Debug, Default)]
struct Tally {
    random: u64,
    corrupted: u64,
    oversize: u64,
    raw_payload: u64,
    refused: u64,
    checked: u64,
    /// Error replies, by ErrorCode index.
    errors: [u64; 6],
    replies: u64,
}

fn hostile_stream(mcu: Mcu, default_frames: u64) {
    let frames: u64 = std::env::var("COMPACT_Q_FRAMES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default_frames);
    let (mut dev, boot) = Dev::booted(mcu);
    dev.set_sensors([30, 100, 20, 180]);
    // Learning runs through the whole stream.
    assert_eq!(
        dev.request(
            1,
            Body::LearnStart {
                params: paper_params(0xBAD_5EED)
            }
        ),
        Body::Ack
    );
    let mut mirror: Decoder<DEVICE_BUF> = Decoder::new();
    let mut rng = Rng(0x00C0_FFEE_2777);
    let mut tally = Tally::default();
    let mut seq: u8 = 1;
    let mut last_us = 0u32;
    let mut wire = [0u8; MAX_FRAME];
    let quiet = 4 * mcu.byte_cycles();

    for unit in 0..frames {
        seq = seq.wrapping_add(1);
        let bytes: Vec<u8> = match rng.below(6) {
            0 => {
                tally.random += 1;
                let n = 1 + rng.below(40) as usize;
                let mut b: Vec<u8> = (0..n).map(|_| rng.byte()).collect();
                b.push(0);
                b
            }
            1 => {
                tally.corrupted += 1;
                let n = encode(
                    &Envelope {
                        seq,
                        body: checked(&mut rng),
                    },
                    &mut wire,
                )
                .expect("encodes");
                let mut b = wire[..n].to_vec();
                let i = rng.below(n as u64 - 1) as usize;
                match rng.below(3) {
                    0 => b[i] ^= 1 << rng.below(8),
                    1 => {
                        b.remove(i);
                    }
                    _ => b.insert(i, rng.byte()),
                }
                b
            }
            2 => {
                tally.oversize += 1;
                let n = 27 + rng.below(100) as usize;
                let mut b: Vec<u8> = (0..n).map(|_| 1 + rng.below(255) as u8).collect();
                b.push(0);
                b
            }
            3 => {
                // A good CRC around anything: seq, an index near the ones compact-q takes, random
                // fields (the device's own field checks against postcard's).
                tally.raw_payload += 1;
                let mut p = vec![seq, TAKEN[rng.below(8) as usize]];
                if rng.below(8) == 0 {
                    p[1] = rng.byte();
                }
                let n = rng.below(18) as usize;
                p.extend((0..n).map(|_| {
                    if rng.below(3) == 0 {
                        rng.byte() | 0x80
                    } else {
                        rng.byte()
                    }
                }));
                // Never a valid LearnStart / LearnStop / PolicySave by chance: those change the run's
                // state. A byte more makes such a payload undecodable.
                while matches!(
                    predict(&p, &boot.body, false),
                    Expect::Reply(_, Body::LearnStart { .. })
                        | Expect::Exact(Envelope {
                            body: Body::Ack,
                            ..
                        })
                ) {
                    p.push(1);
                }
                let n = encode_raw(&p, &mut wire).expect("frames");
                wire[..n].to_vec()
            }
            4 => {
                tally.refused += 1;
                let (body, _) = refused(&mut rng);
                let n = encode(&Envelope { seq, body }, &mut wire).expect("encodes");
                wire[..n].to_vec()
            }
            _ => {
                tally.checked += 1;
                let n = encode(
                    &Envelope {
                        seq,
                        body: checked(&mut rng),
                    },
                    &mut wire,
                )
                .expect("encodes");
                wire[..n].to_vec()
            }
        };
        // One delimited piece at a time, as a host waits for the replies to what it sent (a burst of
        // tiny frames at line rate earns more reply bytes than the line can carry back; the 32-byte
        // receive ring would then drop input, which the firmware counts in hal_rx_lost).
        for piece in bytes.split_inclusive(|&b| b == 0) {
            // Predict the replies from the same decoder the device runs.
            let mut expected: VecDeque<Expect> = VecDeque::new();
            for &byte in piece {
                let Some(result) = mirror.push(byte) else {
                    continue;
                };
                let want = match result {
                    Err(e) => match e.code() {
                        Some(code) => Expect::Exact(Envelope {
                            seq: 0,
                            body: Body::Error { code },
                        }),
                        None => continue,
                    },
                    Ok(payload) => {
                        let w = predict(payload, &boot.body, false);
                        if let Expect::Reply(_, Body::LearnStart { .. }) = w {
                            // A random payload that decodes as a valid LearnStart would restart the
                            // run; the generator makes that vanishingly rare: say so if it happens.
                            panic!("the stream produced a valid LearnStart: {payload:02x?}");
                        }
                        if let Expect::Exact(Envelope {
                            body: Body::Ack, ..
                        }) = w
                        {
                            panic!(
                                "the stream produced a valid LearnStop / PolicySave / PolicyLoad: {payload:02x?}"
                            );
                        }
                        w
                    }
                };
                if let Expect::Exact(Envelope {
                    body: Body::Error { code },
                    ..
                }) = &want
                {
                    tally.errors[*code as usize] += 1;
                }
                expected.push_back(want);
            }
            dev.send_raw(piece);
            // Every byte delivered and handled, and every reply in: a hang fails here.
            let deadline = dev.cycles() + mcu.cycle_hz() / 2;
            while (dev.input_pending() > 0 || dev.inbox.len() < expected.len())
                && dev.cycles() < deadline
            {
                dev.run(quiet);
            }
            dev.run(quiet);
            assert!(
                dev.cycles() < deadline,
                "unit {unit}: no reply in half a second after {piece:02x?}: expected {expected:?}, got {:?}, {} bytes lost",
                dev.inbox,
                dev.c_global("hal_rx_lost"),
            );
            assert_eq!(
                dev.c_global("hal_rx_lost"),
                0,
                "unit {unit}: bytes lost receiving {piece:02x?} (replies {:?})",
                dev.inbox
            );
            assert_eq!(
                dev.inbox.len(),
                expected.len(),
                "replies to {piece:02x?}: {:?}",
                dev.inbox
            );
            for want in expected {
                let got = dev.inbox.pop_front().expect("counted");
                let env = got
                    .msg
                    .unwrap_or_else(|e| panic!("an undecodable reply ({e}) to {piece:02x?}"));
                check(&env, &want, &mut last_us);
                tally.replies += 1;
            }
        }
    }
    // Still learning, still answering, nothing lost, no reset, no stack overflow.
    assert_eq!(
        dev.request(seq.wrapping_add(1), Body::IdentityRequest),
        boot.body
    );
    assert_eq!(dev.c_global("hal_rx_lost"), 0, "received bytes lost");
    assert_eq!(dev.c_global("cq_mode"), 1, "still learning");
    assert_eq!(dev.watchdog_resets(), 0);
    assert!(
        !dev.hw_stack_overflowed(),
        "the PIC's hardware stack overflowed (peak {})",
        dev.max_hw_stack
    );
    eprintln!(
        "{mcu:?}: {frames} units, {tally:?}, hardware stack peak {}, {:.1} emulated s",
        dev.max_hw_stack,
        dev.cycles() as f64 / mcu.cycle_hz() as f64
    );
    for code in [
        ErrorCode::BadCrc,
        ErrorCode::Undecodable,
        ErrorCode::UnknownMessage,
        ErrorCode::OutOfRange,
        ErrorCode::TooLong,
    ] {
        assert!(
            tally.errors[code as usize] > 0 || frames < 1_000,
            "no {code:?} in the stream"
        );
    }
}

#[test]
fn pic_survives_a_hostile_stream() {
    hostile_stream(Mcu::Pic, DEFAULT_FRAMES);
}

#[test]
fn avr_survives_a_hostile_stream() {
    hostile_stream(Mcu::Avr, DEFAULT_FRAMES);
}
