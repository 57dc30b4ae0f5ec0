//! Qbot behind an emulated ATmega328P running io-server's qbot pin map (firmware/io-server/robots/
//! qbot.h) ([`WiredWorld`]): each servo's target is the width of the pulses on its pin, measured from
//! the cycles of their edges, turned into an angle as a hobby servo does (500 to 2500 us across 180
//! degrees, the MG995's range), and the servo slews there at its own speed.
//!
//! ```text
//! D9  / PB1  hind-left hip servo        D12 / PB4  front motor B (both front legs)
//! D10 / PB2  hind-right hip servo       D13 / PB5  step marker (toggled once per Act)
//! D11 / PB3  front motor A (both front legs)
//! ```
//!
//! Servo horns are centred (90 degrees) with the joint vertical; the hind-right servo is mounted
//! mirrored, so its angle runs the other way ([`SERVO_SIGN`]).

use super::body::{Body, PHYSICS_DT_S, Pose};
use super::direct::FOOTING_STREAM;
use super::geometry::{CHANNELS, Legs};
use super::task::{Positions, QbotConfig};
use crate::EmuError;
use crate::board::{Board, Pin, PinEdge, PortName};
use crate::rng::Rng;
use crate::world::WiredWorld;
use crate::world::env::EnvError;
use std::any::Any;

/// The servo pins, channel by channel (ROBOT_SERVO_PINS: D9, D10, D11, D12).
pub const SERVO_PINS: [Pin; CHANNELS] = [
    Pin::new(PortName::B, 1),
    Pin::new(PortName::B, 2),
    Pin::new(PortName::B, 3),
    Pin::new(PortName::B, 4),
];
/// The step marker (ROBOT_STEP_PIN 13 = PB5).
pub const STEP_PIN: Pin = Pin::new(PortName::B, 5);
/// Pulse of servo angle 0, us (the MG995's; ROBOT_SERVO_MIN_US).
pub const SERVO_MIN_US: f64 = 500.0;
/// Pulse of servo angle 180, us (ROBOT_SERVO_MAX_US).
pub const SERVO_MAX_US: f64 = 2500.0;
/// Pulses outside this range (us) are no servo command: counted and ignored.
pub const SERVO_PULSE_RANGE_US: (f64, f64) = (400.0, 2600.0);
/// A servo ignores a pulse this close (us) to the one it holds (the MG995's dead band).
pub const DEAD_BAND_US: f64 = 5.0;
/// Servo angle of a vertical joint, degrees.
pub const SERVO_CENTRE_DEG: f64 = 90.0;
/// How each channel's servo turns its joint: +1 with it, -1 mirrored (the hind-right one).
pub const SERVO_SIGN: [f64; CHANNELS] = [1.0, -1.0, 1.0, 1.0];
/// World tick, s: the physics step (pulse widths come from the edges' cycles, whatever the tick).
pub const TICK_S: f64 = PHYSICS_DT_S;

/// Servo angle (degrees, 0..180) of a pulse width.
pub fn servo_deg_of_pulse(width_us: f64) -> f64 {
    ((width_us - SERVO_MIN_US) / (SERVO_MAX_US - SERVO_MIN_US) * 180.0).clamp(0.0, 180.0)
}

/// Joint angle of `channel` for its servo at `servo_deg`.
pub fn joint_of_servo(channel: usize, servo_deg: f64) -> f64 {
    SERVO_SIGN[channel] * (servo_deg - SERVO_CENTRE_DEG)
}

/// The servo angle that puts `channel`'s joint at `joint_deg`.
pub fn servo_of_joint(channel: usize, joint_deg: f64) -> f64 {
    SERVO_CENTRE_DEG + SERVO_SIGN[channel] * joint_deg
}

/// The Qbot quadruped wired to the qbot pin map.
#[derive(Debug, Clone)]
pub struct QbotWired {
    name: &'static str,
    body: Body,
    physics_s: f64,
    rise: [Option<u64>; CHANNELS],
    /// The pulse each servo is holding (us), once it has seen one.
    held_us: [Option<f64>; CHANNELS],
    bad_pulses: u64,
    steps: u64,
}

