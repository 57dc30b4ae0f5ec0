//! CCP1 / CCP2 in PWM mode (datasheet section 8.3): CCPxCON<3:2> = 11. The period is TMR2's:
//! "(PR2 + 1) * 4 * TOSC * (TMR2 prescale value)"; at each TMR2 reset "the CCPx pin is set (exception:
//! if PWM duty cycle = 0%, the CCPx pin will not be set)" and "the PWM duty cycle is latched from
//! CCPRxL into CCPRxH"; the pin is cleared when the 10-bit duty, "(CCPRxL:CCPxCON<5:4>) * TOSC * (TMR2
//! prescale value)", has elapsed, and never if the duty is at least the period. The pin is RC2 (CCP1)
//! or RC1 (CCP2) and shows only while its TRISC bit is 0. Edges are stamped in instruction cycles: a
//! duty that is not a whole number of them falls at the cycle it falls within.
//!
//! Compare mode (8.2): when TMR1 matches CCPRxH:CCPRxL, CCPxIF is set and the pin is driven high
//! (mode 1000), low (1001), left alone (1010), or TMR1 is reset by the special event trigger (1011; CCP2's
//! also starts an A/D conversion when the converter is on).
//!
//! Capture mode (8.1): "CCPR1H:CCPR1L captures the 16-bit value of the TMR1 register when an event
//! occurs on pin RC2/CCP1. An event is defined as: every falling edge, every rising edge, every 4th
//! rising edge, every 16th rising edge" (modes 0100..0111), and "when a capture is made, the interrupt
//! request flag bit CCP1IF is set"; a second capture before CCPR1 is read overwrites the first. The pin
//! is sampled as the port reads it, so with TRISC set to output a port write is an edge too ("a write to
//! the port can cause a capture condition", 8.1.1). The prescaler is modelled as the 4-bit edge counter
//! it is: cleared "whenever the CCP module is turned off, or the CCP module is not in Capture mode" and
//! by any reset, not cleared when one prescaler setting is switched to another (8.1.4: "the first
//! capture may be from a non-zero prescaler"); every 4th edge is a carry out of its bit 1, every 16th a
//! carry out of bit 3.

/// CCPxCON bits (register 8-1).
pub mod ccpcon {
    /// Mode select, 4 bits.
    pub const MODE_MASK: u8 = 0x0F;
    /// Mode bits 3:2 set: PWM.
    pub const PWM: u8 = 0x0C;
    /// The duty cycle's 2 low bits, at 5:4.
    pub const DC_LOW_SHIFT: u8 = 4;
    /// Bits that exist.
    pub const IMPLEMENTED: u8 = 0x3F;
}

/// One CCP module.
#[derive(Debug, Clone, Default)]
pub struct Ccp {
    /// CCPxCON.
    pub con: u8,
    /// CCPRxL (the duty cycle's 8 high bits in PWM mode).
    pub ccprl: u8,
    /// CCPRxH (the latched duty in PWM mode; read-only there).
    pub ccprh: u8,
    /// The capture prescaler's edge counter (4 bits).
    pub prescaler: u8,
    /// The cycle of the last compare match: the next one comes after it, even when another event of
    /// the same cycle reschedules the matches before this one's is served.
    pub last_match: Option<u64>,
}

/// Capture on every falling edge.
pub const CAPTURE_FALLING: u8 = 0b0100;
/// Capture on every rising edge.
pub const CAPTURE_RISING: u8 = 0b0101;
/// Capture on every 4th rising edge.
pub const CAPTURE_RISING_4: u8 = 0b0110;
/// Capture on every 16th rising edge.
pub const CAPTURE_RISING_16: u8 = 0b0111;
/// The capture prescaler's counter is 4 bits wide.
const PRESCALER_MASK: u8 = 0x0F;
/// The counter's bits below the carry that makes every 4th edge a capture.
const EVERY_4TH: u8 = 0x03;

impl Ccp {
    /// In PWM mode.
    pub fn pwm(&self) -> bool {
        self.con & ccpcon::PWM == ccpcon::PWM
    }

    /// The compare mode (0b1000 set the pin on match, 0b1001 clear it, 0b1010 flag only, 0b1011 special
    /// event trigger), if in one.
    pub fn compare_mode(&self) -> Option<u8> {
        let m = self.con & ccpcon::MODE_MASK;
        (0b1000..=0b1011).contains(&m).then_some(m)
    }

    /// The capture mode ([`CAPTURE_FALLING`] .. [`CAPTURE_RISING_16`]), if in one.
    pub fn capture_mode(&self) -> Option<u8> {
        let m = self.con & ccpcon::MODE_MASK;
        (CAPTURE_FALLING..=CAPTURE_RISING_16).contains(&m).then_some(m)
    }

    /// CCPxCON was written: leaving capture mode (or turning the module off) clears the prescaler.
    pub fn mode_written(&mut self) {
        if self.capture_mode().is_none() {
            self.prescaler = 0;
        }
    }

    /// An edge of the module's pin (`rising` or falling): whether it makes a capture, counting it in
    /// the prescaler when the mode counts rising edges.
    pub fn capture_edge(&mut self, rising: bool) -> bool {
        match self.capture_mode() {
            Some(CAPTURE_FALLING) => !rising,
            Some(CAPTURE_RISING) => rising,
            Some(mode) if rising => {
                self.prescaler = (self.prescaler + 1) & PRESCALER_MASK;
                if mode == CAPTURE_RISING_4 { self.prescaler & EVERY_4TH == 0 } else { self.prescaler == 0 }
            }
            _ => false,
        }
    }

    /// A capture: CCPRxH:CCPRxL take TMR1's count.
    pub fn capture(&mut self, tmr1: u16) {
        [self.ccprl, self.ccprh] = tmr1.to_le_bytes();
    }

    /// CCPRxH:CCPRxL.
    pub fn ccpr(&self) -> u16 {
        u16::from_le_bytes([self.ccprl, self.ccprh])
    }

    /// The first cycle the next compare match may fall on, rescheduling at `now`: `now`, or the cycle
    /// after the last match when that was `now` (a match fires once a count, not again at once).
    pub fn match_after(&self, now: u64) -> u64 {
        match self.last_match {
            Some(last) if last >= now => last + 1,
            _ => now,
        }
    }

    /// The CCP drives its pin (PWM, or compare with a pin action).
    pub fn drives_pin(&self) -> bool {
        self.pwm() || matches!(self.compare_mode(), Some(0b1000 | 0b1001))
    }

    /// A TMR2 period starts (TMR2 reset) with `prescale` and `period` instruction cycles: latch the
    /// duty; returns the pin level now and, if it falls inside the period, the cycles after which it
    /// falls.
    pub fn period_start(&mut self, prescale: u64, period: u64) -> (bool, Option<u64>) {
        self.ccprh = self.ccprl;
        let duty10 = (u64::from(self.ccprl) << 2) | u64::from((self.con >> ccpcon::DC_LOW_SHIFT) & 3);
        // duty10 TOSC * prescale, 4 TOSC an instruction cycle.
        let duty = duty10 * prescale / 4;
        if duty10 == 0 {
            return (false, None);
        }
        (true, (duty < period).then_some(duty))
    }
}
