//! A host for the committed PIC16F877 io-server image (firmware/images/pic16f877/io-server-alice.hex):
//! the emulated PIC running it, optionally wired to Alice's maze through a `Rig`, and the protocol
//! spoken through its USART as a real host does over a serial line (19,231 baud).

#![allow(dead_code)] // each test file uses part of it

use std::collections::VecDeque;

use tether_emulator::board::{Board, McuKind, Pin, PinEdge, PortName};
use tether_emulator::image::pic14::{parse_hex, parse_map_symbols};
use tether_emulator::pic14::{Pic16f877, RunStop};
use tether_emulator::world::WiredWorld;
use tether_emulator::world::alice::{AlicePins, AliceWired, Maze, MazeKind};
use tether_protocol::{Body, Envelope, FrameError, HostDecoder, MAX_FRAME, encode};
use tether_tests::repo_root;

/// Instruction cycles a second (4 MHz crystal, 4 clocks a cycle).
pub const HZ: u64 = 1_000_000;
/// One byte on the wire: 10 bits of 52 instruction cycles (SPBRG 12, BRGH 1).
pub const BYTE_CYCLES: u64 = 520;
/// Cycles run between two looks at the UART.
const CHUNK: u64 = 2_000;

/// Cycles of one world tick (5 ms).
fn tick_cycles() -> u64 {
    HZ / 200
}

/// The committed image and its map.
pub fn image_paths() -> (std::path::PathBuf, std::path::PathBuf) {
    let dir = repo_root().join("firmware/images/pic16f877");
    (
        dir.join("io-server-alice.hex"),
        dir.join("io-server-alice.map"),
    )
}

/// One frame the device sent.
#[derive(Debug, Clone, PartialEq)]
pub struct Received {
    /// Cycle of its last byte.
    pub cycle: u64,
    /// The message, or why the host could not decode it.
    pub msg: Result<Envelope, FrameError>,
    /// Its bytes on the wire.
    pub bytes: Vec<u8>,
}

/// The board (bare or wired to Alice, ticked as a `Rig` ticks its world), the image's symbols and
/// the host side of the link.
pub struct Dev {
    /// The chip.
    pub board: Pic16f877,
    /// Alice, when wired.
    pub world: Option<AliceWired>,
    next_tick: u64,
    fresh: Vec<PinEdge>,
    symbols: Vec<(String, u32)>,
    decoder: HostDecoder,
    partial: Vec<u8>,
    /// Frames received and not yet taken.
    pub inbox: VecDeque<Received>,
    /// Unsolicited reports stepped over by `request`.
    pub reports: Vec<Received>,
    /// Pin changes kept while `keep_pins` is set.
    pub pins: Vec<PinEdge>,
    /// Whether to keep pin changes.
    pub keep_pins: bool,
    /// Deepest hardware stack seen (levels).
    pub max_stack: u8,
}

fn load() -> (Pic16f877, Vec<(String, u32)>) {
    let (hex, map) = image_paths();
    let bytes = std::fs::read(&hex)
        .unwrap_or_else(|e| panic!("{}: {e} (make -C firmware/io-server pic)", hex.display()));
    let img = parse_hex(&bytes).expect("the PIC image parses");
    let map_text = std::fs::read_to_string(&map).expect("the PIC map");
    let mut board = Pic16f877::new();
    board.load_flash(&img.words).expect("the image fits");
    board.set_config(img.config.expect("a configuration word"));
    let mut symbols = parse_map_symbols(&map_text);
    for line in map_text.lines() {
        let mut parts = line.split_whitespace();
        if let (Some(name), Some(addr), Some("data")) = (parts.next(), parts.next(), parts.next())
            && let Some(v) = addr
                .strip_prefix("0x")
                .and_then(|h| u32::from_str_radix(h, 16).ok())
        {
            symbols.push((name.to_string(), v));
        }
    }
    (board, symbols)
}

impl Dev {
    /// The bare board after power-on (not yet run).
    pub fn new() -> Self {
        let (board, symbols) = load();
        Self::with_world(board, None, symbols)
    }

    /// The bare board after power-on with RAM as `ram` (undefined on a chip).
    pub fn with_ram(ram: tether_emulator::power_on_ram::PowerOnRam) -> Self {
        let (mut board, symbols) = load();
        board.fill_power_on_ram(ram);
        Self::with_world(board, None, symbols)
    }

    /// The board wired to Alice in `maze`, her noise from `seed`, by the PIC's default pin map.
    pub fn with_alice(maze: MazeKind, seed: u64) -> Self {
        let (mut board, symbols) = load();
        let mut world = AliceWired::new(
            Maze::new(maze),
            AlicePins::for_mcu(McuKind::Pic16f877),
            seed,
        );
        world.attach(&mut board).expect("Alice wires to the PIC");
        Self::with_world(board, Some(world), symbols)
    }

