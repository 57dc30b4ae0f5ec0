//! The PIC16F877: the midrange (14-bit) core (`cpu`, `execute`, `decode`, `instr`, and the run loop's
//! `op` table and `dispatch`), the [`bus::Bus`] it talks through, the register map (`regs`), and the
//! board with its peripherals.
//!
//! The core is generic over the bus so the board's register file and peripherals inline into the hot
//! loop. Program memory is decoded once at load ([`Cpu::load_flash`]) into [`Instr`] and into the
//! specialised forms the run loop dispatches on; [`Cpu::run`] runs them until a cycle limit, the bus's
//! deadline, SLEEP or the breakpoint, and [`Cpu::step`] runs the general [`Instr`] path.

pub mod board;
pub mod bus;
pub mod cpu;
pub mod decode;
pub mod error;
mod dispatch;
mod execute;
mod op;
pub mod instr;
pub mod io;
pub mod peripherals;
pub mod regs;

pub use board::{Pic16f877, RunStop};
pub use cpu::{Cpu, CpuState, NO_BREAK, StackReport, Stop};
pub use peripherals::gpio::{PinChange, Port};
pub use error::CoreError;
pub use instr::Instr;
