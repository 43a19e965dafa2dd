//! Which model input decides a result (reference `maneuvering-tests.md` §7): the elasticity
//! e = (∂y/∂p)·(p/y) of a study's outputs to every vehicle-file number and every overridable derived coefficient,
//! by central differences of ±step, for the bare vehicle and with the fin, and the sensitivity of the fin's gain.

use rayon::prelude::*;

use crate::analysis::stability::HorizontalStability;
use crate::analysis::trim::TrimError;
use crate::engine::program::VehicleChoice;
use crate::engine::RunError;
use crate::maneuvers::{ParameterError, Scalar, Standard};
use crate::model::inputs::{self, InputError, NamedInput};
use crate::model::motion::{Model, ModelError};
use crate::model::vehicle::Vehicle;
use crate::simulator::Simulator;

/// The smallest rudder angle a study measures (deg): a rudder under it barely turns the vehicle (the yaw rate of
/// 1e-4° is 4e-7 rad/s), so the radius, the times to 90° and the overshoots it measures are not defined.
pub const MIN_STUDY_RUDDER_DEG: f64 = 0.1;
/// Why a study's output could not be measured.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// A perturbed input could not be set (out of range, unknown).
    #[error(transparent)]
    Input(#[from] InputError),
    /// The run failed.
    #[error(transparent)]
    Run(#[from] RunError),
    /// No straight-run trim exists.
    #[error(transparent)]
    Trim(#[from] TrimError),
    /// The run ended before it reached an output (a zig-zag before its second overshoot).
    #[error("the run ended before its {output}")]
    NotReached {
        /// The output's key.
        output: &'static str,
    },
    /// The vehicle has no model (a singular mass matrix).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// An `[uncertainty]` entry names no input of the vehicle.
    #[error("uncertainty.{0}: unknown input")]
    UnknownInput(String),
    /// Every Monte Carlo sample failed.
    #[error("no sample could be evaluated: the spreads draw values out of range")]
    NoSample,
    /// One configuration's nominal outputs failed.
    #[error("{configuration}: {source}")]
    Nominal {
        /// `the bare vehicle` or `the vehicle with its fin`.
        configuration: &'static str,
        /// Why.
        source: Box<StudyError>,
    },
}

impl StudyError {
    /// The error of a configuration's nominal outputs.
    pub fn nominal(configuration: &'static str) -> impl Fn(StudyError) -> StudyError {
        move |e| StudyError::Nominal {
            configuration,
            source: Box::new(e),
        }
    }
}

/// The result whose sensitivity is measured.
#[derive(Debug, Clone, PartialEq)]
pub enum Measured {
    /// A standard maneuver's study outputs ([`crate::maneuvers::Studied::STUDIED`]: a turn's steady yaw
    /// rate, radius, drift and surge; a zig-zag δ/δ's first and second overshoots).
    Maneuver(Standard),
    /// The straight run's linear stability: the slow sway–yaw eigenvalue and the criterion C.
    Stability,
}

/// The largest relative step of a sensitivity study (%).
pub const MAX_STEP_PCT: f64 = 20.0;

/// The two configurations a study compares: the vehicle with its fin retracted and with it erected.
pub fn study_vehicles(vehicle: &Vehicle) -> (Vehicle, Vehicle) {
    let mut with_fin = vehicle.clone();
    with_fin.dorsal_fin.deployed = true;
    let bare = with_fin.without_fins();
    (bare, with_fin)
}

impl Measured {
    /// The study `key` (a studied maneuver, or `stability`) at `rudder_deg`, the rudder (parameter `rudder`)
    /// checked against the vehicle and not 0 where a maneuver is measured.
    pub fn checked(key: &str, rudder_deg: f64, vehicle: &Vehicle) -> Result<Self, ParameterError> {
        if key == "stability" {
            return Ok(Measured::Stability);
        }
        let Some(measured) = Measured::maneuver(key, rudder_deg) else {
            let studied = Standard::studied_keys().join(", ");
            return Err(ParameterError::new(
                "maneuver",
                format!("{key:?}"),
                format!("not a study; one of {studied}, stability"),
            ));
        };
        crate::maneuvers::turn::check_rudder("rudder", rudder_deg, vehicle)?;
        if rudder_deg == 0.0 {
            return Err(ParameterError::new(
                "rudder",
                "0",
                format!("a {key} study needs a rudder angle"),
            ));
        }
        if rudder_deg.abs() < MIN_STUDY_RUDDER_DEG {
            return Err(ParameterError::new(
                "rudder",
                crate::model::vehicle::short_number(rudder_deg),
                format!(
                    "a {key} study needs a rudder of at least {MIN_STUDY_RUDDER_DEG}° either way (a smaller one \
                     barely turns the vehicle: the metrics it measures are not defined)"
                ),
            ));
        }
        Ok(measured)
    }

    /// The catalogue's maneuver `key` as a study measures it at `rudder_deg` (3-DOF, thinly sampled); `None` for
    /// a maneuver that is not studied.
    pub fn maneuver(key: &str, rudder_deg: f64) -> Option<Self> {
        Standard::studied_at(key, rudder_deg).map(Self::Maneuver)
    }

    /// The output names (JSON keys), in the order [`Measured::evaluate`] returns them.
    pub fn outputs(&self) -> Vec<&'static str> {
        match self {
            Measured::Maneuver(standard) => standard.studied().iter().map(|(key, _)| *key).collect(),
            Measured::Stability => vec!["slow_eigenvalue_per_s", "criterion"],
        }
    }

    /// The nominal outputs for the bare vehicle and the one with its fin (an error names the configuration).
    pub fn nominal(&self, bare: &Vehicle, with_fin: &Vehicle) -> Result<[Vec<f64>; 2], StudyError> {
        Ok([
            self.evaluate(bare).map_err(StudyError::nominal("the bare vehicle"))?,
            self.evaluate(with_fin)
                .map_err(StudyError::nominal("the vehicle with its fin"))?,
        ])
    }

    /// The outputs for one vehicle, or why they do not exist.
    pub fn evaluate(&self, vehicle: &Vehicle) -> Result<Vec<f64>, StudyError> {
        let model = Model::new(vehicle)?;
        match self {
            Measured::Maneuver(standard) => {
                let run = Simulator::of_model(model).run(&standard.maneuver(VehicleChoice::default()))?;
                let scalars = standard.scalars(run.result());
                standard
                    .studied()
                    .iter()
                    .map(|&(output, scalar)| {
                        scalars
                            .iter()
                            .find(|s| s.name == scalar)
                            .and_then(Scalar::value)
                            .ok_or(StudyError::NotReached { output })
                    })
                    .collect()
            }
            Measured::Stability => {
                let s = HorizontalStability::of_straight_run(&model)?;
                Ok(vec![s.eigenvalues[0].re, s.criterion])
            }
        }
    }
}

/// The sensitivity of every output to one input, in one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Elasticities {
    /// e = (y₊ − y₋)/(2·step·y₀) per output.
    pub central: Vec<f64>,
    /// The one-sided elasticities (y₊ − y₀)/(step·y₀) and (y₀ − y₋)/(step·y₀): they agree to first order.
    pub one_sided: [Vec<f64>; 2],
    /// The outputs at −step and +step.
    pub perturbed: [Vec<f64>; 2],
}

