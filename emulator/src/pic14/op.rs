//! The run loop's second pre-decoded table: each program word as a specialised form ([`Op`]) chosen
//! once at load from the word and the one after it, so the hot loop decides less per instruction.
//!
//! - File instructions come in the three ways they reach memory: `D` (direct: `f` is no core
//!   register, so the access goes to the bus at RP1:RP0:f), `I` (INDF: the bus at IRP:FSR, or a core
//!   register when FSR points at one) and `F` (FSR itself, the pointer arithmetic of table code).
//! - BCF / BSF / BTFSC / BTFSS on STATUS (`S`) never touch the bus, and a STATUS test followed by a
//!   GOTO (`btfsc STATUS, Z` / `goto x`, compiled code's every `if`) is one fused form that still costs
//!   the two instructions' cycles and stops between them when a deadline or an interrupt falls there.
//! - `movf f, w` / `movwf g` (a copy through W) is one fused form too, with the same stop between.
//! - A BTFSS / BTFSC heading a two-word wait loop (`goto` back to itself) is [`Op::WaitLoop`].
//! - Everything else (SLEEP, CLRWDT, RETFIE, byte instructions on PCL / STATUS / PCLATH, invalid
//!   words) is [`Op::Generic`]: the general [`Instr`] path, out of line.
//!
//! [`Instr`] stays the one decoded form that tests, disassembly and single steps see; an [`Op`] is only
//! a faster way to run the same word, and `cpu.rs`'s tests run each one both ways.

use crate::pic14::instr::Instr;
use crate::pic14::regs::{FSR_OFFSET, INDF_OFFSET, STATUS_OFFSET};

/// The 11 bits of a GOTO's target inside its page.
const GOTO_TARGET_MASK: u16 = 0x07FF;

/// One specialised instruction form. `mask` is `1 << b`; `d` the destination bit (true: the file).
#[allow(missing_docs)] // the names are the instructions' with the access suffix the module doc explains
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Op {
    AddwfD {
        f: u8,
        d: bool,
    },
    AndwfD {
        f: u8,
        d: bool,
    },
    ClrfD {
        f: u8,
    },
    ComfD {
        f: u8,
        d: bool,
    },
    DecfD {
        f: u8,
        d: bool,
    },
    DecfszD {
        f: u8,
        d: bool,
    },
    IncfD {
        f: u8,
        d: bool,
    },
    IncfszD {
        f: u8,
        d: bool,
    },
    IorwfD {
        f: u8,
        d: bool,
    },
    MovfD {
        f: u8,
        d: bool,
    },
    MovwfD {
        f: u8,
    },
    RlfD {
        f: u8,
        d: bool,
    },
    RrfD {
        f: u8,
        d: bool,
    },
    SubwfD {
        f: u8,
        d: bool,
    },
    SwapfD {
        f: u8,
        d: bool,
    },
    XorwfD {
        f: u8,
        d: bool,
    },
    BcfD {
        f: u8,
        mask: u8,
    },
    BsfD {
        f: u8,
        mask: u8,
    },
    BtfscD {
        f: u8,
        mask: u8,
    },
    BtfssD {
        f: u8,
        mask: u8,
    },
    AddwfI {
        d: bool,
    },
    AndwfI {
        d: bool,
    },
    ClrfI,
    ComfI {
        d: bool,
    },
    DecfI {
        d: bool,
    },
    DecfszI {
        d: bool,
    },
    IncfI {
        d: bool,
    },
    IncfszI {
        d: bool,
    },
    IorwfI {
        d: bool,
    },
    MovfI {
        d: bool,
    },
    MovwfI,
    RlfI {
        d: bool,
    },
    RrfI {
        d: bool,
    },
    SubwfI {
        d: bool,
    },
    SwapfI {
        d: bool,
    },
    XorwfI {
        d: bool,
    },
    BtfscI {
        mask: u8,
    },
    BtfssI {
        mask: u8,
    },
    AddwfF {
        d: bool,
    },
    DecfF {
        d: bool,
    },
    IncfF {
        d: bool,
    },
    MovfF {
        d: bool,
    },
    MovwfF,
    BcfS {
        mask: u8,
    },
    BsfS {
        mask: u8,
    },
    BtfscS {
        mask: u8,
    },
    BtfssS {
        mask: u8,
    },
    /// `btfsc STATUS, b` then `goto k`.
    BtfscSGoto {
        mask: u8,
        k: u16,
    },
    /// `btfss STATUS, b` then `goto k`.
    BtfssSGoto {
        mask: u8,
        k: u16,
    },
    /// `movf f, w` then `movwf g`, both direct: the copy compiled code is full of.
    CopyD { f: u8, g: u8 },
    /// `movf INDF, w` then `movwf g` (direct).
    CopyI { g: u8 },
    /// A BTFSS / BTFSC whose next word is a GOTO to it (the [`Instr`] has the operands).
    WaitLoop,
    Addlw {
        k: u8,
    },
    Andlw {
        k: u8,
    },
    Iorlw {
        k: u8,
    },
    Movlw {
        k: u8,
    },
    Sublw {
        k: u8,
    },
    Xorlw {
        k: u8,
    },
    Retlw {
        k: u8,
    },
    Call {
        k: u16,
    },
    Goto {
        k: u16,
    },
    Return,
    Nop,
    Clrw,
    /// Run the [`Instr`] through the general path.
    Generic,
    /// Stop here: the run's breakpoint (patched in for one run, never built by [`Op::at`]).
    Break,
}

