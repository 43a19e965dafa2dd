//! `dorsal._dorsal`: the extension behind the Python package, on the library's typed front door. A [`Vehicle`] is
//! read once; a [`Simulator`] validates it and derives its models once, then runs any number of the catalogue's
//! maneuvers from keyword arguments ([`dorsal_core::maneuvers::keywords`]: their names, defaults and checks are the
//! library's), and the studies; results come back as Python objects straight from the library's `Serialize` types
//! (no text between), time histories as NumPy arrays at full precision, and errors as the classes of
//! `dorsal.errors` with the keyword or file field they blame. Every run releases the GIL.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use numpy::{IntoPyArray, PyArrayMethods};

/// Large buffers (a run's samples and solution, its table) on huge pages, as in the `dorsal` binary.
#[global_allocator]
static ALLOCATOR: dorsal_core::memory::HugePageAllocator = dorsal_core::memory::HugePageAllocator;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString};

use dorsal_core::analysis::stability::Stability;
use dorsal_core::analysis::stability_report::StabilityReport;
use dorsal_core::engine::program::{ProgramError, VehicleChoice};
use dorsal_core::engine::RunError;
use dorsal_core::ident::record::{ColumnMap, Record};
use dorsal_core::ident::structure::ModelKind;
use dorsal_core::ident::trial::{TrialError, TrialInput, TrialSpec};
use dorsal_core::ident::{self, IdentError, IdentSpec};
use dorsal_core::maneuvers::keywords::{KeywordError, KeywordValue, Keywords};
use dorsal_core::maneuvers::parameter::name_keywords;
use dorsal_core::maneuvers::run_summary::ProgramRun;
use dorsal_core::maneuvers::scenario::{parse_maneuver_file, ManeuverFileError};
use dorsal_core::maneuvers::standard::ScalarValue;
use dorsal_core::maneuvers::zigzag::Plane;
use dorsal_core::maneuvers::{FinGiven, LabelledRun, Parameter, ParameterError, Standard, StandardError};
use dorsal_core::model::motion::Dof;
use dorsal_core::model::table::CoefficientValues;
use dorsal_core::model::validation::OverrideError;
use dorsal_core::model::vehicle::{DorsalOverride, PlanformChange, VehicleError, VentralOverride};
use dorsal_core::studies::maneuver_sweep::{
    keyword_of_field, parameter_axes, ManeuverSweep, SweepCell, SweepInputError, SweepKeywords,
};
use dorsal_core::studies::sensitivity::{sensitivity, study_vehicles, Measured, SensitivityReport, MAX_STEP_PCT};
use dorsal_core::studies::sweep::{SweepAxes, SweepError};
use dorsal_core::studies::uncertainty::{
    distributions_from_toml, monte_carlo, vehicle_distributions, DistributionsError, UncertaintyReport, MAX_SAMPLES,
};
use dorsal_core::tank::dynamometer::Convention;
use dorsal_core::tank::waves::{run_wave_tank, WaveTankError, WaveTankSpec, WAVE_CHANNELS};
use dorsal_core::tank::{run_tank, TankError, TankSpec, TankTest, READING_CHANNELS};
use dorsal_outputs::input::InputFileError;

/// The fastest straight run a stability analysis trims (m/s), as `dorsal stability --speed`.
const MAX_SPEED_M_S: f64 = 10.0;

/// A failure as the Python package raises it: its class in `dorsal.errors`, its message and the keyword or file
/// field it blames.
struct Failure {
    class: &'static str,
    message: String,
    field: Option<String>,
}

impl Failure {
    fn new(class: &'static str, message: impl Into<String>, field: Option<String>) -> Self {
        Self {
            class,
            message: message.into(),
            field,
        }
    }

    /// A keyword's problem: `keyword value: reason`.
    fn parameter(keyword: &str, value: &str, reason: &str) -> Self {
        // Keywords in a reason are in backquotes: named here as they are written.
        let reason = &name_keywords(reason, &all_parameters(), str::to_string);
        let message = if value.is_empty() {
            format!("{keyword}: {reason}")
        } else {
            format!("{keyword} {value}: {reason}")
        };
        Self::new("ParameterError", message, Some(keyword.to_string()))
    }

    /// A vehicle's problem, blaming its file field where it has one (else `vehicle`).
    fn vehicle(e: &VehicleError) -> Self {
        let field = e.field().unwrap_or("vehicle").to_string();
        Self::new("VehicleError", chain(e), Some(field))
    }

    /// A vehicle file that could not be read or used.
    fn input(e: &InputFileError) -> Self {
        let field = match e {
            InputFileError::Vehicle { source, .. } => source.field(),
            _ => None,
        };
        Self::new("VehicleError", chain(e), Some(field.unwrap_or("vehicle").to_string()))
    }

    /// A dorsal-fin override that does not fit, blaming its keyword.
    fn fin(e: &OverrideError) -> Self {
        match e {
            OverrideError::Vehicle(v) => Self::vehicle(v),
            _ => Self::new(
                "ParameterError",
                e.message(|k| k.to_string()),
                Some(e.keyword().unwrap_or("dorsal_area").to_string()),
            ),
        }
    }

    /// Keywords that do not make a maneuver (or a sweep), blaming the keyword.
    fn keywords(e: &KeywordError) -> Self {
        match e {
            KeywordError::Parameter(p) => Self::parameter(p.field, &p.value, &p.reason),
            KeywordError::Unexpected { keyword, of } => Self::new(
                "ParameterError",
                format!("{keyword}: unexpected keyword argument of {}", of.replace('-', "_")),
                Some(keyword.clone()),
            ),
            KeywordError::UnknownManeuver(_) => Self::new("ParameterError", e.to_string(), Some("maneuver".into())),
        }
    }

    /// A maneuver file's problem, blaming its field.
    fn program(e: &ProgramError) -> Self {
        Self::new("ManeuverError", e.to_string(), Some(e.field.clone()))
    }

    /// A run that failed, its maneuver file's fields named by `keyword_of` where a keyword sets them.
    fn run(e: &RunError, keyword_of: &dyn Fn(&str) -> Option<&'static str>) -> Self {
        match e {
            RunError::Program(p) => {
                let keywords: Option<Vec<&str>> = p.field.split(" × ").map(keyword_of).collect();
                match keywords {
                    Some(k) => Self::new(
                        "ParameterError",
                        format!("{}: {}", k.join(" × "), p.reason),
                        Some(k[0].to_string()),
                    ),
                    None => Self::program(p),
                }
            }
            RunError::Model(m) => Self::new("VehicleError", m.to_string(), Some("vehicle".into())),
            RunError::Integration(_) => Self::new("ManeuverError", chain(e), None),
        }
    }

    /// A standard maneuver that could not be run, its parameters named by their keywords.
    fn standard(e: &StandardError, standard: &Standard) -> Self {
        let keyword_of = |field: &str| standard.keyword_of(field);
        match e {
            StandardError::Parameter(p) => Self::named(p, &keyword_of),
            StandardError::Run(r) => Self::run(r, &keyword_of),
            StandardError::Vehicle(v) => Self::vehicle(v),
        }
    }

    /// A parameter's problem under its keyword.
    /// (A sum of fields, `turn_duration_s + after_s`, is the sum of their keywords.)
    fn named(p: &ParameterError, keyword_of: &dyn Fn(&str) -> Option<&'static str>) -> Self {
        let keywords: Vec<&str> = p.field.split(" + ").map(|f| keyword_of(f).unwrap_or(f)).collect();
        Self::parameter(&keywords.join(" + "), &p.value, &p.reason)
    }

    /// The Python exception.
    fn into_py(self, py: Python<'_>) -> PyErr {
        let made = py
            .import("dorsal.errors")
            .and_then(|m| m.getattr(self.class))
            .and_then(|class| class.call1((self.message, self.field)));
        match made {
            Ok(instance) => PyErr::from_value(instance),
            Err(e) => e,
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

/// Runs `f` with the GIL released, a failure raised as its Python class and a Rust panic as a `DorsalError`.
fn detached<T: Send>(py: Python<'_>, f: impl FnOnce() -> Result<T, Failure> + Send) -> PyResult<T> {
    let outcome = py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)));
    match outcome {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(failure)) => Err(failure.into_py(py)),
        Err(panic) => {
            let what = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown".into());
            Err(Failure::new(
                "DorsalError",
                format!("internal error (a bug in dorsal; please report it): {what}"),
                None,
            )
            .into_py(py))
        }
    }
}

