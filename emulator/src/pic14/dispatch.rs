//! The hot loop: runs the specialised forms of [`crate::pic14::op`] with W, STATUS, FSR, PCLATH, the
//! PC and the cycle counter in locals, until the limit, the bus's deadline, SLEEP or the breakpoint.
//!
//! Per instruction the loop makes one test against the limit and one against [`Bus::due`] (which folds
//! the bus's deadline and a pending interrupt into one field), loads the [`Op`] and jumps to its arm.
//! Each arm is the general instruction's semantics (the ALU functions of [`crate::pic14::execute`]) with
//! the addressing decided at load, so a direct access costs no banking tests beyond RP1:RP0 and a
//! STATUS test none at all. What the table does not specialise runs through the general
//! [`Cpu::execute`], out of line.

use crate::pic14::bus::Bus;
use crate::pic14::cpu::{Cpu, CpuState, PC_MASK, Stop};
use crate::pic14::error::CoreError;
use crate::pic14::execute::{Alu, Regs, alu};
use crate::pic14::instr::Instr;
use crate::pic14::op::Op;
use crate::pic14::regs::{INDF_OFFSET, STATUS_OFFSET, status};

/// An access to the file `f` of the current bank, straight to the bus.
const DIR: u8 = 0;
/// An access through INDF (IRP:FSR; a core register when FSR points at one).
const IND: u8 = 1;
/// An access to FSR.
const FSR: u8 = 2;

/// Cycles of one turn of a two-word wait loop: 1 for the test, 2 for the GOTO.
const WAIT_LOOP_TURN: u64 = 3;

/// Reads the file an access of kind `M` reaches.
#[inline(always)]
fn load<const M: u8, B: Bus>(r: &Regs, bus: &mut B, f: u8, pc: u16, cycle: u64) -> u8 {
    match M {
        DIR => bus.read(r.direct_address(f), cycle),
        IND => r.read_f(bus, INDF_OFFSET, pc, cycle),
        _ => r.fsr,
    }
}

/// Writes the file an access of kind `M` reaches; returns the PC a write to PCL loaded (possible only
/// through INDF here).
#[inline(always)]
fn store<const M: u8, B: Bus>(r: &mut Regs, bus: &mut B, f: u8, value: u8, cycle: u64) -> Option<u16> {
    match M {
        DIR => {
            bus.write(r.direct_address(f), value, cycle);
            None
        }
        IND => r.write_f(bus, INDF_OFFSET, value, cycle),
        _ => {
            r.fsr = value;
            None
        }
    }
}

/// A byte instruction: read, compute, store to W (`d` clear) or the file, then the flags.
#[inline(always)]
fn rmw<const M: u8, B: Bus>(
    r: &mut Regs,
    bus: &mut B,
    f: u8,
    d: bool,
    pc: u16,
    cycle: u64,
    op: impl FnOnce(u8, u8, u8) -> Alu,
) -> (u8, Option<u16>) {
    let a = op(load::<M, B>(r, bus, f, pc, cycle), r.w, r.status);
    let jump = if d {
        store::<M, B>(r, bus, f, a.value, cycle)
    } else {
        r.w = a.value;
        None
    };
    r.apply(a);
    (a.value, jump)
}

/// The next PC and the cycles taken of an instruction that may have written PCL.
#[inline(always)]
fn flow(pc: u16, jump: Option<u16>) -> (u16, u64) {
    match jump {
        Some(target) => (target, 2),
        None => (pc.wrapping_add(1), 1),
    }
}

/// The next PC and the cycles taken of a skip instruction.
#[inline(always)]
fn skip(pc: u16, taken: bool) -> (u16, u64) {
    if taken {
        (pc.wrapping_add(2), 2)
    } else {
        (pc.wrapping_add(1), 1)
    }
}

/// A skip instruction that may also have written PCL (the write wins, as in [`Cpu::execute`]).
#[inline(always)]
fn skip_or_jump(pc: u16, (value, jump): (u8, Option<u16>)) -> (u16, u64) {
    match jump {
        Some(target) => (target, 2),
        None => skip(pc, value == 0),
    }
}

/// A literal instruction's result into W, with its flags.
#[inline(always)]
fn to_w(r: &mut Regs, op: impl FnOnce(u8) -> Alu) {
    let a = op(r.w);
    r.w = a.value;
    r.apply(a);
}

