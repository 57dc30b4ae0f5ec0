//! The e-puck behind an emulated ATmega328P running io-server's epuck pin map
//! (firmware/io-server/robots/epuck.h) ([`WiredWorld`]): each wheel's speed is the duty of the PWM on
//! its enable pin, measured from the cycles of the edges, and the way its direction pin says; the
//! eight IR readings are put on the ADC.
//!
//! ```text
//! ADC0..ADC2  ps0, ps1, ps2 (front right)     D5 / PD5  left wheel PWM (OC0B)    D4 / PD4  left direction
//! ADC3..ADC5  ps5, ps6, ps7 (front left)      D6 / PD6  right wheel PWM (OC0A)   D7 / PD7  right direction
//! ADC6, ADC7  ps3, ps4 (back)                 D8 / PB0  step marker (toggled once per Act)
//! ```
//!
//! * Speed: [`PWM_FULL_SPEED`] = 1024 steps/s at a duty of 1 (4 steps/s per count of Timer0's 256), in
//!   whole steps/s (the e-puck's motor speeds are integers), clamped by the body to +-1000. A pin with
//!   no edge for [`STEADY_S`] is a steady level: 0 or full speed.
//! * Sensors: a reading `r` (0..4095) is `r * 5 V / 4096` ([`volts_of_reading`]) on its channel, so the
//!   10-bit ADC reads `r / 4` rounded down, and the host's `4 * ADC` is `r` to one ADC step
//!   ([`ADC_STEP`] = 4 counts).
//! * Time: the same discrete-time simulation as the direct world ([`EPuckEnv`](super::EPuckEnv)), the
//!   paper's Webots basic step of [`STEP_S`] = 32 ms. At each step's end the world reads the wheel
//!   speeds the pins command, moves the body one step with them and reads the sensors (one noise draw
//!   each), which then stay on the ADC until the next step's end. A host that acts once a step (its
//!   Act lands in the step's first milliseconds) and observes just after the step's end sees exactly
//!   the direct world's sequence for the same seed and actions, to the ADC's quantisation.
//! * The experimenter: [`EPuckWired::random_pose`] draws a start as the direct world's reset does, and
//!   [`EPuckWired::place`] puts the robot there; it is held still until the next step's end, whose
//!   readings are those of the start. Until the first placement the robot is parked: it does not move
//!   and its sensors read 0 (no noise drawn), so the handshake leaves the seeded sequence untouched.

use super::arena::Arena;
use super::body::{EPuck, SENSORS};
use super::direct::{FALLBACK_START, STEP_S, random_pose};
use crate::EmuError;
use crate::board::{Board, Pin, PinEdge, PortName};
use crate::rng::Rng;
use crate::world::WiredWorld;
use crate::world::alice::geometry::Vec2;
use std::any::Any;

/// The world's name ([`WIRED_WORLDS`](crate::world::WIRED_WORLDS)).
pub const NAME: &str = "epuck";
/// Wheel speed at a duty of 1, steps/s (4 steps/s per count of the 8-bit timer's 256).
pub const PWM_FULL_SPEED: f64 = 1024.0;
/// A PWM pin with no edge for this long (s, about three periods of Timer0's 976.6 Hz) is a steady level.
pub const STEADY_S: f64 = 3e-3;
/// The e-puck's full-scale reading, counts, and the volts it maps onto.
pub const READING_SCALE: f64 = 4096.0;
/// The ADC's reference (AVcc), volts.
pub const ADC_VREF: f64 = 5.0;
/// e-puck counts in one step of the 10-bit ADC: the host multiplies the firmware's readings by this.
pub const ADC_STEP: f64 = 4.0;

/// The voltage that stands for reading `r` (0..4095) on an ADC channel.
pub fn volts_of_reading(r: f64) -> f64 {
    r * ADC_VREF / READING_SCALE
}

/// Which MCU pins and ADC channels the robot is wired to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EPuckPins {
    /// Left wheel speed (PWM).
    pub left_pwm: Pin,
    /// Left wheel direction (high = forward).
    pub left_dir: Pin,
    /// Right wheel speed (PWM).
    pub right_pwm: Pin,
    /// Right wheel direction (high = forward).
    pub right_dir: Pin,
    /// The firmware's step marker, toggled once per Act.
    pub step_marker: Pin,
    /// ADC channel of each sensor, ps0..ps7.
    pub sensor_channels: [u8; SENSORS],
}

