//! The model of io-server (firmware/io-server/main.c): which Error each refused request earns, the
//! replies of checked requests (servo slots filling up to Busy, Act moving qbert's arm), and its error
//! counters (counters.h), read back with RewardStatsRead and compared with what the stream injected.

use tether_emulator::rng::Rng;
use tether_protocol::{Body, Envelope, ErrorCode, PinMode, ServoValue};

use super::chip::Chip;
use super::tether::{Expect, Host, Model, Tally, firmware_lib_decode, index_of};

/// What differs between io-server images.
#[derive(Debug, Clone, Copy)]
pub struct IoServerSpec {
    /// The robot of the pin map: what Observe reports and what Act does.
    pub robot: Robot,
    /// Actions Act takes (ROBOT_ACTION_COUNT): the stream's bad actions start here.
    pub actions: u8,
    /// The firmware's TETHER_STREAM_BUF.
    pub decoder_buf: usize,
    /// Cycles of one byte on the wire.
    pub byte_cycles: u64,
    /// Voltages on the ADC channels during the run (the channels the pins map has).
    pub volts: &'static [f64],
    /// The ADC channel of each sensor of an Observation (ROBOT_SENSOR_CHANNELS; wheel robots).
    pub sensor_channels: &'static [u8],
    /// Full-scale ADC count (1023 for 10 bits).
    pub adc_full: f64,
    /// ADC channels AnalogRead takes (PINS_ADC_CHANNELS); the stream's bad channels start here.
    pub adc_channels: u8,
    /// Pins the stream attaches, detaches and moves servos on (none a robot's sensor, motor or marker).
    pub servo_pins: &'static [u8],
    /// Servos attached at boot by the pin map (qbert's arms).
    pub boot_servos: &'static [u8],
    /// Servo slots of the firmware.
    pub servo_slots: usize,
    /// A digital input the checked DigitalRead reads (low all run).
    pub read_pin: u8,
    /// Pins in the CapabilityReply.
    pub pins: usize,
    /// Digital ports (ReportDigital's `port` must be below).
    pub ports: u8,
    /// Shortest sampling interval accepted (ms).
    pub min_interval_ms: u16,
    /// Encoders in an Observation.
    pub encoders: usize,
    /// Whether it keeps counters.h's counters and answers RewardStatsRead with them.
    pub counters: bool,
    /// The C array that holds them (counters.h's `counters`, the PIC's `pic_counters`).
    pub counters_symbol: &'static str,
    /// Existing pins that take no digital mode (the USART's): the stream's bad pins, with those past
    /// `pins`.
    pub undigital_pins: &'static [u8],
    /// Digital-only pins SetPinMode(Analog) is refused on.
    pub unanalog_pins: &'static [u8],
    /// Request variant indexes answered UnknownMessage before any field is read (the PIC's learner
    /// commands; the ATmega reads them first, so a malformed one is Undecodable there).
    pub unread: &'static [u64],
    /// Whether the variant index is read as postcard reads a u32 (cq_wire.c's `cq_get_u32`: a fifth
    /// varint byte above 0x0F is Undecodable), not as firmware/lib's any-value varint.
    pub index_u32: bool,
    /// Whether the host waits for each piece's replies (a slow link with a small receive ring).
    pub piecewise: bool,
}

/// The robot of an io-server pin map (firmware/io-server/robots/*.h, robot.c's kinds).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Robot {
    /// An H-bridge or wheel robot: Observation is the IR sensors' ADC readings.
    Alice,
    /// qbert's arm: Observation is its two joint angles, Act sets one to 60 or 120 degrees.
    Qbert,
    /// The quadruped (ROBOT_KIND_QUAD): Observation is 4 grid positions and the limit mask, Act moves
    /// motor j by c = 3b - 2 positions for bit b of the action, clamped to 0..positions.
    Quad {
        /// Grid positions per motor (ROBOT_QUAD_POSITIONS).
        positions: u8,
    },
}

