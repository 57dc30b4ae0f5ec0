//! The ATmega328P core: register file, SREG, SP, PC, flash and the cycle counter, and the batch loop
//! that runs pre-decoded instructions against a [`Bus`].
//!
//! Timing model (datasheet "Instruction Execution Timing", "Interrupt Response Time"):
//! - every instruction takes its datasheet cycle count for a device with a 16-bit PC (`crate::avr::execute`
//!   lists them per instruction);
//! - an interrupt is taken between instructions, when SREG.I is set and the bus reports one pending. Entry
//!   takes 4 cycles: the PC is pushed (low byte first, so the high byte sits at the lower address), I is
//!   cleared and execution continues at the vector, word address `2 * vector` (2-word vectors). Waking from
//!   sleep adds 4 cycles before that (the board adds any start-up time of the sleep mode itself);
//! - the instruction after SEI, and one instruction after RETI, always run before an interrupt is taken
//!   (a plain `OUT SREG` that sets I has no such delay);
//! - a sleeping core wakes only for an interrupt it will take (SREG.I set), like simavr and like the
//!   `cli; sleep` idiom assumes; with I clear it stays asleep and `run` returns [`Stop::Sleeping`].

use core::fmt;

use crate::avr::bus::Bus;
use crate::avr::decode::decode;
use crate::avr::error::CoreError;
use crate::avr::instr::Instr;
use crate::avr::sreg;

/// Flash size of the ATmega328P in bytes (32 KB).
pub const FLASH_BYTES: usize = 32 * 1024;
/// Flash size in 16-bit words; also the number of decoded entries.
pub const FLASH_WORDS: usize = FLASH_BYTES / 2;
/// RAMEND: last SRAM address, where SP points after reset.
pub const RAMEND: u16 = 0x08FF;
/// Data-space address of SPL (I/O 0x3D).
pub const SPL: u16 = 0x5D;
/// Data-space address of SPH (I/O 0x3E).
pub const SPH: u16 = 0x5E;
/// Data-space address of SREG (I/O 0x3F).
pub const SREG: u16 = 0x5F;
/// Offset of the I/O space in the data space: IN/OUT address `a` is data address `a + 0x20`.
pub const IO_OFFSET: u16 = 0x20;
/// Number of general-purpose registers, mapped at data addresses 0x00..=0x1F.
pub const REGISTERS: u16 = 32;
/// Erased flash reads as all ones.
const ERASED: u8 = 0xFF;
/// Cycles of interrupt entry (push PC, clear I, jump to the vector).
pub const INTERRUPT_ENTRY_CYCLES: u64 = 4;
/// Extra cycles when the interrupt wakes the core from sleep.
pub const WAKE_UP_CYCLES: u64 = 4;
/// Flash words per interrupt vector (a JMP each).
const VECTOR_WORDS: u16 = 2;

/// Whether the core is executing or halted by SLEEP.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CpuState {
    /// Executing instructions.
    Running,
    /// Halted by SLEEP (with SMCR.SE set) until an interrupt wakes it.
    Sleeping,
}

/// Why [`Cpu::run`] or [`Cpu::step`] returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// `cycles` reached the limit or the bus's deadline: service peripherals and call again.
    Deadline,
    /// The core sleeps and no interrupt it would take is pending: advance time (set `cycles`) to the
    /// next event and call again. With SREG.I clear nothing can wake it (`cli; sleep`, the end of a run).
    Sleeping,
    /// A BREAK instruction ran (the PC is past it; calling again continues as if it were a NOP, which is
    /// what the chip does with no debugger attached).
    Break,
    /// [`Cpu::step`] only: one instruction, or one interrupt entry, was executed.
    Stepped,
}

/// What one executed instruction asks of the loop around it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Flow {
    /// Go on.
    Next,
    /// SLEEP put the core to sleep.
    Slept,
    /// BREAK.
    Break,
}

