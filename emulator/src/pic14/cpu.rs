//! The midrange core: W, STATUS, FSR, PCLATH, PC, the 8-level hardware stack, program memory and the
//! cycle counter, and the batch loop that runs pre-decoded instructions against a [`Bus`].
//!
//! Timing model (PIC16F87X datasheet, section 13 "Instruction Set Summary"): one instruction cycle
//! (4 oscillator clocks) per instruction, two when the PC is changed (GOTO, CALL, RETURN, RETLW, RETFIE,
//! a write to PCL) or a skip is taken. An interrupt is taken between instructions when the bus reports
//! one (GIE and an enabled flag): the PC is pushed, GIE cleared and execution continues at 0x0004. The
//! instruction that starts in the cycle the request arises still runs; the handler's first instruction
//! starts at the next instruction boundary, but no earlier than 2 cycles after the request (so 1 extra
//! cycle after a one-cycle instruction, none after a two-cycle one that ends late enough), which is
//! what gpsim does and fits the datasheet's "the latency is the same for one or two cycle
//! instructions" (section 12.10).
//!
//! The hardware stack is a circular buffer of 8 return addresses with no pointer visible to software:
//! a 9th push overwrites the oldest entry, on silicon and here. The core counts every such overflow
//! (and every pop of an empty stack) in [`StackReport`] so a budget report can show them, and stops
//! with [`CoreError::StackOverflow`] instead when [`Cpu::stop_on_stack_overflow`] is set.

use core::fmt;

use crate::pic14::bus::Bus;
use crate::pic14::decode::{WORD_MASK, decode};
use crate::pic14::error::CoreError;
use crate::pic14::execute::Regs;
use crate::pic14::instr::Instr;
use crate::pic14::op::Op;
use crate::pic14::regs::{config, status};

/// Program memory of the PIC16F877 in 14-bit words (8K).
pub const FLASH_WORDS: usize = 8 * 1024;
/// Mask of the 13-bit program counter.
pub const PC_MASK: u16 = (FLASH_WORDS - 1) as u16;
/// Depth of the hardware stack.
pub const STACK_LEVELS: usize = 8;
/// The interrupt vector.
pub const INTERRUPT_VECTOR: u16 = 0x0004;
/// Cycles from an interrupt request to the handler's first instruction, at the least.
pub const INTERRUPT_LATENCY_CYCLES: u64 = 2;
/// Erased program memory reads as all ones (ADDLW 0xFF).
pub const ERASED_WORD: u16 = 0x3FFF;
/// PCLATH is 5 bits wide; the upper 3 read as 0.
pub const PCLATH_MASK: u8 = 0x1F;

/// Whether the core executes or is halted by SLEEP.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CpuState {
    /// Executing instructions.
    Running,
    /// Halted by SLEEP until a wake-up (an enabled interrupt flag, a watchdog time-out, a reset).
    Sleeping,
}

/// Why [`Cpu::run`] or [`Cpu::step`] returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// `cycles` reached the limit or the bus's deadline: service peripherals and call again.
    Deadline,
    /// The core sleeps and nothing wakes it yet: advance time to the next event and call again.
    Sleeping,
    /// [`Cpu::step`] only: one instruction, or one interrupt entry, ran.
    Stepped,
    /// The PC is at [`Cpu::break_pc`] (the instruction there has not run).
    Breakpoint,
}

/// [`Cpu::break_pc`] when no breakpoint is set: outside the 13-bit PC's range.
pub const NO_BREAK: u16 = 0xFFFF;

/// What the hardware stack went through, for budget reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StackReport {
    /// Return addresses held now (0..=8).
    pub depth: u8,
    /// The deepest the stack has been since reset (8 at most: a 9th push is an overflow).
    pub peak_depth: u8,
    /// Pushes made while all 8 levels were in use: each overwrote the oldest return address.
    pub overflows: u64,
    /// Pops made while the stack was empty (RETURN without CALL): each returned a stale address.
    pub underflows: u64,
}

