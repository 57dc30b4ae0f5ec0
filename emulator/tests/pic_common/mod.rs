//! Shared by the PIC corpus tests: load a corpus program, run it to its `done` label in tether or in
//! gpsim, and the final state both are compared on.

#![allow(dead_code)]

use std::fmt::Write as _;
use std::path::PathBuf;

use tether_emulator::image::pic14::{parse_hex, parse_listing_symbols};
use tether_emulator::pic14::{Pic16f877, RunStop};

/// The corpus programs (each `NAME.asm` with its `.hex`, `.cod`, `.lst` and `.expect`).
pub const PROGRAMS: &[&str] = &[
    "arith", "jumptable", "indirect", "qlearn", "tmr0int", "eeprom", "usart", "timers", "adc", "pwm", "compare",
    "capture", "pgmread", "cmptmr2", "txtiming",
];

/// Programs where gpsim departs from the datasheet: the name, tether's cycles at `done` minus gpsim's
/// (asserted exactly), and what differs with the datasheet's words. For these the compared state
/// leaves the cycle count out (everything else must still agree), and the golden test checks tether's
/// own count from the `.expect` file's `tether_cycles` line.
pub const KNOWN_DIFFERENCES: &[(&str, i64, &str)] = &[
    (
        "eeprom",
        15_912,
        "EEPROM write time: gpsim 0.31 clears WR about 20 instruction cycles after it is set; the datasheet \
         (DS30292, parameter D122 TDEW, \"Erase/Write cycle time\", 4 ms typical) makes it 4,000 cycles at \
         4 MHz, which tether uses",
    ),
    (
        "usart",
        54,
        "TRMT: gpsim 0.31 sets it (and moves TXREG into the TSR) when the last stop bit begins; the \
         datasheet (DS30292, 10.2.1: \"The TSR register is not loaded until the STOP bit has been \
         transmitted from the previous load\", TRMT \"is set when the TSR register is empty\") when it \
         has been transmitted, a bit time (52 cycles) later; the TRMT loop turns once more (3 cycles), \
         less gpsim's BRG phase (it keeps the phase from before the SPBRG write)",
    ),
];

/// The known difference of `name`, if any: tether's cycles minus gpsim's, and why.
pub fn known_difference(name: &str) -> Option<(i64, &'static str)> {
    KNOWN_DIFFERENCES.iter().find(|(n, _, _)| *n == name).map(|&(_, d, why)| (d, why))
}

/// No corpus program runs longer than this many cycles.
pub const CYCLE_LIMIT: u64 = 20_000_000;

/// The general-purpose RAM of the PIC16F877 as 9-bit addresses (368 bytes; 0x70..0x7F once).
pub fn gpr_addresses() -> impl Iterator<Item = u16> {
    (0x20..0x80).chain(0xA0..0xF0).chain(0x110..0x170).chain(0x190..0x1F0)
}

pub fn corpus_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/pic_corpus")
}

/// The benchmark image's folder (`qbench`).
pub fn bench_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/pic_bench")
}

/// The state compared at `done`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FinalState {
    pub cycles: u64,
    pub w: u8,
    pub status: u8,
    pub fsr: u8,
    pub pclath: u8,
    /// One byte per [`gpr_addresses`] entry.
    pub ram: Vec<u8>,
}

impl FinalState {
    /// The `.expect` file format: `key value` lines, RAM as 16 bytes a line after its address.
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "cycles {}\nw {:02x}\nstatus {:02x}\nfsr {:02x}\npclath {:02x}\n",
            self.cycles, self.w, self.status, self.fsr, self.pclath
        );
        let addrs: Vec<u16> = gpr_addresses().collect();
        for (chunk_addrs, chunk) in addrs.chunks(16).zip(self.ram.chunks(16)) {
            let _ = write!(s, "ram {:03x}", chunk_addrs[0]);
            for b in chunk {
                let _ = write!(s, " {b:02x}");
            }
            s.push('\n');
        }
        s
    }

    /// The same state with the cycle count zeroed, for programs with a known cycle difference.
    pub fn without_cycles(&self) -> Self {
        FinalState { cycles: 0, ..self.clone() }
    }

    /// The `tether_cycles N` line of an `.expect` file, if present.
    pub fn tether_cycles(text: &str) -> Option<u64> {
        text.lines().find_map(|l| l.strip_prefix("tether_cycles ")).and_then(|v| v.trim().parse().ok())
    }

    pub fn from_text(text: &str) -> Option<Self> {
        let mut st = FinalState { cycles: 0, w: 0, status: 0, fsr: 0, pclath: 0, ram: Vec::new() };
        for line in text.lines() {
            let mut it = line.split_whitespace();
            let key = it.next()?;
            let hex = |v: Option<&str>| v.and_then(|v| u8::from_str_radix(v, 16).ok());
            match key {
                "cycles" => st.cycles = it.next()?.parse().ok()?,
                "w" => st.w = hex(it.next())?,
                "status" => st.status = hex(it.next())?,
                "fsr" => st.fsr = hex(it.next())?,
                "pclath" => st.pclath = hex(it.next())?,
                "tether_cycles" => {}
                "ram" => {
                    it.next()?;
                    for b in it {
                        st.ram.push(u8::from_str_radix(b, 16).ok()?);
                    }
                }
                _ => return None,
            }
        }
        Some(st)
    }
}

/// The word address of `done` from the program's gpasm listing.
pub fn done_address(name: &str) -> u16 {
    done_address_in(&corpus_dir(), name)
}

