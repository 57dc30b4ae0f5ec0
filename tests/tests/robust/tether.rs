//! The hostile stream for images that speak tether-protocol frames, and its driver.
//!
//! Every unit of the stream is one of: random bytes ended by a delimiter; a valid request corrupted
//! (a flipped bit, a byte dropped, a byte inserted, the frame cut short before its delimiter, or a stray
//! 0x00 inside it); an oversize run of non-zero bytes; a good CRC around a random payload (a seq, an index
//! near the ones the image takes, random fields); a valid request the image must refuse (a value out of
//! range, a pin that does not exist, a message it does not take); or a valid request whose reply is
//! checked. Every reply is predicted, not tolerated: the stream also goes through tether-protocol's
//! `Decoder<N>` with the firmware's own buffer size, so the host knows which frame results the device
//! sees, and the image's [`Model`] says what each earns. A reply that was not predicted (a second
//! Identity after a restart, say) fails the run; so does a reply that does not come within its bound of
//! emulated cycles.

use std::collections::VecDeque;

use tether_emulator::rng::Rng;
use tether_protocol::{
    Body, Decoder, Envelope, ErrorCode, FrameError, HostDecoder, MAX_FRAME, encode, encode_raw,
};

use super::chip::Chip;

/// Error codes, by their wire index (ErrorCode as u8).
pub const ERROR_CODES: usize = 6;

/// The firmware's frame decoder, mirrored on the host with the same buffer size.
pub enum Mirror {
    /// float-q (its CQ_RX_BUF).
    B21(Decoder<21>),
    /// compact-q (CQ_RX_BUF).
    B24(Decoder<24>),
    /// firmware/lib with TETHER_STREAM_BUF 32.
    B32(Decoder<32>),
    /// firmware/lib with TETHER_STREAM_BUF 48.
    B48(Decoder<48>),
    /// firmware/lib's default TETHER_STREAM_BUF.
    B64(Decoder<64>),
}

impl Mirror {
    /// A decoder of `n` bytes (21, 24, 32, 48 or 64).
    pub fn new(n: usize) -> Self {
        match n {
            21 => Mirror::B21(Decoder::new()),
            24 => Mirror::B24(Decoder::new()),
            32 => Mirror::B32(Decoder::new()),
            48 => Mirror::B48(Decoder::new()),
            64 => Mirror::B64(Decoder::new()),
            _ => panic!("no mirror decoder of {n} bytes: add a variant to robust::tether::Mirror"),
        }
    }

    fn push(&mut self, b: u8) -> Option<Result<Vec<u8>, FrameError>> {
        let r = match self {
            Mirror::B21(d) => d.push(b),
            Mirror::B24(d) => d.push(b),
            Mirror::B32(d) => d.push(b),
            Mirror::B48(d) => d.push(b),
            Mirror::B64(d) => d.push(b),
        };
        r.map(|r| r.map(<[u8]>::to_vec))
    }
}

/// What the host expects back for one frame the device decodes.
#[derive(Debug, Clone)]
pub enum Expect {
    /// Exactly this message.
    Exact(Envelope),
    /// A reply with this seq that [`Model::check`] judges against the request.
    Reply(u8, Body),
    /// Some reply with this seq (a random payload whose effect the model does not follow).
    Any(u8),
}

/// The pacing a firmware needs beyond one delimited piece at a time: it stops reading its receive
/// ring for a while now and then (float-q's learning step, 28 ms at 19200 baud: 54 bytes' time), and a
/// run of bytes longer than its ring that arrives meanwhile would lose bytes. A host that obeys it
/// never overruns the ring:
/// - it sends at most `piece` bytes at once (what the ring holds while the firmware reads none);
/// - after a run whose last byte earns a reply, the reply shows the firmware has read the run, so the
///   next may follow it; after one whose last byte earns none (the middle of an oversize frame being
///   dropped, the delimiter that ends it, an empty frame), it waits `quiet` cycles from the run's last
///   byte (at least the longest time the firmware reads nothing, and the time to drain the ring);
/// - it cuts a run only where the firmware's decoder holds no frame it is storing (idle, or dropping
///   an oversize one to its delimiter): a frame that stopped half way would be forgotten after a few
///   ticks (float-q's step gate), which the mirror decoder does not follow. The driver checks this.
#[derive(Debug, Clone, Copy)]
pub struct Pace {
    /// The longest run of bytes sent at once.
    pub piece: usize,
    /// Cycles of quiet after a run whose last byte earns no reply.
    pub quiet: u64,
}

