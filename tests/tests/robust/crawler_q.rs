//! The model of crawler-q (firmware/crawler-q/main.c): it learns on its own, one action every 723 ms,
//! and sends its Q-table unasked (two QTableChunk reports of 32 bytes, with their own seq) every 4
//! actions; it takes IdentityRequest, Ping, QTableRead (bytes of the 64-byte table, at most 32) and
//! LearnStop and RewardStatsRead (io-server's error counters, counters.h, which it shares), and answers
//! anything else with Error(UnknownMessage), a bad frame as io-server does. Its counters, read at the
//! end, must equal what the stream injected, and its UART losses stay 0 throughout.

use tether_emulator::rng::Rng;
use tether_protocol::{Body, Envelope, ErrorCode, PinMode};

use super::chip::Chip;
use super::io_server::{COUNTERS, check_counters};
use super::tether::{Expect, Host, Model, Tally, firmware_lib_decode};

/// Bytes of the table (16 int32 cells).
const TABLE_BYTES: u16 = 64;
/// Bytes of one report (and the most a QTableRead takes).
const CHUNK: u8 = 32;
/// counters.h's UART losses: ring full, overrun, frame error.
const UART_LOSS_COUNTERS: [u32; 3] = [7, 8, 9];
/// Cycles of one byte at 9,615 baud (UBRR0 207, U2X0: 1,664 cycles a bit).
pub const BYTE_CYCLES: u64 = 16_640;

/// The model.
#[derive(Default)]
pub struct CrawlerQ {
    identity: Option<Body>,
    /// The seq the next table report carries, and the offset it starts at.
    next_report: (u8, u16),
    reports: u64,
    last_us: u32,
}

/// Whether crawler-q takes the request (LearnStop aside, which ends learning).
fn reply_to(seq: u8, body: &Body) -> Expect {
    match *body {
        Body::IdentityRequest | Body::Ping { .. } => Expect::Reply(seq, body.clone()),
        Body::QTableRead { offset, len } => {
            if len > CHUNK || offset > TABLE_BYTES || u16::from(len) > TABLE_BYTES - offset {
                Expect::Exact(Envelope {
                    seq,
                    body: Body::Error {
                        code: ErrorCode::OutOfRange,
                    },
                })
            } else {
                Expect::Reply(seq, body.clone())
            }
        }
        Body::LearnStop => Expect::Exact(Envelope {
            seq,
            body: Body::Ack,
        }),
        Body::RewardStatsRead { .. } => Expect::Reply(seq, body.clone()),
        _ => Expect::Exact(Envelope {
            seq,
            body: Body::Error {
                code: ErrorCode::UnknownMessage,
            },
        }),
    }
}