/// The ATmega328P core. Fields the board and tests need are public; flash is private because its decoded
/// copy must stay in step with it (load it with [`Cpu::load_flash`]).
#[derive(Clone)]
pub struct Cpu {
    /// r0..r31.
    pub regs: [u8; 32],
    /// SREG (bits in [`crate::avr::sreg`]).
    pub sreg: u8,
    /// Stack pointer (SPH:SPL).
    pub sp: u16,
    /// Program counter as a word address (byte address / 2).
    pub pc: u16,
    /// Cycles since power-on. The board advances it while the core sleeps.
    pub cycles: u64,
    /// Running or sleeping.
    pub state: CpuState,
    /// Set by SEI and RETI: the next instruction runs before any interrupt is taken. Only meaningful
    /// while SREG.I is set (anything that clears I clears it too).
    pub irq_delay: bool,
    /// The vector `interrupt_due` found.
    pending_vector: u8,
    /// Of `cycles`, how many polling-loop skipping ([`crate::avr::idle`]) jumped over instead of
    /// running: what the skip saved, for reports and tests. Never reset by a reset.
    pub skipped_cycles: u64,
    /// The lowest data address a store below SP counts as stray from ([`crate::budget::stray`]);
    /// `u16::MAX` while the watch is off. Kept across resets.
    pub stray_floor: u16,
    /// Stray stores seen since the watch was armed.
    pub stray: crate::budget::StrayWrites,
    /// Flash contents, 32 KB, erased bytes 0xFF. Fixed-size so indexing needs no length load.
    pub(crate) flash: Box<[u8; FLASH_BYTES]>,
    /// `decode` of every flash word (entry `i` decodes word `i` with word `i + 1` as its second word).
    pub(crate) decoded: Box<[Instr; FLASH_WORDS]>,
}

impl fmt::Debug for Cpu {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Cpu")
            .field("pc_bytes", &format_args!("{:#06x}", self.pc_bytes()))
            .field("sp", &format_args!("{:#06x}", self.sp))
            .field("sreg", &format_args!("{:#010b}", self.sreg))
            .field("cycles", &self.cycles)
            .field("state", &self.state)
            .field("regs", &self.regs)
            .finish_non_exhaustive()
    }
}

impl Default for Cpu {
    fn default() -> Self {
        Self::new()
    }
}

impl Cpu {
    /// A core with erased flash, in its reset state, at cycle 0.
    pub fn new() -> Self {
        let mut cpu = Self {
            regs: [0; 32],
            sreg: 0,
            sp: RAMEND,
            pc: 0,
            cycles: 0,
            state: CpuState::Running,
            irq_delay: false,
            pending_vector: 0,
            skipped_cycles: 0,
            stray_floor: u16::MAX,
            stray: crate::budget::StrayWrites::default(),
            flash: Box::new([ERASED; FLASH_BYTES]),
            decoded: Box::new([Instr::Nop; FLASH_WORDS]),
        };
        cpu.predecode();
        cpu
    }

    /// Replaces the flash with `image` (bytes from address 0, little-endian words; the rest erased) and
    /// pre-decodes it. Does not reset the core: call [`Cpu::reset`] to start the program.
    pub fn load_flash(&mut self, image: &[u8]) -> Result<(), CoreError> {
        if image.len() > FLASH_BYTES {
            return Err(CoreError::ImageTooLarge { len: image.len(), capacity: FLASH_BYTES });
        }
        self.flash[..image.len()].copy_from_slice(image);
        self.flash[image.len()..].fill(ERASED);
        self.predecode();
        Ok(())
    }

    /// The flash contents (32 KB).
    pub fn flash_bytes(&self) -> &[u8] {
        &self.flash[..]
    }

    /// The decoded instruction at word address `pc`, if inside flash (for traces and disassembly).
    pub fn instr_at(&self, pc: u16) -> Option<Instr> {
        self.decoded.get(usize::from(pc)).map(|i| i.plain())
    }

    /// The flash word at word address `pc`, if inside flash.
    pub fn word_at(&self, pc: u16) -> Option<u16> {
        let i = usize::from(pc) * 2;
        Some(u16::from_le_bytes([*self.flash.get(i)?, *self.flash.get(i + 1)?]))
    }

    fn predecode(&mut self) {
        for i in 0..FLASH_WORDS {
            let w = u16::from_le_bytes([self.flash[2 * i], self.flash[2 * i + 1]]);
            // A two-word instruction in the last word takes its second word from address 0: the PC wraps
            // on the chip.
            let j = (i + 1) % FLASH_WORDS;
            let next = u16::from_le_bytes([self.flash[2 * j], self.flash[2 * j + 1]]);
            self.decoded[i] = decode(w, next);
        }
        crate::avr::idle::mark_loops(&mut self.decoded);
    }

    /// Reset: PC 0, SREG 0, SP = RAMEND, registers cleared, running. The cycle counter keeps counting
    /// (a watchdog reset does not stop time); flash is kept.
    pub fn reset(&mut self) {
        self.regs = [0; 32];
        self.sreg = 0;
        self.sp = RAMEND;
        self.pc = 0;
        self.state = CpuState::Running;
        self.irq_delay = false;
    }

