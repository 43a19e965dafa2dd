//! Where a recording goes: an `.rrd` file (written atomically), a spawned rerun viewer, or a running one; and an
//! MCAP log with ROS 2 messages (`--mcap`, written atomically).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;
use rerun::RecordingStream;

use crate::output::{refuse_stdout, AtomicOutput};
use dorsal_outputs::mcap::{McapError, McapWriter};

/// The recording flags shared by the maneuvers, `run`, `sweep` and `design`.
#[derive(Debug, Clone, Args)]
pub struct RecordingArgs {
    /// Save a rerun recording (.rrd) of the maneuver.
    #[arg(long, value_name = "FILE")]
    pub rrd: Option<PathBuf>,
    /// Stream the recording to a newly spawned rerun viewer (needs `rerun` on PATH).
    #[arg(long, conflicts_with = "connect")]
    pub spawn: bool,
    /// Stream the recording to a running rerun viewer, e.g. rerun+http://127.0.0.1:9876/proxy.
    #[arg(long, value_name = "ADDR")]
    pub connect: Option<String>,
    /// Save an MCAP log of the maneuver with ROS 2 messages (pose, tf, twist, forces, controls, path, events, the
    /// hull as a marker), for Foxglove and ROS 2's tools (docs/mcap.md).
    #[arg(long, value_name = "FILE")]
    pub mcap: Option<PathBuf>,
}

/// An open recording and, for a file, the reservation that becomes the file on [`Recording::finish`].
pub struct Recording {
    /// The stream to log into.
    pub stream: RecordingStream,
    file: Option<AtomicOutput>,
    /// The flag (and path or address) it writes to, for messages.
    target: String,
}

impl RecordingArgs {
    /// Whether any recording was asked for.
    pub fn wanted(&self) -> bool {
        self.rrd.is_some() || self.spawn || self.connect.is_some()
    }

    /// The file outputs with their flags (`--rrd`, `--mcap`), for the checks that outputs are distinct files.
    pub fn files(&self) -> [(&'static str, Option<&Path>); 2] {
        [("--rrd", self.rrd.as_deref()), ("--mcap", self.mcap.as_deref())]
    }

    /// Refuses `-` (standard output) for the file outputs.
    pub fn refuse_stdout(&self) -> Result<()> {
        for (flag, path) in self.files() {
            refuse_stdout(flag, path)?;
        }
        Ok(())
    }

    /// Reserves the MCAP log before any work, so an unwritable `--mcap` path fails first.
    pub fn reserve_mcap(&self) -> Result<Option<AtomicOutput>> {
        self.mcap
            .as_deref()
            .map(|p| AtomicOutput::reserve(p, "--mcap"))
            .transpose()
            .map_err(Into::into)
    }

    /// Reserves the output before any work, so an unwritable `--rrd` path fails first.
    pub fn reserve(&self) -> Result<Option<AtomicOutput>> {
        self.rrd
            .as_deref()
            .map(|p| AtomicOutput::reserve(p, "--rrd"))
            .transpose()
            .map_err(Into::into)
    }

    /// Opens the stream with `blueprint` as its default layout.
    pub fn open(&self, file: Option<AtomicOutput>, blueprint: rerun::blueprint::Blueprint) -> Result<Recording> {
        let stream = if let Some(out) = &file {
            crate::record::file::open_file(out, blueprint)?
        } else if self.spawn {
            rerun::RecordingStreamBuilder::new("dorsal")
                .with_blueprint(blueprint)
                .spawn()
                .context("--spawn: cannot start a rerun viewer (is `rerun` on PATH?)")?
        } else if let Some(addr) = &self.connect {
            rerun::RecordingStreamBuilder::new("dorsal")
                .with_blueprint(blueprint)
                .connect_grpc_opts(addr.clone())
                .with_context(|| format!("--connect {addr}"))?
        } else {
            anyhow::bail!("no recording target");
        };
        let target = match (&file, &self.connect) {
            (Some(out), _) => format!("--rrd {}", out.target().display()),
            (None, Some(addr)) => format!("--connect {addr}"),
            (None, None) => "--spawn".to_string(),
        };
        Ok(Recording { stream, file, target })
    }
}

impl Recording {
    /// Flushes the stream and, for a file, renames it into place.
    pub fn finish(self) -> Result<()> {
        // A sink that failed (a full disk, a closed viewer) shows here: name the flag and the path.
        Ok(crate::record::file::finish(self.stream, self.file, &self.target)?)
    }
}

/// Writes the MCAP log into the reserved `out` (if any) with `write`, and puts it in place.
pub fn save_mcap(
    out: Option<AtomicOutput>,
    write: impl FnOnce(&mut McapWriter) -> Result<(), McapError>,
) -> Result<()> {
    if let Some(out) = out {
        let mut writer = McapWriter::create(out)?;
        write(&mut writer)?;
        writer.finish()?;
    }
    Ok(())
}
