//! Input files read safely: only a regular file (a FIFO or a device would block or never end), at most
//! [`MAX_INPUT_BYTES`], and each one noted so that no output replaces it ([`same_input`], checked by
//! [`crate::output::AtomicOutput`] before any work and again before it renames into place).

use std::io::Read;
use std::path::{Path, PathBuf};

use dorsal_core::engine::program::{ChoiceError, Maneuver, VehicleChoice};
use dorsal_core::model::vehicle::{Vehicle, VehicleError};

/// Why an input file (a vehicle, maneuver or scenario file) could not be read or used. Each message names the flag
/// or file field that gave the file; a wrapped error is its [`std::error::Error::source`], so that `{:#}` (as the
/// command line prints errors) shows `message: cause`.
#[derive(Debug, thiserror::Error)]
pub enum InputFileError {
    /// The file's metadata or content could not be read.
    #[error("{name} {}: cannot read", .path.display())]
    Unreadable {
        /// The flag or field that gave the file.
        name: String,
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A directory, a FIFO, a socket or a device instead of a regular file.
    #[error("{name} {}: is {kind}; an input must be a regular file", .path.display())]
    NotAFile {
        /// The flag or field that gave the file.
        name: String,
        /// The file.
        path: PathBuf,
        /// What it is instead, in words (`a directory`, …).
        kind: &'static str,
    },
    /// Larger than its kind of file may be ([`MAX_INPUT_BYTES`], [`MAX_RECORD_BYTES`]).
    #[error(
        "{name} {}: {:.1} MB, larger than an input file may be ({} MB)",
        .path.display(),
        *.bytes as f64 / 1e6,
        *.limit as f64 / 1e6
    )]
    TooLarge {
        /// The flag or field that gave the file.
        name: String,
        /// The file.
        path: PathBuf,
        /// Its size (bytes).
        bytes: u64,
        /// The limit (bytes).
        limit: u64,
    },
    /// The file grew past its limit while it was read.
    #[error("{name} {}: grew beyond {} MB while read", .path.display(), *.limit as f64 / 1e6)]
    Grew {
        /// The flag or field that gave the file.
        name: String,
        /// The file.
        path: PathBuf,
        /// The limit (bytes).
        limit: u64,
    },
    /// The content is not UTF-8.
    #[error("{name} {}: not UTF-8 text: {error}", .path.display())]
    NotUtf8 {
        /// The flag or field that gave the file.
        name: String,
        /// The file.
        path: PathBuf,
        /// Where the text stops being UTF-8 (part of the message, not a source).
        error: std::str::Utf8Error,
    },
    /// Neither a preset nor an existing file.
    #[error("{name}")]
    UnknownVehicle {
        /// The flag or field that named the vehicle.
        name: String,
        /// [`VehicleError::UnknownPreset`].
        source: VehicleError,
    },
    /// The vehicle file is invalid.
    #[error("{name} {}", .path.display())]
    Vehicle {
        /// The flag or field that gave the file.
        name: String,
        /// The file.
        path: PathBuf,
        /// Why.
        source: VehicleError,
    },
    /// The fin settings of a file's vehicle choice cannot be applied.
    #[error(transparent)]
    Choice(#[from] ChoiceError),
}

/// The largest vehicle, maneuver or scenario file read (bytes): 4 MiB, 40 times a maneuver file of the most steps
/// a program takes (10,000), so a mistaken or hostile file is refused before it is parsed.
pub const MAX_INPUT_BYTES: u64 = 4 << 20;

/// The largest trial record read (`dorsal identify`, bytes): 256 MiB, a 100 Hz log of 50 columns over 10 hours.
pub const MAX_RECORD_BYTES: u64 = 256 << 20;

/// An input file read in this process: what named it (a flag or a file field) and its identity on disk.
struct Noted {
    name: String,
    path: PathBuf,
    identity: Identity,
}

/// A file's identity: the same file under any spelling, a hard link included, has the same identity.
#[derive(PartialEq, Eq, Clone, Copy)]
struct Identity {
    device: u64,
    inode: u64,
}

/// The identity of the file at `path`, following links, if it exists.
fn identity(path: &Path) -> Option<Identity> {
    let meta = std::fs::metadata(path).ok()?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        Some(Identity {
            device: meta.dev(),
            inode: meta.ino(),
        })
    }
    #[cfg(not(unix))]
    {
        let _ = meta;
        None
    }
}

/// Every input file read so far.
static NOTED: std::sync::Mutex<Vec<Noted>> = std::sync::Mutex::new(Vec::new());

