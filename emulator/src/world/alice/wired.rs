//! Alice behind an emulated MCU ([`WiredWorld`]): the firmware's motor pins drive the wheels, and the
//! four sensor voltages are put on ADC channels as the robot moves.
//!
//! The default pin map is compact-q's (firmware/compact-q/pins_pic16f877.h and pins_atmega328p.h),
//! the same bits of port B on both MCUs:
//!
//! ```text
//! AN0 / ADC0  front IR          RB0 / PB0  left motor forward
//! AN1 / ADC1  front-left IR     RB1 / PB1  left motor backward
//! AN2 / ADC2  front-right IR    RB2 / PB2  right motor forward
//! AN3 / ADC3  rear IR           RB3 / PB3  right motor backward
//!                               RB4 / PB4  step marker (toggled once per learning cycle)
//! ```
//!
//! Pin changes are applied at the cycle they happened, not at the next tick, so the robot's motion
//! follows the firmware's timing exactly; the sensors are refreshed every tick (5 ms), far faster than
//! a 200 ms learning cycle reads them.

use super::drive::WheelDrive;
use super::ir::SENSORS;
use super::maze::Maze;
use super::robot::Alice;
use crate::EmuError;
use crate::board::{Board, McuKind, Pin, PinEdge, PortName};
use crate::world::WiredWorld;
use std::any::Any;

/// World tick, s: 5 ms, one physics step; the robot moves at most 0.2 mm between two refreshes of the
/// sensor voltages, and pin changes take effect at their own cycle whatever the tick.
pub const TICK_S: f64 = 5e-3;

/// Which MCU pins and ADC channels the robot is wired to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AlicePins {
    /// Left motor, forward direction.
    pub left_forward: Pin,
    /// Left motor, backward direction.
    pub left_backward: Pin,
    /// Right motor, forward direction.
    pub right_forward: Pin,
    /// Right motor, backward direction.
    pub right_backward: Pin,
    /// The firmware's step marker, toggled once per learning cycle (counted as `steps`), if wired.
    pub step_marker: Option<Pin>,
    /// ADC channels of the front, front-left, front-right and rear sensors.
    pub sensor_channels: [u8; SENSORS],
}

impl AlicePins {
    /// compact-q's map: motors on port B bits 0..3, the marker on bit 4, sensors on channels 0..3. The
    /// same on the PIC16F877 (RB0..RB4, AN0..AN3) and the ATmega328P (PB0..PB4 = D8..D12, ADC0..ADC3).
    pub const COMPACT_Q: AlicePins = AlicePins {
        left_forward: Pin::new(PortName::B, 0),
        left_backward: Pin::new(PortName::B, 1),
        right_forward: Pin::new(PortName::B, 2),
        right_backward: Pin::new(PortName::B, 3),
        step_marker: Some(Pin::new(PortName::B, 4)),
        sensor_channels: [0, 1, 2, 3],
    };

    /// The default map for an MCU (compact-q's, the same on both).
    pub const fn for_mcu(_mcu: McuKind) -> AlicePins {
        Self::COMPACT_Q
    }

    fn motor_pins(&self) -> [Pin; 4] {
        [
            self.left_forward,
            self.left_backward,
            self.right_forward,
            self.right_backward,
        ]
    }
}

impl Default for AlicePins {
    fn default() -> Self {
        Self::COMPACT_Q
    }
}

/// Alice wired to a board.
#[derive(Debug, Clone)]
pub struct AliceWired {
    alice: Alice,
    pins: AlicePins,
    /// Levels of the four motor pins, in [`AlicePins::motor_pins`] order.
    levels: [bool; 4],
    /// Emulated seconds the robot has been advanced to.
    now_s: f64,
    /// Step-marker toggles seen.
    steps: u64,
    /// The board's cycle counter restarts at a reset; seconds run before it, so the world's clock
    /// never goes back.
    offset_s: f64,
}

impl AliceWired {
    /// Alice at `maze`'s start, wired by `pins`; `seed` drives the noise.
    pub fn new(maze: Maze, pins: AlicePins, seed: u64) -> Self {
        Self {
            alice: Alice::new(maze, seed),
            pins,
            levels: [false; 4],
            now_s: 0.0,
            steps: 0,
            offset_s: 0.0,
        }
    }

    /// The robot.
    pub fn alice(&self) -> &Alice {
        &self.alice
    }

    /// The robot, mutable (to put it back at the start between phases).
    pub fn alice_mut(&mut self) -> &mut Alice {
        &mut self.alice
    }

    /// The pin map.
    pub fn pins(&self) -> &AlicePins {
        &self.pins
    }

    /// Step-marker toggles seen (learning cycles the firmware has run).
    pub fn steps(&self) -> u64 {
        self.steps
    }

    fn apply_levels(&mut self) {
        let [lf, lb, rf, rb] = self.levels;
        self.alice
            .set_motors(WheelDrive::from_pins(lf, lb), WheelDrive::from_pins(rf, rb));
    }

    fn run_to(&mut self, t: f64) {
        if t > self.now_s {
            self.alice.advance(t - self.now_s);
            self.now_s = t;
        }
    }

    fn set_sensors(&mut self, board: &mut dyn Board) -> Result<(), EmuError> {
        let readings = self.alice.read_sensors();
        for (ch, v) in self.pins.sensor_channels.iter().zip(readings) {
            board.set_adc_voltage(*ch, v)?;
        }
        Ok(())
    }
}

impl WiredWorld for AliceWired {
    fn name(&self) -> &'static str {
        match self.alice.maze().kind {
            super::maze::MazeKind::X => "alice-x-maze",
            super::maze::MazeKind::H => "alice-h-maze",
        }
    }

    fn tick_seconds(&self) -> f64 {
        TICK_S
    }

    fn attach(&mut self, board: &mut dyn Board) -> Result<(), EmuError> {
        // Attached at power-on or after a reset: the board's clock starts again from its own count.
        self.offset_s = self.now_s - board.seconds();
        for (level, pin) in self.levels.iter_mut().zip(self.pins.motor_pins()) {
            *level = board.pin_level(pin)?;
        }
        self.apply_levels();
        self.set_sensors(board)
    }

    fn tick(
        &mut self,
        board: &mut dyn Board,
        now_s: f64,
        edges: &[PinEdge],
    ) -> Result<(), EmuError> {
        let hz = board.cycle_hz().max(1) as f64;
        let motor_pins = self.pins.motor_pins();
        for e in edges {
            if Some(e.pin) == self.pins.step_marker {
                self.steps += 1;
                continue;
            }
            let Some(i) = motor_pins.iter().position(|p| *p == e.pin) else {
                continue;
            };
            if self.levels[i] == e.high {
                continue;
            }
            self.run_to(self.offset_s + e.cycle as f64 / hz);
            self.levels[i] = e.high;
            self.apply_levels();
        }
        self.run_to(self.offset_s + now_s);
        self.set_sensors(board)
    }

    fn metrics(&self) -> Vec<(&'static str, f64)> {
        let mut m = self.alice.metrics();
        m.push(("steps", self.steps as f64));
        m
    }

    fn as_any(&self) -> &dyn Any {
        self
    }

    fn as_any_mut(&mut self) -> Option<&mut dyn Any> {
        Some(self)
    }
}
