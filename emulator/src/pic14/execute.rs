//! Executing one instruction: the core's registers as a value ([`Regs`]), the file accesses with their
//! banking, the ALU operations (shared with the specialised forms of [`crate::pic14::dispatch`]), and the
//! general `execute` that runs any [`Instr`].
//!
//! Each arm's comment gives the operation and the STATUS bits it touches (datasheet Table 13-2). Flags
//! are applied after the result is stored, so an instruction whose destination is STATUS ends with the
//! flags the device logic sets, as section 2.2.2.1 says ("the write to these three bits is disabled").
//! Every data access is stamped with the instruction's first cycle.

use crate::pic14::bus::Bus;
use crate::pic14::cpu::{Cpu, CpuState, PC_MASK, PCLATH_MASK};
use crate::pic14::error::CoreError;
use crate::pic14::instr::Instr;
use crate::pic14::regs::{FSR_OFFSET, INDF_OFFSET, PCL_OFFSET, PCLATH_OFFSET, STATUS_OFFSET, status};

/// The 7-bit file address within a bank.
const FILE_MASK: u16 = 0x7F;

/// Bit `n` set when file offset `n` is a register the core holds itself (INDF, PCL, STATUS, FSR,
/// PCLATH; all below 16), so the common access, to the bus, costs one predictable test.
const CORE_FILES: u16 =
    (1 << INDF_OFFSET) | (1 << PCL_OFFSET) | (1 << STATUS_OFFSET) | (1 << FSR_OFFSET) | (1 << PCLATH_OFFSET);

/// Whether the 9-bit data address (or 7-bit file address) `addr` is one of [`CORE_FILES`] in its bank.
#[inline(always)]
pub(crate) fn is_core_file(addr: u16) -> bool {
    let off = addr & FILE_MASK;
    off < 16 && (CORE_FILES >> off) & 1 != 0
}

/// The core registers every instruction may touch, as one small value: the run loop keeps it in a
/// local through a batch (so in machine registers, not behind `&mut Cpu`) and stores it back to the
/// [`Cpu`] fields on every way out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Regs {
    /// W.
    pub(crate) w: u8,
    /// STATUS.
    pub(crate) status: u8,
    /// FSR.
    pub(crate) fsr: u8,
    /// PCLATH (5 bits).
    pub(crate) pclath: u8,
    /// STATUS.RP1:RP0 as the bank's first 9-bit address (0, 0x80, 0x100, 0x180), kept in step with
    /// `status` by [`Regs::write_status`] (the only write that can change those bits), so a direct
    /// address is one OR.
    bank: u16,
}

/// The bank base STATUS selects for direct addressing.
#[inline(always)]
fn bank_of(status: u8) -> u16 {
    u16::from(status & (status::RP1 | status::RP0)) << 2
}

/// An ALU result: the value and the STATUS bits the operation sets (`mask` selects them, `bits` holds
/// their new values). Applied after the value is stored, as the datasheet orders it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Alu {
    /// The result.
    pub(crate) value: u8,
    /// Which STATUS bits the operation sets.
    pub(crate) mask: u8,
    /// Their values.
    pub(crate) bits: u8,
}

/// The ALU operations of the byte-oriented file instructions: `v` the file's value, `w` W, `s`
/// STATUS before the instruction.
pub(crate) mod alu {
    use super::Alu;
    use crate::pic14::regs::status::{C, DC, Z};

    #[inline(always)]
    fn z(value: u8) -> u8 {
        if value == 0 { Z } else { 0 }
    }

    /// `a + b + carry_in` with C (carry out of bit 7), DC (out of bit 3) and Z; SUBWF / SUBLW add the
    /// two's complement, so C and DC are "not borrow", as the datasheet defines them.
    #[inline(always)]
    pub(crate) fn add(a: u8, b: u8, carry_in: u8) -> Alu {
        let sum = u16::from(a) + u16::from(b) + u16::from(carry_in);
        let value = sum as u8;
        let c = if sum > 0xFF { C } else { 0 };
        let dc = if (a & 0x0F) + (b & 0x0F) + carry_in > 0x0F {
            DC
        } else {
            0
        };
        Alu {
            value,
            mask: C | DC | Z,
            bits: c | dc | z(value),
        }
    }