/// io-server-alice on the ATmega328P (117,647 baud: 10 bits of 136 cycles a byte).
pub const ALICE: IoServerSpec = IoServerSpec {
    robot: Robot::Alice,
    actions: 4,
    decoder_buf: 64,
    byte_cycles: 1_360,
    volts: &[0.3, 1.1, 2.2, 2.9, 4.1, 4.9],
    sensor_channels: &[0, 1, 2, 3],
    adc_full: 1023.0,
    adc_channels: 8,
    servo_pins: &[9, 10, 11, 18, 19],
    boot_servos: &[],
    servo_slots: 4,
    read_pin: 12,
    pins: 20,
    ports: 3,
    min_interval_ms: 10,
    encoders: 2,
    counters: true,
    counters_symbol: "counters",
    undigital_pins: &[0, 1],
    unanalog_pins: &[2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13],
    unread: &[],
    index_u32: false,
    piecewise: false,
};

/// io-server-alice on the PIC16F877 (firmware/io-server/pic_main.c, robots/alice_pic16f877.h):
/// 19,231 baud (10 bits of 52 instruction cycles a byte), compact-q's 24-byte decoder (a longer frame
/// is TooLong), pins 8 x port + bit (35), 5 ports, 2 servo slots, SamplingInterval from 40 ms.
pub const ALICE_PIC: IoServerSpec = IoServerSpec {
    robot: Robot::Alice,
    actions: 4,
    decoder_buf: 24,
    byte_cycles: 520,
    // AN0..AN4 (RA0-RA3, RA5); AN5..AN7 are RE0-RE2, digital until asked.
    volts: &[0.3, 1.1, 2.2, 2.9, 4.1],
    sensor_channels: &[0, 1, 2, 3],
    adc_full: 1024.0,
    adc_channels: 8,
    // Port D: none of Alice's pins.
    servo_pins: &[24, 25, 26],
    boot_servos: &[],
    servo_slots: 2,
    read_pin: 30,
    pins: 35,
    ports: 5,
    min_interval_ms: 40,
    encoders: 2,
    counters: true,
    counters_symbol: "pic_counters",
    // RC6 / RC7, the USART's.
    undigital_pins: &[22, 23],
    // RA4, port B, ports C and D.
    unanalog_pins: &[
        4, 8, 9, 10, 11, 12, 16, 17, 18, 19, 20, 21, 24, 25, 26, 27, 28, 29, 30, 31,
    ],
    // LearnStart, QTableRead.
    unread: &[25, 29],
    index_u32: true,
    piecewise: true,
};

/// io-server-qbert on the ATmega328P: its arms hold two servo slots from boot.
pub const QBERT: IoServerSpec = IoServerSpec {
    robot: Robot::Qbert,
    boot_servos: &[9, 10],
    encoders: 1,
    ..ALICE
};

/// io-server-qbot on the ATmega328P (robots/qbot.h): four servos on D9..D12 from boot, so every
/// slot is full and another pin's attach is Busy until the stream detaches one; step marker D13.
pub const QBOT: IoServerSpec = IoServerSpec {
    robot: Robot::Quad { positions: 5 },
    actions: 16,
    servo_pins: &[9, 10, 11, 12, 18, 19],
    boot_servos: &[9, 10, 11, 12],
    read_pin: 8,
    encoders: 0,
    ..ALICE
};

/// io-server-qbot9 (robots/qbot9.h): the quadruped with 9 grid positions.
pub const QBOT9: IoServerSpec = IoServerSpec {
    robot: Robot::Quad { positions: 9 },
    ..QBOT
};

/// io-server-epuck on the ATmega328P (robots/epuck.h, robot.c's PWM-wheels kind): eight IR sensors on
/// ADC0..ADC7, PWM wheels on D5 / D6 with directions D4 / D7, step marker D8, 25 actions, no encoders;
/// the stream's servos on D9..D13, none of the robot's pins.
pub const EPUCK: IoServerSpec = IoServerSpec {
    robot: Robot::Alice,
    actions: 25,
    volts: &[0.3, 1.1, 2.2, 2.9, 4.1, 4.9, 0.7, 3.3],
    sensor_channels: &[0, 1, 2, 6, 7, 3, 4, 5],
    servo_pins: &[9, 10, 11, 12, 13],
    read_pin: 3,
    encoders: 0,
    ..ALICE
};

/// Counter indexes of counters.h past the six ErrorCodes.
const COUNTER_EMPTY: usize = 6;
const COUNTER_UART_LOSSES: std::ops::Range<usize> = 7..10;
/// Counters in counters.h (COUNTER_COUNT).
pub const COUNTERS: usize = 11;