/// What an image's firmware answers, as the host predicts it.
pub trait Model {
    /// The firmware's frame buffer (the mirror decoder's size).
    fn decoder_buf(&self) -> usize;
    /// Cycles of one byte on the wire at the firmware's baud.
    fn byte_cycles(&self) -> u64;
    /// Whether the host waits for the replies to each delimited piece before sending the next (a slow
    /// link with a small receive ring); otherwise a whole unit goes at once, and now and then the next
    /// unit follows hard on it.
    fn piecewise(&self) -> bool;
    /// Pacing beyond [`piecewise`](Self::piecewise)'s (pieces cut to a length, quiet after some): none
    /// unless the firmware stops reading its ring for longer than a piece takes.
    fn pace(&self) -> Option<Pace> {
        None
    }
    /// Set up the run after the boot message (sensors, a learning run to keep going).
    fn prepare(&mut self, host: &mut Host, boot: &Envelope);
    /// A valid request the image must refuse, and the Error it earns.
    fn refused(&mut self, rng: &mut Rng) -> (Body, ErrorCode);
    /// A valid request whose reply is checked.
    fn checked(&mut self, rng: &mut Rng) -> Body;
    /// The reply to a checked request that arrived whole (the model follows any state it changes).
    fn on_checked(&mut self, seq: u8, body: &Body) -> Expect;
    /// The reply to a good-CRC payload that was not sent on purpose.
    fn unplanned(&mut self, payload: &[u8]) -> Expect;
    /// Whether a random payload would change the run's state (start or stop learning...): the stream
    /// then lengthens it until it does not.
    fn changes_state(&self, payload: &[u8]) -> bool;
    /// Variant indexes a random payload draws from.
    fn indexes(&self) -> &[u8];
    /// Checks a reply against its expectation.
    fn check(&mut self, got: &Envelope, want: &Expect);
    /// Whether a frame is an unsolicited report the firmware sends on its own (stepped over).
    fn is_report(&mut self, got: &Envelope) -> bool;
    /// Received bytes the firmware says it lost so far (its receive ring full, overruns, frame errors):
    /// the stream is paced so that none is, and the harness checks after every unit.
    fn input_lost(&self, chip: &Chip) -> u64;
    /// Whether the stream now and then sends the previous checked request again with its seq, as a
    /// session retries one whose reply was lost (io-server's exactly-once Act).
    fn retries(&self) -> bool {
        false
    }
    /// Every good-CRC payload the device takes, in order, before its expectation is asked for (the
    /// model forgets what a request in between makes the firmware forget).
    fn decoded(&mut self, _payload: &[u8]) {}
    /// After the stream: the device's own counts against the host's (where the firmware keeps them),
    /// returning what to print.
    fn finish(&mut self, host: &mut Host, seq: u8, tally: &Tally) -> String;
}

/// The host side of the link: the chip and what came back.
pub struct Host {
    /// The chip.
    pub chip: Chip,
    decoder: HostDecoder,
    /// Frames received and not yet taken.
    pub inbox: VecDeque<Result<Envelope, FrameError>>,
    /// Bytes the device sent.
    pub bytes_out: u64,
    out: Vec<(u64, u8)>,
}

impl Host {
    /// The host of `chip`.
    pub fn new(chip: Chip) -> Self {
        Self {
            chip,
            decoder: HostDecoder::new(),
            inbox: VecDeque::new(),
            bytes_out: 0,
            out: Vec::new(),
        }
    }

    /// Takes UART output off the board.
    pub fn collect(&mut self) {
        self.out.clear();
        let mut out = std::mem::take(&mut self.out);
        self.chip.board().drain_uart_output(&mut out);
        self.bytes_out += out.len() as u64;
        for &(_, byte) in &out {
            if let Some(r) = self.decoder.push_envelope(byte) {
                self.inbox.push_back(r);
            }
        }
        self.out = out;
    }