impl EPuckPins {
    /// robots/epuck.h's map.
    pub const IO_SERVER: EPuckPins = EPuckPins {
        left_pwm: Pin::new(PortName::D, 5),
        left_dir: Pin::new(PortName::D, 4),
        right_pwm: Pin::new(PortName::D, 6),
        right_dir: Pin::new(PortName::D, 7),
        step_marker: Pin::new(PortName::B, 0),
        sensor_channels: [0, 1, 2, 6, 7, 3, 4, 5],
    };
}

/// One wheel's PWM input, as the motor driver sees it.
#[derive(Debug, Clone, Copy, Default)]
struct PwmInput {
    level: bool,
    last_rise: Option<u64>,
    last_fall: Option<u64>,
    last_edge: Option<u64>,
    /// High fraction of the last complete period (rise, fall, rise).
    duty: Option<f64>,
}

impl PwmInput {
    fn edge(&mut self, cycle: u64, high: bool) {
        if high == self.level {
            return;
        }
        self.level = high;
        self.last_edge = Some(cycle);
        if high {
            if let (Some(rise), Some(fall)) = (self.last_rise, self.last_fall)
                && rise < fall
                && fall <= cycle
                && cycle > rise
            {
                self.duty = Some((fall - rise) as f64 / (cycle - rise) as f64);
            }
            self.last_rise = Some(cycle);
        } else {
            self.last_fall = Some(cycle);
        }
    }

    /// The high fraction at `cycle`: the last period's, or the level's while the pin is steady.
    fn fraction(&self, cycle: u64, steady_cycles: u64) -> f64 {
        let steady = self
            .last_edge
            .is_none_or(|e| cycle.saturating_sub(e) > steady_cycles);
        match self.duty {
            Some(d) if !steady => d,
            _ => f64::from(u8::from(self.level)),
        }
    }
}

/// Where the robot is in the experimenter's hands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Hold {
    /// Not placed yet: still, sensors at 0 V, no noise drawn.
    Parked,
    /// Just placed: still until the next step's end, which reads the start's sensors.
    Placed,
    /// On the floor, driven by its wheels.
    Running,
}

/// The e-puck wired to io-server's epuck pin map.
#[derive(Debug, Clone)]
pub struct EPuckWired {
    robot: EPuck,
    pins: EPuckPins,
    wheels: [PwmInput; 2],
    dirs: [bool; 2],
    hold: Hold,
    readings: [f64; SENSORS],
    speeds: (f64, f64),
    /// Board cycle of the next step's end.
    next_step: u64,
    step_cycles: u64,
    steady_cycles: u64,
    steps: u64,
    markers: u64,
    markers_at_step: u64,
    last_step_markers: u64,
}

impl EPuckWired {
    /// The robot in `arena`, parked; `seed` drives start poses and sensor noise, as the direct world's.
    pub fn new(arena: Arena, pins: EPuckPins, seed: u64) -> Self {
        Self {
            robot: EPuck::new(arena, FALLBACK_START, 0.0, Rng::new(seed)),
            pins,
            wheels: [PwmInput::default(); 2],
            dirs: [false; 2],
            hold: Hold::Parked,
            readings: [0.0; SENSORS],
            speeds: (0.0, 0.0),
            next_step: 0,
            step_cycles: 1,
            steady_cycles: 1,
            steps: 0,
            markers: 0,
            markers_at_step: 0,
            last_step_markers: 0,
        }
    }

    /// The robot (pose, arena, contact).
    pub fn robot(&self) -> &EPuck {
        &self.robot
    }

    /// A random free start pose, drawn as the direct world's reset draws it (not placed).
    pub fn random_pose(&mut self) -> (Vec2, f64) {
        random_pose(&mut self.robot)
    }

    /// Put the robot at a pose; it stays there until the next step's end, which reads its sensors.
    pub fn place(&mut self, position: Vec2, heading: f64) {
        self.robot.place(position, heading);
        self.hold = Hold::Placed;
    }

