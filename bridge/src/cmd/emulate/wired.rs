//! `--world`: a simulated robot wired to the emulated board's pins, ticked after every chunk of the
//! run (pin changes are applied at their own cycles, so the chunk's length changes nothing).
use anyhow::{Context, Result};
use tether_emulator::board::{Board, PinEdge};
use tether_emulator::world::{WIRED_WORLDS, WiredWorld, wired_world};

/// A world and the pin changes handed to it.
pub(super) struct Wired {
    world: Box<dyn WiredWorld>,
    edges: Vec<PinEdge>,
}

impl Wired {
    /// The world called `name`, attached to `board` (its inputs set before the first instruction).
    pub(super) fn new(name: &str, board: &mut dyn Board, seed: u64) -> Result<Self> {
        let mut world = wired_world(name, board.mcu(), seed).with_context(|| {
            format!("--world {name}: the worlds are {}", WIRED_WORLDS.join(", "))
        })?;
        world
            .attach(board)
            .with_context(|| format!("wiring {name} to the board"))?;
        Ok(Self {
            world,
            edges: Vec::new(),
        })
    }

    /// The board has run on: move the world to its time.
    pub(super) fn tick(&mut self, board: &mut dyn Board) -> Result<()> {
        self.edges.clear();
        board.drain_pin_edges(&mut self.edges);
        let now = board.seconds();
        self.world
            .tick(board, now, &self.edges)
            .context("the wired world")
    }

    /// The board was reset: the world sets its inputs again (the robot stays where it is).
    pub(super) fn reattach(&mut self, board: &mut dyn Board) -> Result<()> {
        self.edges.clear();
        board.drain_pin_edges(&mut self.edges);
        self.world
            .attach(board)
            .context("re-wiring the world after a reset")
    }

    /// The world's figures on one line, for stderr at the end of a run.
    pub(super) fn summary(&self) -> String {
        let figures: Vec<String> = self
            .world
            .metrics()
            .iter()
            .map(|(n, v)| format!("{n} {v:.1}"))
            .collect();
        format!("tether: {}: {}", self.world.name(), figures.join(", "))
    }
}
