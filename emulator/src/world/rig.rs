//! A board and the world wired to its pins, advanced together.

use crate::EmuError;
use crate::board::{Board, BoardStop, McuKind, Pin, PinEdge};
use std::any::Any;
use std::collections::VecDeque;

/// Pin edges a rig keeps for callers beyond the world (a budget tracker, a logic-analyser dump) before
/// it drops the oldest and counts them: a caller that never drains must not grow memory.
const MAX_KEPT_EDGES: usize = 1 << 16;

/// A robot world behind an emulated MCU: it reads the firmware's outputs and sets its inputs.
pub trait WiredWorld: Send + std::fmt::Debug {
    /// A short name for logs (`alice-x-maze`).
    fn name(&self) -> &'static str;
    /// Emulated seconds between two ticks: the world's physics step (for example 1 ms for a wheeled
    /// robot, 20 us to resolve servo pulse widths to a microsecond would be far too fine; worlds that
    /// need exact widths read them from the edges' cycles instead).
    fn tick_seconds(&self) -> f64;
    /// Set the board's inputs before the firmware's first instruction (sensor voltages, encoder pins).
    fn attach(&mut self, board: &mut dyn Board) -> Result<(), EmuError>;
    /// The board has run to `now_s` seconds; `edges` are its pin changes since the last tick, in order,
    /// with their cycles. Read the outputs, advance the physics to `now_s`, set the inputs.
    fn tick(&mut self, board: &mut dyn Board, now_s: f64, edges: &[PinEdge]) -> Result<(), EmuError>;
    /// Named figures for logs and per-step CSV (position, collisions, distance travelled).
    fn metrics(&self) -> Vec<(&'static str, f64)> {
        Vec::new()
    }
    /// The world as `Any`, for a runner that knows the concrete world and wants its details.
    fn as_any(&self) -> &dyn Any;
    /// The world as mutable `Any`, for a runner that changes it between phases (puts a robot back at
    /// its start); `None` for worlds that allow no such change.
    fn as_any_mut(&mut self) -> Option<&mut dyn Any> {
        None
    }
}

/// A board with an optional wired world. It is itself a [`Board`]: whoever runs it (a link, a test)
/// advances the world with it, tick by tick, without knowing a world is there.
#[derive(Debug)]
pub struct Rig {
    board: Box<dyn Board>,
    world: Option<Box<dyn WiredWorld>>,
    /// Board cycles between world ticks.
    tick_cycles: u64,
    /// Cycle of the next world tick.
    next_tick: u64,
    /// Edges drained from the board, handed to the world at its tick.
    fresh: Vec<PinEdge>,
    /// Edges kept for callers of [`Board::drain_pin_edges`].
    kept: VecDeque<PinEdge>,
    /// Edges dropped from `kept` because nobody drained them.
    edges_dropped: u64,
}

impl Rig {
    /// A board with no world (the pins stay where the outside sets them).
    pub fn bare(board: Box<dyn Board>) -> Self {
        Self {
            board,
            world: None,
            tick_cycles: u64::MAX,
            next_tick: u64::MAX,
            fresh: Vec::new(),
            kept: VecDeque::new(),
            edges_dropped: 0,
        }
    }

    /// A board wired to `world`; the world sets its inputs now, before the first instruction.
    pub fn wired(mut board: Box<dyn Board>, mut world: Box<dyn WiredWorld>) -> Result<Self, EmuError> {
        world.attach(board.as_mut())?;
        let tick = world.tick_seconds();
        let tick_cycles = if tick.is_finite() && tick > 0.0 {
            ((tick * board.cycle_hz() as f64).round() as u64).max(1)
        } else {
            1
        };
        let next_tick = board.cycles() + tick_cycles;
        let mut rig = Self::bare(board);
        rig.world = Some(world);
        rig.tick_cycles = tick_cycles;
        rig.next_tick = next_tick;
        Ok(rig)
    }

    /// The board.
    pub fn board(&self) -> &dyn Board {
        self.board.as_ref()
    }

    /// The board, mutable (to set an input the world does not own).
    pub fn board_mut(&mut self) -> &mut dyn Board {
        self.board.as_mut()
    }

    /// The wired world, if any.
    pub fn world(&self) -> Option<&dyn WiredWorld> {
        self.world.as_deref()
    }

    /// The wired world, mutable (see [`WiredWorld::as_any_mut`]); its inputs to the board change at
    /// its next tick.
    pub fn world_mut(&mut self) -> Option<&mut (dyn WiredWorld + 'static)> {
        self.world.as_deref_mut()
    }

    /// Pin edges dropped because nobody drained them from the rig.
    pub fn edges_dropped(&self) -> u64 {
        self.edges_dropped
    }

    fn collect_edges(&mut self) {
        let start = self.fresh.len();
        self.board.drain_pin_edges(&mut self.fresh);
        for e in &self.fresh[start..] {
            if self.kept.len() == MAX_KEPT_EDGES {
                self.kept.pop_front();
                self.edges_dropped += 1;
            }
            self.kept.push_back(*e);
        }
    }
}

