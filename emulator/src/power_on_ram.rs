//! What a board's data RAM holds at power-on.
//!
//! On silicon it is undefined: the PIC16F877's general-purpose registers are "unknown" after a
//! power-on reset (datasheet Table 2-1, "x"), the ATmega328P's SRAM likewise. The emulator clears it
//! by default, so runs are deterministic and match gpsim / simavr, but firmware that reads a variable
//! its start-up code never set then works only in the emulator (sdcc's pic14 start-up copies the
//! initialised variables and clears nothing else). [`PowerOnRam`] lets a test or `tether emulate
//! --ram-fill` fill RAM with a value or a seeded pattern after a reset, before the first instruction,
//! and so find those reads.

use std::str::FromStr;

use crate::rng::Rng;

/// The contents of data RAM at power-on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PowerOnRam {
    /// Every byte 0 (the emulator's default).
    #[default]
    Zero,
    /// Every byte this value.
    Fill(u8),
    /// Bytes from [`Rng`] seeded with this value (one `next_u64` per 8 bytes, little-endian).
    Seeded(u64),
}

/// Why a `--ram-fill` value did not parse.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PowerOnRamError {
    /// Neither `zero`, a byte (`0xA5`, `165`) nor `seed:N`.
    #[error("RAM fill {0:?}: want zero, a byte (0xA5 or 165) or seed:N")]
    Syntax(String),
}

impl PowerOnRam {
    /// Writes the pattern over `ram`.
    pub fn apply(self, ram: &mut [u8]) {
        match self {
            Self::Zero => ram.fill(0),
            Self::Fill(v) => ram.fill(v),
            Self::Seeded(seed) => {
                let mut rng = Rng::new(seed);
                for chunk in ram.chunks_mut(std::mem::size_of::<u64>()) {
                    let bytes = rng.next_u64().to_le_bytes();
                    chunk.copy_from_slice(&bytes[..chunk.len()]);
                }
            }
        }
    }
}

/// A byte in decimal or `0x` hexadecimal.
fn parse_number(s: &str) -> Option<u64> {
    match s.strip_prefix("0x").or_else(|| s.strip_prefix("0X")) {
        Some(hex) => u64::from_str_radix(hex, 16).ok(),
        None => s.parse().ok(),
    }
}

impl FromStr for PowerOnRam {
    type Err = PowerOnRamError;

    /// `zero`, a byte (`0xFF`, `165`) or `seed:N` (N decimal or `0x` hex).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || PowerOnRamError::Syntax(s.to_owned());
        if s == "zero" {
            return Ok(Self::Zero);
        }
        if let Some(seed) = s.strip_prefix("seed:") {
            return parse_number(seed).map(Self::Seeded).ok_or_else(bad);
        }
        parse_number(s)
            .and_then(|v| u8::try_from(v).ok())
            .map(Self::Fill)
            .ok_or_else(bad)
    }
}

impl std::fmt::Display for PowerOnRam {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Zero => write!(f, "zero"),
            Self::Fill(v) => write!(f, "{v:#04x}"),
            Self::Seeded(seed) => write!(f, "seed:{seed}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_prints_every_form() {
        for (text, want) in [
            ("zero", PowerOnRam::Zero),
            ("0xA5", PowerOnRam::Fill(0xA5)),
            ("255", PowerOnRam::Fill(0xFF)),
            ("seed:7", PowerOnRam::Seeded(7)),
            ("seed:0x10", PowerOnRam::Seeded(16)),
        ] {
            let got: PowerOnRam = text.parse().expect("parses");
            assert_eq!(got, want, "{text}");
            assert_eq!(got.to_string().parse::<PowerOnRam>(), Ok(want));
        }
        for bad in ["", "256", "0x100", "seed:", "seed:x", "ones"] {
            assert!(bad.parse::<PowerOnRam>().is_err(), "{bad:?}");
        }
    }

    #[test]
    fn seeded_patterns_differ_by_seed_and_cover_odd_lengths() {
        let mut a = [0u8; 13];
        let mut b = [0u8; 13];
        PowerOnRam::Seeded(1).apply(&mut a);
        PowerOnRam::Seeded(2).apply(&mut b);
        assert_ne!(a, b);
        let mut again = [0u8; 13];
        PowerOnRam::Seeded(1).apply(&mut again);
        assert_eq!(a, again, "the same seed gives the same RAM");
        assert!(a.iter().any(|&v| v != 0) && a[8..].iter().any(|&v| v != 0));
        PowerOnRam::Fill(0xA5).apply(&mut a);
        assert!(a.iter().all(|&v| v == 0xA5));
        PowerOnRam::Zero.apply(&mut a);
        assert!(a.iter().all(|&v| v == 0));
    }
}
