//! `tether monitor`: live sensor readings and encoder counts.
use super::device::DeviceArgs;
use super::firmata::{self, Protocol};
use anyhow::Result;
use std::io::{IsTerminal, Write};
use std::time::Duration;
use tether_bridge::link::Link;
use tether_bridge::session::{Session, SessionConfig};

/// Show the robot's sensors and encoder counts live, refreshed in place.
///
/// Sends Observe every --interval-ms and prints the device's clock, the raw sensor readings in the
/// firmware's order, the encoder counts and the round trip; on a terminal the line is rewritten in place,
/// otherwise one line per reading. Over --device the interval is emulated time.
#[derive(Debug, clap::Args)]
pub struct Cmd {
    #[command(flatten)]
    device: DeviceArgs,
    /// Time between readings, in milliseconds.
    #[arg(long, default_value_t = 100)]
    interval_ms: u64,
    /// Stop after this many readings (0: until interrupted).
    #[arg(long, default_value_t = 0)]
    count: u64,
    /// The board's wire protocol: tether, or firmata (StandardFirmata; --port then runs at 57600
    /// baud unless --baud says otherwise): every analog channel and digital port from the
    /// board's reports instead of Observe.
    #[arg(long, value_enum, default_value_t)]
    protocol: Protocol,
}

impl Cmd {
    /// Run it.
    pub fn run(self) -> Result<()> {
        if self.protocol == Protocol::Firmata {
            return firmata::monitor(&self.device, self.interval_ms, self.count);
        }
        let link = self.device.open()?;
        let mut session = Session::open(link, SessionConfig::default()).map_err(firmata::hint)?;
        let in_place = std::io::stdout().is_terminal();
        let mut out = std::io::stdout().lock();
        writeln!(out, "{} on {}", session.info().firmware, session.link().describe())?;
        let mut n = 0u64;
        while self.count == 0 || n < self.count {
            let before = session.link().now();
            match session.observe() {
                Ok(obs) => {
                    let rtt = session.link().now().saturating_sub(before);
                    let line = format!(
                        "t {:>9.3} s  sensors {:?}  encoders {:?}  rtt {:.1} ms  errors {}",
                        f64::from(obs.millis) / 1e3,
                        obs.sensors,
                        obs.encoders,
                        rtt.as_secs_f64() * 1e3,
                        session.stats().crc_errors + session.stats().framing_errors,
                    );
                    if in_place {
                        write!(out, "\r\x1b[K{line}")?;
                    } else {
                        writeln!(out, "{line}")?;
                    }
                    out.flush()?;
                }
                Err(e) => eprintln!("\ntether: {e}"),
            }
            n += 1;
            session.link_mut().pause(Duration::from_millis(self.interval_ms));
        }
        if in_place {
            writeln!(out)?;
        }
        Ok(())
    }
}