/// A serialised result as Python objects: objects as dicts, arrays as lists, numbers as int or float, null as
/// None.
fn to_py<'py>(py: Python<'py>, value: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any(),
            (None, None) => PyFloat::new(py, n.as_f64().unwrap_or(f64::NAN)).into_any(),
        },
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_py(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, to_py(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// A library result as Python objects ([`to_py`] of its serialisation).
fn result_to_py<'py>(py: Python<'py>, value: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let value = serde_json::to_value(value)
        .map_err(|e| Failure::new("DorsalError", format!("internal error: {e}"), None).into_py(py))?;
    to_py(py, &value)
}

/// One keyword argument's value: None is not given; bool, int, float, str, a path, or a sequence of numbers.
fn keyword_value(name: &str, value: &Bound<'_, PyAny>) -> Result<Option<KeywordValue>, Failure> {
    if value.is_none() {
        return Ok(None);
    }
    let wrong = || {
        let kind = value
            .get_type()
            .name()
            .map_or_else(|_| "?".to_string(), |n| n.to_string());
        Failure::parameter(
            name,
            &format!("({kind})"),
            "expected a number, a text, True/False or a list of numbers",
        )
    };
    if value.is_instance_of::<PyBool>() {
        return Ok(Some(KeywordValue::Flag(value.extract::<bool>().map_err(|_| wrong())?)));
    }
    if value.is_instance_of::<PyInt>() {
        return value
            .extract::<i64>()
            .map(|i| Some(KeywordValue::Integer(i)))
            .map_err(|_| wrong());
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(Some(KeywordValue::Number(value.extract::<f64>().map_err(|_| wrong())?)));
    }
    if let Ok(text) = value.extract::<String>() {
        return Ok(Some(KeywordValue::Text(text)));
    }
    if let Ok(path) = value.extract::<PathBuf>() {
        return Ok(Some(KeywordValue::Text(path.to_string_lossy().into_owned())));
    }
    // NumPy scalars: an integer type has __index__, a float type __float__.
    if value.hasattr("__index__").unwrap_or(false) {
        if let Ok(i) = value.extract::<i64>() {
            return Ok(Some(KeywordValue::Integer(i)));
        }
    }
    if let Ok(v) = value.extract::<f64>() {
        return Ok(Some(KeywordValue::Number(v)));
    }
    value
        .extract::<Vec<f64>>()
        .map(|v| Some(KeywordValue::Numbers(v)))
        .map_err(|_| wrong())
}

/// The keyword arguments of a call (None values left out).
fn keywords_of(given: &Bound<'_, PyDict>) -> Result<Keywords, Failure> {
    let mut kw = Keywords::new();
    for (name, value) in given.iter() {
        let name: String = name
            .extract()
            .map_err(|_| Failure::new("ParameterError", "keyword names must be text", None))?;
        if let Some(v) = keyword_value(&name, &value)? {
            kw.insert(name, v);
        }
    }
    Ok(kw)
}

/// A maneuver given as a dict: its tables as a maneuver file's TOML.
fn toml_of(value: &Bound<'_, PyAny>, path: &str) -> Result<toml::Value, Failure> {
    let bad = |what: &str| {
        Failure::new(
            "ManeuverError",
            format!("maneuver field `{path}`: {what}"),
            Some(path.trim_start_matches('.').to_string()),
        )
    };
    if let Ok(dict) = value.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in dict.iter() {
            let key: String = k.extract().map_err(|_| bad("a table's keys must be text"))?;
            let here = if path.is_empty() {
                key.clone()
            } else {
                format!("{path}.{key}")
            };
            table.insert(key, toml_of(&v, &here)?);
        }
        return Ok(toml::Value::Table(table));
    }
    if value.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(value.extract().map_err(|_| bad("not a bool"))?));
    }
    if value.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(
            value.extract().map_err(|_| bad("an integer out of range"))?,
        ));
    }
    if let Ok(v) = value.extract::<f64>() {
        if value.is_instance_of::<PyFloat>() || value.hasattr("__float__").unwrap_or(false) {
            return Ok(toml::Value::Float(v));
        }
    }
    if let Ok(s) = value.extract::<String>() {
        return Ok(toml::Value::String(s));
    }
    if let Ok(items) = value.extract::<Vec<Bound<'_, PyAny>>>() {
        let array = items
            .iter()
            .enumerate()
            .map(|(i, v)| toml_of(v, &format!("{path}[{i}]")))
            .collect::<Result<_, _>>()?;
        return Ok(toml::Value::Array(array));
    }
    if value.is_none() {
        return Err(bad("None is not a value (leave the field out)"));
    }
    Err(bad("expected a table, a list, a number, a bool or a text"))
}

/// A vehicle: a preset or a vehicle file, with any coefficient overrides (checked when a simulator is made).
#[pyclass(module = "dorsal._dorsal", frozen)]
struct Vehicle {
    vehicle: dorsal_core::Vehicle,
}

#[pymethods]
impl Vehicle {
    /// The preset `source`, or the vehicle file at that path (read and checked now).
    #[staticmethod]
    fn load(py: Python<'_>, source: PathBuf) -> PyResult<Self> {
        let source = source.to_string_lossy().into_owned();
        detached(py, move || {
            dorsal_outputs::input::load_vehicle("vehicle", &source)
                .map(|vehicle| Self { vehicle })
                .map_err(|e| Failure::input(&e))
        })
    }

    /// A vehicle file's TOML text, checked.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: String) -> PyResult<Self> {
        detached(py, move || {
            dorsal_core::Vehicle::from_toml_str(&text)
                .map(|vehicle| Self { vehicle })
                .map_err(|e| Failure::vehicle(&e))
        })
    }

    /// The vehicle with derived coefficients overridden by name (SI), as a `[coefficients]` table does.
    fn with_coefficients(&self, coefficients: BTreeMap<String, f64>) -> Self {
        let mut vehicle = self.vehicle.clone();
        vehicle.coefficients.extend(coefficients);
        Self { vehicle }
    }

    /// The vehicle file (TOML).
    fn to_toml(&self) -> String {
        self.vehicle.to_toml_string()
    }

    /// The vehicle file's tables as a dict.
    fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        result_to_py(py, &self.vehicle)
    }

    /// Its name.
    #[getter]
    fn name(&self) -> &str {
        &self.vehicle.name
    }
}

/// A vehicle ready to run: validated, its models (fin retracted and erected) derived once; every method runs on
/// them.
#[pyclass(module = "dorsal._dorsal", frozen)]
struct Simulator {
    simulator: dorsal_core::Simulator,
}

