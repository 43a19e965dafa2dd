//! `dorsal._dorsal`: the extension behind the Python package. It runs dorsal's command line in process
//! ([`dorsal::cli::capture`]) with the GIL released and hands back what the CLI prints and the runs it made, their
//! time histories as NumPy arrays keyed by the CSV's column names. The Python modules beside it build the command
//! lines from keyword arguments and shape the results; nothing here duplicates the library.

use std::collections::BTreeMap;

use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use dorsal::cli::capture::{self, Captured};
use dorsal::engine::history::run_csv;

create_exception!(
    _dorsal,
    DorsalError,
    PyValueError,
    "A bad argument, file or maneuver, or a run that failed: the command line's message, the argument named."
);

/// Runs `f` on this thread with the GIL released, a Rust panic turned into a `DorsalError`.
fn detached<T: Send>(py: Python<'_>, f: impl FnOnce() -> Result<T, String> + Send) -> PyResult<T> {
    let outcome = py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)));
    match outcome {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(message)) => Err(DorsalError::new_err(message)),
        Err(panic) => {
            let what = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown".into());
            Err(DorsalError::new_err(format!(
                "internal error (a bug in dorsal; please report it): {what}"
            )))
        }
    }
}

/// An error with its sources, as the CLI prints it (`a: b: c`).
fn chain(e: &dyn std::error::Error) -> String {
    let mut message = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        message = format!("{message}: {s}");
        source = s.source();
    }
    message
}

/// The columns of a CSV text: each a float64 array (an empty cell is NaN), or a bool array when every cell is
/// `true` or `false`; in the header's order.
fn columns(text: &str) -> Vec<(String, Column)> {
    let mut lines = text.lines();
    let Some(header) = lines.next() else {
        return Vec::new();
    };
    let names: Vec<&str> = header.split(',').collect();
    let mut cells: Vec<Vec<&str>> = vec![Vec::new(); names.len()];
    for line in lines.filter(|l| !l.is_empty()) {
        for (column, cell) in cells.iter_mut().zip(line.split(',')) {
            column.push(cell);
        }
    }
    names
        .into_iter()
        .zip(cells)
        .map(|(name, cells)| {
            let column = if !cells.is_empty() && cells.iter().all(|c| *c == "true" || *c == "false") {
                Column::Bool(cells.iter().map(|c| *c == "true").collect())
            } else {
                Column::Float(cells.iter().map(|c| c.parse::<f64>().unwrap_or(f64::NAN)).collect())
            };
            (name.to_string(), column)
        })
        .collect()
}

/// One column of a table.
enum Column {
    Float(Vec<f64>),
    Bool(Vec<bool>),
}

/// A table as a dict of NumPy arrays, in its column order.
fn table<'py>(py: Python<'py>, columns: Vec<(String, Column)>) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (name, column) in columns {
        match column {
            Column::Float(v) => dict.set_item(name, v.into_pyarray(py))?,
            Column::Bool(v) => dict.set_item(name, v.into_pyarray(py))?,
        }
    }
    Ok(dict)
}

/// One run an invocation made, kept as the engine left it: its label, events and ending at once, its time history
/// (the CSV's columns) when asked for.
#[pyclass(module = "dorsal._dorsal", frozen)]
struct RunHandle {
    label: String,
    run: dorsal::Run,
}

#[pymethods]
impl RunHandle {
    /// The run's label (the maneuver's name, or a companion's: `port`, `reverse`, …).
    #[getter]
    fn label(&self) -> &str {
        &self.label
    }

    /// The program steps that fired: (time_s, label).
    #[getter]
    fn events(&self) -> Vec<(f64, String)> {
        self.run.events().iter().map(|e| (e.time_s, e.label.clone())).collect()
    }

    /// How the run ended (`duration`, `stop`, `broached`, `seabed`, `last_waypoint`).
    #[getter]
    fn ended_by(&self) -> &'static str {
        self.run.ended_by().key()
    }

    /// When it ended (s).
    #[getter]
    fn end_time_s(&self) -> f64 {
        self.run.end_time_s()
    }

    /// The time history: the CSV of `--csv` as a dict of arrays keyed by its column names (computed off the GIL).
    fn table<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let run = self.run.clone();
        let parsed = py.detach(move || columns(&run_csv(run.models(), run.result())));
        table(py, parsed)
    }
}

