//! Clean interrupts: SIGINT and SIGTERM remove the temporary files of unfinished outputs, print one line and exit
//! with 128 + the signal (130, 143), so an interrupted run leaves no `.partial` file beside its target.

use signal_hook::consts::{SIGINT, SIGTERM};
use signal_hook::iterator::Signals;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Once;

/// Whether this program asked for clean interrupts ([`enable`]).
static ENABLED: AtomicBool = AtomicBool::new(false);

/// Asks for clean interrupts in this program (the command line does; a library's host, such as Python, keeps its
/// own handling of signals). Nothing is installed yet: `arm` does it when the first output is reserved, so a
/// command that writes no file (`--json` to standard output, `--version`) starts no thread.
pub fn enable() {
    ENABLED.store(true, Ordering::Relaxed);
}

/// Starts, once, the thread that waits for SIGINT and SIGTERM, where the program enabled clean interrupts: called
/// as an output is reserved. A failure to install leaves the default behaviour.
pub(crate) fn arm() {
    static ARMED: Once = Once::new();
    if !ENABLED.load(Ordering::Relaxed) {
        return;
    }
    ARMED.call_once(|| {
        let Ok(mut signals) = Signals::new([SIGINT, SIGTERM]) else {
            return;
        };
        std::thread::spawn(move || {
            if let Some(signal) = signals.forever().next() {
                let removed = remove_pending();
                let name = if signal == SIGINT { "SIGINT" } else { "SIGTERM" };
                eprintln!("interrupted by {name}: stopped; unfinished outputs discarded ({removed} named temporary file(s) removed)");
                std::process::exit(128 + signal);
            }
        });
    });
}

/// The temporary files of the outputs not yet complete, for [`remove_pending`] on an interrupt.
static PENDING: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());

/// A temporary path listed in [`PENDING`] while it lives.
pub(crate) struct Pending(PathBuf);

impl Pending {
    pub(crate) fn new(path: &Path) -> Self {
        PENDING
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(path.to_path_buf());
        Self(path.to_path_buf())
    }
}

impl Drop for Pending {
    fn drop(&mut self) {
        PENDING
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .retain(|p| p != &self.0);
    }
}

/// Removes the temporary file (or staging directory) of every output not yet complete (on SIGINT or SIGTERM);
/// returns how many.
fn remove_pending() -> usize {
    let pending = PENDING.lock().unwrap_or_else(|e| e.into_inner());
    pending
        .iter()
        .filter(|p| {
            if p.is_dir() {
                std::fs::remove_dir_all(p).is_ok()
            } else {
                std::fs::remove_file(p).is_ok()
            }
        })
        .count()
}
