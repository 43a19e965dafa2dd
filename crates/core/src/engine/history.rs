//! The time history of any run, as CSV and as a table of numbers ([`RunTable`], exact): the state, the control angles, the setpoints and each force group's
//! X, Y, N at every output sample (and in 6-DOF, after the setpoints, each group's Z, K, M; in a current, last,
//! the velocity through the water, the current, the course and the crab angle; in a mission, its leg and the
//! cross- and along-track errors on it).

use std::fmt::Write as _;
use std::mem::MaybeUninit;

use crate::engine::{RunResult, TrackPoint};
use crate::model::forces::groups::grouped;
use crate::model::forces::ForceBreakdown;
use crate::model::motion::{Dof, FinnedModel};

/// The CSV text: one header line, one row per sample. The first columns are those of the constant-rudder turn
/// (`rudder_deg`, `dorsal_deg` are the actual angles); commanded angles, setpoints and the fin fraction follow
/// the force groups. An autopilot that is off leaves its setpoint cell empty.
pub fn run_csv(models: &FinnedModel, run: &RunResult) -> String {
    let mut text = String::new();
    let _ = write_run_csv(
        models,
        run,
        &mut |chunk: &str| -> Result<(), std::convert::Infallible> {
            text.push_str(chunk);
            Ok(())
        },
    );
    text
}

/// Rows per chunk handed on by [`write_run_csv`]: a long run's CSV is never held whole.
const CSV_CHUNK_ROWS: usize = 2048;

/// How a column's numbers are written in the CSV (the table holds them at full precision).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellFormat {
    /// A fixed number of decimals.
    Fixed(usize),
    /// The shortest text that reads back as the same number.
    Shortest,
    /// A fixed number of decimals, or an empty cell where the value is absent (NaN in the table).
    Optional(usize),
    /// A whole number.
    Whole,
}

/// One column of a run's time history: its name (with its unit) and how the CSV writes it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Column {
    /// The CSV header's name (`heading_deg`, `rudder_Y_n`, …).
    pub name: String,
    /// Its format in the CSV.
    pub format: CellFormat,
}

/// The columns of a run's time history, fixed by the run (its DOF, current and mission), and each sample's row
/// of numbers in that order: what the CSV writes (rounded per column) and what [`RunTable`] holds (exactly).
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// The columns, in order.
    pub columns: Vec<Column>,
    six_dof: bool,
    current: bool,
    mission: bool,
}

/// The state's columns after `time_s`: position, attitude, velocities, rates, speed and drift.
const STATE_COLUMNS: [&str; 14] = [
    "x_m",
    "y_m",
    "z_m",
    "roll_deg",
    "pitch_deg",
    "heading_deg",
    "u_m_s",
    "v_m_s",
    "w_m_s",
    "p_deg_s",
    "q_deg_s",
    "r_deg_s",
    "speed_m_s",
    "drift_deg",
];

/// The controls' columns after the force groups: the planes, the commanded angles.
const CONTROL_COLUMNS: [&str; 4] = [
    "stern_plane_deg",
    "rudder_cmd_deg",
    "stern_plane_cmd_deg",
    "dorsal_cmd_deg",
];

/// The autopilots' setpoints (absent where an autopilot is off).
const SETPOINT_COLUMNS: [&str; 4] = [
    "heading_setpoint_deg",
    "yaw_rate_setpoint_deg_s",
    "depth_setpoint_m",
    "pitch_setpoint_deg",
];

/// A run in a current: the velocity through the water, the current and the track's direction.
const CURRENT_COLUMNS: [&str; 8] = [
    "u_r_m_s",
    "v_r_m_s",
    "w_r_m_s",
    "current_north_m_s",
    "current_east_m_s",
    "current_down_m_s",
    "course_deg",
    "crab_deg",
];

