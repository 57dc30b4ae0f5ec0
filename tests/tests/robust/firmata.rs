//! The hostile stream for io-server-firmata (Firmata 2.5 at 57600 baud).
//!
//! Each unit is one hostile piece, then a valid query (a probe) whose reply is checked exactly: the
//! version, the firmware name, the capability response or the analog mapping as the image gave them
//! at the start, now and then after a SYSTEM_RESET. Firmata resynchronises on every command byte, so
//! whatever the hostile piece left half-parsed, the probe's first byte ends it. The hostile pieces:
//! random bytes; a valid query corrupted (a flipped bit, a byte dropped or inserted, cut short); an
//! oversize sysex (more than the firmware's 16 data bytes, up to 300); commands with out-of-range values
//! (pins past D19 for SET_PIN_MODE, SET_DIGITAL_PIN, PIN_STATE_QUERY, SERVO_CONFIG and EXTENDED_ANALOG,
//! modes this board lacks, ports past 2, analog channels past A5, 14-bit values at their maximum), and
//! sysex commands and system bytes it does not implement. None of those earns a reply; anything the
//! board sends before the probe's reply must be a well-formed message of a kind the firmware sends (a
//! random piece may hold a query or turn reporting on), with values it can have. Firmata has no error
//! counters; the harness reads the firmware's own count of received bytes it had to drop (uart.c's
//! `dropped`, when the ELF names it) and its start count (`fm_boots`).

use tether_emulator::rng::Rng;
use tether_protocol::firmata::{Direction, FirmataParser, Message, encode};

use super::chip::Chip;

/// Cycles of one byte at 57,143 baud (UBRR0 34, U2X0: 280 cycles a bit).
const BYTE_CYCLES: u64 = 2_800;
/// Room for the longest board-to-host message (the capability response).
const PARSER_BUF: usize = 512;
/// The firmware's sysex buffer (FM_SYSEX_MAX).
const SYSEX_MAX: u64 = 16;
/// Pins of the Uno (D0..D13, A0..A5).
const PINS: u64 = 20;
/// Voltages on A0..A5 during the run.
const VOLTS: [f64; 6] = [0.4, 1.3, 2.0, 3.1, 3.9, 4.7];
/// Byte times of silence that end a unit (analog reports come at most every 4 ms, 23 byte times).
const QUIET_BYTES: u64 = 3;
/// Firmata's version.
const VERSION: Message = Message::ProtocolVersion { major: 2, minor: 5 };

struct Host {
    chip: Chip,
    parser: FirmataParser<PARSER_BUF>,
    inbox: std::collections::VecDeque<Message>,
    bad: u64,
    bytes_out: u64,
    out: Vec<(u64, u8)>,
}

impl Host {
    fn collect(&mut self) {
        self.out.clear();
        let mut out = std::mem::take(&mut self.out);
        self.chip.board().drain_uart_output(&mut out);
        self.bytes_out += out.len() as u64;
        for &(_, b) in &out {
            match self.parser.feed(b) {
                Some(Ok(m)) => self.inbox.push_back(m),
                Some(Err(_)) => self.bad += 1,
                None => {}
            }
        }
        self.out = out;
    }

    fn run(&mut self, cycles: u64) {
        let end = self.chip.cycles() + cycles;
        self.chip.run_until(end);
        self.collect();
    }

    fn send(&mut self, m: &Message) {
        let mut wire = [0u8; 64];
        let n = encode(m, &mut wire).expect("a host message encodes");
        self.chip.board().push_uart_input(&wire[..n]);
    }

    /// Runs until a message `want` accepts arrives within `max` cycles; the others are handed to `other`.
    fn wait_for(&mut self, max: u64, want: &Message, other: &mut dyn FnMut(&Message)) -> bool {
        let end = self.chip.cycles() + max;
        loop {
            while let Some(m) = self.inbox.pop_front() {
                if &m == want {
                    return true;
                }
                other(&m);
            }
            if self.chip.cycles() >= end {
                return false;
            }
            self.run(4 * BYTE_CYCLES);
        }
    }
}

/// What the board may send unasked, or asked by a random piece: checked against what it can be.
struct Allowed {
    firmware: Message,
    capabilities: Message,
    mapping: Message,
    unasked: u64,
}

impl Allowed {
    fn check(&mut self, m: &Message) {
        self.unasked += 1;
        match m {
            Message::AnalogIo { pin, value } => {
                let v = VOLTS
                    .get(usize::from(*pin))
                    .unwrap_or_else(|| panic!("analog report of A{pin}"));
                assert!(
                    (f64::from(*value) - v / 5.0 * 1023.0).abs() <= 1.0,
                    "A{pin} reported as {value}"
                );
            }
            Message::DigitalIo { port, .. } => assert!(*port < 3, "a report of port {port}"),
            Message::PinStateResponse { pin, .. } => {
                assert!(u64::from(*pin) < PINS, "state of pin {pin}")
            }
            m if *m == VERSION
                || *m == self.firmware
                || *m == self.capabilities
                || *m == self.mapping => {}
            other => panic!("io-server-firmata sent {other:?}"),
        }
    }
}

