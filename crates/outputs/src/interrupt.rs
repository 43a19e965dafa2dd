//! Clean interrupts: SIGINT and SIGTERM remove the temporary files of unfinished outputs, print one line and exit
//! with 128 + the signal (130, 143), so an interrupted run leaves no `.partial` file beside its target.

use signal_hook::consts::{SIGINT, SIGTERM};
use signal_hook::iterator::Signals;

/// Starts the thread that waits for SIGINT and SIGTERM; a failure to install leaves the default behaviour.
pub fn install() {
    let Ok(mut signals) = Signals::new([SIGINT, SIGTERM]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            let removed = crate::output::remove_pending();
            let name = if signal == SIGINT { "SIGINT" } else { "SIGTERM" };
            eprintln!("interrupted by {name}: stopped; unfinished outputs discarded ({removed} named temporary file(s) removed)");
            std::process::exit(128 + signal);
        }
    });
}
