//! A session: tether's protocol over any [`Link`].
//!
//! * **Handshake** ([`Session::open`]): drop stale bytes, end whatever partial frame the device holds
//!   (one 0x00), wait for the Identity a device sends after reset (an Uno resets when its port opens
//!   and boots in 1-2 s), ask for it with `IdentityRequest` if none comes (an HC-05 or a raw UART does
//!   not reset), check the protocol version, keep the device's limits.
//! * **Requests** carry a seq (1..=255; seq 0 is the device's for its boot Identity and for errors
//!   about frames it could not read). A reply is taken only if its seq is one this request sent, its
//!   body is the reply kind the request expects (or `Error`), and the fields it echoes agree. Each
//!   attempt waits [`SessionConfig::timeout`]; up to [`SessionConfig::retries`] more attempts follow,
//!   each with a fresh seq. Late and duplicate replies, CRC and framing errors are counted in
//!   [`SessionStats`] and dropped. Reports (ADC and port values, a reset's Identity) are queued.
//! * **Reconnection**: when the link reports the device gone (EOF, EIO, hang-up), the session reopens
//!   it with exponential backoff, redoes the handshake, and resends the request it was doing; the
//!   caller sees only a slower reply. Note that a request whose reply (not the request) was lost is
//!   carried out twice by the retry: fine for reads and writes of a level, worth knowing for `Act`.
//!
//! Time is the link's clock, so over an emulated link a session is deterministic.

mod error;
mod info;
mod request;
mod stats;

pub use error::SessionError;
pub use info::{ActDone, DeviceInfo, Observation, Pong, QTableChunk, Report, RewardStats};
pub use stats::SessionStats;

use crate::link::{Backoff, Link, LinkError, Reconnect};
use request::Expect;
use std::collections::VecDeque;
use std::time::Duration;
use tether_protocol::{
    Body, Envelope, FrameError, HostDecoder, LearnParams, MAX_FRAME, PROTOCOL_VERSION, PinMode,
    ServoValue, encode,
};

/// The seq of the device's own messages (boot Identity, errors about unreadable frames).
const DEVICE_SEQ: u8 = 0;
/// Answered seqs remembered, to tell a duplicate reply from a late one.
const ANSWERED_MEMORY: usize = 32;
/// Bytes captured during a handshake for the "no Identity" message.
const CAPTURE: usize = 32;
/// Reconnections one request may go through before the session gives up on the device.
const MAX_RECONNECTS_PER_REQUEST: u32 = 8;
/// Bytes read from the link at a time.
const READ_CHUNK: usize = 256;

/// How patient a session is.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionConfig {
    /// How long one attempt of a request waits for its reply.
    pub timeout: Duration,
    /// Attempts after the first.
    pub retries: u32,
    /// How long the handshake waits for a spontaneous Identity before asking for one.
    pub identity_wait: Duration,
    /// How often the handshake asks again.
    pub identity_retry: Duration,
    /// How long the handshake tries in all (an Uno takes 1-2 s to boot after the port opens).
    pub handshake_timeout: Duration,
    /// Whether and how long to reopen the link when the device goes away.
    pub reconnect: Reconnect,
    /// Reports kept for the caller at most; older ones are dropped and counted.
    pub max_reports: usize,
}

impl Default for SessionConfig {
    fn default() -> Self {
        Self {
            // Above an HC-05's ~150 ms round trip with room for a long reply.
            timeout: Duration::from_millis(500),
            retries: 3,
            identity_wait: Duration::from_millis(250),
            identity_retry: Duration::from_millis(500),
            handshake_timeout: Duration::from_secs(3),
            reconnect: Reconnect::default(),
            max_reports: 256,
        }
    }
}

/// One attempt of a request on the wire.
#[derive(Debug, Clone, Copy)]
struct Attempt {
    seq: u8,
    sent_at: Duration,
}

/// Outcome of waiting for one attempt's reply.
enum Wait {
    Reply { body: Body, sent_at: Duration },
    TimedOut,
}

