//! Output files written atomically: a temporary file beside the target, renamed over it only when complete, so an
//! error or Ctrl-C never leaves a half-written file under the final name.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// An output file reserved before any work, so an unwritable path fails first.
pub struct AtomicOutput {
    target: PathBuf,
    temp: tempfile::NamedTempFile,
}

impl AtomicOutput {
    /// Reserves `target` by creating a temporary file in its directory; fails if the directory is not writable.
    pub fn reserve(target: &Path, flag: &str) -> Result<Self> {
        let dir = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if target.is_dir() {
            anyhow::bail!("{flag} {}: is a directory", target.display());
        }
        // Keep the extension last, so encoders that go by it (PNG) still know the format.
        let suffix = target
            .extension()
            .map_or(".partial".to_string(), |e| format!(".partial.{}", e.to_string_lossy()));
        let temp = tempfile::Builder::new()
            .prefix(".dorsal-")
            .suffix(&suffix)
            .tempfile_in(&dir)
            .with_context(|| format!("{flag} {}: cannot write in {}", target.display(), dir.display()))?;
        Ok(Self {
            target: target.to_path_buf(),
            temp,
        })
    }

    /// The temporary path (for writers that want a path, e.g. a PNG encoder or a recording sink).
    pub fn temp_path(&self) -> &Path {
        self.temp.path()
    }

    /// Writes the whole content and renames it into place.
    pub fn write_all(mut self, bytes: &[u8]) -> Result<()> {
        self.temp
            .write_all(bytes)
            .with_context(|| format!("writing {}", self.target.display()))?;
        self.commit()
    }

    /// Appends to the temporary file (for outputs written piece by piece; [`AtomicOutput::commit`] finishes).
    pub fn append(&mut self, bytes: &[u8]) -> Result<()> {
        self.temp
            .write_all(bytes)
            .with_context(|| format!("writing {}", self.target.display()))
    }

    /// Renames the (already written) temporary file into place.
    pub fn commit(self) -> Result<()> {
        let target = self.target.clone();
        // Temporary files are private (0600); a finished output gets the usual 0644.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(self.temp.path(), std::fs::Permissions::from_mode(0o644));
        }
        self.temp
            .persist(&target)
            .map_err(|e| anyhow::anyhow!("cannot write {}: {}", target.display(), e.error))?;
        Ok(())
    }
}