/// Reads the text file at `path`, which `name` (a flag such as `--vehicle`, or a file's field) gave: refuses what
/// is not a regular file and what is larger than [`MAX_INPUT_BYTES`], before reading it, and notes it as an input.
pub fn read_text(name: &str, path: &Path) -> Result<String, InputFileError> {
    read_text_at_most(name, path, MAX_INPUT_BYTES)
}

/// Reads a trial's record as [`read_text`] does a vehicle file, up to [`MAX_RECORD_BYTES`].
pub fn read_record(name: &str, path: &Path) -> Result<String, InputFileError> {
    read_text_at_most(name, path, MAX_RECORD_BYTES)
}

/// Reads the text file at `path` of at most `limit` bytes ([`read_text`]).
fn read_text_at_most(name: &str, path: &Path, limit: u64) -> Result<String, InputFileError> {
    let unreadable = |source| InputFileError::Unreadable {
        name: name.to_string(),
        path: path.to_path_buf(),
        source,
    };
    let meta = std::fs::metadata(path).map_err(unreadable)?;
    if !meta.is_file() {
        let kind = if meta.is_dir() {
            "a directory"
        } else {
            "not a regular file (a FIFO, a socket or a device)"
        };
        return Err(InputFileError::NotAFile {
            name: name.to_string(),
            path: path.to_path_buf(),
            kind,
        });
    }
    if meta.len() > limit {
        return Err(InputFileError::TooLarge {
            name: name.to_string(),
            path: path.to_path_buf(),
            bytes: meta.len(),
            limit,
        });
    }
    let file = std::fs::File::open(path).map_err(unreadable)?;
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes).map_err(unreadable)?;
    if bytes.len() as u64 > limit {
        return Err(InputFileError::Grew {
            name: name.to_string(),
            path: path.to_path_buf(),
            limit,
        });
    }
    let text = String::from_utf8(bytes).map_err(|e| InputFileError::NotUtf8 {
        name: name.to_string(),
        path: path.to_path_buf(),
        error: e.utf8_error(),
    })?;
    note(name, path);
    Ok(text)
}

/// Notes `path` as an input that `name` gave (for files read by another reader).
pub fn note(name: &str, path: &Path) {
    if let Some(identity) = identity(path) {
        let mut noted = NOTED.lock().unwrap_or_else(|e| e.into_inner());
        // A file read again (a long-lived process, the Python package) is noted once: the list does not grow.
        if noted
            .iter()
            .any(|n| n.identity == identity && n.path == path && n.name == name)
        {
            return;
        }
        noted.push(Noted {
            name: name.to_string(),
            path: path.to_path_buf(),
            identity,
        });
    }
}

/// If `output` is the same file as an input read so far: that input's name and path as the user wrote them. An
/// input whose path no longer leads to the file read (deleted, moved or replaced since) is not matched: the system
/// reuses a deleted file's inode for new files, and an in-process caller (the Python package, the tests) reads and
/// deletes many temporary inputs in one process.
pub fn same_input(output: &Path) -> Option<(String, PathBuf)> {
    let out = identity(output)?;
    let noted = NOTED.lock().unwrap_or_else(|e| e.into_inner());
    noted
        .iter()
        .find(|n| n.identity == out && identity(&n.path) == Some(out))
        .map(|n| (n.name.clone(), n.path.clone()))
}

/// A preset by name, or a TOML file by path; `name` (a flag, or a maneuver file's field) is what gave it, and what
/// a problem with the file is blamed on.
pub fn load_vehicle(name: &str, name_or_path: &str) -> Result<Vehicle, InputFileError> {
    if let Ok(vehicle) = Vehicle::preset(name_or_path) {
        return Ok(vehicle);
    }
    let path = Path::new(name_or_path);
    if !path.exists() {
        return Err(InputFileError::UnknownVehicle {
            name: name.to_string(),
            source: VehicleError::UnknownPreset(name_or_path.to_string()),
        });
    }
    let text = crate::input::read_text(name, path)?;
    Vehicle::from_toml_str(&text).map_err(|source| InputFileError::Vehicle {
        name: name.to_string(),
        path: path.to_path_buf(),
        source,
    })
}

/// The vehicle a maneuver file names, its fin settings applied; a relative vehicle path is read from beside the
/// maneuver file `file`.
pub fn maneuver_vehicle(maneuver: &Maneuver, file: &Path) -> Result<Vehicle, InputFileError> {
    choice_vehicle(&maneuver.vehicle, file, "the maneuver file's vehicle.preset")
}

