//! Parsers for `tether budget`'s pin and time arguments.
use tether_emulator::avr::peripherals::gpio::Port;
use tether_emulator::board::{Pin, PortName};
use tether_emulator::budget::runtime::StepMark;

/// A pin like `PB5` (case-insensitive): port B, C or D and a bit the ATmega328P has.
pub fn parse_pin(text: &str) -> Result<(Port, u8), String> {
    let upper = text.trim().to_ascii_uppercase();
    let bad = || format!("{text:?} is not an ATmega328P pin: write it like PB5 (PB0..7, PC0..6, PD0..7)");
    let rest = upper.strip_prefix('P').ok_or_else(bad)?;
    let mut chars = rest.chars();
    let port = match chars.next() {
        Some('B') => Port::B,
        Some('C') => Port::C,
        Some('D') => Port::D,
        _ => return Err(bad()),
    };
    let bit: u8 = chars.as_str().parse().map_err(|_| bad())?;
    if bit > 7 || port.mask() & (1 << bit) == 0 {
        return Err(bad());
    }
    Ok((port, bit))
}

/// A PIC16F877 pin like `RB4` (case-insensitive): RA0..5, RB0..7, RC0..7, RD0..7, RE0..2.
pub fn parse_pic_pin(text: &str) -> Result<Pin, String> {
    let upper = text.trim().to_ascii_uppercase();
    let bad = || format!("{text:?} is not a PIC16F877 pin: write it like RB4 (RA0..5, RB0..7, RC0..7, RD0..7, RE0..2)");
    let rest = upper.strip_prefix('R').ok_or_else(bad)?;
    let mut chars = rest.chars();
    let (port, bits) = match chars.next() {
        Some('A') => (PortName::A, 6),
        Some('B') => (PortName::B, 8),
        Some('C') => (PortName::C, 8),
        Some('D') => (PortName::D, 8),
        Some('E') => (PortName::E, 3),
        _ => return Err(bad()),
    };
    let bit: u8 = chars.as_str().parse().map_err(|_| bad())?;
    if bit >= bits {
        return Err(bad());
    }
    Ok(Pin::new(port, bit))
}

/// `pulse` or `toggle`.
pub fn parse_mark(text: &str) -> Result<StepMark, String> {
    match text.trim().to_ascii_lowercase().as_str() {
        "pulse" => Ok(StepMark::Pulse),
        "toggle" => Ok(StepMark::Toggle),
        _ => Err(format!("{text:?} is not a step mark: use pulse or toggle")),
    }
}

/// A control period: seconds or cycles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Period {
    /// Seconds of time.
    Seconds(f64),
    /// A number of CPU cycles.
    Cycles(u64),
}

impl Period {
    /// In cycles of a `clock_hz` clock.
    pub fn cycles(self, clock_hz: u64) -> u64 {
        match self {
            Period::Seconds(s) => (s * clock_hz as f64).round() as u64,
            Period::Cycles(c) => c,
        }
    }
}

impl std::str::FromStr for Period {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        let t = text.trim();
        let bad = || format!("{text:?} is not a period: write it like 200ms, 0.2s, 500us or 3200000cycles");
        if let Some(n) = t.strip_suffix("cycles") {
            let c: u64 = n.trim().parse().map_err(|_| bad())?;
            return if c == 0 { Err(bad()) } else { Ok(Period::Cycles(c)) };
        }
        let (number, scale) = if let Some(n) = t.strip_suffix("ms") {
            (n, 1e-3)
        } else if let Some(n) = t.strip_suffix("us") {
            (n, 1e-6)
        } else if let Some(n) = t.strip_suffix('s') {
            (n, 1.0)
        } else {
            return Err(bad());
        };
        let v: f64 = number.trim().parse().map_err(|_| bad())?;
        if !(v > 0.0 && v.is_finite()) {
            return Err(bad());
        }
        Ok(Period::Seconds(v * scale))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pins_parse_and_reject_what_the_chip_lacks() {
        assert_eq!(parse_pin("PB5"), Ok((Port::B, 5)));
        assert_eq!(parse_pin("pd7"), Ok((Port::D, 7)));
        assert!(parse_pin("PC7").is_err());
        assert!(parse_pin("PA0").is_err());
        assert!(parse_pin("PB8").is_err());
        assert!(parse_pin("13").is_err());
        assert_eq!(parse_pic_pin("rb4"), Ok(Pin::new(PortName::B, 4)));
        assert!(parse_pic_pin("RA6").is_err());
        assert!(parse_pic_pin("RE3").is_err());
        assert!(parse_pic_pin("PB4").is_err());
    }

    #[test]
    fn periods_parse_in_every_unit() {
        assert_eq!("200ms".parse::<Period>().unwrap().cycles(16_000_000), 3_200_000);
        assert_eq!("0.2s".parse::<Period>().unwrap().cycles(16_000_000), 3_200_000);
        assert_eq!("500us".parse::<Period>().unwrap().cycles(16_000_000), 8_000);
        assert_eq!("1000cycles".parse::<Period>().unwrap().cycles(16_000_000), 1000);
        for bad in ["200", "0ms", "-1s", "fast", "0cycles", "infs"] {
            assert!(bad.parse::<Period>().is_err(), "{bad}");
        }
    }
}