    /// The program counter as a byte address (as avr-objdump and map files show it).
    pub fn pc_bytes(&self) -> u32 {
        u32::from(self.pc) * 2
    }

    /// Runs until `cycles >= min(limit, bus.deadline())`, or the core sleeps with nothing to wake it, or
    /// BREAK runs. The comparison is made before every instruction (an instruction that starts before
    /// the limit finishes past it); the deadline is read at the start and again after every instruction
    /// or interrupt entry that called the bus, the only way it can move. `bus.pending_interrupt` is asked
    /// before every instruction while SREG.I is set, never while it is clear. An error leaves the PC at
    /// the faulting instruction with its cycles uncounted.
    pub fn run<B: Bus>(&mut self, bus: &mut B, limit: u64) -> Result<Stop, CoreError> {
        loop {
            if self.state == CpuState::Sleeping && !self.try_wake(bus)? {
                return Ok(Stop::Sleeping);
            }
            // PC and cycles live in locals so the fetch of the next instruction does not wait on a store
            // and reload; `execute` still writes them back every instruction for error paths and callers.
            let mut pc = self.pc;
            let mut cycles = self.cycles;
            // The bus's deadline only moves when the bus is called, so it is re-read after every
            // instruction (or interrupt entry) that called it, not before every instruction.
            let mut stop = limit.min(bus.deadline());
            loop {
                if cycles >= stop {
                    return Ok(Stop::Deadline);
                }
                if self.sreg & sreg::I != 0 && self.interrupt_due(bus) {
                    self.enter_interrupt(bus, self.pending_vector)?;
                    pc = self.pc;
                    cycles = self.cycles;
                    stop = limit.min(bus.deadline());
                    continue;
                }
                let Some(&instr) = self.decoded.get(usize::from(pc)) else {
                    return Err(CoreError::PcOutOfFlash { pc: u32::from(pc) * 2 });
                };
                let flow;
                let instr_pc = pc;
                (flow, pc, cycles) = self.execute(bus, instr, pc, cycles)?;
                if instr.touches_bus() {
                    stop = limit.min(bus.deadline());
                }
                match flow {
                    Flow::Next => {}
                    Flow::Slept => break,
                    Flow::Break => return Ok(Stop::Break),
                }
                // A marked branch just jumped back to the head of a possible polling loop. Compiled in
                // only for buses that allow skipping: the check costs the others nothing.
                if B::EVENTS_ONLY_AT_DEADLINE && instr.is_loop_marker() && pc <= instr_pc {
                    self.skip_polling_loop(bus, instr_pc, stop)?;
                    pc = self.pc;
                    cycles = self.cycles;
                    stop = limit.min(bus.deadline());
                }
            }
        }
    }

    /// Executes one instruction, or takes one pending interrupt, ignoring limits and deadlines. A sleeping
    /// core wakes (and enters the handler) if it can, else `Stop::Sleeping` is returned with nothing done.
    pub fn step<B: Bus>(&mut self, bus: &mut B) -> Result<Stop, CoreError> {
        if self.state == CpuState::Sleeping {
            return Ok(if self.try_wake(bus)? { Stop::Stepped } else { Stop::Sleeping });
        }
        if self.sreg & sreg::I != 0 && self.interrupt_due(bus) {
            self.enter_interrupt(bus, self.pending_vector)?;
            return Ok(Stop::Stepped);
        }
        let Some(&instr) = self.decoded.get(usize::from(self.pc)) else {
            return Err(CoreError::PcOutOfFlash { pc: self.pc_bytes() });
        };
        Ok(match self.execute(bus, instr, self.pc, self.cycles)?.0 {
            Flow::Next => Stop::Stepped,
            Flow::Slept => Stop::Sleeping,
            Flow::Break => Stop::Break,
        })
    }

    /// With SREG.I set: is an interrupt to be taken now? (Its vector is left in `pending_vector`.) The
    /// instruction after SEI / RETI is let through first.
    #[inline(always)]
    fn interrupt_due<B: Bus>(&mut self, bus: &mut B) -> bool {
        if self.irq_delay {
            self.irq_delay = false;
            return false;
        }
        match bus.pending_interrupt(self.cycles) {
            Some(vector) => {
                self.pending_vector = vector;
                true
            }
            None => false,
        }
    }