    /// `a - b` as `a + !b + 1`.
    #[inline(always)]
    pub(crate) fn sub(a: u8, b: u8) -> Alu {
        add(a, !b, 1)
    }

    /// A result that sets Z only.
    #[inline(always)]
    pub(crate) fn zero(value: u8) -> Alu {
        Alu {
            value,
            mask: Z,
            bits: z(value),
        }
    }

    /// A result that sets no flag.
    #[inline(always)]
    pub(crate) fn plain(value: u8) -> Alu {
        Alu {
            value,
            mask: 0,
            bits: 0,
        }
    }

    /// ADDWF: W + f.
    #[inline(always)]
    pub(crate) fn addwf(v: u8, w: u8, _s: u8) -> Alu {
        add(w, v, 0)
    }
    /// ANDWF: W & f.
    #[inline(always)]
    pub(crate) fn andwf(v: u8, w: u8, _s: u8) -> Alu {
        zero(w & v)
    }
    /// COMF: ~f.
    #[inline(always)]
    pub(crate) fn comf(v: u8, _w: u8, _s: u8) -> Alu {
        zero(!v)
    }
    /// DECF: f - 1.
    #[inline(always)]
    pub(crate) fn decf(v: u8, _w: u8, _s: u8) -> Alu {
        zero(v.wrapping_sub(1))
    }
    /// DECFSZ: f - 1, no flags.
    #[inline(always)]
    pub(crate) fn decfsz(v: u8, _w: u8, _s: u8) -> Alu {
        plain(v.wrapping_sub(1))
    }
    /// INCF: f + 1.
    #[inline(always)]
    pub(crate) fn incf(v: u8, _w: u8, _s: u8) -> Alu {
        zero(v.wrapping_add(1))
    }
    /// INCFSZ: f + 1, no flags.
    #[inline(always)]
    pub(crate) fn incfsz(v: u8, _w: u8, _s: u8) -> Alu {
        plain(v.wrapping_add(1))
    }
    /// IORWF: W | f.
    #[inline(always)]
    pub(crate) fn iorwf(v: u8, w: u8, _s: u8) -> Alu {
        zero(w | v)
    }
    /// MOVF: f.
    #[inline(always)]
    pub(crate) fn movf(v: u8, _w: u8, _s: u8) -> Alu {
        zero(v)
    }
    /// RLF: f << 1 | C, C = f<7>.
    #[inline(always)]
    pub(crate) fn rlf(v: u8, _w: u8, s: u8) -> Alu {
        Alu {
            value: (v << 1) | (s & C),
            mask: C,
            bits: v >> 7,
        }
    }
    /// RRF: C << 7 | f >> 1, C = f<0>.
    #[inline(always)]
    pub(crate) fn rrf(v: u8, _w: u8, s: u8) -> Alu {
        Alu {
            value: (v >> 1) | ((s & C) << 7),
            mask: C,
            bits: v & 1,
        }
    }
    /// SUBWF: f - W.
    #[inline(always)]
    pub(crate) fn subwf(v: u8, w: u8, _s: u8) -> Alu {
        sub(v, w)
    }
    /// SWAPF: nibbles swapped, no flags.
    #[inline(always)]
    pub(crate) fn swapf(v: u8, _w: u8, _s: u8) -> Alu {
        plain(v.rotate_left(4))
    }
    /// XORWF: W ^ f.
    #[inline(always)]
    pub(crate) fn xorwf(v: u8, w: u8, _s: u8) -> Alu {
        zero(w ^ v)
    }
}

impl Regs {
    /// The registers of `cpu`.
    #[inline(always)]
    pub(crate) fn of(cpu: &Cpu) -> Self {
        Self {
            w: cpu.w,
            status: cpu.status,
            fsr: cpu.fsr,
            pclath: cpu.pclath,
            bank: bank_of(cpu.status),
        }
    }

    /// Stores them back into `cpu`.
    #[inline(always)]
    pub(crate) fn store_to(self, cpu: &mut Cpu) {
        (cpu.w, cpu.status, cpu.fsr, cpu.pclath) = (self.w, self.status, self.fsr, self.pclath);
    }

