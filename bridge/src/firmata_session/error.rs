//! What a Firmata session call can fail with.

use crate::link::LinkError;
use std::time::Duration;
use tether_protocol::firmata::EncodeError;

/// Why a Firmata session could not be opened or a call not completed. Malformed bytes from the
/// board are never an error here: they are counted in
/// [`FirmataStats`](super::FirmataStats) and dropped.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FirmataSessionError {
    /// The link failed in a way reopening cannot mend (or reconnecting is off).
    #[error(transparent)]
    Link(#[from] LinkError),
    /// The handshake got no firmware report (and protocol version) in time: wrong port, wrong
    /// baud rate (StandardFirmata speaks 57600), or a board that does not run Firmata.
    #[error(
        "no Firmata version report from {link} in {waited:?} ({asked} queries sent, {malformed} \
         malformed messages): {}",
        describe_received(received)
    )]
    NoHandshake {
        /// The link.
        link: String,
        /// How long the handshake waited.
        waited: Duration,
        /// Rounds of version / firmware queries sent.
        asked: u32,
        /// The first bytes received (at most 32).
        received: Vec<u8>,
        /// Codec errors among them.
        malformed: u64,
    },
    /// No answer to a query (or no report a read waits for) within the timeout, every attempt.
    #[error("no answer to {request} after {attempts} attempts of {timeout:?} each")]
    Timeout {
        /// What was asked.
        request: &'static str,
        /// Attempts made.
        attempts: u32,
        /// The per-attempt timeout.
        timeout: Duration,
    },
    /// The board went away and did not come back within the reconnect time.
    #[error("{link} went away and did not come back within {waited:?}: check the cable and the port")]
    Gone {
        /// The link.
        link: String,
        /// How long reconnecting tried.
        waited: Duration,
    },
    /// An argument that the Firmata wire cannot carry (a pin above 127, a channel or port above
    /// 15, a value above 16383 in a 14-bit field); nothing was sent.
    #[error("cannot send {request}: {source}")]
    Encode {
        /// The call.
        request: &'static str,
        /// What the encoder refused.
        source: EncodeError,
    },
}

fn describe_received(bytes: &[u8]) -> String {
    if bytes.is_empty() {
        return "nothing was received: check the port, the cable, --baud 57600 and that the board \
                runs StandardFirmata"
            .to_owned();
    }
    let hex: Vec<String> = bytes.iter().map(|b| format!("{b:02x}")).collect();
    format!(
        "received {}: a wrong baud rate, or firmware that does not speak Firmata",
        hex.join(" ")
    )
}
