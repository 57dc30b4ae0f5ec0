//! Table-driven tests of every PIC16F877 instruction: one step from a known state, asserting the result,
//! STATUS, PC and cycles (datasheet Table 13-2 and the instruction descriptions of section 13).

use tether_emulator::pic14::bus::FlatBus;
use tether_emulator::pic14::regs::status::{C, DC, IRP, PD, RP0, RP1, TO, Z};
use tether_emulator::pic14::{CoreError, Cpu, CpuState, Stop};

const F: u16 = 0x20; // a general-purpose register in bank 0
const PD_TO: u8 = PD | TO;

/// One row: the word at PC 0x100, the state before, the state after one step.
struct Case {
    name: &'static str,
    word: u16,
    w: u8,
    status: u8,
    f: u8,
    want_w: u8,
    want_f: u8,
    want_status: u8,
    want_pc: u16,
    want_cycles: u64,
}

#[allow(clippy::too_many_arguments)]
const fn case(name: &'static str, word: u16, w: u8, status: u8, f: u8, want_w: u8, want_f: u8, want_status: u8, want_pc: u16, want_cycles: u64) -> Case {
    Case { name, word, w, status, f, want_w, want_f, want_status, want_pc, want_cycles }
}

const fn op(code: u16, d: bool) -> u16 {
    code | ((d as u16) << 7) | F
}
const fn bit(code: u16, b: u16) -> u16 {
    code | (b << 7) | F
}
const S: u8 = PD_TO; // status with no flags