    fn with_world(
        board: Pic16f877,
        world: Option<AliceWired>,
        symbols: Vec<(String, u32)>,
    ) -> Self {
        Self {
            board,
            world,
            next_tick: tick_cycles(),
            fresh: Vec::new(),
            symbols,
            decoder: HostDecoder::new(),
            partial: Vec::new(),
            inbox: VecDeque::new(),
            reports: Vec::new(),
            pins: Vec::new(),
            keep_pins: false,
            max_stack: 0,
        }
    }

    /// A bare board after reset with its boot Identity taken (and returned).
    pub fn booted() -> (Self, Envelope) {
        let mut dev = Self::new();
        let id = dev.wait_frame(HZ).expect("an Identity after reset");
        (dev, id.msg.expect("a decodable Identity"))
    }

    /// The PIC.
    pub fn pic(&self) -> &Pic16f877 {
        &self.board
    }

    /// The PIC, mutable.
    pub fn pic_mut(&mut self) -> &mut Pic16f877 {
        &mut self.board
    }

    /// Address of a map symbol (data: file register; code: word address).
    pub fn symbol(&self, name: &str) -> u32 {
        self.symbols
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, a)| *a)
            .unwrap_or_else(|| panic!("no symbol {name}"))
    }

    /// A byte of data memory at a symbol plus `offset`.
    pub fn ram(&self, name: &str, offset: u32) -> u8 {
        self.pic().register((self.symbol(name) + offset) as u16)
    }

    /// Starts of main since power-on (`io_boots`).
    pub fn boots(&self) -> u8 {
        self.ram("_io_boots", 0)
    }

    /// Core cycles since reset.
    pub fn cycles(&self) -> u64 {
        self.board.cycles()
    }

    /// Runs `cycles` more cycles, collecting what came out.
    pub fn run(&mut self, cycles: u64) {
        let end = self.cycles() + cycles;
        while self.cycles() < end {
            self.run_chunk(end);
        }
    }

    fn run_chunk(&mut self, end: u64) {
        let mut until = (self.cycles() + CHUNK).min(end);
        if self.world.is_some() {
            until = until.min(self.next_tick);
        }
        let stop = self.board.run_until(until).expect("the PIC runs");
        assert_eq!(stop, RunStop::CycleLimit, "stopped at {}", self.cycles());
        self.collect();
    }

    /// Takes UART output and pin changes off the board, and ticks the world when its tick is due.
    pub fn collect(&mut self) {
        let report = self.board.stack_report();
        let out: Vec<(u64, u8)> = self.board.uart_output().collect();
        let mut changes = Vec::new();
        self.board.drain_pin_edges(&mut changes);
        let now = self.board.cycles();
        if self.world.is_some() {
            self.fresh.extend_from_slice(&changes);
        }
        if let Some(world) = self.world.as_mut()
            && now >= self.next_tick
        {
            let edges = std::mem::take(&mut self.fresh);
            world
                .tick(&mut self.board, now as f64 / HZ as f64, &edges)
                .expect("the world ticks");
            self.next_tick = (self.next_tick + tick_cycles()).max(now + 1);
        }
        assert_eq!(report.overflows, 0, "the hardware stack overflowed");
        self.max_stack = self.max_stack.max(report.peak_depth);
        if self.keep_pins {
            self.pins.extend(changes);
        }
        for (cycle, byte) in out {
            self.partial.push(byte);
            if let Some(result) = self.decoder.push_envelope(byte) {
                let bytes = std::mem::take(&mut self.partial);
                self.inbox.push_back(Received {
                    cycle,
                    msg: result,
                    bytes,
                });
            } else if byte == 0 {
                self.partial.clear();
            }
        }
    }

    /// Sends one message.
    pub fn send(&mut self, env: &Envelope) {
        let mut wire = [0u8; MAX_FRAME];
        let n = encode(env, &mut wire).expect("a request encodes");
        self.send_raw(&wire[..n]);
    }

    /// Sends raw bytes.
    pub fn send_raw(&mut self, bytes: &[u8]) {
        self.pic_mut().push_uart_input(bytes);
    }

    /// Runs until a frame arrives (or `max` cycles pass) and takes it.
    pub fn wait_frame(&mut self, max: u64) -> Option<Received> {
        let end = self.cycles() + max;
        while self.inbox.is_empty() && self.cycles() < end {
            self.run_chunk(end);
        }
        self.inbox.pop_front()
    }

    /// Sends `body` with `seq`, returns the reply's body and the cycle of its last byte, checking
    /// its seq and that it re-encodes to the very bytes received.
    pub fn request_at(&mut self, seq: u8, body: Body) -> (u64, Body) {
        self.send(&Envelope {
            seq,
            body: body.clone(),
        });
        loop {
            let got = self
                .wait_frame(HZ)
                .unwrap_or_else(|| panic!("no reply to {body:?}"));
            let env = got
                .msg
                .clone()
                .unwrap_or_else(|e| panic!("reply to {body:?} undecodable: {e}"));
            let mut wire = [0u8; MAX_FRAME];
            let n = encode(&env, &mut wire).expect("a reply re-encodes");
            assert_eq!(
                &wire[..n],
                &got.bytes[..],
                "the device's frame for {:?} is the host's encoding",
                env.body
            );
            let report = matches!(
                env.body,
                Body::AnalogValue { .. } | Body::DigitalPortValue { .. }
            );
            if report && env.seq != seq {
                self.reports.push(got);
                continue;
            }
            assert_eq!(env.seq, seq, "seq of the reply to {body:?}: {:?}", env.body);
            return (got.cycle, env.body);
        }
    }

    /// Sends `body` with `seq` and returns the reply's body.
    pub fn request(&mut self, seq: u8, body: Body) -> Body {
        self.request_at(seq, body).1
    }

    /// Drives an input pin.
    pub fn set_pin(&mut self, port: PortName, bit: u8, high: bool) {
        Board::set_pin(&mut self.board, Pin::new(port, bit), high).expect("a pin");
    }

    /// A pin's level.
    pub fn pin(&self, port: PortName, bit: u8) -> bool {
        Board::pin_level(&self.board, Pin::new(port, bit)).expect("a pin")
    }

    /// Sets the voltage on ADC channel `ch`.
    pub fn set_adc(&mut self, ch: u8, volts: f64) {
        self.board
            .set_adc_voltage(ch, volts)
            .expect("an ADC channel");
    }

    /// The wired Alice.
    pub fn alice(&self) -> &AliceWired {
        self.world.as_ref().expect("a wired world")
    }

    /// Cycles from the entry of C function `cname` to its return, the next `samples` times it runs
    /// within a second each (interrupts that land inside included).
    pub fn function_cycles(&mut self, cname: &str, samples: usize) -> Vec<u64> {
        let entry = self.symbol(&format!("_{cname}")) as u16;
        let mut out = Vec::with_capacity(samples);
        for _ in 0..samples {
            let pic = self.pic_mut();
            let stop = pic.run_until_pc(entry, pic.cycles() + HZ).expect("runs");
            assert_eq!(stop, RunStop::PcReached, "{cname} within a second");
            let start = pic.cycles();
            let ret = pic.cpu().stack().last().expect("a return address");
            let stop = pic.run_until_pc(ret, start + HZ).expect("runs");
            assert_eq!(stop, RunStop::PcReached, "{cname} returns");
            out.push(pic.cycles() - start);
            self.collect();
        }
        out
    }

    /// Cycles of one run of the interrupt routine, from the vector to the instruction after RETFIE
    /// (the next one that comes within a second).
    fn one_isr(&mut self) -> u64 {
        const VECTOR: u16 = 0x0004;
        let pic = &mut self.board;
        let stop = pic.run_until_pc(VECTOR, pic.cycles() + HZ).expect("runs");
        assert_eq!(stop, RunStop::PcReached, "an interrupt within a second");
        let start = pic.cycles();
        let ret = pic.cpu().stack().last().expect("a return address");
        let stop = pic.run_until_pc(ret, start + HZ).expect("runs");
        assert_eq!(stop, RunStop::PcReached, "the interrupt returns");
        let took = pic.cycles() - start;
        self.collect();
        took
    }

    /// Cycles of the interrupt routine, `samples` times each: (for a received byte, for the timer).
    /// The timer's are taken with no input (then only TMR1 / CCP1 interrupts); the receive ones
    /// while Pings arrive, keeping those shorter than any timer run (a timer match that comes
    /// while the routine starts is served in the same run).
    pub fn isr_cycles(&mut self, samples: usize) -> (Vec<u64>, Vec<u64>) {
        self.run(50_000);
        self.inbox.clear();
        let timer: Vec<u64> = (0..samples).map(|_| self.one_isr()).collect();
        let shortest_timer = timer.iter().copied().min().unwrap_or(u64::MAX);
        let mut uart = Vec::new();
        for i in 0..samples {
            if self.board.uart_input_pending() == 0 {
                self.send(&Envelope {
                    seq: i as u8,
                    body: Body::Ping {
                        host_time_us: 0x0101_0101,
                    },
                });
            }
            let took = self.one_isr();
            if took < shortest_timer {
                uart.push(took);
            }
        }
        self.run(50_000);
        self.inbox.clear();
        (uart, timer)
    }
}