/// How a byte instruction's `f` reaches memory.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Access {
    Direct,
    Indf,
    Fsr,
    Status,
    /// PCL, PCLATH: the general path.
    Other,
}

fn access(f: u8) -> Access {
    if f == INDF_OFFSET {
        Access::Indf
    } else if f == FSR_OFFSET {
        Access::Fsr
    } else if f == STATUS_OFFSET {
        Access::Status
    } else if crate::pic14::execute::is_core_file(u16::from(f)) {
        Access::Other
    } else {
        Access::Direct
    }
}

impl Op {
    /// The specialised form of `instr` on its own (no fusion with the next word): what a word runs as
    /// when the one after it must stay a separate instruction (a breakpoint sits there).
    pub(crate) fn plain(instr: Instr) -> Op {
        use Access::*;
        use Instr as I;
        match instr {
            I::Addwf { f, d } => match access(f) {
                Direct => Op::AddwfD { f, d },
                Indf => Op::AddwfI { d },
                Fsr => Op::AddwfF { d },
                _ => Op::Generic,
            },
            I::Andwf { f, d } => match access(f) {
                Direct => Op::AndwfD { f, d },
                Indf => Op::AndwfI { d },
                _ => Op::Generic,
            },
            I::Clrf { f } => match access(f) {
                Direct => Op::ClrfD { f },
                Indf => Op::ClrfI,
                _ => Op::Generic,
            },
            I::Comf { f, d } => match access(f) {
                Direct => Op::ComfD { f, d },
                Indf => Op::ComfI { d },
                _ => Op::Generic,
            },
            I::Decf { f, d } => match access(f) {
                Direct => Op::DecfD { f, d },
                Indf => Op::DecfI { d },
                Fsr => Op::DecfF { d },
                _ => Op::Generic,
            },
            I::Decfsz { f, d } => match access(f) {
                Direct => Op::DecfszD { f, d },
                Indf => Op::DecfszI { d },
                _ => Op::Generic,
            },
            I::Incf { f, d } => match access(f) {
                Direct => Op::IncfD { f, d },
                Indf => Op::IncfI { d },
                Fsr => Op::IncfF { d },
                _ => Op::Generic,
            },
            I::Incfsz { f, d } => match access(f) {
                Direct => Op::IncfszD { f, d },
                Indf => Op::IncfszI { d },
                _ => Op::Generic,
            },
            I::Iorwf { f, d } => match access(f) {
                Direct => Op::IorwfD { f, d },
                Indf => Op::IorwfI { d },
                _ => Op::Generic,
            },
            I::Movf { f, d } => match access(f) {
                Direct => Op::MovfD { f, d },
                Indf => Op::MovfI { d },
                Fsr => Op::MovfF { d },
                _ => Op::Generic,
            },
            I::Movwf { f } => match access(f) {
                Direct => Op::MovwfD { f },
                Indf => Op::MovwfI,
                Fsr => Op::MovwfF,
                _ => Op::Generic,
            },
            I::Rlf { f, d } => match access(f) {
                Direct => Op::RlfD { f, d },
                Indf => Op::RlfI { d },
                _ => Op::Generic,
            },
            I::Rrf { f, d } => match access(f) {
                Direct => Op::RrfD { f, d },
                Indf => Op::RrfI { d },
                _ => Op::Generic,
            },
            I::Subwf { f, d } => match access(f) {
                Direct => Op::SubwfD { f, d },
                Indf => Op::SubwfI { d },
                _ => Op::Generic,
            },
            I::Swapf { f, d } => match access(f) {
                Direct => Op::SwapfD { f, d },
                Indf => Op::SwapfI { d },
                _ => Op::Generic,
            },
            I::Xorwf { f, d } => match access(f) {
                Direct => Op::XorwfD { f, d },
                Indf => Op::XorwfI { d },
                _ => Op::Generic,
            },
            I::Bcf { f, b } => match access(f) {
                Direct => Op::BcfD { f, mask: 1 << (b & 7) },
                Status => Op::BcfS { mask: 1 << (b & 7) },
                _ => Op::Generic,
            },
            I::Bsf { f, b } => match access(f) {
                Direct => Op::BsfD { f, mask: 1 << (b & 7) },
                Status => Op::BsfS { mask: 1 << (b & 7) },
                _ => Op::Generic,
            },
            I::Btfsc { f, b } => match access(f) {
                Direct => Op::BtfscD { f, mask: 1 << (b & 7) },
                Indf => Op::BtfscI { mask: 1 << (b & 7) },
                Status => Op::BtfscS { mask: 1 << (b & 7) },
                _ => Op::Generic,
            },
            I::Btfss { f, b } => match access(f) {
                Direct => Op::BtfssD { f, mask: 1 << (b & 7) },
                Indf => Op::BtfssI { mask: 1 << (b & 7) },
                Status => Op::BtfssS { mask: 1 << (b & 7) },
                _ => Op::Generic,
            },
            I::Addlw { k } => Op::Addlw { k },
            I::Andlw { k } => Op::Andlw { k },
            I::Iorlw { k } => Op::Iorlw { k },
            I::Movlw { k } => Op::Movlw { k },
            I::Sublw { k } => Op::Sublw { k },
            I::Xorlw { k } => Op::Xorlw { k },
            I::Retlw { k } => Op::Retlw { k },
            I::Call { k } => Op::Call { k },
            I::Goto { k } => Op::Goto { k },
            I::Return => Op::Return,
            I::Nop => Op::Nop,
            I::Clrw => Op::Clrw,
            I::Clrwdt | I::Retfie | I::Sleep | I::Invalid { .. } => Op::Generic,
        }
    }