const CASES: &[Case] = &[
    case("ADDWF to W", op(0x0700, false), 0x0F, S, 0x01, 0x10, 0x01, S | DC, 0x101, 1),
    case("ADDWF to f carry zero", op(0x0700, true), 0x80, S, 0x80, 0x80, 0x00, S | C | Z, 0x101, 1),
    case("ADDWF carry and dc", op(0x0700, true), 0xFF, S, 0x01, 0xFF, 0x00, S | C | DC | Z, 0x101, 1),
    case("ANDWF", op(0x0500, false), 0xF0, S | C, 0x0F, 0x00, 0x0F, S | C | Z, 0x101, 1),
    case("CLRF", 0x0180 | F, 0x12, S, 0x55, 0x12, 0x00, S | Z, 0x101, 1),
    case("CLRW", 0x0100, 0x12, S, 0x55, 0x00, 0x55, S | Z, 0x101, 1),
    case("COMF", op(0x0900, true), 0, S, 0x0F, 0, 0xF0, S, 0x101, 1),
    case("COMF to zero", op(0x0900, false), 0, S, 0xFF, 0, 0xFF, S | Z, 0x101, 1),
    case("DECF", op(0x0300, true), 0, S | Z, 0x01, 0, 0x00, S | Z, 0x101, 1),
    case("DECF wraps", op(0x0300, true), 0, S | Z, 0x00, 0, 0xFF, S, 0x101, 1),
    case("DECFSZ no skip", op(0x0B00, true), 0, S, 0x02, 0, 0x01, S, 0x101, 1),
    case("DECFSZ skip", op(0x0B00, true), 0, S, 0x01, 0, 0x00, S, 0x102, 2),
    case("DECFSZ to W skip", op(0x0B00, false), 7, S, 0x01, 0, 0x01, S, 0x102, 2),
    case("INCF", op(0x0A00, true), 0, S | Z, 0x01, 0, 0x02, S, 0x101, 1),
    case("INCF to zero", op(0x0A00, false), 0, S, 0xFF, 0x00, 0xFF, S | Z, 0x101, 1),
    case("INCFSZ no skip", op(0x0F00, true), 0, S, 0x01, 0, 0x02, S, 0x101, 1),
    case("INCFSZ skip", op(0x0F00, true), 0, S, 0xFF, 0, 0x00, S, 0x102, 2),
    case("IORWF", op(0x0400, false), 0x0F, S | Z, 0xF0, 0xFF, 0xF0, S, 0x101, 1),
    case("MOVF to W", op(0x0800, false), 0, S, 0x80, 0x80, 0x80, S, 0x101, 1),
    case("MOVF f,f tests zero", op(0x0800, true), 9, S, 0x00, 9, 0x00, S | Z, 0x101, 1),
    case("MOVWF", 0x0080 | F, 0xA5, S | Z | C, 0x00, 0xA5, 0xA5, S | Z | C, 0x101, 1),
    case("NOP", 0x0000, 1, S, 2, 1, 2, S, 0x101, 1),
    case("RLF through C", op(0x0D00, true), 0, S | C, 0x80, 0, 0x01, S | C, 0x101, 1),
    case("RLF C clear", op(0x0D00, false), 0, S, 0x41, 0x82, 0x41, S, 0x101, 1),
    case("RRF through C", op(0x0C00, true), 0, S | C, 0x01, 0, 0x80, S | C, 0x101, 1),
    case("RRF C clear", op(0x0C00, false), 0, S, 0x82, 0x41, 0x82, S, 0x101, 1),
    case("SUBWF positive", op(0x0200, true), 0x01, S, 0x03, 0x01, 0x02, S | C | DC, 0x101, 1),
    case("SUBWF zero", op(0x0200, true), 0x02, S, 0x02, 0x02, 0x00, S | C | DC | Z, 0x101, 1),
    case("SUBWF negative", op(0x0200, false), 0x02, S, 0x01, 0xFF, 0x01, S, 0x101, 1),
    case("SUBWF dc borrow", op(0x0200, false), 0x01, S, 0x10, 0x0F, 0x10, S | C, 0x101, 1),
    case("SWAPF", op(0x0E00, false), 0, S | Z, 0xA5, 0x5A, 0xA5, S | Z, 0x101, 1),
    case("XORWF", op(0x0600, true), 0xFF, S, 0xFF, 0xFF, 0x00, S | Z, 0x101, 1),
    case("BCF", bit(0x1000, 7), 0, S, 0xFF, 0, 0x7F, S, 0x101, 1),
    case("BSF", bit(0x1400, 0), 0, S, 0x00, 0, 0x01, S, 0x101, 1),
    case("BTFSC no skip", bit(0x1800, 3), 0, S, 0x08, 0, 0x08, S, 0x101, 1),
    case("BTFSC skip", bit(0x1800, 3), 0, S, 0xF7, 0, 0xF7, S, 0x102, 2),
    case("BTFSS no skip", bit(0x1C00, 3), 0, S, 0xF7, 0, 0xF7, S, 0x101, 1),
    case("BTFSS skip", bit(0x1C00, 3), 0, S, 0x08, 0, 0x08, S, 0x102, 2),
    case("ADDLW", 0x3E01, 0xFF, S, 0, 0x00, 0, S | C | DC | Z, 0x101, 1),
    case("ADDLW no carry", 0x3E10, 0x10, S | C, 0, 0x20, 0, S, 0x101, 1),
    case("ANDLW", 0x390F, 0x3C, S, 0, 0x0C, 0, S, 0x101, 1),
    case("GOTO with PCLATH 0", 0x2800 | 0x055, 0, S, 0, 0, 0, S, 0x055, 2),
    case("IORLW zero", 0x3800, 0x00, S, 0, 0x00, 0, S | Z, 0x101, 1),
    case("MOVLW", 0x30A5, 0, S | Z, 0, 0xA5, 0, S | Z, 0x101, 1),
    case("SUBLW k > W", 0x3C10, 0x01, S, 0, 0x0F, 0, S | C, 0x101, 1),
    case("SUBLW k < W", 0x3C01, 0x02, S, 0, 0xFF, 0, S, 0x101, 1),
    case("SUBLW equal", 0x3C42, 0x42, S, 0, 0x00, 0, S | C | DC | Z, 0x101, 1),
    case("XORLW", 0x3AFF, 0x0F, S, 0, 0xF0, 0, S, 0x101, 1),
    case("CLRWDT sets TO PD", 0x0064, 0, 0, 0, 0, 0, PD | TO, 0x101, 1),
    // STATUS as destination: Z/DC/C come from the device logic, TO/PD are read-only (section 2.2.2.1).
    case("CLRF STATUS", 0x0183, 0, S | RP0 | C, 0, 0, 0, S | Z, 0x101, 1),
];