impl Model for CrawlerQ {
    fn decoder_buf(&self) -> usize {
        64
    }
    fn byte_cycles(&self) -> u64 {
        BYTE_CYCLES
    }
    fn piecewise(&self) -> bool {
        false
    }
    fn prepare(&mut self, _host: &mut Host, boot: &Envelope) {
        assert!(
            matches!(boot.body, Body::Identity { .. }),
            "boot message {boot:?}"
        );
        self.identity = Some(boot.body.clone());
        // The empty table follows the Identity, with seqs 1 and 2.
        self.next_report = (1, 0);
    }
    fn refused(&mut self, rng: &mut Rng) -> (Body, ErrorCode) {
        let body = match rng.below(8) {
            0 => Body::QTableRead {
                offset: rng.below(65) as u16,
                len: CHUNK + 1 + rng.below(223) as u8,
            },
            1 => Body::QTableRead {
                offset: 65 + rng.below(65_471) as u16,
                len: rng.below(33) as u8,
            },
            2 => {
                let offset = 33 + rng.below(32) as u16;
                Body::QTableRead {
                    offset,
                    len: (TABLE_BYTES - offset + 1) as u8 + rng.below(u64::from(offset - 32)) as u8,
                }
            }
            3 => Body::SetPinMode {
                pin: rng.next_u64() as u8,
                mode: PinMode::Servo,
            },
            4 => Body::Act {
                action: rng.next_u64() as u8,
            },
            5 => Body::ServoWrite {
                pin: rng.next_u64() as u8,
                value: tether_protocol::ServoValue::Angle(90),
            },
            6 => Body::PolicySave,
            _ => Body::Observe,
        };
        let code = match reply_to(0, &body) {
            Expect::Exact(Envelope {
                body: Body::Error { code },
                ..
            }) => code,
            other => panic!("{body:?} is not refused: {other:?}"),
        };
        (body, code)
    }
    fn checked(&mut self, rng: &mut Rng) -> Body {
        match rng.below(4) {
            0 => Body::Ping {
                host_time_us: rng.next_u64() as u32,
            },
            1 => Body::IdentityRequest,
            2 => Body::RewardStatsRead {
                first_minute: rng.below(14) as u16,
            },
            // Below 32 bytes: a whole report is never mistaken for a reply.
            _ => {
                let offset = rng.below(u64::from(TABLE_BYTES)) as u16;
                let len = rng.below(u64::from((TABLE_BYTES - offset).min(u16::from(CHUNK) - 1)) + 1)
                    as u8;
                Body::QTableRead { offset, len }
            }
        }
    }
    fn on_checked(&mut self, seq: u8, body: &Body) -> Expect {
        reply_to(seq, body)
    }
    fn unplanned(&mut self, payload: &[u8]) -> Expect {
        match firmware_lib_decode(payload) {
            Err((seq, code)) => Expect::Exact(Envelope {
                seq,
                body: Body::Error { code },
            }),
            Ok(env) => reply_to(env.seq, &env.body),
        }
    }
    fn changes_state(&self, payload: &[u8]) -> bool {
        firmware_lib_decode(payload).is_ok_and(|env| env.body == Body::LearnStop)
    }
    fn indexes(&self) -> &[u8] {
        &[0, 2, 26, 29, 31, 6, 23]
    }
    fn check(&mut self, got: &Envelope, want: &Expect) {
        match want {
            Expect::Exact(e) => assert_eq!(got, e),
            Expect::Any(s) => assert_eq!(got.seq, *s),
            Expect::Reply(seq, request) => {
                assert_eq!(got.seq, *seq, "seq of the reply to {request:?}: {got:?}");
                match (request, &got.body) {
                    (Body::IdentityRequest, id) => assert_eq!(Some(id), self.identity.as_ref()),
                    (
                        Body::Ping { host_time_us },
                        Body::Pong {
                            host_time_us: echo,
                            device_time_us,
                        },
                    ) => {
                        assert_eq!(echo, host_time_us);
                        assert!(
                            device_time_us.wrapping_sub(self.last_us) < 1 << 31,
                            "device time went back"
                        );
                        self.last_us = *device_time_us;
                    }
                    (
                        Body::RewardStatsRead { first_minute },
                        Body::RewardStats {
                            first_minute: f,
                            total_minutes,
                            sums,
                        },
                    ) => {
                        assert_eq!((f, usize::from(*total_minutes)), (first_minute, COUNTERS));
                        let n = COUNTERS.saturating_sub(usize::from(*first_minute));
                        assert_eq!(sums.len(), n);
                    }
                    (
                        Body::QTableRead { offset, len },
                        Body::QTableChunk {
                            offset: o,
                            total,
                            values,
                        },
                    ) => {
                        assert_eq!(
                            (o, *total, values.len()),
                            (offset, TABLE_BYTES, usize::from(*len))
                        );
                    }
                    (req, rep) => panic!("{rep:?} does not answer {req:?}"),
                }
            }
        }
    }
    fn input_lost(&self, chip: &Chip) -> u64 {
        UART_LOSS_COUNTERS
            .iter()
            .map(|&i| u64::from(chip.c_u16("counters", i).unwrap_or(0)))
            .sum()
    }
    fn is_report(&mut self, got: &Envelope) -> bool {
        let (seq, offset) = self.next_report;
        let Body::QTableChunk {
            offset: o,
            total,
            values,
        } = &got.body
        else {
            return false;
        };
        if got.seq != seq
            || *o != offset
            || *total != TABLE_BYTES
            || values.len() != usize::from(CHUNK)
        {
            return false;
        }
        self.next_report = (
            seq.wrapping_add(1),
            (offset + u16::from(CHUNK)) % TABLE_BYTES,
        );
        self.reports += 1;
        true
    }
    fn finish(&mut self, host: &mut Host, seq: u8, tally: &Tally) -> String {
        let max = 4_000 * BYTE_CYCLES;
        let id = host.request(self, seq, Body::IdentityRequest, max);
        assert_eq!(Some(&id), self.identity.as_ref(), "Identity at the end");
        let counts = check_counters(host, self, seq.wrapping_add(1), tally, max);
        let learning = host.chip.c_global("learning", 0);
        format!(
            "{} table reports stepped over (seqs in order); {counts}; learning flag {learning:?}",
            self.reports
        )
    }
}
