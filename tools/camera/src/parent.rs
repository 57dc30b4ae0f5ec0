//! Leaving with the parent: `tether camera` starts the two programs with `--exit-with-parent`, so killing
//! the supervisor (even with SIGKILL, when no handler of its can run) never leaves them orphaned.
use nix::unistd::{Pid, getppid};

/// Watches whether the process that started this one is still its parent.
#[derive(Debug, Clone, Copy)]
pub struct ParentWatch {
    parent: Option<Pid>,
}

impl ParentWatch {
    /// Watches the current parent if `enabled`; otherwise never reports orphaned.
    pub fn new(enabled: bool) -> Self {
        Self {
            parent: enabled.then(getppid),
        }
    }

    /// Whether the parent is gone (the process was re-parented to init or a subreaper).
    pub fn orphaned(&self) -> bool {
        self.parent.is_some_and(|p| getppid() != p)
    }
}