    /// The form the word at `pc` runs as, given the whole decoded program (`decoded[pc + 1]` decides
    /// the fused and wait-loop forms).
    /// `decoded` is the program memory's decoded words (so the word after the last is the first, as the
    /// PC wraps), never empty.
    pub(crate) fn at(decoded: &[Instr], pc: usize) -> Op {
        let n = decoded.len().max(1);
        let (Some(&instr), Some(&next)) = (decoded.get(pc % n), decoded.get((pc + 1) % n)) else {
            return Op::Generic;
        };
        if let (Instr::Movf { f, d: false }, Instr::Movwf { f: g }) = (instr, next)
            && access(g) == Access::Direct
        {
            match access(f) {
                Access::Direct => return Op::CopyD { f, g },
                Access::Indf => return Op::CopyI { g },
                _ => {}
            }
        }
        let Instr::Goto { k } = next else {
            return Op::plain(instr);
        };
        let (f, b, skip_if_set) = match instr {
            Instr::Btfsc { f, b } => (f, b, false),
            Instr::Btfss { f, b } => (f, b, true),
            _ => return Op::plain(instr),
        };
        let mask = 1 << (b & 7);
        if f == STATUS_OFFSET {
            // A loop on STATUS alone is fused as well: each turn still runs (and counts) exactly.
            return if skip_if_set {
                Op::BtfssSGoto { mask, k }
            } else {
                Op::BtfscSGoto { mask, k }
            };
        }
        if usize::from(k) == pc & usize::from(GOTO_TARGET_MASK) {
            Op::WaitLoop
        } else {
            Op::plain(instr)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_op_fits_in_four_bytes() {
        assert!(core::mem::size_of::<Op>() <= 4);
    }

    #[test]
    fn status_tests_before_a_goto_fuse_and_wait_loops_are_recognised() {
        let btfsc_z = Instr::Btfsc { f: STATUS_OFFSET, b: 2 };
        let goto = |k| Instr::Goto { k };
        assert_eq!(Op::at(&[btfsc_z, goto(7)], 0), Op::BtfscSGoto { mask: 4, k: 7 });
        let poll = Instr::Btfss { f: 0x0C, b: 4 };
        assert_eq!(Op::at(&[Instr::Nop, poll, goto(1)], 1), Op::WaitLoop);
        assert_eq!(
            Op::at(&[Instr::Nop, poll, goto(5)], 1),
            Op::BtfssD { f: 0x0C, mask: 16 }
        );
        assert_eq!(
            Op::at(&[Instr::Nop, poll, Instr::Nop], 1),
            Op::BtfssD { f: 0x0C, mask: 16 }
        );
        assert_eq!(Op::plain(Instr::Movwf { f: 0x02 }), Op::Generic);
        let movf = |f| Instr::Movf { f, d: false };
        let movwf = |f| Instr::Movwf { f };
        assert_eq!(Op::at(&[movf(0x21), movwf(0x22)], 0), Op::CopyD { f: 0x21, g: 0x22 });
        assert_eq!(Op::at(&[movf(0x00), movwf(0x22)], 0), Op::CopyI { g: 0x22 });
        assert_eq!(Op::at(&[movf(0x21), movwf(0x04)], 0), Op::MovfD { f: 0x21, d: false });
        assert_eq!(Op::plain(Instr::Movf { f: 0x00, d: false }), Op::MovfI { d: false });
    }
}
