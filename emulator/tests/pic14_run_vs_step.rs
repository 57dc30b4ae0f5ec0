//! The run loop's specialised forms (fused STATUS tests and GOTOs, fused MOVF / MOVWF copies, direct / INDF / FSR accesses,
//! registers in locals) against the general single-step path, on random programs: every register, the
//! data memory, the stack and the cycle count must agree after every batch, whatever the limits, the
//! breakpoint and a pending interrupt cut the program into.

use tether_emulator::pic14::bus::FlatBus;
use tether_emulator::pic14::{Cpu, CpuState, Stop};
use tether_emulator::rng::Rng;

/// Words of each random program (the rest of flash is erased: ADDLW 0xFF).
const PROGRAM_WORDS: u64 = 64;
/// Programs per seed.
const PROGRAMS: u64 = 400;
/// Cycles each program runs for.
const RUN_CYCLES: u64 = 3_000;
/// Registers the programs touch: INDF, PCL, STATUS, FSR, PCLATH and some RAM.
const FILES: [u8; 9] = [0x00, 0x02, 0x03, 0x04, 0x0A, 0x20, 0x21, 0x22, 0x70];

/// A random word, biased towards what compiled code does: file operations on a few registers, bit
/// tests of STATUS followed by GOTOs, jumps inside the program.
fn random_word(rng: &mut Rng) -> u16 {
    let f = u16::from(FILES[rng.below(FILES.len() as u64) as usize]);
    let b = rng.below(8) as u16;
    let target = rng.below(PROGRAM_WORDS) as u16;
    match rng.below(10) {
        // Byte-oriented: 00 oooo dfff ffff (opcode 0x01..0x0F, any d).
        0..=3 => ((1 + rng.below(15) as u16) << 8) | (rng.below(2) as u16) << 7 | f,
        // Bit-oriented on a file or on STATUS.
        4 | 5 => 0x1000 | (rng.below(4) as u16) << 10 | b << 7 | if rng.chance(0.5) { 0x03 } else { f },
        6 => 0x2800 | target,
        7 => {
            if rng.chance(0.3) {
                0x2000 | target
            } else {
                [0x0008, 0x3400 | (rng.below(256) as u16), 0x0000][rng.below(3) as usize]
            }
        }
        // Literals: MOVLW, ADDLW, SUBLW, ANDLW, IORLW, XORLW (small values keep PCLATH near the program).
        _ => [0x3000, 0x3E00, 0x3C00, 0x3900, 0x3800, 0x3A00][rng.below(6) as usize] | rng.below(256) as u16,
    }
}

fn program(rng: &mut Rng) -> Vec<u16> {
    let mut words: Vec<u16> = (0..PROGRAM_WORDS).map(|_| random_word(rng)).collect();
    // Plenty of `btfsc/btfss STATUS, b` + `goto` pairs, the fused form.
    for _ in 0..8 {
        let at = rng.below(PROGRAM_WORDS - 1) as usize;
        words[at] = 0x1800 | (rng.below(2) as u16) << 10 | (rng.below(8) as u16) << 7 | 0x03;
        words[at + 1] = 0x2800 | rng.below(PROGRAM_WORDS) as u16;
    }
    // And `movf f, w` + `movwf g` copies, another fused form.
    for _ in 0..6 {
        let at = rng.below(PROGRAM_WORDS - 1) as usize;
        words[at] = 0x0800 | u16::from(FILES[rng.below(FILES.len() as u64) as usize]);
        words[at + 1] = 0x0080 | u16::from(FILES[rng.below(FILES.len() as u64) as usize]);
    }
    words
}

/// W, STATUS, FSR, PCLATH, PC, cycles, run state, stack, data memory, GIE.
type Snapshot = (u8, u8, u8, u8, u16, u64, CpuState, Vec<u16>, Vec<u8>, bool);

fn snapshot(cpu: &Cpu, bus: &FlatBus) -> Snapshot {
    let stack = cpu.stack().collect();
    (
        cpu.w,
        cpu.status,
        cpu.fsr,
        cpu.pclath,
        cpu.pc,
        cpu.cycles,
        cpu.state,
        stack,
        bus.data.to_vec(),
        bus.gie,
    )
}

/// Steps until `limit` (the run loop's rule: an instruction starts only below it) or the breakpoint.
fn step_until(cpu: &mut Cpu, bus: &mut FlatBus, limit: u64, break_pc: u16) -> Result<Stop, String> {
    loop {
        if cpu.cycles >= limit {
            return Ok(Stop::Deadline);
        }
        if cpu.pc == break_pc && !(bus.irq && bus.gie && bus.irq_since < cpu.cycles) {
            return Ok(Stop::Breakpoint);
        }
        match cpu.step(bus).map_err(|e| e.to_string())? {
            Stop::Sleeping => return Ok(Stop::Sleeping),
            _ => continue,
        }
    }
}

fn check_seed(seed: u64, with_interrupt: bool) {
    let mut rng = Rng::new(seed);
    for n in 0..PROGRAMS {
        let words = program(&mut rng);
        let mut fast = Cpu::new();
        fast.load_flash(&words).unwrap();
        let mut slow = fast.clone();
        let mut fast_bus = FlatBus::default();
        if with_interrupt {
            fast_bus.irq = true;
            fast_bus.gie = true;
            fast_bus.irq_since = rng.below(RUN_CYCLES);
        }
        let mut slow_bus = fast_bus.clone();
        let break_pc = if rng.chance(0.5) {
            rng.below(PROGRAM_WORDS) as u16
        } else {
            tether_emulator::pic14::NO_BREAK
        };
        fast.break_pc = break_pc;
        let mut limit = 0;
        while limit < RUN_CYCLES {
            limit += 1 + rng.below(200);
            let a = fast.run(&mut fast_bus, limit).map_err(|e| e.to_string());
            let b = step_until(&mut slow, &mut slow_bus, limit, break_pc);
            let context = format!("seed {seed} program {n} limit {limit}: {words:04x?}");
            assert_eq!(a, b, "{context}");
            assert_eq!(snapshot(&fast, &fast_bus), snapshot(&slow, &slow_bus), "{context}");
            match a {
                Ok(Stop::Deadline) => {}
                // Past the breakpoint by one step on both, so the run goes on.
                Ok(Stop::Breakpoint) => {
                    fast.step(&mut fast_bus).ok();
                    slow.step(&mut slow_bus).ok();
                }
                _ => break,
            }
        }
    }
}

#[test]
fn the_run_loop_agrees_with_single_steps_on_random_programs() {
    for seed in 1..=3 {
        check_seed(seed, false);
    }
}

#[test]
fn the_run_loop_agrees_with_single_steps_with_an_interrupt_pending() {
    for seed in 11..=13 {
        check_seed(seed, true);
    }
}
