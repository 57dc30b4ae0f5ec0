//! `tether ping`: round trips to the device next to the wire's physical limit.
use super::device::DeviceArgs;
use super::firmata::{self, Protocol};
use anyhow::{Result, bail};
use std::time::Duration;
use tether_bridge::link::byte_time;
use tether_bridge::session::{Session, SessionConfig};
use tether_protocol::{Body, Envelope, MAX_FRAME, encode};

/// Measure round trips to the device next to the wire's physical limit.
///
/// Pings the device --count times and prints the round trip's min / median / p99 next to the time the Ping
/// and Pong frames take at the link's baud, 10 bit-times a byte (8N1). The gap between the two is what the
/// firmware, the USB chip, Bluetooth or the OS adds.
///
/// Over --device the times are emulated time (deterministic for a --seed); over --port, wall time.
#[derive(Debug, clap::Args)]
pub struct Cmd {
    #[command(flatten)]
    device: DeviceArgs,
    /// How many pings.
    #[arg(long, default_value_t = 100)]
    count: u32,
    /// The board's wire protocol: tether, or firmata (no ping in Firmata: each round trip is a
    /// protocol version query; --port then runs at 57600 baud unless --baud says otherwise).
    #[arg(long, value_enum, default_value_t)]
    protocol: Protocol,
}

impl Cmd {
    /// Run it.
    pub fn run(self) -> Result<()> {
        if self.count == 0 {
            bail!("--count must be at least 1");
        }
        if self.protocol == Protocol::Firmata {
            return firmata::ping(&self.device, self.count);
        }
        let link = self.device.open()?;
        let mut session = Session::open(link, SessionConfig::default()).map_err(firmata::hint)?;
        let mut rtts = Vec::with_capacity(self.count as usize);
        let mut failed = 0u32;
        let mut frames = (0usize, 0usize);
        for _ in 0..self.count {
            match session.ping() {
                Ok(pong) => {
                    rtts.push(pong.round_trip);
                    frames = ping_frames(session.link().now(), pong.device_time_us);
                }
                Err(e) => {
                    failed += 1;
                    eprintln!("tether: {e}");
                }
            }
        }
        if rtts.is_empty() {
            bail!("no ping of {} was answered", self.count);
        }
        rtts.sort();
        let pick = |q: f64| rtts[((rtts.len() - 1) as f64 * q).round() as usize];
        let (baud, note) = match session.link().baud() {
            Some(b) => (b, ""),
            None => (self.device.baud.max(1), " (a pty has no wire: the limit is for --baud)"),
        };
        let wire = byte_time(f64::from(baud)) * (frames.0 + frames.1) as u32;
        let clock = if self.device.device.is_some() { "emulated time" } else { "wall time" };
        println!("{} pings to {} ({clock}), {failed} failed", rtts.len(), session.link().describe());
        println!(
            "round trip  min {}  median {}  p99 {}  max {}",
            ms(rtts[0]),
            ms(pick(0.5)),
            ms(pick(0.99)),
            ms(rtts[rtts.len() - 1])
        );
        println!(
            "wire limit  {}: {}-byte Ping + {}-byte Pong at {baud} baud, 10 bit-times a byte{note}",
            ms(wire),
            frames.0,
            frames.1
        );
        if !wire.is_zero() {
            println!("median      {:.2} x the wire limit", pick(0.5).as_secs_f64() / wire.as_secs_f64());
        }
        let st = session.stats();
        println!(
            "session     {} retries, {} timeouts, {} CRC / {} framing errors, {} late replies",
            st.retries, st.requests_timed_out, st.crc_errors, st.framing_errors, st.late_replies
        );
        Ok(())
    }
}

/// Lengths of the last Ping and Pong frames, the delimiters included (varints make them vary).
fn ping_frames(now: Duration, device_time_us: u32) -> (usize, usize) {
    let host_time_us = (now.as_micros() & u128::from(u32::MAX)) as u32;
    let len = |body| {
        let mut out = [0u8; MAX_FRAME];
        encode(&Envelope { seq: 1, body }, &mut out).unwrap_or(0)
    };
    (len(Body::Ping { host_time_us }), len(Body::Pong { host_time_us, device_time_us }))
}

fn ms(d: Duration) -> String {
    format!("{:.3} ms", d.as_secs_f64() * 1e3)
}