/// Runs the command line `argv` (without the program name) in process, the GIL released: returns a dict with
/// `stdout` (what the CLI prints) and `runs` (a [`RunHandle`] per run it made). Raises `DorsalError` with the CLI's
/// message.
#[pyfunction]
fn invoke<'py>(py: Python<'py>, argv: Vec<String>) -> PyResult<Bound<'py, PyDict>> {
    let captured: Captured = detached(py, move || capture::invoke(&argv).map_err(|e| e.message))?;
    let out = PyDict::new(py);
    out.set_item("stdout", captured.stdout)?;
    let list = PyList::empty(py);
    for r in captured.runs {
        list.append(Bound::new(
            py,
            RunHandle {
                label: r.label,
                run: r.run,
            },
        )?)?;
    }
    out.set_item("runs", list)?;
    Ok(out)
}

/// The columns of a CSV text (a sweep's) as a dict of arrays: float64 (an empty cell is NaN), or bool where every
/// cell is `true` or `false`.
#[pyfunction]
fn csv_table<'py>(py: Python<'py>, text: String) -> PyResult<Bound<'py, PyDict>> {
    let parsed = py.detach(move || columns(&text));
    table(py, parsed)
}

/// A maneuver file's TOML text from the JSON text of a dict (a maneuver given as a Python dict).
#[pyfunction]
fn toml_from_json(py: Python<'_>, json: String) -> PyResult<String> {
    detached(py, move || {
        let value: toml::Value = serde_json::from_str(&json).map_err(|e| format!("the maneuver dict: {e}"))?;
        toml::to_string(&value).map_err(|e| format!("the maneuver dict: {e}"))
    })
}

/// A maneuver or scenario file's text with a relative vehicle path (`vehicle.preset`, `maneuver.vehicle.preset`,
/// `ghost.vehicle.preset`) made absolute from `base_dir`, so that a maneuver given as text reads its vehicle file
/// from there; a text that does not parse, or names presets only, is returned as it is.
#[pyfunction]
fn resolve_vehicle_path(text: String, base_dir: String) -> String {
    let Ok(mut table) = text.parse::<toml::Table>() else {
        return text;
    };
    let mut changed = false;
    let tables: [&[&str]; 3] = [&["vehicle"], &["maneuver", "vehicle"], &["ghost", "vehicle"]];
    for path in tables {
        let mut t = Some(&mut table);
        for key in path {
            t = t.and_then(|t| t.get_mut(*key)).and_then(toml::Value::as_table_mut);
        }
        let Some(preset) = t.and_then(|t| t.get_mut("preset")) else {
            continue;
        };
        if let Some(name) = preset.as_str() {
            let relative = std::path::Path::new(name).is_relative();
            if relative && !dorsal::model::vehicle::PRESET_NAMES.contains(&name) {
                *preset = toml::Value::String(std::path::Path::new(&base_dir).join(name).to_string_lossy().into());
                changed = true;
            }
        }
    }
    if changed {
        toml::to_string(&table).unwrap_or(text)
    } else {
        text
    }
}

/// A preset or a vehicle file `base` with `coefficients` (name → value, SI) overriding its derived coefficients
/// (checked when the vehicle is used).
fn overridden(base: &str, coefficients: Option<BTreeMap<String, f64>>) -> Result<dorsal::Vehicle, String> {
    let mut vehicle = dorsal::input::load_vehicle("vehicle", base).map_err(|e| chain(&e))?;
    vehicle.coefficients.extend(coefficients.unwrap_or_default());
    Ok(vehicle)
}

/// The vehicle file (TOML) of [`overridden`].
#[pyfunction]
#[pyo3(signature = (base, coefficients = None))]
fn vehicle_file(py: Python<'_>, base: String, coefficients: Option<BTreeMap<String, f64>>) -> PyResult<String> {
    detached(py, move || Ok(overridden(&base, coefficients)?.to_toml_string()))
}

/// The vehicle of [`overridden`] as JSON text (its tables as the vehicle file has them).
#[pyfunction]
#[pyo3(signature = (base, coefficients = None))]
fn vehicle_json(py: Python<'_>, base: String, coefficients: Option<BTreeMap<String, f64>>) -> PyResult<String> {
    detached(py, move || {
        serde_json::to_string(&overridden(&base, coefficients)?).map_err(|e| e.to_string())
    })
}

