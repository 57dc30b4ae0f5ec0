//! `tether emulate --pty`: the UART on a pseudo-terminal, read by a separate program (`cat`).

use nix::sys::termios::{tcflush, FlushArg};
use std::io::{BufRead, BufReader, Read, Write};
use std::os::fd::AsFd;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

/// Starts `tether emulate --pty` with `args` on `image`; returns the child and the pty path it printed.
fn emulate_on_pty(args: &[&str], image: &Path) -> (Child, String) {
    let (child, path, _) = emulate_on_pty_with_stderr(args, image);
    (child, path)
}

/// Like [`emulate_on_pty`], and also returns tether's further stderr lines, read on a thread.
fn emulate_on_pty_with_stderr(args: &[&str], image: &Path) -> (Child, String, mpsc::Receiver<String>) {
    let mut tether = Command::new(env!("CARGO_BIN_EXE_tether"))
        .args(["emulate", "--pty"])
        .args(args)
        .arg("--image")
        .arg(image)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("tether");
    let mut stderr = BufReader::new(tether.stderr.take().unwrap());
    let mut line = String::new();
    stderr.read_line(&mut line).unwrap();
    let path = line.trim().strip_prefix("tether: USART0 on ").unwrap_or_else(|| panic!("{line:?}")).to_owned();
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in stderr.lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    (tether, path, rx)
}

/// Opens the pty as pySerial does: read-write, raw, and its input flushed right after the open, so
/// bytes the firmware sent before the open are gone.
fn open_like_pyserial(path: &str) -> std::fs::File {
    let port = std::fs::OpenOptions::new().read(true).write(true).open(path).expect("open the pty");
    tcflush(port.as_fd(), FlushArg::TCIFLUSH).expect("tcflush");
    port
}

/// How long the tests wait before opening the pty: far longer than the programs take to finish
/// unpaced, so without reset-on-open their output would be long sent (and flushed away).
const LATE: Duration = Duration::from_millis(500);

/// Reads `from` on a thread until `want` bytes (or end or error), then sends what it got: the test waits
/// on the receiver with a timeout, so a silent pty fails the test instead of hanging it.
fn read_in_background(mut from: impl Read + Send + 'static, want: usize) -> mpsc::Receiver<Vec<u8>> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let mut got = Vec::new();
        let mut buf = [0u8; 256];
        while got.len() < want {
            match from.read(&mut buf) {
                Ok(0) | Err(_) => break,
                Ok(n) => got.extend_from_slice(&buf[..n]),
            }
        }
        let _ = tx.send(got);
    });
    rx
}

#[test]
fn uart_output_is_readable_from_the_pty_by_cat() {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../emulator/tests/corpus");
    let golden = std::fs::read(corpus.join("golden/crc-Os.txt")).unwrap();
    let (mut tether, path) = emulate_on_pty(&[], &corpus.join("elf/crc-Os.elf"));

    let mut cat = Command::new("cat").arg(&path).stdout(Stdio::piped()).spawn().expect("cat");
    let out = cat.stdout.take().unwrap();
    let rx = read_in_background(out, golden.len());
    let got = rx.recv_timeout(Duration::from_secs(30));
    let _ = cat.kill();
    let _ = cat.wait();
    let status = tether.wait().unwrap();
    assert_eq!(got.expect("cat read nothing in 30 s"), golden);
    assert!(status.success());
}

/// Both ways: bytes written to the pty reach the firmware's USART0 input, its echo comes back.
#[test]
fn bytes_written_to_the_pty_reach_the_firmware() {
    let elf = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/echo.elf");
    let (mut tether, path, stderr) = emulate_on_pty_with_stderr(&["--max-cycles", "2000000000"], &elf);
    let mut port = std::fs::OpenOptions::new().read(true).write(true).open(&path).expect("open the pty");
    // Bytes sent while the board is still in reset (the boot delay after the open) are lost, as on an
    // Uno: write once it runs.
    let booted = stderr.recv_timeout(Duration::from_secs(30)).expect("no boot line");
    assert!(booted.contains("board reset"), "{booted}");
    port.write_all(b"ping.").unwrap();
    let rx = read_in_background(port, 5);
    let got = rx.recv_timeout(Duration::from_secs(30));
    let status = tether.wait().unwrap();
    assert_eq!(got.expect("no echo in 30 s"), b"PING.");
    assert!(status.success());
}