    /// The readings on the ADC now (ps0..ps7, 0..4095; zeros while parked).
    pub fn readings(&self) -> [f64; SENSORS] {
        self.readings
    }

    /// The wheel speeds the last step was driven with, steps/s (left, right).
    pub fn speeds(&self) -> (f64, f64) {
        self.speeds
    }

    /// Steps simulated since power-on (32 ms each).
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Toggles of the step marker: Acts the firmware carried out.
    pub fn markers(&self) -> u64 {
        self.markers
    }

    /// Step-marker toggles during the last simulated step (1 for a host that acts once a step).
    pub fn last_step_markers(&self) -> u64 {
        self.last_step_markers
    }

    /// Board cycle at which the next step ends.
    pub fn next_step_cycle(&self) -> u64 {
        self.next_step
    }

    fn edge(&mut self, e: &PinEdge) {
        let p = self.pins;
        if e.pin == p.step_marker {
            self.markers += 1;
        } else if e.pin == p.left_pwm {
            self.wheels[0].edge(e.cycle, e.high);
        } else if e.pin == p.right_pwm {
            self.wheels[1].edge(e.cycle, e.high);
        } else if e.pin == p.left_dir {
            self.dirs[0] = e.high;
        } else if e.pin == p.right_dir {
            self.dirs[1] = e.high;
        }
    }

    /// Wheel `w`'s commanded speed at `cycle`, whole steps/s.
    fn speed(&self, w: usize, cycle: u64) -> f64 {
        let magnitude = (PWM_FULL_SPEED * self.wheels[w].fraction(cycle, self.steady_cycles)).round();
        if self.dirs[w] { magnitude } else { -magnitude }
    }

    /// One step ends at `cycle`.
    fn step(&mut self, cycle: u64) {
        self.steps += 1;
        self.last_step_markers = self.markers - self.markers_at_step;
        self.markers_at_step = self.markers;
        match self.hold {
            Hold::Parked => return,
            Hold::Placed => self.hold = Hold::Running,
            Hold::Running => {
                self.speeds = (self.speed(0, cycle), self.speed(1, cycle));
                self.robot.drive(self.speeds.0, self.speeds.1, STEP_S);
            }
        }
        self.readings = self.robot.read_sensors();
    }

    fn set_sensors(&self, board: &mut dyn Board) -> Result<(), EmuError> {
        for (ch, r) in self.pins.sensor_channels.iter().zip(self.readings) {
            board.set_adc_voltage(*ch, volts_of_reading(r))?;
        }
        Ok(())
    }
}