#[pymethods]
impl Simulator {
    /// `vehicle` with its fins' changes, checked; a value out of range names its keyword. The dorsal fin:
    /// `dorsal_x` m, `dorsal_area` m², `dorsal_angle` deg and its planform `dorsal_span` m, `dorsal_root_chord` m,
    /// `dorsal_tip_chord` m, `dorsal_sweep` deg (any erects it; `no_dorsal` retracts it). The ventral fin: the same
    /// with `ventral_`, `ventral_linked` (its angle and erection follow the dorsal's) and `no_ventral` (none).
    #[new]
    #[pyo3(signature = (
        vehicle, dorsal_x = None, dorsal_area = None, dorsal_angle = None, no_dorsal = false, dorsal_span = None,
        dorsal_root_chord = None, dorsal_tip_chord = None, dorsal_sweep = None, ventral_x = None, ventral_area = None,
        ventral_angle = None, ventral_span = None, ventral_root_chord = None, ventral_tip_chord = None,
        ventral_sweep = None, ventral_linked = false, no_ventral = false
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        vehicle: &Vehicle,
        dorsal_x: Option<f64>,
        dorsal_area: Option<f64>,
        dorsal_angle: Option<f64>,
        no_dorsal: bool,
        dorsal_span: Option<f64>,
        dorsal_root_chord: Option<f64>,
        dorsal_tip_chord: Option<f64>,
        dorsal_sweep: Option<f64>,
        ventral_x: Option<f64>,
        ventral_area: Option<f64>,
        ventral_angle: Option<f64>,
        ventral_span: Option<f64>,
        ventral_root_chord: Option<f64>,
        ventral_tip_chord: Option<f64>,
        ventral_sweep: Option<f64>,
        ventral_linked: bool,
        no_ventral: bool,
    ) -> PyResult<Self> {
        let base = vehicle.vehicle.clone();
        detached(py, move || {
            for (name, v) in [
                ("dorsal_x", dorsal_x),
                ("dorsal_area", dorsal_area),
                ("dorsal_angle", dorsal_angle),
                ("dorsal_span", dorsal_span),
                ("dorsal_root_chord", dorsal_root_chord),
                ("dorsal_tip_chord", dorsal_tip_chord),
                ("dorsal_sweep", dorsal_sweep),
                ("ventral_x", ventral_x),
                ("ventral_area", ventral_area),
                ("ventral_angle", ventral_angle),
                ("ventral_span", ventral_span),
                ("ventral_root_chord", ventral_root_chord),
                ("ventral_tip_chord", ventral_tip_chord),
                ("ventral_sweep", ventral_sweep),
            ] {
                if let Some(v) = v.filter(|v| !v.is_finite()) {
                    return Err(Failure::parameter(name, &v.to_string(), "not a finite number"));
                }
            }
            let fin = DorsalOverride {
                x_m: dorsal_x,
                area_m2: dorsal_area,
                angle_deg: dorsal_angle,
                retract: no_dorsal,
                planform: PlanformChange {
                    span_m: dorsal_span,
                    root_chord_m: dorsal_root_chord,
                    tip_chord_m: dorsal_tip_chord,
                    sweep_deg: dorsal_sweep,
                },
                ventral: VentralOverride {
                    x_m: ventral_x,
                    area_m2: ventral_area,
                    angle_deg: ventral_angle,
                    planform: PlanformChange {
                        span_m: ventral_span,
                        root_chord_m: ventral_root_chord,
                        tip_chord_m: ventral_tip_chord,
                        sweep_deg: ventral_sweep,
                    },
                    linked: ventral_linked,
                    remove: no_ventral,
                },
            };
            let vehicle = fin.apply_given(&base).map_err(|e| Failure::fin(&e))?;
            dorsal_core::Simulator::new(vehicle)
                .map(|simulator| Self { simulator })
                .map_err(|e| Failure::vehicle(&e))
        })
    }

    /// The vehicle as run (its fin's changes applied).
    fn vehicle(&self) -> Vehicle {
        Vehicle {
            vehicle: self.simulator.vehicle().clone(),
        }
    }

    /// Runs the catalogue's maneuver `key` (`turn`, `zigzag`, …) with `keywords` (its parameters and the shared
    /// run settings; None is not given); `retracted` says whether the simulator's fin keywords retracted the fin,
    /// `erected_by` the first of them that gave its geometry (a survey's `fin` is refused where they contradict
    /// it).
    #[pyo3(signature = (key, keywords, retracted = false, erected_by = None))]
    fn maneuver(
        &self,
        py: Python<'_>,
        key: String,
        keywords: &Bound<'_, PyDict>,
        retracted: bool,
        erected_by: Option<String>,
    ) -> PyResult<Outcome> {
        let kw = keywords_of(keywords).map_err(|f| f.into_py(py))?;
        let simulator = self.simulator.clone();
        detached(py, move || {
            let (standard, options) = Standard::with_keywords(&key, kw).map_err(|e| Failure::keywords(&e))?;
            standard
                .check_fin(FinGiven { retracted, erected_by })
                .map_err(|p| Failure::parameter(p.field, &p.value, &p.reason))?;
            let outcome = standard
                .run_with(&simulator, &options)
                .map_err(|e| Failure::standard(&e, &standard))?;
            Ok(Outcome {
                metrics: outcome.json,
                runs: outcome.runs,
            })
        })
    }

    /// The fin designer (`dorsal design --json`): the catalogue's maneuver `key` with `keywords` (its parameters,
    /// `dof`, `sample_rate`), the objective `metric` to `goal` ("min" or "max") over `vary` (a dict of variable →
    /// (min, max)), `constraints` (texts `METRIC<=BOUND`), the budget, the seed, `pair`, and a second objective
    /// `second` ((goal, metric)) for a front; the result with `history`, every run.
    #[pyo3(signature = (key, keywords, metric, goal, vary, constraints, budget, seed, pair, second = None))]
    #[allow(clippy::too_many_arguments)]
    fn design<'py>(
        &self,
        py: Python<'py>,
        key: String,
        keywords: &Bound<'_, PyDict>,
        metric: String,
        goal: String,
        vary: Vec<(String, f64, f64)>,
        constraints: Vec<String>,
        budget: usize,
        seed: u64,
        pair: bool,
        second: Option<(String, String)>,
    ) -> PyResult<Bound<'py, PyAny>> {
        use dorsal_core::studies::design::{design, Constraint, DesignError, DesignSpec, Goal, Objective, Variable};
        let kw = keywords_of(keywords).map_err(|f| f.into_py(py))?;
        let simulator = self.simulator.clone();
        let result = detached(py, move || {
            let (standard, options) = Standard::with_keywords(&key, kw).map_err(|e| Failure::keywords(&e))?;
            standard
                .check(simulator.vehicle())
                .map_err(|p| Failure::parameter(p.field, &p.value, &p.reason))?;
            let goal_of = |keyword: &str, text: &str| match text {
                "min" => Ok(Goal::Minimize),
                "max" => Ok(Goal::Maximize),
                _ => Err(Failure::parameter(keyword, text, "expected \"min\" or \"max\"")),
            };
            let objective = Objective {
                metric: metric.clone(),
                goal: goal_of("goal", &goal)?,
            };
            let second = second
                .map(|(g, m)| {
                    Ok::<_, Failure>(Objective {
                        metric: m,
                        goal: goal_of("pareto", &g)?,
                    })
                })
                .transpose()?;
            let constraints = constraints
                .iter()
                .map(|c| Constraint::parse(c).map_err(|reason| Failure::parameter("constraints", "", &reason)))
                .collect::<Result<Vec<_>, _>>()?;
            let spec = DesignSpec {
                standard,
                options,
                objective,
                variables: vary
                    .into_iter()
                    .map(|(name, min, max)| Variable { name, min, max })
                    .collect(),
                constraints,
                budget,
                seed,
                pair,
                second,
            };
            let design = design(simulator.vehicle(), &spec).map_err(|e| match &e {
                DesignError::Variable { name, reason } => Failure::parameter("vary", name, reason),
                DesignError::Budget { budget, reason } => Failure::parameter("budget", &budget.to_string(), reason),
                DesignError::UnknownMetric { metric: m, .. } => {
                    let keyword = if *m == spec.objective.metric {
                        "metric"
                    } else if spec.second.as_ref().is_some_and(|s| s.metric == *m) {
                        "pareto"
                    } else {
                        "constraints"
                    };
                    Failure::parameter(keyword, m, &e.to_string())
                }
                DesignError::Vehicle(v) => Failure::vehicle(v),
                DesignError::NoFeasible { .. } | DesignError::Bare(_) => {
                    Failure::new("DorsalError", e.to_string(), None)
                }
            })?;
            let mut json = serde_json::to_value(&design).expect("a design serialises");
            json["history"] = serde_json::to_value(&design.history).expect("points serialise");
            Ok(json)
        })?;
        to_py(py, &result)
    }

    /// Every derived coefficient (SI, angles in rad) and the names the vehicle file overrode: `dorsal coeffs
    /// --json`.
    fn coeffs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let values = CoefficientValues::of(self.simulator.model(), self.simulator.vehicle());
        result_to_py(py, &values)
    }

    /// The straight run's trim and linear stability at `speed` (m/s; the vehicle's steady speed when None):
    /// `dorsal stability --json`.
    #[pyo3(signature = (speed = None))]
    fn stability<'py>(&self, py: Python<'py>, speed: Option<f64>) -> PyResult<Bound<'py, PyAny>> {
        let simulator = self.simulator.clone();
        let report = detached(py, move || {
            if let Some(s) = speed.filter(|s| !(*s > 0.0 && *s <= MAX_SPEED_M_S)) {
                return Err(Failure::parameter(
                    "speed",
                    &s.to_string(),
                    &format!("allowed (0, {MAX_SPEED_M_S}] m/s"),
                ));
            }
            let s = Stability::analyse(simulator.model(), speed).map_err(|e| {
                Failure::new(
                    "ParameterError",
                    e.to_string().replacen("--speed ", "speed ", 1),
                    Some("speed".into()),
                )
            })?;
            Ok(StabilityReport::new(&s, simulator.vehicle()))
        })?;
        result_to_py(py, &report)
    }

    /// A captive-model test in the virtual towing tank (`dorsal tank TEST --json`), and its readings: the names of
    /// `dorsal tank --csv`'s columns and a 2-D array of one row per reading.
    #[pyo3(signature = (test, speed = None, convention = "hydrodynamic".to_string(), range = None, points = 21,
        amplitude = None, frequency = None, cycles = 3, drift = None))]
    #[allow(clippy::too_many_arguments)]
    fn tank<'py>(
        &self,
        py: Python<'py>,
        test: String,
        speed: Option<f64>,
        convention: String,
        range: Option<f64>,
        points: i64,
        amplitude: Option<f64>,
        frequency: Option<f64>,
        cycles: i64,
        drift: Option<f64>,
    ) -> PyResult<(Bound<'py, PyAny>, Vec<&'static str>, Bound<'py, PyAny>)> {
        let model = self.simulator.model().clone();
        let report = detached(py, move || {
            let choices = |all: Vec<&str>| all.join(", ");
            let test = TankTest::from_key(&test).ok_or_else(|| {
                let keys = TankTest::ALL.iter().map(|t| t.key()).collect();
                Failure::parameter("test", &test, &format!("one of {}", choices(keys)))
            })?;
            let convention = Convention::ALL
                .into_iter()
                .find(|c| c.key() == convention)
                .ok_or_else(|| {
                    let keys = Convention::ALL.iter().map(|c| c.key()).collect();
                    Failure::parameter("convention", &convention, &format!("one of {}", choices(keys)))
                })?;
            let count = |name: &str, n: i64| {
                usize::try_from(n).map_err(|_| Failure::parameter(name, &n.to_string(), "a count of at least 0"))
            };
            let spec = TankSpec {
                test,
                speed_m_s: speed,
                convention,
                range,
                points: count("points", points)?,
                amplitude_m: amplitude,
                frequency_hz: frequency,
                cycles: count("cycles", cycles)?,
                drift_deg: drift,
                ..TankSpec::new(test)
            };
            run_tank(&model, &spec).map_err(|e| match e {
                TankError::Setting { field, value, reason } => {
                    let keyword = match field {
                        "speed_m_s" => "speed",
                        "amplitude_m" => "amplitude",
                        "frequency_hz" => "frequency",
                        "drift_deg" => "drift",
                        "dorsal" => "dorsal_x",
                        other => other,
                    };
                    Failure::parameter(keyword, &value, &reason)
                }
                e @ TankError::NotFinite { .. } => {
                    Failure::new("ParameterError", e.to_string(), Some("amplitude".into()))
                }
                e @ TankError::Trim(_) => Failure::new("DorsalError", chain(&e), Some("speed".into())),
            })
        })?;
        let rows: Vec<f64> = report.readings.iter().flat_map(|r| r.channels()).collect();
        let readings = numpy::ndarray::Array2::from_shape_vec((report.readings.len(), READING_CHANNELS.len()), rows)
            .expect("one row of channels per reading")
            .into_pyarray(py)
            .into_any();
        Ok((result_to_py(py, &report)?, READING_CHANNELS.to_vec(), readings))
    }

    /// The wave test (`dorsal tank waves --json`): the vehicle held at `depth` (m) heading north in a regular wave
    /// of `height` (m) and `period` (s) toward `direction` (deg), in water `water_depth` deep (None: deep), each
    /// None its default (`spheroid`: an exact spheroid's semi-axes (a, b) held instead of the vehicle); and its
    /// readings: the names of `dorsal tank waves --csv`'s columns and a 2-D array.
    #[pyo3(signature = (height = None, period = None, direction = None, depth = None, water_depth = None, spheroid = None))]
    #[allow(clippy::too_many_arguments)]
    fn wave_tank<'py>(
        &self,
        py: Python<'py>,
        height: Option<f64>,
        period: Option<f64>,
        direction: Option<f64>,
        depth: Option<f64>,
        water_depth: Option<f64>,
        spheroid: Option<(f64, f64)>,
    ) -> PyResult<(Bound<'py, PyAny>, Vec<&'static str>, Bound<'py, PyAny>)> {
        let model = self.simulator.model().clone();
        let report = detached(py, move || {
            let default = WaveTankSpec::default();
            let spec = WaveTankSpec {
                height_m: height.unwrap_or(default.height_m),
                period_s: period.unwrap_or(default.period_s),
                direction_deg: direction.unwrap_or(default.direction_deg),
                depth_m: depth.unwrap_or(default.depth_m),
                water_depth_m: water_depth,
                spheroid_m: spheroid.map(|(a, b)| [a, b]),
            };
            run_wave_tank(&model, &spec).map_err(|e| match e {
                WaveTankError::Sea(w) => {
                    let keyword = match w.field {
                        "height_m" => "height",
                        "period_s" => "period",
                        "direction_deg" => "direction",
                        "water_depth_m" => "water_depth",
                        other => other,
                    };
                    Failure::parameter(keyword, &w.value, &w.reason)
                }
                WaveTankError::Depth { value, reason } => Failure::parameter("depth", &value, &reason),
                WaveTankError::Seabed { value, reason } => Failure::parameter("water_depth", &value, &reason),
                WaveTankError::Spheroid { value, reason } => Failure::parameter("spheroid", &value, &reason),
            })
        })?;
        let rows: Vec<f64> = report.readings.iter().flat_map(|r| r.channels()).collect();
        let readings = numpy::ndarray::Array2::from_shape_vec((report.readings.len(), WAVE_CHANNELS.len()), rows)
            .expect("one row of channels per reading")
            .into_pyarray(py)
            .into_any();
        Ok((result_to_py(py, &report)?, WAVE_CHANNELS.to_vec(), readings))
    }

    /// Flies a trial that excites the dynamics (`dorsal trial`, then `dorsal run`): the input `input` (`3211`,
    /// `prbs`, `zigzag`) of `amplitude` deg about trim on the rudder (`plane` horizontal) or the stern planes
    /// (vertical), unit `step` s from `start` s, for `duration` s sampled at `sample_rate` Hz.
    #[pyo3(signature = (input, amplitude, plane = "horizontal".to_string(), step = 1.0, start = 5.0, duration = 300.0,
        sample_rate = 20.0, dof = None, bits = 7, switch = None))]
    #[allow(clippy::too_many_arguments)]
    fn trial(
        &self,
        py: Python<'_>,
        input: String,
        amplitude: f64,
        plane: String,
        step: f64,
        start: f64,
        duration: f64,
        sample_rate: f64,
        dof: Option<u8>,
        bits: u32,
        switch: Option<f64>,
    ) -> PyResult<Outcome> {
        let simulator = self.simulator.clone();
        detached(py, move || {
            let input = TrialInput::from_key(&input)
                .ok_or_else(|| Failure::parameter("input", &input, "one of 3211, prbs, zigzag"))?;
            let plane = plane_of(&plane)?;
            let defaults = TrialSpec::new(input, plane, amplitude);
            let dof = match dof {
                None => defaults.dof,
                Some(3) => Dof::Three,
                Some(6) => Dof::Six,
                Some(n) => return Err(Failure::parameter("dof", &n.to_string(), "3 or 6")),
            };
            let spec = TrialSpec {
                step_s: step,
                start_s: start,
                duration_s: duration,
                sample_rate_hz: sample_rate,
                dof,
                prbs_bits: bits,
                switch_deg: switch,
                ..defaults
            };
            let limit = simulator.vehicle().limits.max_rudder_deg;
            let maneuver = spec
                .maneuver(simulator.model(), VehicleChoice::default(), limit)
                .map_err(|e| match e {
                    TrialError::Setting { field, value, reason } => {
                        let keyword = match field {
                            "amplitude_deg" => "amplitude",
                            "step_s" => "step",
                            "start_s" => "start",
                            "duration_s" => "duration",
                            "sample_rate_hz" => "sample_rate",
                            "prbs_bits" => "bits",
                            "switch_deg" => "switch",
                            other => other,
                        };
                        Failure::parameter(keyword, &value.to_string(), &reason)
                    }
                    e @ TrialError::Trim(_) => Failure::new("DorsalError", chain(&e), None),
                })?;
            program_outcome(&simulator, &maneuver, None)
        })
    }

    /// Which input decides study `maneuver` (`turn`, `zigzag`, `stability`) at `rudder` (deg), bare and with the
    /// fin, by central differences of `step` (%): `dorsal sensitivity --json`.
    #[pyo3(signature = (maneuver = "turn".to_string(), rudder = 10.0, step = 1.0))]
    fn sensitivity<'py>(
        &self,
        py: Python<'py>,
        maneuver: String,
        rudder: f64,
        step: f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let vehicle = self.simulator.vehicle().clone();
        let report = detached(py, move || {
            if !(step > 0.0 && step <= MAX_STEP_PCT) {
                return Err(Failure::parameter(
                    "step",
                    &step.to_string(),
                    &format!("allowed (0, {MAX_STEP_PCT}] %"),
                ));
            }
            let (bare, with_fin) = study_vehicles(&vehicle);
            let measured = Measured::checked(&maneuver, rudder, &bare)
                .map_err(|p| Failure::parameter(p.field, &p.value, &p.reason))?;
            let s = sensitivity(measured, &bare, &with_fin, step / 100.0)
                .map_err(|e| Failure::new("DorsalError", chain(&e), None))?;
            Ok(SensitivityReport::new(&s, step))
        })?;
        result_to_py(py, &report)
    }

    /// Monte Carlo bands of study `maneuver`'s outputs over `samples` paired draws seeded `seed`, drawn from the
    /// vehicle file's `[uncertainty]` table or that of the file `uncertainty`: `dorsal uncertainty --json`.
    #[pyo3(signature = (samples, seed = 1, maneuver = "turn".to_string(), rudder = 10.0, uncertainty = None))]
    fn uncertainty<'py>(
        &self,
        py: Python<'py>,
        samples: i64,
        seed: u64,
        maneuver: String,
        rudder: f64,
        uncertainty: Option<PathBuf>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let vehicle = self.simulator.vehicle().clone();
        let report = detached(py, move || {
            let samples = usize::try_from(samples)
                .ok()
                .filter(|n| (1..=MAX_SAMPLES).contains(n))
                .ok_or_else(|| {
                    Failure::parameter("samples", &samples.to_string(), &format!("allowed 1 to {MAX_SAMPLES}"))
                })?;
            let (bare, with_fin) = study_vehicles(&vehicle);
            let measured = Measured::checked(&maneuver, rudder, &bare)
                .map_err(|p| Failure::parameter(p.field, &p.value, &p.reason))?;
            let spread = match &uncertainty {
                None => vehicle_distributions(&bare).map_err(|e| match e {
                    DistributionsError::NoTable => Failure::parameter(
                        "uncertainty",
                        "",
                        "the vehicle file has no [uncertainty] table: add one or give uncertainty=FILE",
                    ),
                    other => Failure::new("VehicleError", other.to_string(), Some("uncertainty".into())),
                })?,
                Some(path) => {
                    let text = dorsal_outputs::input::read_text("uncertainty", path)
                        .map_err(|e| Failure::new("ParameterError", chain(&e), Some("uncertainty".into())))?;
                    distributions_from_toml(&text, &bare).map_err(|e| {
                        Failure::new(
                            "ParameterError",
                            format!("uncertainty {}: {e}", path.display()),
                            Some("uncertainty".into()),
                        )
                    })?
                }
            };
            let u = monte_carlo(measured, &bare, &with_fin, &spread, samples, seed)
                .map_err(|e| Failure::new("DorsalError", chain(&e), None))?;
            Ok(UncertaintyReport::new(&u, &spread))
        })?;
        result_to_py(py, &report)
    }
}

