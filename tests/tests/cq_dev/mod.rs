//! A host for the committed compact-q images (firmware/compact-q): the emulated PIC16F877 or
//! ATmega328P running one, its four IR sensors driven through the ADC, its motor and step-marker
//! pins watched, and the protocol spoken through its UART as a real host does over a serial line.

#![allow(dead_code)] // each test file uses part of it

use std::collections::VecDeque;
use std::path::PathBuf;

use tether_emulator::avr::Atmega328p;
use tether_emulator::image::pic14::{parse_hex, parse_map_symbols};
use tether_emulator::image::{Image, MemoryLimits};
use tether_emulator::pic14::Pic16f877;
use tether_emulator::power_on_ram::PowerOnRam;
use tether_protocol::{Body, Envelope, FrameError, HostDecoder, LearnParams, MAX_FRAME, encode};
use tether_tests::repo_root;

/// Which image.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mcu {
    /// firmware/images/pic16f877/compact-q.hex (4 MHz, 19200 baud).
    Pic,
    /// firmware/images/atmega328p/compact-q.elf (16 MHz, 115200 baud).
    Avr,
}

impl Mcu {
    /// Core cycles per second.
    pub fn cycle_hz(self) -> u64 {
        match self {
            Mcu::Pic => 1_000_000,
            Mcu::Avr => 16_000_000,
        }
    }

    /// Cycles of one byte on the wire (10 bits at the firmware's baud).
    pub fn byte_cycles(self) -> u64 {
        match self {
            // 19231 baud: a bit is 52 instruction cycles (4 * (SPBRG + 1)).
            Mcu::Pic => 520,
            // 117647 baud: a bit is 136 cycles.
            Mcu::Avr => 1_360,
        }
    }
}

/// Sensor readings the firmware thresholds (pins_<mcu>.h): the top 8 bits of the ADC at 5 V.
pub const OBSTACLE_THRESHOLD: u8 = 77;
/// A front reading at or above this is punished.
pub const HIT_THRESHOLD: u8 = 154;
/// Port B bits: left forward, left back, right forward, right back, step marker.
pub const MOTOR_BITS: [u8; 4] = [0, 1, 2, 3];
/// The step marker's port B bit.
pub const MARKER_BIT: u8 = 4;

/// The paper's parameters (section 5) with a seed.
pub fn paper_params(seed: u32) -> LearnParams {
    LearnParams {
        states: 15,
        actions: 3,
        q_init: 0,
        q_max: 240,
        theta_q: 100,
        v_high: 64,
        gamma_high: 2,
        v_low: 32,
        gamma_low: 1,
        period_ms: 200,
        seed,
    }
}

/// The voltage that the 8-bit reading `level` stands for (the middle of its ADC step, so the
/// firmware reads exactly `level`).
pub fn volts_for(level: u8) -> f64 {
    // 10-bit code = level * 4 + 2; volts = code / 1024 * 5.
    (f64::from(level) * 4.0 + 2.0) / 1024.0 * 5.0
}

enum Chip {
    Pic(Box<Pic16f877>),
    Avr(Box<Atmega328p>),
}

/// One frame the device sent.
#[derive(Debug, Clone, PartialEq)]
pub struct Received {
    /// Cycle of its last byte.
    pub cycle: u64,
    /// The message, or why the host could not decode it.
    pub msg: Result<Envelope, FrameError>,
    /// Its bytes on the wire (for re-encoding checks).
    pub bytes: Vec<u8>,
}

/// The board, the image's symbols and the host side of the link.
pub struct Dev {
    /// Which chip.
    pub mcu: Mcu,
    chip: Chip,
    symbols: Vec<(String, u32)>,
    decoder: HostDecoder,
    partial: Vec<u8>,
    /// Frames received and not yet taken.
    pub inbox: VecDeque<Received>,
    /// Step-marker edges seen (cycle), when `keep_marks` is set.
    pub marks: Vec<u64>,
    /// Whether to keep step marks.
    pub keep_marks: bool,
    /// Deepest PIC hardware stack seen (levels), or 0 on the AVR.
    pub max_hw_stack: u8,
    /// What RAM holds after each power-on (undefined on a chip; the emulator clears it).
    pub power_on: PowerOnRam,
}