    /// Runs `cycles` more, collecting.
    pub fn run(&mut self, cycles: u64) {
        let end = self.chip.cycles() + cycles;
        self.chip.run_until(end);
        self.collect();
    }

    /// Sends raw bytes at the firmware's baud, from now on.
    pub fn send_raw(&mut self, bytes: &[u8]) {
        self.chip.board().push_uart_input(bytes);
    }

    /// Runs until a frame arrives (at most `max` cycles) and takes it.
    pub fn wait_frame(&mut self, max: u64, step: u64) -> Option<Result<Envelope, FrameError>> {
        let end = self.chip.cycles() + max;
        while self.inbox.is_empty() && self.chip.cycles() < end {
            self.run(step);
        }
        self.inbox.pop_front()
    }

    /// Sends `body` with `seq` and returns the reply (reports the model steps over are dropped).
    pub fn request(&mut self, model: &mut dyn Model, seq: u8, body: Body, max: u64) -> Body {
        let mut wire = [0u8; MAX_FRAME];
        let n = encode(
            &Envelope {
                seq,
                body: body.clone(),
            },
            &mut wire,
        )
        .expect("a request encodes");
        self.send_raw(&wire[..n]);
        loop {
            let got = self
                .wait_frame(max, 4 * model.byte_cycles())
                .unwrap_or_else(|| panic!("no reply to {body:?}"));
            let env = got.unwrap_or_else(|e| panic!("reply to {body:?} undecodable: {e}"));
            if model.is_report(&env) {
                continue;
            }
            assert_eq!(env.seq, seq, "seq of the reply to {body:?}: {env:?}");
            return env.body;
        }
    }
}

/// What the stream sent and what it earned.
#[derive(Debug, Default)]
pub struct Tally {
    /// Units of random bytes.
    pub random: u64,
    /// Corrupted requests.
    pub corrupted: u64,
    /// Of them, those a 0x00 inserted in front left whole.
    pub corrupted_whole: u64,
    /// Oversize runs.
    pub oversize: u64,
    /// Good CRCs around random payloads.
    pub raw_payload: u64,
    /// Valid requests the image refuses.
    pub refused: u64,
    /// Valid requests with checked replies.
    pub checked: u64,
    /// Units sent hard on the previous one.
    pub bursts: u64,
    /// Checked requests sent again with their first seq (a retry).
    pub retried: u64,
    /// Error replies predicted, by ErrorCode.
    pub errors: [u64; ERROR_CODES],
    /// Empty frames (0x00 with nothing before it).
    pub empty: u64,
    /// Replies checked.
    pub replies: u64,
    /// Random payloads whose reply was only seq-checked.
    pub any: u64,
    /// Runs cut from a longer piece by the model's [`Pace`].
    pub cuts: u64,
    /// Quiet waits after a run that earned no reply ([`Pace::quiet`]).
    pub quiet: u64,
}

/// A valid request sent on purpose, as the stream planned it.
enum Plan {
    Refused(ErrorCode),
    Checked,
}

