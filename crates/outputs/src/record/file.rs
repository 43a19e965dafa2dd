//! A recording written to an `.rrd` file, atomically (a reserved [`AtomicOutput`] that becomes the file only when
//! the stream is flushed whole), and the layout of a standard maneuver's runs in it: one run at the root, several
//! under their labels, and with `--compare` under `with_fin/` and `without_fin/`.

use rerun::RecordingStream;

use crate::output::{AtomicOutput, OutputError};
use dorsal_core::maneuvers::LabelledRun;

/// Why a recording could not be written; each message names the target (`--rrd PATH`, a flag or a path).
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The stream to the file could not be opened.
    #[error("{target}: cannot open the recording: {why}")]
    Open {
        /// The flag and path.
        target: String,
        /// Why.
        why: String,
    },
    /// Logging failed.
    #[error("{target}: cannot log the recording: {why}")]
    Log {
        /// The flag and path.
        target: String,
        /// Why.
        why: String,
    },
    /// The sink failed while flushing (a full disk, a closed viewer).
    #[error("{target}: cannot write the recording (is the disk full or the viewer gone?): {why}")]
    Write {
        /// The flag and path, or the viewer's address.
        target: String,
        /// Why.
        why: String,
    },
    /// The file could not be put in place.
    #[error(transparent)]
    Place(#[from] OutputError),
}

/// The target of a reserved output in messages: its flag and path.
fn target_of(out: &AtomicOutput) -> String {
    format!("{} {}", out.flag(), out.target().display())
}

/// Opens a recording stream into the reserved file `out` with `blueprint` as its default layout.
pub fn open_file(out: &AtomicOutput, blueprint: rerun::blueprint::Blueprint) -> Result<RecordingStream, RecordError> {
    rerun::RecordingStreamBuilder::new("dorsal")
        .with_blueprint(blueprint)
        .save(out.temp_path())
        .map_err(|e| RecordError::Open {
            target: target_of(out),
            why: out.without_temp_name(&e.to_string()),
        })
}

/// Flushes `stream` and, for a file, renames it into place; `target` names the sink in messages.
pub fn finish(stream: RecordingStream, file: Option<AtomicOutput>, target: &str) -> Result<(), RecordError> {
    stream.flush_blocking().map_err(|e| RecordError::Write {
        target: target.to_string(),
        why: file
            .as_ref()
            .map_or(e.to_string(), |f| f.without_temp_name(&e.to_string())),
    })?;
    drop(stream);
    if let Some(file) = file {
        file.commit()?;
    }
    Ok(())
}

/// The blueprint of a standard maneuver's recording: the run's own layout for a single run, rerun's automatic one
/// for several.
pub fn runs_blueprint(single: bool) -> rerun::blueprint::Blueprint {
    if single {
        super::blueprint("")
    } else {
        rerun::blueprint::Blueprint::auto()
    }
}

/// Logs a standard maneuver's runs (`without_fin`: `--compare`'s runs without the fin): a single run at the root,
/// several under their labels, compared ones under `with_fin/LABEL` and `without_fin/LABEL`.
pub fn log_runs(
    stream: &RecordingStream,
    runs: &[LabelledRun],
    without_fin: Option<&[LabelledRun]>,
) -> rerun::RecordingStreamResult<()> {
    let single = runs.len() == 1 && without_fin.is_none();
    let groups = std::iter::once(("with_fin", runs)).chain(without_fin.map(|r| ("without_fin", r)));
    for (group, group_runs) in groups {
        for r in group_runs {
            let prefix = if single {
                String::new()
            } else if without_fin.is_some() {
                format!("{group}/{}", r.label)
            } else {
                r.label.clone()
            };
            super::log_run(stream, &prefix, r.run.models(), r.run.result())?;
        }
    }
    Ok(())
}

/// Writes a standard maneuver's runs (as [`log_runs`] lays them out) to the reserved file `out`.
pub fn save_runs(out: AtomicOutput, runs: &[LabelledRun]) -> Result<(), RecordError> {
    let stream = open_file(&out, runs_blueprint(runs.len() == 1))?;
    let target = target_of(&out);
    log_runs(&stream, runs, None).map_err(|e| RecordError::Log {
        target: target.clone(),
        why: e.to_string(),
    })?;
    finish(stream, Some(out), &target)
}