/// What a maneuver made: its metrics (the CLI's `--json`) and every run behind them, the primary first.
#[pyclass(module = "dorsal._dorsal", frozen)]
struct Outcome {
    metrics: serde_json::Value,
    runs: Vec<LabelledRun>,
}

#[pymethods]
impl Outcome {
    /// The metrics as Python objects: exactly what `dorsal … --json` prints, parsed.
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.metrics)
    }

    /// Every run, the primary first.
    fn runs(&self) -> Vec<RunHandle> {
        self.runs
            .iter()
            .map(|r| RunHandle {
                label: r.label.clone(),
                run: r.run.clone(),
            })
            .collect()
    }

    /// Writes the rerun recording of every run as the CLI's `--rrd PATH` does (atomically); a build without the
    /// `rrd` feature (the default `pip install ./python`, which compiles no recording stack) says how to get one.
    fn save_rrd(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let runs = self.runs.clone();
        detached(py, move || save_recording(&path, &runs))
    }

    /// Writes the MCAP log with ROS 2 messages of every run as the CLI's `--mcap PATH` does (atomically); a build
    /// without the `rrd` feature says how to get one.
    fn save_mcap(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let runs = self.runs.clone();
        detached(py, move || save_mcap_log(&path, &runs))
    }
}

/// Writes the MCAP log of `runs` to `path`, atomically.
#[cfg(feature = "rrd")]
fn save_mcap_log(path: &Path, runs: &[LabelledRun]) -> Result<(), Failure> {
    let out = dorsal_outputs::output::AtomicOutput::reserve(path, "path")
        .map_err(|e| Failure::new("DorsalError", e.to_string(), Some("path".into())))?;
    dorsal_outputs::mcap::save_runs(out, runs, None)
        .map_err(|e| Failure::new("DorsalError", chain(&e), Some("path".into())))
}

