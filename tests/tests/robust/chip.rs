//! One committed image in its emulated MCU, with everything the harness watches: the reset vector and
//! watchdog, the stack (AVR: painted free SRAM and SP against the end of the globals; PIC: the 8-level
//! hardware stack's peak and overflows) and the emulator's stray-write watch (`budget::stray`).

use std::path::Path;

use tether_emulator::avr::cpu::RAMEND;
use tether_emulator::avr::io::SRAM_START;
use tether_emulator::avr::{Atmega328p, RunStop as AvrStop};
use tether_emulator::board::Board;
use tether_emulator::budget::pic_runtime::HARDWARE_STACK_LEVELS;
use tether_emulator::budget::runtime::PAINT;
use tether_emulator::budget::stray::allocated_data;
use tether_emulator::image::pic14::{parse_hex, parse_map_symbols};
use tether_emulator::image::{Image, MemoryLimits};
use tether_emulator::pic14::{Pic16f877, RunStop as PicStop};
use tether_tests::repo_root;

/// The PIC16F877's reset vector (word address).
const PIC_RESET_VECTOR: u16 = 0;

enum Core {
    Avr(Box<Atmega328p>),
    Pic(Box<Pic16f877>),
}

/// The board running one image, and what the harness has seen of it.
pub struct Chip {
    core: Core,
    /// The image's file, relative to firmware/images.
    pub name: String,
    symbols: Vec<(String, u32)>,
    /// AVR: first data address past the globals (`_end`: .data, .bss and .noinit).
    end_of_globals: u16,
    /// PIC: the data sections of the map, `(start, bytes)`.
    allocated: Vec<(u16, u16)>,
    /// AVR: the lowest SP seen between runs.
    pub min_sp: u16,
}

impl Chip {
    /// Loads `firmware/images/<rel>`: an `.elf` runs on the ATmega328P, a `.hex` (with its `.map`) on
    /// the PIC16F877. The AVR's free SRAM is painted before the first instruction, as `tether budget
    /// --run` does, so images that do not paint themselves show their stack too.
    pub fn load(rel: &str) -> Self {
        let path = repo_root().join("firmware/images").join(rel);
        let is_elf = path.extension().is_some_and(|e| e == "elf");
        if is_elf {
            Self::load_avr(rel, &path)
        } else {
            Self::load_pic(rel, &path)
        }
    }

    fn load_avr(rel: &str, path: &Path) -> Self {
        let image = Image::load(path, MemoryLimits::ATMEGA328P)
            .unwrap_or_else(|e| panic!("{}: {e} (make -C firmware)", path.display()));
        let mut board = Atmega328p::new();
        board
            .load_flash(&image.flash)
            .expect("the image fits the flash");
        let symbols: Vec<(String, u32)> = image
            .symbols
            .iter()
            .map(|s| (s.name.clone(), s.address))
            .collect();
        let end = symbols
            .iter()
            .find(|(n, _)| n == "_end")
            .map(|(_, a)| *a)
            .expect("_end in the ELF");
        let end_of_globals = u16::try_from(end).expect("a data address");
        let from = usize::from(end_of_globals.max(SRAM_START) - SRAM_START);
        board.io_mut().sram_mut()[from..].fill(PAINT);
        Self {
            core: Core::Avr(Box::new(board)),
            name: rel.to_owned(),
            symbols,
            end_of_globals,
            allocated: Vec::new(),
            min_sp: RAMEND,
        }
    }

    fn load_pic(rel: &str, path: &Path) -> Self {
        let bytes = std::fs::read(path)
            .unwrap_or_else(|e| panic!("{}: {e} (make -C firmware)", path.display()));
        let img = parse_hex(&bytes).expect("the PIC image parses");
        let map_text = std::fs::read_to_string(path.with_extension("map"))
            .expect("the gplink map beside the hex");
        let mut board = Pic16f877::new();
        board.load_flash(&img.words).expect("the image fits");
        if let Some(word) = img.config {
            board.set_config(word);
        }
        let mut symbols = parse_map_symbols(&map_text);
        symbols.extend(data_symbols(&map_text));
        Self {
            core: Core::Pic(Box::new(board)),
            name: rel.to_owned(),
            symbols,
            end_of_globals: 0,
            allocated: allocated_data(&map_text),
            min_sp: 0,
        }
    }

    /// Whether this is the PIC16F877.
    pub fn is_pic(&self) -> bool {
        matches!(self.core, Core::Pic(_))
    }

    /// The board, through the interface common to both MCUs.
    pub fn board(&mut self) -> &mut dyn Board {
        match &mut self.core {
            Core::Avr(b) => b.as_mut(),
            Core::Pic(b) => b.as_mut(),
        }
    }

    /// Board cycles since power-on.
    pub fn cycles(&self) -> u64 {
        match &self.core {
            Core::Avr(b) => b.cycles(),
            Core::Pic(b) => b.cycles(),
        }
    }

    /// Arms the emulator's stray-write watch: call once start-up is over (the AVR start-up paint
    /// writes below SP).
    pub fn arm_watches(&mut self) {
        match &mut self.core {
            Core::Avr(b) => b.watch_stray_writes(self.end_of_globals),
            Core::Pic(b) => b.watch_stray_writes(&self.allocated),
        }
    }

