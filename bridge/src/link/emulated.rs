//! An emulated board in this process (ATmega328P or PIC16F877, bare or wired to a robot world),
//! reached through its UART as a host reaches a real one.

use super::board_image::{load_avr, load_board};
use super::profile::Shaper;
use super::{Link, LinkError, LinkProfile};
use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::time::Duration;
use tether_emulator::avr::Atmega328p;
use tether_emulator::board::{Board, BoardStop, McuKind};
use tether_emulator::world::{Rig, WiredWorld};

/// Cycles the board runs between two looks at its UART while the host waits, at least: 25 us at
/// 16 MHz, a quarter of a byte at 115200 baud, so a reply is seen within a fraction of a byte of its
/// last bit.
const STEP_DIVISOR: u64 = 40_000;
/// Bit times in a byte on the wire (8N1).
const BITS_PER_BYTE: f64 = 10.0;
/// Looks at the UART per byte time at the firmware's baud: slower links (the PIC's 19200 baud) need
/// no finer steps than a quarter of their own byte.
const LOOKS_PER_BYTE: f64 = 4.0;
/// Longest run between two looks at the UART while nobody waits for a byte ([`Link::pause`]): 10 ms.
/// Device bytes carry the cycle they ended, so the look's grain changes no timing; it only bounds what
/// piles up between two looks.
const PAUSE_STEPS_PER_SECOND: u64 = 100;
/// Bytes from the device kept for the host at most; beyond this the oldest are dropped and counted
/// (a host that never reads must not grow memory without bound).
const MAX_TO_HOST: usize = 1 << 16;

/// An emulated board behind a link profile.
///
/// The board is a [`Rig`]: either MCU through the [`Board`] trait, with or without a robot world
/// wired to its pins, which then moves as emulated time passes. Its clock is the board's cycle
/// counter. Time passes only in [`Link::read`] (until a byte is readable or the timeout) and
/// [`Link::pause`]; writing takes no time. So a session over it is deterministic, and runs as fast
/// as the emulator: a sleeping io-server between requests costs almost nothing. Bytes the host
/// writes enter the firmware's RX pin back to back at the firmware's own baud, after the profile's
/// delay; bytes the firmware sends are readable when the profile says.
#[derive(Debug)]
pub struct EmulatedLink {
    rig: Rig,
    image: PathBuf,
    shaper: Shaper,
    /// Host bytes not yet on the RX pin: (cycle due, byte).
    to_device: VecDeque<(u64, u8)>,
    /// Device bytes not yet read: (cycle readable, byte).
    to_host: VecDeque<(u64, u8)>,
    /// The shortest run between two looks at the UART, cycles.
    min_step: u64,
    /// Device bytes dropped because the host did not read them.
    overflowed: u64,
    /// Cycles run by earlier boots (before a replug reset the board's counter), so the link's clock
    /// never goes back.
    offset: u64,
    /// Scratch for the board's output.
    scratch: Vec<(u64, u8)>,
}

impl EmulatedLink {
    /// A link to an ATmega328P `board` (flash loaded, just reset) with `profile`; `seed` drives the
    /// profile's dice. `image` names it in messages.
    pub fn new(board: Atmega328p, image: impl AsRef<Path>, profile: LinkProfile, seed: u64) -> Self {
        Self::over_rig(Rig::bare(Box::new(board)), image, profile, seed)
    }

    /// A link to a rig: any board, bare or wired to a world.
    pub fn over_rig(rig: Rig, image: impl AsRef<Path>, profile: LinkProfile, seed: u64) -> Self {
        let clock = rig.cycle_hz();
        Self {
            rig,
            image: image.as_ref().to_path_buf(),
            shaper: Shaper::new(profile, clock, seed),
            to_device: VecDeque::new(),
            to_host: VecDeque::new(),
            min_step: (clock / STEP_DIVISOR).max(1),
            overflowed: 0,
            offset: 0,
            scratch: Vec::new(),
        }
    }