    /// While sleeping: wake for an interrupt that will be taken, spending the wake-up and entry cycles.
    fn try_wake<B: Bus>(&mut self, bus: &mut B) -> Result<bool, CoreError> {
        if self.sreg & sreg::I == 0 {
            return Ok(false);
        }
        let Some(vector) = bus.pending_interrupt(self.cycles) else {
            return Ok(false);
        };
        self.state = CpuState::Running;
        self.cycles += WAKE_UP_CYCLES;
        self.enter_interrupt(bus, vector)?;
        Ok(true)
    }

    /// Interrupt entry: push the PC, clear I, jump to the vector; 4 cycles.
    fn enter_interrupt<B: Bus>(&mut self, bus: &mut B, vector: u8) -> Result<(), CoreError> {
        let start = self.cycles;
        self.push_pc(bus, self.pc, start + 1)?;
        self.sreg &= !sreg::I;
        bus.acknowledge_interrupt(vector, start);
        self.pc = u16::from(vector) * VECTOR_WORDS;
        self.cycles = start + INTERRUPT_ENTRY_CYCLES;
        Ok(())
    }

    /// Reads the data space: registers, SP and SREG here, the rest from the bus at `cycle`.
    #[inline(always)]
    pub(crate) fn read_data<B: Bus>(&mut self, bus: &mut B, addr: u16, cycle: u64) -> Result<u8, CoreError> {
        match addr {
            a if a < REGISTERS => Ok(self.regs[usize::from(a)]),
            SPL => Ok(self.sp as u8),
            SPH => Ok((self.sp >> 8) as u8),
            SREG => Ok(self.sreg),
            _ => bus.read(addr, cycle).map_err(|_| CoreError::DataOutOfRange { pc: self.pc_bytes(), addr }),
        }
    }

    /// Writes the data space: registers, SP and SREG here, the rest to the bus at `cycle`.
    #[inline(always)]
    pub(crate) fn write_data<B: Bus>(
        &mut self,
        bus: &mut B,
        addr: u16,
        value: u8,
        cycle: u64,
    ) -> Result<(), CoreError> {
        match addr {
            a if a < REGISTERS => self.regs[usize::from(a)] = value,
            SPL => self.sp = (self.sp & 0xFF00) | u16::from(value),
            SPH => self.sp = (self.sp & 0x00FF) | (u16::from(value) << 8),
            SREG => {
                self.sreg = value;
                self.irq_delay = false;
            }
            _ => {
                // Free SRAM between the globals and the stack belongs to nobody (PUSH stores at SP itself).
                if addr >= self.stray_floor && addr < self.sp {
                    self.note_stray(addr, cycle);
                }
                bus.write(addr, value, cycle)
                    .map_err(|_| CoreError::DataOutOfRange { pc: self.pc_bytes(), addr })?
            }
        }
        Ok(())
    }

    #[cold]
    #[inline(never)]
    fn note_stray(&mut self, addr: u16, cycle: u64) {
        let write = crate::budget::StrayWrite { addr, pc: Some(self.pc_bytes()), cycle, sp: Some(self.sp) };
        self.stray.note(write);
    }

    /// PUSH: store at SP, then SP - 1.
    #[inline(always)]
    pub(crate) fn push<B: Bus>(&mut self, bus: &mut B, value: u8, cycle: u64) -> Result<(), CoreError> {
        self.write_data(bus, self.sp, value, cycle)?;
        self.sp = self.sp.wrapping_sub(1);
        Ok(())
    }

    /// POP: SP + 1, then load from SP.
    #[inline(always)]
    pub(crate) fn pop<B: Bus>(&mut self, bus: &mut B, cycle: u64) -> Result<u8, CoreError> {
        let addr = self.sp.wrapping_add(1);
        let value = self.read_data(bus, addr, cycle)?;
        self.sp = addr;
        Ok(value)
    }

    /// Pushes a return address: low byte first, so it ends up high byte at the lower address.
    #[inline(always)]
    pub(crate) fn push_pc<B: Bus>(&mut self, bus: &mut B, pc: u16, cycle: u64) -> Result<(), CoreError> {
        self.push(bus, pc as u8, cycle)?;
        self.push(bus, (pc >> 8) as u8, cycle + 1)
    }

    /// Pops a return address pushed by [`Cpu::push_pc`].
    #[inline(always)]
    pub(crate) fn pop_pc<B: Bus>(&mut self, bus: &mut B, cycle: u64) -> Result<u16, CoreError> {
        let hi = self.pop(bus, cycle)?;
        let lo = self.pop(bus, cycle + 1)?;
        Ok(u16::from_le_bytes([lo, hi]))
    }
}
