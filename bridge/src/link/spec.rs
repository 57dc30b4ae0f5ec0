//! Naming a device on the command line: a serial port, or an emulated board, its image and the world
//! wired to it.

use super::{EmulatedLink, Link, LinkError, LinkProfile, TtyLink};
use std::path::{Path, PathBuf};
use tether_emulator::board::McuKind;
use tether_emulator::world::{WIRED_WORLDS, wired_world};

/// The default baud rate: what tether's firmware uses on the ATmega328P (115200 nominal).
pub const DEFAULT_BAUD: u32 = 115_200;

/// A device to open.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum DeviceSpec {
    /// A serial port or pty.
    Port {
        /// Its path.
        path: PathBuf,
        /// Baud rate.
        baud: u32,
    },
    /// An emulated board in this process.
    Emulated {
        /// The MCU.
        mcu: McuKind,
        /// Its image (ELF or HEX for the ATmega328P, gplink HEX for the PIC16F877).
        image: PathBuf,
        /// The link it is reached through.
        profile: LinkProfile,
        /// Seed of the profile's dice, and of the world's noise.
        seed: u64,
        /// The robot world wired to its pins (`alice-x-maze`), if any.
        world: Option<String>,
    },
}

/// A `--device` string that does not name a device tether can open.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum SpecError {
    /// Not of the form `emulated:<mcu>:<image>`.
    #[error(
        "--device {0:?}: use emulated:atmega328p:<image.elf> or emulated:pic16f877:<image.hex> (or --port \
         /dev/ttyUSB0 for a real board)"
    )]
    Malformed(String),
    /// An MCU the emulator does not have.
    #[error("--device emulated:{0}: no emulator for that MCU; use atmega328p or pic16f877")]
    UnknownMcu(String),
    /// A world name no world answers to.
    #[error("--world {0}: no such world; the worlds are {worlds}", worlds = WIRED_WORLDS.join(", "))]
    UnknownWorld(String),
    /// A world asked for a serial port (a real robot has its own world).
    #[error("--world {0} wires a simulated robot to an emulated board; use it with --device emulated:...")]
    WorldNeedsEmulator(String),
}

impl DeviceSpec {
    /// Parses `emulated:<mcu>:<image>` (`atmega328p` or `pic16f877`), with no world.
    pub fn emulated(spec: &str, profile: LinkProfile, seed: u64) -> Result<Self, SpecError> {
        let rest = spec.strip_prefix("emulated:").ok_or_else(|| SpecError::Malformed(spec.to_owned()))?;
        let (mcu, image) = rest.split_once(':').ok_or_else(|| SpecError::Malformed(spec.to_owned()))?;
        if image.is_empty() {
            return Err(SpecError::Malformed(spec.to_owned()));
        }
        let mcu = match mcu {
            "atmega328p" => McuKind::Atmega328p,
            "pic16f877" => McuKind::Pic16f877,
            other => return Err(SpecError::UnknownMcu(other.to_owned())),
        };
        Ok(Self::Emulated { mcu, image: PathBuf::from(image), profile, seed, world: None })
    }

    /// The same device with the world called `name` wired to it (see
    /// [`WIRED_WORLDS`](tether_emulator::world::WIRED_WORLDS)).
    pub fn with_world(self, name: &str) -> Result<Self, SpecError> {
        match self {
            Self::Emulated { mcu, image, profile, seed, .. } => {
                if wired_world(name, mcu, seed).is_none() {
                    return Err(SpecError::UnknownWorld(name.to_owned()));
                }
                Ok(Self::Emulated { mcu, image, profile, seed, world: Some(name.to_owned()) })
            }
            Self::Port { .. } => Err(SpecError::WorldNeedsEmulator(name.to_owned())),
        }
    }

    /// Opens it.
    pub fn open(&self) -> Result<Box<dyn Link>, LinkError> {
        Ok(match self {
            Self::Port { path, baud } => Box::new(TtyLink::open(path, *baud)?),
            Self::Emulated { mcu, image, profile, seed, world } => {
                Box::new(emulated_link(*mcu, image, *profile, *seed, world.as_deref())?)
            }
        })
    }

    /// Opens an emulated device as its concrete link, so a runner can reach the rig and the world's
    /// metrics; `None` for a port.
    pub fn open_emulated(&self) -> Result<Option<EmulatedLink>, LinkError> {
        match self {
            Self::Port { .. } => Ok(None),
            Self::Emulated { mcu, image, profile, seed, world } => {
                Ok(Some(emulated_link(*mcu, image, *profile, *seed, world.as_deref())?))
            }
        }
    }
}

fn emulated_link(
    mcu: McuKind,
    image: &Path,
    profile: LinkProfile,
    seed: u64,
    world: Option<&str>,
) -> Result<EmulatedLink, LinkError> {
    let Some(name) = world else { return EmulatedLink::open(mcu, image, profile, seed) };
    let world = wired_world(name, mcu, seed).ok_or_else(|| LinkError::Setup {
        path: image.to_path_buf(),
        reason: SpecError::UnknownWorld(name.to_owned()).to_string(),
    })?;
    EmulatedLink::with_world(mcu, image, world, profile, seed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_emulated_specs_and_refuses_others() {
        let spec = DeviceSpec::emulated("emulated:atmega328p:fw/a.elf", LinkProfile::Ftdi, 3).unwrap();
        assert_eq!(
            spec,
            DeviceSpec::Emulated {
                mcu: McuKind::Atmega328p,
                image: "fw/a.elf".into(),
                profile: LinkProfile::Ftdi,
                seed: 3,
                world: None
            }
        );
        let pic = DeviceSpec::emulated("emulated:pic16f877:x.hex", LinkProfile::Uart, 0).unwrap();
        assert!(matches!(&pic, DeviceSpec::Emulated { mcu: McuKind::Pic16f877, .. }));
        assert!(matches!(
            pic.clone().with_world("alice-x-maze").unwrap(),
            DeviceSpec::Emulated { world: Some(w), .. } if w == "alice-x-maze"
        ));
        assert_eq!(pic.with_world("mars"), Err(SpecError::UnknownWorld("mars".into())));
        let port = DeviceSpec::Port { path: "/dev/ttyUSB0".into(), baud: DEFAULT_BAUD };
        assert!(matches!(port.with_world("alice-h-maze"), Err(SpecError::WorldNeedsEmulator(_))));
        assert_eq!(
            DeviceSpec::emulated("emulated:stm32:x.hex", LinkProfile::Uart, 0),
            Err(SpecError::UnknownMcu("stm32".into()))
        );
        for bad in ["atmega328p:x.elf", "emulated:atmega328p", "emulated:atmega328p:"] {
            assert!(matches!(DeviceSpec::emulated(bad, LinkProfile::Uart, 0), Err(SpecError::Malformed(_))), "{bad}");
        }
    }
}
