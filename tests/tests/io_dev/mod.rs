//! A host for the committed io-server image: the emulated ATmega328P running it, and the protocol
//! spoken to it through the board's UART (`push_uart_input` / `uart_output`), as a real host does
//! over a serial line.

#![allow(dead_code)] // each test file uses part of it

use std::collections::VecDeque;
use std::path::PathBuf;

use tether_emulator::avr::peripherals::gpio::PinChange;
use tether_emulator::avr::{Atmega328p, RunStop};
use tether_emulator::image::{Image, MemoryLimits};
use tether_protocol::{Body, Envelope, FrameError, HostDecoder, MAX_FRAME, encode};
use tether_tests::repo_root;

/// Cycles run between two looks at the UART: 0.5 ms at 16 MHz.
pub const CHUNK: u64 = 8_000;
/// One byte on the wire at the firmware's 117,647 baud (UBRR0 16, U2X0): 10 bits of 136 cycles.
pub const BYTE_CYCLES: u64 = 1_360;
/// Data address of the first SRAM byte.
pub const SRAM_BASE: usize = 0x100;
/// The byte io-server paints free RAM with at start-up (main.c, IO_STACK_PAINT).
pub const STACK_PAINT: u8 = 0xC5;

/// The committed image of io-server for `robot`.
pub fn image_path(robot: &str) -> PathBuf {
    repo_root().join(format!("firmware/images/atmega328p/io-server-{robot}.elf"))
}

/// One frame the device sent: the cycle its delimiter's stop bit ended, and what it decoded to.
#[derive(Debug, Clone, PartialEq)]
pub struct Received {
    /// Cycle of the frame's last byte.
    pub cycle: u64,
    /// The message, or why the host could not decode it.
    pub msg: Result<Envelope, FrameError>,
}

/// The board, the image's symbols and the host side of the link.
pub struct Dev {
    /// The emulated chip.
    pub board: Atmega328p,
    /// The loaded ELF (symbols).
    pub image: Image,
    decoder: HostDecoder,
    /// Frames received and not yet taken.
    pub inbox: VecDeque<Received>,
    /// Pin changes seen since the last `take_pin_changes` (kept only when `keep_pins` is set).
    pub pins: Vec<PinChange>,
    /// Whether to keep pin changes.
    pub keep_pins: bool,
    /// Lowest stack pointer seen at the end of a chunk.
    pub min_sp: u16,
    /// Every byte the device sent (count).
    pub bytes_out: u64,
    /// Unsolicited reports (`AnalogValue`, `DigitalPortValue` with another seq) that
    /// [`Dev::request_at`] stepped over while waiting for its reply.
    pub reports: Vec<Received>,
}

impl Dev {
    /// Loads the committed image of `robot` and powers the board on (not yet run).
    pub fn new(robot: &str) -> Self {
        let path = image_path(robot);
        let image = Image::load(&path, MemoryLimits::ATMEGA328P)
            .unwrap_or_else(|e| panic!("{}: {e} (build it: make -C firmware/io-server images)", path.display()));
        let mut board = Atmega328p::new();
        board.load_flash(&image.flash).expect("the image fits the flash");
        Self {
            board,
            image,
            decoder: HostDecoder::new(),
            inbox: VecDeque::new(),
            pins: Vec::new(),
            keep_pins: false,
            min_sp: u16::MAX,
            bytes_out: 0,
            reports: Vec::new(),
        }
    }

    /// A board after reset with its boot Identity already taken (and returned).
    pub fn booted(robot: &str) -> (Self, Envelope) {
        let mut dev = Self::new(robot);
        let id = dev.wait_frame(16_000_000).expect("an Identity after reset");
        (dev, id.msg.expect("a decodable Identity"))
    }

    /// Data-space address of a symbol (`__heap_start`, `__bss_end`).
    pub fn data_symbol(&self, name: &str) -> Option<usize> {
        self.image.symbol(name).map(|s| s.address as usize)
    }

