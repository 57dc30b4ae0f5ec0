//! A Firmata session: the same board functions as [`Session`](crate::session::Session), over
//! the Firmata 2.x wire protocol (`tether_protocol::firmata`), for boards that run
//! StandardFirmata or io-server-firmata.
//!
//! * **Handshake** ([`FirmataSession::open`]): drop stale bytes, wait for the protocol version
//!   and firmware reports a Firmata board sends after reset (an Uno resets when its port opens),
//!   and ask for them (`F9`, `F0 79 F7`) if they do not come (a board that did not reset).
//! * **Commands** (pin mode, digital and analog writes, servo config, reporting on/off,
//!   sampling interval) have no reply in Firmata: they are sent and return.
//! * **Queries** (capabilities, analog mapping, pin state, firmware) wait
//!   [`FirmataConfig::timeout`] for their answer and are resent up to
//!   [`FirmataConfig::retries`] times; they are idempotent, so resending is safe.
//! * **Reads** come from reports: [`FirmataSession::analog_read`] turns on reporting of the
//!   channel and returns the next report of it; [`FirmataSession::digital_read`] turns on
//!   reporting of the pin's port and returns its latest level.
//! * Bytes the codec cannot read are counted in [`FirmataStats`] and dropped, never fatal.
//! * **Reconnection** ([`FirmataConfig::reconnect`]): when the link reports the board gone (EOF,
//!   EIO, an unplugged cable), the session reopens it with backoff, redoes the handshake and tells
//!   the board again what it had been told (pin modes, servo ranges, outputs, reporting, sampling
//!   interval: a Firmata board forgets them on reset), then carries on with the call it was in.
//!
//! Firmata has no sequence numbers and no ping, so a reply is matched by its kind (and pin).
//! Time is the link's clock, so over an emulated link a session is deterministic.

mod error;
mod setup;
mod state;

pub use error::FirmataSessionError;
pub use state::{CHANNELS, FirmataConfig, FirmataInfo, FirmataStats};

use crate::link::{Backoff, Link, LinkError};
use setup::Setup;
use state::Latest;
use std::time::Duration;
use tether_protocol::firmata::{
    AnalogMapping, Capabilities, Direction, FirmataParser, MAX_SYSEX_DATA, Message, PinMode, encode,
};

/// The baud rate StandardFirmata (and io-server-firmata) speaks.
pub const FIRMATA_BAUD: u32 = 57_600;
/// Bytes of a [`FirmataSession::round_trip`] on the wire: `F9` out, `F9 major minor` back.
pub const ROUND_TRIP_BYTES: usize = 4;
/// Bytes read from the link at a time.
const READ_CHUNK: usize = 256;
/// Bytes captured during a handshake for the "no version report" message.
const CAPTURE: usize = 32;
/// Room for one host-to-board message (the longest a session sends is a servo config, 8 bytes).
const SEND_BUF: usize = 32;
/// Reconnections one call may go through before the session gives up on the board.
const MAX_RECONNECTS_PER_CALL: u32 = 8;
/// Pins in a digital port.
const PORT_PINS: u8 = 8;
/// Values of `ANALOG_MESSAGE` (`E0|pin`) only reach pins 0..=15; beyond, extended analog.
const ANALOG_MESSAGE_PINS: u8 = 16;

/// Parser buffer: room for the longest message the codec types (a capability response).
type Parser = FirmataParser<MAX_SYSEX_DATA>;

/// Firmata over a link.
#[derive(Debug)]
pub struct FirmataSession<L> {
    link: L,
    config: FirmataConfig,
    info: FirmataInfo,
    parser: Box<Parser>,
    rx: Box<[u8; READ_CHUNK]>,
    rx_pos: usize,
    rx_len: usize,
    latest: Latest,
    stats: FirmataStats,
    /// Bit c: this session turned analog reporting of channel c on.
    analog_on: u16,
    /// Bit p: this session turned digital reporting of port p on.
    digital_on: u16,
    /// While Some, raw bytes read are kept here (the handshake's evidence).
    capture: Option<Vec<u8>>,
    /// What the board has been told, to tell it again after a reconnect.
    setup: Setup,
    /// Set when a read reconnected, so the wait it was in starts over.
    reconnected: bool,
}

