//! The message set: [`Envelope`] and every [`Body`] variant, in both directions.
//!
//! # Encoding
//!
//! Messages are encoded with [postcard](https://docs.rs/postcard): fields in declaration order, no
//! field names, no padding.
//!
//! * `u8`, `i8`: one raw byte. `bool`: one byte, `00` or `01` (anything else is undecodable).
//! * `u16`, `u32`: LEB128 varint, 7 bits a byte, least significant group first, top bit set on
//!   every byte but the last (`127` = `7f`, `128` = `80 01`, `300` = `ac 02`). A `u16` takes at
//!   most 3 bytes, a `u32` at most 5.
//! * `i16`, `i32`: zigzag (`0, -1, 1, -2, ...` -> `0, 1, 2, 3, ...`), then varint
//!   (`-1` = `01`, `1` = `02`, `-64` = `7f`, `64` = `80 01`).
//! * enum: the variant index as a `u32` varint (all indices here are below 128, so one byte),
//!   then the variant's fields.
//! * `String<N>`, `Vec<T, N>`: varint length (one byte, every bound here is below 128), then the
//!   bytes or elements. A length above the bound is undecodable.
//! * struct / tuple: its fields, in order.
//!
//! Encoders write every varint in its shortest form (as the golden vectors do). postcard also
//! accepts overlong forms (`80 00` for 0), and so does the Rust decoder; a C decoder may accept or
//! reject them.
//!
//! An [`Envelope`] is `seq` (one byte) followed by the [`Body`]: the variant index byte, then the
//! fields. So every payload starts `SEQ INDEX`.
//!
//! # Variant table
//!
//! `H->D`: host to device (a request or command); `D->H`: device to host (a reply or report).
//! The index is the wire byte; the order is part of the protocol and never changes: new variants
//! are only ever appended. "Max" is the largest encoded body (index byte included).
//!
//! | index | variant | dir | fields, in wire order | reply | max |
//! |---:|---|---|---|---|---:|
//! | 0  | `IdentityRequest`  | H->D | - | `Identity` | 1 |
//! | 1  | `Identity`         | D->H | `protocol_version: u8`, `firmware: String<12>`, `firmware_version: Version` (`major: u8`, `minor: u8`, `patch: u8`), `mcu: Mcu`, `clock_hz: u32`, `flash_bytes: u32`, `ram_bytes: u16`, `eeprom_bytes: u16`, `max_frame: u16`, `capabilities: u16` | - | 41 |
//! | 2  | `Ping`             | H->D | `host_time_us: u32` | `Pong` | 6 |
//! | 3  | `Pong`             | D->H | `host_time_us: u32` (echoed), `device_time_us: u32` | - | 11 |
//! | 4  | `Ack`              | D->H | - | - | 1 |
//! | 5  | `Error`            | D->H | `code: ErrorCode` | - | 2 |
//! | 6  | `SetPinMode`       | H->D | `pin: u8`, `mode: PinMode` | `Ack` | 3 |
//! | 7  | `DigitalWrite`     | H->D | `pin: u8`, `high: bool` | `Ack` | 3 |
//! | 8  | `DigitalRead`      | H->D | `pin: u8` | `DigitalValue` | 2 |
//! | 9  | `DigitalValue`     | D->H | `pin: u8`, `high: bool` | - | 3 |
//! | 10 | `AnalogWrite`      | H->D | `pin: u8`, `value: u16` (PWM duty) | `Ack` | 5 |
//! | 11 | `AnalogRead`       | H->D | `channel: u8` | `AnalogValue` | 2 |
//! | 12 | `AnalogValue`      | D->H | `channel: u8`, `value: u16` (reply, or report) | - | 5 |
//! | 13 | `ReportAnalog`     | H->D | `channel: u8`, `enable: bool` | `Ack` | 3 |
//! | 14 | `ReportDigital`    | H->D | `port: u8`, `enable: bool` | `Ack` | 3 |
//! | 15 | `DigitalPortValue` | D->H | `port: u8`, `levels: u8` (report, bit i = pin 8*port+i) | - | 3 |
//! | 16 | `SamplingInterval` | H->D | `interval_ms: u16` | `Ack` | 4 |
//! | 17 | `ServoConfig`      | H->D | `pin: u8`, `min_pulse_us: u16`, `max_pulse_us: u16` | `Ack` | 8 |
//! | 18 | `ServoWrite`       | H->D | `pin: u8`, `value: ServoValue` | `Ack` | 6 |
//! | 19 | `CapabilityQuery`  | H->D | - | `CapabilityReply` | 1 |
//! | 20 | `CapabilityReply`  | D->H | `pin_modes: Vec<u8, 40>` (entry i = pin i, bits of [`pin_caps`]) | - | 42 |
//! | 21 | `Observe`          | H->D | - | `Observation` | 1 |
//! | 22 | `Observation`      | D->H | `millis: u32`, `sensors: Vec<u16, 8>`, `encoders: Vec<i32, 2>` | - | 42 |
//! | 23 | `Act`              | H->D | `action: u8` | `ActDone` | 2 |
//! | 24 | `ActDone`          | D->H | `action: u8` (echoed), `millis: u32` | - | 7 |
//! | 25 | `LearnStart`       | H->D | `params: LearnParams` (`states: u8`, `actions: u8`, `q_init: u8`, `q_max: u8`, `theta_q: u8`, `v_high: u8`, `gamma_high: u8`, `v_low: u8`, `gamma_low: u8`, `period_ms: u16`, `seed: u32`) | `Ack` | 18 |
//! | 26 | `LearnStop`        | H->D | - (stop learning, exploit the learned policy) | `Ack` | 1 |
//! | 27 | `PolicySave`       | H->D | - (write the Q-table to EEPROM) | `Ack` | 1 |
//! | 28 | `PolicyLoad`       | H->D | - (read the Q-table from EEPROM, resume learning) | `Ack` | 1 |
//! | 29 | `QTableRead`       | H->D | `offset: u16`, `len: u8` (cells, at most 32) | `QTableChunk` | 5 |
//! | 30 | `QTableChunk`      | D->H | `offset: u16`, `total: u16`, `values: Vec<u8, 32>` | - | 40 |
//! | 31 | `RewardStatsRead`  | H->D | `first_minute: u16` | `RewardStats` | 4 |
//! | 32 | `RewardStats`      | D->H | `first_minute: u16`, `total_minutes: u16`, `sums: Vec<i16, 12>` | - | 44 |
//!
//! Field enums, each encoded as its index (one byte):
//!
//! * [`Mcu`]: 0 `Atmega328p`, 1 `Pic16f877`, 2 `Other`.
//! * [`PinMode`]: 0 `Input`, 1 `Output`, 2 `Analog`, 3 `Pwm`, 4 `Servo`, 5 `InputPullup`.
//! * [`ServoValue`]: 0 `Angle(u8)` (degrees, 0..=180), 1 `Micros(u16)` (pulse width).
//! * [`ErrorCode`]: 0 `BadCrc`, 1 `Undecodable`, 2 `UnknownMessage`, 3 `OutOfRange`, 4 `Busy`,
//!   5 `TooLong`.
//!
//! # Retries: one seq, and Act exactly once
//!
//! A host that retries a request (its reply lost or late) sends it again with the seq of its first
//! attempt, never a fresh one; any reply with that seq answers the request, and replies after the
//! first are duplicates. A device answers a repeated `Act`, one carrying the seq of the last request
//! it took when that request was an `Act` that acted, with nothing taken in between, by sending
//! `ActDone` again (`millis`: the device's time now) without acting a second time. Any other request
//! in between (a `Ping`, an `Observe`, a refused `Act`) makes it forget; frames it cannot decode do
//! not. Seq 0 is the device's and is never remembered. Other requests are idempotent or state their
//! result (a second `SetPinMode` is the same mode), so they are simply carried out again.
//!
//! Every host->device message encodes to at most [`MAX_REQUEST_BODY`] bytes of body, so its whole
//! frame fits [`crate::MAX_REQUEST_FRAME`] (well inside a 64-byte receive buffer); every message
//! fits [`crate::MAX_FRAME`].