/// Without the recording stack: nothing is written, and the error says how to build one.
#[cfg(not(feature = "rrd"))]
fn save_mcap_log(_path: &Path, _runs: &[LabelledRun]) -> Result<(), Failure> {
    Err(Failure::new(
        "DorsalError",
        "save_mcap: this build of dorsal has no recording support (MCAP); install it with \
         pip install ./python --config-settings=build-args=\"--features rrd\"",
        Some("path".into()),
    ))
}

/// Writes the recording of `runs` to `path`, atomically.
#[cfg(feature = "rrd")]
fn save_recording(path: &Path, runs: &[LabelledRun]) -> Result<(), Failure> {
    let out = dorsal_outputs::output::AtomicOutput::reserve(path, "path")
        .map_err(|e| Failure::new("DorsalError", e.to_string(), Some("path".into())))?;
    dorsal_outputs::record::file::save_runs(out, runs)
        .map_err(|e| Failure::new("DorsalError", chain(&e), Some("path".into())))
}

/// Without the recording stack: nothing is written, and the error says how to build one.
#[cfg(not(feature = "rrd"))]
fn save_recording(_path: &Path, _runs: &[LabelledRun]) -> Result<(), Failure> {
    Err(Failure::new(
        "DorsalError",
        "save_rrd: this build of dorsal has no recording support (rerun); install it with \
         pip install ./python --config-settings=build-args=\"--features rrd\"",
        Some("path".into()),
    ))
}

/// One run, kept as the engine left it.
#[pyclass(module = "dorsal._dorsal", frozen)]
struct RunHandle {
    label: String,
    run: dorsal_core::Run,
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

    /// The time history: a dict of float64 arrays keyed by the CSV's column names, at full precision (an absent
    /// setpoint is NaN), computed off the GIL.
    fn table<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let run = self.run.clone();
        let (names, rows, values) = py.detach(move || run.table().into_parts());
        // One 2-D array over the table's buffer (no copy); each column a view of its row.
        let columns = numpy::ndarray::Array2::from_shape_vec((names.len(), rows), values)
            .map_err(|e| Failure::new("DorsalError", format!("internal error: {e}"), None).into_py(py))?
            .into_pyarray(py);
        let dict = PyDict::new(py);
        for (k, name) in names.into_iter().enumerate() {
            dict.set_item(name, columns.get_item(k)?)?;
        }
        Ok(dict)
    }

    /// Writes the time history as the CLI's `--csv PATH` does (atomically, the same bytes).
    fn save_csv(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let run = self.run.clone();
        detached(py, move || {
            let fail = |e: &dyn std::error::Error| Failure::new("DorsalError", chain(e), Some("path".into()));
            let mut out = dorsal_outputs::output::AtomicOutput::reserve(&path, "path").map_err(|e| fail(&e))?;
            dorsal_core::engine::history::write_run_csv(run.models(), run.result(), &mut |chunk: &str| {
                out.append(chunk.as_bytes())
            })
            .map_err(|e| fail(&e))?;
            out.commit().map_err(|e| fail(&e))
        })
    }
}

