//! `--pty`: USART0 (the PIC16F877's USART) on a pseudo-terminal that any serial program can open, paced to
//! real time. Works on either MCU through [`Board`]; the caller passes the MCU's own chunk step.
//!
//! By default the pty behaves like an Uno's USB serial port: opening a serial port pulses DTR, which
//! resets the board, so a client that opens the port always sees the firmware boot (pySerial even
//! flushes its input on open, so bytes sent before that are lost). The board is held in reset while no
//! client has the pty open, started [`BOOT_DELAY`] after one opens it, and reset again each time a
//! client reopens it after closing.
//!
//! How an open is detected: this process does not keep the slave side open, and polls the master.
//! Linux reports POLLHUP on a pty master exactly while no process holds the slave open (the kernel
//! sets TTY_OTHER_CLOSED on the master when the slave's last descriptor closes and clears it when the
//! slave is opened again), so POLLHUP going away is the open and coming back is the close. Unlike
//! scanning /proc/*/fd this sees every process, needs no permission to read other processes' fds and
//! costs one syscall per look.
use anyhow::{Context, Result};
use nix::fcntl::{fcntl, FcntlArg, OFlag};
use nix::poll::{poll, PollFd, PollFlags, PollTimeout};
use nix::sys::termios::{cfmakeraw, tcgetattr, tcsetattr, SetArg};
use std::collections::VecDeque;
use std::io::{ErrorKind, Read, Write};
use std::os::fd::{AsFd, AsRawFd, OwnedFd};
use std::os::unix::fs::OpenOptionsExt;
use std::time::{Duration, Instant};
use super::End;
use tether_emulator::EmuError;
use tether_emulator::board::Board;

/// Bytes kept for a reader that is slow or not there yet; beyond this the oldest are dropped (a real
/// UART has no flow control either) and counted.
const MAX_PENDING: usize = 1 << 20;
/// How long the end of a run waits for a reader to take the last bytes.
const LINGER: Duration = Duration::from_secs(5);
/// How far emulated time may fall behind the wall clock before it slips (one chunk of a 16 MHz chip).
const MAX_LAG: Duration = Duration::from_millis(1);
/// The longest single pacing sleep, so input is still read often.
const MAX_SLEEP: Duration = Duration::from_millis(20);

/// How long after a client opens the pty the board leaves reset, as an Uno's bootloader waits before
/// starting the sketch; it also covers the client's settings and input flush right after its open.
pub(super) const BOOT_DELAY: Duration = Duration::from_millis(300);
/// How often a board held in reset looks whether a client opened the pty.
const OPEN_POLL: Duration = Duration::from_millis(5);

/// How a `--pty` run goes (the stop conditions are the step's: see [`run`]).
pub(super) struct Options {
    /// Emulated time per wall time; 0 = unpaced (board time is [`Board::cycle_hz`] cycles a second).
    pub speed: f64,
    /// Hold the board in reset until a client opens the pty, and reset it on each reopen.
    pub reset_on_open: bool,
    /// What data RAM holds after each of those resets.
    pub ram_fill: tether_emulator::power_on_ram::PowerOnRam,
}

/// Where the board is with respect to the pty's client (with `reset_on_open`).
#[derive(Debug, Clone, Copy)]
enum Link {
    /// No client has the pty open: the board is held in reset.
    Closed,
    /// A client opened it; the board leaves reset at this instant.
    Booting(Instant),
    /// The board runs.
    Running,
}