    /// Loads an ELF or HEX image into a new 16 MHz ATmega328P and links to it.
    pub fn open_image(image: impl AsRef<Path>, profile: LinkProfile, seed: u64) -> Result<Self, LinkError> {
        let path = image.as_ref();
        Ok(Self::new(load_avr(path)?, path, profile, seed))
    }

    /// Loads `image` into a new board of `mcu` (an ELF or HEX for the ATmega328P, a gplink HEX for the
    /// PIC16F877) and links to it, with no world wired.
    pub fn open(mcu: McuKind, image: impl AsRef<Path>, profile: LinkProfile, seed: u64) -> Result<Self, LinkError> {
        let path = image.as_ref();
        Ok(Self::over_rig(Rig::bare(load_board(mcu, path)?), path, profile, seed))
    }

    /// As [`EmulatedLink::open`], with `world` wired to the board's pins (it sets its inputs before
    /// the firmware's first instruction). Read the world back with [`EmulatedLink::world`].
    pub fn with_world(
        mcu: McuKind,
        image: impl AsRef<Path>,
        world: Box<dyn WiredWorld>,
        profile: LinkProfile,
        seed: u64,
    ) -> Result<Self, LinkError> {
        let path = image.as_ref();
        let rig = Rig::wired(load_board(mcu, path)?, world)?;
        Ok(Self::over_rig(rig, path, profile, seed))
    }

    /// The MCU emulated.
    pub fn mcu(&self) -> McuKind {
        self.rig.mcu()
    }

    /// The board (through the rig, so a wired world moves with it), to set inputs the world does not
    /// own (ADC voltages, pins) or inspect its outputs.
    pub fn board(&self) -> &dyn Board {
        &self.rig
    }

    /// The board, mutable.
    pub fn board_mut(&mut self) -> &mut dyn Board {
        &mut self.rig
    }

    /// The rig: the board and its world.
    pub fn rig(&self) -> &Rig {
        &self.rig
    }

    /// The rig, mutable (to put a robot back at its start between phases, through
    /// [`Rig::world_mut`]).
    pub fn rig_mut(&mut self) -> &mut Rig {
        &mut self.rig
    }

    /// The wired world, if any (its metrics: position, contacts, steps).
    pub fn world(&self) -> Option<&dyn WiredWorld> {
        self.rig.world()
    }

    /// Bytes lost on the way: (by the profile's loss, device bytes the host left unread too long).
    pub fn lost(&self) -> (u64, u64) {
        (self.shaper.lost, self.overflowed)
    }

    /// Cycles in `d`, rounded up, so any wait longer than zero lets at least one cycle pass.
    fn cycle_of(&self, d: Duration) -> u64 {
        let cycles = (d.as_nanos() * u128::from(self.rig.cycle_hz())).div_ceil(1_000_000_000);
        u64::try_from(cycles).unwrap_or(u64::MAX)
    }

    /// Cycles between two looks at the UART: the larger of the fixed floor and a quarter of a byte
    /// at the firmware's current baud (so a 19200-baud PIC is not stepped 25 cycles at a time).
    fn step(&self) -> u64 {
        let baud = self.rig.uart_baud();
        if baud >= 1.0 {
            let quarter = self.rig.cycle_hz() as f64 * BITS_PER_BYTE / baud / LOOKS_PER_BYTE;
            self.min_step.max(quarter as u64)
        } else {
            self.min_step
        }
    }

