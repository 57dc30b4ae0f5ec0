//! `--protocol firmata`: identify and monitor a board that runs StandardFirmata (or
//! io-server-firmata) through [`FirmataSession`], for the commands that also speak tether's own
//! protocol.
use super::device::DeviceArgs;
use anyhow::{Result, bail};
use std::io::{IsTerminal, Write};
use std::time::Duration;
use tether_bridge::firmata_session::{
    FIRMATA_BAUD, FirmataConfig, FirmataSession, ROUND_TRIP_BYTES,
};
use tether_bridge::link::{DEFAULT_BAUD, DeviceSpec, Link, byte_time};
use tether_bridge::session::SessionError;
use tether_protocol::firmata::PinMode;
use tether_protocol::firmata::constants::REPORT_VERSION;

/// Which wire protocol the board speaks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Protocol {
    /// tether's own (io-server, compact-q, ...).
    #[default]
    Tether,
    /// Firmata 2.x (StandardFirmata at 57600 baud, io-server-firmata).
    Firmata,
}

/// Modes `identify` lists pins by, with their names.
const MODES: [(PinMode, &str); 6] = [
    (PinMode::Output, "digital"),
    (PinMode::Analog, "analog"),
    (PinMode::Pwm, "pwm"),
    (PinMode::Servo, "servo"),
    (PinMode::InputPullup, "pullup"),
    (PinMode::I2c, "i2c"),
];
/// Pins in a Firmata digital port.
const PORT_PINS: usize = 8;

/// A failed tether handshake, with a hint when what came back starts with Firmata's version
/// report (an emulated or pty board at the right rate; a real port at 115200 shows garbage).
pub fn hint(e: SessionError) -> anyhow::Error {
    let firmata = matches!(&e, SessionError::NoIdentity { received, .. }
        if received.first() == Some(&REPORT_VERSION));
    if firmata {
        anyhow::Error::new(e).context("the board answers in Firmata: add --protocol firmata")
    } else {
        e.into()
    }
}

/// Opens the device and does the Firmata handshake. A --port left at tether's default baud
/// rate runs at Firmata's 57600 instead; any other --baud is used as given.
fn open(device: &DeviceArgs) -> Result<FirmataSession<Box<dyn Link>>> {
    let link = match (&device.port, &device.device) {
        (Some(path), None) if device.baud == DEFAULT_BAUD => DeviceSpec::Port {
            path: path.clone(),
            baud: FIRMATA_BAUD,
        }
        .open()?,
        _ => device.open()?,
    };
    Ok(FirmataSession::open(link, FirmataConfig::default())?)
}

/// `tether identify --protocol firmata`: the version reports and the pins' modes.
pub fn identify(device: &DeviceArgs) -> Result<()> {
    let mut s = open(device)?;
    let caps = s.capabilities()?;
    let i = s.info().clone();
    println!("device     {}", s.link().describe());
    println!(
        "firmware   {} {}.{}",
        i.firmware, i.firmware_version.0, i.firmware_version.1
    );
    println!("protocol   Firmata {}.{}", i.protocol.0, i.protocol.1);
    println!("pins       {}", caps.len());
    for (mode, name) in MODES {
        let pins: Vec<String> = (0..caps.len())
            .filter(|&p| caps.resolution(p, mode).is_some())
            .map(|p| p.to_string())
            .collect();
        if !pins.is_empty() {
            println!("{name:<10} {}", pins.join(" "));
        }
    }
    let st = s.stats();
    println!(
        "link       {} bytes read, {} malformed messages dropped",
        st.bytes_read, st.malformed
    );
    Ok(())
}

/// `tether monitor --protocol firmata`: every analog channel and digital port, from the board's
/// reports, every `interval_ms` (0 `count`: until interrupted).
pub fn monitor(device: &DeviceArgs, interval_ms: u64, count: u64) -> Result<()> {
    let mut s = open(device)?;
    let map = s.analog_mapping()?;
    let channels: Vec<u8> = map.channels.iter().flatten().copied().collect();
    let ports = map.channels.len().div_ceil(PORT_PINS);
    for &c in &channels {
        s.report_analog(c, true)?;
    }
    for port in 0..ports {
        s.report_digital(u8::try_from(port)?, true)?;
    }
    let in_place = std::io::stdout().is_terminal();
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "{} (Firmata) on {}",
        s.info().firmware,
        s.link().describe()
    )?;
    let start = s.link().now();
    let mut n = 0u64;
    while count == 0 || n < count {
        s.poll(Duration::from_millis(interval_ms))?;
        let analog: Vec<String> = channels
            .iter()
            .map(|&c| match s.latest_analog(c) {
                Some(v) => format!("A{c} {v}"),
                None => format!("A{c} -"),
            })
            .collect();
        let digital: Vec<String> = (0..ports)
            .map(
                |p| match u8::try_from(p).ok().and_then(|p| s.latest_port(p)) {
                    Some(bits) => format!("{bits:08b}"),
                    None => "--------".to_owned(),
                },
            )
            .collect();
        let line = format!(
            "t {:>9.3} s  analog [{}]  ports [{}]  malformed {}",
            s.link().now().saturating_sub(start).as_secs_f64(),
            analog.join(", "),
            digital.join(" "),
            s.stats().malformed,
        );
        if in_place {
            write!(out, "\r\x1b[K{line}")?;
        } else {
            writeln!(out, "{line}")?;
        }
        out.flush()?;
        n += 1;
    }
    if in_place {
        writeln!(out)?;
    }
    Ok(())
}

/// `tether ping --protocol firmata`: Firmata has no ping, so each round trip is a protocol
/// version query and its answer (1 byte out, 3 back), next to those 4 bytes' time on the wire.
pub fn ping(device: &DeviceArgs, count: u32) -> Result<()> {
    let mut s = open(device)?;
    let mut rtts = Vec::with_capacity(count as usize);
    let mut failed = 0u32;
    for _ in 0..count {
        match s.round_trip() {
            Ok(rtt) => rtts.push(rtt),
            Err(e) => {
                failed += 1;
                eprintln!("tether: {e}");
            }
        }
    }
    if rtts.is_empty() {
        bail!("no version query of {count} was answered");
    }
    rtts.sort();
    let last = rtts.len() - 1;
    let pick = |q: f64| rtts[(last as f64 * q).round() as usize];
    let baud = s.link().baud().unwrap_or(FIRMATA_BAUD);
    let wire = byte_time(f64::from(baud)) * ROUND_TRIP_BYTES as u32;
    let clock = if device.device.is_some() {
        "emulated time"
    } else {
        "wall time"
    };
    println!(
        "{} version queries to {} ({clock}), {failed} failed (Firmata has no ping)",
        rtts.len(),
        s.link().describe()
    );
    println!(
        "round trip  min {}  median {}  p99 {}  max {}",
        ms(rtts[0]),
        ms(pick(0.5)),
        ms(pick(0.99)),
        ms(rtts[last])
    );
    println!(
        "wire limit  {}: F9 out, F9 major minor back, at {baud} baud, 10 bit-times a byte",
        ms(wire)
    );
    let st = s.stats();
    println!(
        "session     {} malformed messages dropped, {} bytes skipped",
        st.malformed, st.skipped
    );
    Ok(())
}

fn ms(d: Duration) -> String {
    format!("{:.3} ms", d.as_secs_f64() * 1e3)
}