/// Feeds `frames` units to the image behind `host` and checks every reply.
pub fn drive(host: &mut Host, model: &mut dyn Model, frames: u64, seed: u64) -> String {
    let byte = model.byte_cycles();
    let boot = match host.wait_frame(byte * 4_000, 4 * byte) {
        Some(Ok(env)) => env,
        other => panic!("{}: no boot message: {other:?}", host.chip.name),
    };
    host.chip.arm_watches();
    model.prepare(host, &boot);
    let mut mirror = Mirror::new(model.decoder_buf());
    let mut rng = Rng::new(seed);
    let mut tally = Tally::default();
    let mut expected: VecDeque<Expect> = VecDeque::new();
    let mut seq: u8 = 1;
    let mut burst_before = false;
    let mut wire = [0u8; MAX_FRAME];
    let buf = model.decoder_buf() as u64;
    // The longest a piece waited for all its replies, in cycles.
    let mut longest = 0u64;
    // The previous unit's checked request, for a retry.
    let mut last_checked: Option<(u8, Body)> = None;
    let pace = model.pace();
    // The mirror holds a frame it is storing (its bytes so far, no delimiter yet, not dropping it).
    let mut mid_frame = false;
    // The mirror drops bytes up to the next delimiter (an oversize frame).
    let mut discarding = false;

    for unit in 0..frames {
        seq = seq.wrapping_add(1);
        let mut planned: Option<(u8, Body, Plan)> = None;
        let class = rng.below(6);
        let corrupting = class == 1;
        let bytes: Vec<u8> = match class {
            0 => {
                tally.random += 1;
                let n = 1 + rng.below(40) as usize;
                let mut b: Vec<u8> = (0..n).map(|_| rng.next_u64() as u8).collect();
                b.push(0);
                b
            }
            1 => {
                tally.corrupted += 1;
                let body = model.checked(&mut rng);
                let n = encode(
                    &Envelope {
                        seq,
                        body: body.clone(),
                    },
                    &mut wire,
                )
                .expect("encodes");
                // A 0x00 inserted in front leaves the frame whole: then its reply is checked too.
                planned = Some((seq, body, Plan::Checked));
                corrupt(&mut rng, &wire[..n])
            }
            2 => {
                tally.oversize += 1;
                let n = (buf + 1 + rng.below(200)) as usize;
                let mut b: Vec<u8> = (0..n).map(|_| 1 + rng.below(255) as u8).collect();
                b.push(0);
                b
            }
            3 => {
                tally.raw_payload += 1;
                let idx = model.indexes();
                let mut p = vec![seq, idx[rng.below(idx.len() as u64) as usize]];
                if rng.below(8) == 0 {
                    p[1] = rng.next_u64() as u8;
                }
                let n = rng.below(buf.min(40) - 6) as usize;
                p.extend((0..n).map(|_| {
                    if rng.below(3) == 0 {
                        rng.next_u64() as u8 | 0x80
                    } else {
                        rng.next_u64() as u8
                    }
                }));
                let mut guard = 0;
                while model.changes_state(&p) {
                    p.push(1);
                    guard += 1;
                    assert!(guard < 8, "no harmless form of the payload {p:02x?}");
                }
                let n = encode_raw(&p, &mut wire).expect("frames");
                wire[..n].to_vec()
            }
            4 => {
                tally.refused += 1;
                let (body, code) = model.refused(&mut rng);
                let n = encode(
                    &Envelope {
                        seq,
                        body: body.clone(),
                    },
                    &mut wire,
                )
                .expect("encodes");
                planned = Some((seq, body, Plan::Refused(code)));
                wire[..n].to_vec()
            }
            _ => {
                tally.checked += 1;
                // A retry: the previous request again, with its seq.
                let (s, body) = match last_checked.take() {
                    Some(last) if model.retries() && rng.below(4) == 0 => {
                        tally.retried += 1;
                        last
                    }
                    _ => (seq, model.checked(&mut rng)),
                };
                let n = encode(
                    &Envelope {
                        seq: s,
                        body: body.clone(),
                    },
                    &mut wire,
                )
                .expect("encodes");
                last_checked = Some((s, body.clone()));
                planned = Some((s, body, Plan::Checked));
                wire[..n].to_vec()
            }
        };
        if class != 5 {
            last_checked = None;
        }
        let mut pieces: Vec<&[u8]> = if model.piecewise() {
            bytes.split_inclusive(|&b| b == 0).collect()
        } else {
            vec![&bytes[..]]
        };
        if let Some(p) = pace {
            let whole = pieces.len();
            pieces = pieces.into_iter().flat_map(|x| x.chunks(p.piece)).collect();
            tally.cuts += (pieces.len() - whole) as u64;
        }
        for piece in pieces {
            assert!(
                pace.is_none() || !mid_frame,
                "{}: unit {unit}: the pace cuts a frame the firmware is storing (it forgets one that \
                 stops half way): {piece:02x?}",
                host.chip.name
            );
            // Whether the run's last byte earns a reply.
            let mut last_earns = false;
            // Predict the replies from the same decoder the device runs.
            for &b in piece {
                last_earns = false;
                let pushed = mirror.push(b);
                if b == 0 {
                    (mid_frame, discarding) = (false, false);
                } else if let Some(Err(FrameError::Oversize { .. })) = pushed {
                    (mid_frame, discarding) = (false, true);
                } else if !discarding {
                    mid_frame = true;
                }
                let Some(result) = pushed else {
                    continue;
                };
                let want = match result {
                    Err(e) => match e.code() {
                        Some(code) => Expect::Exact(Envelope {
                            seq: 0,
                            body: Body::Error { code },
                        }),
                        None => {
                            tally.empty += 1;
                            continue;
                        }
                    },
                    Ok(payload) => {
                        model.decoded(&payload);
                        let env = tether_protocol::decode_payload(&payload).ok();
                        match (&planned, env) {
                            (Some((ps, body, plan)), Some(env))
                                if *ps == env.seq && *body == env.body =>
                            {
                                match plan {
                                    Plan::Refused(code) => Expect::Exact(Envelope {
                                        seq: env.seq,
                                        body: Body::Error { code: *code },
                                    }),
                                    Plan::Checked => {
                                        if corrupting {
                                            tally.corrupted_whole += 1;
                                        }
                                        model.on_checked(env.seq, &env.body)
                                    }
                                }
                            }
                            _ => model.unplanned(&payload),
                        }
                    }
                };
                if let Expect::Exact(Envelope {
                    body: Body::Error { code },
                    ..
                }) = &want
                {
                    tally.errors[*code as usize] += 1;
                }
                if let Expect::Any(_) = want {
                    tally.any += 1;
                }
                expected.push_back(want);
                last_earns = true;
            }
            host.send_raw(piece);
            // Now and then the next unit follows at once, while the device is still answering this one.
            if !model.piecewise() && !burst_before && bytes.len() < 24 && rng.below(4) == 0 {
                burst_before = true;
                tally.bursts += 1;
                continue;
            }
            burst_before = false;
            // Every byte taken and every reply in, within the bound: a hang fails here.
            let bound = (piece.len() as u64 + 8) * byte
                + 64 * byte * (expected.len() as u64 + 1)
                + host.chip.board().cycle_hz() / 4;
            let sent_at = host.chip.cycles();
            let deadline = sent_at + bound;
            let mut got;
            let step = 2 * byte;
            loop {
                got = take_reports(host, model);
                if host.chip.board().uart_input_pending() == 0 && got >= expected.len() {
                    break;
                }
                assert!(
                    host.chip.cycles() < deadline,
                    "{}: unit {unit}: hung: {} replies due, {got} in after {piece:02x?} ({:?})",
                    host.chip.name,
                    expected.len(),
                    host.inbox
                );
                host.run(step);
            }
            longest = longest.max(host.chip.cycles() - sent_at);
            // Nothing shows the firmware has read this run: quiet from its last byte on the wire.
            if let Some(p) = pace
                && !last_earns
            {
                tally.quiet += 1;
                let until = sent_at + piece.len() as u64 * byte + p.quiet;
                let now = host.chip.cycles();
                host.run(until.saturating_sub(now));
            }
            host.run(step);
            take_reports(host, model);
            let lost = model.input_lost(&host.chip);
            assert_eq!(
                lost, 0,
                "{}: unit {unit}: the firmware lost {lost} received bytes around {piece:02x?}",
                host.chip.name
            );
            while let Some(got) = host.inbox.pop_front() {
                let env = got.unwrap_or_else(|e| {
                    panic!(
                        "{}: unit {unit}: an undecodable reply ({e})",
                        host.chip.name
                    )
                });
                if model.is_report(&env) {
                    continue;
                }
                let want = expected.pop_front().unwrap_or_else(|| {
                    panic!(
                        "{}: unit {unit}: unasked frame {env:?} (a reset?)",
                        host.chip.name
                    )
                });
                let checked = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    model.check(&env, &want)
                }));
                if checked.is_err() {
                    panic!(
                        "{}: unit {unit}: {env:?} does not answer as {want:?} after {piece:02x?}",
                        host.chip.name
                    );
                }
                tally.replies += 1;
            }
            assert!(
                expected.is_empty(),
                "{}: unit {unit}: replies missing: {expected:?}",
                host.chip.name
            );
        }
    }
    let counts = model.finish(host, seq.wrapping_add(1), &tally);
    for code in [
        ErrorCode::BadCrc,
        ErrorCode::Undecodable,
        ErrorCode::UnknownMessage,
        ErrorCode::OutOfRange,
        ErrorCode::TooLong,
    ] {
        assert!(
            tally.errors[code as usize] > 0 || frames < 1_000,
            "no {code:?} in the stream"
        );
    }
    format!(
        "{frames} units ({} sent hard on the previous one, {} checked ones retried with their seq): {} random, {} corrupted ({} whole after all), {} oversize, \
         {} random payloads with a good CRC, {} refused, {} checked; {} replies checked ({} by seq only), {} bytes out; \
         Error replies predicted: bad CRC {}, undecodable {}, unknown {}, out of range {}, busy {}, too long {}; \
         empty frames {}; the longest wait for a piece's replies {longest} cycles ({:.1} ms){}; {counts}",
        tally.bursts,
        tally.retried,
        tally.random,
        tally.corrupted,
        tally.corrupted_whole,
        tally.oversize,
        tally.raw_payload,
        tally.refused,
        tally.checked,
        tally.replies,
        tally.any,
        host.bytes_out,
        tally.errors[0],
        tally.errors[1],
        tally.errors[2],
        tally.errors[3],
        tally.errors[4],
        tally.errors[5],
        tally.empty,
        longest as f64 * 1e3 / host.chip.board().cycle_hz() as f64,
        match pace {
            Some(p) => format!(
                "; paced: runs of at most {} bytes ({} pieces cut), {} quiet waits of {} cycles",
                p.piece, tally.cuts, tally.quiet, p.quiet
            ),
            None => String::new(),
        },
    )
}