    /// How many times io-server's `main` has started since power-on (`io_boots`, in .noinit): 1 unless
    /// something restarted the program.
    pub fn boots(&self) -> u8 {
        let addr = self.data_symbol("io_boots").expect("io_boots in the ELF");
        self.board.sram()[addr - SRAM_BASE]
    }

    /// Flash byte address of a function.
    pub fn function(&self, name: &str) -> u32 {
        self.image.symbol(name).unwrap_or_else(|| panic!("no symbol {name}")).address
    }

    /// Runs `cycles` more cycles and collects what came out. Panics on a watchdog reset or a stop.
    pub fn run(&mut self, cycles: u64) {
        let end = self.board.cycles() + cycles;
        while self.board.cycles() < end {
            self.run_chunk(end);
        }
    }

    /// Runs one chunk (at most [`CHUNK`] cycles, not past `end`) and collects what came out.
    fn run_chunk(&mut self, end: u64) {
        let until = (self.board.cycles() + CHUNK).min(end);
        let stop = self.board.run_until(until).expect("the core runs");
        assert_eq!(stop, RunStop::CycleLimit, "the firmware stopped at cycle {}", self.board.cycles());
        self.collect();
    }

    /// Takes UART output and pin changes off the board.
    pub fn collect(&mut self) {
        self.min_sp = self.min_sp.min(self.board.cpu().sp);
        let out: Vec<(u64, u8)> = self.board.uart_output().collect();
        self.bytes_out += out.len() as u64;
        for (cycle, byte) in out {
            if let Some(result) = self.decoder.push_envelope(byte) {
                self.inbox.push_back(Received { cycle, msg: result });
            }
        }
        let changes: Vec<PinChange> = self.board.pin_changes().collect();
        if self.keep_pins {
            self.pins.extend(changes);
        }
    }

    /// Sends one message (its frame, at the firmware's baud, starting now).
    pub fn send(&mut self, env: &Envelope) {
        let mut wire = [0u8; MAX_FRAME];
        let n = encode(env, &mut wire).expect("a request encodes");
        self.board.push_uart_input(&wire[..n]);
    }

    /// Sends raw bytes.
    pub fn send_raw(&mut self, bytes: &[u8]) {
        self.board.push_uart_input(bytes);
    }

    /// Runs until a frame arrives (or `max` cycles pass) and takes it.
    pub fn wait_frame(&mut self, max: u64) -> Option<Received> {
        let end = self.board.cycles() + max;
        while self.inbox.is_empty() && self.board.cycles() < end {
            self.run_chunk(end);
        }
        self.inbox.pop_front()
    }

    /// Sends `body` with `seq` and returns the reply's body, checking its seq.
    pub fn request(&mut self, seq: u8, body: Body) -> Body {
        self.request_at(seq, body).1
    }

    /// As [`Dev::request`], with the cycle the reply's last byte ended.
    pub fn request_at(&mut self, seq: u8, body: Body) -> (u64, Body) {
        self.send(&Envelope { seq, body: body.clone() });
        loop {
            let got = self.wait_frame(8_000_000).unwrap_or_else(|| panic!("no reply to {body:?}"));
            let env = got.msg.clone().unwrap_or_else(|e| panic!("reply to {body:?} undecodable: {e}"));
            let report = matches!(env.body, Body::AnalogValue { .. } | Body::DigitalPortValue { .. });
            if report && env.seq != seq {
                self.reports.push(got);
                continue;
            }
            assert_eq!(env.seq, seq, "seq of the reply to {body:?}: {:?}", env.body);
            return (got.cycle, env.body);
        }
    }

    /// The deepest the stack went: the lowest SRAM address the start-up paint no longer holds, between
    /// `__heap_start` and RAMEND (0x8FF). Returns (that address, `__heap_start`).
    pub fn stack_low_water(&self) -> (usize, usize) {
        let heap = self.data_symbol("__heap_start").expect("__heap_start in the ELF");
        let sram = self.board.sram();
        let first_touched = (heap..0x900)
            .find(|a| sram[a - SRAM_BASE] != STACK_PAINT)
            .unwrap_or(0x900);
        (first_touched, heap)
    }
}