/// The board waits in reset for the client, like an Uno reset by its DTR pulse: a reader that opens the
/// pty late and flushes its input on open (pySerial) still gets the program's output from its first byte.
#[test]
fn a_late_client_that_flushes_on_open_still_sees_the_boot_output() {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../emulator/tests/corpus");
    let golden = std::fs::read(corpus.join("golden/crc-Os.txt")).unwrap();
    // Unpaced, so crc would be done long before the open if the board did not wait.
    let (mut tether, path) = emulate_on_pty(&["--speed", "0"], &corpus.join("elf/crc-Os.elf"));
    std::thread::sleep(LATE);
    let port = open_like_pyserial(&path);
    let rx = read_in_background(port, golden.len());
    let got = rx.recv_timeout(Duration::from_secs(30));
    let status = tether.wait().unwrap();
    assert_eq!(got.expect("nothing read in 30 s"), golden);
    assert!(status.success());
}

/// With --no-reset-on-open the board runs from the start: the same late, flushing client misses the
/// output, which is what the default protects against.
#[test]
fn no_reset_on_open_runs_before_the_client_and_its_flush_loses_the_output() {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../emulator/tests/corpus");
    let (mut tether, path) = emulate_on_pty(&["--speed", "0", "--no-reset-on-open"], &corpus.join("elf/crc-Os.elf"));
    std::thread::sleep(LATE);
    let port = open_like_pyserial(&path);
    let status = tether.wait().unwrap();
    let rx = read_in_background(port, 1);
    // tether has exited and the pty is gone: the read ends (EIO) with nothing.
    let got = rx.recv_timeout(Duration::from_secs(30)).expect("the read never ended");
    assert!(got.is_empty(), "got {got:?}");
    assert!(status.success());
}

/// Each reopen after a close resets the board again (an Uno's DTR pulse), and the new client talks to
/// the freshly booted firmware.
#[test]
fn reopening_the_pty_resets_the_board_again() {
    let elf = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/echo.elf");
    let (mut tether, path, stderr) =
        emulate_on_pty_with_stderr(&["--speed", "0", "--max-cycles", "100000000000"], &elf);
    let wait_for = |what: &str| loop {
        match stderr.recv_timeout(Duration::from_secs(30)) {
            Ok(line) if line.contains(what) => break,
            Ok(_) => {}
            Err(e) => panic!("no stderr line with {what:?}: {e}"),
        }
    };

    let mut port = open_like_pyserial(&path);
    wait_for("board reset");
    port.write_all(b"ab").unwrap();
    let rx = read_in_background(port, 2);
    assert_eq!(rx.recv_timeout(Duration::from_secs(30)).expect("no echo"), b"AB");
    // The reader thread dropped the port on its way out: the pty is closed, the board held in reset.
    wait_for("board held in reset");
    let mut port = open_like_pyserial(&path);
    wait_for("board reset");
    port.write_all(b"c.").unwrap();
    let rx = read_in_background(port, 2);
    assert_eq!(rx.recv_timeout(Duration::from_secs(30)).expect("no echo after the reopen"), b"C.");
    let status = tether.wait().unwrap();
    assert!(status.success());
}

/// The PIC16F877 on a pty: the corpus's `usart` program ("Hi PIC\r\n" at 19200 baud) read by `cat`, a
/// separate program; the board waits in reset until cat opens the pty, as the ATmega328P's does.
#[test]
fn a_pic16f877_usart_is_read_over_the_pty_by_cat() {
    let hex = Path::new(env!("CARGO_MANIFEST_DIR")).join("../emulator/tests/pic_corpus/usart.hex");
    let (mut tether, path) =
        emulate_on_pty(&["--mcu", "pic16f877", "--speed", "0", "--until-symbol", "done"], &hex);
    std::thread::sleep(LATE);
    let mut cat = Command::new("cat").arg(&path).stdout(Stdio::piped()).spawn().expect("cat");
    let rx = read_in_background(cat.stdout.take().unwrap(), 8);
    let got = rx.recv_timeout(Duration::from_secs(30));
    let _ = cat.kill();
    let _ = cat.wait();
    let status = tether.wait().unwrap();
    assert_eq!(got.expect("cat read nothing in 30 s"), b"Hi PIC\r\n");
    assert!(status.success());
}
