//! Standard output as an error, not a panic: `println!` panics when the write fails (a full disk, `> /dev/full`, a
//! closed descriptor); every subcommand prints through [`write()`] (or the [`out!`](crate::out) and
//! [`outln!`](crate::outln) macros), which names standard output in the error (exit 2). A closed pipe still ends
//! the process quietly by SIGPIPE (`main` restores its default), as other command-line tools do. Human-readable text
//! goes through [`write_text`] (the macros), JSON through [`write_json`], CSV through [`write()`] as it is.

use std::io::Write;

use anyhow::{anyhow, Result};

/// Writes `text` to standard output and flushes it, an error naming standard output when that fails.
pub fn write(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| anyhow!("standard output: cannot write: {e}"))
}

/// Writes human-readable `text` to standard output as [`write()`] does, its numbers tidied
/// ([`crate::format::tidy_numbers`]: no signed zero, no `NaN` or `inf`).
pub fn write_text(text: &str) -> Result<()> {
    write(&crate::format::tidy_numbers(text))
}

/// Writes `value` to standard output as pretty JSON and a newline (`--json`), every object's keys in sorted order
/// (the CLI's JSON has always been printed so; a typed result's field order is the library's).
pub fn write_json(value: &impl serde::Serialize) -> Result<()> {
    write(&format!(
        "{}\n",
        serde_json::to_string_pretty(&serde_json::to_value(value)?)?
    ))
}

/// `print!` of human-readable text to standard output ([`write_text`]), returning the write error from the
/// enclosing function (`?`).
#[macro_export]
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::cli::stdout::write_text(&format!($($arg)*))?
    };
}

/// `println!` of human-readable text to standard output ([`write_text`]), returning the write error from the
/// enclosing function (`?`).
#[macro_export]
macro_rules! outln {
    () => {
        $crate::cli::stdout::write("\n")?
    };
    ($($arg:tt)*) => {
        $crate::cli::stdout::write_text(&format!("{}\n", format_args!($($arg)*)))?
    };
}

/// Where a text output flag (`--csv FILE`) writes: a file, atomically, or standard output for `-`.
pub enum TextOutput {
    /// Standard output (`-`): then the subcommand prints nothing else there.
    Stdout,
    /// A file reserved before any work.
    File(crate::output::AtomicOutput),
}

impl TextOutput {
    /// Reserves `path` for `flag` (`-`: standard output), refusing `-` beside `--json`, which prints there too.
    pub fn reserve(path: &std::path::Path, flag: &str, json: bool) -> Result<Self> {
        if path.as_os_str() != "-" {
            return Ok(Self::File(crate::output::AtomicOutput::reserve(path, flag)?));
        }
        if json {
            anyhow::bail!("{flag} - and --json: both would be printed on standard output; give {flag} a file");
        }
        Ok(Self::Stdout)
    }

    /// Writes the whole text.
    pub fn write_all(self, text: &str) -> Result<()> {
        match self {
            Self::Stdout => write(text),
            Self::File(out) => Ok(out.write_all(text.as_bytes())?),
        }
    }
}
