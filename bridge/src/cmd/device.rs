//! The options every command that talks to a device shares: which device, and how.
use anyhow::{Result, bail};
use std::path::PathBuf;
use tether_bridge::link::{DEFAULT_BAUD, DeviceSpec, Link, LinkProfile};

/// Which device to talk to: a real board on a serial port, or an emulated one.
#[derive(Debug, clap::Args)]
pub struct DeviceArgs {
    /// A serial port (/dev/ttyUSB0, /dev/ttyACM0, /dev/rfcomm0, a /dev/serial/by-id/... name) or the pty
    /// that `tether emulate --pty` printed.
    #[arg(long, value_name = "PATH", conflicts_with = "device")]
    pub port: Option<PathBuf>,
    /// An emulated board in this process: emulated:atmega328p:<image.elf> or
    /// emulated:pic16f877:<image.hex>. Its time runs only while tether waits for it, so it is faster
    /// than real time and every run is the same.
    #[arg(long, value_name = "emulated:MCU:IMAGE")]
    pub device: Option<String>,
    /// Baud rate of --port (ignored by ptys).
    #[arg(long, default_value_t = DEFAULT_BAUD)]
    pub baud: u32,
    /// With --device: the physical link to imitate: uart (the bare wire), usb-cdc (an Uno's USB port,
    /// ~4 ms round trips), ftdi (16 ms latency timer), hc05 (Bluetooth, 100-150 ms, rare byte loss).
    #[arg(long, default_value = "uart", value_name = "PROFILE")]
    pub profile: LinkProfile,
    /// With --device: seed of the link profile's jitter and loss, and of the world's noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// With --device: a simulated robot wired to the board's pins, which moves as the firmware drives
    /// it: alice-x-maze or alice-h-maze (Alice's motors on port B bits 0..3, her IR sensors on ADC
    /// channels 0..3, compact-q's pin map).
    #[arg(long, value_name = "WORLD", requires = "device")]
    pub world: Option<String>,
}

impl DeviceArgs {
    /// Opens the device named.
    pub fn open(&self) -> Result<Box<dyn Link>> {
        let spec = match (&self.port, &self.device) {
            (Some(path), None) => DeviceSpec::Port { path: path.clone(), baud: self.baud },
            (None, Some(device)) => {
                let spec = DeviceSpec::emulated(device, self.profile, self.seed)?;
                match &self.world {
                    Some(world) => spec.with_world(world)?,
                    None => spec,
                }
            }
            _ => bail!("name a device: --port /dev/ttyUSB0 (`tether ports` lists them) or --device emulated:atmega328p:<image>"),
        };
        Ok(spec.open()?)
    }
}