/// The vehicle a file's `VehicleChoice` names (`name`: the field, for messages), its fin settings applied.
pub fn choice_vehicle(choice: &VehicleChoice, file: &Path, name: &str) -> Result<Vehicle, InputFileError> {
    let base = match Vehicle::preset(&choice.preset) {
        Ok(v) => v,
        Err(_) => {
            let path = Path::new(&choice.preset);
            let path = if path.is_relative() {
                file.parent().unwrap_or(Path::new(".")).join(path)
            } else {
                path.to_path_buf()
            };
            load_vehicle(name, &path.to_string_lossy())?
        }
    };
    Ok(choice.apply_to(&base)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The error and its sources joined by `: `, as the command line prints an error (`{:#}`).
    fn chain(e: &dyn std::error::Error) -> String {
        let mut text = e.to_string();
        let mut source = e.source();
        while let Some(s) = source {
            text = format!("{text}: {s}");
            source = s.source();
        }
        text
    }

    #[test]
    fn messages_name_the_flag_the_path_and_the_cause() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("missing.toml");
        let name = missing.to_string_lossy();
        assert_eq!(
            chain(&load_vehicle("--vehicle", &name).unwrap_err()),
            format!("--vehicle: {}", VehicleError::UnknownPreset(name.to_string()))
        );
        let io = std::fs::metadata(&missing).unwrap_err();
        assert_eq!(
            chain(&read_text("--vehicle", &missing).unwrap_err()),
            format!("--vehicle {}: cannot read: {io}", missing.display())
        );
        let binary = dir.path().join("binary.toml");
        std::fs::write(&binary, [b'a', 0xff]).unwrap();
        assert_eq!(
            chain(&read_text("--vehicle", &binary).unwrap_err()),
            format!(
                "--vehicle {}: not UTF-8 text: invalid utf-8 sequence of 1 bytes from index 1",
                binary.display()
            )
        );
        let invalid = dir.path().join("invalid.toml");
        std::fs::write(&invalid, "x = 1\n").unwrap();
        let why = Vehicle::from_toml_str("x = 1\n").unwrap_err();
        assert_eq!(
            chain(&load_vehicle("--vehicle", &invalid.to_string_lossy()).unwrap_err()),
            format!("--vehicle {}: {why}", invalid.display())
        );
    }

    #[test]
    fn a_hard_link_and_another_spelling_are_the_same_input() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("v.toml");
        std::fs::write(&file, "x = 1\n").unwrap();
        let link = dir.path().join("w.toml");
        std::fs::hard_link(&file, &link).unwrap();
        let other = dir.path().join("o.toml");
        std::fs::write(&other, "y = 2\n").unwrap();
        assert_eq!(read_text("--vehicle", &file).unwrap(), "x = 1\n");
        assert_eq!(same_input(&link).map(|(n, _)| n).as_deref(), Some("--vehicle"));
        let spelled = dir.path().join(".").join("v.toml");
        assert_eq!(same_input(&spelled).map(|(_, p)| p), Some(file));
        assert!(same_input(&other).is_none());
    }

    #[test]
    fn an_input_gone_from_its_path_no_longer_claims_its_inode() {
        // The inode of a deleted input may be given to the next new file: a moved input stands for that here
        // (its inode now under another name, nothing at the path read).
        let dir = tempfile::tempdir().unwrap();
        let read = dir.path().join("read.toml");
        std::fs::write(&read, "x = 1\n").unwrap();
        read_text("--vehicle", &read).unwrap();
        let moved = dir.path().join("moved.toml");
        std::fs::rename(&read, &moved).unwrap();
        assert!(same_input(&moved).is_none());
    }

    #[test]
    fn a_fifo_and_a_directory_are_refused_without_blocking() {
        let dir = tempfile::tempdir().unwrap();
        let err = read_text("--vehicle", dir.path()).unwrap_err().to_string();
        assert!(err.contains("--vehicle") && err.contains("a directory"), "{err}");
        let fifo = dir.path().join("f");
        let c = std::ffi::CString::new(fifo.as_os_str().as_encoded_bytes()).unwrap();
        // SAFETY: a valid NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
        let err = read_text("the maneuver file", &fifo).unwrap_err().to_string();
        assert!(err.contains("not a regular file"), "{err}");
    }

    #[test]
    fn a_file_over_the_limit_is_refused_before_it_is_read() {
        let dir = tempfile::tempdir().unwrap();
        let big = dir.path().join("big.toml");
        let f = std::fs::File::create(&big).unwrap();
        f.set_len(MAX_INPUT_BYTES + 1).unwrap();
        let err = read_text("--vehicle", &big).unwrap_err().to_string();
        assert!(err.contains("larger than an input file may be"), "{err}");
    }
}