/// Cycles between two looks at the UART.
const CHUNK: u64 = 4_000;

impl Dev {
    /// Loads the committed image and powers the board on (not yet run).
    pub fn new(mcu: Mcu) -> Self {
        Self::load(mcu, "compact-q")
    }

    /// Loads another committed PIC16F877 image on compact-q's board and wire (firmware/float-q's
    /// `float-q`), by its name under firmware/images/pic16f877/.
    pub fn new_pic(name: &str) -> Self {
        Self::load(Mcu::Pic, name)
    }

    /// [`Dev::new_pic`] after reset, its boot Identity taken (and returned).
    pub fn booted_pic(name: &str) -> (Self, Envelope) {
        let mut dev = Self::new_pic(name);
        let id = dev
            .wait_frame(Mcu::Pic.cycle_hz())
            .expect("an Identity after reset");
        (dev, id.msg.expect("a decodable Identity"))
    }

    fn load(mcu: Mcu, pic_name: &str) -> Self {
        let root = repo_root();
        let (chip, symbols) = match mcu {
            Mcu::Pic => {
                let hex = root.join(format!("firmware/images/pic16f877/{pic_name}.hex"));
                let map = root.join(format!("firmware/images/pic16f877/{pic_name}.map"));
                let bytes = std::fs::read(&hex)
                    .unwrap_or_else(|e| panic!("{}: {e} (make -C firmware)", hex.display()));
                let img = parse_hex(&bytes).expect("the PIC image parses");
                let map_text = std::fs::read_to_string(&map).expect("the PIC map");
                let mut board = Pic16f877::new();
                board.load_flash(&img.words).expect("the image fits");
                board.set_config(img.config.expect("a configuration word"));
                (
                    Chip::Pic(Box::new(board)),
                    data_and_program_symbols(&map_text),
                )
            }
            Mcu::Avr => {
                let path = root.join("firmware/images/atmega328p/compact-q.elf");
                let image = Image::load(&path, MemoryLimits::ATMEGA328P).unwrap_or_else(|e| {
                    panic!("{}: {e} (make -C firmware/compact-q avr)", path.display())
                });
                let mut board = Atmega328p::new();
                board.load_flash(&image.flash).expect("the image fits");
                let symbols = image
                    .symbols
                    .iter()
                    .map(|s| (s.name.clone(), s.address))
                    .collect();
                (Chip::Avr(Box::new(board)), symbols)
            }
        };
        Self {
            mcu,
            chip,
            symbols,
            decoder: HostDecoder::new(),
            partial: Vec::new(),
            inbox: VecDeque::new(),
            marks: Vec::new(),
            keep_marks: false,
            max_hw_stack: 0,
            power_on: PowerOnRam::Zero,
        }
    }

    /// Loads the committed image with RAM as `ram` at power-on, and after every power cycle.
    pub fn with_ram(mcu: Mcu, ram: PowerOnRam) -> Self {
        let mut dev = Self::new(mcu);
        dev.power_on = ram;
        dev.fill_ram();
        dev
    }

    fn fill_ram(&mut self) {
        match &mut self.chip {
            Chip::Pic(b) => b.fill_power_on_ram(self.power_on),
            Chip::Avr(b) => b.fill_power_on_ram(self.power_on),
        }
    }

    /// A board after reset with its boot Identity taken (and returned).
    pub fn booted(mcu: Mcu) -> (Self, Envelope) {
        let mut dev = Self::new(mcu);
        let id = dev
            .wait_frame(mcu.cycle_hz())
            .expect("an Identity after reset");
        (dev, id.msg.expect("a decodable Identity"))
    }

