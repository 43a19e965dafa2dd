//! Output files written atomically: a temporary file beside the target, put in place only when complete, so an
//! error or Ctrl-C never leaves a half-written file under the final name. On Linux the temporary file has no name
//! until it is complete (O_TMPFILE, then linked into place), so even SIGKILL leaves nothing behind; elsewhere, and
//! for writers that go by the file's extension (PNG), it is a hidden named file removed on SIGINT and SIGTERM.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::interrupt::Pending;

/// Why an output file or directory could not be reserved or written. Each message names the flag (or what the
/// viewer saves) and the path; a wrapped error is its [`std::error::Error::source`], so that `{:#}` (as the command
/// line prints errors) shows `message: cause`.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// An output directory's path exists and is not a directory.
    #[error("{flag} {}: is not a directory", .path.display())]
    NotADirectory {
        /// The flag that gave the path.
        flag: String,
        /// The path.
        path: PathBuf,
    },
    /// An output directory (or the one it lies in) could not be created.
    #[error("{flag} {}: cannot create", .path.display())]
    CannotCreate {
        /// The flag that gave the path.
        flag: String,
        /// The directory that could not be created.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// No staging directory could be made for an output directory.
    #[error("{flag} {}: cannot write there: {kind}", .path.display())]
    CannotWriteThere {
        /// The flag that gave the path.
        flag: String,
        /// The output directory.
        path: PathBuf,
        /// The kind of the failure (part of the message, not a source).
        kind: std::io::ErrorKind,
    },
    /// Writing into an output directory's staging directory failed; the message names the target, never the
    /// staging directory.
    #[error("{flag} {}: {message}", .path.display())]
    Staged {
        /// The flag that gave the path.
        flag: String,
        /// The output directory.
        path: PathBuf,
        /// The failure, rendered with its causes.
        message: String,
    },
    /// A complete output could not be put in place.
    #[error("{flag} {}: cannot write: {reason}", .path.display())]
    CannotPlace {
        /// The flag that gave the path.
        flag: String,
        /// The output.
        path: PathBuf,
        /// Why (part of the message, not a source).
        reason: String,
    },
    /// The output's path is a device, a FIFO, a directory or a link.
    #[error("{flag} {}: is {kind}; an output must be a new path or a regular file", .path.display())]
    Special {
        /// The flag that gave the path.
        flag: String,
        /// The path.
        path: PathBuf,
        /// What it is, in words (`a FIFO`, …).
        kind: &'static str,
    },
    /// The output is the same file as an input read.
    #[error(
        "{flag} {} and {input} {}: the same file; an output must not replace an input",
        .path.display(),
        .input_path.display()
    )]
    SameAsInput {
        /// The output's flag.
        flag: String,
        /// The output's path.
        path: PathBuf,
        /// The flag or field that gave the input.
        input: String,
        /// The input's path as given.
        input_path: PathBuf,
    },
    /// `-` (standard output) given where standard output carries the summary.
    #[error("{flag} -: standard output carries the summary here; give a file")]
    Stdout {
        /// The flag.
        flag: String,
    },
    /// Two outputs name the same file.
    #[error("{first_flag} {} and {second_flag} {}: the same file; give each output its own path", .first_path.display(), .second_path.display())]
    SameOutput {
        /// The first output's flag.
        first_flag: String,
        /// The first output's path as given.
        first_path: PathBuf,
        /// The second output's flag.
        second_flag: String,
        /// The second output's path as given.
        second_path: PathBuf,
    },
    /// No temporary file could be created in the output's directory.
    #[error("{flag} {}: cannot write in {}", .path.display(), .dir.display())]
    CannotWriteIn {
        /// The flag that gave the path.
        flag: String,
        /// The output.
        path: PathBuf,
        /// Its directory.
        dir: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Writing the temporary file failed.
    #[error("{flag} {}: cannot write", .path.display())]
    Write {
        /// The flag that gave the path.
        flag: String,
        /// The output.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// An output file reserved before any work, so an unwritable path fails first.
pub struct AtomicOutput {
    target: PathBuf,
    flag: String,
    temp: Temp,
}

/// The temporary file of an output.
enum Temp {
    /// A hidden named file beside the target, listed for removal on an interrupt.
    Named(tempfile::NamedTempFile, Pending),
    /// An unnamed file in the target's directory (Linux O_TMPFILE) and its `/proc/self/fd` path.
    #[cfg(target_os = "linux")]
    Unnamed(std::fs::File, PathBuf),
}

impl Temp {
    fn file(&mut self) -> &mut std::fs::File {
        match self {
            Temp::Named(t, _) => t.as_file_mut(),
            #[cfg(target_os = "linux")]
            Temp::Unnamed(f, _) => f,
        }
    }
}

/// An unnamed file in `dir` (O_TMPFILE), if the file system supports it.
#[cfg(target_os = "linux")]
fn unnamed_in(dir: &Path) -> Option<(std::fs::File, PathBuf)> {
    use std::os::unix::fs::OpenOptionsExt;
    use std::os::unix::io::AsRawFd;
    let file = std::fs::OpenOptions::new()
        .write(true)
        .read(true)
        .custom_flags(libc::O_TMPFILE)
        .mode(0o644)
        .open(dir)
        .ok()?;
    let proc_path = PathBuf::from(format!("/proc/self/fd/{}", file.as_raw_fd()));
    Some((file, proc_path))
}

/// An output directory written as a whole (`report --out`): its files are written into a hidden staging
/// directory and moved into place only when all of them are, so an error or an interrupt leaves the directory as
/// it was; a message names the directory, never the staging one. The staging directory is made inside an existing
/// target (its own file system, its own permissions; the target itself is never removed) and beside a new one.
pub struct AtomicDir {
    target: PathBuf,
    flag: String,
    /// Whether the target existed: its files are then replaced one by one; else the staging directory becomes it.
    existed: bool,
    staging: tempfile::TempDir,
    _pending: Pending,
}

impl AtomicDir {
    /// Reserves `target` (a new path or a directory, a link to one included) by making its staging directory.
    pub fn reserve(target: &Path, flag: &str) -> Result<Self, OutputError> {
        crate::interrupt::arm();
        let existed = target.exists();
        if existed && !target.is_dir() {
            return Err(OutputError::NotADirectory {
                flag: flag.to_string(),
                path: target.to_path_buf(),
            });
        }
        let home = if existed {
            target.to_path_buf()
        } else {
            directory_of(target)
        };
        std::fs::create_dir_all(&home).map_err(|source| OutputError::CannotCreate {
            flag: flag.to_string(),
            path: home.clone(),
            source,
        })?;
        let staging = tempfile::Builder::new()
            .prefix(".dorsal-")
            .suffix(".partial")
            .tempdir_in(&home)
            .map_err(|e| OutputError::CannotWriteThere {
                flag: flag.to_string(),
                path: target.to_path_buf(),
                kind: e.kind(),
            })?;
        let pending = Pending::new(staging.path());
        Ok(Self {
            target: target.to_path_buf(),
            flag: flag.to_string(),
            existed,
            staging,
            _pending: pending,
        })
    }

    /// Where the files are written until [`AtomicDir::commit`].
    pub fn path(&self) -> &Path {
        self.staging.path()
    }

    /// An error of writing into the staging directory, told of the target directory: `e` rendered with `{:#}` (with
    /// its causes, for an error type that renders them so), the staging path in it replaced by the target's.
    pub fn error(&self, e: &dyn std::fmt::Display) -> OutputError {
        let staging = self.staging.path().display().to_string();
        let message = format!("{e:#}").replace(&staging, &self.target.display().to_string());
        OutputError::Staged {
            flag: self.flag.clone(),
            path: self.target.clone(),
            message,
        }
    }

    /// Moves the written files into place: each replaces its namesake in an existing target (one rename each);
    /// the staging directory becomes a new target.
    pub fn commit(self) -> Result<(), OutputError> {
        let failed = |e: std::io::Error| OutputError::CannotPlace {
            flag: self.flag.clone(),
            path: self.target.clone(),
            reason: e.to_string(),
        };
        if self.existed {
            for entry in std::fs::read_dir(self.staging.path()).map_err(failed)? {
                let entry = entry.map_err(failed)?;
                std::fs::rename(entry.path(), self.target.join(entry.file_name())).map_err(failed)?;
            }
            return Ok(());
        }
        let staging = self.staging.keep();
        if let Err(e) = std::fs::rename(&staging, &self.target) {
            let _ = std::fs::remove_dir_all(&staging);
            return Err(failed(e));
        }
        // A new directory gets the usual 0755 (the staging one was private).
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(&self.target, std::fs::Permissions::from_mode(0o755));
        }
        Ok(())
    }
}

/// What an existing output path is, when it is not a regular file that may be replaced.
fn special_kind(path: &Path) -> Option<&'static str> {
    let meta = std::fs::symlink_metadata(path).ok()?;
    let kind = meta.file_type();
    if kind.is_file() {
        return None;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return Some("a FIFO");
        }
        if kind.is_char_device() || kind.is_block_device() {
            return Some("a device");
        }
        if kind.is_socket() {
            return Some("a socket");
        }
    }
    Some(if kind.is_symlink() {
        "a symbolic link"
    } else if kind.is_dir() {
        "a directory"
    } else {
        "not a regular file"
    })
}

