//! tether-bridge: the host side of tether. A [`link::Link`] moves bytes to and from a device (a real
//! serial port, a pseudo-terminal, or an emulated board in this process); a [`session::Session`]
//! speaks tether's protocol over any link (handshake, seq-matched requests, timeouts, retries,
//! reconnection), so everything above it is the same for real and emulated devices.
#![deny(missing_docs)]

pub mod experiment;
pub mod firmata_session;
pub mod learn;
pub mod link;
pub mod onboard;
pub mod reward;
pub mod session;