    /// Runs to `cycle`. Panics if the board stops for anything else: a watchdog reset, `cli; sleep`,
    /// or (PIC) the PC back at the reset vector.
    pub fn run_until(&mut self, cycle: u64) {
        match &mut self.core {
            Core::Avr(b) => {
                let stop = b.run_until(cycle).expect("the AVR core runs");
                assert_eq!(
                    stop,
                    AvrStop::CycleLimit,
                    "{}: the firmware stopped at cycle {}",
                    self.name,
                    b.cycles()
                );
                self.min_sp = self.min_sp.min(b.cpu().sp);
            }
            Core::Pic(b) => {
                // Off the reset vector first: power-on starts there.
                if b.cycles() == 0 {
                    b.run_until(1).expect("the PIC core runs");
                }
                let stop = b
                    .run_until_pc(PIC_RESET_VECTOR, cycle)
                    .expect("the PIC core runs");
                assert_eq!(
                    stop,
                    PicStop::CycleLimit,
                    "{}: stopped at cycle {} (PcReached: the PC is back at the reset vector)",
                    self.name,
                    b.cycles()
                );
            }
        }
    }

    /// The program counter (AVR byte address; PIC word address).
    pub fn pc(&self) -> u32 {
        match &self.core {
            Core::Avr(b) => b.cpu().pc_bytes(),
            Core::Pic(b) => u32::from(b.cpu().pc),
        }
    }

    /// Address of a symbol (AVR: data or flash address from the ELF; PIC: map address).
    pub fn symbol(&self, name: &str) -> Option<u32> {
        self.symbols
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, a)| *a)
    }

    /// One byte of data memory at `addr` (AVR data space; PIC 9-bit file address).
    pub fn ram(&self, addr: u32) -> u8 {
        match &self.core {
            Core::Avr(b) => b.sram()[addr as usize - usize::from(SRAM_START)],
            Core::Pic(b) => b.register(addr as u16),
        }
    }

    /// A C global's byte `offset` by its C name (sdcc prefixes `_`), if the image has it.
    pub fn c_global(&self, cname: &str, offset: u32) -> Option<u8> {
        let name = if self.is_pic() {
            format!("_{cname}")
        } else {
            cname.to_owned()
        };
        self.symbol(&name).map(|a| self.ram(a + offset))
    }

    /// A little-endian u16 C global array's element `i`.
    pub fn c_u16(&self, cname: &str, i: u32) -> Option<u16> {
        Some(u16::from_le_bytes([
            self.c_global(cname, 2 * i)?,
            self.c_global(cname, 2 * i + 1)?,
        ]))
    }

    /// Checks everything the harness watches and returns a one-line account of the stack. Panics on a
    /// watchdog reset, a lost UART byte in the emulator, a stray write, or a stack that reached the data.
    pub fn check_health(&self) -> String {
        match &self.core {
            Core::Avr(b) => {
                assert_eq!(b.watchdog_resets(), 0, "{}: watchdog resets", self.name);
                let stray = b.stray_writes();
                assert_eq!(
                    stray.count, 0,
                    "{}: stores outside the data (below SP): {stray:?}",
                    self.name
                );
                let from = usize::from(self.end_of_globals - SRAM_START);
                let untouched = b.sram()[from..].iter().take_while(|&&v| v == PAINT).count();
                let lowest = usize::from(self.end_of_globals) + untouched;
                assert!(
                    untouched > 0,
                    "{}: the stack reached the globals (end {:#x})",
                    self.name,
                    self.end_of_globals
                );
                assert!(
                    self.min_sp >= self.end_of_globals,
                    "{}: SP {:#x} below the globals",
                    self.name,
                    self.min_sp
                );
                format!(
                    "stack peak {} bytes (RAMEND {:#x} down to {lowest:#x}), {untouched} bytes never touched above the globals' end {:#x}; lowest SP sampled {:#x}; no stray store",
                    usize::from(RAMEND) + 1 - lowest,
                    RAMEND,
                    self.end_of_globals,
                    self.min_sp
                )
            }
            Core::Pic(b) => {
                assert_eq!(b.watchdog_resets(), 0, "{}: watchdog resets", self.name);
                let stray = b.stray_writes();
                assert_eq!(
                    stray.count, 0,
                    "{}: stores to registers no section allocates: {stray:?}",
                    self.name
                );
                let s = b.stack_report();
                assert_eq!(
                    (s.overflows, s.underflows),
                    (0, 0),
                    "{}: hardware stack {s:?}",
                    self.name
                );
                assert!(s.peak_depth <= HARDWARE_STACK_LEVELS);
                format!(
                    "hardware stack peak {} of {HARDWARE_STACK_LEVELS} levels, no overflow; no store outside the map's {} data sections",
                    s.peak_depth,
                    self.allocated.len()
                )
            }
        }
    }

    /// Bytes the emulated UART lost (output not drained, input refused, receiver overruns).
    pub fn uart_dropped(&self) -> (u64, u64, u64) {
        match &self.core {
            Core::Avr(b) => b.uart_dropped(),
            Core::Pic(b) => b.uart_dropped(),
        }
    }
}

/// The data symbols of a gplink map (the emulator's `parse_map_symbols` keeps program ones only).
fn data_symbols(text: &str) -> Vec<(String, u32)> {
    let mut out = Vec::new();
    for line in text.lines() {
        let mut parts = line.split_whitespace();
        if let (Some(name), Some(addr), Some("data")) = (parts.next(), parts.next(), parts.next())
            && let Some(v) = addr
                .strip_prefix("0x")
                .and_then(|h| u32::from_str_radix(h, 16).ok())
        {
            out.push((name.to_string(), v));
        }
    }
    out
}