impl Cpu {
    /// Runs the table from `self.pc` until `cycles >= limit`, the bus's deadline, SLEEP, the
    /// breakpoint ([`Op::Break`], patched in by [`Cpu::run`]) or an error; takes interrupts as they
    /// fall due. `irq_delay` is clear (the caller ran the instruction after a wake-up).
    pub(crate) fn run_ops<B: Bus>(&mut self, bus: &mut B, limit: u64) -> Result<Stop, CoreError> {
        let mut r = Regs::of(self);
        let mut pc = self.pc & PC_MASK;
        let mut cycles = self.cycles;
        // The general path, for what the table leaves to it: runs the decoded word at `pc`.
        macro_rules! generic {
            () => {{
                let instr = self.decoded_at(pc);
                match self.execute_outlined(r, bus, instr, pc, cycles) {
                    Ok((after_regs, next, after)) => {
                        r = after_regs;
                        if self.state == CpuState::Sleeping {
                            (pc, cycles) = (next, after);
                            break Ok(Stop::Sleeping);
                        }
                        (next, after - cycles)
                    }
                    Err(e) => break Err(e),
                }
            }};
        }
        let stop = loop {
            if cycles >= limit || cycles >= bus.due() {
                if cycles >= limit.min(bus.deadline()) {
                    break Ok(Stop::Deadline);
                }
                // Not the deadline, so an interrupt that stood before this cycle.
                (self.pc, self.cycles) = (pc, cycles);
                if let Err(e) = self.enter_interrupt(bus) {
                    break Err(e);
                }
                (pc, cycles) = (self.pc, self.cycles);
                continue;
            }
            let (next, taken) = match self.op_at(pc) {
                Op::AddwfD { f, d } => flow(pc, rmw::<DIR, B>(&mut r, bus, f, d, pc, cycles, alu::addwf).1),
                Op::AndwfD { f, d } => flow(pc, rmw::<DIR, B>(&mut r, bus, f, d, pc, cycles, alu::andwf).1),
                Op::ClrfD { f } => {
                    store::<DIR, B>(&mut r, bus, f, 0, cycles);
                    r.status |= status::Z;
                    (pc.wrapping_add(1), 1)
                }
                Op::ComfD { f, d } => flow(pc, rmw::<DIR, B>(&mut r, bus, f, d, pc, cycles, alu::comf).1),
                Op::DecfD { f, d } => flow(pc, rmw::<DIR, B>(&mut r, bus, f, d, pc, cycles, alu::decf).1),
                Op::DecfszD { f, d } => skip_or_jump(pc, rmw::<DIR, B>(&mut r, bus, f, d, pc, cycles, alu::decfsz)),
                Op::IncfD { f, d } => flow(pc, rmw::<DIR, B>(&mut r, bus, f, d, pc, cycles, alu::incf).1),
                Op::IncfszD { f, d } => skip_or_jump(pc, rmw::<DIR, B>(&mut r, bus, f, d, pc, cycles, alu::incfsz)),
                Op::IorwfD { f, d } => flow(pc, rmw::<DIR, B>(&mut r, bus, f, d, pc, cycles, alu::iorwf).1),
                Op::MovfD { f, d } => flow(pc, rmw::<DIR, B>(&mut r, bus, f, d, pc, cycles, alu::movf).1),
                Op::MovwfD { f } => {
                    let w = r.w;
                    flow(pc, store::<DIR, B>(&mut r, bus, f, w, cycles))
                }
                Op::RlfD { f, d } => flow(pc, rmw::<DIR, B>(&mut r, bus, f, d, pc, cycles, alu::rlf).1),
                Op::RrfD { f, d } => flow(pc, rmw::<DIR, B>(&mut r, bus, f, d, pc, cycles, alu::rrf).1),
                Op::SubwfD { f, d } => flow(pc, rmw::<DIR, B>(&mut r, bus, f, d, pc, cycles, alu::subwf).1),
                Op::SwapfD { f, d } => flow(pc, rmw::<DIR, B>(&mut r, bus, f, d, pc, cycles, alu::swapf).1),
                Op::XorwfD { f, d } => flow(pc, rmw::<DIR, B>(&mut r, bus, f, d, pc, cycles, alu::xorwf).1),
                Op::BcfD { f, mask } => {
                    let v = load::<DIR, B>(&r, bus, f, pc, cycles) & !mask;
                    flow(pc, store::<DIR, B>(&mut r, bus, f, v, cycles))
                }
                Op::BsfD { f, mask } => {
                    let v = load::<DIR, B>(&r, bus, f, pc, cycles) | mask;
                    flow(pc, store::<DIR, B>(&mut r, bus, f, v, cycles))
                }
                Op::BtfscD { f, mask } => skip(pc, load::<DIR, B>(&r, bus, f, pc, cycles) & mask == 0),
                Op::BtfssD { f, mask } => skip(pc, load::<DIR, B>(&r, bus, f, pc, cycles) & mask != 0),
                Op::AddwfI { d } => flow(pc, rmw::<IND, B>(&mut r, bus, 0, d, pc, cycles, alu::addwf).1),
                Op::AndwfI { d } => flow(pc, rmw::<IND, B>(&mut r, bus, 0, d, pc, cycles, alu::andwf).1),
                Op::ClrfI => {
                    let jump = store::<IND, B>(&mut r, bus, 0, 0, cycles);
                    r.status |= status::Z;
                    flow(pc, jump)
                }
                Op::ComfI { d } => flow(pc, rmw::<IND, B>(&mut r, bus, 0, d, pc, cycles, alu::comf).1),
                Op::DecfI { d } => flow(pc, rmw::<IND, B>(&mut r, bus, 0, d, pc, cycles, alu::decf).1),
                Op::DecfszI { d } => skip_or_jump(pc, rmw::<IND, B>(&mut r, bus, 0, d, pc, cycles, alu::decfsz)),
                Op::IncfI { d } => flow(pc, rmw::<IND, B>(&mut r, bus, 0, d, pc, cycles, alu::incf).1),
                Op::IncfszI { d } => skip_or_jump(pc, rmw::<IND, B>(&mut r, bus, 0, d, pc, cycles, alu::incfsz)),
                Op::IorwfI { d } => flow(pc, rmw::<IND, B>(&mut r, bus, 0, d, pc, cycles, alu::iorwf).1),
                Op::MovfI { d } => flow(pc, rmw::<IND, B>(&mut r, bus, 0, d, pc, cycles, alu::movf).1),
                Op::MovwfI => {
                    let w = r.w;
                    flow(pc, store::<IND, B>(&mut r, bus, 0, w, cycles))
                }
                Op::RlfI { d } => flow(pc, rmw::<IND, B>(&mut r, bus, 0, d, pc, cycles, alu::rlf).1),
                Op::RrfI { d } => flow(pc, rmw::<IND, B>(&mut r, bus, 0, d, pc, cycles, alu::rrf).1),
                Op::SubwfI { d } => flow(pc, rmw::<IND, B>(&mut r, bus, 0, d, pc, cycles, alu::subwf).1),
                Op::SwapfI { d } => flow(pc, rmw::<IND, B>(&mut r, bus, 0, d, pc, cycles, alu::swapf).1),
                Op::XorwfI { d } => flow(pc, rmw::<IND, B>(&mut r, bus, 0, d, pc, cycles, alu::xorwf).1),
                Op::BtfscI { mask } => skip(pc, load::<IND, B>(&r, bus, 0, pc, cycles) & mask == 0),
                Op::BtfssI { mask } => skip(pc, load::<IND, B>(&r, bus, 0, pc, cycles) & mask != 0),
                Op::AddwfF { d } => flow(pc, rmw::<FSR, B>(&mut r, bus, 0, d, pc, cycles, alu::addwf).1),
                Op::DecfF { d } => flow(pc, rmw::<FSR, B>(&mut r, bus, 0, d, pc, cycles, alu::decf).1),
                Op::IncfF { d } => flow(pc, rmw::<FSR, B>(&mut r, bus, 0, d, pc, cycles, alu::incf).1),
                Op::MovfF { d } => flow(pc, rmw::<FSR, B>(&mut r, bus, 0, d, pc, cycles, alu::movf).1),
                Op::MovwfF => {
                    r.fsr = r.w;
                    (pc.wrapping_add(1), 1)
                }
                Op::BcfS { mask } => {
                    r.write_status(r.status & !mask);
                    (pc.wrapping_add(1), 1)
                }
                Op::BsfS { mask } => {
                    r.write_status(r.status | mask);
                    (pc.wrapping_add(1), 1)
                }
                Op::BtfscS { mask } => skip(pc, r.status & mask == 0),
                Op::BtfssS { mask } => skip(pc, r.status & mask != 0),
                // The test, then the GOTO as its own instruction would run: one cycle later, unless the
                // limit, the deadline or an interrupt falls on that boundary (then the loop head sees
                // it with the PC at the GOTO).
                Op::BtfscSGoto { mask, k } => {
                    if r.status & mask == 0 {
                        (pc.wrapping_add(2), 2)
                    } else if cycles + 1 < limit && cycles + 1 < bus.due() {
                        (r.page() | k, 3)
                    } else {
                        (pc.wrapping_add(1), 1)
                    }
                }
                Op::BtfssSGoto { mask, k } => {
                    if r.status & mask != 0 {
                        (pc.wrapping_add(2), 2)
                    } else if cycles + 1 < limit && cycles + 1 < bus.due() {
                        (r.page() | k, 3)
                    } else {
                        (pc.wrapping_add(1), 1)
                    }
                }
                // MOVF then MOVWF, with the same stop between them as the fused GOTO above.
                Op::CopyD { f, g } => {
                    let v = rmw::<DIR, B>(&mut r, bus, f, false, pc, cycles, alu::movf).0;
                    if cycles + 1 < limit && cycles + 1 < bus.due() {
                        store::<DIR, B>(&mut r, bus, g, v, cycles + 1);
                        (pc.wrapping_add(2), 2)
                    } else {
                        (pc.wrapping_add(1), 1)
                    }
                }
                Op::CopyI { g } => {
                    let v = rmw::<IND, B>(&mut r, bus, 0, false, pc, cycles, alu::movf).0;
                    if cycles + 1 < limit && cycles + 1 < bus.due() {
                        store::<DIR, B>(&mut r, bus, g, v, cycles + 1);
                        (pc.wrapping_add(2), 2)
                    } else {
                        (pc.wrapping_add(1), 1)
                    }
                }
                Op::WaitLoop => {
                    let stop = limit.min(bus.deadline());
                    if let Some(after) = self.skip_wait_loop(&r, bus, pc, cycles, stop) {
                        cycles = after;
                        // Back to the loop head: the skip may have reached the deadline.
                        continue;
                    }
                    generic!()
                }
                Op::Addlw { k } => {
                    to_w(&mut r, |w| alu::add(w, k, 0));
                    (pc.wrapping_add(1), 1)
                }
                Op::Andlw { k } => {
                    to_w(&mut r, |w| alu::zero(w & k));
                    (pc.wrapping_add(1), 1)
                }
                Op::Iorlw { k } => {
                    to_w(&mut r, |w| alu::zero(w | k));
                    (pc.wrapping_add(1), 1)
                }
                Op::Movlw { k } => {
                    r.w = k;
                    (pc.wrapping_add(1), 1)
                }
                Op::Sublw { k } => {
                    to_w(&mut r, |w| alu::sub(k, w));
                    (pc.wrapping_add(1), 1)
                }
                Op::Xorlw { k } => {
                    to_w(&mut r, |w| alu::zero(w ^ k));
                    (pc.wrapping_add(1), 1)
                }
                Op::Retlw { k } => {
                    r.w = k;
                    (self.pop(), 2)
                }
                Op::Call { k } => {
                    if let Err(e) = self.push(pc.wrapping_add(1), pc) {
                        break Err(e);
                    }
                    (r.page() | k, 2)
                }
                Op::Goto { k } => (r.page() | k, 2),
                Op::Return => (self.pop(), 2),
                Op::Nop => (pc.wrapping_add(1), 1),
                Op::Clrw => {
                    r.w = 0;
                    r.status |= status::Z;
                    (pc.wrapping_add(1), 1)
                }
                Op::Generic => generic!(),
                Op::Break => break Ok(Stop::Breakpoint),
            };
            pc = next & PC_MASK;
            cycles += taken;
        };
        r.store_to(self);
        (self.pc, self.cycles) = (pc, cycles);
        stop
    }