/// Refuses an output that is the same file as an input read (under any spelling, a hard link included), naming
/// both.
fn refuse_input(target: &Path, flag: &str) -> Result<(), OutputError> {
    if let Some((input, input_path)) = crate::input::same_input(target) {
        return Err(OutputError::SameAsInput {
            flag: flag.to_string(),
            path: target.to_path_buf(),
            input,
            input_path,
        });
    }
    Ok(())
}

/// Refuses `-` (standard output) for a file output of a subcommand whose standard output carries its summary.
pub fn refuse_stdout(flag: &str, path: Option<&Path>) -> Result<(), OutputError> {
    if path.is_some_and(|p| p.as_os_str() == "-") {
        return Err(OutputError::Stdout { flag: flag.to_string() });
    }
    Ok(())
}

/// Refuses two outputs that name the same file (after resolving the directories), naming both flags.
pub fn check_distinct(outputs: &[(&str, Option<&Path>)]) -> Result<(), OutputError> {
    let resolve = |p: &Path| -> PathBuf {
        let dir = match p.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let dir = dir.canonicalize().unwrap_or(dir);
        dir.join(p.file_name().unwrap_or_default())
    };
    let given: Vec<(&str, &Path, PathBuf)> = outputs
        .iter()
        .filter_map(|(flag, p)| p.map(|p| (*flag, p, resolve(p))))
        .collect();
    for (i, a) in given.iter().enumerate() {
        for b in &given[i + 1..] {
            if a.2 == b.2 {
                return Err(OutputError::SameOutput {
                    first_flag: a.0.to_string(),
                    first_path: a.1.to_path_buf(),
                    second_flag: b.0.to_string(),
                    second_path: b.1.to_path_buf(),
                });
            }
        }
    }
    Ok(())
}

