//! The USART transmitter's timing to the cycle: the corpus program `txtiming` (two bytes back to back
//! at 19200 baud, SPBRG 12, BRGH 1: 52 cycles a bit) is stepped one instruction at a time in tether and
//! in gpsim, and every change of TXSTA.TRMT, PIR1.TXIF and the TX pin RC6 (read through PORTC) is
//! logged with the cycle the next instruction starts at (the first cycle an instruction sees it).
//!
//! tether follows the datasheet (DS30292, 10.1 and 10.2.1; see `src/pic14/peripherals/usart.rs`): the
//! BRG restarts at the SPBRG write (cycle 2), so shift clocks fall on cycles 2 + 52k; the first byte
//! moves into the empty TSR at its write (TRMT falls); its frame starts on the next shift clock (54);
//! the TSR holds it until its stop bit has been transmitted (574), when the waiting byte moves in (TXIF
//! rises) and starts on that same clock; TRMT rises when the second stop bit ends (1094).
//!
//! gpsim 0.31 gives the same line (bits, their order and length) but: its BRG keeps the phase it had
//! before the SPBRG write (shift clocks on 52k, an edge seen from the cycle after); it sets TRMT or
//! moves TXREG into the TSR when the stop bit *begins*, one bit time early (TXIF at 521 rather than
//! 574, TRMT at 1041 rather than 1094); and TXIF reads 0 for one cycle two cycles after a write that
//! went straight into the TSR. Written down in `pic_corpus/PROVENANCE.md`.

mod pic_common;
use pic_common::*;

use tether_emulator::pic14::Pic16f877;

/// Instructions stepped: the 1100-NOP window, the TRMT check and `done`.
const STEPS: usize = 1_150;
/// Instruction cycles a bit: 4 (BRGH) * (SPBRG 12 + 1).
const BIT: u64 = 52;
/// The SPBRG write's cycle (the BRG restarts there).
const SPBRG_WRITE: u64 = 2;
/// The SPEN write's cycle (TXIF rises, the TX pin goes to idle high).
const SPEN_WRITE: u64 = 6;
/// The first TXREG write's cycle (into the empty TSR).
const FIRST_WRITE: u64 = 8;
/// The second TXREG write's cycle (waits in TXREG).
const SECOND_WRITE: u64 = 11;
/// TXSTA, PIR1 and PORTC (data addresses) and the bits followed in them.
const TXSTA: u16 = 0x98;
const PIR1: u16 = 0x0C;
const PORTC: u16 = 0x07;
const TRMT: u8 = 1 << 1;
const TXIF: u8 = 1 << 4;
const TX_PIN: u8 = 1 << 6;
/// The bytes sent.
const BYTES: [u8; 2] = [0x55, 0x0F];

/// A signal the log follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Signal {
    Trmt,
    Txif,
    Tx,
}

/// One change: the first cycle an instruction sees the new level.
type Event = (u64, Signal, bool);

fn levels(txsta: u8, pir1: u8, portc: u8) -> [(Signal, bool); 3] {
    [
        (Signal::Trmt, txsta & TRMT != 0),
        (Signal::Txif, pir1 & TXIF != 0),
        (Signal::Tx, portc & TX_PIN != 0),
    ]
}

/// Appends the changes from `before` (or all levels when there is none) to `now` at `cycle`.
fn note(
    log: &mut Vec<Event>,
    before: &mut Option<[(Signal, bool); 3]>,
    now: [(Signal, bool); 3],
    cycle: u64,
) {
    for (i, &(s, v)) in now.iter().enumerate() {
        if before.is_none_or(|b| b[i].1 != v) {
            log.push((cycle, s, v));
        }
    }
    *before = Some(now);
}

fn tether_log() -> (Vec<Event>, Pic16f877) {
    let mut board = board_for("txtiming");
    let mut log = Vec::new();
    let mut before = None;
    for _ in 0..STEPS {
        board.run_for(1).expect("runs");
        let now = levels(
            board.register(TXSTA),
            board.register(PIR1),
            board.register(PORTC),
        );
        note(&mut log, &mut before, now, board.cycles());
    }
    (log, board)
}

/// gpsim's log: `step` then the three registers, `STEPS` times; each step's trace line gives the cycle
/// the instruction it runs starts at, which is the cycle the registers printed before it were read at.
fn gpsim_log() -> Vec<Event> {
    let mut script = format!("load {}\n", corpus_dir().join("txtiming.cod").display());
    for _ in 0..STEPS {
        script.push_str("step\ntxsta\npir1\nportc\n");
    }
    script.push_str("quit\n");
    let path = std::env::temp_dir().join(format!("tether-txtiming-{}.stc", std::process::id()));
    std::fs::write(&path, script).expect("temp script");
    let out = std::process::Command::new("gpsim")
        .args(["-i", "-c"])
        .arg(&path)
        .stdin(std::process::Stdio::null())
        .output()
        .expect("gpsim must be installed for the oracle test (apt-get install gpsim)");
    let _ = std::fs::remove_file(&path);
    let text = String::from_utf8_lossy(&out.stdout);
    let mut log = Vec::new();
    let mut before = None;
    let (mut txsta, mut pir1, mut portc) = (None, None, None);
    for line in text.lines() {
        let line = line.replace("**gpsim> ", "");
        let line = line.trim();
        let hex = |v: &str| u8::from_str_radix(v.trim(), 16).ok();
        if let Some(v) = line.strip_prefix("txsta = 0x") {
            txsta = hex(v);
        } else if let Some(v) = line.strip_prefix("pir1 = 0x") {
            pir1 = hex(v);
        } else if let Some(v) = line.strip_prefix("portc = 0x") {
            portc = hex(v);
        } else if let Some(cycle) = line
            .strip_prefix("0x")
            .and_then(|l| l.split_whitespace().next())
        {
            // An instruction's trace line: the registers read just before were the state at its cycle.
            let cycle = u64::from_str_radix(cycle, 16).expect("cycle");
            if let (Some(t), Some(p), Some(c)) = (txsta.take(), pir1.take(), portc.take()) {
                note(&mut log, &mut before, levels(t, p, c), cycle);
            }
        }
    }
    log
}

