//! `tether identify`: what the device says it is.
use super::device::DeviceArgs;
use super::firmata::{self, Protocol};
use anyhow::Result;
use tether_bridge::session::{Session, SessionConfig};
use tether_protocol::message::caps;

/// Print what the device says it is.
///
/// Opens the device, does the handshake and prints its Identity: firmware, MCU, clock, memories, the
/// largest frame it accepts and what it implements.
///
/// The handshake waits for the Identity a board sends after reset (an Uno resets when its port opens),
/// asks for it if none comes, and says what it received if the answer never comes (a wrong baud rate
/// shows as garbage bytes).
#[derive(Debug, clap::Args)]
pub struct Cmd {
    #[command(flatten)]
    device: DeviceArgs,
    /// The board's wire protocol: tether, or firmata (StandardFirmata; --port then runs at 57600
    /// baud unless --baud says otherwise, and the pins' modes are listed).
    #[arg(long, value_enum, default_value_t)]
    protocol: Protocol,
}

impl Cmd {
    /// Run it.
    pub fn run(self) -> Result<()> {
        if self.protocol == Protocol::Firmata {
            return firmata::identify(&self.device);
        }
        let link = self.device.open()?;
        let session = Session::open(link, SessionConfig::default()).map_err(firmata::hint)?;
        let i = session.info();
        let v = i.firmware_version;
        println!("device     {}", session.link().describe());
        println!("firmware   {} {}.{}.{}", i.firmware, v.major, v.minor, v.patch);
        println!("protocol   {}", i.protocol_version);
        println!("mcu        {:?} at {} Hz", i.mcu, i.clock_hz);
        println!("memory     flash {} B, RAM {} B, EEPROM {} B", i.flash_bytes, i.ram_bytes, i.eeprom_bytes);
        println!("max frame  {} B", i.max_frame);
        let names = [
            (caps::PIN_IO, "pin-io"),
            (caps::SERVO, "servo"),
            (caps::ROBOT, "robot"),
            (caps::LEARNER, "learner"),
            (caps::EEPROM_POLICY, "eeprom-policy"),
            (caps::REWARD_STATS, "reward-stats"),
        ];
        let has: Vec<&str> = names.iter().filter(|(bit, _)| i.has(*bit)).map(|(_, n)| *n).collect();
        println!("implements {} ({:#06x})", has.join(", "), i.capabilities);
        Ok(())
    }
}