/// Columns of [`Stepper`]'s state rows (SI, angles in rad): what a controller observes.
const STATE_COLUMNS: [&str; 17] = [
    "time_s",
    "x_m",
    "y_m",
    "z_m",
    "roll_rad",
    "pitch_rad",
    "heading_rad",
    "u_m_s",
    "v_m_s",
    "w_m_s",
    "p_rad_s",
    "q_rad_s",
    "r_rad_s",
    "rudder_rad",
    "stern_plane_rad",
    "dorsal_rad",
    "fin_fraction",
];

fn state_row(s: &dorsal::RunSample) -> [f64; 17] {
    let (p, a, v, w) = (
        s.state.position_m,
        s.state.attitude_rad,
        s.state.velocity_m_s,
        s.state.rate_rad_s,
    );
    [
        s.time_s,
        p.x,
        p.y,
        p.z,
        a.x,
        a.y,
        a.z,
        v.x,
        v.y,
        v.z,
        w.x,
        w.y,
        w.z,
        s.actual.rudder_rad,
        s.actual.stern_plane_rad,
        s.actual.dorsal_rad,
        s.fin_fraction,
    ]
}

/// What a step returns: the state rows, whether each vehicle's run has ended (by itself, or stopped by an error),
/// and each one's error (None if it went on).
type Stepped<'py> = (
    Bound<'py, numpy::PyArray2<f64>>,
    Bound<'py, numpy::PyArray1<bool>>,
    Vec<Option<String>>,
);

/// N vehicles driven step by step (the Gymnasium environments' engine): each a [`dorsal::ControlledRun`] of one
/// vehicle, stepped together in parallel with the GIL released.
#[pyclass(module = "dorsal._dorsal")]
struct Stepper {
    simulator: dorsal::Simulator,
    dof: dorsal::Dof,
    sample_rate_hz: f64,
    runs: Vec<Option<dorsal::ControlledRun>>,
}

