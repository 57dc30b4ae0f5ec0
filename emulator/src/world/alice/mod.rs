//! Alice, the 22 mm micro-robot of the compact Q-learning paper (Asadpour & Siegwart 2004), in its
//! X-maze and H-maze: a differential-drive body with two bi-directional motors, four active IR
//! proximity sensors (front, front-left, front-right, rear) and walls it stops against.
//!
//! Two fronts over one simulation ([`Alice`]):
//!
//! * [`AliceWired`], a [`WiredWorld`](crate::world::WiredWorld): behind an emulated PIC16F877 or
//!   ATmega328P running compact-q; it reads the motor pins ([`AlicePins`], compact-q's map by
//!   default) and puts the sensor voltages on ADC channels 0..3.
//! * [`AliceEnv`], an [`Env`](crate::world::Env): actions 0 forward, 1 left, 2 right held for one
//!   200 ms cycle, observations the four voltages, the paper's reward; no firmware.
//!
//! The files: [`geometry`] (rays and walls), [`maze`] (the two arenas and what was assumed about
//! them), [`ir`] (the sensors' distance-to-voltage curve and compact-q's thresholds), [`drive`] (body,
//! wheels, wall contact), [`robot`] (the simulation, noise and path trace), [`wired`], [`direct`],
//! [`trace`] (an ASCII picture of the path). Every run is deterministic for its seed.

pub mod direct;
pub mod drive;
pub mod geometry;
pub mod ir;
pub mod maze;
pub mod robot;
pub mod trace;
pub mod wired;

pub use direct::{ACTIONS, AliceEnv, CYCLE_S, CYCLES_PER_MINUTE, FORWARD, TURN_LEFT, TURN_RIGHT};
pub use drive::WheelDrive;
pub use ir::{Sensor, state_of, too_close};
pub use maze::{Maze, MazeKind, Pose};
pub use robot::Alice;
pub use wired::{AlicePins, AliceWired};

#[cfg(test)]
mod tests;