/// [`done_address`] for a program in `dir`.
pub fn done_address_in(dir: &std::path::Path, name: &str) -> u16 {
    let lst = std::fs::read_to_string(dir.join(format!("{name}.lst"))).expect("listing");
    let syms = parse_listing_symbols(&lst);
    let (_, v) = syms.iter().find(|(n, _)| n == "done").expect("a `done` label");
    *v as u16
}

/// A board with the program loaded (program memory, configuration word, EEPROM contents).
pub fn board_for(name: &str) -> Pic16f877 {
    board_in(&corpus_dir(), name)
}

/// [`board_for`] for a program in `dir`.
pub fn board_in(dir: &std::path::Path, name: &str) -> Pic16f877 {
    let hex = std::fs::read(dir.join(format!("{name}.hex"))).expect("hex");
    let image = parse_hex(&hex).expect("valid hex");
    let mut board = Pic16f877::new();
    board.load_flash(&image.words).expect("fits");
    if let Some(c) = image.config {
        board.set_config(c);
    }
    if let Some(e) = &image.eeprom {
        board.load_eeprom(e).expect("fits");
    }
    board
}

/// Runs `name` in tether to `done`.
pub fn run_tether(name: &str) -> (FinalState, Pic16f877) {
    run_tether_in(&corpus_dir(), name, CYCLE_LIMIT)
}

/// [`run_tether`] for a program in `dir`, with a cycle limit.
pub fn run_tether_in(dir: &std::path::Path, name: &str, limit: u64) -> (FinalState, Pic16f877) {
    let mut board = board_in(dir, name);
    let stop = board.run_until_pc(done_address_in(dir, name), limit).expect("runs");
    assert_eq!(stop, RunStop::PcReached, "{name}: did not reach done");
    let cpu = board.cpu();
    let st = FinalState {
        cycles: cpu.cycles,
        w: cpu.w,
        status: cpu.status,
        fsr: cpu.fsr,
        pclath: cpu.pclath,
        ram: gpr_addresses().map(|a| board.register(a)).collect(),
    };
    (st, board)
}

/// Runs `name` in gpsim to `done` (panics if gpsim is missing or the program does not get there).
pub fn run_gpsim(name: &str) -> FinalState {
    run_gpsim_in(&corpus_dir(), name, CYCLE_LIMIT)
}

/// [`run_gpsim`] for a program in `dir`, with a cycle limit.
pub fn run_gpsim_in(dir: &std::path::Path, name: &str, limit: u64) -> FinalState {
    // One script per call: tests run in parallel threads of one process.
    static CALLS: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
    let n = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let script = std::env::temp_dir().join(format!("tether-pic-{name}-{}-{n}.stc", std::process::id()));
    let text = format!(
        "load {}\nbreak e done\nbreak c {limit}\nrun\ncycles\ndump\nx W\nx pc\nquit\n",
        dir.join(format!("{name}.cod")).display()
    );
    std::fs::write(&script, text).expect("temp script");
    let mut child = std::process::Command::new("gpsim")
        .args(["-i", "-c"])
        .arg(&script)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("gpsim must be installed for the oracle test (apt-get install gpsim)");
    // gpsim stops at `done` or at the cycle break; a run that takes longer than this is a hang.
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    while child.try_wait().expect("gpsim status").is_none() {
        if std::time::Instant::now() > deadline {
            let _ = child.kill();
            panic!("{name}: gpsim did not finish within 120 s");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let out = child.wait_with_output().expect("gpsim output");
    let _ = std::fs::remove_file(&script);
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    parse_gpsim(&stdout, done_address_in(dir, name)).unwrap_or_else(|e| panic!("{name}: {e}\n{stdout}"))
}

/// Parses gpsim's `cycles`, `dump`, `x W`, `x pc` output.
pub fn parse_gpsim(out: &str, done: u16) -> Result<FinalState, String> {
    let mut regs = [0u8; 512];
    let mut cycles = None;
    let mut w = None;
    let mut pc = None;
    for line in out.lines() {
        let line = line.trim_start_matches("**gpsim> ");
        if let Some((num, hex)) = line.split_once(" = 0x") {
            if cycles.is_none() && hex.len() >= 8 {
                cycles = num.trim().parse::<u64>().ok();
            }
        }
        if let Some(v) = line.strip_prefix("W = ") {
            w = u8::from_str_radix(v.trim(), 16).ok();
        }
        if let Some(v) = line.strip_prefix("pc = 0x") {
            pc = u16::from_str_radix(v.trim(), 16).ok();
        }
        if let Some((addr, rest)) = line.split_once(":  ") {
            if let Ok(a) = usize::from_str_radix(addr, 16) {
                if a % 16 == 0 && a < 512 {
                    for (i, tok) in rest.split_whitespace().take(16).enumerate() {
                        regs[a + i] = u8::from_str_radix(tok, 16).unwrap_or(0);
                    }
                }
            }
        }
    }
    if pc != Some(done) {
        return Err(format!("gpsim stopped at pc {pc:?}, not at done ({done:#x})"));
    }
    Ok(FinalState {
        cycles: cycles.ok_or("no cycle count")?,
        w: w.ok_or("no W")?,
        status: regs[0x03],
        fsr: regs[0x04],
        pclath: regs[0x0A],
        ram: gpr_addresses().map(|a| regs[usize::from(a)]).collect(),
    })
}