use heapless::{String, Vec};
use serde::{Deserialize, Serialize};

/// Protocol version carried in [`Body::Identity`]; bumped on any change of the wire layout.
pub const PROTOCOL_VERSION: u8 = 1;

/// Capacity of [`Body::Identity`]'s firmware name, in bytes of UTF-8.
pub const FIRMWARE_NAME_CAP: usize = 12;
/// Capacity of [`Body::CapabilityReply`]'s pin list (the PIC16F877 has 33 I/O pins).
pub const PIN_CAP: usize = 40;
/// Capacity of [`Body::Observation`]'s sensor list.
pub const SENSOR_CAP: usize = 8;
/// Capacity of [`Body::Observation`]'s encoder list.
pub const ENCODER_CAP: usize = 2;
/// Largest number of Q-table cells in one [`Body::QTableChunk`] (and in one [`Body::QTableRead`]).
pub const QTABLE_CHUNK_CAP: usize = 32;
/// Largest number of per-minute sums in one [`Body::RewardStats`].
pub const REWARD_STATS_CAP: usize = 12;

/// Number of [`Body`] variants; a payload whose variant index is at or above this is an unknown
/// message (see the variant table in the module docs).
pub const BODY_VARIANTS: u32 = 33;
/// Largest encoded [`Body`] of a host->device message (that of [`Body::LearnStart`]).
pub const MAX_REQUEST_BODY: usize = 18;
/// Largest encoded [`Body`] of any message (that of [`Body::RewardStats`]).
pub const MAX_BODY: usize = 44;