/// One input's row of the study.
#[derive(Debug, Clone, PartialEq)]
pub struct InputSensitivity {
    /// The input.
    pub input: NamedInput,
    /// For the bare vehicle, or why not (a perturbed value out of range, no trim, …).
    pub bare: Result<Elasticities, StudyError>,
    /// With the fin.
    pub with_fin: Result<Elasticities, StudyError>,
}

impl InputSensitivity {
    /// The change of the fin's gain (y_fin/y_bare − 1, in percentage points) per 1 % change of the input.
    pub fn gain_sensitivity_pp(&self, step: f64) -> Option<Vec<f64>> {
        let (bare, fin) = (self.bare.as_ref().ok()?, self.with_fin.as_ref().ok()?);
        Some(
            (0..bare.central.len())
                .map(|i| {
                    let gain = |k: usize| 100.0 * (fin.perturbed[k][i] / bare.perturbed[k][i] - 1.0);
                    (gain(1) - gain(0)) / (2.0 * step * 100.0)
                })
                .collect(),
        )
    }

    /// The largest |elasticity| over the outputs of both configurations (the sort key).
    pub fn largest(&self) -> f64 {
        [&self.bare, &self.with_fin]
            .into_iter()
            .filter_map(|r| r.as_ref().ok())
            .flat_map(|e| e.central.iter())
            .fold(0.0, |m: f64, e| m.max(e.abs()))
    }
}

/// The whole study.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    /// What was measured.
    pub measured: Measured,
    /// The relative step (e.g. 0.01 for ±1 %).
    pub step: f64,
    /// The nominal outputs, bare and with the fin.
    pub nominal: [Vec<f64>; 2],
    /// One row per input with a nonzero nominal value, the most influential first.
    pub inputs: Vec<InputSensitivity>,
    /// The inputs whose nominal value is 0 (a relative step does not move them).
    pub skipped_zero: Vec<String>,
}