impl<L: Link> FirmataSession<L> {
    /// Opens a session: the handshake, with `config`'s patience.
    pub fn open(link: L, config: FirmataConfig) -> Result<Self, FirmataSessionError> {
        let mut s = Self {
            link,
            config,
            info: FirmataInfo {
                protocol: (0, 0),
                firmware: String::new(),
                firmware_version: (0, 0),
            },
            parser: Box::new(Parser::new(Direction::FromBoard)),
            rx: Box::new([0; READ_CHUNK]),
            rx_pos: 0,
            rx_len: 0,
            latest: Latest::default(),
            stats: FirmataStats::default(),
            analog_on: 0,
            digital_on: 0,
            capture: Some(Vec::with_capacity(CAPTURE)),
            setup: Setup::default(),
            reconnected: false,
        };
        s.handshake()?;
        Ok(s)
    }

    fn handshake(&mut self) -> Result<(), FirmataSessionError> {
        self.link.discard_input()?;
        let start = self.link.now();
        let deadline = start + self.config.handshake_timeout;
        let mut next_ask = start + self.config.version_wait;
        let mut asked = 0u32;
        loop {
            if let (Some(protocol), Some((name, version))) =
                (self.latest.protocol, self.latest.firmware.clone())
            {
                self.info = FirmataInfo {
                    protocol,
                    firmware: name,
                    firmware_version: version,
                };
                self.capture = None;
                return Ok(());
            }
            let now = self.link.now();
            if now >= deadline {
                return Err(FirmataSessionError::NoHandshake {
                    link: self.link.describe(),
                    waited: now.saturating_sub(start),
                    asked,
                    received: self.capture.take().unwrap_or_default(),
                    malformed: self.stats.malformed,
                });
            }
            if now >= next_ask {
                if self.latest.protocol.is_none() {
                    self.send_raw("protocol version query", &Message::ProtocolVersionQuery)?;
                }
                if self.latest.firmware.is_none() {
                    self.send_raw("firmware query", &Message::FirmwareQuery)?;
                }
                asked += 1;
                next_ask = now + self.config.query_retry;
            }
            self.next_raw(next_ask.min(deadline))?;
        }
    }

    /// What the board said it is.
    pub fn info(&self) -> &FirmataInfo {
        &self.info
    }

    /// What the session counted.
    pub fn stats(&self) -> FirmataStats {
        FirmataStats {
            skipped: self.parser.skipped(),
            ..self.stats
        }
    }

    /// The last codec error dropped, if any (what the malformed bytes looked like).
    pub fn last_error(&self) -> Option<tether_protocol::firmata::FirmataError> {
        self.latest.last_error
    }

    /// The last string message (`F0 71`) the board sent.
    pub fn last_string(&self) -> Option<&str> {
        self.latest.last_string.as_deref()
    }

    /// The link.
    pub fn link(&self) -> &L {
        &self.link
    }

    /// The link, mutable (to let time pass, or reach an emulated board).
    pub fn link_mut(&mut self) -> &mut L {
        &mut self.link
    }

    /// Ends the session, giving the link back.
    pub fn into_link(self) -> L {
        self.link
    }

    /// Sets a pin's mode (`F4 pin mode`).
    pub fn set_pin_mode(&mut self, pin: u8, mode: PinMode) -> Result<(), FirmataSessionError> {
        self.send("set pin mode", &Message::SetPinMode { pin, mode })
    }

    /// Sets one digital output high or low (`F5 pin level`).
    pub fn digital_write(&mut self, pin: u8, high: bool) -> Result<(), FirmataSessionError> {
        self.send("digital write", &Message::SetDigitalPinValue { pin, high })
    }

    /// Sets the eight output levels of a port at once (`90|port`), bit n = pin `8*port + n`.
    pub fn write_port(&mut self, port: u8, pins: u8) -> Result<(), FirmataSessionError> {
        self.send("write port", &Message::DigitalIo { port, pins })
    }

    /// Analog write to a pin: a PWM duty, or for a servo pin an angle (below 544) or a pulse
    /// width in microseconds (`E0|pin` for pins 0..=15, extended analog above).
    pub fn analog_write(&mut self, pin: u8, value: u16) -> Result<(), FirmataSessionError> {
        let message = if pin < ANALOG_MESSAGE_PINS {
            Message::AnalogIo { pin, value }
        } else {
            Message::ExtendedAnalog {
                pin,
                value: u32::from(value),
            }
        };
        self.send("analog write", &message)
    }