fn cpu_at(pc: u16, word: u16) -> Cpu {
    let mut words = vec![0u16; usize::from(pc) + 1];
    words[usize::from(pc)] = word;
    let mut cpu = Cpu::new();
    cpu.load_flash(&words).unwrap();
    cpu.pc = pc;
    cpu
}

#[test]
fn every_instruction_from_the_table() {
    for c in CASES {
        let mut cpu = cpu_at(0x100, c.word);
        let mut bus = FlatBus::default();
        cpu.w = c.w;
        cpu.status = c.status;
        bus.data[usize::from(F)] = c.f;
        // CLRF STATUS case: address 0x03 must be the core's STATUS, so the f slot is irrelevant there.
        assert_eq!(cpu.step(&mut bus), Ok(Stop::Stepped), "{}", c.name);
        assert_eq!(cpu.w, c.want_w, "{}: W", c.name);
        assert_eq!(bus.data[usize::from(F)], c.want_f, "{}: f", c.name);
        assert_eq!(cpu.status, c.want_status, "{}: STATUS {:#010b}", c.name, cpu.status);
        assert_eq!(cpu.pc, c.want_pc, "{}: PC", c.name);
        assert_eq!(cpu.cycles, c.want_cycles, "{}: cycles", c.name);
    }
}

/// The same table through the run loop (its specialised forms) with a limit of one cycle: one
/// instruction runs, with the same result as the single step above.
#[test]
fn every_instruction_from_the_table_through_run() {
    for c in CASES {
        let mut cpu = cpu_at(0x100, c.word);
        let mut bus = FlatBus::default();
        cpu.w = c.w;
        cpu.status = c.status;
        bus.data[usize::from(F)] = c.f;
        assert_eq!(cpu.run(&mut bus, 1), Ok(Stop::Deadline), "{}", c.name);
        assert_eq!(cpu.w, c.want_w, "{}: W", c.name);
        assert_eq!(bus.data[usize::from(F)], c.want_f, "{}: f", c.name);
        assert_eq!(cpu.status, c.want_status, "{}: STATUS {:#010b}", c.name, cpu.status);
        assert_eq!(cpu.pc, c.want_pc, "{}: PC", c.name);
        assert_eq!(cpu.cycles, c.want_cycles, "{}: cycles", c.name);
    }
}

#[test]
fn call_return_retlw_use_the_stack_and_take_two_cycles() {
    // 0x000: CALL 0x010; 0x001: NOP; 0x010: RETLW 0x42
    let mut words = vec![0u16; 0x11];
    words[0] = 0x2010;
    words[0x10] = 0x3442;
    let mut cpu = Cpu::new();
    cpu.load_flash(&words).unwrap();
    let mut bus = FlatBus::default();
    cpu.step(&mut bus).unwrap();
    assert_eq!((cpu.pc, cpu.cycles, cpu.stack_report().depth), (0x010, 2, 1));
    assert_eq!(cpu.stack().collect::<Vec<_>>(), vec![0x001]);
    cpu.step(&mut bus).unwrap();
    assert_eq!((cpu.pc, cpu.cycles, cpu.w, cpu.stack_report().depth), (0x001, 4, 0x42, 0));
    // RETURN (0x0008) from 0x001 with an empty stack: counted as an underflow.
    cpu.write_flash_word(0x001, 0x0008);
    cpu.step(&mut bus).unwrap();
    assert_eq!(cpu.stack_report().underflows, 1);
    assert_eq!(cpu.cycles, 6);
}

#[test]
fn call_and_goto_take_pc_12_11_from_pclath_4_3() {
    let mut cpu = cpu_at(0x000, 0x2805); // GOTO 0x005
    let mut bus = FlatBus::default();
    cpu.pclath = 0x1F; // PCLATH<4:3> = 11: page 3
    cpu.step(&mut bus).unwrap();
    assert_eq!(cpu.pc, 0x1805);
    let mut cpu = cpu_at(0x000, 0x2005); // CALL 0x005
    cpu.pclath = 0x08; // page 1
    cpu.step(&mut bus).unwrap();
    assert_eq!(cpu.pc, 0x0805);
    assert_eq!(cpu.stack().collect::<Vec<_>>(), vec![0x001]);
}

