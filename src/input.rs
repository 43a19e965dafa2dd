//! Input files read safely: only a regular file (a FIFO or a device would block or never end), at most
//! [`MAX_INPUT_BYTES`], and each one noted so that no output replaces it ([`same_input`], checked by
//! [`crate::output::AtomicOutput`] before any work and again before it renames into place).

use std::io::Read;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

use crate::engine::program::{Maneuver, VehicleChoice};
use crate::model::vehicle::{Vehicle, VehicleError};

/// The largest vehicle, maneuver or scenario file read (bytes): 4 MiB, 40 times a maneuver file of the most steps
/// a program takes (10,000), so a mistaken or hostile file is refused before it is parsed.
pub const MAX_INPUT_BYTES: u64 = 4 << 20;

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
pub fn read_text(name: &str, path: &Path) -> Result<String> {
    let shown = path.display();
    let meta = std::fs::metadata(path).with_context(|| format!("{name} {shown}: cannot read"))?;
    if !meta.is_file() {
        let kind = if meta.is_dir() {
            "a directory"
        } else {
            "not a regular file (a FIFO, a socket or a device)"
        };
        bail!("{name} {shown}: is {kind}; an input must be a regular file");
    }
    if meta.len() > MAX_INPUT_BYTES {
        bail!(
            "{name} {shown}: {:.1} MB, larger than an input file may be ({} MB)",
            meta.len() as f64 / 1e6,
            MAX_INPUT_BYTES as f64 / 1e6
        );
    }
    let file = std::fs::File::open(path).with_context(|| format!("{name} {shown}: cannot read"))?;
    let mut bytes = Vec::new();
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .with_context(|| format!("{name} {shown}: cannot read"))?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        bail!(
            "{name} {shown}: grew beyond {} MB while read",
            MAX_INPUT_BYTES as f64 / 1e6
        );
    }
    let text = String::from_utf8(bytes).map_err(|e| anyhow::anyhow!("{name} {shown}: not UTF-8 text: {e}"))?;
    note(name, path);
    Ok(text)
}

/// Notes `path` as an input that `name` gave (for files read by another reader).
pub fn note(name: &str, path: &Path) {
    if let Some(identity) = identity(path) {
        NOTED.lock().unwrap_or_else(|e| e.into_inner()).push(Noted {
            name: name.to_string(),
            path: path.to_path_buf(),
            identity,
        });
    }
}

/// If `output` is the same file as an input read so far: that input's name and path as the user wrote them.
pub fn same_input(output: &Path) -> Option<(String, PathBuf)> {
    let out = identity(output)?;
    let noted = NOTED.lock().unwrap_or_else(|e| e.into_inner());
    noted
        .iter()
        .find(|n| n.identity == out)
        .map(|n| (n.name.clone(), n.path.clone()))
}

/// A preset by name, or a TOML file by path; `name` (a flag, or a maneuver file's field) is what gave it, and what
/// a problem with the file is blamed on.
pub fn load_vehicle(name: &str, name_or_path: &str) -> Result<Vehicle> {
    if let Ok(vehicle) = Vehicle::preset(name_or_path) {
        return Ok(vehicle);
    }
    let path = Path::new(name_or_path);
    if !path.exists() {
        return Err(
            anyhow::Error::new(VehicleError::UnknownPreset(name_or_path.to_string())).context(name.to_string()),
        );
    }
    let text = crate::input::read_text(name, path)?;
    Vehicle::from_toml_str(&text).with_context(|| format!("{name} {}", path.display()))
}

/// The vehicle a maneuver file names, its fin settings applied; a relative vehicle path is read from beside the
/// maneuver file `file`.
pub fn maneuver_vehicle(maneuver: &Maneuver, file: &Path) -> Result<Vehicle> {
    choice_vehicle(&maneuver.vehicle, file, "the maneuver file's vehicle.preset")
}

/// The vehicle a file's `VehicleChoice` names (`name`: the field, for messages), its fin settings applied.
pub fn choice_vehicle(choice: &VehicleChoice, file: &Path, name: &str) -> Result<Vehicle> {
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