/// A valid query, and the reply it earns.
fn probe(rng: &mut Rng, allowed: &Allowed) -> (Vec<Message>, Message) {
    match rng.below(16) {
        0 => (
            vec![Message::SystemReset, Message::ProtocolVersionQuery],
            VERSION,
        ),
        1 => (vec![Message::CapabilityQuery], allowed.capabilities.clone()),
        2 | 3 => (vec![Message::AnalogMappingQuery], allowed.mapping.clone()),
        4..=8 => (vec![Message::FirmwareQuery], allowed.firmware.clone()),
        _ => (vec![Message::ProtocolVersionQuery], VERSION),
    }
}

/// A command with out-of-range values, or one this firmware does not implement: no reply.
fn out_of_range(rng: &mut Rng) -> Vec<u8> {
    let bad_pin = |rng: &mut Rng| (PINS + rng.below(128 - PINS)) as u8;
    let data = |rng: &mut Rng| rng.below(128) as u8;
    match rng.below(12) {
        0 => vec![0xF4, bad_pin(rng), rng.below(12) as u8],
        // Modes this board lacks (5..10 are I2C, OneWire, stepper...; 12.. unknown).
        1 => vec![
            0xF4,
            2 + rng.below(18) as u8,
            [5, 6, 7, 8, 9, 10][rng.below(6) as usize] + rng.below(2) as u8 * 7,
        ],
        2 => vec![0xF5, bad_pin(rng), 1],
        3 => vec![0x90 | (3 + rng.below(13)) as u8, 0x7F, 0x01],
        4 => vec![0xC0 | (6 + rng.below(10)) as u8, 1],
        5 => vec![0xD0 | (3 + rng.below(13)) as u8, 1],
        6 => vec![0xF0, 0x6D, bad_pin(rng), 0xF7],
        7 => vec![0xF0, 0x70, bad_pin(rng), 0x20, 0x04, 0x60, 0x12, 0xF7],
        8 => vec![0xF0, 0x6F, bad_pin(rng), 0x7F, 0x7F, 0x7F, 0xF7],
        // Analog writes at the 14-bit maximum to pins in no analog-output mode (A0..A5 are analog
        // inputs after a reset) and to the high nibble's pins past the board.
        9 => vec![0xE0 | (14 + rng.below(2)) as u8, 0x7F, 0x7F],
        // Sysex commands it does not implement (I2C, string data, scheduler, extended ID...).
        10 => {
            let id = [
                0x00, 0x71, 0x76, 0x77, 0x78, 0x7B, 0x7C, 0x7D, 0x7E, 0x61, 0x62,
            ][rng.below(11) as usize];
            let mut v = vec![0xF0, id];
            v.extend((0..rng.below(10)).map(|_| data(rng)));
            v.push(0xF7);
            v
        }
        // System bytes with no meaning here (MIDI's), and a stray END_SYSEX.
        _ => vec![
            [
                0xF1, 0xF2, 0xF3, 0xF6, 0xF7, 0xF8, 0xFA, 0xFB, 0xFC, 0xFD, 0xFE,
            ][rng.below(11) as usize],
        ],
    }
}