impl WiredWorld for EPuckWired {
    fn name(&self) -> &'static str {
        NAME
    }

    fn tick_seconds(&self) -> f64 {
        STEP_S
    }

    fn attach(&mut self, board: &mut dyn Board) -> Result<(), EmuError> {
        // At power-on or after a reset: the board's cycle count starts again.
        let hz = board.cycle_hz().max(1) as f64;
        self.step_cycles = ((STEP_S * hz).round() as u64).max(1);
        self.steady_cycles = ((STEADY_S * hz).round() as u64).max(1);
        self.next_step = board.cycles().saturating_add(self.step_cycles);
        let p = self.pins;
        for (w, pin) in [p.left_pwm, p.right_pwm].into_iter().enumerate() {
            self.wheels[w] = PwmInput { level: board.pin_level(pin)?, ..PwmInput::default() };
        }
        self.dirs = [board.pin_level(p.left_dir)?, board.pin_level(p.right_dir)?];
        self.set_sensors(board)
    }

    fn tick(&mut self, board: &mut dyn Board, now_s: f64, edges: &[PinEdge]) -> Result<(), EmuError> {
        let now = (now_s * board.cycle_hz() as f64).round() as u64;
        let mut pending = edges.iter().peekable();
        while self.next_step <= now {
            // The pins as they were at the step's end.
            while let Some(e) = pending.next_if(|e| e.cycle <= self.next_step) {
                self.edge(e);
            }
            self.step(self.next_step);
            self.next_step = self.next_step.saturating_add(self.step_cycles);
        }
        for e in pending {
            self.edge(e);
        }
        self.set_sensors(board)
    }

    fn metrics(&self) -> Vec<(&'static str, f64)> {
        let p = self.robot.position();
        vec![
            ("x_mm", p.x),
            ("y_mm", p.y),
            ("heading_rad", self.robot.heading()),
            ("left_speed", self.speeds.0),
            ("right_speed", self.speeds.1),
            ("contact", f64::from(u8::from(self.robot.contact()))),
            ("steps", self.markers as f64),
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

    /// Cycles of one period of Timer0's fast PWM at clk/64.
    const PERIOD: u64 = 256 * 64;

    fn pwm(pin: Pin, from: u64, periods: u64, high_counts: u64) -> Vec<PinEdge> {
        (0..periods)
            .flat_map(|k| {
                let rise = from + k * PERIOD;
                [
                    PinEdge { cycle: rise, pin, high: true },
                    PinEdge { cycle: rise + high_counts * 64, pin, high: false },
                ]
            })
            .collect()
    }

    #[test]
    fn duty_and_direction_set_the_speeds_and_readings_go_on_the_adc_as_a_quarter() {
        let pins = EPuckPins::IO_SERVER;
        let mut board = Atmega328p::new();
        let mut w = EPuckWired::new(Arena::open_box(1000.0, 600.0), pins, 1);
        w.attach(&mut board).unwrap();
        let step = w.next_step_cycle();
        assert_eq!(step, 512_000, "32 ms at 16 MHz");
        // Parked: nothing moves, nothing is read.
        w.tick(&mut board, 0.0, &[]).unwrap();
        let mut edges = vec![PinEdge { cycle: 10, pin: pins.left_dir, high: true }];
        edges.extend(pwm(pins.left_pwm, 100, 31, 125)); // 500 forward
        edges.extend(pwm(pins.right_pwm, 200, 31, 25)); // 100 backward
        edges.sort_by_key(|e| e.cycle);
        w.tick(&mut board, 0.032, &edges).unwrap();
        assert_eq!(w.readings(), [0.0; SENSORS]);
        assert_eq!(w.robot().position(), FALLBACK_START);
        // Placed facing a wall 30 mm from the rim on its left: the step after reads the start.
        w.place(Vec2::new(500.0, 600.0 - 35.0 - 30.0), 0.0);
        w.tick(&mut board, 0.064, &[]).unwrap();
        assert_eq!(w.robot().position().x, 500.0, "held still while placed");
        let r = w.readings();
        assert!(r[5] > 300.0, "{r:?}");
        // The steady levels are now old: the edges of one more step drive it.
        let more: Vec<_> = {
            let mut e = pwm(pins.left_pwm, 2 * step + 100, 31, 125);
            e.extend(pwm(pins.right_pwm, 2 * step + 200, 31, 25));
            e.sort_by_key(|e| e.cycle);
            e
        };
        w.tick(&mut board, 0.096, &more).unwrap();
        assert_eq!(w.speeds(), (500.0, -100.0));
        assert!(w.robot().position().x > 500.0);
        // What the ADC converts is the reading / 4, rounded down.
        for r in [0.0, 3.0, 4.0, 51.0, 1000.0, 1003.0, 4095.0] {
            let code = (volts_of_reading(r) * 1024.0 / ADC_VREF).floor();
            assert_eq!(code, (r / ADC_STEP).floor(), "reading {r}");
        }
    }

    #[test]
    fn a_pin_without_edges_is_a_steady_level() {
        let mut input = PwmInput::default();
        let steady = (STEADY_S * 16e6) as u64;
        assert_eq!(input.fraction(0, steady), 0.0);
        input.edge(1000, true);
        assert_eq!(input.fraction(1000 + steady + 1, steady), 1.0);
        input.edge(1000 + 8000, false);
        input.edge(1000 + PERIOD, true);
        assert!((input.fraction(1000 + PERIOD, steady) - 8000.0 / PERIOD as f64).abs() < 1e-12);
        assert_eq!(input.fraction(1000 + PERIOD + steady + 1, steady), 1.0);
    }
}
