//! The model of compact-q (firmware/compact-q/cq_main.c), on either MCU, learning all through the
//! stream: an index it does not take is UnknownMessage before any field is looked at; the fields of
//! those it takes are checked as postcard does; LearnStart's values and QTableRead's range are refused
//! with OutOfRange. compact-q keeps no error counters (its RewardStats are the learner's reward sums per
//! minute); what it does count, bytes its receive ring lost (`hal_rx_lost`), must stay 0.
//!
//! float-q (firmware/float-q) is cq_main.c, cq_wire.c and the board layer built with its own sizes
//! around a float learner, so it is this model with its [`CompactQSpec`]: its frame limit, its table of
//! 180 bytes, 31 minutes of sums, and a [`Pace`] for its 28 ms learning step.

use tether_emulator::rng::Rng;
use tether_protocol::{Body, Envelope, ErrorCode, LearnParams, PinMode};

use super::chip::Chip;
use super::tether::{Expect, Host, Model, Pace, Tally, index_of};

/// Body indexes compact-q takes.
const TAKEN: [u8; 8] = [0, 2, 25, 26, 27, 28, 29, 31];
/// Indexes past the message set.
const VARIANTS: u64 = 33;
/// Largest QTableChunk.
const CHUNK_CAP: u8 = 32;
/// Most minutes in one RewardStats.
const STATS_CAP: u16 = 12;
/// |per-minute reward sum| at most: 300 cycles of 200 ms.
const MINUTE_SUM_MAX: u16 = 300;
/// Sensor readings during the run (front, front-left, front-right, rear), top 8 bits of the ADC.
const SENSORS: [u8; 4] = [30, 100, 20, 180];

/// What differs between the images built on compact-q's main loop and wire path.
#[derive(Debug, Clone, Copy)]
pub struct CompactQSpec {
    /// Identity's firmware name.
    pub name: &'static str,
    /// Cycles of one byte on the wire (PIC: 19,231 baud at 1 MHz instruction cycles; AVR 117,647 baud).
    pub byte_cycles: u64,
    /// The frame buffer, decoded bytes (`CQ_RX_BUF`).
    pub rx_buf: usize,
    /// QTableChunk's `total`: the table's cells (compact-q: one byte each) or bytes (`CQ_TABLE_BYTES`).
    pub table: u16,
    /// The largest value of a table byte (compact-q: a cell at most q_max, 240); float-q's are the
    /// bytes of binary32 cells, any value.
    pub byte_max: u8,
    /// Minutes of sums the EEPROM keeps (`CQ_EE_MINUTES`): RewardStats' total at most.
    pub minutes: u16,
    /// Pacing beyond a piece at a time (a learning step long enough to overrun the ring).
    pub pace: Option<Pace>,
}

/// firmware/images/pic16f877/compact-q.hex.
pub const PIC: CompactQSpec = CompactQSpec {
    name: "compact-q",
    byte_cycles: 520,
    ..AVR
};
/// firmware/images/atmega328p/compact-q.elf.
pub const AVR: CompactQSpec = CompactQSpec {
    name: "compact-q",
    byte_cycles: 1_360,
    rx_buf: 24,
    table: 45,
    byte_max: 240,
    minutes: 96,
    pace: None,
};
/// firmware/images/pic16f877/float-q.hex: `CQ_RX_BUF` 21, `HAL_RING` 24 (23 bytes held: the ring is
/// full when its head is one behind its tail), 45 binary32 cells, 31 minutes. Its learning step
/// (`cq_step`) reads nothing for at most 28,116 cycles (firmware/float-q/README.md, "Learning step":
/// `float_q_bench.rs`, `float_q_pic.rs`), and a step may start whenever no frame is being stored
/// (its step gate holds one back only while a frame it stores comes in): so runs of at most 23 bytes,
/// the ring's hold, and 40,000 cycles of quiet after one that earns no reply (the step, the bytes'
/// interrupts during it, and the drain of 23 bytes, with a margin). Every cut falls where its decoder
/// drops an oversize frame: 23 non-zero bytes outgrow its 21-byte buffer (the first is a COBS code,
/// each next stores one byte), so a run cut at 23 has either ended or overflowed.
pub const FLOAT_Q_PIC: CompactQSpec = CompactQSpec {
    name: "float-q",
    byte_cycles: 520,
    rx_buf: 21,
    table: 180,
    byte_max: 255,
    minutes: 31,
    pace: Some(Pace {
        piece: 23,
        quiet: 40_000,
    }),
};