/// Bits of [`Body::Identity`]'s `capabilities`: what the firmware implements.
pub mod caps {
    /// Firmata-equivalent pin I/O (pin mode, digital / analog read and write, reporting).
    pub const PIN_IO: u16 = 1 << 0;
    /// Servo config and write.
    pub const SERVO: u16 = 1 << 1;
    /// Robot steps: `Observe` and `Act`.
    pub const ROBOT: u16 = 1 << 2;
    /// An on-device learner: `LearnStart`, `LearnStop`, `QTableRead`.
    pub const LEARNER: u16 = 1 << 3;
    /// Policy save to / load from EEPROM.
    pub const EEPROM_POLICY: u16 = 1 << 4;
    /// Per-minute reward statistics (`RewardStatsRead`).
    pub const REWARD_STATS: u16 = 1 << 5;
}

/// Bits of each entry of [`Body::CapabilityReply`]'s `pin_modes`: the modes a pin supports.
pub mod pin_caps {
    /// Digital input.
    pub const INPUT: u8 = 1 << 0;
    /// Digital output.
    pub const OUTPUT: u8 = 1 << 1;
    /// Analog input (ADC channel).
    pub const ANALOG: u8 = 1 << 2;
    /// PWM output.
    pub const PWM: u8 = 1 << 3;
    /// Servo pulse output.
    pub const SERVO: u8 = 1 << 4;
    /// Digital input with the internal pull-up on.
    pub const INPUT_PULLUP: u8 = 1 << 5;
}

/// One message on the wire: a sequence number and a body.
///
/// A reply carries the seq of the request it answers; unsolicited reports (`AnalogValue`,
/// `DigitalPortValue` while reporting is on, and the device's first `Identity`) carry the device's
/// own counter.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Envelope {
    /// Sequence number, wrapping at 255.
    pub seq: u8,
    /// The message itself.
    pub body: Body,
}

