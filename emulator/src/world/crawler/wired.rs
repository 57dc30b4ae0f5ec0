//! The crawler behind an emulated ATmega328P ([`WiredWorld`]): the servo commands are the widths of the
//! pulses on PB1 and PB2, measured from the cycles of their edges; the encoder drives PD2 (A) and PD3
//! (B) in quadrature; the LEDs are read from PD7 and PB0.

use super::body::{Arm, Body};
use super::encoder::{Quadrature, counts_of, quarter_of};
use super::surface::Conditions;
use super::task::{
    ENCODER_A_PIN, ENCODER_B_PIN, GREEN_LED_PIN, LEFT_SERVO_PIN, RED_LED_PIN, RIGHT_SERVO_PIN, SERVO_PULSE_RANGE_US,
    angle_of_pulse,
};
use crate::EmuError;
use crate::board::{Board, PinEdge};
use crate::rng::Rng;
use crate::world::env::EnvError;
use crate::world::rig::WiredWorld;
use std::any::Any;

/// Emulated seconds between two ticks: short enough that the encoder, one quarter step a tick, keeps
/// up with the fastest glide (about 10,000 quarter steps a second).
pub const TICK_S: f64 = 50e-6;
/// Physics step, s.
pub const PHYSICS_DT_S: f64 = 1e-3;
/// Stream of the world's generator the footing draws from.
const FOOTING_STREAM: u64 = 0xC4A1;

/// The Qbert crawler wired to the qbert pin map.
#[derive(Debug, Clone)]
pub struct CrawlerWorld {
    body: Body,
    encoder: Quadrature,
    /// Emulated time the physics has reached, s.
    physics_s: f64,
    /// Cycle of the last rising edge of each servo pin.
    rise: [Option<u64>; 2],
    /// Width of the last good pulse on each servo pin, us.
    last_pulse_us: [Option<f64>; 2],
    /// Pulses outside the servo range (not commands; counted and dropped).
    bad_pulses: u64,
    red: bool,
    green: bool,
    /// Quarter steps the encoder fell behind the wheel at most.
    max_lag: i64,
}

impl CrawlerWorld {
    /// The crawler in `conditions`; `seed` drives the footing of each stroke.
    pub fn new(conditions: Conditions, seed: u64) -> Result<Self, EnvError> {
        if let Some(reason) = conditions.invalid() {
            return Err(EnvError::BadConfig { env: "qbert-crawler", reason });
        }
        Ok(Self {
            body: Body::new(conditions, Rng::new(seed).fork(FOOTING_STREAM)),
            encoder: Quadrature::default(),
            physics_s: 0.0,
            rise: [None; 2],
            last_pulse_us: [None; 2],
            bad_pulses: 0,
            red: false,
            green: false,
            max_lag: 0,
        })
    }

    /// The body (distance, arm angles).
    pub fn body(&self) -> &Body {
        &self.body
    }

    /// Encoder counts of the wheel so far, as the firmware's quadrature count should read them.
    pub fn counts(&self) -> i64 {
        counts_of(quarter_of(self.body.wheel_m()))
    }

    /// The last pulse widths measured on the left and right servo pins, us.
    pub fn pulses_us(&self) -> [Option<f64>; 2] {
        self.last_pulse_us
    }

    /// Pulses seen that were no servo command.
    pub fn bad_pulses(&self) -> u64 {
        self.bad_pulses
    }

    /// The red (learning) and green (done) LEDs.
    pub fn leds(&self) -> (bool, bool) {
        (self.red, self.green)
    }

    /// The most quarter steps the encoder outputs ever trailed the wheel.
    pub fn max_encoder_lag(&self) -> i64 {
        self.max_lag
    }

    fn edge(&mut self, e: &PinEdge, cycles_per_us: f64) {
        let slot = if e.pin == LEFT_SERVO_PIN {
            0
        } else if e.pin == RIGHT_SERVO_PIN {
            1
        } else {
            if e.pin == RED_LED_PIN {
                self.red = e.high;
            } else if e.pin == GREEN_LED_PIN {
                self.green = e.high;
            }
            return;
        };
        if e.high {
            self.rise[slot] = Some(e.cycle);
            return;
        }
        let Some(rise) = self.rise[slot].take() else {
            return;
        };
        let width = e.cycle.saturating_sub(rise) as f64 / cycles_per_us;
        let (lo, hi) = SERVO_PULSE_RANGE_US;
        if !(lo..=hi).contains(&width) {
            self.bad_pulses += 1;
            return;
        }
        self.last_pulse_us[slot] = Some(width);
        let arm = if slot == 0 { Arm::Left } else { Arm::Right };
        self.body.command(arm, angle_of_pulse(width));
    }