/// The paper's parameters (section 5) with a seed.
pub fn paper_params(seed: u32) -> LearnParams {
    LearnParams {
        states: 15,
        actions: 3,
        q_init: 0,
        q_max: 240,
        theta_q: 100,
        v_high: 64,
        gamma_high: 2,
        v_low: 32,
        gamma_low: 1,
        period_ms: 200,
        seed,
    }
}

/// The model.
pub struct CompactQ {
    spec: CompactQSpec,
    identity: Option<Body>,
    last_us: u32,
}

impl CompactQ {
    /// The model of an image of `spec`.
    pub fn new(spec: CompactQSpec) -> Self {
        Self {
            spec,
            identity: None,
            last_us: 0,
        }
    }
}

/// What compact-q answers a frame with a good CRC (`payload`), per cq_main.c's `request`, with a table
/// of `table` bytes.
fn predict(payload: &[u8], identity: &Body, table: u16) -> Expect {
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
    if index >= VARIANTS || !TAKEN.contains(&(index as u8)) {
        return error(seq, ErrorCode::UnknownMessage);
    }
    let Ok(env) = tether_protocol::decode_payload(payload) else {
        return error(seq, ErrorCode::Undecodable);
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
        // No policy is saved during the run.
        Body::PolicyLoad => error(seq, ErrorCode::OutOfRange),
        Body::LearnStop | Body::PolicySave => exact(Body::Ack),
        Body::QTableRead { offset, len } if offset > table || len > CHUNK_CAP => {
            error(seq, ErrorCode::OutOfRange)
        }
        body => Expect::Reply(seq, body),
    }
}