impl Layout {
    /// The columns of `run`. The first are those of the constant-rudder turn (`rudder_deg`, `dorsal_deg` are the
    /// actual angles); commanded angles, setpoints and the fin fraction follow the force groups. An autopilot
    /// that is off leaves its setpoint absent.
    pub fn of(models: &FinnedModel, run: &RunResult) -> Self {
        use CellFormat::{Fixed, Optional, Shortest, Whole};
        let mut columns = Vec::new();
        let mut add = |name: &str, format: CellFormat| {
            columns.push(Column {
                name: name.to_string(),
                format,
            })
        };
        add("time_s", Fixed(4));
        for name in STATE_COLUMNS {
            add(name, Fixed(6));
        }
        add("rudder_deg", Shortest);
        add("dorsal_deg", Shortest);
        let groups = grouped(&run.forces_at(models, 0));
        for (name, _) in &groups {
            for axis in ["X_n", "Y_n", "N_nm"] {
                add(&format!("{name}_{axis}"), Fixed(6));
            }
        }
        for name in CONTROL_COLUMNS {
            add(name, Fixed(6));
        }
        add("fin_fraction", Fixed(4));
        for name in SETPOINT_COLUMNS {
            add(name, Optional(6));
        }
        // 6-DOF files add the vertical plane's loads at the end, so the columns of a 3-DOF file keep their places.
        let six_dof = run.maneuver.dof() == Dof::Six;
        if six_dof {
            for (name, _) in &groups {
                for axis in ["Z_n", "K_nm", "M_nm"] {
                    add(&format!("{name}_{axis}"), Fixed(6));
                }
            }
        }
        // A run in a current adds the velocity through the water, the current and the track's direction last.
        let current = run.maneuver.current.is_some();
        if current {
            for name in CURRENT_COLUMNS {
                add(name, Fixed(6));
            }
        }
        // A mission adds, last, its leg and the errors on it.
        let mission = run.maneuver.mission().is_some();
        if mission {
            add("leg", Whole);
            add("cross_track_m", Fixed(6));
            add("along_track_m", Fixed(6));
        }
        Self {
            columns,
            six_dof,
            current,
            mission,
        }
    }

    /// The CSV header line (without its newline).
    pub fn header(&self) -> String {
        self.columns
            .iter()
            .map(|c| c.name.as_str())
            .collect::<Vec<_>>()
            .join(",")
    }

    /// Appends sample `i`'s numbers to `row`, in the columns' order (SI, angles in deg; the velocities over
    /// ground, which in still water are through the water too; an absent setpoint is NaN). `track` is the
    /// mission's track of the run, where it has one.
    pub fn row(
        &self,
        models: &FinnedModel,
        run: &RunResult,
        track: Option<&[TrackPoint]>,
        i: usize,
        row: &mut Vec<f64>,
    ) {
        self.row_with_forces(run, track, i, &run.forces_at(models, i), row);
    }

    /// [`Layout::row`] with sample `i`'s force breakdown `forces` given (a caller that wants it too computes it
    /// once).
    pub fn row_with_forces(
        &self,
        run: &RunResult,
        track: Option<&[TrackPoint]>,
        i: usize,
        forces: &ForceBreakdown,
        row: &mut Vec<f64>,
    ) {
        let sample = &run.samples[i];
        let st = &sample.state;
        let (p, a, v, w) = (
            st.position_m,
            st.attitude_rad,
            run.ground_velocity_m_s(sample),
            st.rate_rad_s,
        );
        row.extend([
            sample.time_s,
            p.x,
            p.y,
            p.z,
            a.x.to_degrees(),
            a.y.to_degrees(),
            a.z.to_degrees(),
            v.x,
            v.y,
            v.z,
            w.x.to_degrees(),
            w.y.to_degrees(),
            w.z.to_degrees(),
            v.norm(),
            -v.y.atan2(v.x).to_degrees(),
            sample.actual.rudder_rad.to_degrees(),
            sample.actual.dorsal_rad.to_degrees(),
        ]);
        let loads = grouped(forces);
        for (_, f) in &loads {
            row.extend([f[0], f[1], f[5]]);
        }
        let sp = &sample.setpoints;
        let absent = |v: Option<f64>| v.unwrap_or(f64::NAN);
        row.extend([
            sample.actual.stern_plane_rad.to_degrees(),
            sample.commanded.rudder_rad.to_degrees(),
            sample.commanded.stern_plane_rad.to_degrees(),
            sample.commanded.dorsal_rad.to_degrees(),
            sample.fin_fraction,
            absent(sp.heading_rad.map(f64::to_degrees)),
            absent(sp.yaw_rate_rad_s.map(f64::to_degrees)),
            absent(sp.depth_m),
            absent(sp.pitch_rad.map(f64::to_degrees)),
        ]);
        if self.six_dof {
            for (_, f) in &loads {
                row.extend([f[2], f[3], f[4]]);
            }
        }
        if self.current {
            let (r, c) = (st.velocity_m_s, run.current_at(sample));
            row.extend([
                r.x,
                r.y,
                r.z,
                c.x,
                c.y,
                c.z,
                run.course_rad(sample).to_degrees(),
                run.crab_rad(sample).to_degrees(),
            ]);
        }
        if let (true, Some(track)) = (self.mission, track) {
            let t = &track[i];
            row.extend([t.leg as f64, t.errors.cross_m, t.errors.along_m]);
        }
    }
}