/// Frames in the inbox that are not reports (reports stay, and are stepped over when taken).
fn take_reports(host: &mut Host, model: &mut dyn Model) -> usize {
    let mut kept = VecDeque::with_capacity(host.inbox.len());
    while let Some(r) = host.inbox.pop_front() {
        match &r {
            Ok(env) if model.is_report(env) => {}
            _ => kept.push_back(r),
        }
    }
    host.inbox = kept;
    host.inbox.len()
}

/// One of the ways a frame goes wrong on a line.
fn corrupt(rng: &mut Rng, frame: &[u8]) -> Vec<u8> {
    let mut b = frame.to_vec();
    let n = b.len();
    let i = rng.below(n as u64 - 1) as usize;
    match rng.below(5) {
        0 => b[i] ^= 1 << rng.below(8),
        1 => {
            b.remove(i);
        }
        2 => b.insert(i, rng.next_u64() as u8),
        // Cut short: the rest never came, the next delimiter ends it.
        3 => {
            b.truncate(i.max(1));
            b.push(0);
        }
        // A stray delimiter inside it: two broken frames.
        _ => b.insert(1 + rng.below(n as u64 - 1) as usize, 0),
    }
    b
}

/// Variant indexes of the host-to-device messages (firmware/lib/tether_msg_req.c's
/// `tether_kind_is_request`).
const REQUEST_KINDS: [u64; 21] = [
    0, 2, 6, 7, 8, 10, 11, 13, 14, 16, 17, 18, 19, 21, 23, 25, 26, 27, 28, 29, 31,
];
/// Indexes past the message set.
const BODY_VARIANTS: u64 = 33;