impl QbotWired {
    /// The robot of `config` (its grid, legs and footing noise; the rest is the firmware's and the
    /// host's), joints where the firmware centres them at reset; `seed` drives the footing noise. The
    /// grid must be the image's: 5 positions for io-server-qbot, 9 for io-server-qbot9.
    pub fn new(config: &QbotConfig, seed: u64) -> Result<Self, EnvError> {
        config.check()?;
        let name = match (config.positions, config.legs) {
            (9, Legs::Symmetric) => "qbot9",
            (9, Legs::LongFrontLeft) => "qbot9-long-leg",
            (_, Legs::LongFrontLeft) => "qbot-long-leg",
            _ => super::NAME,
        };
        let start = Positions::middle(config.positions).degrees(config.positions);
        let noise = Rng::new(seed).fork(FOOTING_STREAM);
        Ok(Self {
            name,
            body: Body::new(config.legs, start, noise, config.slip_noise),
            physics_s: 0.0,
            rise: [None; CHANNELS],
            held_us: [None; CHANNELS],
            bad_pulses: 0,
            steps: 0,
        })
    }

    /// Where the LED on the robot's back is (metres along and across the rig) and its heading.
    pub fn pose(&self) -> Pose {
        self.body.pose()
    }

    /// The body (joint angles, targets, loads).
    pub fn body(&self) -> &Body {
        &self.body
    }

    /// Put the robot back at the start of the rig (the experimenter between episodes).
    pub fn place_at_start(&mut self) {
        self.body.place_at_start();
    }

    /// The pulse width each servo holds, us.
    pub fn pulses_us(&self) -> [Option<f64>; CHANNELS] {
        self.held_us
    }

    /// Pulses seen that were no servo command.
    pub fn bad_pulses(&self) -> u64 {
        self.bad_pulses
    }

    /// Toggles of the step marker: Acts the firmware carried out.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    fn edge(&mut self, e: &PinEdge, cycles_per_us: f64) {
        if e.pin == STEP_PIN {
            self.steps += 1;
            return;
        }
        let Some(ch) = SERVO_PINS.iter().position(|p| *p == e.pin) else {
            return;
        };
        if e.high {
            self.rise[ch] = Some(e.cycle);
            return;
        }
        let Some(rise) = self.rise[ch].take() else {
            return;
        };
        let width = e.cycle.saturating_sub(rise) as f64 / cycles_per_us;
        let (lo, hi) = SERVO_PULSE_RANGE_US;
        if !(lo..=hi).contains(&width) {
            self.bad_pulses += 1;
            return;
        }
        if self.held_us[ch].is_some_and(|h| (h - width).abs() < DEAD_BAND_US) {
            return;
        }
        self.held_us[ch] = Some(width);
        self.body
            .command(ch, joint_of_servo(ch, servo_deg_of_pulse(width)));
    }
}