    fn drive_encoder(&mut self, board: &mut dyn Board, levels: (bool, bool)) -> Result<(), EmuError> {
        board.set_pin(ENCODER_A_PIN, levels.0)?;
        board.set_pin(ENCODER_B_PIN, levels.1)
    }
}

impl WiredWorld for CrawlerWorld {
    fn name(&self) -> &'static str {
        "qbert-crawler"
    }
    fn tick_seconds(&self) -> f64 {
        TICK_S
    }
    fn attach(&mut self, board: &mut dyn Board) -> Result<(), EmuError> {
        let levels = self.encoder.shown_levels();
        self.drive_encoder(board, levels)
    }
    fn tick(&mut self, board: &mut dyn Board, now_s: f64, edges: &[PinEdge]) -> Result<(), EmuError> {
        let cycles_per_us = board.cycle_hz() as f64 / 1e6;
        for e in edges {
            self.edge(e, cycles_per_us);
        }
        while self.physics_s + PHYSICS_DT_S <= now_s {
            self.body.step(PHYSICS_DT_S);
            self.physics_s += PHYSICS_DT_S;
        }
        self.encoder.set_wheel(quarter_of(self.body.wheel_m()));
        self.max_lag = self.max_lag.max(self.encoder.lag().abs());
        if let Some(levels) = self.encoder.advance() {
            // Gray code: only one of the two changes, so setting both is one edge.
            self.drive_encoder(board, levels)?;
        }
        Ok(())
    }
    fn metrics(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("distance_m", self.body.distance_m()),
            ("encoder_counts", self.counts() as f64),
            ("left_deg", self.body.angle(Arm::Left)),
            ("right_deg", self.body.angle(Arm::Right)),
            ("red_led", f64::from(u8::from(self.red))),
            ("green_led", f64::from(u8::from(self.green))),
        ]
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::avr::Atmega328p;
    use crate::world::crawler::Surface;
    use crate::world::crawler::task::{ARM_HIGH_DEG, ARM_LOW_DEG};

    const HZ: f64 = 16e6;

    fn pulse(pin: crate::board::Pin, start_s: f64, width_us: f64) -> [PinEdge; 2] {
        let rise = (start_s * HZ) as u64;
        let fall = rise + (width_us * 16.0) as u64;
        [PinEdge { cycle: rise, pin, high: true }, PinEdge { cycle: fall, pin, high: false }]
    }

    fn width_of(deg: f64) -> f64 {
        544.0 + (2400.0 - 544.0) * deg / 180.0
    }

    #[test]
    fn pulse_widths_move_the_arms_and_a_stroke_turns_the_encoder_pins() {
        let mut board = Atmega328p::new();
        let mut world = CrawlerWorld::new(Conditions::flat(Surface::Linoleum), 1).unwrap();
        world.attach(&mut board).unwrap();
        let mut t = 0.0;
        let mut a_changes = 0;
        let mut last_a = Board::pin_level(&board, ENCODER_A_PIN).unwrap();
        // Left arm back (its anchor), right arm forward, then right arm back: a reach and a stroke.
        for (left, right) in [(ARM_HIGH_DEG, ARM_LOW_DEG), (ARM_HIGH_DEG, ARM_HIGH_DEG), (ARM_HIGH_DEG, ARM_LOW_DEG)] {
            for _frame in 0..40 {
                let mut edges = pulse(LEFT_SERVO_PIN, t, width_of(left)).to_vec();
                edges.extend(pulse(RIGHT_SERVO_PIN, t + 0.003, width_of(right)));
                // A glitch of 50 us is not a servo command.
                edges.extend(pulse(RIGHT_SERVO_PIN, t + 0.008, 50.0));
                let end = t + 0.02;
                let mut first = true;
                while t < end {
                    t += TICK_S;
                    let e: &[PinEdge] = if first { &edges } else { &[] };
                    first = false;
                    world.tick(&mut board, t, e).unwrap();
                    let a = Board::pin_level(&board, ENCODER_A_PIN).unwrap();
                    if a != last_a {
                        a_changes += 1;
                        last_a = a;
                    }
                }
            }
            assert!((world.body().angle(Arm::Left) - left).abs() < 0.5);
            assert!((world.body().angle(Arm::Right) - right).abs() < 0.5);
        }
        assert_eq!(world.bad_pulses(), 120);
        assert!(world.body().distance_m() > 0.02, "moved {} m", world.body().distance_m());
        assert_eq!(i64::from(a_changes), world.counts().abs(), "every count is one change of A");
        assert!(world.counts() > 0);
        // The physics moves the wheel once a millisecond, the pins follow within the next 20 ticks.
        assert!(world.max_encoder_lag() < 20, "lag {}", world.max_encoder_lag());
    }
}