/// Writes `value` as column `format` writes it.
fn write_cell(s: &mut String, format: CellFormat, value: f64) {
    let _ = match format {
        CellFormat::Fixed(decimals) => write!(s, "{value:.decimals$}"),
        CellFormat::Shortest => write!(s, "{value}"),
        CellFormat::Optional(_) if value.is_nan() => Ok(()),
        CellFormat::Optional(decimals) => write!(s, "{value:.decimals$}"),
        CellFormat::Whole => write!(s, "{}", value as usize),
    };
}

/// The CSV of [`run_csv`], handed to `write` a chunk of rows at a time (the header first), so that writing a long
/// run's history holds one chunk, not the whole text.
pub fn write_run_csv<E>(
    models: &FinnedModel,
    run: &RunResult,
    write: &mut dyn FnMut(&str) -> Result<(), E>,
) -> Result<(), E> {
    let layout = Layout::of(models, run);
    let track = run.track();
    let mut s = layout.header();
    s.push('\n');
    let mut row = Vec::with_capacity(layout.columns.len());
    for i in 0..run.samples.len() {
        row.clear();
        layout.row(models, run, track.as_deref(), i, &mut row);
        for (k, (column, value)) in layout.columns.iter().zip(&row).enumerate() {
            if k > 0 {
                s.push(',');
            }
            write_cell(&mut s, column.format, *value);
        }
        s.push('\n');
        if (i + 1) % CSV_CHUNK_ROWS == 0 {
            write(&s)?;
            s.clear();
        }
    }
    write(&s)
}

/// A run's time history as columns of numbers at full precision: the CSV's columns and values before rounding
/// (an absent setpoint is NaN, the mission's leg a whole number). The columns lie one after the other in one
/// buffer (column-major), so that a front end can hand the whole table over as one 2-D array without copying.
#[derive(Debug, Clone, PartialEq)]
pub struct RunTable {
    names: Vec<String>,
    rows: usize,
    values: Vec<f64>,
}

/// Rows per piece of a [`RunTable`] computed on one thread, in blocks of [`TABLE_BLOCK_ROWS`].
const TABLE_CHUNK_ROWS: usize = 256;

/// Rows of a piece computed, one after the other, into a row-major scratch buffer before they are copied column by
/// column: a block of them (88 columns × 32 rows: 22 KiB) stays in the core's first-level cache, which the copy's
/// strided reads need.
const TABLE_BLOCK_ROWS: usize = 32;

/// Writes `value` into `cell`, on x86-64 by a streaming store: one that does not read the cell's cache line first
/// (the table's cells are written once and are not read back while it is made: reading each line first would
/// double the memory traffic of its 21 MB). [`streamed`] orders them before the piece is done.
#[inline(always)]
fn write_streaming(cell: &mut MaybeUninit<f64>, value: f64) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: `cell` is a valid f64 slot, 8-byte aligned as the streaming store of 64 bits needs.
    unsafe {
        std::arch::x86_64::_mm_stream_si64(cell.as_mut_ptr().cast(), value.to_bits() as i64)
    }
    #[cfg(not(target_arch = "x86_64"))]
    cell.write(value);
}