/// The model.
pub struct IoServer {
    spec: IoServerSpec,
    identity: Option<Body>,
    /// Pins with a servo attached, as the firmware's slots hold them.
    servos: Vec<u8>,
    /// The robot's Observation.sensors as the model follows them (qbert's joint angles; the quadruped's
    /// positions and limit mask).
    joints: Vec<u16>,
    last_device_us: u32,
    last_millis: u32,
    /// The seq of the last request the firmware took when it was an Act that acted (io_core.c's
    /// `act_seq`, the exactly-once rule): an Act with it next is answered without acting.
    act_seq: Option<u8>,
    /// Acts answered again without acting.
    repeats: u64,
}

impl IoServer {
    /// The model of an image of `spec`.
    pub fn new(spec: IoServerSpec) -> Self {
        Self {
            spec,
            identity: None,
            servos: spec.boot_servos.to_vec(),
            joints: match spec.robot {
                Robot::Alice => Vec::new(),
                Robot::Qbert => vec![60, 60],
                // robot_init: every motor at (positions - 1) / 2, no limit.
                Robot::Quad { positions } => {
                    let mid = u16::from((positions - 1) / 2);
                    vec![mid, mid, mid, mid, 0]
                }
            },
            last_device_us: 0,
            last_millis: 0,
            act_seq: None,
            repeats: 0,
        }
    }

    fn state_request(&self, rng: &mut Rng) -> Body {
        let pins = self.spec.servo_pins;
        let pin = pins[rng.below(pins.len() as u64) as usize];
        match rng.below(4) {
            0 => Body::SetPinMode {
                pin,
                mode: PinMode::Servo,
            },
            1 if rng.below(3) == 0 => Body::SetPinMode {
                pin,
                mode: PinMode::Output,
            },
            1 | 2 => Body::ServoWrite {
                pin,
                value: ServoValue::Micros(544 + rng.below(1_857) as u16),
            },
            _ => Body::Act {
                action: rng.below(u64::from(self.spec.actions)) as u8,
            },
        }
    }

    /// What the firmware's request decoder makes of a good-CRC payload.
    fn decode(&self, payload: &[u8]) -> Result<Envelope, (u8, ErrorCode)> {
        let seq = payload.first().copied().unwrap_or(0);
        let rest = payload.get(1..).unwrap_or_default();
        let fifth_over =
            rest.len() >= 5 && rest[..4].iter().all(|b| b & 0x80 != 0) && rest[4] > 0x0F;
        if self.spec.index_u32 && fifth_over {
            return Err((seq, ErrorCode::Undecodable));
        }
        match index_of(rest) {
            Some(i) if self.spec.unread.contains(&i) => Err((seq, ErrorCode::UnknownMessage)),
            _ => firmware_lib_decode(payload),
        }
    }