#[pymethods]
impl Stepper {
    /// `count` vehicles of `vehicle` (a preset name, a vehicle file's path or its TOML text) with the dorsal fin's
    /// changes (`dorsal_x` m, `dorsal_area` m², `dorsal_angle` deg, `no_dorsal`), in `dof` 3 or 6, sampled at
    /// `sample_rate_hz`.
    #[new]
    #[pyo3(signature = (vehicle, count, dof, sample_rate_hz, dorsal_x = None, dorsal_area = None, dorsal_angle = None, no_dorsal = false))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        vehicle: String,
        count: usize,
        dof: u8,
        sample_rate_hz: f64,
        dorsal_x: Option<f64>,
        dorsal_area: Option<f64>,
        dorsal_angle: Option<f64>,
        no_dorsal: bool,
    ) -> PyResult<Self> {
        let dof = match dof {
            3 => dorsal::Dof::Three,
            6 => dorsal::Dof::Six,
            other => return Err(DorsalError::new_err(format!("dof {other}: expected 3 or 6"))),
        };
        let simulator = detached(py, move || {
            let base = if vehicle.contains('\n') {
                dorsal::Vehicle::from_toml_str(&vehicle).map_err(|e| chain(&e))?
            } else {
                dorsal::input::load_vehicle("vehicle", &vehicle).map_err(|e| chain(&e))?
            };
            let changed = dorsal::model::vehicle::DorsalOverride {
                x_m: dorsal_x,
                area_m2: dorsal_area,
                angle_deg: dorsal_angle,
                retract: no_dorsal,
            }
            .apply(&base)
            .map_err(|e| chain(&e))?;
            dorsal::Simulator::new(changed).map_err(|e| chain(&e))
        })?;
        Ok(Self {
            simulator,
            dof,
            sample_rate_hz,
            runs: (0..count).map(|_| None).collect(),
        })
    }

    /// The names of a state row's columns.
    #[classattr]
    fn columns() -> Vec<&'static str> {
        STATE_COLUMNS.to_vec()
    }

    /// Starts vehicle `index` again at t = 0: heading `heading_deg` (deg), `depth_m` (6-DOF), a uniform `current`
    /// (speed m/s, direction deg toward), the heading and depth autopilots on or off; returns its state row.
    #[pyo3(signature = (index, heading_deg, depth_m = None, current = None, heading_hold = false, depth_hold = false))]
    #[allow(clippy::too_many_arguments)]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        index: usize,
        heading_deg: f64,
        depth_m: Option<f64>,
        current: Option<(f64, f64)>,
        heading_hold: bool,
        depth_hold: bool,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        if index >= self.runs.len() {
            return Err(DorsalError::new_err(format!(
                "index {index}: {} vehicles",
                self.runs.len()
            )));
        }
        let mut m = dorsal::Maneuver::new(
            "driven".into(),
            dorsal::VehicleChoice::default(),
            self.dof,
            1.0,
            self.sample_rate_hz,
            Vec::new(),
        );
        m.initial.heading_deg = heading_deg;
        m.initial.depth_m = depth_m;
        m.current = current.map(|(speed, direction)| dorsal::Current::uniform(speed, direction));
        m.autopilot.heading_hold = Some(heading_hold);
        m.autopilot.depth_hold = Some(depth_hold);
        let simulator = self.simulator.clone();
        let run = detached(py, move || {
            dorsal::ControlledRun::new(&simulator, &m).map_err(|e| chain(&e))
        })?;
        let row = state_row(&run.sample());
        self.runs[index] = Some(run);
        Ok(row.to_vec().into_pyarray(py))
    }

    /// Steps every vehicle by `dt_s` (s) under `commands`, one row per vehicle of (rudder, stern plane, dorsal fin)
    /// angles in deg (NaN: no new command); returns their state rows, whether each has ended, and per vehicle the
    /// error that stopped it (None if it went on).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        commands: numpy::PyReadonlyArray2<'py, f64>,
        dt_s: f64,
    ) -> PyResult<Stepped<'py>> {
        use dorsal::engine::program::{PlaneCommand, RudderCommand};
        use rayon::prelude::*;
        let commands = commands.as_array().to_owned();
        if commands.nrows() != self.runs.len() || commands.ncols() != 3 {
            return Err(DorsalError::new_err(format!(
                "commands: expected {} rows of (rudder, stern plane, dorsal) deg, got {:?}",
                self.runs.len(),
                commands.shape()
            )));
        }
        let runs = &mut self.runs;
        let outcomes: Vec<Result<[f64; 17], String>> = py.detach(|| {
            runs.par_iter_mut()
                .enumerate()
                .map(|(i, run)| {
                    let run = run.as_mut().ok_or_else(|| format!("vehicle {i}: reset it first"))?;
                    let given = |c: f64| (!c.is_nan()).then_some(c);
                    let row = commands.row(i);
                    let step = dorsal::Step {
                        rudder: given(row[0]).map(RudderCommand::AngleDeg),
                        plane: given(row[1]).map(PlaneCommand::AngleDeg),
                        dorsal_angle_deg: given(row[2]),
                        ..Default::default()
                    };
                    run.step(step, dt_s).map(|s| state_row(&s)).map_err(|e| chain(&e))
                })
                .collect()
        });
        let mut rows = Vec::with_capacity(outcomes.len() * 17);
        let mut ended = Vec::with_capacity(outcomes.len());
        let mut errors = Vec::with_capacity(outcomes.len());
        for (i, outcome) in outcomes.into_iter().enumerate() {
            match outcome {
                Ok(row) => {
                    rows.extend(row);
                    ended.push(self.ended_by(i).is_some());
                    errors.push(None);
                }
                Err(e) => {
                    let last = self.runs[i].as_ref().map_or([f64::NAN; 17], |r| state_row(&r.sample()));
                    rows.extend(last);
                    ended.push(true);
                    errors.push(Some(e));
                }
            }
        }
        let array = numpy::PyArray1::from_vec(py, rows).reshape([self.runs.len(), 17])?;
        Ok((array, ended.into_pyarray(py), errors))
    }

    /// Whether vehicle `index` has ended by itself (broached, hit the seabed): its ending's key, else None.
    fn ended_by(&self, index: usize) -> Option<&'static str> {
        self.runs.get(index)?.as_ref()?.ended_by().map(dorsal::EndedBy::key)
    }
}

/// The extension module.
#[pymodule]
fn _dorsal(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("DorsalError", m.py().get_type::<DorsalError>())?;
    m.add_class::<Stepper>()?;
    m.add_class::<RunHandle>()?;
    m.add_function(wrap_pyfunction!(invoke, m)?)?;
    m.add_function(wrap_pyfunction!(csv_table, m)?)?;
    m.add_function(wrap_pyfunction!(toml_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_file, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_json, m)?)?;
    m.add_function(wrap_pyfunction!(resolve_vehicle_path, m)?)?;
    Ok(())
}