    /// Makes `pin` a servo with the pulse range `min_us..=max_us` (0 to 180 degrees).
    pub fn servo_config(
        &mut self,
        pin: u8,
        min_us: u16,
        max_us: u16,
    ) -> Result<(), FirmataSessionError> {
        self.set_pin_mode(pin, PinMode::Servo)?;
        let message = Message::ServoConfig {
            pin,
            min_pulse_us: min_us,
            max_pulse_us: max_us,
        };
        self.send("servo config", &message)
    }

    /// Moves a servo: an angle in degrees (below 544) or a pulse width in microseconds, as
    /// StandardFirmata reads the value.
    pub fn servo_write(&mut self, pin: u8, value: u16) -> Result<(), FirmataSessionError> {
        self.analog_write(pin, value)
    }

    /// Turns analog reporting of `channel` on or off (`C0|channel`).
    pub fn report_analog(&mut self, channel: u8, enable: bool) -> Result<(), FirmataSessionError> {
        self.send(
            "report analog",
            &Message::ReportAnalog {
                pin: channel,
                enable,
            },
        )?;
        set_bit(&mut self.analog_on, channel, enable);
        Ok(())
    }

    /// Turns digital reporting of `port` on or off (`D0|port`).
    pub fn report_digital(&mut self, port: u8, enable: bool) -> Result<(), FirmataSessionError> {
        self.send("report digital", &Message::ReportDigital { port, enable })?;
        set_bit(&mut self.digital_on, port, enable);
        Ok(())
    }

    /// How often the board samples and reports analog inputs (`F0 7A`).
    pub fn sampling_interval(&mut self, interval_ms: u16) -> Result<(), FirmataSessionError> {
        self.send(
            "sampling interval",
            &Message::SamplingInterval { interval_ms },
        )
    }

    /// The next analog report of `channel` (turning its reporting on first if this session had
    /// not): the first report read after the call, so a voltage set before it shows.
    pub fn analog_read(&mut self, channel: u8) -> Result<u16, FirmataSessionError> {
        if !bit(self.analog_on, channel) {
            self.report_analog(channel, true)?;
        }
        let want = |m: &Message| matches!(m, Message::AnalogIo { pin, .. } if *pin == channel);
        // A report comes every sampling interval; waiting is all a resend could do.
        match self.wait_for("analog read", want, None)? {
            Message::AnalogIo { value, .. } => Ok(value),
            _ => Err(self.timeout("analog read", 1)),
        }
    }

    /// The latest analog report of `channel`, without waiting.
    pub fn latest_analog(&self, channel: u8) -> Option<u16> {
        self.latest
            .analog
            .get(usize::from(channel))
            .copied()
            .flatten()
    }

    /// The level of digital input `pin`, from its port's reports: turns reporting of the port
    /// on first if this session had not (the board answers with the port's levels), then reads
    /// what has arrived. Firmata reports input pins only; an output reads low.
    pub fn digital_read(&mut self, pin: u8) -> Result<bool, FirmataSessionError> {
        let port = pin / PORT_PINS;
        let fresh = !bit(self.digital_on, port);
        if fresh {
            self.report_digital(port, true)?;
        }
        if fresh || self.latest_port(port).is_none() {
            // Turning reporting on makes the board send the port's levels now.
            let want = |m: &Message| matches!(m, Message::DigitalIo { port: p, .. } if *p == port);
            self.wait_for("digital read", want, None)?;
        } else {
            self.poll(Duration::ZERO)?;
        }
        match self.latest_port(port) {
            Some(pins) => Ok(pins & (1 << (pin % PORT_PINS)) != 0),
            None => Err(self.timeout("digital read", 1)),
        }
    }

    /// The latest reported levels of `port`, without waiting.
    pub fn latest_port(&self, port: u8) -> Option<u8> {
        self.latest.ports.get(usize::from(port)).copied().flatten()
    }

