//! Links: byte pipes to a device, all behind one [`Link`] trait.
//!
//! * [`TtyLink`]: a serial port (`/dev/ttyUSB0`, `/dev/ttyACM0`, `/dev/rfcomm0`) or a pseudo-terminal
//!   (`tether emulate --pty`), opened the same way, so tests run the real serial code path.
//! * [`EmulatedLink`]: an emulated ATmega328P or PIC16F877 in this process, bare or wired to a robot
//!   world (`--world alice-x-maze`). Its clock is the board's cycle counter,
//!   which advances only while the host waits on the link, so runs are deterministic and much faster
//!   than real time. A [`LinkProfile`] gives it the timing of a physical link (USB-CDC, FTDI, HC-05).
//! * [`FaultyLink`]: wraps any link and drops, corrupts, duplicates and delays bytes, cuts frames and
//!   unplugs the device, from a seeded PRNG.

mod board_image;
mod emulated;
mod error;
mod fault;
mod holders;
mod profile;
mod reconnect;
pub mod rng;
mod spec;
mod tty;
mod usb_ids;

pub use board_image::{check_image_for, image_mcu, load_avr, load_board, load_pic};
pub use emulated::EmulatedLink;
pub use error::LinkError;
pub use fault::{FaultConfig, FaultCounts, FaultyLink, Unplug};
pub use holders::port_holders;
pub use profile::{LinkProfile, UnknownProfile};
pub use reconnect::{Backoff, Reconnect};
pub use spec::{DEFAULT_BAUD, DeviceSpec, SpecError};
pub use tty::{BY_ID_DIR, TtyLink, by_id_path};
pub use usb_ids::likely_board;

use std::time::Duration;

/// A byte pipe to a device, with its own clock.
///
/// The clock is what timeouts are measured on: the wall clock for a real port, the emulated board's
/// cycles for an emulated one (whose time passes only inside [`Link::read`] and [`Link::pause`]).
pub trait Link: Send {
    /// Reads what has arrived, up to `buf.len()` bytes, waiting at most `timeout` (on the link's
    /// clock) for the first. `Ok(0)` means nothing came in time. [`LinkError::Gone`] means the device
    /// went away (EOF, EIO, hang-up).
    fn read(&mut self, buf: &mut [u8], timeout: Duration) -> Result<usize, LinkError>;
    /// Sends all of `bytes`.
    fn write(&mut self, bytes: &[u8]) -> Result<(), LinkError>;
    /// The link's clock: time since it was first opened.
    fn now(&self) -> Duration;
    /// Lets `duration` pass on the link's clock without reading (the backoff between reconnection
    /// attempts). Bytes arriving meanwhile are kept.
    fn pause(&mut self, duration: Duration);
    /// Drops every byte received and not yet read (stale bytes from before a handshake).
    fn discard_input(&mut self) -> Result<(), LinkError>;
    /// Tries once to open the same device again after it went away.
    fn reopen(&mut self) -> Result<(), LinkError>;
    /// What the link is, for messages: a path or `emulated:atmega328p:<image>`.
    fn describe(&self) -> String;
    /// The wire's baud rate where there is one (a pty has none).
    fn baud(&self) -> Option<u32>;
    /// The link as `Any`, for a runner that knows the concrete link (an emulated board's world); `None`
    /// for links with nothing to reach inside.
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        None
    }
}

impl<L: Link + ?Sized> Link for Box<L> {
    fn read(&mut self, buf: &mut [u8], timeout: Duration) -> Result<usize, LinkError> {
        (**self).read(buf, timeout)
    }
    fn write(&mut self, bytes: &[u8]) -> Result<(), LinkError> {
        (**self).write(bytes)
    }
    fn now(&self) -> Duration {
        (**self).now()
    }
    fn pause(&mut self, duration: Duration) {
        (**self).pause(duration)
    }
    fn discard_input(&mut self) -> Result<(), LinkError> {
        (**self).discard_input()
    }
    fn reopen(&mut self) -> Result<(), LinkError> {
        (**self).reopen()
    }
    fn describe(&self) -> String {
        (**self).describe()
    }
    fn baud(&self) -> Option<u32> {
        (**self).baud()
    }
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        (**self).as_any_mut()
    }
}

/// Time one byte takes on an 8N1 wire (start bit, 8 data bits, stop bit: 10 bit-times).
pub fn byte_time(baud: f64) -> Duration {
    const BITS_PER_BYTE_8N1: f64 = 10.0;
    if baud > 0.0 { Duration::from_secs_f64(BITS_PER_BYTE_8N1 / baud) } else { Duration::ZERO }
}