/// Orders the streaming stores of [`write_streaming`] before every later store (x86-64's store fence), so that the
/// piece's cells are written when the threads join.
fn streamed() {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: SSE, which the fence needs, is part of every x86-64 CPU.
    unsafe {
        std::arch::x86_64::_mm_sfence()
    }
}

impl RunTable {
    /// The table of `run`. Its rows are computed in pieces on threads (natively): each row's load columns take
    /// the force breakdown at its sample, most of the table's time.
    pub fn of(models: &FinnedModel, run: &RunResult) -> Self {
        let layout = Layout::of(models, run);
        let track = run.track();
        let (rows, width) = (run.samples.len(), layout.columns.len());
        // Every cell is written once below, so the buffer is not zeroed first (21 MB for a 600 s 6-DOF run).
        let mut values: Vec<f64> = Vec::with_capacity(rows * width);
        {
            let cells = &mut values.spare_capacity_mut()[..rows * width];
            // Piece c of every column: the rows c·CHUNK … (c + 1)·CHUNK.
            let mut pieces: Vec<Vec<&mut [MaybeUninit<f64>]>> =
                (0..rows.div_ceil(TABLE_CHUNK_ROWS)).map(|_| Vec::new()).collect();
            for column in cells.chunks_mut(rows.max(1)) {
                for (piece, part) in pieces.iter_mut().zip(column.chunks_mut(TABLE_CHUNK_ROWS)) {
                    piece.push(part);
                }
            }
            let fill = |(c, mut columns): (usize, Vec<&mut [MaybeUninit<f64>]>)| {
                let first = c * TABLE_CHUNK_ROWS;
                let count = columns.first().map_or(0, |part| part.len());
                let mut scratch = Vec::with_capacity(TABLE_BLOCK_ROWS * width);
                for start in (0..count).step_by(TABLE_BLOCK_ROWS) {
                    let block = TABLE_BLOCK_ROWS.min(count - start);
                    scratch.clear();
                    for j in start..start + block {
                        layout.row(models, run, track.as_deref(), first + j, &mut scratch);
                    }
                    assert_eq!(
                        scratch.len(),
                        block * columns.len(),
                        "a row has a value for every column"
                    );
                    for (k, column) in columns.iter_mut().enumerate() {
                        for (cell, row) in column[start..start + block].iter_mut().zip(scratch.chunks_exact(width)) {
                            write_streaming(cell, row[k]);
                        }
                    }
                }
                streamed();
            };
            use rayon::prelude::*;
            pieces.into_par_iter().enumerate().for_each(fill);
        }
        // SAFETY: the pieces cover the `rows * width` cells (each column's rows, in pieces of TABLE_CHUNK_ROWS),
        // and each piece wrote every cell of its rows in every column (its rows had a value for every column:
        // asserted above).
        unsafe { values.set_len(rows * width) };
        Self {
            names: layout.columns.into_iter().map(|c| c.name).collect(),
            rows,
            values,
        }
    }

    /// The columns' names, in the CSV's order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The number of rows: one per output sample.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Each column's name and values, in the CSV's order.
    pub fn columns(&self) -> impl Iterator<Item = (&str, &[f64])> {
        let rows = self.rows;
        self.names
            .iter()
            .enumerate()
            .map(move |(k, name)| (name.as_str(), &self.values[k * rows..(k + 1) * rows]))
    }

    /// The names and the buffer of the columns one after the other (column k is `values[k·rows .. (k+1)·rows]`),
    /// without copying.
    pub fn into_parts(self) -> (Vec<String>, usize, Vec<f64>) {
        (self.names, self.rows, self.values)
    }

    /// The column `name`, if the run has it.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let k = self.names.iter().position(|n| n == name)?;
        Some(&self.values[k * self.rows..(k + 1) * self.rows])
    }
}