/// Runs a maneuver file (or a scenario's maneuver) of `text`, its relative vehicle path read from beside `file`:
/// the summary of `dorsal run --json` and the runs.
fn run_maneuver_text(text: &str, file: &Path) -> Result<Outcome, Failure> {
    let (maneuver, _) = parse_maneuver_file(text).map_err(|e| match e {
        ManeuverFileError::Program(p) => Failure::program(&p),
        other => Failure::new("ManeuverError", other.to_string(), None),
    })?;
    let vehicle = dorsal_outputs::input::maneuver_vehicle(&maneuver, file).map_err(|e| match &e {
        InputFileError::Choice(dorsal_core::engine::program::ChoiceError::OutOfRange { field, .. }) => {
            Failure::new("ManeuverError", chain(&e), Some(format!("vehicle.{field}")))
        }
        _ => Failure::input(&e),
    })?;
    let standard = Standard::of_maneuver(&maneuver).map_err(|p| Failure::program(&p))?;
    if let Some(s) = &standard {
        s.check(&vehicle).map_err(|e| {
            let field = format!("standard.{}", e.field);
            Failure::new(
                "ManeuverError",
                format!("maneuver field `{field}` {}: {}", e.value, e.reason),
                Some(field),
            )
        })?;
    }
    let simulator = dorsal_core::Simulator::new(vehicle).map_err(|e| Failure::vehicle(&e))?;
    program_outcome(&simulator, &maneuver, standard.as_ref())
}

/// Runs a maneuver file's program (of the standard maneuver `standard`, if it is one) on `simulator`: the summary
/// of `dorsal run --json` and the runs.
fn program_outcome(
    simulator: &dorsal_core::Simulator,
    maneuver: &dorsal_core::Maneuver,
    standard: Option<&Standard>,
) -> Result<Outcome, Failure> {
    let program = ProgramRun::of(simulator, maneuver, standard).map_err(|e| match &e {
        StandardError::Run(r) => Failure::run(r, &|_| None),
        StandardError::Parameter(p) => {
            Failure::new("ManeuverError", p.to_string(), Some(format!("standard.{}", p.field)))
        }
        StandardError::Vehicle(v) => Failure::vehicle(v),
    })?;
    let metrics = serde_json::to_value(program.summary())
        .map_err(|e| Failure::new("DorsalError", format!("internal error: {e}"), None))?;
    Ok(Outcome {
        metrics,
        runs: program.runs(),
    })
}

/// A sea state `KEY=VALUE,…` (docs/waves.md), or the ParameterError naming `waves`.
fn sea_state(text: &str) -> Result<dorsal_core::waves::SeaState, Failure> {
    dorsal_core::waves::SeaState::parse(text)
        .map_err(|reason| Failure::parameter("waves", &format!("{text:?}"), &reason))
}

/// Checks a sea state `KEY=VALUE,…` (docs/waves.md): a ParameterError naming `waves` if it cannot be.
#[pyfunction]
fn check_waves(py: Python<'_>, text: &str) -> PyResult<()> {
    sea_state(text).map(|_| ()).map_err(|f| f.into_py(py))
}

/// Runs the maneuver file at `path` (`dorsal run PATH --json`).
#[pyfunction]
fn run_file(py: Python<'_>, path: PathBuf) -> PyResult<Outcome> {
    detached(py, move || {
        let text = dorsal_outputs::input::read_text("maneuver", &path)
            .map_err(|e| Failure::new("ManeuverError", chain(&e), Some("maneuver".into())))?;
        run_maneuver_text(&text, &path)
    })
}

/// Runs a maneuver given as TOML text (`text`) or as a dict of its tables (`table`), a relative vehicle path read
/// from `base_dir`.
#[pyfunction]
#[pyo3(signature = (base_dir, text = None, table = None))]
fn run_maneuver(
    py: Python<'_>,
    base_dir: PathBuf,
    text: Option<String>,
    table: Option<&Bound<'_, PyDict>>,
) -> PyResult<Outcome> {
    let text = match (text, table) {
        (Some(t), _) => t,
        (None, Some(table)) => {
            let value = toml_of(table.as_any(), "").map_err(|f| f.into_py(py))?;
            toml::to_string(&value).map_err(|e| {
                Failure::new(
                    "ManeuverError",
                    format!("the maneuver dict: {e}"),
                    Some("maneuver".into()),
                )
                .into_py(py)
            })?
        }
        (None, None) => {
            return Err(Failure::new("ParameterError", "maneuver: nothing given", Some("maneuver".into())).into_py(py))
        }
    };
    detached(py, move || run_maneuver_text(&text, &base_dir.join("(maneuver)")))
}

/// A sweep's refusal under the keywords of `dorsal.sweep` ([`keyword_of_field`]).
fn sweep_failure(e: SweepInputError, standard: &Standard) -> Failure {
    let keyword_of = |field: &str| match field {
        "sample_rate_hz" => Some("sample_rate"),
        f => standard.keyword_of(f),
    };
    let length = keyword_of_field(&standard.swept().join(" + "));
    match e {
        SweepInputError::Parameter(p) => Failure::parameter(&keyword_of_field(p.field), &p.value, &p.reason),
        SweepInputError::NotSwept { field, maneuver } => {
            let keyword = keyword_of_field(field);
            Failure::new(
                "ParameterError",
                format!("{keyword}: a range of a parameter that the maneuver {maneuver} does not have"),
                Some(keyword),
            )
        }
        SweepInputError::Current(reason) => {
            Failure::new("ParameterError", format!("current {reason}"), Some("current".into()))
        }
        SweepInputError::Override(e) => Failure::fin(&e),
        SweepInputError::Vehicle(e) => Failure::vehicle(&e),
        SweepInputError::Model(e) => Failure::new("VehicleError", e.to_string(), Some("vehicle".into())),
        SweepInputError::Program(e) => Failure::run(&RunError::Program(e), &keyword_of),
        SweepInputError::Probe(e) => Failure::run(&e, &keyword_of),
        e @ SweepInputError::RunTooLarge { .. } => Failure::new(
            "ParameterError",
            format!("{length} × sample_rate: {e}; lower sample_rate (the metrics do not depend on it)"),
            Some("sample_rate".into()),
        ),
        e @ (SweepInputError::TooManyRuns { .. }
        | SweepInputError::Shard { .. }
        | SweepInputError::TooMuchSimulatedTime(_)
        | SweepInputError::TooManySamples(_)) => Failure::new("ParameterError", e.to_string(), None),
    }
}

/// The sweep of `keywords` ([`SweepKeywords`]) on `vehicle`, its maneuver's parameter axes checked
/// ([`parameter_axes`]): its base vehicle (the fin retracted where `no_dorsal` is given), the swept maneuver and
/// the axes.
fn sweep_request(
    vehicle: &dorsal_core::Vehicle,
    kw: Keywords,
) -> Result<(dorsal_core::Vehicle, Standard, SweepAxes), Failure> {
    let request = SweepKeywords::take(kw).map_err(|e| Failure::keywords(&e))?;
    let mut base = vehicle.clone();
    if request.no_dorsal {
        base.dorsal_fin.deployed = false;
    }
    let (standard, mut axes) = (request.standard, request.axes);
    axes.parameters = parameter_axes(&standard, &base, std::mem::take(&mut axes.parameters))
        .map_err(|e| sweep_failure(e, &standard))?;
    Ok((base, standard, axes))
}

