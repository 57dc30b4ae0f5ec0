//! A host for the committed io-server-firmata image: the emulated ATmega328P running it, spoken to
//! through the board's UART with tether-protocol's Firmata parser and encoder, as a Firmata client
//! does over a serial line; and servo pulses measured from the board's pin changes.

#![allow(dead_code)] // each test file uses part of it

use std::collections::VecDeque;
use std::path::PathBuf;

use tether_emulator::avr::peripherals::gpio::{PinChange, Port};
use tether_emulator::avr::{Atmega328p, RunStop};
use tether_emulator::image::{Image, MemoryLimits};
use tether_protocol::firmata::{Direction, FirmataParser, Message, encode};
use tether_tests::repo_root;

/// Cycles run between two looks at the UART: 0.5 ms at 16 MHz.
pub const CHUNK: u64 = 8_000;
/// Core cycles per microsecond at 16 MHz.
pub const CYCLES_PER_US: u64 = 16;
/// One second of emulated time.
pub const SECOND: u64 = 16_000_000;
/// Room for the largest board-to-host message (the capability response).
pub const PARSER_BUF: usize = 256;

/// The committed image.
pub fn image_path() -> PathBuf {
    repo_root().join("firmware/images/atmega328p/io-server-firmata.elf")
}

/// Data address of the first SRAM byte.
pub const SRAM_BASE: usize = 0x100;
/// The byte the firmware paints free RAM with at start-up (main.c, FM_STACK_PAINT).
pub const STACK_PAINT: u8 = 0xC5;

/// The committed image, loaded (symbols and flash).
pub fn load_image() -> Image {
    let path = image_path();
    Image::load(&path, MemoryLimits::ATMEGA328P)
        .unwrap_or_else(|e| panic!("{}: {e} (build it: make -C firmware/io-server-firmata images)", path.display()))
}

/// Loads the committed image into a powered-on board (not yet run).
pub fn new_board() -> Atmega328p {
    let image = load_image();
    let mut board = Atmega328p::new();
    board.load_flash(&image.flash).expect("the image fits the flash");
    board
}

/// The Uno pin's place on the chip: D0..D7 = PD0..7, D8..D13 = PB0..5, A0..A5 = PC0..5.
pub fn uno_pin(pin: u8) -> (Port, u8) {
    match pin {
        0..=7 => (Port::D, pin),
        8..=13 => (Port::B, pin - 8),
        _ => (Port::C, pin - 14),
    }
}

/// High-pulse widths in microseconds on `pin`, from a run's pin changes (whole pulses only).
pub fn pulse_widths_us(changes: &[PinChange], pin: u8) -> Vec<f64> {
    let (port, bit) = uno_pin(pin);
    let mut rise = None;
    let mut widths = Vec::new();
    for c in changes.iter().filter(|c| c.port == port && c.bit == bit) {
        match (c.high, rise) {
            (true, _) => rise = Some(c.cycle),
            (false, Some(r)) => {
                widths.push((c.cycle - r) as f64 / CYCLES_PER_US as f64);
                rise = None;
            }
            (false, None) => {}
        }
    }
    widths
}

/// The analog reading the datasheet gives for `volts` with a 5 V AVcc reference.
pub fn adc_counts(volts: f64) -> f64 {
    (volts / 5.0 * 1023.0).min(1023.0)
}

/// The board and the host side of the Firmata link.
pub struct FirmataDev {
    /// The emulated chip.
    pub board: Atmega328p,
    parser: FirmataParser<PARSER_BUF>,
    /// Messages received and not yet taken, with the cycle of their last byte.
    pub inbox: VecDeque<(u64, Message)>,
    /// Pin changes kept since the last clear (when `keep_pins` is set).
    pub pins: Vec<PinChange>,
    /// Whether to keep pin changes.
    pub keep_pins: bool,
    /// Bytes the parser refused (counted, the test decides).
    pub bad: u64,
}

impl FirmataDev {
    /// A board with the image, powered on, not yet run.
    pub fn new() -> Self {
        Self {
            board: new_board(),
            parser: FirmataParser::new(Direction::FromBoard),
            inbox: VecDeque::new(),
            pins: Vec::new(),
            keep_pins: false,
            bad: 0,
        }
    }

    /// Runs `cycles` more cycles and collects what came out.
    pub fn run(&mut self, cycles: u64) {
        let end = self.board.cycles() + cycles;
        while self.board.cycles() < end {
            let until = (self.board.cycles() + CHUNK).min(end);
            let stop = self.board.run_until(until).expect("the core runs");
            assert_eq!(stop, RunStop::CycleLimit, "the firmware stopped at cycle {}", self.board.cycles());
            self.collect();
        }
    }

    /// Takes UART output and pin changes off the board.
    pub fn collect(&mut self) {
        let out: Vec<(u64, u8)> = self.board.uart_output().collect();
        for (cycle, byte) in out {
            match self.parser.feed(byte) {
                Some(Ok(m)) => self.inbox.push_back((cycle, m)),
                Some(Err(_)) => self.bad += 1,
                None => {}
            }
        }
        let changes: Vec<PinChange> = self.board.pin_changes().collect();
        if self.keep_pins {
            self.pins.extend(changes);
        }
    }

    /// Data-space address of a symbol.
    pub fn data_symbol(&self, name: &str) -> usize {
        load_image().symbol(name).unwrap_or_else(|| panic!("no symbol {name}")).address as usize
    }

    /// Starts of main since power-on (`fm_boots`, in .noinit): 1 unless something restarted it.
    pub fn boots(&self) -> u8 {
        self.board.sram()[self.data_symbol("fm_boots") - SRAM_BASE]
    }

    /// Bytes between the end of .bss and the deepest the stack has reached (the paint left).
    pub fn stack_margin(&self) -> usize {
        let start = self.data_symbol("__heap_start") - SRAM_BASE;
        self.board.sram()[start..].iter().take_while(|b| **b == STACK_PAINT).count()
    }

    /// Sends one message to the board.
    pub fn send(&mut self, m: &Message) {
        let mut wire = [0u8; 64];
        let n = encode(m, &mut wire).expect("a host message encodes");
        self.board.push_uart_input(&wire[..n]);
    }

    /// Runs until a message that `want` accepts arrives (within `max` cycles), dropping others.
    pub fn wait_for(&mut self, max: u64, want: impl Fn(&Message) -> bool) -> Option<(u64, Message)> {
        let end = self.board.cycles() + max;
        loop {
            while let Some((c, m)) = self.inbox.pop_front() {
                if want(&m) {
                    return Some((c, m));
                }
            }
            if self.board.cycles() >= end {
                return None;
            }
            self.run(CHUNK.min(end - self.board.cycles()));
        }
    }
}