    /// Runs the board to `target`, feeding it host bytes when they are due and collecting its output;
    /// returns early once a device byte is readable if `until_readable`.
    fn advance(&mut self, target: u64, until_readable: bool) -> Result<(), LinkError> {
        let step = if until_readable { self.step() } else { (self.rig.cycle_hz() / PAUSE_STEPS_PER_SECOND).max(1) };
        loop {
            let now = self.rig.cycles();
            self.feed_due(now);
            if until_readable && self.readable(now) > 0 {
                return Ok(());
            }
            if now >= target {
                return Ok(());
            }
            let mut next = target.min(now.saturating_add(step));
            if let Some(&(due, _)) = self.to_device.front() {
                next = next.min(due.max(now + 1));
            }
            match self.rig.run_until(next)? {
                BoardStop::Halted => {
                    self.rig.flush_uart_tx();
                    self.collect();
                    return Err(LinkError::FirmwareStopped { cycle: self.rig.cycles() });
                }
                // A watchdog reset or BREAK: the chip runs on, as a real one does.
                _ => self.collect(),
            }
        }
    }

    fn feed_due(&mut self, now: u64) {
        let mut burst = Vec::new();
        while let Some(&(due, byte)) = self.to_device.front() {
            if due > now {
                break;
            }
            burst.push(byte);
            self.to_device.pop_front();
        }
        if !burst.is_empty() {
            self.rig.push_uart_input(&burst);
        }
    }

    fn collect(&mut self) {
        self.scratch.clear();
        self.rig.drain_uart_output(&mut self.scratch);
        for &(stamp, byte) in &self.scratch {
            if let Some(visible) = self.shaper.host_visible(stamp) {
                if self.to_host.len() >= MAX_TO_HOST {
                    self.to_host.pop_front();
                    self.overflowed += 1;
                }
                self.to_host.push_back((visible, byte));
            }
        }
    }

    fn readable(&self, now: u64) -> usize {
        self.to_host.iter().take_while(|(v, _)| *v <= now).count()
    }
}

impl Link for EmulatedLink {
    fn read(&mut self, buf: &mut [u8], timeout: Duration) -> Result<usize, LinkError> {
        let deadline = self.rig.cycles().saturating_add(self.cycle_of(timeout));
        self.advance(deadline, true)?;
        let now = self.rig.cycles();
        let n = self.readable(now).min(buf.len());
        for (slot, (_, byte)) in buf.iter_mut().zip(self.to_host.drain(..n)) {
            *slot = byte;
        }
        Ok(n)
    }

    fn write(&mut self, bytes: &[u8]) -> Result<(), LinkError> {
        let now = self.rig.cycles();
        for &byte in bytes {
            if let Some(due) = self.shaper.device_due(now) {
                self.to_device.push_back((due, byte));
            }
        }
        self.feed_due(now);
        Ok(())
    }

    fn now(&self) -> Duration {
        let hz = u128::from(self.rig.cycle_hz());
        let nanos = u128::from(self.offset + self.rig.cycles()) * 1_000_000_000 / hz;
        Duration::from_nanos(u64::try_from(nanos).unwrap_or(u64::MAX))
    }

    fn pause(&mut self, duration: Duration) {
        let target = self.rig.cycles().saturating_add(self.cycle_of(duration));
        // An emulator error here shows up again on the next read, where it can be returned.
        let _ = self.advance(target, false);
    }

    fn discard_input(&mut self) -> Result<(), LinkError> {
        let n = self.readable(self.rig.cycles());
        self.to_host.drain(..n);
        Ok(())
    }

    /// Replugging an Uno's USB cable power-cycles it: the board resets (flash and EEPROM kept) and the
    /// bytes in flight are lost. Its clock keeps running. A wired world stays as it was (the robot
    /// does not move when its MCU resets) and sets the board's inputs again.
    fn reopen(&mut self) -> Result<(), LinkError> {
        self.offset += self.rig.cycles();
        self.rig.reset();
        self.scratch.clear();
        self.rig.drain_uart_output(&mut self.scratch);
        self.scratch.clear();
        self.to_device.clear();
        self.to_host.clear();
        self.shaper.restart();
        Ok(())
    }

    fn describe(&self) -> String {
        format!("emulated:{}:{}", self.rig.mcu().name(), self.image.display())
    }

    fn baud(&self) -> Option<u32> {
        let baud = self.rig.uart_baud();
        (baud >= 1.0).then(|| baud.round() as u32)
    }
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(self)
    }
}