    /// What an Act does to the robot's Observation (robot.c's robot_act).
    fn act(&mut self, action: u8) {
        match self.spec.robot {
            Robot::Alice => {}
            Robot::Qbert => {
                let deg = if action % 2 == 0 { 120 } else { 60 };
                self.joints[usize::from(action / 2)] = deg;
            }
            Robot::Quad { positions } => {
                let top = u16::from(positions) - 1;
                let mut mask = 0;
                for j in 0..4 {
                    let p = &mut self.joints[j];
                    if action >> j & 1 == 1 {
                        // Up one, or against the top end.
                        if *p < top {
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
                self.joints[4] = mask;
            }
        }
    }
}

/// Whether io-server answers this decoded message with Error(UnknownMessage): what it sends itself, and
/// the learners' commands.
fn unknown_to_io_server(body: &Body) -> bool {
    matches!(
        body,
        Body::Identity { .. }
            | Body::Pong { .. }
            | Body::Ack
            | Body::Error { .. }
            | Body::DigitalValue { .. }
            | Body::AnalogValue { .. }
            | Body::DigitalPortValue { .. }
            | Body::CapabilityReply { .. }
            | Body::Observation { .. }
            | Body::ActDone { .. }
            | Body::QTableChunk { .. }
            | Body::RewardStats { .. }
            | Body::LearnStart { .. }
            | Body::LearnStop
            | Body::PolicySave
            | Body::PolicyLoad
            | Body::QTableRead { .. }
    )
}

impl Model for IoServer {
    fn decoder_buf(&self) -> usize {
        self.spec.decoder_buf
    }
    fn byte_cycles(&self) -> u64 {
        self.spec.byte_cycles
    }
    fn piecewise(&self) -> bool {
        self.spec.piecewise
    }
    fn prepare(&mut self, host: &mut Host, boot: &Envelope) {
        assert!(
            matches!(boot.body, Body::Identity { .. }),
            "boot message {boot:?}"
        );
        self.identity = Some(boot.body.clone());
        for (ch, v) in self.spec.volts.iter().enumerate() {
            host.chip
                .board()
                .set_adc_voltage(ch as u8, *v)
                .expect("ADC channel");
        }
    }
    fn refused(&mut self, rng: &mut Rng) -> (Body, ErrorCode) {
        let adc = u64::from(self.spec.adc_channels);
        let pins = self.spec.pins as u64;
        let bad_pin = |rng: &mut Rng| {
            let usart = self.spec.undigital_pins;
            if rng.below(2) == 0 {
                usart[rng.below(usart.len() as u64) as usize]
            } else {
                (pins + rng.below(256 - pins)) as u8
            }
        };
        let body = match rng.below(14) {
            12 => {
                return (
                    Body::QTableRead {
                        offset: rng.below(1_000) as u16,
                        len: rng.below(33) as u8,
                    },
                    ErrorCode::UnknownMessage,
                );
            }
            13 => return (Body::PolicySave, ErrorCode::UnknownMessage),
            0 => Body::SetPinMode {
                pin: bad_pin(rng),
                mode: PinMode::Output,
            },
            1 => Body::DigitalWrite {
                pin: bad_pin(rng),
                high: rng.below(2) == 0,
            },
            2 => Body::DigitalRead { pin: bad_pin(rng) },
            3 => Body::AnalogRead {
                channel: (adc + rng.below(256 - adc)) as u8,
            },
            4 => Body::AnalogWrite {
                pin: 5,
                value: 256 + rng.below(65_280) as u16,
            },
            5 => Body::ReportAnalog {
                channel: (adc + rng.below(256 - adc)) as u8,
                enable: true,
            },
            6 => Body::ReportDigital {
                port: self.spec.ports + rng.below(256 - u64::from(self.spec.ports)) as u8,
                enable: true,
            },
            7 => Body::SamplingInterval {
                interval_ms: rng.below(u64::from(self.spec.min_interval_ms)) as u16,
            },
            8 => Body::ServoWrite {
                pin: 2 + rng.below(18) as u8,
                value: ServoValue::Angle(181 + rng.below(75) as u8),
            },
            9 => Body::ServoConfig {
                pin: 9,
                min_pulse_us: 2_000 + rng.below(1_000) as u16,
                max_pulse_us: 1_000,
            },
            10 => Body::Act {
                action: (u64::from(self.spec.actions)
                    + rng.below(256 - u64::from(self.spec.actions))) as u8,
            },
            _ => Body::SetPinMode {
                pin: self.spec.unanalog_pins
                    [rng.below(self.spec.unanalog_pins.len() as u64) as usize],
                mode: PinMode::Analog,
            },
        };
        (body, ErrorCode::OutOfRange)
    }
    fn checked(&mut self, rng: &mut Rng) -> Body {
        match rng.below(7) {
            6 => self.state_request(rng),
            0 => Body::Ping {
                host_time_us: rng.next_u64() as u32,
            },
            1 => Body::IdentityRequest,
            2 => Body::AnalogRead {
                channel: rng.below(self.spec.volts.len() as u64) as u8,
            },
            3 => Body::Observe,
            4 => Body::DigitalRead {
                pin: self.spec.read_pin,
            },
            _ => Body::CapabilityQuery,
        }
    }
    fn on_checked(&mut self, seq: u8, body: &Body) -> Expect {
        let exact = |b| Expect::Exact(Envelope { seq, body: b });
        match *body {
            Body::SetPinMode {
                pin,
                mode: PinMode::Servo,
            } => {
                if self.servos.contains(&pin) {
                    exact(Body::Ack)
                } else if self.servos.len() < self.spec.servo_slots {
                    self.servos.push(pin);
                    exact(Body::Ack)
                } else {
                    exact(Body::Error {
                        code: ErrorCode::Busy,
                    })
                }
            }
            Body::SetPinMode {
                pin,
                mode: PinMode::Output,
            } => {
                self.servos.retain(|p| *p != pin);
                exact(Body::Ack)
            }
            Body::ServoWrite {
                pin,
                value: ServoValue::Micros(_),
            } => {
                if self.servos.contains(&pin) {
                    exact(Body::Ack)
                } else {
                    exact(Body::Error {
                        code: ErrorCode::OutOfRange,
                    })
                }
            }
            // Exactly once: the retry of the Act just taken gets its ActDone again, no second step.
            Body::Act { .. } if self.act_seq == Some(seq) => {
                self.repeats += 1;
                Expect::Reply(seq, body.clone())
            }
            Body::Act { action } => {
                self.act(action);
                // Seq 0 is the firmware's "none".
                self.act_seq = (seq != 0).then_some(seq);
                Expect::Reply(seq, body.clone())
            }
            // The robot's joints as they are when the Observe is sent (an Act may follow before the
            // reply is checked): the expectation carries them.
            Body::Observe if self.spec.robot != Robot::Alice => Expect::Reply(
                seq,
                Body::Observation {
                    sensors: self.joints.iter().copied().collect(),
                    encoders: Default::default(),
                    millis: 0,
                },
            ),
            _ => Expect::Reply(seq, body.clone()),
        }
    }
    fn unplanned(&mut self, payload: &[u8]) -> Expect {
        match self.decode(payload) {
            Err((seq, code)) => Expect::Exact(Envelope {
                seq,
                body: Body::Error { code },
            }),
            Ok(env) if unknown_to_io_server(&env.body) => Expect::Exact(Envelope {
                seq: env.seq,
                body: Body::Error {
                    code: ErrorCode::UnknownMessage,
                },
            }),
            Ok(env) => Expect::Any(env.seq),
        }
    }
    fn retries(&self) -> bool {
        true
    }
    fn decoded(&mut self, payload: &[u8]) {
        match self.decode(payload) {
            // A valid Act: on_checked applies the rule (random payloads never decode as one).
            Ok(Envelope {
                body: Body::Act { action },
                ..
            }) if action < self.spec.actions => {}
            // Any other request the firmware takes (a refused Act too) forgets the Act.
            Ok(_) => self.act_seq = None,
            // Refused by the decoder: not a request, nothing forgotten.
            Err(_) => {}
        }
    }
    fn changes_state(&self, payload: &[u8]) -> bool {
        // A request io-server takes, decoded whole: its effect (a pin mode, reports turned on) is not
        // followed by the model.
        self.decode(payload)
            .is_ok_and(|env| !unknown_to_io_server(&env.body))
    }
    fn indexes(&self) -> &[u8] {
        &[
            0, 2, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 18, 19, 21, 23, 31,
        ]
    }
    fn check(&mut self, got: &Envelope, want: &Expect) {
        match want {
            Expect::Exact(w) => assert_eq!(got, w),
            Expect::Any(s) => assert_eq!(got.seq, *s),
            Expect::Reply(s, req) => {
                assert_eq!(got.seq, *s, "seq of the reply to {req:?}: {got:?}");
                self.check_reply(req, &got.body);
            }
        }
    }
    fn input_lost(&self, chip: &Chip) -> u64 {
        COUNTER_UART_LOSSES
            .map(|i| u64::from(chip.c_u16(self.spec.counters_symbol, i as u32).unwrap_or(0)))
            .sum()
    }
    fn is_report(&mut self, _got: &Envelope) -> bool {
        false
    }
    fn finish(&mut self, host: &mut Host, seq: u8, tally: &Tally) -> String {
        host.run(self.spec.byte_cycles * 200);
        let max = 2_000 * self.spec.byte_cycles;
        let counts = if self.spec.counters {
            check_counters(host, self, seq, tally, max)
        } else {
            "no error counters in this image".to_owned()
        };
        assert!(
            self.repeats > 0 || tally.checked < 1_000,
            "no Act retried with its seq in the stream"
        );
        let counts = format!(
            "{counts}; {} Acts retried with their seq, answered without acting",
            self.repeats
        );
        if let Some(boots) = host.chip.c_global("io_boots", 0) {
            assert_eq!(
                boots, 1,
                "main started again: the program restarted without a power cycle"
            );
        }
        counts
    }
}

/// Reads counters.h's counters with RewardStatsRead (io-server's answer to it, crawler-q's too) and
/// checks them against what the stream injected: every Error sent, by code, the empty frames, no UART
/// loss. Returns what to print.
pub fn check_counters(
    host: &mut Host,
    model: &mut dyn Model,
    seq: u8,
    tally: &Tally,
    max: u64,
) -> String {
    let Body::RewardStats {
        sums,
        total_minutes,
        ..
    } = host.request(model, seq, Body::RewardStatsRead { first_minute: 0 }, max)
    else {
        panic!("no counters")
    };
    let c: Vec<u16> = sums.iter().map(|s| *s as u16).collect();
    assert_eq!(usize::from(total_minutes), COUNTERS, "counters: {c:?}");
    for (code, &want) in tally.errors.iter().enumerate() {
        assert_eq!(
            c[code], want as u16,
            "counter of ErrorCode {code}: device {c:?}, host {tally:?}"
        );
    }
    assert_eq!(c[COUNTER_EMPTY], tally.empty as u16, "empty frames");
    assert_eq!(
        &c[COUNTER_UART_LOSSES],
        &[0, 0, 0],
        "UART losses (ring full, overrun, frame error)"
    );
    format!("the device's counters (RewardStatsRead) equal the host's (mod 65,536): {c:?}")
}

impl IoServer {
    fn check_reply(&mut self, req: &Body, rep: &Body) {
        let full = self.spec.adc_full;
        let counts = |v: f64| v / 5.0 * full;
        match (req, rep) {
            (
                Body::Ping { host_time_us },
                Body::Pong {
                    host_time_us: h,
                    device_time_us,
                },
            ) => {
                assert_eq!(h, host_time_us);
                assert!(
                    device_time_us.wrapping_sub(self.last_device_us) < 1 << 31,
                    "device time went back: {device_time_us} after {}",
                    self.last_device_us
                );
                self.last_device_us = *device_time_us;
            }
            (Body::IdentityRequest, id) => assert_eq!(Some(id), self.identity.as_ref()),
            (Body::Act { action }, Body::ActDone { action: a, millis }) => {
                assert_eq!(a, action);
                assert!(*millis >= self.last_millis, "millis went back");
                self.last_millis = *millis;
            }
            (Body::AnalogRead { channel }, Body::AnalogValue { channel: c, value }) => {
                assert_eq!(c, channel);
                let want = counts(self.spec.volts[usize::from(*channel)]);
                assert!(
                    (f64::from(*value) - want).abs() <= 1.0,
                    "ADC{channel}: {value}"
                );
            }
            (
                Body::Observation {
                    sensors: joints, ..
                },
                Body::Observation {
                    sensors,
                    encoders,
                    millis,
                },
            ) => {
                assert_eq!(sensors, joints, "the robot's joints");
                assert!(*millis >= self.last_millis, "millis went back");
                self.last_millis = *millis;
                assert_eq!(encoders.len(), self.spec.encoders);
                assert!(encoders.iter().all(|&e| e == 0), "encoders {encoders:?}");
            }
            (
                Body::Observe,
                Body::Observation {
                    sensors, encoders, ..
                },
            ) => {
                {
                    assert_eq!(sensors.len(), self.spec.sensor_channels.len());
                    for (s, ch) in sensors.iter().zip(self.spec.sensor_channels) {
                        let v = self.spec.volts[usize::from(*ch)];
                        assert!((f64::from(*s) - counts(v)).abs() <= 1.0, "IR {s} on ADC{ch}");
                    }
                }
                assert_eq!(encoders.len(), self.spec.encoders);
                assert!(encoders.iter().all(|&e| e == 0), "encoders {encoders:?}");
            }
            (Body::DigitalRead { pin }, Body::DigitalValue { pin: p, high }) => {
                assert_eq!((p, high), (pin, &false))
            }
            (Body::CapabilityQuery, Body::CapabilityReply { pin_modes }) => {
                assert_eq!(pin_modes.len(), self.spec.pins)
            }
            _ => panic!("{rep:?} in reply to {req:?}"),
        }
    }
}