/// The frame of `byte` starting at `start`: the TX pin's changes (start bit, data LSb first, stop bit).
fn frame_edges(byte: u8, start: u64, level_before: bool) -> Vec<Event> {
    let mut bits = vec![false];
    bits.extend((0..8).map(|i| byte >> i & 1 != 0));
    bits.push(true);
    let mut out = Vec::new();
    let mut level = level_before;
    for (i, &b) in bits.iter().enumerate() {
        if b != level {
            out.push((start + i as u64 * BIT, Signal::Tx, b));
            level = b;
        }
    }
    out
}

/// The log the datasheet's timing gives for `txtiming`.
fn datasheet_log() -> Vec<Event> {
    let first_start = SPBRG_WRITE + BIT * (FIRST_WRITE - SPBRG_WRITE).div_ceil(BIT);
    let first_end = first_start + 10 * BIT;
    let second_end = first_end + 10 * BIT;
    let mut log = vec![
        (1, Signal::Trmt, true),
        (1, Signal::Txif, false),
        (1, Signal::Tx, false),
        (SPEN_WRITE + 1, Signal::Txif, true),
        (SPEN_WRITE + 1, Signal::Tx, true),
        (FIRST_WRITE + 1, Signal::Trmt, false),
        (SECOND_WRITE + 1, Signal::Txif, false),
    ];
    log.extend(frame_edges(BYTES[0], first_start, true));
    // The stop bit ends: the second byte moves into the TSR (TXIF) and its start bit begins.
    log.push((first_end, Signal::Txif, true));
    log.extend(frame_edges(BYTES[1], first_end, true));
    log.push((second_end, Signal::Trmt, true));
    log
}

#[test]
fn tether_transmits_with_the_datasheets_timing() {
    let (log, mut board) = tether_log();
    let mut want = datasheet_log();
    want.sort_by_key(|e| (e.0, e.1 as u8));
    let mut got = log.clone();
    got.sort_by_key(|e| (e.0, e.1 as u8));
    assert_eq!(got, want);
    // What a UART reader gets: each byte stamped with the end of its stop bit.
    let out: Vec<(u64, u8)> = board.uart_output().collect();
    assert_eq!(out, vec![(574, BYTES[0]), (1094, BYTES[1])]);
}

#[test]
#[ignore = "oracle: needs gpsim, run from .ci/run"]
fn gpsim_differs_from_tether_as_written_down() {
    let (tether, _) = tether_log();
    let gpsim = gpsim_log();
    if std::env::var_os("TXTIMING_PRINT").is_some() {
        println!("tether {tether:?}\ngpsim {gpsim:?}");
    }
    // The same line: the same bits with the same lengths, gpsim's shift clocks 2 cycles before
    // tether's (its BRG kept the phase it had before the SPBRG write at cycle 2) and its edges seen one
    // cycle after the shift clock (an event at cycle t after the instruction starting at t).
    let tx = |log: &[Event]| -> Vec<(u64, bool)> {
        log.iter()
            .filter(|e| e.1 == Signal::Tx)
            .map(|e| (e.0, e.2))
            .collect()
    };
    let shifted: Vec<(u64, bool)> = tx(&tether)
        .iter()
        .map(|&(c, v)| if c > FIRST_WRITE { (c - 1, v) } else { (c, v) })
        .collect();
    assert_eq!(shifted, tx(&gpsim));
    let at = |log: &[Event], s: Signal, v: bool, after: u64| {
        log.iter()
            .find(|e| e.1 == s && e.2 == v && e.0 > after)
            .map(|e| e.0)
    };
    // gpsim's TXIF reads 0 for one cycle two cycles after the write that went straight into the TSR.
    assert_eq!(
        at(&gpsim, Signal::Txif, false, SPEN_WRITE + 1),
        Some(FIRST_WRITE + 2)
    );
    assert_eq!(
        at(&gpsim, Signal::Txif, true, FIRST_WRITE + 2),
        Some(FIRST_WRITE + 3)
    );
    // TXIF and the TX pin go high at SPEN, TRMT falls at the first write: the same cycle in both.
    for (s, v, after) in [
        (Signal::Txif, true, 1),
        (Signal::Tx, true, 1),
        (Signal::Trmt, false, 1),
    ] {
        assert_eq!(
            at(&gpsim, s, v, after),
            at(&tether, s, v, after),
            "{s:?} -> {v}"
        );
    }
    // The waiting byte moves into the TSR (TXIF rises): gpsim when the first stop bit begins (521),
    // tether when it has been transmitted (574), a bit time and the phase later.
    assert_eq!(at(&gpsim, Signal::Txif, true, SECOND_WRITE + 2), Some(521));
    assert_eq!(at(&tether, Signal::Txif, true, SECOND_WRITE + 2), Some(574));
    // TRMT rises: gpsim as the second stop bit begins (1041), tether when it ends (1094).
    assert_eq!(at(&gpsim, Signal::Trmt, true, FIRST_WRITE), Some(1041));
    assert_eq!(at(&tether, Signal::Trmt, true, FIRST_WRITE), Some(1094));
}
