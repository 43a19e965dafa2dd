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
    for (_, prefix, r) in crate::track::laid_out(runs, without_fin) {
        super::log_run(stream, &prefix, r.run.models(), r.run.result())?;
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

/// The loads' entity names of a tank recording, in the reading's order (X, Y, Z, K, M, N).
const TANK_LOADS: [&str; 6] = ["X_n", "Y_n", "Z_n", "K_nm", "M_nm", "N_nm"];

/// Writes a captive test's readings to the reserved file `out`: each load and the prescribed body velocities as
/// scalar series on the `time` timeline (a PMM test's time; a static test's condition index), the swept condition
/// beside them, and the derivatives as a text document.
pub fn save_tank(out: AtomicOutput, report: &dorsal_core::tank::TankReport) -> Result<(), RecordError> {
    let stream = open_file(&out, rerun::blueprint::Blueprint::auto())?;
    let target = target_of(&out);
    log_tank(&stream, report).map_err(|e| RecordError::Log {
        target: target.clone(),
        why: e.to_string(),
    })?;
    finish(stream, Some(out), &target)
}

fn log_tank(stream: &RecordingStream, report: &dorsal_core::tank::TankReport) -> rerun::RecordingStreamResult<()> {
    let mut text = format!(
        "# {} ({} convention, U = {:.4} m/s)\n\n",
        report.test, report.convention, report.speed_m_s
    );
    for (name, d) in &report.derivatives {
        text.push_str(&format!(
            "- {name}: {:.6} ± {:.2e} (model {:.6}, {:+.4} %)\n",
            d.value, d.std_error, d.model, d.error_pct
        ));
    }
    stream.log_static("tank/derivatives", &rerun::TextDocument::from_markdown(text))?;
    for r in &report.readings {
        stream.set_duration_secs("time", r.time_s);
        for (name, value) in TANK_LOADS.iter().zip(r.loads) {
            stream.log(format!("tank/loads/{name}"), &rerun::Scalars::single(value))?;
        }
        let s = &r.motion.state;
        for (name, value) in [
            ("u_m_s", s.velocity_m_s.x),
            ("v_m_s", s.velocity_m_s.y),
            ("w_m_s", s.velocity_m_s.z),
            ("q_rad_s", s.rate_rad_s.y),
            ("r_rad_s", s.rate_rad_s.z),
        ] {
            stream.log(format!("tank/motion/{name}"), &rerun::Scalars::single(value))?;
        }
        stream.log("tank/condition", &rerun::Scalars::single(r.condition))?;
    }
    Ok(())
}