    /// The 9-bit data address of file `f`: RP1:RP0 above `f`, or IRP:FSR for INDF.
    #[inline(always)]
    pub(crate) fn address(&self, f: u8) -> u16 {
        if f == INDF_OFFSET {
            self.indirect_address()
        } else {
            self.direct_address(f)
        }
    }

    /// IRP:FSR, the 9-bit address INDF reaches.
    #[inline(always)]
    pub(crate) fn indirect_address(&self) -> u16 {
        (u16::from(self.status & status::IRP) << 1) | u16::from(self.fsr)
    }

    /// The 9-bit data address of file `f` (not INDF) in the bank STATUS.RP1:RP0 selects.
    #[inline(always)]
    pub(crate) fn direct_address(&self, f: u8) -> u16 {
        self.bank | u16::from(f)
    }

    /// The page bits a GOTO or CALL takes from PCLATH<4:3>, above its 11-bit target.
    #[inline(always)]
    pub(crate) fn page(&self) -> u16 {
        u16::from(self.pclath & 0x18) << 8
    }

    /// Reads file `f` in the current bank. INDF through FSR pointing at INDF reads 0 (datasheet 2.5);
    /// PCL reads the low byte of PC + 1, the address the core has already fetched (`pc` is the
    /// instruction's own address).
    #[inline(always)]
    pub(crate) fn read_f<B: Bus>(&self, bus: &mut B, f: u8, pc: u16, cycle: u64) -> u8 {
        // Most accesses are direct ones to the bus: `f` itself is no core file (INDF is one).
        if !is_core_file(u16::from(f)) {
            return bus.read(self.direct_address(f), cycle);
        }
        let addr = self.address(f);
        if !is_core_file(addr) {
            return bus.read(addr, cycle);
        }
        match (addr & FILE_MASK) as u8 {
            INDF_OFFSET => 0,
            PCL_OFFSET => pc.wrapping_add(1) as u8,
            STATUS_OFFSET => self.status,
            FSR_OFFSET => self.fsr,
            PCLATH_OFFSET => self.pclath,
            _ => bus.read(addr, cycle),
        }
    }

    /// Writes file `f` in the current bank; returns the new PC when the write was to PCL
    /// (PCLATH<4:0>:value), which costs the instruction a second cycle. INDF through FSR pointing at
    /// INDF writes nothing; TO and PD of STATUS are read-only.
    #[inline(always)]
    pub(crate) fn write_f<B: Bus>(&mut self, bus: &mut B, f: u8, value: u8, cycle: u64) -> Option<u16> {
        if !is_core_file(u16::from(f)) {
            bus.write(self.direct_address(f), value, cycle);
            return None;
        }
        let addr = self.address(f);
        if !is_core_file(addr) {
            bus.write(addr, value, cycle);
            return None;
        }
        match (addr & FILE_MASK) as u8 {
            INDF_OFFSET => {}
            PCL_OFFSET => return Some((u16::from(self.pclath & PCLATH_MASK) << 8) | u16::from(value)),
            STATUS_OFFSET => self.write_status(value),
            FSR_OFFSET => self.fsr = value,
            PCLATH_OFFSET => self.pclath = value & PCLATH_MASK,
            _ => bus.write(addr, value, cycle),
        }
        None
    }

    /// A write to STATUS: TO and PD are read-only.
    #[inline(always)]
    pub(crate) fn write_status(&mut self, value: u8) {
        self.status = (self.status & status::READ_ONLY) | (value & !status::READ_ONLY);
        self.bank = bank_of(self.status);
    }

    /// Sets the flags of an ALU result.
    #[inline(always)]
    pub(crate) fn apply(&mut self, a: Alu) {
        self.status = (self.status & !a.mask) | a.bits;
    }

    /// A byte-oriented file instruction through the general access: read `f`, compute, store to W
    /// (`d` clear) or `f`, then set the flags. Returns the result and the PC a write to PCL loaded.
    #[inline(always)]
    fn file_op<B: Bus>(
        &mut self,
        bus: &mut B,
        f: u8,
        d: bool,
        pc: u16,
        cycle: u64,
        op: impl FnOnce(u8, u8, u8) -> Alu,
    ) -> (u8, Option<u16>) {
        let a = op(self.read_f(bus, f, pc, cycle), self.w, self.status);
        let jump = if d {
            self.write_f(bus, f, a.value, cycle)
        } else {
            self.w = a.value;
            None
        };
        self.apply(a);
        (a.value, jump)
    }
}