/// tether's protocol over a link.
#[derive(Debug)]
pub struct Session<L> {
    link: L,
    config: SessionConfig,
    info: DeviceInfo,
    decoder: HostDecoder,
    rx: Box<[u8; READ_CHUNK]>,
    rx_pos: usize,
    rx_len: usize,
    next_seq: u8,
    answered: VecDeque<u8>,
    reports: VecDeque<Report>,
    stats: SessionStats,
    /// While Some, raw bytes read are kept here (the handshake's evidence).
    capture: Option<Vec<u8>>,
    /// Bit c: this session turned reporting of ADC channel c on.
    analog_reporting: u32,
}

impl<L: Link> Session<L> {
    /// Opens a session: the handshake, with `config`'s patience.
    pub fn open(link: L, config: SessionConfig) -> Result<Self, SessionError> {
        let placeholder = DeviceInfo {
            protocol_version: 0,
            firmware: String::new(),
            firmware_version: tether_protocol::Version { major: 0, minor: 0, patch: 0 },
            mcu: tether_protocol::Mcu::Other,
            clock_hz: 0,
            flash_bytes: 0,
            ram_bytes: 0,
            eeprom_bytes: 0,
            max_frame: 0,
            capabilities: 0,
        };
        let mut session = Self {
            link,
            config,
            info: placeholder,
            decoder: HostDecoder::new(),
            rx: Box::new([0; READ_CHUNK]),
            rx_pos: 0,
            rx_len: 0,
            next_seq: 1,
            answered: VecDeque::new(),
            reports: VecDeque::new(),
            stats: SessionStats::default(),
            capture: None,
            analog_reporting: 0,
        };
        session.handshake()?;
        Ok(session)
    }

    /// What the device said it is in its last Identity.
    pub fn info(&self) -> &DeviceInfo {
        &self.info
    }

    /// The counters so far.
    pub fn stats(&self) -> &SessionStats {
        &self.stats
    }

    /// The link.
    pub fn link(&self) -> &L {
        &self.link
    }

    /// The link, mutable (to set an emulated board's inputs, say).
    pub fn link_mut(&mut self) -> &mut L {
        &mut self.link
    }

    /// Ends the session, returning the link.
    pub fn into_link(self) -> L {
        self.link
    }

    /// The configuration.
    pub fn config(&self) -> &SessionConfig {
        &self.config
    }

    // ----- handshake ---------------------------------------------------------------------------------

    fn handshake(&mut self) -> Result<(), SessionError> {
        self.link.discard_input()?;
        self.decoder.reset();
        self.rx_pos = 0;
        self.rx_len = 0;
        // End any partial frame in the device's decoder; it counts an empty frame and says nothing.
        self.write(&[tether_protocol::DELIMITER])?;
        self.capture = Some(Vec::new());
        let result = self.await_identity();
        self.capture = None;
        let info = result?;
        if info.protocol_version != PROTOCOL_VERSION {
            return Err(SessionError::ProtocolVersion {
                link: self.link.describe(),
                device: info.protocol_version,
                host: PROTOCOL_VERSION,
            });
        }
        self.info = info;
        Ok(())
    }

    fn await_identity(&mut self) -> Result<DeviceInfo, SessionError> {
        let start = self.link.now();
        let end = start + self.config.handshake_timeout;
        let mut ask_at = start + self.config.identity_wait;
        let mut asked = 0u32;
        loop {
            let now = self.link.now();
            if now >= end {
                let received = self.capture.take().unwrap_or_default();
                return Err(SessionError::NoIdentity {
                    link: self.link.describe(),
                    waited: now - start,
                    asked,
                    received,
                    bad_frames: self.stats.crc_errors + self.stats.framing_errors + self.stats.undecodable,
                });
            }
            if now >= ask_at {
                let seq = self.take_seq();
                self.send(&Envelope { seq, body: Body::IdentityRequest })?;
                asked += 1;
                ask_at = now + self.config.identity_retry;
            }
            if let Some(env) = self.next_frame(ask_at.min(end))? {
                if let Some(info) = DeviceInfo::from_body(&env.body) {
                    return Ok(info);
                }
                // Anything else before the Identity is a leftover of an earlier session: drop it.
                self.stats.late_replies += 1;
            }
        }
    }

    // ----- requests ----------------------------------------------------------------------------------

    /// Sends `body` and returns the device's reply (an `Error` reply is [`SessionError::Device`]), with
    /// retries and reconnection. Checks the frame against the device's `max_frame` but not its
    /// capabilities (the typed calls do).
    pub fn request(&mut self, body: Body) -> Result<Body, SessionError> {
        self.request_timed(body).map(|(reply, _)| reply)
    }