impl WiredWorld for QbotWired {
    /// `qbot` (5 positions), `qbot9`, `qbot9-long-leg` (the sixth experiment) or `qbot-long-leg`.
    fn name(&self) -> &'static str {
        self.name
    }
    fn tick_seconds(&self) -> f64 {
        TICK_S
    }
    fn attach(&mut self, _board: &mut dyn Board) -> Result<(), EmuError> {
        // The robot only listens: no inputs to set.
        Ok(())
    }
    fn tick(
        &mut self,
        board: &mut dyn Board,
        now_s: f64,
        edges: &[PinEdge],
    ) -> Result<(), EmuError> {
        let cycles_per_us = board.cycle_hz() as f64 / 1e6;
        for e in edges {
            self.edge(e, cycles_per_us);
        }
        while self.physics_s + PHYSICS_DT_S <= now_s {
            self.body.step(PHYSICS_DT_S);
            self.physics_s += PHYSICS_DT_S;
        }
        Ok(())
    }
    fn metrics(&self) -> Vec<(&'static str, f64)> {
        let p = self.body.pose();
        let a = self.body.angles();
        vec![
            ("led_x_m", p.x),
            ("led_y_m", p.y),
            ("heading_rad", p.heading),
            ("hind_left_deg", a[0]),
            ("hind_right_deg", a[1]),
            ("front_a_deg", a[2]),
            ("front_b_deg", a[3]),
            ("steps", self.steps as f64),
        ]
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn as_any_mut(&mut self) -> Option<&mut dyn Any> {
        Some(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::avr::Atmega328p;

    const HZ: f64 = 16e6;

    /// One 20 ms servo frame from `start_s`: each channel's pulse after the last, as servo.c sequences
    /// them, plus a 50 us glitch that is no command.
    fn frame(start_s: f64, widths_us: &[f64; CHANNELS]) -> Vec<PinEdge> {
        let mut at = (start_s * HZ) as u64;
        let mut edges = Vec::new();
        for (pin, w) in SERVO_PINS.iter().zip(widths_us) {
            edges.push(PinEdge {
                cycle: at,
                pin: *pin,
                high: true,
            });
            at += (w * 16.0) as u64;
            edges.push(PinEdge {
                cycle: at,
                pin: *pin,
                high: false,
            });
        }
        edges.push(PinEdge {
            cycle: at + 100,
            pin: SERVO_PINS[0],
            high: true,
        });
        edges.push(PinEdge {
            cycle: at + 100 + 800,
            pin: SERVO_PINS[0],
            high: false,
        });
        edges
    }

    fn width_of(channel: usize, joint_deg: f64) -> f64 {
        SERVO_MIN_US + (SERVO_MAX_US - SERVO_MIN_US) * servo_of_joint(channel, joint_deg) / 180.0
    }

    #[test]
    fn pulse_widths_set_the_joints_which_slew_there_at_the_servo_speed() {
        let mut board = Atmega328p::new();
        let config = QbotConfig {
            slip_noise: 0.0,
            ..QbotConfig::default()
        };
        let mut world = QbotWired::new(&config, 1).unwrap();
        world.attach(&mut board).unwrap();
        assert_eq!(
            world.body().angles(),
            [0.0, 0.0, 24.0, -24.0],
            "centred at reset"
        );
        let want = [-24.0, 12.0, 44.0, -14.0];
        let widths: [f64; CHANNELS] = std::array::from_fn(|c| width_of(c, want[c]));
        let mut t = 0.0;
        let mut first_move = None;
        for k in 0..10 {
            let edges = frame(t, &widths);
            let end = t + 0.02;
            let mut pending = Some(edges);
            while t < end - 1e-12 {
                t += TICK_S;
                let e = pending.take().unwrap_or_default();
                world.tick(&mut board, t, &e).unwrap();
            }
            if first_move.is_none() && world.body().angles() != [0.0, 0.0, 24.0, -24.0] {
                first_move = Some(k);
            }
            if k == 1 {
                // After 40 ms, 15 degrees at 375 degrees a second: the 24 degree move is not done.
                assert!(
                    world.body().angles()[0] > -24.0 + 1.0,
                    "{:?}",
                    world.body().angles()
                );
            }
        }
        assert_eq!(first_move, Some(0));
        for (got, w) in world.body().angles().iter().zip(want) {
            assert!(
                (got - w).abs() < 0.01,
                "{:?} vs {want:?}",
                world.body().angles()
            );
        }
        assert_eq!(world.bad_pulses(), 10, "the glitches");
        // The hind-right servo is mirrored: joint +12 is servo 78 degrees, a 1367 us pulse.
        assert!(
            (world.pulses_us()[1].unwrap() - 1366.666).abs() < 0.1,
            "{:?}",
            world.pulses_us()
        );
        // Moving the legs moved the body (the hind feet swept back while the front folded forward).
        assert!(world.pose().x.abs() > 1e-4, "{:?}", world.pose());
    }
}
