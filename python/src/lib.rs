//! `dorsal._dorsal`: the extension behind the Python package. It runs dorsal's command line in process
//! ([`dorsal::cli::capture`]) with the GIL released and hands back what the CLI prints and the runs it made, their
//! time histories as NumPy arrays keyed by the CSV's column names. The Python modules beside it build the command
//! lines from keyword arguments and shape the results; nothing here duplicates the library.

use std::collections::BTreeMap;

use numpy::IntoPyArray;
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

/// A run's time history (the CSV of `--csv`) and its events, computed off the GIL.
struct RunData {
    label: String,
    columns: Vec<(String, Column)>,
    events: Vec<(f64, String)>,
    ended_by: &'static str,
    end_time_s: f64,
}

fn run_data(captured: &Captured) -> Vec<RunData> {
    captured
        .runs
        .iter()
        .map(|r| {
            let result = r.run.result();
            RunData {
                label: r.label.clone(),
                columns: columns(&run_csv(r.run.models(), result)),
                events: result.events.iter().map(|e| (e.time_s, e.label.clone())).collect(),
                ended_by: result.ended_by.key(),
                end_time_s: result.end_time_s,
            }
        })
        .collect()
}

/// Runs the command line `argv` (without the program name) in process, the GIL released: returns a dict with
/// `stdout` (what the CLI prints) and `runs` (each: `label`, `table`, a dict of arrays keyed by the CSV's column
/// names; `events`, a list of (time_s, label); `ended_by`; `end_time_s`). Raises `DorsalError` with the CLI's
/// message.
#[pyfunction]
fn invoke<'py>(py: Python<'py>, argv: Vec<String>) -> PyResult<Bound<'py, PyDict>> {
    let (stdout, runs) = detached(py, move || {
        let captured = capture::invoke(&argv).map_err(|e| e.message)?;
        let runs = run_data(&captured);
        Ok((captured.stdout, runs))
    })?;
    let out = PyDict::new(py);
    out.set_item("stdout", stdout)?;
    let list = PyList::empty(py);
    for r in runs {
        let d = PyDict::new(py);
        d.set_item("label", r.label)?;
        d.set_item("table", table(py, r.columns)?)?;
        d.set_item("events", r.events)?;
        d.set_item("ended_by", r.ended_by)?;
        d.set_item("end_time_s", r.end_time_s)?;
        list.append(d)?;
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

/// The vehicle file (TOML) of a preset or a vehicle file `base`, with `coefficients` (name → value, SI) overriding
/// its derived coefficients (checked when the file is used).
#[pyfunction]
#[pyo3(signature = (base, coefficients = None))]
fn vehicle_file(py: Python<'_>, base: String, coefficients: Option<BTreeMap<String, f64>>) -> PyResult<String> {
    detached(py, move || {
        let mut vehicle = dorsal::input::load_vehicle("vehicle", &base).map_err(|e| chain(&e))?;
        vehicle.coefficients.extend(coefficients.unwrap_or_default());
        Ok(vehicle.to_toml_string())
    })
}

/// The vehicle of [`vehicle_file`] as JSON text (its tables as the vehicle file has them).
#[pyfunction]
#[pyo3(signature = (base, coefficients = None))]
fn vehicle_json(py: Python<'_>, base: String, coefficients: Option<BTreeMap<String, f64>>) -> PyResult<String> {
    detached(py, move || {
        let mut vehicle = dorsal::input::load_vehicle("vehicle", &base).map_err(|e| chain(&e))?;
        vehicle.coefficients.extend(coefficients.unwrap_or_default());
        serde_json::to_string(&vehicle).map_err(|e| e.to_string())
    })
}

/// The extension module.
#[pymodule]
fn _dorsal(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("DorsalError", m.py().get_type::<DorsalError>())?;
    m.add_function(wrap_pyfunction!(invoke, m)?)?;
    m.add_function(wrap_pyfunction!(csv_table, m)?)?;
    m.add_function(wrap_pyfunction!(toml_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_file, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_json, m)?)?;
    m.add_function(wrap_pyfunction!(resolve_vehicle_path, m)?)?;
    Ok(())
}