/// Every message, in both directions. The declaration order is the wire index (see the module
/// docs' table); append new variants only at the end.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum Body {
    /// 0, H->D: ask the device to announce itself.
    IdentityRequest,
    /// 1, D->H: who the device is; sent first after reset and in reply to `IdentityRequest`.
    Identity {
        /// [`PROTOCOL_VERSION`] the firmware speaks.
        protocol_version: u8,
        /// Firmware name.
        firmware: String<FIRMWARE_NAME_CAP>,
        /// Firmware version.
        firmware_version: Version,
        /// Which microcontroller runs it.
        mcu: Mcu,
        /// CPU clock in Hz.
        clock_hz: u32,
        /// Program memory in bytes.
        flash_bytes: u32,
        /// Data memory in bytes.
        ram_bytes: u16,
        /// EEPROM in bytes.
        eeprom_bytes: u16,
        /// Largest frame the device accepts, delimiter included.
        max_frame: u16,
        /// What the firmware implements: bits of [`caps`].
        capabilities: u16,
    },
    /// 2, H->D: latency / clock-drift probe.
    Ping {
        /// The host's clock in microseconds (any epoch, wrapping); echoed in `Pong`.
        host_time_us: u32,
    },
    /// 3, D->H: reply to `Ping`.
    Pong {
        /// `Ping`'s `host_time_us`, echoed.
        host_time_us: u32,
        /// The device's clock in microseconds since reset (wraps after about 71.6 minutes).
        device_time_us: u32,
    },
    /// 4, D->H: a command that has no data to return was carried out.
    Ack,
    /// 5, D->H: a request was refused or a frame was bad.
    Error {
        /// Why.
        code: ErrorCode,
    },
    /// 6, H->D: set a pin's mode (Firmata's SET_PIN_MODE).
    SetPinMode {
        /// Pin number.
        pin: u8,
        /// The mode.
        mode: PinMode,
    },
    /// 7, H->D: drive a digital output.
    DigitalWrite {
        /// Pin number.
        pin: u8,
        /// High (true) or low (false).
        high: bool,
    },
    /// 8, H->D: read a digital input once.
    DigitalRead {
        /// Pin number.
        pin: u8,
    },
    /// 9, D->H: reply to `DigitalRead`.
    DigitalValue {
        /// Pin number.
        pin: u8,
        /// The level read.
        high: bool,
    },
    /// 10, H->D: set a PWM output's duty (Firmata's analog write).
    AnalogWrite {
        /// Pin number.
        pin: u8,
        /// Duty, 0 = always low; the full scale is the device's (255 on an ATmega328P).
        value: u16,
    },
    /// 11, H->D: read an ADC channel once.
    AnalogRead {
        /// ADC channel (Firmata's analog pin number).
        channel: u8,
    },
    /// 12, D->H: an ADC reading, in reply to `AnalogRead` or as a report while reporting is on.
    AnalogValue {
        /// ADC channel.
        channel: u8,
        /// Raw reading (10 bits on an ATmega328P).
        value: u16,
    },
    /// 13, H->D: turn periodic reporting of an ADC channel on or off.
    ReportAnalog {
        /// ADC channel.
        channel: u8,
        /// On (true) or off.
        enable: bool,
    },
    /// 14, H->D: turn periodic reporting of a digital port (8 pins) on or off.
    ReportDigital {
        /// Port number: pins `8 * port .. 8 * port + 8`.
        port: u8,
        /// On (true) or off.
        enable: bool,
    },
    /// 15, D->H: a digital port's levels, reported while reporting is on.
    DigitalPortValue {
        /// Port number.
        port: u8,
        /// Bit i is the level of pin `8 * port + i`.
        levels: u8,
    },
    /// 16, H->D: the reporting period (Firmata's SAMPLING_INTERVAL).
    SamplingInterval {
        /// Period in milliseconds.
        interval_ms: u16,
    },
    /// 17, H->D: configure a servo output.
    ServoConfig {
        /// Pin number.
        pin: u8,
        /// Pulse width at 0 degrees, in microseconds.
        min_pulse_us: u16,
        /// Pulse width at 180 degrees, in microseconds.
        max_pulse_us: u16,
    },
    /// 18, H->D: move a servo.
    ServoWrite {
        /// Pin number.
        pin: u8,
        /// Angle or pulse width.
        value: ServoValue,
    },
    /// 19, H->D: ask which modes each pin supports.
    CapabilityQuery,
    /// 20, D->H: reply to `CapabilityQuery`.
    CapabilityReply {
        /// Entry i: the modes pin i supports, bits of [`pin_caps`].
        pin_modes: Vec<u8, PIN_CAP>,
    },
    /// 21, H->D: robot step, read the sensors.
    Observe,
    /// 22, D->H: reply to `Observe`.
    Observation {
        /// Device time in milliseconds since reset (wrapping).
        millis: u32,
        /// Raw sensor readings, in the firmware's documented order.
        sensors: Vec<u16, SENSOR_CAP>,
        /// Wheel encoder counts since reset.
        encoders: Vec<i32, ENCODER_CAP>,
    },
    /// 23, H->D: robot step, carry out an action. Exactly once per seq: a retry with the same seq
    /// and nothing in between is answered `ActDone` again without acting (module docs, "Retries").
    Act {
        /// Action index, as the firmware numbers its actions.
        action: u8,
    },
    /// 24, D->H: reply to `Act`, once the action has been applied.
    ActDone {
        /// `Act`'s action, echoed.
        action: u8,
        /// Device time in milliseconds when it was applied.
        millis: u32,
    },
    /// 25, H->D: start the on-device learner afresh with these parameters.
    LearnStart {
        /// The learner's parameters.
        params: LearnParams,
    },
    /// 26, H->D: stop learning and act on the learned policy (greedy) for evaluation.
    LearnStop,
    /// 27, H->D: save the learned policy (Q-table) to EEPROM.
    PolicySave,
    /// 28, H->D: load the policy from EEPROM and resume learning from it.
    PolicyLoad,
    /// 29, H->D: read Q-table cells `offset .. offset + len`, row-major (state * actions + action).
    QTableRead {
        /// First cell.
        offset: u16,
        /// Number of cells, at most [`QTABLE_CHUNK_CAP`].
        len: u8,
    },
    /// 30, D->H: reply to `QTableRead`.
    QTableChunk {
        /// First cell in `values`.
        offset: u16,
        /// Number of cells in the whole table.
        total: u16,
        /// The cells (fewer than asked at the table's end).
        values: Vec<u8, QTABLE_CHUNK_CAP>,
    },
    /// 31, H->D: read per-minute reward sums from `first_minute` on.
    RewardStatsRead {
        /// First minute wanted (0 = the first minute of learning).
        first_minute: u16,
    },
    /// 32, D->H: reply to `RewardStatsRead`.
    RewardStats {
        /// The minute of `sums[0]`.
        first_minute: u16,
        /// Minutes recorded so far.
        total_minutes: u16,
        /// Sum of the rewards received in each minute.
        sums: Vec<i16, REWARD_STATS_CAP>,
    },
}