    fn request_timed(&mut self, body: Body) -> Result<(Body, Duration), SessionError> {
        let expect = request::expect(&body).unwrap_or(Expect { name: "message", reply: u8::MAX, capability: 0 });
        let mut frame = [0u8; MAX_FRAME];
        let len = encode(&Envelope { seq: 0, body: body.clone() }, &mut frame).unwrap_or(MAX_FRAME);
        if self.info.max_frame != 0 && len > usize::from(self.info.max_frame) {
            return Err(SessionError::FrameTooLarge { request: expect.name, len, max: self.info.max_frame });
        }
        let mut attempts: Vec<Attempt> = Vec::new();
        let mut tries = 0u32;
        let mut reconnects = 0u32;
        // Every attempt carries the first one's seq: a device that saw the request and lost its reply
        // knows the retry for the same request (io-server re-sends an Act's ActDone without acting
        // again), and a reply to any attempt answers the request.
        let seq = self.take_seq();
        while tries <= self.config.retries {
            let sent_at = self.link.now();
            if let Err(e) = self.send(&Envelope { seq, body: body.clone() }) {
                reconnects += 1;
                self.recover_for(e, reconnects)?;
                continue;
            }
            attempts.push(Attempt { seq, sent_at });
            tries += 1;
            match self.await_reply(&body, &expect, &attempts) {
                Ok(Wait::Reply { body: reply, sent_at }) => {
                    self.remember_answered(&attempts);
                    let round_trip = self.link.now().saturating_sub(sent_at);
                    if let Body::Error { code } = reply {
                        self.stats.device_errors += 1;
                        return Err(SessionError::Device { request: expect.name, code });
                    }
                    self.stats.requests_ok += 1;
                    return Ok((reply, round_trip));
                }
                Ok(Wait::TimedOut) => {
                    if tries <= self.config.retries {
                        self.stats.retries += 1;
                    }
                }
                Err(SessionError::Link(e)) => {
                    reconnects += 1;
                    self.recover_for(e, reconnects)?;
                    // The attempt in flight died with the link; it does not count against retries.
                    tries -= 1;
                }
                Err(e) => return Err(e),
            }
        }
        self.remember_answered(&attempts);
        self.stats.requests_timed_out += 1;
        Err(SessionError::Timeout { request: expect.name, attempts: tries, timeout: self.config.timeout })
    }

    fn await_reply(&mut self, request: &Body, expect: &Expect, attempts: &[Attempt]) -> Result<Wait, SessionError> {
        let deadline = self.link.now() + self.config.timeout;
        while let Some(env) = self.next_frame(deadline)? {
            // Attempts share a seq: the latest one sent is the round trip's start (a lower bound when the
            // reply was to an earlier one).
            let ours = attempts.iter().rev().find(|a| a.seq == env.seq).copied();
            let is_error = matches!(env.body, Body::Error { .. });
            if let Some(attempt) = ours {
                if is_error || (env.body.index() == expect.reply && request::answers(request, &env.body)) {
                    return Ok(Wait::Reply { body: env.body, sent_at: attempt.sent_at });
                }
            }
            self.unsolicited(env, ours.is_some());
        }
        Ok(Wait::TimedOut)
    }

    /// Files a frame that is not the awaited reply: a report, a reset, or a stray reply.
    fn unsolicited(&mut self, env: Envelope, seq_awaited: bool) {
        let report = match &env.body {
            // An AnalogValue for a channel this session is not having reported, with the seq of one
            // of our requests, is a late reply to an AnalogRead. (Reports carry the device's own
            // counter, which collides with ours, so the seq alone cannot tell.)
            Body::AnalogValue { channel, .. }
                if !self.reporting(*channel) && (seq_awaited || self.answered.contains(&env.seq)) =>
            {
                self.stats.duplicate_replies += 1;
                None
            }
            Body::AnalogValue { channel, value } => Some(Report::Analog { channel: *channel, value: *value }),
            Body::DigitalPortValue { port, levels } => Some(Report::DigitalPort { port: *port, levels: *levels }),
            Body::Identity { .. } => {
                self.stats.device_resets += 1;
                DeviceInfo::from_body(&env.body).map(|info| {
                    self.info = info.clone();
                    Report::Identity(info)
                })
            }
            Body::Error { .. } if env.seq == DEVICE_SEQ => {
                self.stats.device_frame_errors += 1;
                None
            }
            _ if seq_awaited => {
                self.stats.mismatched_replies += 1;
                None
            }
            _ if self.answered.contains(&env.seq) => {
                self.stats.duplicate_replies += 1;
                None
            }
            _ => {
                self.stats.late_replies += 1;
                None
            }
        };
        if let Some(report) = report {
            self.stats.reports += 1;
            if self.reports.len() >= self.config.max_reports {
                self.reports.pop_front();
                self.stats.reports_dropped += 1;
            }
            self.reports.push_back(report);
        }
    }