/// The number of points of the sweep of `keywords` on `vehicle` (its axes checked, nothing run).
#[pyfunction]
fn sweep_count(py: Python<'_>, vehicle: &Vehicle, keywords: &Bound<'_, PyDict>) -> PyResult<usize> {
    let kw = keywords_of(keywords).map_err(|f| f.into_py(py))?;
    let vehicle = vehicle.vehicle.clone();
    detached(py, move || {
        let (base, standard, axes) = sweep_request(&vehicle, kw)?;
        ManeuverSweep::points(&base, &axes)
            .map(|points| points.len())
            .map_err(|e| sweep_failure(e, &standard))
    })
}

/// Runs the sweep of `keywords` on `vehicle` (only the points `start` to `end` where given, 0-based, `end`
/// excluded; their rows are the whole sweep's), on all cores with the GIL released: its columns as a dict of
/// arrays at full precision (float64, NaN where a run did not reach a metric; bool for a yes/no column).
#[pyfunction]
#[pyo3(signature = (vehicle, keywords, points = None))]
fn sweep<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    keywords: &Bound<'_, PyDict>,
    points: Option<(usize, usize)>,
) -> PyResult<Bound<'py, PyDict>> {
    let kw = keywords_of(keywords).map_err(|f| f.into_py(py))?;
    let vehicle = vehicle.vehicle.clone();
    let (columns, rows) = detached(py, move || {
        let (base, standard, axes) = sweep_request(&vehicle, kw)?;
        let refused = |e| sweep_failure(e, &standard);
        let shard = points.map(|(start, end)| start..end);
        let sweep = ManeuverSweep::plan(base, standard.clone(), axes, shard).map_err(refused)?;
        let (_, names) = sweep.estimate().map_err(refused)?;
        let mut rows = Vec::with_capacity(sweep.planned().len());
        sweep
            .run(&|_, _, _, _| {}, &mut |chunk| {
                rows.extend(chunk);
                Ok(())
            })
            .map_err(|e| match e {
                SweepError::Vehicle(v) => Failure::vehicle(&v),
                e => Failure::new("ManeuverError", chain(&e), None),
            })?;
        Ok((sweep.columns(&names), rows))
    })?;
    let dict = PyDict::new(py);
    for (i, name) in columns.iter().enumerate() {
        let cells = rows.iter().map(|r| r.cells[i]);
        let flags: Option<Vec<bool>> = cells
            .clone()
            .map(|c| match c {
                SweepCell::Metric(ScalarValue::Flag(b)) => Some(b),
                _ => None,
            })
            .collect();
        match flags.filter(|f| !f.is_empty()) {
            Some(flags) => dict.set_item(name, flags.into_pyarray(py))?,
            None => {
                let numbers: Vec<f64> = cells
                    .map(|c| match c {
                        SweepCell::Given(v) => v,
                        SweepCell::Metric(m) => m.number().unwrap_or(f64::NAN),
                    })
                    .collect();
                dict.set_item(name, numbers.into_pyarray(py))?;
            }
        }
    }
    Ok(dict)
}

/// Columns of [`Stepper`]'s state rows (SI, angles in rad): what a controller observes.
const STATE_COLUMNS: [&str; ROW] = [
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
    "track_north_m_s",
    "track_east_m_s",
];

/// The length of a state row.
const ROW: usize = 19;

/// The state row of `run` at the time reached: its sample and its velocity over ground (north, east).
fn state_row(run: &dorsal_core::ControlledRun) -> [f64; ROW] {
    let s = run.sample();
    let track = run.track_ned_m_s(&s);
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
        track.x,
        track.y,
    ]
}

/// What a step returns: the state rows, whether each vehicle's run has ended (by itself, or stopped by an error),
/// and each one's error (None if it went on).
type Stepped<'py> = (
    Bound<'py, numpy::PyArray2<f64>>,
    Bound<'py, numpy::PyArray1<bool>>,
    Vec<Option<String>>,
);

/// N vehicles driven step by step (the Gymnasium environments' engine): each a [`dorsal_core::ControlledRun`] of one
/// vehicle, stepped together in parallel with the GIL released.
#[pyclass(module = "dorsal._dorsal")]
struct Stepper {
    simulator: dorsal_core::Simulator,
    dof: dorsal_core::Dof,
    sample_rate_hz: f64,
    runs: Vec<Option<dorsal_core::ControlledRun>>,
}

#[pymethods]
impl Stepper {
    /// `count` vehicles of `simulator`'s vehicle in `dof` 3 or 6, sampled at `sample_rate_hz`.
    #[new]
    fn new(py: Python<'_>, simulator: &Simulator, count: usize, dof: u8, sample_rate_hz: f64) -> PyResult<Self> {
        let dof = match dof {
            3 => dorsal_core::Dof::Three,
            6 => dorsal_core::Dof::Six,
            other => return Err(Failure::parameter("dof", &other.to_string(), "expected 3 or 6").into_py(py)),
        };
        Ok(Self {
            simulator: simulator.simulator.clone(),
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
    #[pyo3(signature = (
        index, heading_deg, depth_m = None, current = None, heading_hold = false, depth_hold = false, waves = None
    ))]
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
        waves: Option<String>,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        if index >= self.runs.len() {
            let reason = format!("{} vehicles", self.runs.len());
            return Err(Failure::parameter("index", &index.to_string(), &reason).into_py(py));
        }
        let mut m = dorsal_core::Maneuver::new(
            "driven".into(),
            dorsal_core::VehicleChoice::default(),
            self.dof,
            1.0,
            self.sample_rate_hz,
            Vec::new(),
        );
        m.initial.heading_deg = heading_deg;
        m.initial.depth_m = depth_m;
        m.current = current.map(|(speed, direction)| dorsal_core::Current::uniform(speed, direction));
        m.autopilot.heading_hold = Some(heading_hold);
        m.autopilot.depth_hold = Some(depth_hold);
        m.waves = waves.as_deref().map(sea_state).transpose().map_err(|f| f.into_py(py))?;
        let simulator = self.simulator.clone();
        let run = detached(py, move || {
            dorsal_core::ControlledRun::new(&simulator, &m).map_err(|e| Failure::run(&e, &|_| None))
        })?;
        let row = state_row(&run);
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
        use dorsal_core::engine::program::{PlaneCommand, RudderCommand};
        use rayon::prelude::*;
        let commands = commands.as_array().to_owned();
        if commands.nrows() != self.runs.len() || commands.ncols() != 3 {
            let reason = format!(
                "expected {} rows of (rudder, stern plane, dorsal) deg, got {:?}",
                self.runs.len(),
                commands.shape()
            );
            return Err(Failure::parameter("commands", "", &reason).into_py(py));
        }
        let runs = &mut self.runs;
        let outcomes: Vec<Result<[f64; ROW], String>> = py.detach(|| {
            runs.par_iter_mut()
                .enumerate()
                .map(|(i, run)| {
                    let run = run.as_mut().ok_or_else(|| format!("vehicle {i}: reset it first"))?;
                    let given = |c: f64| (!c.is_nan()).then_some(c);
                    let row = commands.row(i);
                    let step = dorsal_core::Step {
                        rudder: given(row[0]).map(RudderCommand::AngleDeg),
                        plane: given(row[1]).map(PlaneCommand::AngleDeg),
                        dorsal_angle_deg: given(row[2]),
                        ..Default::default()
                    };
                    run.step(step, dt_s).map(|_| state_row(run)).map_err(|e| chain(&e))
                })
                .collect()
        });
        let mut rows = Vec::with_capacity(outcomes.len() * ROW);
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
                    let last = self.runs[i].as_ref().map_or([f64::NAN; ROW], state_row);
                    rows.extend(last);
                    ended.push(true);
                    errors.push(Some(e));
                }
            }
        }
        let array = numpy::PyArray1::from_vec(py, rows).reshape([self.runs.len(), ROW])?;
        Ok((array, ended.into_pyarray(py), errors))
    }

    /// Whether vehicle `index` has ended by itself (broached, hit the seabed): its ending's key, else None.
    fn ended_by(&self, index: usize) -> Option<&'static str> {
        self.runs
            .get(index)?
            .as_ref()?
            .ended_by()
            .map(dorsal_core::EndedBy::key)
    }
}

/// The numbers of a range text `START:STOP:STEP`, a list `a,b,c` or one number; an error names `name`.
#[pyfunction]
fn parse_range(py: Python<'_>, name: String, text: String) -> PyResult<Vec<f64>> {
    dorsal_core::studies::sweep::parse_range(&text)
        .map_err(|reason| Failure::parameter(&name, &text, &reason).into_py(py))
}