/// Run `board` with its USART bridged to a new pty whose path is printed on stderr. `step` runs one chunk
/// of the board and says when the run is over (--max-cycles counted from the last reset, the symbol);
/// `world`, if any, is ticked after each chunk and re-wired after each reset.
pub(super) fn run<B: Board>(
    board: &mut B,
    opts: &Options,
    mut world: Option<&mut super::wired::Wired>,
    mut step: impl FnMut(&mut B) -> Result<Option<End>, EmuError>,
) -> Result<End> {
    let Options { speed, reset_on_open, ram_fill } = *opts;
    let clock = board.cycle_hz();
    let mut out = Vec::new();
    let pair = nix::pty::openpty(None, None).context("creating a pseudo-terminal")?;
    // Raw: no echo, no CR/LF translation, no line buffering; bytes pass as the firmware sends them.
    let mut termios = tcgetattr(pair.slave.as_fd()).context("reading the pty's settings")?;
    cfmakeraw(&mut termios);
    tcsetattr(pair.slave.as_fd(), SetArg::TCSANOW, &termios).context("making the pty raw")?;
    let path = nix::unistd::ttyname(pair.slave.as_fd()).context("naming the pty")?;
    fcntl(pair.master.as_raw_fd(), FcntlArg::F_SETFL(OFlag::O_NONBLOCK)).context("pty non-blocking")?;
    eprintln!("tether: USART0 on {}", path.display());
    // Without reset-on-open the slave stays open here, so what the firmware sends waits in the pty for
    // a reader that comes later. With it the slave must be closed here, or POLLHUP never shows.
    let mut slave = (!reset_on_open).then_some(pair.slave);
    let mut master = std::fs::File::from(pair.master);
    let mut link = if reset_on_open { Link::Closed } else { Link::Running };

    let mut started = Instant::now();
    let mut pending = VecDeque::new();
    let mut dropped = 0u64;
    let mut buf = [0u8; 512];
    let stop = loop {
        if reset_on_open {
            let open = !hung_up(&master)?;
            link = match (link, open) {
                (Link::Closed, true) => Link::Booting(Instant::now() + BOOT_DELAY),
                (Link::Booting(at), true) if Instant::now() >= at => {
                    // The DTR pulse: a power-on reset, so the firmware boots for this client.
                    board.reset();
                    board.fill_power_on_ram(ram_fill);
                    if let Some(w) = world.as_deref_mut() {
                        w.reattach(board)?;
                    }
                    pending.clear();
                    started = Instant::now();
                    say(&format!("a client opened {}: board reset", path.display()));
                    Link::Running
                }
                (Link::Running, false) => {
                    say(&format!("the client closed {}: board held in reset", path.display()));
                    Link::Closed
                }
                (_, false) => Link::Closed,
                (other, true) => other,
            };
            if !matches!(link, Link::Running) {
                // A chip in reset ignores its RX pin: whatever a client sent before the boot is gone.
                discard_input(&mut master)?;
                std::thread::sleep(OPEN_POLL);
                continue;
            }
        }
        loop {
            match master.read(&mut buf) {
                Ok(0) => break,
                Ok(n) => board.push_uart_input(&buf[..n]),
                Err(e) if e.kind() == ErrorKind::WouldBlock => break,
                // EIO: no reader has the pty open right now; nothing to read.
                Err(e) if e.raw_os_error() == Some(nix::libc::EIO) => break,
                Err(e) => return Err(e).context("reading the pty"),
            }
        }
        let stop = step(board)?;
        if let Some(w) = world.as_deref_mut() {
            w.tick(board)?;
        }
        board.drain_uart_output(&mut out);
        pending.extend(out.drain(..).map(|(_, byte)| byte));
        while pending.len() > MAX_PENDING {
            pending.pop_front();
            dropped += 1;
        }
        flush(&mut master, &mut pending)?;
        if let Some(stop) = stop {
            break stop;
        }
        if speed > 0.0 {
            let emulated = Duration::from_secs_f64(board.cycles() as f64 / clock as f64 / speed);
            let elapsed = started.elapsed();
            match emulated.checked_sub(elapsed) {
                Some(ahead) => std::thread::sleep(ahead.min(MAX_SLEEP)),
                // Behind (an oversleep, a busy machine): slip rather than catch up, so the board never
                // runs faster than real time and its bytes never beat the wire.
                None if elapsed - emulated > MAX_LAG => started += elapsed - emulated - MAX_LAG,
                None => {}
            }
        }
    };
    // Let a reader take what is left before the pty disappears. Opening the slave now (to see what is
    // still unread) is harmless: nothing watches for opens any more.
    let slave: OwnedFd = match slave.take() {
        Some(fd) => fd,
        None => std::fs::OpenOptions::new()
            .read(true)
            .custom_flags(nix::libc::O_NOCTTY | nix::libc::O_NONBLOCK)
            .open(&path)
            .with_context(|| format!("opening {}", path.display()))?
            .into(),
    };
    let deadline = Instant::now() + LINGER;
    while Instant::now() < deadline {
        flush(&mut master, &mut pending)?;
        let mut fds = [PollFd::new(slave.as_fd(), PollFlags::POLLIN)];
        let unread = poll(&mut fds, PollTimeout::ZERO).context("polling the pty")? > 0;
        if pending.is_empty() && !unread {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    if dropped > 0 {
        say(&format!("{dropped} UART bytes dropped: no reader took them from the pty in time"));
    }
    Ok(stop)
}

/// Whether no process has the pty's slave side open (POLLHUP on the master; see the module docs).
fn hung_up(master: &std::fs::File) -> Result<bool> {
    let mut fds = [PollFd::new(master.as_fd(), PollFlags::POLLIN)];
    poll(&mut fds, PollTimeout::ZERO).context("polling the pty")?;
    Ok(fds[0].revents().is_some_and(|r| r.contains(PollFlags::POLLHUP)))
}

/// Read and drop whatever a client sent while the board was in reset.
fn discard_input(master: &mut std::fs::File) -> Result<()> {
    let mut buf = [0u8; 512];
    loop {
        match master.read(&mut buf) {
            Ok(1..) => {}
            Ok(0) => return Ok(()),
            Err(e) if e.kind() == ErrorKind::WouldBlock => return Ok(()),
            Err(e) if e.raw_os_error() == Some(nix::libc::EIO) => return Ok(()),
            Err(e) => return Err(e).context("reading the pty"),
        }
    }
}

/// A message on stderr that never fails the run: a caller that stopped reading stderr (a test that
/// took the pty path and dropped the pipe) must not make `eprintln!` panic.
fn say(msg: &str) {
    let _ = writeln!(std::io::stderr(), "tether: {msg}");
}

/// Write as much of `pending` as the pty takes now.
fn flush(master: &mut std::fs::File, pending: &mut VecDeque<u8>) -> Result<()> {
    while !pending.is_empty() {
        let (front, _) = pending.as_slices();
        match master.write(front) {
            Ok(0) => break,
            Ok(n) => {
                pending.drain(..n);
            }
            Err(e) if e.kind() == ErrorKind::WouldBlock => break,
            Err(e) => return Err(e).context("writing to the pty"),
        }
    }
    Ok(())
}