    fn reporting(&self, channel: u8) -> bool {
        self.analog_reporting.checked_shr(u32::from(channel)).is_some_and(|bits| bits & 1 == 1)
    }

    fn remember_answered(&mut self, attempts: &[Attempt]) {
        for a in attempts {
            if self.answered.back() == Some(&a.seq) {
                continue;
            }
            if self.answered.len() >= ANSWERED_MEMORY {
                self.answered.pop_front();
            }
            self.answered.push_back(a.seq);
        }
    }

    fn take_seq(&mut self) -> u8 {
        let seq = self.next_seq;
        // 1..=255: seq 0 is the device's.
        self.next_seq = if seq == u8::MAX { 1 } else { seq + 1 };
        seq
    }

    fn send(&mut self, env: &Envelope) -> Result<(), LinkError> {
        let mut frame = [0u8; MAX_FRAME];
        // Every Envelope fits MAX_FRAME (the protocol's bound), so encoding cannot fail here.
        let len = encode(env, &mut frame).unwrap_or(0);
        self.write(&frame[..len])
    }

    fn write(&mut self, bytes: &[u8]) -> Result<(), LinkError> {
        self.link.write(bytes)?;
        self.stats.bytes_written += bytes.len() as u64;
        Ok(())
    }

    /// The next good frame, or `None` at `deadline`; bad frames are counted on the way.
    fn next_frame(&mut self, deadline: Duration) -> Result<Option<Envelope>, LinkError> {
        loop {
            while self.rx_pos < self.rx_len {
                let byte = self.rx[self.rx_pos];
                self.rx_pos += 1;
                match self.decoder.push_envelope(byte) {
                    None => {}
                    Some(Ok(env)) => {
                        self.stats.frames += 1;
                        return Ok(Some(env));
                    }
                    Some(Err(e)) => self.count_frame_error(e),
                }
            }
            let now = self.link.now();
            if now >= deadline {
                return Ok(None);
            }
            let n = self.link.read(&mut self.rx[..], deadline - now)?;
            self.stats.bytes_read += n as u64;
            if let Some(capture) = &mut self.capture {
                let room = CAPTURE.saturating_sub(capture.len());
                capture.extend_from_slice(&self.rx[..n.min(room)]);
            }
            self.rx_pos = 0;
            self.rx_len = n;
        }
    }

    fn count_frame_error(&mut self, e: FrameError) {
        match e {
            FrameError::Empty => self.stats.empty_frames += 1,
            FrameError::Crc { .. } => self.stats.crc_errors += 1,
            FrameError::Undecodable | FrameError::UnknownMessage { .. } => self.stats.undecodable += 1,
            _ => self.stats.framing_errors += 1,
        }
    }

    /// As [`Self::recover`], for the `n`th time during one request: a device that keeps vanishing the
    /// moment it is back is given up on rather than chased for ever.
    fn recover_for(&mut self, error: LinkError, n: u32) -> Result<(), SessionError> {
        if n > MAX_RECONNECTS_PER_REQUEST && error.is_gone() {
            return Err(SessionError::Gone { link: self.link.describe(), waited: Duration::ZERO });
        }
        self.recover(error)
    }