/// The PIC16F877 core. Program memory is private because its decoded copy must stay in step with it.
#[derive(Clone)]
pub struct Cpu {
    /// The working register.
    pub w: u8,
    /// STATUS (bits in [`crate::pic14::regs::status`]).
    pub status: u8,
    /// FSR, the indirect address (with STATUS.IRP as bit 8).
    pub fsr: u8,
    /// PCLATH (5 bits).
    pub pclath: u8,
    /// Program counter, 13 bits (word address).
    pub pc: u16,
    /// Cycles since power-on (instruction cycles: 1 us each at 4 MHz). The board advances it in SLEEP.
    pub cycles: u64,
    /// Running or sleeping.
    pub state: CpuState,
    /// Stop with [`CoreError::StackOverflow`] rather than wrap when a 9th return address is pushed.
    pub stop_on_stack_overflow: bool,
    /// Set when the core wakes from SLEEP: the instruction after SLEEP runs before an interrupt is
    /// taken (datasheet 12.13.1).
    pub irq_delay: bool,
    /// [`Cpu::run`] returns [`Stop::Breakpoint`] before executing the instruction at this address
    /// ([`NO_BREAK`]: never).
    pub break_pc: u16,
    stack: [u16; STACK_LEVELS],
    /// Index of the next free stack slot (wraps at 8).
    stack_top: u8,
    report: StackReport,
    config: u16,
    flash: Box<[u16; FLASH_WORDS]>,
    decoded: Box<[Instr; FLASH_WORDS]>,
    /// The run loop's specialised forms of `decoded` (crate::pic14::op), kept in step with it.
    ops: Box<[Op; FLASH_WORDS]>,
}

impl fmt::Debug for Cpu {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Cpu")
            .field("pc", &format_args!("{:#06x}", self.pc))
            .field("w", &format_args!("{:#04x}", self.w))
            .field("status", &format_args!("{:#010b}", self.status))
            .field("fsr", &format_args!("{:#04x}", self.fsr))
            .field("pclath", &format_args!("{:#04x}", self.pclath))
            .field("cycles", &self.cycles)
            .field("state", &self.state)
            .field("stack", &self.report)
            .finish_non_exhaustive()
    }
}

impl Default for Cpu {
    fn default() -> Self {
        Self::new()
    }
}

impl Cpu {
    /// A core with erased program memory and an erased configuration word, powered on at cycle 0.
    pub fn new() -> Self {
        let mut cpu = Self {
            w: 0,
            status: status::POWER_ON,
            fsr: 0,
            pclath: 0,
            pc: 0,
            cycles: 0,
            state: CpuState::Running,
            stop_on_stack_overflow: false,
            irq_delay: false,
            break_pc: NO_BREAK,
            stack: [0; STACK_LEVELS],
            stack_top: 0,
            report: StackReport::default(),
            config: config::ERASED,
            flash: Box::new([ERASED_WORD; FLASH_WORDS]),
            decoded: Box::new([decode(ERASED_WORD); FLASH_WORDS]),
            ops: Box::new([Op::Generic; FLASH_WORDS]),
        };
        cpu.predecode();
        cpu
    }

    /// Replaces program memory with `words` (from address 0; the rest erased) and pre-decodes it. Bits
    /// above 13 are dropped. Does not reset the core.
    pub fn load_flash(&mut self, words: &[u16]) -> Result<(), CoreError> {
        if words.len() > FLASH_WORDS {
            return Err(CoreError::ImageTooLarge { len: words.len(), capacity: FLASH_WORDS });
        }
        for (cell, &w) in self.flash.iter_mut().zip(words) {
            *cell = w & WORD_MASK;
        }
        self.flash[words.len()..].fill(ERASED_WORD);
        self.predecode();
        Ok(())
    }

    /// Writes one program-memory word (a flash self-write) and re-decodes it.
    pub fn write_flash_word(&mut self, addr: u16, word: u16) {
        let i = usize::from(addr & PC_MASK);
        self.flash[i] = word & WORD_MASK;
        self.decoded[i] = decode(word);
        // The word before may fuse with this one.
        let before = (i + FLASH_WORDS - 1) % FLASH_WORDS;
        self.ops[before] = Op::at(&self.decoded[..], before);
        self.ops[i] = Op::at(&self.decoded[..], i);
    }

