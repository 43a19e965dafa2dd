//! Helpers of the command-line tests: run the built binary, read its output.

use std::process::{Command, Output};

/// Runs `dorsal` with these arguments.
pub fn dorsal(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dorsal"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// The standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// The standard output as JSON, after checking that the run succeeded.
pub fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "failed: {}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("stdout is JSON")
}