    /// The device went away: reopen with backoff and redo the handshake, or give up.
    fn recover(&mut self, error: LinkError) -> Result<(), SessionError> {
        if !self.config.reconnect.enabled || !error.is_gone() {
            return Err(error.into());
        }
        let mut backoff = Backoff::start(&self.link, self.config.reconnect);
        loop {
            if let Err(waited) = backoff.pause(&mut self.link) {
                return Err(SessionError::Gone { link: self.link.describe(), waited });
            }
            match self.link.reopen() {
                Ok(()) => {}
                Err(e) if e.is_transient() => continue,
                Err(e) => return Err(e.into()),
            }
            match self.handshake() {
                Ok(()) => {
                    self.stats.reconnects += 1;
                    return Ok(());
                }
                Err(SessionError::Link(e)) if e.is_transient() => continue,
                Err(SessionError::NoIdentity { .. }) => continue,
                Err(e) => return Err(e),
            }
        }
    }

    // ----- reports -----------------------------------------------------------------------------------

    /// Reads the link for `duration` (on its clock), queueing the reports that come.
    pub fn poll(&mut self, duration: Duration) -> Result<(), SessionError> {
        let deadline = self.link.now() + duration;
        loop {
            match self.next_frame(deadline) {
                Ok(Some(env)) => self.unsolicited(env, false),
                Ok(None) => return Ok(()),
                Err(e) => self.recover(e)?,
            }
        }
    }

    /// Takes the reports queued so far, oldest first.
    pub fn take_reports(&mut self) -> Vec<Report> {
        self.reports.drain(..).collect()
    }

    // ----- typed calls -------------------------------------------------------------------------------

    fn call(&mut self, body: Body) -> Result<(Body, Duration), SessionError> {
        if let Some(expect) = request::expect(&body)
            && expect.capability != 0
            && !self.info.has(expect.capability)
        {
            return Err(SessionError::Unsupported {
                request: expect.name,
                capability: expect.capability,
                firmware: self.info.firmware.clone(),
            });
        }
        self.request_timed(body)
    }

    fn ack(&mut self, body: Body) -> Result<(), SessionError> {
        self.call(body).map(|_| ())
    }

    /// Asks the device who it is again, and keeps the answer.
    pub fn identify(&mut self) -> Result<DeviceInfo, SessionError> {
        let (reply, _) = self.call(Body::IdentityRequest)?;
        let info = DeviceInfo::from_body(&reply).unwrap_or_else(|| self.info.clone());
        self.info = info.clone();
        Ok(info)
    }

    /// Round trip to the device and its clock.
    pub fn ping(&mut self) -> Result<Pong, SessionError> {
        let host_time_us = (self.link.now().as_micros() & u128::from(u32::MAX)) as u32;
        match self.call(Body::Ping { host_time_us })? {
            (Body::Pong { device_time_us, .. }, round_trip) => Ok(Pong { round_trip, device_time_us }),
            (other, _) => Err(self.wrong("Ping", &other)),
        }
    }

    /// A reply that passed the seq and kind checks but is not the variant the typed call unpacks (it
    /// cannot happen: the kind check is on the same wire index); an error rather than a panic.
    fn wrong(&self, request: &'static str, reply: &Body) -> SessionError {
        SessionError::UnexpectedReply { request, reply: reply.index() }
    }

    /// Sets a pin's mode.
    pub fn set_pin_mode(&mut self, pin: u8, mode: PinMode) -> Result<(), SessionError> {
        self.ack(Body::SetPinMode { pin, mode })
    }

    /// Drives a digital output.
    pub fn digital_write(&mut self, pin: u8, high: bool) -> Result<(), SessionError> {
        self.ack(Body::DigitalWrite { pin, high })
    }

    /// Reads a digital input.
    pub fn digital_read(&mut self, pin: u8) -> Result<bool, SessionError> {
        match self.call(Body::DigitalRead { pin })? {
            (Body::DigitalValue { high, .. }, _) => Ok(high),
            (other, _) => Err(self.wrong("DigitalRead", &other)),
        }
    }

    /// Sets a PWM duty.
    pub fn analog_write(&mut self, pin: u8, value: u16) -> Result<(), SessionError> {
        self.ack(Body::AnalogWrite { pin, value })
    }

    /// Reads an ADC channel.
    pub fn analog_read(&mut self, channel: u8) -> Result<u16, SessionError> {
        match self.call(Body::AnalogRead { channel })? {
            (Body::AnalogValue { value, .. }, _) => Ok(value),
            (other, _) => Err(self.wrong("AnalogRead", &other)),
        }
    }