    /// Core cycles since reset.
    pub fn cycles(&self) -> u64 {
        match &self.chip {
            Chip::Pic(b) => b.cycles(),
            Chip::Avr(b) => b.cycles(),
        }
    }

    /// The address of a symbol (PIC: file register or program word; AVR: ELF value).
    pub fn symbol(&self, name: &str) -> u32 {
        self.symbols
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, a)| *a)
            .unwrap_or_else(|| panic!("no symbol {name}"))
    }

    /// One byte of data memory at a symbol (plus `offset`).
    pub fn ram(&self, name: &str, offset: u32) -> u8 {
        let addr = self.symbol(name) + offset;
        match &self.chip {
            Chip::Pic(b) => b.register(addr as u16),
            // The loader gives data symbols as data-space addresses; SRAM starts at 0x100.
            Chip::Avr(b) => b.sram()[addr as usize - 0x100],
        }
    }

    /// One byte of a C global by its C name (sdcc prefixes `_`, avr-gcc does not).
    pub fn c_global(&self, cname: &str) -> u8 {
        match self.mcu {
            Mcu::Pic => self.ram(&format!("_{cname}"), 0),
            Mcu::Avr => self.ram(cname, 0),
        }
    }

    /// The EEPROM.
    pub fn eeprom(&self) -> Vec<u8> {
        match &self.chip {
            Chip::Pic(b) => b.eeprom().to_vec(),
            Chip::Avr(b) => b.eeprom().to_vec(),
        }
    }

    /// Watchdog resets so far.
    pub fn watchdog_resets(&self) -> u64 {
        match &self.chip {
            Chip::Pic(b) => b.watchdog_resets(),
            Chip::Avr(b) => b.watchdog_resets(),
        }
    }

    /// PIC: whether the hardware stack ever overflowed (a 9th return address).
    pub fn hw_stack_overflowed(&self) -> bool {
        match &self.chip {
            Chip::Pic(b) => b.stack_report().overflows > 0,
            Chip::Avr(_) => false,
        }
    }

    /// Sets one sensor's reading (channel 0 front, 1 front-left, 2 front-right, 3 rear).
    pub fn set_sensor(&mut self, channel: u8, level: u8) {
        let v = volts_for(level);
        match &mut self.chip {
            Chip::Pic(b) => b.set_adc_voltage(channel, v).expect("an ADC channel"),
            Chip::Avr(b) => b.set_adc_voltage(channel, v).expect("an ADC channel"),
        }
    }

    /// Sets all four sensors.
    pub fn set_sensors(&mut self, levels: [u8; 4]) {
        for (ch, level) in levels.into_iter().enumerate() {
            self.set_sensor(ch as u8, level);
        }
    }

    /// The action the motor pins show now: Some(0 forward, 1 left, 2 right), None when stopped or
    /// anything else.
    pub fn motor_action(&self) -> Option<u8> {
        let level = |bit: u8| match &self.chip {
            Chip::Pic(b) => b
                .pin_level(tether_emulator::pic14::Port::B, bit)
                .expect("RB pin"),
            Chip::Avr(b) => b
                .pin_level(tether_emulator::avr::peripherals::gpio::Port::B, bit)
                .expect("PB pin"),
        };
        match [0, 1, 2, 3].map(level) {
            [true, false, true, false] => Some(0),
            [false, true, true, false] => Some(1),
            [true, false, false, true] => Some(2),
            _ => None,
        }
    }

    /// Runs `cycles` more cycles, collecting what came out.
    pub fn run(&mut self, cycles: u64) {
        let end = self.cycles() + cycles;
        while self.cycles() < end {
            self.run_chunk(end);
        }
    }

    fn run_chunk(&mut self, end: u64) {
        let until = (self.cycles() + CHUNK).min(end);
        match &mut self.chip {
            Chip::Pic(b) => {
                let stop = b.run_until(until).expect("the PIC runs");
                assert_eq!(
                    stop,
                    tether_emulator::pic14::RunStop::CycleLimit,
                    "stopped at {}",
                    b.cycles()
                );
            }
            Chip::Avr(b) => {
                let stop = b.run_until(until).expect("the AVR runs");
                assert_eq!(
                    stop,
                    tether_emulator::avr::RunStop::CycleLimit,
                    "stopped at {}",
                    b.cycles()
                );
            }
        }
        self.collect();
    }

    /// Takes UART output and marker edges off the board.
    pub fn collect(&mut self) {
        let (out, marks): (Vec<(u64, u8)>, Vec<u64>) = match &mut self.chip {
            Chip::Pic(b) => {
                self.max_hw_stack = self.max_hw_stack.max(b.stack_report().peak_depth);
                let out = b.uart_output().collect();
                let marks = b
                    .pin_changes()
                    .filter(|c| c.port == tether_emulator::pic14::Port::B && c.bit == MARKER_BIT)
                    .map(|c| c.cycle)
                    .collect();
                (out, marks)
            }
            Chip::Avr(b) => {
                let out = b.uart_output().collect();
                let marks = b
                    .pin_changes()
                    .filter(|c| {
                        c.port == tether_emulator::avr::peripherals::gpio::Port::B
                            && c.bit == MARKER_BIT
                    })
                    .map(|c| c.cycle)
                    .collect();
                (out, marks)
            }
        };
        if self.keep_marks {
            self.marks.extend(marks);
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

    /// Sends one message (its frame, at the firmware's baud, from now on).
    pub fn send(&mut self, env: &Envelope) {
        let mut wire = [0u8; MAX_FRAME];
        let n = encode(env, &mut wire).expect("a request encodes");
        self.send_raw(&wire[..n]);
    }

    /// Sends raw bytes.
    pub fn send_raw(&mut self, bytes: &[u8]) {
        match &mut self.chip {
            Chip::Pic(b) => b.push_uart_input(bytes),
            Chip::Avr(b) => b.push_uart_input(bytes),
        }
    }

    /// Bytes pushed and not yet delivered to the firmware's UART.
    pub fn input_pending(&self) -> usize {
        match &self.chip {
            Chip::Pic(b) => b.uart_input_pending(),
            Chip::Avr(b) => b.uart_input_pending(),
        }
    }

    /// Runs until a frame arrives (or `max` cycles pass) and takes it.
    pub fn wait_frame(&mut self, max: u64) -> Option<Received> {
        let end = self.cycles() + max;
        while self.inbox.is_empty() && self.cycles() < end {
            self.run_chunk(end);
        }
        self.inbox.pop_front()
    }

    /// Sends `body` with `seq` and returns the reply's body, checking its seq and that it
    /// re-encodes to the very bytes received (the device's frames are bit-compatible).
    pub fn request(&mut self, seq: u8, body: Body) -> Body {
        self.send(&Envelope {
            seq,
            body: body.clone(),
        });
        // PolicySave writes ~58 EEPROM bytes: allow a second.
        let got = self
            .wait_frame(self.mcu.cycle_hz())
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
        assert_eq!(env.seq, seq, "seq of the reply to {body:?}: {:?}", env.body);
        env.body
    }

    /// Cycles of `samples` learning cycles' work: from the entry of `cq_step` to its return (timer
    /// and receive interrupts that land inside included), the next `samples` times it runs.
    pub fn step_cycles(&mut self, samples: usize) -> Vec<u64> {
        self.function_cycles("cq_step", samples)
    }

    /// Cycles from the entry of the C function `cname` to its return (interrupts that land inside
    /// included), the next `samples` times it runs within a second each.
    pub fn function_cycles(&mut self, cname: &str, samples: usize) -> Vec<u64> {
        let mut out = Vec::with_capacity(samples);
        for _ in 0..samples {
            match &mut self.chip {
                Chip::Pic(b) => {
                    let sym = format!("_{cname}");
                    let entry = self
                        .symbols
                        .iter()
                        .find(|(n, _)| *n == sym)
                        .map(|(_, a)| *a)
                        .expect("in the map");
                    let stop = b
                        .run_until_pc(entry as u16, b.cycles() + 1_000_000)
                        .expect("runs");
                    assert_eq!(
                        stop,
                        tether_emulator::pic14::RunStop::PcReached,
                        "{cname} within a second"
                    );
                    let start = b.cycles();
                    let ret = b.cpu().stack().last().expect("a return address");
                    let stop = b.run_until_pc(ret, start + 1_000_000).expect("runs");
                    assert_eq!(
                        stop,
                        tether_emulator::pic14::RunStop::PcReached,
                        "{cname} returns"
                    );
                    out.push(b.cycles() - start);
                }
                Chip::Avr(b) => {
                    let entry = self
                        .symbols
                        .iter()
                        .find(|(n, _)| n == cname)
                        .map(|(_, a)| *a)
                        .expect("in the ELF");
                    let stop = b
                        .run_until_pc(entry, b.cycles() + 16_000_000)
                        .expect("runs");
                    assert_eq!(
                        stop,
                        tether_emulator::avr::RunStop::PcReached,
                        "{cname} within a second"
                    );
                    let start = b.cycles();
                    // CALL pushed the return word address big-endian above SP.
                    let sp = usize::from(b.cpu().sp);
                    let sram = b.sram();
                    let ret_word =
                        (u32::from(sram[sp + 1 - 0x100]) << 8) | u32::from(sram[sp + 2 - 0x100]);
                    let stop = b
                        .run_until_pc(ret_word * 2, start + 16_000_000)
                        .expect("runs");
                    assert_eq!(
                        stop,
                        tether_emulator::avr::RunStop::PcReached,
                        "{cname} returns"
                    );
                    out.push(b.cycles() - start);
                }
            }
            self.collect();
        }
        out
    }

    /// Power cycle: RAM and registers lost, EEPROM kept; returns the boot Identity.
    pub fn power_cycle(&mut self) -> Envelope {
        let eeprom = self.eeprom();
        match &mut self.chip {
            Chip::Pic(b) => {
                b.reset();
                b.load_eeprom(&eeprom).expect("the EEPROM fits");
            }
            Chip::Avr(b) => {
                b.reset();
                b.load_eeprom(&eeprom).expect("the EEPROM fits");
            }
        }
        self.fill_ram();
        self.decoder = HostDecoder::new();
        self.partial.clear();
        self.inbox.clear();
        let id = self
            .wait_frame(self.mcu.cycle_hz())
            .expect("an Identity after the power cycle");
        id.msg.expect("a decodable Identity")
    }

    /// Runs until the step marker has toggled `count` times in all (`keep_marks` must be set), at most
    /// `max` cycles more; returns whether it did.
    pub fn run_to_mark(&mut self, count: usize, max: u64) -> bool {
        let end = self.cycles() + max;
        while self.marks.len() < count && self.cycles() < end {
            let until = (self.cycles() + 2_000).min(end);
            self.run_chunk(until);
        }
        self.marks.len() >= count
    }

    /// Reads the whole Q-table (45 cells) with QTableRead.
    pub fn read_table(&mut self, seq: u8) -> Vec<u8> {
        let mut cells = Vec::new();
        for offset in [0u16, 32] {
            match self.request(seq, Body::QTableRead { offset, len: 32 }) {
                Body::QTableChunk {
                    offset: o,
                    total,
                    values,
                } => {
                    assert_eq!((o, total), (offset, 45));
                    cells.extend_from_slice(&values);
                }
                other => panic!("QTableRead: {other:?}"),
            }
        }
        cells
    }
}

/// The data and program symbols of a gplink map (name, address), data ones included (the
/// emulator's `parse_map_symbols` keeps program ones only).
fn data_and_program_symbols(text: &str) -> Vec<(String, u32)> {
    let mut out = parse_map_symbols(text);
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

/// Path of a committed image.
pub fn image_dir() -> PathBuf {
    repo_root().join("firmware/images")
}
