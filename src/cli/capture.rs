//! The command line in process, for callers that are not a shell (the Python package's sweeps, whose per-point loop
//! has not moved into the library yet; the tests): a subcommand run from its arguments on the calling thread, what
//! it would print on standard output kept as text. Nothing is printed.

use clap::Parser;

use super::stdout::{start_keeping, stop_keeping};
use super::{dispatch, Cli};

/// What one invocation printed.
#[derive(Debug, Default)]
pub struct Captured {
    /// What it printed on standard output.
    pub stdout: String,
}

/// Why an invocation failed: the command line's message (naming the flag, as the CLI's exit-2 message does).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct InvokeError {
    /// The message, without the CLI's `error: ` prefix.
    pub message: String,
}

/// Runs the command line `args` (without the program name) on this thread and returns what it printed; an error carries the message the CLI prints before exiting with 2. `--help` is an error too.
pub fn invoke<I, T>(args: I) -> Result<Captured, InvokeError>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let argv = std::iter::once(std::ffi::OsString::from("dorsal")).chain(args.into_iter().map(Into::into));
    let cli = Cli::try_parse_from(argv).map_err(|e| InvokeError {
        message: clap_message(&e.to_string()),
    })?;
    start_keeping();
    let result = dispatch(cli);
    let captured = Captured { stdout: stop_keeping() };
    result.map_err(|e| InvokeError {
        message: super::printable(&format!("{e:#}")),
    })?;
    Ok(captured)
}

/// A command-line parse error's message without its `error: ` prefix and the usage and help pointers that follow
/// it (they speak of the shell's flags).
fn clap_message(text: &str) -> String {
    text.trim()
        .trim_start_matches("error: ")
        .split("\n\n")
        .filter(|p| !p.starts_with("Usage:") && !p.starts_with("For more information"))
        .collect::<Vec<_>>()
        .join("\n\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_invocation_returns_what_the_cli_prints() {
        let c = invoke(["zigzag", "--json", "--sample-rate", "5"]).unwrap();
        let json: serde_json::Value = serde_json::from_str(&c.stdout).unwrap();
        assert_eq!(json["overshoot_deg"].as_array().unwrap().len(), 4, "one per switch");
        // Nothing is kept once the invocation is over.
        assert!(!super::super::stdout::keep_text("x"));
    }

    #[test]
    fn a_bad_flag_is_named_as_the_cli_names_it() {
        let e = invoke(["turn", "--rudder", "45"]).unwrap_err();
        assert!(e.message.starts_with("--rudder 45"), "{e}");
        let e = invoke(["turn", "--rudder", "10", "--fin-x", "0.1"]).unwrap_err();
        assert!(e.message.contains("--fin-x"), "{e}");
        assert!(
            !e.message.starts_with("error:") && !e.message.contains("For more information"),
            "{e}"
        );
    }
}