impl Board for Rig {
    fn mcu(&self) -> McuKind {
        self.board.mcu()
    }
    fn cycle_hz(&self) -> u64 {
        self.board.cycle_hz()
    }
    fn cycles(&self) -> u64 {
        self.board.cycles()
    }
    fn run_until(&mut self, cycle: u64) -> Result<BoardStop, EmuError> {
        loop {
            let target = cycle.min(self.next_tick);
            let stop = self.board.run_until(target)?;
            self.collect_edges();
            let now = self.board.cycles();
            if let Some(world) = self.world.as_mut()
                && now >= self.next_tick
            {
                let now_s = now as f64 / self.board.cycle_hz() as f64;
                world.tick(self.board.as_mut(), now_s, &self.fresh)?;
                self.fresh.clear();
                // A reset or a long instruction may have carried the board past several ticks:
                // the next tick is the first one still ahead.
                self.next_tick = self.next_tick.saturating_add(self.tick_cycles).max(now + 1);
            }
            if self.world.is_none() {
                self.fresh.clear();
            }
            if stop != BoardStop::CycleLimit || now >= cycle {
                return Ok(stop);
            }
        }
    }
    fn reset(&mut self) {
        self.board.reset();
        // Edges from before the reset carry cycles of the old count; the world reads the pins afresh.
        self.collect_edges();
        self.fresh.clear();
        self.next_tick = self.board.cycles().saturating_add(self.tick_cycles);
        if let Some(world) = self.world.as_mut() {
            // A world that cannot re-wire after a reset leaves the inputs as they were.
            let _ = world.attach(self.board.as_mut());
        }
    }
    fn fill_power_on_ram(&mut self, ram: crate::power_on_ram::PowerOnRam) {
        self.board.fill_power_on_ram(ram);
    }
    fn drain_uart_output(&mut self, out: &mut Vec<(u64, u8)>) {
        self.board.drain_uart_output(out);
    }
    fn flush_uart_tx(&mut self) {
        self.board.flush_uart_tx();
    }
    fn push_uart_input(&mut self, bytes: &[u8]) {
        self.board.push_uart_input(bytes);
    }
    fn uart_input_pending(&self) -> usize {
        self.board.uart_input_pending()
    }
    fn uart_baud(&self) -> f64 {
        self.board.uart_baud()
    }
    fn drain_pin_edges(&mut self, out: &mut Vec<PinEdge>) {
        self.collect_edges();
        out.extend(self.kept.drain(..));
    }
    fn set_pin(&mut self, pin: Pin, high: bool) -> Result<(), EmuError> {
        self.board.set_pin(pin, high)
    }
    fn release_pin(&mut self, pin: Pin) -> Result<(), EmuError> {
        self.board.release_pin(pin)
    }
    fn pin_level(&self, pin: Pin) -> Result<bool, EmuError> {
        self.board.pin_level(pin)
    }
    fn set_adc_voltage(&mut self, channel: u8, volts: f64) -> Result<(), EmuError> {
        self.board.set_adc_voltage(channel, volts)
    }
    fn eeprom(&self) -> &[u8] {
        self.board.eeprom()
    }
    fn load_eeprom(&mut self, data: &[u8]) -> Result<(), EmuError> {
        self.board.load_eeprom(data)
    }
    fn eeprom_writes(&self) -> u64 {
        self.board.eeprom_writes()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::board::PortName;
    use crate::pic14::Pic16f877;

    /// Drives RB0 to the parity of its tick count, so the test sees both the tick rate and the input.
    #[derive(Debug, Default)]
    struct Toggler {
        ticks: u64,
        attached: u32,
    }

    impl WiredWorld for Toggler {
        fn name(&self) -> &'static str {
            "toggler"
        }
        fn tick_seconds(&self) -> f64 {
            1e-3
        }
        fn attach(&mut self, board: &mut dyn Board) -> Result<(), EmuError> {
            self.attached += 1;
            board.set_pin(Pin::new(PortName::B, 0), false)
        }
        fn tick(&mut self, board: &mut dyn Board, _now_s: f64, _edges: &[PinEdge]) -> Result<(), EmuError> {
            self.ticks += 1;
            board.set_pin(Pin::new(PortName::B, 0), self.ticks % 2 == 1)
        }
        fn as_any(&self) -> &dyn Any {
            self
        }
    }

    #[test]
    fn a_rig_ticks_its_world_once_per_period_of_emulated_time() {
        // Erased PIC flash (0x3FFF) is ADDLW 0xFF: the core runs on harmlessly.
        let mut rig = Rig::wired(Box::new(Pic16f877::new()), Box::new(Toggler::default())).unwrap();
        rig.run_until(10_500).unwrap(); // 10.5 ms at 1 us a cycle
        let world = rig.world().unwrap().as_any().downcast_ref::<Toggler>().unwrap();
        assert_eq!((world.ticks, world.attached), (10, 1));
        assert!(!rig.pin_level(Pin::new(PortName::B, 0)).unwrap());
        rig.run_until(11_000).unwrap();
        assert!(rig.pin_level(Pin::new(PortName::B, 0)).unwrap());
        rig.reset();
        assert_eq!(rig.world().unwrap().as_any().downcast_ref::<Toggler>().unwrap().attached, 2);
    }
}