/// Feeds `frames` units to io-server-firmata and checks every probe's reply.
pub fn drive(chip: Chip, frames: u64, seed: u64) -> (Chip, String) {
    let mut host = Host {
        chip,
        parser: FirmataParser::new(Direction::FromBoard),
        inbox: Default::default(),
        bad: 0,
        bytes_out: 0,
        out: Vec::new(),
    };
    let second = host.chip.board().cycle_hz();
    // REPORT_VERSION and REPORT_FIRMWARE after reset, as StandardFirmata.
    host.run(second / 10);
    assert_eq!(
        host.inbox.pop_front(),
        Some(VERSION),
        "REPORT_VERSION after reset"
    );
    let firmware = host.inbox.pop_front().expect("REPORT_FIRMWARE after reset");
    assert!(
        matches!(&firmware, Message::Firmware(f) if f.name_str() == Some("io-server-firmata")),
        "{firmware:?}"
    );
    host.chip.arm_watches();
    for (ch, v) in VOLTS.iter().enumerate() {
        host.chip
            .board()
            .set_adc_voltage(ch as u8, *v)
            .expect("ADC channel");
    }
    let ask = |host: &mut Host, q: Message| {
        host.send(&q);
        host.run(second / 20);
        host.inbox
            .pop_front()
            .unwrap_or_else(|| panic!("no reply to {q:?}"))
    };
    let capabilities = ask(&mut host, Message::CapabilityQuery);
    let mapping = ask(&mut host, Message::AnalogMappingQuery);
    assert!(
        matches!(capabilities, Message::CapabilityResponse(_))
            && matches!(mapping, Message::AnalogMappingResponse(_))
    );
    let mut allowed = Allowed {
        firmware,
        capabilities,
        mapping,
        unasked: 0,
    };
    let mut rng = Rng::new(seed);
    let (mut random, mut corrupted, mut oversize, mut refused, mut probes) =
        (0u64, 0u64, 0u64, 0u64, 0u64);
    let mut bytes_in = 0u64;
    // The longest a query waited for its reply, in cycles.
    let mut longest = 0u64;
    for unit in 0..frames {
        let piece: Vec<u8> = match rng.below(4) {
            0 => {
                random += 1;
                (0..1 + rng.below(40))
                    .map(|_| rng.next_u64() as u8)
                    .collect()
            }
            1 => {
                corrupted += 1;
                let (queries, _) = probe(&mut rng, &allowed);
                let mut wire = [0u8; 64];
                let n = encode(queries.last().expect("a query"), &mut wire).expect("encodes");
                let mut b = wire[..n].to_vec();
                let i = rng.below(n as u64) as usize;
                match rng.below(4) {
                    0 => b[i] ^= 1 << rng.below(8),
                    1 => {
                        b.remove(i);
                    }
                    2 => b.insert(i, rng.next_u64() as u8),
                    _ => b.truncate(i),
                }
                b
            }
            2 => {
                oversize += 1;
                let mut b = vec![0xF0];
                b.extend((0..SYSEX_MAX + 1 + rng.below(284)).map(|_| rng.below(128) as u8));
                b.push(0xF7);
                b
            }
            _ => {
                refused += 1;
                out_of_range(&mut rng)
            }
        };
        bytes_in += piece.len() as u64;
        host.chip.board().push_uart_input(&piece);
        let (queries, want) = probe(&mut rng, &allowed);
        for q in &queries {
            host.send(q);
        }
        probes += 1;
        // The reply within the bound: the piece and the query on the wire, a capability response back,
        // and a quarter second.
        let bound = (piece.len() as u64 + 200) * BYTE_CYCLES + second / 4;
        let mut check = |m: &Message| allowed.check(m);
        let asked_at = host.chip.cycles();
        let answered = host.wait_for(bound, &want, &mut check);
        longest = longest.max(host.chip.cycles() - asked_at);
        assert!(
            answered,
            "io-server-firmata: unit {unit}: no {want:?} within {bound} cycles after {piece:02x?}"
        );
        // Then until the line is quiet, as a host waits for all it asked (a random piece may hold
        // queries of its own): a board answering faster than it is asked cannot keep up with a host
        // that never listens, and the ring would drop input for a reason that is not the firmware's.
        let quiet_by = host.chip.cycles() + bound;
        loop {
            let before = host.bytes_out;
            host.run(QUIET_BYTES * BYTE_CYCLES);
            while let Some(m) = host.inbox.pop_front() {
                allowed.check(&m);
            }
            if host.bytes_out == before && host.chip.board().uart_input_pending() == 0 {
                break;
            }
            assert!(
                host.chip.cycles() < quiet_by,
                "io-server-firmata: unit {unit}: the line never went quiet"
            );
        }
        if let Some(d) = host.chip.c_u16("dropped", 0) {
            assert_eq!(
                d, 0,
                "unit {unit}: received bytes uart.c dropped (its ring was full) after {piece:02x?}"
            );
        }
        if let Some(boots) = host.chip.c_global("fm_boots", 0) {
            assert_eq!(
                boots, 1,
                "unit {unit}: main started again after {piece:02x?}"
            );
        }
    }
    host.run(second / 10);
    let mut check = |m: &Message| allowed.check(m);
    while let Some(m) = host.inbox.pop_front() {
        check(&m);
    }
    assert_eq!(host.bad, 0, "malformed messages from the board");
    let dropped = host.chip.c_u16("dropped", 0);
    if let Some(d) = dropped {
        assert_eq!(d, 0, "received bytes uart.c dropped (its ring was full)");
    }
    let summary = format!(
        "{frames} units: {random} random, {corrupted} corrupted queries, {oversize} oversize sysex, {refused} out of range or \
         not implemented, each followed by a checked query ({probes}, all answered exactly); {} other messages, all well-formed \
         and possible; the longest wait for a reply {longest} cycles ({:.1} ms); {bytes_in} hostile bytes in, {} bytes out; \
         uart.c's dropped count {dropped:?}",
        allowed.unasked,
        longest as f64 * 1e3 / second as f64,
        host.bytes_out
    );
    (host.chip, summary)
}