impl Cpu {
    /// [`Cpu::execute`] kept out of line, for the run loop's rare instructions (SLEEP, CLRWDT, RETFIE,
    /// accesses to the core's own files, invalid words), so the hot loop stays small. The registers
    /// go by value so the loop's copy never has its address taken.
    #[inline(never)]
    pub(crate) fn execute_outlined<B: Bus>(
        &mut self,
        mut r: Regs,
        bus: &mut B,
        instr: Instr,
        pc: u16,
        start: u64,
    ) -> Result<(Regs, u16, u64), CoreError> {
        let (next, cycles) = self.execute(&mut r, bus, instr, pc, start)?;
        Ok((r, next, cycles))
    }

    /// Executes `instr`, the instruction at `pc` starting at cycle `start`, on the registers `r`, and
    /// returns the next PC and the cycle it starts in. `self.pc`, `self.cycles` and the register fields
    /// are neither read nor written (the stack and the run state are). The only error is a stack
    /// overflow the core was told to stop on, or an invalid word.
    #[inline(always)]
    pub(crate) fn execute<B: Bus>(
        &mut self,
        r: &mut Regs,
        bus: &mut B,
        instr: Instr,
        pc: u16,
        start: u64,
    ) -> Result<(u16, u64), CoreError> {
        use Instr::*;
        let mut next = pc.wrapping_add(1);
        // Set by an instruction whose result went to PCL: the PC it loaded.
        let mut jump: Option<u16> = None;
        let mut cycles = 1;
        match instr {
            // ADDWF f,d: dest = W + f. C, DC, Z.
            Addwf { f, d } => jump = r.file_op(bus, f, d, pc, start, alu::addwf).1,
            // ANDWF f,d: dest = W & f. Z.
            Andwf { f, d } => jump = r.file_op(bus, f, d, pc, start, alu::andwf).1,
            // CLRF f: f = 0, Z = 1.
            Clrf { f } => {
                jump = r.write_f(bus, f, 0, start);
                r.status |= status::Z;
            }
            // CLRW: W = 0, Z = 1.
            Clrw => {
                r.w = 0;
                r.status |= status::Z;
            }
            // COMF f,d: dest = ~f. Z.
            Comf { f, d } => jump = r.file_op(bus, f, d, pc, start, alu::comf).1,
            // DECF f,d: dest = f - 1. Z.
            Decf { f, d } => jump = r.file_op(bus, f, d, pc, start, alu::decf).1,
            // DECFSZ f,d: dest = f - 1, skip the next instruction if the result is 0. No flags.
            Decfsz { f, d } => {
                let v;
                (v, jump) = r.file_op(bus, f, d, pc, start, alu::decfsz);
                if v == 0 {
                    next = pc.wrapping_add(2);
                    cycles = 2;
                }
            }
            // INCF f,d: dest = f + 1. Z.
            Incf { f, d } => jump = r.file_op(bus, f, d, pc, start, alu::incf).1,
            // INCFSZ f,d: dest = f + 1, skip if the result is 0. No flags.
            Incfsz { f, d } => {
                let v;
                (v, jump) = r.file_op(bus, f, d, pc, start, alu::incfsz);
                if v == 0 {
                    next = pc.wrapping_add(2);
                    cycles = 2;
                }
            }
            // IORWF f,d: dest = W | f. Z.
            Iorwf { f, d } => jump = r.file_op(bus, f, d, pc, start, alu::iorwf).1,
            // MOVF f,d: dest = f. Z.
            Movf { f, d } => jump = r.file_op(bus, f, d, pc, start, alu::movf).1,
            // MOVWF f: f = W. No flags.
            Movwf { f } => jump = r.write_f(bus, f, r.w, start),
            // NOP.
            Nop => {}
            // RLF f,d: dest = f << 1 | C, C = f<7>.
            Rlf { f, d } => jump = r.file_op(bus, f, d, pc, start, alu::rlf).1,
            // RRF f,d: dest = C << 7 | f >> 1, C = f<0>.
            Rrf { f, d } => jump = r.file_op(bus, f, d, pc, start, alu::rrf).1,
            // SUBWF f,d: dest = f - W. C, DC (not borrow), Z.
            Subwf { f, d } => jump = r.file_op(bus, f, d, pc, start, alu::subwf).1,
            // SWAPF f,d: dest = f<3:0>:f<7:4>. No flags.
            Swapf { f, d } => jump = r.file_op(bus, f, d, pc, start, alu::swapf).1,
            // XORWF f,d: dest = W ^ f. Z.
            Xorwf { f, d } => jump = r.file_op(bus, f, d, pc, start, alu::xorwf).1,
            // BCF f,b: f<b> = 0 (a read-modify-write of the whole register).
            Bcf { f, b } => {
                let v = r.read_f(bus, f, pc, start) & !(1 << (b & 7));
                jump = r.write_f(bus, f, v, start);
            }
            // BSF f,b: f<b> = 1 (read-modify-write).
            Bsf { f, b } => {
                let v = r.read_f(bus, f, pc, start) | (1 << (b & 7));
                jump = r.write_f(bus, f, v, start);
            }
            // BTFSC f,b: skip if f<b> is 0.
            Btfsc { f, b } => {
                if r.read_f(bus, f, pc, start) & (1 << (b & 7)) == 0 {
                    next = pc.wrapping_add(2);
                    cycles = 2;
                }
            }
            // BTFSS f,b: skip if f<b> is 1.
            Btfss { f, b } => {
                if r.read_f(bus, f, pc, start) & (1 << (b & 7)) != 0 {
                    next = pc.wrapping_add(2);
                    cycles = 2;
                }
            }
            // ADDLW k: W = W + k. C, DC, Z.
            Addlw { k } => {
                let a = alu::add(r.w, k, 0);
                r.w = a.value;
                r.apply(a);
            }
            // ANDLW k: W = W & k. Z.
            Andlw { k } => {
                let a = alu::zero(r.w & k);
                r.w = a.value;
                r.apply(a);
            }
            // CALL k: push PC + 1; PC<10:0> = k, PC<12:11> = PCLATH<4:3>. 2 cycles.
            Call { k } => {
                self.push(next, pc)?;
                next = r.page() | k;
                cycles = 2;
            }
            // CLRWDT: watchdog and prescaler cleared; TO = 1, PD = 1.
            Clrwdt => {
                bus.clear_watchdog(start);
                r.status |= status::TO | status::PD;
            }
            // GOTO k: PC<10:0> = k, PC<12:11> = PCLATH<4:3>. 2 cycles.
            Goto { k } => {
                next = r.page() | k;
                cycles = 2;
            }
            // IORLW k: W = W | k. Z.
            Iorlw { k } => {
                let a = alu::zero(r.w | k);
                r.w = a.value;
                r.apply(a);
            }
            // MOVLW k: W = k. No flags.
            Movlw { k } => r.w = k,
            // RETFIE: pop PC, GIE = 1. 2 cycles.
            Retfie => {
                next = self.pop();
                bus.retfie(start);
                cycles = 2;
            }
            // RETLW k: W = k, pop PC. 2 cycles.
            Retlw { k } => {
                r.w = k;
                next = self.pop();
                cycles = 2;
            }
            // RETURN: pop PC. 2 cycles.
            Return => {
                next = self.pop();
                cycles = 2;
            }
            // SLEEP: watchdog and prescaler cleared; PD = 0, TO = 1; the core stops.
            Sleep => {
                bus.sleep(start);
                r.status = (r.status | status::TO) & !status::PD;
                self.state = CpuState::Sleeping;
            }
            // SUBLW k: W = k - W. C, DC (not borrow), Z.
            Sublw { k } => {
                let a = alu::sub(k, r.w);
                r.w = a.value;
                r.apply(a);
            }
            // XORLW k: W = W ^ k. Z.
            Xorlw { k } => {
                let a = alu::zero(r.w ^ k);
                r.w = a.value;
                r.apply(a);
            }
            Invalid { word } => return Err(CoreError::InvalidInstruction { pc, word }),
        }
        if let Some(target) = jump {
            next = target;
            cycles = 2;
        }
        Ok((next & PC_MASK, start + cycles))
    }
}