/// The directory an output path lies in.
fn directory_of(target: &Path) -> PathBuf {
    match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

impl AtomicOutput {
    /// Reserves `target` by creating a temporary file in its directory (unnamed where the system allows); fails if
    /// the directory is not writable.
    pub fn reserve(target: &Path, flag: &str) -> Result<Self, OutputError> {
        let mut out = Self::reserve_named(target, flag)?;
        #[cfg(target_os = "linux")]
        if let Some((file, proc_path)) = unnamed_in(&directory_of(target)) {
            out.temp = Temp::Unnamed(file, proc_path);
        }
        Ok(out)
    }

    /// Reserves `target` with a named temporary file that keeps the target's extension, for writers that choose the
    /// format by it (a PNG encoder).
    pub fn reserve_named(target: &Path, flag: &str) -> Result<Self, OutputError> {
        crate::interrupt::arm();
        let dir = directory_of(target);
        // Only a new path or a regular file is replaced: never a device, a FIFO, a directory or a link.
        if let Some(kind) = special_kind(target) {
            return Err(OutputError::Special {
                flag: flag.to_string(),
                path: target.to_path_buf(),
                kind,
            });
        }
        refuse_input(target, flag)?;
        // Keep the extension last, so encoders that go by it (PNG) still know the format.
        let suffix = target
            .extension()
            .map_or(".partial".to_string(), |e| format!(".partial.{}", e.to_string_lossy()));
        let temp = tempfile::Builder::new()
            .prefix(".dorsal-")
            .suffix(&suffix)
            .tempfile_in(&dir)
            .map_err(|source| OutputError::CannotWriteIn {
                flag: flag.to_string(),
                path: target.to_path_buf(),
                dir: dir.clone(),
                source,
            })?;
        let pending = Pending::new(temp.path());
        Ok(Self {
            target: target.to_path_buf(),
            flag: flag.to_string(),
            temp: Temp::Named(temp, pending),
        })
    }

    /// The final path.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The flag (or name) that gave it, for messages.
    pub fn flag(&self) -> &str {
        &self.flag
    }

    /// The temporary path (for writers that want a path, e.g. a PNG encoder or a recording sink); for an unnamed
    /// file, its `/proc/self/fd` link.
    pub fn temp_path(&self) -> &Path {
        match &self.temp {
            Temp::Named(t, _) => t.path(),
            #[cfg(target_os = "linux")]
            Temp::Unnamed(_, proc_path) => proc_path,
        }
    }

    /// `message` with this output's temporary path (an internal name) replaced by its target's.
    pub fn without_temp_name(&self, message: &str) -> String {
        message.replace(
            &self.temp_path().display().to_string(),
            &self.target.display().to_string(),
        )
    }

    /// Writes the whole content and renames it into place.
    pub fn write_all(mut self, bytes: &[u8]) -> Result<(), OutputError> {
        self.append(bytes)?;
        self.commit()
    }

    /// Appends to the temporary file (for outputs written piece by piece; [`AtomicOutput::commit`] finishes).
    pub fn append(&mut self, bytes: &[u8]) -> Result<(), OutputError> {
        self.temp.file().write_all(bytes).map_err(|source| OutputError::Write {
            flag: self.flag.clone(),
            path: self.target.clone(),
            source,
        })
    }

    /// Puts the (already written) temporary file into place: renames a named one; links an unnamed one under a
    /// fresh hidden name and renames that over the target (a rename replaces atomically, a link cannot).
    pub fn commit(self) -> Result<(), OutputError> {
        refuse_input(&self.target, &self.flag)?;
        let (target, flag) = (self.target, self.flag);
        let failed = |e: &dyn std::fmt::Display| OutputError::CannotPlace {
            flag: flag.clone(),
            path: target.clone(),
            reason: e.to_string(),
        };
        match self.temp {
            Temp::Named(temp, _pending) => {
                // Temporary files are private (0600); a finished output gets the usual 0644.
                #[cfg(unix)]
                {
                    use std::os::unix::fs::PermissionsExt;
                    let _ = std::fs::set_permissions(temp.path(), std::fs::Permissions::from_mode(0o644));
                }
                temp.persist(&target).map_err(|e| failed(&e.error))?;
            }
            #[cfg(target_os = "linux")]
            Temp::Unnamed(file, proc_path) => {
                file.sync_data().map_err(|e| failed(&e))?;
                let dir = directory_of(&target);
                let name = target.file_name().unwrap_or_default().to_string_lossy().into_owned();
                let link = dir.join(format!(".dorsal-{}-{name}.partial", std::process::id()));
                let c = |p: &Path| std::ffi::CString::new(p.as_os_str().as_encoded_bytes()).map_err(|e| failed(&e));
                let (from, to) = (c(&proc_path)?, c(&link)?);
                // SAFETY: both paths are valid NUL-terminated strings that outlive the call.
                let linked = unsafe {
                    libc::linkat(
                        libc::AT_FDCWD,
                        from.as_ptr(),
                        libc::AT_FDCWD,
                        to.as_ptr(),
                        libc::AT_SYMLINK_FOLLOW,
                    )
                };
                if linked != 0 {
                    return Err(failed(&std::io::Error::last_os_error()));
                }
                if let Err(e) = std::fs::rename(&link, &target) {
                    let _ = std::fs::remove_file(&link);
                    return Err(failed(&e));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_flag_and_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("out.csv");
        std::fs::write(&file, "x\n").unwrap();
        let shown = file.display();
        let e = AtomicDir::reserve(&file, "--out").err().unwrap();
        assert_eq!(e.to_string(), format!("--out {shown}: is not a directory"));
        let e = AtomicOutput::reserve(dir.path(), "--csv").err().unwrap();
        assert_eq!(
            e.to_string(),
            format!(
                "--csv {}: is a directory; an output must be a new path or a regular file",
                dir.path().display()
            )
        );
        let e = check_distinct(&[("--csv", Some(&file)), ("--rrd", None), ("--png", Some(&file))]).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("--csv {shown} and --png {shown}: the same file; give each output its own path")
        );
        let e = refuse_stdout("--rrd", Some(Path::new("-"))).unwrap_err();
        assert_eq!(
            e.to_string(),
            "--rrd -: standard output carries the summary here; give a file"
        );
        // A failure inside a report's staging directory names the target directory instead.
        let target = dir.path().join("report");
        let staged = AtomicDir::reserve(&target, "--out").unwrap();
        let inner = format!("{}/a.png: cannot write", staged.path().display());
        assert_eq!(
            staged.error(&inner).to_string(),
            format!("--out {}: {}/a.png: cannot write", target.display(), target.display())
        );
        // A write failure's cause is its source, as a context was.
        let e = OutputError::Write {
            flag: "--csv".into(),
            path: file.clone(),
            source: std::io::Error::from(std::io::ErrorKind::StorageFull),
        };
        assert_eq!(e.to_string(), format!("--csv {shown}: cannot write"));
        assert!(std::error::Error::source(&e).is_some());
    }
}