/// Measures the sensitivity of `measured` to every input of `bare` and of `with_fin` (the same vehicle with its fin
/// erected), each perturbed by ±`step` (relative).
pub fn sensitivity(
    measured: Measured,
    bare: &Vehicle,
    with_fin: &Vehicle,
    step: f64,
) -> Result<Sensitivity, StudyError> {
    let [nominal_bare, nominal_fin] = measured.nominal(bare, with_fin)?;
    let all = inputs::all(bare, &Model::new(bare)?);
    let (moving, zero): (Vec<NamedInput>, Vec<NamedInput>) = all.into_iter().partition(|i| i.value != 0.0);
    // A coefficient is perturbed about the value each configuration derives, a file input about its own.
    let [bare_model, fin_model] = [bare, with_fin].map(Model::new);
    let tables = [bare_model?, fin_model?].map(|m| crate::model::table::coefficient_table(&m));
    let elasticities = |config: usize, input: &NamedInput, nominal: &[f64]| -> Result<Elasticities, StudyError> {
        let vehicle = [bare, with_fin][config];
        let base_value = match input.kind {
            inputs::InputKind::Input => input.value,
            inputs::InputKind::Coefficient => {
                let key = input.name.trim_start_matches("coefficients.");
                tables[config]
                    .iter()
                    .find(|e| e.key == key)
                    .map(|e| e.value)
                    .expect("an overridable coefficient is in the table")
            }
        };
        let at = |sign: f64| -> Result<Vec<f64>, StudyError> {
            let v = inputs::with_input(vehicle, &input.name, base_value * (1.0 + sign * step))?;
            measured.evaluate(&v)
        };
        let (minus, plus) = (at(-1.0)?, at(1.0)?);
        let per = |i: usize, a: f64, b: f64, width: f64| (a - b) / (width * step * nominal[i]);
        Ok(Elasticities {
            central: (0..nominal.len()).map(|i| per(i, plus[i], minus[i], 2.0)).collect(),
            one_sided: [
                (0..nominal.len()).map(|i| per(i, plus[i], nominal[i], 1.0)).collect(),
                (0..nominal.len()).map(|i| per(i, nominal[i], minus[i], 1.0)).collect(),
            ],
            perturbed: [minus, plus],
        })
    };
    let mut rows: Vec<InputSensitivity> = moving
        .into_par_iter()
        .map(|input| InputSensitivity {
            bare: elasticities(0, &input, &nominal_bare),
            with_fin: elasticities(1, &input, &nominal_fin),
            input,
        })
        .collect();
    rows.sort_by(|a, b| b.largest().total_cmp(&a.largest()));
    Ok(Sensitivity {
        measured,
        step,
        nominal: [nominal_bare, nominal_fin],
        inputs: rows,
        skipped_zero: zero.into_iter().map(|i| i.name).collect(),
    })
}

/// Numbers by the output they belong to (a study's output key → value).
pub type ByOutput = std::collections::BTreeMap<&'static str, f64>;

/// The outputs' values by key.
fn by_output(outputs: &[&'static str], values: &[f64]) -> ByOutput {
    outputs.iter().copied().zip(values.iter().copied()).collect()
}

/// What `dorsal sensitivity --json` prints: the study's outputs, the step, the nominal outputs and one row per
/// input. Field names are the JSON keys.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SensitivityReport {
    /// The outputs' keys, in order.
    pub outputs: Vec<&'static str>,
    /// The step (%).
    pub step_pct: f64,
    /// The bare vehicle's outputs.
    pub nominal: ByOutput,
    /// The outputs with the fin.
    pub nominal_with_fin: ByOutput,
    /// One row per perturbed input, the most influential first.
    pub inputs: Vec<InputReport>,
    /// The inputs at 0, not perturbed.
    pub skipped_zero: Vec<String>,
}

/// One input's row of a [`SensitivityReport`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct InputReport {
    /// The vehicle-file path or `coefficients.NAME`.
    pub name: String,
    /// Input or coefficient.
    pub kind: inputs::InputKind,
    /// Its nominal value.
    pub value: f64,
    /// The elasticities of the bare vehicle's outputs.
    pub elasticity: ElasticityOutcome,
    /// The elasticities with the fin.
    pub elasticity_with_fin: ElasticityOutcome,
    /// The change of the fin's gain (percentage points per 1 % of the input); absent where either configuration
    /// failed (its elasticity says why).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fin_gain_pp_per_pct: Option<ByOutput>,
}

/// The elasticities of one configuration, or why there are none.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum ElasticityOutcome {
    /// The central elasticity per output.
    Values(ByOutput),
    /// Why the perturbed runs failed.
    Failed {
        /// The message.
        error: String,
    },
}

impl SensitivityReport {
    /// The report of study `s`, run with a step of `step_pct` % (as given: `s.step` is its hundredth).
    pub fn new(s: &Sensitivity, step_pct: f64) -> Self {
        let outputs = s.measured.outputs();
        let outcome = |r: &Result<Elasticities, StudyError>| match r {
            Ok(e) => ElasticityOutcome::Values(by_output(&outputs, &e.central)),
            Err(why) => ElasticityOutcome::Failed { error: why.to_string() },
        };
        Self {
            step_pct,
            nominal: by_output(&outputs, &s.nominal[0]),
            nominal_with_fin: by_output(&outputs, &s.nominal[1]),
            inputs: s
                .inputs
                .iter()
                .map(|row| InputReport {
                    name: row.input.name.clone(),
                    kind: row.input.kind,
                    value: row.input.value,
                    elasticity: outcome(&row.bare),
                    elasticity_with_fin: outcome(&row.with_fin),
                    fin_gain_pp_per_pct: row.gain_sensitivity_pp(s.step).map(|g| by_output(&outputs, &g)),
                })
                .collect(),
            skipped_zero: s.skipped_zero.clone(),
            outputs,
        }
    }
}