#[test]
fn writing_pcl_jumps_to_pclath_4_0_and_takes_two_cycles() {
    // ADDWF PCL,F at 0x0FF: PCL reads 0x00 (PC + 1 = 0x100), + W 3 -> 0x03, PC = PCLATH:0x03.
    let mut cpu = cpu_at(0x0FF, 0x0782);
    let mut bus = FlatBus::default();
    cpu.w = 3;
    cpu.pclath = 0x01;
    cpu.step(&mut bus).unwrap();
    assert_eq!((cpu.pc, cpu.cycles), (0x103, 2));
    // MOVWF PCL with PCLATH = 0x12: PC = 0x1234.
    let mut cpu = cpu_at(0, 0x0082);
    cpu.w = 0x34;
    cpu.pclath = 0x12;
    cpu.step(&mut bus).unwrap();
    assert_eq!((cpu.pc, cpu.cycles), (0x1234, 2));
    // MOVF PCL,W reads the low byte of PC + 1 and does not jump.
    let mut cpu = cpu_at(0x1FE, 0x0802);
    cpu.step(&mut bus).unwrap();
    assert_eq!((cpu.w, cpu.pc, cpu.cycles), (0xFF, 0x1FF, 1));
}

#[test]
fn direct_addressing_uses_rp1_rp0_and_indirect_uses_irp_fsr() {
    let mut bus = FlatBus::default();
    // MOVWF 0x20 with RP1:RP0 = 11 -> 0x1A0.
    let mut cpu = cpu_at(0, 0x00A0);
    cpu.w = 0x77;
    cpu.status = S | RP1 | RP0;
    cpu.step(&mut bus).unwrap();
    assert_eq!(bus.data[0x1A0], 0x77);
    // MOVWF INDF with IRP = 1, FSR = 0x30 -> 0x130, whatever RP says.
    let mut cpu = cpu_at(0, 0x0080);
    cpu.w = 0x66;
    cpu.status = S | IRP | RP0;
    cpu.fsr = 0x30;
    cpu.step(&mut bus).unwrap();
    assert_eq!(bus.data[0x130], 0x66);
    // INDF through FSR = 0x00 (INDF itself) reads 0 and sets Z; FSR = 0x84 reads FSR itself.
    let mut cpu = cpu_at(0, 0x0800); // MOVF INDF,W
    cpu.w = 0x99;
    cpu.fsr = 0x00;
    cpu.step(&mut bus).unwrap();
    assert_eq!((cpu.w, cpu.status & Z), (0, Z));
    let mut cpu = cpu_at(0, 0x0800);
    cpu.fsr = 0x84;
    cpu.step(&mut bus).unwrap();
    assert_eq!(cpu.w, 0x84);
}

#[test]
fn writes_to_status_keep_to_and_pd() {
    let mut bus = FlatBus::default();
    let mut cpu = cpu_at(0, 0x0083); // MOVWF STATUS
    cpu.w = !(TO | PD);
    cpu.status = TO | PD;
    cpu.step(&mut bus).unwrap();
    assert_eq!(cpu.status, 0xFF);
    let mut cpu = cpu_at(0, 0x0083);
    cpu.w = 0xFF;
    cpu.status = 0;
    cpu.step(&mut bus).unwrap();
    assert_eq!(cpu.status, !(TO | PD));
}

#[test]
fn the_ninth_call_overflows_the_stack_and_is_reported() {
    // CALL 0x000 at 0x000, forever: every step pushes.
    let mut cpu = cpu_at(0, 0x2000);
    let mut bus = FlatBus::default();
    for _ in 0..8 {
        cpu.step(&mut bus).unwrap();
    }
    assert_eq!(cpu.stack_report().depth, 8);
    assert_eq!(cpu.stack_report().overflows, 0);
    cpu.step(&mut bus).unwrap();
    let r = cpu.stack_report();
    assert_eq!((r.depth, r.peak_depth, r.overflows), (8, 8, 1));
    cpu.stop_on_stack_overflow = true;
    assert_eq!(cpu.step(&mut bus), Err(CoreError::StackOverflow { pc: 0 }));
    assert_eq!(cpu.cycles, 18, "the refused CALL spends no cycles");
}