    /// The wait loop at `pc` (`btfss f, b` / `btfsc f, b` followed by `goto` back to it), on a register
    /// that cannot change before the next event ([`Bus::stable`]), with the loop going on: nothing can
    /// change until `stop`, so whole turns of the loop (3 cycles each) are counted at once, leaving the
    /// core at the same PC with the cycle count it would have had. Returns that count, or `None` when
    /// the loop cannot be skipped (the normal path then runs the instruction). (DESIGN.md: tight
    /// polling loops are skipped to the next event.)
    #[inline(never)]
    fn skip_wait_loop<B: Bus>(&self, r: &Regs, bus: &mut B, pc: u16, cycles: u64, stop: u64) -> Option<u64> {
        let Instr::Goto { k } = self.decoded_at(pc.wrapping_add(1)) else {
            return None;
        };
        if r.page() | k != pc {
            return None;
        }
        let (f, b, skip_if_set) = match self.decoded_at(pc) {
            Instr::Btfss { f, b } => (f, b, true),
            Instr::Btfsc { f, b } => (f, b, false),
            _ => return None,
        };
        let addr = r.address(f);
        // The core's own registers are not the bus's; INDF through FSR = INDF reads 0.
        if crate::pic14::execute::is_core_file(addr) || f == STATUS_OFFSET || !bus.stable(addr) {
            return None;
        }
        let set = bus.read(addr, cycles) & (1 << (b & 7)) != 0;
        if set == skip_if_set || stop <= cycles {
            return None;
        }
        let turns = (stop - cycles) / WAIT_LOOP_TURN;
        (turns > 0).then(|| cycles + WAIT_LOOP_TURN * turns)
    }
}