    /// A pin's mode and state (`F0 6D pin F7`): for an output, the level or value last written.
    pub fn pin_state(&mut self, pin: u8) -> Result<(PinMode, u32), FirmataSessionError> {
        let query = Message::PinStateQuery { pin };
        let want = |m: &Message| matches!(m, Message::PinStateResponse { pin: p, .. } if *p == pin);
        match self.wait_for("pin state query", want, Some(&query))? {
            Message::PinStateResponse { mode, state, .. } => Ok((mode, state)),
            _ => Err(self.timeout("pin state query", 1)),
        }
    }

    /// Every pin's modes and resolutions (`F0 6B F7`).
    pub fn capabilities(&mut self) -> Result<Capabilities, FirmataSessionError> {
        let want = |m: &Message| matches!(m, Message::CapabilityResponse(_));
        match self.wait_for("capability query", want, Some(&Message::CapabilityQuery))? {
            Message::CapabilityResponse(caps) => Ok(caps),
            _ => Err(self.timeout("capability query", 1)),
        }
    }

    /// Which pins are analog channels (`F0 69 F7`).
    pub fn analog_mapping(&mut self) -> Result<AnalogMapping, FirmataSessionError> {
        let want = |m: &Message| matches!(m, Message::AnalogMappingResponse(_));
        match self.wait_for(
            "analog mapping query",
            want,
            Some(&Message::AnalogMappingQuery),
        )? {
            Message::AnalogMappingResponse(map) => Ok(map),
            _ => Err(self.timeout("analog mapping query", 1)),
        }
    }

    /// One round trip, on the link's clock: a protocol version query (`F9`, 1 byte) and its
    /// answer (`F9 major minor`, 3 bytes). Firmata has no ping; this is its shortest exchange.
    /// One attempt, so a lost byte is a timeout rather than a slow round trip.
    pub fn round_trip(&mut self) -> Result<Duration, FirmataSessionError> {
        let sent = self.link.now();
        self.send("protocol version query", &Message::ProtocolVersionQuery)?;
        let want = |m: &Message| matches!(m, Message::ProtocolVersion { .. });
        self.wait_for("protocol version query", want, None)?;
        Ok(self.link.now().saturating_sub(sent))
    }

    /// Reads and takes in what arrives for `duration` (reports update the latest values);
    /// returns the messages read.
    pub fn poll(&mut self, duration: Duration) -> Result<u64, FirmataSessionError> {
        let before = self.stats.messages;
        let deadline = self.link.now() + duration;
        while self.next_message(deadline)?.is_some() {}
        Ok(self.stats.messages - before)
    }

    /// Waits for a message `want` accepts, sending `query` first (and again on each timeout, up
    /// to the retries) if there is one; without one, one attempt.
    fn wait_for(
        &mut self,
        request: &'static str,
        want: impl Fn(&Message) -> bool,
        query: Option<&Message>,
    ) -> Result<Message, FirmataSessionError> {
        let attempts = if query.is_some() {
            self.config.retries + 1
        } else {
            1
        };
        let mut attempt = 0;
        let mut reconnects = 0;
        while attempt < attempts {
            if let Some(q) = query {
                if attempt > 0 {
                    self.stats.retries += 1;
                }
                self.send(request, q)?;
            }
            let deadline = self.link.now() + self.config.timeout;
            while let Some(m) = self.next_message(deadline)? {
                if want(&m) {
                    return Ok(m);
                }
            }
            if std::mem::take(&mut self.reconnected) && reconnects < MAX_RECONNECTS_PER_CALL {
                // The attempt died with the link; it does not count against the retries.
                reconnects += 1;
                continue;
            }
            attempt += 1;
        }
        Err(self.timeout(request, attempts))
    }

    fn timeout(&self, request: &'static str, attempts: u32) -> FirmataSessionError {
        FirmataSessionError::Timeout {
            request,
            attempts,
            timeout: self.config.timeout,
        }
    }

    /// Sends one message, reconnecting if the board is gone (and then sending it again: every
    /// message a session sends is idempotent). Settings are kept for replay after a reconnect.
    fn send(&mut self, request: &'static str, message: &Message) -> Result<(), FirmataSessionError> {
        self.setup.record(message);
        let mut reconnects = 0;
        loop {
            match self.send_raw(request, message) {
                Err(FirmataSessionError::Link(e)) if reconnects < MAX_RECONNECTS_PER_CALL => {
                    reconnects += 1;
                    self.recover(e)?;
                }
                done => return done,
            }
        }
    }

