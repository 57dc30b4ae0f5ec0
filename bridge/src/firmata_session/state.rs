//! What a Firmata session knows about its board and what it counted: the handshake's result,
//! the latest reports, and the codec errors it dropped.

use crate::link::Reconnect;
use std::time::Duration;
use tether_protocol::firmata::{FirmataError, Message};

/// Analog channels and digital ports a Firmata message can name (4-bit channel field).
pub const CHANNELS: usize = 16;

/// How patient a Firmata session is.
#[derive(Debug, Clone, PartialEq)]
pub struct FirmataConfig {
    /// How long one attempt of a query (or a read's wait for its report) waits.
    pub timeout: Duration,
    /// Attempts of a query after the first (queries are idempotent, so resending is safe).
    pub retries: u32,
    /// How long the handshake waits for the reports a board sends after reset before asking.
    /// An Uno resets when its port opens and StandardFirmata reports once its bootloader has
    /// handed over, 1-2 s later.
    pub version_wait: Duration,
    /// How often the handshake asks again.
    pub query_retry: Duration,
    /// How long the handshake tries in all.
    pub handshake_timeout: Duration,
    /// Whether and how long to reopen the link when the board goes away.
    pub reconnect: Reconnect,
}

impl Default for FirmataConfig {
    fn default() -> Self {
        Self {
            timeout: Duration::from_millis(500),
            retries: 2,
            version_wait: Duration::from_secs(2),
            query_retry: Duration::from_millis(500),
            handshake_timeout: Duration::from_secs(5),
            reconnect: Reconnect::default(),
        }
    }
}

/// What the board said it is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FirmataInfo {
    /// Firmata protocol version `(major, minor)`, from `F9 major minor`.
    pub protocol: (u8, u8),
    /// Firmware name (`StandardFirmata.ino`, `io-server-firmata`), bytes read as UTF-8 lossily.
    pub firmware: String,
    /// Firmware version `(major, minor)`.
    pub firmware_version: (u8, u8),
}

/// What a Firmata session counted. Nothing here is fatal.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FirmataStats {
    /// Bytes read from the link.
    pub bytes_read: u64,
    /// Bytes written to it.
    pub bytes_written: u64,
    /// Messages parsed.
    pub messages: u64,
    /// Codec errors (stray data bytes, unknown commands, cut or malformed sysex...), each
    /// dropped.
    pub malformed: u64,
    /// Data bytes the parser dropped quietly while resynchronising after those errors.
    pub skipped: u64,
    /// Queries resent after a timeout.
    pub retries: u64,
    /// String messages (`F0 71`) the board sent.
    pub strings: u64,
    /// Messages a session does not use (unknown sysex, a reset echoed...), dropped.
    pub ignored: u64,
    /// Times the board went away and the session brought it back.
    pub reconnects: u64,
}

/// The board's latest reports, updated by every message read.
#[derive(Debug, Clone, Default)]
pub(super) struct Latest {
    pub protocol: Option<(u8, u8)>,
    pub firmware: Option<(String, (u8, u8))>,
    pub analog: [Option<u16>; CHANNELS],
    pub ports: [Option<u8>; CHANNELS],
    pub last_string: Option<String>,
    pub last_error: Option<FirmataError>,
}

impl Latest {
    /// Takes in one message from the board.
    pub fn apply(&mut self, message: &Message, stats: &mut FirmataStats) {
        stats.messages += 1;
        match message {
            Message::ProtocolVersion { major, minor } => self.protocol = Some((*major, *minor)),
            Message::Firmware(fw) => {
                let name = String::from_utf8_lossy(&fw.name).into_owned();
                self.firmware = Some((name, (fw.major, fw.minor)));
            }
            Message::AnalogIo { pin, value } => {
                if let Some(slot) = self.analog.get_mut(usize::from(*pin)) {
                    *slot = Some(*value);
                }
            }
            Message::DigitalIo { port, pins } => {
                if let Some(slot) = self.ports.get_mut(usize::from(*port)) {
                    *slot = Some(*pins);
                }
            }
            Message::StringData(s) => {
                stats.strings += 1;
                self.last_string = Some(String::from_utf8_lossy(&s.text).into_owned());
            }
            Message::CapabilityResponse(_)
            | Message::AnalogMappingResponse(_)
            | Message::PinStateResponse { .. } => {}
            _ => stats.ignored += 1,
        }
    }
}