    /// Turns periodic reports of an ADC channel on or off.
    pub fn report_analog(&mut self, channel: u8, enable: bool) -> Result<(), SessionError> {
        // Marked before the request, so reports that overtake the Ack are taken as reports.
        let bit = 1u32.checked_shl(u32::from(channel)).unwrap_or(0);
        if enable {
            self.analog_reporting |= bit;
        }
        let result = self.ack(Body::ReportAnalog { channel, enable });
        if !enable && result.is_ok() {
            self.analog_reporting &= !bit;
        }
        result
    }

    /// Turns periodic reports of a digital port on or off.
    pub fn report_digital(&mut self, port: u8, enable: bool) -> Result<(), SessionError> {
        self.ack(Body::ReportDigital { port, enable })
    }

    /// Sets the reporting period.
    pub fn sampling_interval(&mut self, interval_ms: u16) -> Result<(), SessionError> {
        self.ack(Body::SamplingInterval { interval_ms })
    }

    /// Configures a servo output.
    pub fn servo_config(&mut self, pin: u8, min_pulse_us: u16, max_pulse_us: u16) -> Result<(), SessionError> {
        self.ack(Body::ServoConfig { pin, min_pulse_us, max_pulse_us })
    }

    /// Moves a servo.
    pub fn servo_write(&mut self, pin: u8, value: ServoValue) -> Result<(), SessionError> {
        self.ack(Body::ServoWrite { pin, value })
    }

    /// The modes each pin supports (bits of `tether_protocol::message::pin_caps`).
    pub fn capabilities(&mut self) -> Result<Vec<u8>, SessionError> {
        match self.call(Body::CapabilityQuery)? {
            (Body::CapabilityReply { pin_modes }, _) => Ok(pin_modes.to_vec()),
            (other, _) => Err(self.wrong("CapabilityQuery", &other)),
        }
    }

    /// Robot step: read the sensors.
    pub fn observe(&mut self) -> Result<Observation, SessionError> {
        match self.call(Body::Observe)? {
            (Body::Observation { millis, sensors, encoders }, _) => {
                Ok(Observation { millis, sensors: sensors.to_vec(), encoders: encoders.to_vec() })
            }
            (other, _) => Err(self.wrong("Observe", &other)),
        }
    }

    /// Robot step: carry out an action.
    pub fn act(&mut self, action: u8) -> Result<ActDone, SessionError> {
        match self.call(Body::Act { action })? {
            (Body::ActDone { action, millis }, _) => Ok(ActDone { action, millis }),
            (other, _) => Err(self.wrong("Act", &other)),
        }
    }

    /// Starts the on-device learner.
    pub fn learn_start(&mut self, params: LearnParams) -> Result<(), SessionError> {
        self.ack(Body::LearnStart { params })
    }

    /// Stops learning; the device exploits what it learned.
    pub fn learn_stop(&mut self) -> Result<(), SessionError> {
        self.ack(Body::LearnStop)
    }

    /// Saves the device's Q-table to its EEPROM.
    pub fn policy_save(&mut self) -> Result<(), SessionError> {
        self.ack(Body::PolicySave)
    }

    /// Loads the Q-table from EEPROM and resumes learning.
    pub fn policy_load(&mut self) -> Result<(), SessionError> {
        self.ack(Body::PolicyLoad)
    }

    /// Reads `len` cells (at most 32) of the Q-table from `offset`.
    pub fn qtable_read(&mut self, offset: u16, len: u8) -> Result<QTableChunk, SessionError> {
        match self.call(Body::QTableRead { offset, len })? {
            (Body::QTableChunk { offset, total, values }, _) => Ok(QTableChunk { offset, total, values: values.to_vec() }),
            (other, _) => Err(self.wrong("QTableRead", &other)),
        }
    }

    /// Reads per-minute reward sums from `first_minute` on.
    pub fn reward_stats(&mut self, first_minute: u16) -> Result<RewardStats, SessionError> {
        match self.call(Body::RewardStatsRead { first_minute })? {
            (Body::RewardStats { first_minute, total_minutes, sums }, _) => {
                Ok(RewardStats { first_minute, total_minutes, sums: sums.to_vec() })
            }
            (other, _) => Err(self.wrong("RewardStatsRead", &other)),
        }
    }
}