/// Every maneuver's parameters (the keywords a reason may name).
fn all_parameters() -> Vec<Parameter> {
    Standard::KEYS
        .iter()
        .flat_map(|key| Standard::default_of(key).expect("a key of the catalogue").parameters())
        .copied()
        .collect()
}

/// One maneuver of the catalogue as the package builds its function from it.
#[derive(serde::Serialize)]
struct CatalogueEntry {
    /// Its key (`depth-change`).
    key: &'static str,
    /// What it is, in one sentence.
    description: &'static str,
    /// Its parameters (keyword, field, kind, value name, help, presence, positional).
    parameters: &'static [Parameter],
    /// Its default parameters, by field.
    defaults: serde_json::Value,
}

/// The catalogue's maneuvers, in order: each key, description, parameters and defaults, from which the package
/// builds its maneuver functions and the simulator's methods.
#[pyfunction]
fn maneuvers(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    let entries: Vec<CatalogueEntry> = Standard::KEYS
        .iter()
        .map(|key| {
            let standard = Standard::default_of(key).expect("a key of the catalogue");
            CatalogueEntry {
                key,
                description: standard.description(),
                parameters: standard.parameters(),
                defaults: serde_json::to_value(&standard).expect("parameters serialise"),
            }
        })
        .collect();
    result_to_py(py, &entries)
}

/// The towing tank's tests, the catalogue `dorsal tank TEST` takes: key, description, whether it is a PMM test and
/// whether it is in the vertical plane.
#[pyfunction]
fn tank_tests(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    #[derive(serde::Serialize)]
    struct Entry {
        key: &'static str,
        description: &'static str,
        dynamic: bool,
        vertical: bool,
    }
    let entries: Vec<Entry> = TankTest::ALL
        .iter()
        .map(|t| Entry {
            key: t.key(),
            description: t.description(),
            dynamic: t.is_dynamic(),
            vertical: t.is_vertical(),
        })
        .collect();
    result_to_py(py, &entries)
}

/// `horizontal` or `vertical`.
fn plane_of(plane: &str) -> Result<Plane, Failure> {
    match plane {
        "horizontal" => Ok(Plane::Horizontal),
        "vertical" => Ok(Plane::Vertical),
        other => Err(Failure::parameter("plane", other, "horizontal or vertical")),
    }
}

/// A trial's record as Python gives it: a CSV file's path, or the columns' names and values.
enum RecordSource {
    /// A CSV file.
    File(PathBuf),
    /// Named columns.
    Columns(Vec<String>, Vec<Vec<f64>>),
}

impl RecordSource {
    /// From a path, or a pair (names, values).
    fn of(value: &Bound<'_, PyAny>, keyword: &str) -> Result<Self, Failure> {
        if let Ok(path) = value.extract::<PathBuf>() {
            return Ok(Self::File(path));
        }
        value
            .extract::<(Vec<String>, Vec<Vec<f64>>)>()
            .map(|(names, values)| Self::Columns(names, values))
            .map_err(|_| {
                Failure::parameter(
                    keyword,
                    "",
                    "expected a CSV file's path, a Run, or columns by name (a dict)",
                )
            })
    }

    /// The record of the channels `spec` uses, mapped by `columns`.
    fn read(&self, keyword: &str, columns: &ColumnMap, spec: &IdentSpec) -> Result<Record, Failure> {
        let fail = |e: &dyn std::error::Error| {
            Failure::new(
                "ParameterError",
                format!("{keyword}: {}", chain(e)),
                Some(keyword.into()),
            )
        };
        let (needed, optional) = (spec.needed_channels(), spec.optional_channels());
        match self {
            Self::File(path) => {
                let text = dorsal_outputs::input::read_record(keyword, path).map_err(|e| fail(&e))?;
                Record::from_csv(&text, columns, &needed, &optional).map_err(|e| fail(&e))
            }
            Self::Columns(names, values) => {
                let names: Vec<&str> = names.iter().map(String::as_str).collect();
                let values: Vec<&[f64]> = values.iter().map(Vec::as_slice).collect();
                Record::from_named_columns(&names, &values, columns, &needed, &optional).map_err(|e| fail(&e))
            }
        }
    }
}

/// Identifies `model` from a trial's `record` (`dorsal identify FILE --json`): a CSV file's path or (names, values)
/// of its columns, mapped by `columns` (`KEY=COLUMN[:deg|rad]`), scored on the record `validate`.
#[pyfunction]
#[pyo3(signature = (record, model, plane = "horizontal".to_string(), columns = Vec::new(), bootstrap = 200,
    seed = 1, confidence = 0.95, smoothing = 0.5, noise = None, noise_seed = 1, validate = None))]
#[allow(clippy::too_many_arguments)]
fn identify<'py>(
    py: Python<'py>,
    record: &Bound<'py, PyAny>,
    model: String,
    plane: String,
    columns: Vec<String>,
    bootstrap: i64,
    seed: u64,
    confidence: f64,
    smoothing: f64,
    noise: Option<f64>,
    noise_seed: u64,
    validate: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let source = RecordSource::of(record, "record").map_err(|f| f.into_py(py))?;
    let second = validate
        .map(|v| RecordSource::of(v, "validate"))
        .transpose()
        .map_err(|f| f.into_py(py))?;
    let identification = detached(py, move || {
        let model = ModelKind::from_key(&model)
            .ok_or_else(|| Failure::parameter("model", &model, "one of nomoto1, nomoto2, linear"))?;
        let replicates = usize::try_from(bootstrap)
            .map_err(|_| Failure::parameter("bootstrap", &bootstrap.to_string(), "a count of at least 0"))?;
        if let Some(n) = noise.filter(|n| !(0.0..=1.0).contains(n)) {
            return Err(Failure::parameter("noise", &n.to_string(), "a fraction in [0, 1]"));
        }
        let spec = IdentSpec {
            replicates,
            seed,
            confidence,
            smoothing_s: smoothing,
            ..IdentSpec::new(model, plane_of(&plane)?)
        };
        let mut map = ColumnMap::default();
        for mapping in &columns {
            map.set(mapping)
                .map_err(|e| Failure::new("ParameterError", e.to_string(), Some("columns".into())))?;
        }
        let noisy = |r: Record, seed: u64| match noise {
            Some(f) if f > 0.0 => r.with_noise(f, seed),
            _ => r,
        };
        let record = noisy(source.read("record", &map, &spec)?, noise_seed);
        let explain = |e: IdentError, keyword: &str| match e {
            IdentError::Setting { field, value, reason } => {
                let keyword = match field {
                    "replicates" => "bootstrap",
                    "smoothing_s" => "smoothing",
                    other => other,
                };
                Failure::parameter(keyword, &value, &reason)
            }
            e => Failure::new("ParameterError", format!("{keyword}: {e}"), Some(keyword.into())),
        };
        let mut identification = ident::identify(&record, &spec).map_err(|e| explain(e, "record"))?;
        if let Some(second) = &second {
            let record = noisy(second.read("validate", &map, &spec)?, noise_seed.wrapping_add(1));
            identification
                .validate(&record, &spec)
                .map_err(|e| explain(e, "validate"))?;
        }
        Ok(identification)
    })?;
    result_to_py(py, &identification)
}

/// The extension module./// The extension module.
#[pymodule]
fn _dorsal(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // Whether `save_rrd` can write a recording (the `rrd` feature).
    m.add("HAS_RRD", cfg!(feature = "rrd"))?;
    m.add_class::<Vehicle>()?;
    m.add_class::<Simulator>()?;
    m.add_class::<Outcome>()?;
    m.add_class::<RunHandle>()?;
    m.add_class::<Stepper>()?;
    m.add_function(wrap_pyfunction!(run_file, m)?)?;
    m.add_function(wrap_pyfunction!(check_waves, m)?)?;
    m.add_function(wrap_pyfunction!(run_maneuver, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_count, m)?)?;
    m.add_function(wrap_pyfunction!(maneuvers, m)?)?;
    m.add_function(wrap_pyfunction!(parse_range, m)?)?;
    m.add_function(wrap_pyfunction!(identify, m)?)?;
    m.add_function(wrap_pyfunction!(tank_tests, m)?)?;
    Ok(())
}