    /// The program-memory word at `addr` (13 bits used).
    pub fn flash_word(&self, addr: u16) -> u16 {
        self.flash[usize::from(addr & PC_MASK)]
    }

    /// The decoded instruction at `addr` (13 bits used).
    pub fn instr_at(&self, addr: u16) -> Instr {
        self.decoded[usize::from(addr & PC_MASK)]
    }

    /// The configuration word (0x2007), as the image set it; erased (0x3FFF) by default.
    pub fn config(&self) -> u16 {
        self.config
    }

    /// Sets the configuration word (only its 14 bits).
    pub fn set_config(&mut self, word: u16) {
        self.config = word & WORD_MASK;
    }

    /// What the hardware stack went through since reset.
    pub fn stack_report(&self) -> StackReport {
        self.report
    }

    /// The return addresses on the stack, oldest first (at most 8).
    pub fn stack(&self) -> impl Iterator<Item = u16> + '_ {
        let depth = usize::from(self.report.depth);
        let top = usize::from(self.stack_top);
        (0..depth).map(move |i| self.stack[(top + STACK_LEVELS - depth + i) % STACK_LEVELS])
    }

    fn predecode(&mut self) {
        for (d, &w) in self.decoded.iter_mut().zip(self.flash.iter()) {
            *d = decode(w);
        }
        for pc in 0..FLASH_WORDS {
            self.ops[pc] = Op::at(&self.decoded[..], pc);
        }
    }

    /// The decoded word at `pc` (13 bits used), for the run loop.
    #[inline(always)]
    pub(crate) fn decoded_at(&self, pc: u16) -> Instr {
        self.decoded[usize::from(pc & PC_MASK)]
    }

    /// The specialised form at `pc` (13 bits used), for the run loop.
    #[inline(always)]
    pub(crate) fn op_at(&self, pc: u16) -> Op {
        self.ops[usize::from(pc & PC_MASK)]
    }

    /// Power-on reset: PC 0, STATUS 0001 1000, PCLATH, FSR and W 0, stack emptied and its report
    /// cleared, running. Program memory, the configuration word and the cycle counter are kept.
    pub fn power_on_reset(&mut self) {
        self.w = 0;
        self.fsr = 0;
        self.status = status::POWER_ON;
        self.reset_common();
        self.report = StackReport::default();
    }

    /// A watchdog time-out while running (datasheet Table 12-4, "WDT Reset": STATUS 0000 1uuu): PC 0,
    /// PCLATH 0, TO cleared, PD set, banks 0; W and FSR unchanged.
    pub fn watchdog_reset(&mut self) {
        self.status = (self.status & (status::Z | status::DC | status::C)) | status::PD;
        self.reset_common();
    }

    /// A watchdog time-out in SLEEP wakes the core without a reset (Table 12-4, "WDT Wake-up":
    /// STATUS uuu0 0uuu): it goes on after the SLEEP instruction.
    pub fn watchdog_wake(&mut self) {
        self.status &= !(status::TO | status::PD);
        self.state = CpuState::Running;
        self.irq_delay = true;
    }

    fn reset_common(&mut self) {
        self.pc = 0;
        self.pclath = 0;
        self.state = CpuState::Running;
        self.irq_delay = false;
        self.stack_top = 0;
        self.report.depth = 0;
    }

    /// Runs until `cycles >= min(limit, bus.deadline())` (checked before every instruction: one that
    /// starts before the limit finishes past it) or the core sleeps with nothing to wake it.
    pub fn run<B: Bus>(&mut self, bus: &mut B, limit: u64) -> Result<Stop, CoreError> {
        if self.state == CpuState::Sleeping && !self.try_wake(bus) {
            return Ok(Stop::Sleeping);
        }
        // Kept in a register for the loop; only callers change it, between runs.
        let break_pc = self.break_pc;
        // The instruction after a wake-up runs before any interrupt is taken; handled here so the hot
        // loop never reads or writes `irq_delay`.
        if self.irq_delay {
            if self.cycles >= limit.min(bus.deadline()) {
                return Ok(Stop::Deadline);
            }
            if self.pc == break_pc {
                return Ok(Stop::Breakpoint);
            }
            self.irq_delay = false;
            self.step_instruction(bus)?;
            if self.state == CpuState::Sleeping {
                return Ok(Stop::Sleeping);
            }
        }
        // The breakpoint is an `Op::Break` in the table for this run (so the loop needs no test of its
        // own), and the word before it runs unfused, so a fused pair never steps over it.
        if break_pc > PC_MASK {
            return self.run_ops(bus, limit);
        }
        let at = usize::from(break_pc);
        let before = (at + FLASH_WORDS - 1) % FLASH_WORDS;
        let saved = (self.ops[at], self.ops[before]);
        self.ops[before] = Op::plain(self.decoded[before]);
        self.ops[at] = Op::Break;
        let stop = self.run_ops(bus, limit);
        (self.ops[at], self.ops[before]) = saved;
        stop
    }

    /// Runs the instruction at the PC through the general path.
    fn step_instruction<B: Bus>(&mut self, bus: &mut B) -> Result<(), CoreError> {
        let mut r = Regs::of(self);
        let instr = self.decoded_at(self.pc);
        let done = self.execute(&mut r, bus, instr, self.pc, self.cycles);
        r.store_to(self);
        (self.pc, self.cycles) = done?;
        Ok(())
    }

    /// Executes one instruction or takes one interrupt, ignoring limits and deadlines. A sleeping core
    /// wakes if it can (and the next step runs the instruction after SLEEP); else nothing is done.
    pub fn step<B: Bus>(&mut self, bus: &mut B) -> Result<Stop, CoreError> {
        if self.state == CpuState::Sleeping {
            return Ok(if self.try_wake(bus) { Stop::Stepped } else { Stop::Sleeping });
        }
        if bus.interrupt_pending() && !self.irq_delay && bus.interrupt_since() < self.cycles {
            self.enter_interrupt(bus)?;
            return Ok(Stop::Stepped);
        }
        self.irq_delay = false;
        self.step_instruction(bus)?;
        Ok(if self.state == CpuState::Sleeping { Stop::Sleeping } else { Stop::Stepped })
    }

    /// While sleeping: an enabled interrupt flag wakes the core, whatever GIE says; the instruction after
    /// SLEEP (already at the PC) runs first, then the interrupt is taken if GIE is set.
    fn try_wake<B: Bus>(&mut self, bus: &mut B) -> bool {
        if !bus.wake_pending() {
            return false;
        }
        self.state = CpuState::Running;
        self.irq_delay = true;
        true
    }

    pub(crate) fn enter_interrupt<B: Bus>(&mut self, bus: &mut B) -> Result<(), CoreError> {
        self.push(self.pc, self.pc)?;
        bus.interrupt_entered(self.cycles);
        self.pc = INTERRUPT_VECTOR;
        self.cycles = self.cycles.max(bus.interrupt_since() + INTERRUPT_LATENCY_CYCLES);
        Ok(())
    }

    /// Pushes a return address for the instruction (or interrupt entry) at `pc`; a 9th level overwrites
    /// the oldest and is counted (or refused, naming `pc`).
    #[inline(always)]
    pub(crate) fn push(&mut self, ret: u16, pc: u16) -> Result<(), CoreError> {
        if usize::from(self.report.depth) == STACK_LEVELS {
            if self.stop_on_stack_overflow {
                return Err(CoreError::StackOverflow { pc });
            }
            self.report.overflows += 1;
        } else {
            self.report.depth += 1;
            self.report.peak_depth = self.report.peak_depth.max(self.report.depth);
        }
        self.stack[usize::from(self.stack_top) % STACK_LEVELS] = ret & PC_MASK;
        self.stack_top = (self.stack_top + 1) % STACK_LEVELS as u8;
        Ok(())
    }

    /// Pops a return address; popping an empty stack returns what the slot holds and is counted.
    #[inline(always)]
    pub(crate) fn pop(&mut self) -> u16 {
        if self.report.depth == 0 {
            self.report.underflows += 1;
        } else {
            self.report.depth -= 1;
        }
        self.stack_top = (self.stack_top + STACK_LEVELS as u8 - 1) % STACK_LEVELS as u8;
        self.stack[usize::from(self.stack_top) % STACK_LEVELS]
    }
}