/// A firmware version.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Version {
    /// Major version.
    pub major: u8,
    /// Minor version.
    pub minor: u8,
    /// Patch version.
    pub patch: u8,
}

/// The microcontroller a device runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mcu {
    /// Microchip (Atmel) ATmega328P, as on an Arduino Uno.
    Atmega328p,
    /// Microchip PIC16F877.
    Pic16f877,
    /// Anything else; the Identity's other fields still describe it.
    Other,
}

/// A pin mode (the subset of Firmata's pin modes tether uses).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum PinMode {
    /// Digital input, no pull-up.
    Input,
    /// Digital output.
    Output,
    /// Analog input.
    Analog,
    /// PWM output.
    Pwm,
    /// Servo pulse output.
    Servo,
    /// Digital input with the internal pull-up on.
    InputPullup,
}

/// A servo position.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ServoValue {
    /// Angle in degrees, 0..=180, mapped onto the configured pulse range.
    Angle(u8),
    /// Pulse width in microseconds.
    Micros(u16),
}

/// Why a device refused a request; carried by [`Body::Error`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ErrorCode {
    /// The frame's CRC did not match.
    BadCrc,
    /// The frame could not be decoded (bad COBS, too short, malformed fields).
    Undecodable,
    /// The variant index is not one the device knows or accepts.
    UnknownMessage,
    /// A field's value is outside what the device supports (pin, channel, table offset, ...).
    OutOfRange,
    /// The device cannot do it now (an EEPROM write in progress, learner running, ...).
    Busy,
    /// The frame was longer than the device's receive buffer.
    TooLong,
}

