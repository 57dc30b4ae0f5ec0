//! What the CLI tests share: running the `tether` binary as a user does, and insisting it succeeded.
#![allow(dead_code, reason = "each test file uses its own part of this module")]

use std::process::{Command, Output};

/// Runs `tether` with `args` (no backtraces in its errors, as a user sees them).
pub fn tether(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tether"))
        .args(args)
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("running tether")
}

/// Its standard output, after asserting it exited successfully (the status and stderr otherwise).
pub fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "status {:?}, stderr {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}
