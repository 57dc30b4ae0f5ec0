//! compact-q's own protocol path (firmware/compact-q/cq_wire.c) on the host, against the golden
//! vectors (protocol/golden/frames.json) and tether-protocol's `Decoder<24>`:
//!
//! * every golden payload, framed by `cq_send`, is the golden frame byte for byte;
//! * every golden frame fed to `cq_rx_byte` gives its payload (or TooLong, for those that decode past
//!   compact-q's 24-byte buffer);
//! * a long stream of good, corrupted, truncated, re-framed and random bytes gives, result for result,
//!   what the Rust decoder gives.
//!
//! Built with the system C compiler (`cc`); with none the test fails and says what to install.

use std::fs;
use std::io::{BufRead, BufReader, Write};
use std::path::PathBuf;
use std::process::{Command, Stdio};

use tether_protocol::{Decoder, FrameError, HostDecoder};
use tether_tests::repo_root;

/// CQ_RX_BUF.
const RX_BUF: usize = 24;

/// The host build of cq_wire.c, compiled once: the tests run in parallel, and one compiling the file
/// while another runs it fails with "permission denied" (the executable being rewritten).
fn build() -> PathBuf {
    static EXE: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    EXE.get_or_init(compile).clone()
}

fn compile() -> PathBuf {
    let dir = repo_root().join("firmware/compact-q");
    let exe = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("compact_q_host_wire");
    let out = Command::new("cc")
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O1",
            "-DCQ_HOST",
            "-o",
        ])
        .arg(&exe)
        .arg(dir.join("test/host_wire.c"))
        .arg(dir.join("cq_wire.c"))
        .output()
        .unwrap_or_else(|e| {
            panic!("no C compiler: running `cc` failed ({e}); install gcc and rerun")
        });
    assert!(
        out.status.success(),
        "cq_wire.c does not compile warning-free:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    exe
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn unhex(text: &str) -> Vec<u8> {
    (0..text.len() / 2)
        .map(|i| u8::from_str_radix(&text[2 * i..2 * i + 2], 16).expect("hex"))
        .collect()
}

/// Runs the filter on `input` lines and returns its output lines.
fn run(exe: &PathBuf, input: &str) -> Vec<String> {
    let mut child = Command::new(exe)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("runs");
    let mut stdin = child.stdin.take().expect("stdin");
    let text = input.to_string();
    let writer = std::thread::spawn(move || stdin.write_all(text.as_bytes()).expect("writes"));
    let lines: Vec<String> = BufReader::new(child.stdout.take().expect("stdout"))
        .lines()
        .map(|l| l.expect("a line"))
        .collect();
    writer.join().expect("writer");
    assert!(child.wait().expect("exits").success(), "the filter failed");
    lines
}

/// The golden frames and their payloads.
fn golden() -> Vec<(String, Vec<u8>, Vec<u8>)> {
    let text =
        fs::read_to_string(repo_root().join("protocol/golden/frames.json")).expect("frames.json");
    let vectors: Vec<serde_json::Value> = serde_json::from_str(&text).expect("JSON");
    vectors
        .iter()
        .map(|v| {
            let frame = unhex(v["frame"].as_str().expect("a frame"));
            let mut d = HostDecoder::new();
            let payload = frame
                .iter()
                .find_map(|&b| d.push(b).map(|r| r.map(<[u8]>::to_vec)))
                .expect("ends")
                .expect("decodes");
            (
                v["name"].as_str().unwrap_or("?").to_string(),
                frame,
                payload,
            )
        })
        .collect()
}

/// The firmware's result line for a Rust decoder result.
fn expected_line(r: Result<&[u8], FrameError>) -> String {
    match r {
        Ok(p) => format!("F {}", hex(p)),
        Err(FrameError::Empty) => "E 2".into(),
        Err(FrameError::Oversize { .. }) => "E 3".into(),
        Err(FrameError::Cobs | FrameError::TooShort { .. }) => "E 4".into(),
        Err(FrameError::Crc { .. }) => "E 5".into(),
        Err(e) => panic!("the streaming decoder gave {e:?}"),
    }
}

#[test]
fn golden_vectors_both_ways() {
    let exe = build();
    let vectors = golden();
    assert!(vectors.len() > 20, "golden vectors: {}", vectors.len());
    let input: String = vectors
        .iter()
        .map(|(_, _, p)| format!("S {}\n", hex(p)))
        .collect();
    let out = run(&exe, &input);
    assert_eq!(out.len(), vectors.len());
    for ((name, frame, _), line) in vectors.iter().zip(&out) {
        assert_eq!(line, &format!("T {}", hex(frame)), "cq_send of {name}");
    }
    let input: String = vectors
        .iter()
        .map(|(_, f, _)| format!("R {}\n", hex(f)))
        .collect();
    let out = run(&exe, &input);
    let mut fits = 0;
    for ((name, frame, _), line) in vectors.iter().zip(&out) {
        let mut d: Decoder<RX_BUF> = Decoder::new();
        let want = frame
            .iter()
            .find_map(|&b| d.push(b).map(|r| expected_line(r)))
            .expect("a result");
        fits += usize::from(want.starts_with('F'));
        assert_eq!(line, &want, "cq_rx_byte of {name}");
    }
    assert!(
        fits > 10,
        "only {fits} golden frames fit the 24-byte buffer"
    );
}

#[test]
fn decoder_agrees_with_rust_on_a_hostile_stream() {
    let exe = build();
    let vectors = golden();
    let mut x: u64 = 0x2777_F31E_0E01_4D2D;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    let mut stream = Vec::new();
    for _ in 0..20_000 {
        let (_, frame, _) = &vectors[(next() % vectors.len() as u64) as usize];
        let mut f = frame.clone();
        match next() % 6 {
            0 => {
                let i = (next() % f.len() as u64) as usize;
                f[i] ^= 1 << (next() % 8);
            }
            1 => f.truncate((next() % f.len() as u64) as usize),
            2 => f.insert((next() % f.len() as u64) as usize, next() as u8),
            3 => f = (0..next() % 40).map(|_| next() as u8).collect(),
            _ => {}
        }
        stream.extend_from_slice(&f);
    }
    let mut d: Decoder<RX_BUF> = Decoder::new();
    let want: Vec<String> = stream
        .iter()
        .filter_map(|&b| d.push(b).map(expected_line))
        .collect();
    let input: String = stream
        .chunks(512)
        .map(|c| format!("R {}\n", hex(c)))
        .collect();
    let got = run(&exe, &input);
    assert!(want.len() > 10_000, "results: {}", want.len());
    assert_eq!(got.len(), want.len(), "result count");
    for (i, (g, w)) in got.iter().zip(&want).enumerate() {
        assert_eq!(g, w, "result {i}");
    }
}