/// Parameters of the on-device compact integer Q-learner (Asadpour and Siegwart's "Compact
/// Q-Learning": unsigned one-byte Q-values, roulette action selection, update
/// `Q += r + f`, where `f = gamma(v(y))` while `Q < theta_q`, else 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct LearnParams {
    /// Number of states (rows of the Q-table).
    pub states: u8,
    /// Number of actions (columns of the Q-table).
    pub actions: u8,
    /// Initial value of every Q cell.
    pub q_init: u8,
    /// Ceiling of a Q cell (240 in the paper, to keep adds from overflowing).
    pub q_max: u8,
    /// `theta_q`: a cell at or above this gets no discounted future term (100 in the paper).
    pub theta_q: u8,
    /// `v(y)` at or above this gives the future term `gamma_high` (64 in the paper).
    pub v_high: u8,
    /// Future term when `v(y) >= v_high` (2 in the paper).
    pub gamma_high: u8,
    /// `v(y)` at or above this (and below `v_high`) gives `gamma_low` (32 in the paper).
    pub v_low: u8,
    /// Future term when `v_low <= v(y) < v_high` (1 in the paper).
    pub gamma_low: u8,
    /// Learning cycle in milliseconds (200 in the paper).
    pub period_ms: u16,
    /// Seed of the device's random number generator.
    pub seed: u32,
}

impl Body {
    /// The wire index of this variant (the table in the module docs).
    pub fn index(&self) -> u8 {
        match self {
            Body::IdentityRequest => 0,
            Body::Identity { .. } => 1,
            Body::Ping { .. } => 2,
            Body::Pong { .. } => 3,
            Body::Ack => 4,
            Body::Error { .. } => 5,
            Body::SetPinMode { .. } => 6,
            Body::DigitalWrite { .. } => 7,
            Body::DigitalRead { .. } => 8,
            Body::DigitalValue { .. } => 9,
            Body::AnalogWrite { .. } => 10,
            Body::AnalogRead { .. } => 11,
            Body::AnalogValue { .. } => 12,
            Body::ReportAnalog { .. } => 13,
            Body::ReportDigital { .. } => 14,
            Body::DigitalPortValue { .. } => 15,
            Body::SamplingInterval { .. } => 16,
            Body::ServoConfig { .. } => 17,
            Body::ServoWrite { .. } => 18,
            Body::CapabilityQuery => 19,
            Body::CapabilityReply { .. } => 20,
            Body::Observe => 21,
            Body::Observation { .. } => 22,
            Body::Act { .. } => 23,
            Body::ActDone { .. } => 24,
            Body::LearnStart { .. } => 25,
            Body::LearnStop => 26,
            Body::PolicySave => 27,
            Body::PolicyLoad => 28,
            Body::QTableRead { .. } => 29,
            Body::QTableChunk { .. } => 30,
            Body::RewardStatsRead { .. } => 31,
            Body::RewardStats { .. } => 32,
        }
    }

    /// Whether this variant travels host -> device (a request or command); the others travel
    /// device -> host.
    pub fn is_request(&self) -> bool {
        matches!(
            self,
            Body::IdentityRequest
                | Body::Ping { .. }
                | Body::SetPinMode { .. }
                | Body::DigitalWrite { .. }
                | Body::DigitalRead { .. }
                | Body::AnalogWrite { .. }
                | Body::AnalogRead { .. }
                | Body::ReportAnalog { .. }
                | Body::ReportDigital { .. }
                | Body::SamplingInterval { .. }
                | Body::ServoConfig { .. }
                | Body::ServoWrite { .. }
                | Body::CapabilityQuery
                | Body::Observe
                | Body::Act { .. }
                | Body::LearnStart { .. }
                | Body::LearnStop
                | Body::PolicySave
                | Body::PolicyLoad
                | Body::QTableRead { .. }
                | Body::RewardStatsRead { .. }
        )
    }
}