    /// The next message from the board by `deadline`, as [`Self::next_raw`]; if the board went
    /// away, reconnects and returns `None` with `reconnected` set.
    fn next_message(&mut self, deadline: Duration) -> Result<Option<Message>, FirmataSessionError> {
        match self.next_raw(deadline) {
            Err(FirmataSessionError::Link(e)) => {
                self.recover(e)?;
                self.reconnected = true;
                Ok(None)
            }
            read => read,
        }
    }

    /// The board went away: reopen with backoff, redo the handshake, tell the board its setup
    /// again; or give up with the link's error or [`FirmataSessionError::Gone`].
    fn recover(&mut self, error: LinkError) -> Result<(), FirmataSessionError> {
        if !self.config.reconnect.enabled || !error.is_gone() {
            return Err(error.into());
        }
        let mut backoff = Backoff::start(&self.link, self.config.reconnect);
        loop {
            if let Err(waited) = backoff.pause(&mut self.link) {
                return Err(FirmataSessionError::Gone { link: self.link.describe(), waited });
            }
            match self.link.reopen() {
                Ok(()) => {}
                Err(e) if e.is_transient() => continue,
                Err(e) => return Err(e.into()),
            }
            // A half-read message of the old connection is garbage now.
            *self.parser = Parser::new(Direction::FromBoard);
            self.rx_pos = 0;
            self.rx_len = 0;
            self.latest.protocol = None;
            self.latest.firmware = None;
            self.capture = Some(Vec::with_capacity(CAPTURE));
            match self.handshake().and_then(|()| self.replay_setup()) {
                Ok(()) => {
                    self.stats.reconnects += 1;
                    return Ok(());
                }
                Err(FirmataSessionError::Link(e)) if e.is_transient() => continue,
                Err(FirmataSessionError::NoHandshake { .. }) => continue,
                Err(e) => return Err(e),
            }
        }
    }

    /// Tells a board that has just been reopened what this session had told it.
    fn replay_setup(&mut self) -> Result<(), FirmataSessionError> {
        for message in self.setup.replay() {
            self.send_raw("setup replay", &message)?;
        }
        Ok(())
    }

    /// Encodes and sends one message.
    fn send_raw(
        &mut self,
        request: &'static str,
        message: &Message,
    ) -> Result<(), FirmataSessionError> {
        let mut out = [0u8; SEND_BUF];
        let n = encode(message, &mut out)
            .map_err(|source| FirmataSessionError::Encode { request, source })?;
        let bytes = out.get(..n).unwrap_or(&[]);
        self.link.write(bytes)?;
        self.stats.bytes_written += bytes.len() as u64;
        Ok(())
    }

    /// The next message from the board, read by `deadline` on the link's clock; `None` if none
    /// came. Codec errors are counted and dropped.
    fn next_raw(&mut self, deadline: Duration) -> Result<Option<Message>, FirmataSessionError> {
        loop {
            while let Some(&byte) = self
                .rx
                .get(self.rx_pos)
                .filter(|_| self.rx_pos < self.rx_len)
            {
                self.rx_pos += 1;
                self.stats.bytes_read += 1;
                if let Some(capture) = self.capture.as_mut().filter(|c| c.len() < CAPTURE) {
                    capture.push(byte);
                }
                match self.parser.feed(byte) {
                    Some(Ok(message)) => {
                        self.latest.apply(&message, &mut self.stats);
                        return Ok(Some(message));
                    }
                    Some(Err(e)) => {
                        self.stats.malformed += 1;
                        self.latest.last_error = Some(e);
                    }
                    None => {}
                }
            }
            let now = self.link.now();
            let wait = deadline.saturating_sub(now);
            let n = self.link.read(&mut self.rx[..], wait)?;
            self.rx_pos = 0;
            self.rx_len = n;
            if n == 0 && self.link.now() >= deadline {
                return Ok(None);
            }
        }
    }
}

fn bit(mask: u16, index: u8) -> bool {
    u32::from(index) < u16::BITS && mask & (1 << index) != 0
}

fn set_bit(mask: &mut u16, index: u8, on: bool) {
    if u32::from(index) < u16::BITS {
        if on {
            *mask |= 1 << index;
        } else {
            *mask &= !(1 << index);
        }
    }
}