/// What tether-protocol's `read_varint` makes of the variant index (None: undecodable).
pub fn index_of(rest: &[u8]) -> Option<u64> {
    let mut value = 0u64;
    for (i, &b) in rest.iter().take(5).enumerate() {
        value |= u64::from(b & 0x7F) << (7 * i);
        if b & 0x80 == 0 {
            return Some(value);
        }
    }
    None
}

/// What firmware/lib's `tether_decode_req` makes of a good-CRC payload: a request, or the seq and
/// ErrorCode of the Error the firmware answers. An index that is no request (past the message set, or
/// a message the device sends) is UnknownMessage before any field is read; a request postcard
/// rejects, Undecodable.
pub fn firmware_lib_decode(payload: &[u8]) -> Result<Envelope, (u8, ErrorCode)> {
    let seq = payload.first().copied().unwrap_or(0);
    let Some(index) = payload.get(1..).and_then(index_of) else {
        return Err((seq, ErrorCode::Undecodable));
    };
    if index >= BODY_VARIANTS || !REQUEST_KINDS.contains(&index) {
        return Err((seq, ErrorCode::UnknownMessage));
    }
    tether_protocol::decode_payload(payload)
        .map_err(|e| (seq, e.code().unwrap_or(ErrorCode::Undecodable)))
}
