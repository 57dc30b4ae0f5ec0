//! Simulated robots and tasks: the worlds the learners live in.
//!
//! A world runs in one of two ways, and each robot offers the one(s) that fit it:
//!
//! * **Wired** ([`WiredWorld`]): behind an emulated MCU. The world reads the firmware's output pins
//!   (motor directions, servo pulses) and sets its inputs (ADC voltages, encoder pins) as emulated time
//!   passes; a [`Rig`] pairs a board with its world and ticks the world between runs of the core. The
//!   learner then talks to the firmware over the protocol, exactly as to a real robot.
//! * **Direct** ([`Env`]): no firmware; the learner's action goes straight into the world's physics
//!   and an observation comes back. For fast sweeps and for the Gymnasium-style tasks.
//!
//! A world knows pins, voltages and pulse widths, never opcodes or learners. Every world is
//! deterministic for its seed.

pub mod alice;
pub mod cartpole;
pub mod copy_task;
pub mod crawler;
pub mod env;
pub mod epuck;
pub mod frozen_lake;
pub mod holland_maze;
pub mod qbot;
pub mod registry;
pub mod rig;
pub mod taxi;

pub use env::{Env, EnvError, Observation, Outcome, Step};
pub use registry::{WIRED_WORLDS, wired_world};
pub use rig::{Rig, WiredWorld};