#[test]
fn stack_wraps_like_silicon_after_overflow() {
    // Push 9 return addresses by hand-assembled CALLs at 0..8 each calling the next word.
    let words: Vec<u16> = (1..=9u16).map(|i| 0x2000 | i).collect();
    let mut cpu = Cpu::new();
    cpu.load_flash(&words).unwrap();
    let mut bus = FlatBus::default();
    for _ in 0..9 {
        cpu.step(&mut bus).unwrap();
    }
    // The stack holds the 8 newest return addresses 2..=9; the first (1) was overwritten.
    assert_eq!(cpu.stack().collect::<Vec<_>>(), (2..=9).collect::<Vec<u16>>());
}

#[test]
fn interrupt_entry_pushes_pc_clears_gie_and_vectors_to_4() {
    // A request arising in cycle 0: the NOP starting in that cycle still runs, then the handler starts
    // at cycle 2 (request + 2), one cycle after the NOP ends.
    let mut cpu = cpu_at(0x20, 0x0000);
    let mut bus = FlatBus { gie: true, irq: true, irq_since: 0, ..FlatBus::default() };
    assert_eq!(cpu.step(&mut bus), Ok(Stop::Stepped));
    assert_eq!((cpu.pc, cpu.cycles), (0x21, 1));
    assert_eq!(cpu.step(&mut bus), Ok(Stop::Stepped));
    assert_eq!((cpu.pc, cpu.cycles, bus.gie), (0x0004, 2, false));
    assert_eq!(cpu.stack().collect::<Vec<_>>(), vec![0x21]);
    // RETFIE sets GIE again and returns.
    cpu.write_flash_word(0x0004, 0x0009);
    bus.irq = false;
    cpu.step(&mut bus).unwrap();
    assert_eq!((cpu.pc, cpu.cycles, bus.gie), (0x21, 4, true));
    // After a two-cycle instruction that ends 2 cycles past the request there is no extra cycle.
    let mut cpu = cpu_at(0x30, 0x2831); // GOTO 0x31
    let mut bus = FlatBus { gie: true, irq: true, irq_since: 0, ..FlatBus::default() };
    cpu.step(&mut bus).unwrap();
    cpu.step(&mut bus).unwrap();
    assert_eq!((cpu.pc, cpu.cycles), (0x0004, 2));
}

#[test]
fn sleep_halts_until_an_enabled_flag_then_runs_the_next_instruction_before_the_vector() {
    // 0: SLEEP, 1: MOVLW 0x11, 2: NOP
    let mut cpu = Cpu::new();
    cpu.load_flash(&[0x0063, 0x3011, 0x0000]).unwrap();
    let mut bus = FlatBus { gie: true, ..FlatBus::default() };
    assert_eq!(cpu.run(&mut bus, 100), Ok(Stop::Sleeping));
    assert_eq!((cpu.state, cpu.pc, cpu.cycles, bus.sleeps), (CpuState::Sleeping, 1, 1, 1));
    assert_eq!(cpu.status & (TO | PD), TO, "SLEEP clears PD and sets TO");
    assert_eq!(cpu.run(&mut bus, 100), Ok(Stop::Sleeping), "nothing to wake it");
    bus.irq = true;
    assert_eq!(cpu.step(&mut bus), Ok(Stop::Stepped)); // wakes
    assert_eq!(cpu.step(&mut bus), Ok(Stop::Stepped)); // MOVLW after SLEEP runs first
    assert_eq!((cpu.w, cpu.pc), (0x11, 2));
    assert_eq!(cpu.step(&mut bus), Ok(Stop::Stepped)); // then the interrupt
    assert_eq!(cpu.pc, 0x0004);
}

#[test]
fn run_stops_at_the_deadline_and_invalid_words_are_errors() {
    let mut cpu = Cpu::new();
    cpu.load_flash(&[0x0000, 0x0000, 0x2800]).unwrap(); // NOP, NOP, GOTO 0
    let mut bus = FlatBus { deadline: 10, ..FlatBus::default() };
    assert_eq!(cpu.run(&mut bus, 1_000), Ok(Stop::Deadline));
    assert_eq!(cpu.cycles, 10);
    let mut cpu = cpu_at(0, 0x3B00);
    assert_eq!(cpu.step(&mut bus), Err(CoreError::InvalidInstruction { pc: 0, word: 0x3B00 }));
    assert!(Cpu::new().load_flash(&vec![0; 8193]).is_err());
}