impl Model for CompactQ {
    fn decoder_buf(&self) -> usize {
        self.spec.rx_buf
    }
    fn byte_cycles(&self) -> u64 {
        self.spec.byte_cycles
    }
    fn piecewise(&self) -> bool {
        // 19200 baud and a 32-byte receive ring: a burst of tiny frames earns more reply bytes than the
        // line carries back, and the ring then drops input (counted in hal_rx_lost), as on a real link.
        true
    }
    fn pace(&self) -> Option<Pace> {
        self.spec.pace
    }
    fn prepare(&mut self, host: &mut Host, boot: &Envelope) {
        assert!(
            matches!(&boot.body, Body::Identity { firmware, .. } if firmware.as_str() == self.spec.name),
            "boot message {boot:?}: not {}",
            self.spec.name
        );
        self.identity = Some(boot.body.clone());
        for (ch, level) in SENSORS.into_iter().enumerate() {
            // The middle of the 8-bit reading's ADC step: 10-bit code level * 4 + 2.
            let volts = (f64::from(level) * 4.0 + 2.0) / 1024.0 * 5.0;
            host.chip
                .board()
                .set_adc_voltage(ch as u8, volts)
                .expect("an ADC channel");
        }
        let max = 4_000 * self.spec.byte_cycles;
        assert_eq!(
            host.request(
                self,
                1,
                Body::LearnStart {
                    params: paper_params(0xBAD_5EED)
                },
                max
            ),
            Body::Ack
        );
    }
    fn refused(&mut self, rng: &mut Rng) -> (Body, ErrorCode) {
        let t = self.spec.table;
        let mut p = paper_params(rng.next_u64() as u32);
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
                let body = Body::QTableRead {
                    offset: t + 1 + rng.below(65_535 - u64::from(t)) as u16,
                    len: rng.below(33) as u8,
                };
                return (body, ErrorCode::OutOfRange);
            }
            6 => {
                let body = Body::QTableRead {
                    offset: rng.below(u64::from(t) + 1) as u16,
                    len: 33 + rng.below(223) as u8,
                };
                return (body, ErrorCode::OutOfRange);
            }
            7 => {
                return (
                    Body::SetPinMode {
                        pin: rng.next_u64() as u8,
                        mode: PinMode::Output,
                    },
                    ErrorCode::UnknownMessage,
                );
            }
            _ => {
                let body = match rng.below(4) {
                    0 => Body::Observe,
                    1 => Body::Act {
                        action: rng.next_u64() as u8,
                    },
                    2 => Body::CapabilityQuery,
                    _ => Body::Ack,
                };
                return (body, ErrorCode::UnknownMessage);
            }
        }
        (Body::LearnStart { params: p }, ErrorCode::OutOfRange)
    }
    fn checked(&mut self, rng: &mut Rng) -> Body {
        match rng.below(4) {
            0 => Body::Ping {
                host_time_us: rng.next_u64() as u32,
            },
            1 => Body::IdentityRequest,
            2 => Body::QTableRead {
                offset: rng.below(u64::from(self.spec.table) + 1) as u16,
                len: rng.below(33) as u8,
            },
            _ => Body::RewardStatsRead {
                first_minute: rng.below(4) as u16,
            },
        }
    }
    fn on_checked(&mut self, seq: u8, body: &Body) -> Expect {
        match body {
            Body::IdentityRequest => Expect::Exact(Envelope {
                seq,
                body: self.identity.clone().expect("booted"),
            }),
            _ => Expect::Reply(seq, body.clone()),
        }
    }
    fn unplanned(&mut self, payload: &[u8]) -> Expect {
        predict(
            payload,
            self.identity.as_ref().expect("booted"),
            self.spec.table,
        )
    }
    fn changes_state(&self, payload: &[u8]) -> bool {
        // A valid LearnStart restarts the run, LearnStop / PolicySave change its mode or the EEPROM.
        let id = Body::Ack;
        matches!(
            predict(payload, &id, self.spec.table),
            Expect::Reply(_, Body::LearnStart { .. })
                | Expect::Exact(Envelope {
                    body: Body::Ack,
                    ..
                })
        )
    }
    fn indexes(&self) -> &[u8] {
        &TAKEN
    }
    fn check(&mut self, got: &Envelope, want: &Expect) {
        match want {
            Expect::Exact(e) => assert_eq!(got, e),
            Expect::Any(s) => assert_eq!(got.seq, *s),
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
                            device_time_us.wrapping_sub(self.last_us) < 1 << 31,
                            "device time went back"
                        );
                        self.last_us = *device_time_us;
                    }
                    (
                        Body::QTableRead { offset, len },
                        Body::QTableChunk {
                            offset: o,
                            total,
                            values,
                        },
                    ) => {
                        let table = self.spec.table;
                        assert_eq!((o, *total), (offset, table));
                        assert_eq!(
                            values.len(),
                            usize::from(*len).min(usize::from(table - offset))
                        );
                        assert!(
                            values.iter().all(|&q| q <= self.spec.byte_max),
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
                        assert!(
                            *total_minutes <= self.spec.minutes,
                            "{total_minutes} minutes"
                        );
                        let n = total_minutes.saturating_sub(*first_minute).min(STATS_CAP);
                        assert_eq!(sums.len(), usize::from(n));
                        assert!(sums.iter().all(|s| s.unsigned_abs() <= MINUTE_SUM_MAX));
                    }
                    (req, rep) => panic!("{rep:?} does not answer {req:?}"),
                }
            }
        }
    }
    fn input_lost(&self, chip: &Chip) -> u64 {
        u64::from(chip.c_global("hal_rx_lost", 0).unwrap_or(0))
    }
    fn is_report(&mut self, _got: &Envelope) -> bool {
        false
    }
    fn finish(&mut self, host: &mut Host, seq: u8, _tally: &Tally) -> String {
        let max = 4_000 * self.spec.byte_cycles;
        let id = host.request(self, seq, Body::IdentityRequest, max);
        assert_eq!(Some(&id), self.identity.as_ref(), "Identity at the end");
        assert_eq!(
            host.chip.c_global("hal_rx_lost", 0),
            Some(0),
            "received bytes lost"
        );
        assert_eq!(host.chip.c_global("cq_mode", 0), Some(1), "still learning");
        let steps = host
            .chip
            .c_global("cq_steps", 0)
            .map(u16::from)
            .unwrap_or(0)
            | host
                .chip
                .c_global("cq_steps", 1)
                .map(u16::from)
                .unwrap_or(0)
                << 8;
        format!(
            "still learning ({steps} learning cycles mod 65,536), hal_rx_lost 0 (compact-q keeps no error counters)"
        )
    }
}
