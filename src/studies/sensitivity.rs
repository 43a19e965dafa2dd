//! Which model input decides a result (reference `maneuvering-tests.md` §7): the elasticity
//! e = (∂y/∂p)·(p/y) of a study's outputs to every vehicle-file number and every overridable derived coefficient,
//! by central differences of ±step, for the bare vehicle and with the fin, and the sensitivity of the fin's gain.

use rayon::prelude::*;

use crate::analysis::stability::HorizontalStability;
use crate::analysis::trim::TrimError;
use crate::engine::program::VehicleChoice;
use crate::engine::{self, RunError};
use crate::maneuvers::turn::{run_turn, TurnSpec};
use crate::maneuvers::zigzag::{ZigzagMetrics, ZigzagSpec};
use crate::model::inputs::{self, InputError, NamedInput};
use crate::model::motion::{FinnedModel, Model, ModelError};
use crate::model::vehicle::Vehicle;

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
    /// The vehicle has no model (a singular mass matrix).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The zig-zag ended before its second overshoot.
    #[error("the zig-zag has fewer than two overshoots")]
    TooFewOvershoots,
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
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Measured {
    /// A 3-DOF turn at this rudder angle (deg): its steady yaw rate, radius, drift and surge.
    Turn {
        /// Rudder angle (deg).
        rudder_deg: f64,
    },
    /// A 3-DOF zig-zag δ/δ at this rudder angle (deg): its first and second overshoots.
    Zigzag {
        /// Rudder angle and switching heading (deg).
        rudder_deg: f64,
    },
    /// The straight run's linear stability: the slow sway–yaw eigenvalue and the criterion C.
    Stability,
}

impl Measured {
    /// The output names (JSON keys), in the order [`Measured::evaluate`] returns them.
    pub fn outputs(self) -> &'static [&'static str] {
        match self {
            Measured::Turn { .. } => &["yaw_rate_deg_s", "radius_m", "drift_deg", "surge_m_s"],
            Measured::Zigzag { .. } => &["overshoot_1_deg", "overshoot_2_deg"],
            Measured::Stability => &["slow_eigenvalue_per_s", "criterion"],
        }
    }

    /// The nominal outputs for the bare vehicle and the one with its fin (an error names the configuration).
    pub fn nominal(self, bare: &Vehicle, with_fin: &Vehicle) -> Result<[Vec<f64>; 2], StudyError> {
        Ok([
            self.evaluate(bare).map_err(StudyError::nominal("the bare vehicle"))?,
            self.evaluate(with_fin)
                .map_err(StudyError::nominal("the vehicle with its fin"))?,
        ])
    }

    /// The outputs for one vehicle, or why they do not exist.
    pub fn evaluate(self, vehicle: &Vehicle) -> Result<Vec<f64>, StudyError> {
        let model = Model::new(vehicle)?;
        match self {
            Measured::Turn { rudder_deg } => {
                let spec = TurnSpec {
                    rudder_deg,
                    sample_interval_s: 1.0,
                    ..Default::default()
                };
                let t = run_turn(&model, &spec)?;
                let m = &t.metrics;
                Ok(vec![m.yaw_rate_deg_s, m.radius_u_over_r_m, m.drift_deg, m.surge_m_s])
            }
            Measured::Zigzag { rudder_deg } => {
                let spec = ZigzagSpec {
                    rudder_deg,
                    switch_deg: rudder_deg,
                    sample_rate_hz: 1.0,
                    ..Default::default()
                };
                let models = FinnedModel::fixed(model);
                let run = engine::run(vehicle, &models, &spec.maneuver(VehicleChoice::default()))?;
                let m = ZigzagMetrics::from_run(&run, &spec);
                match m.overshoot_deg.as_slice() {
                    [first, second, ..] => Ok(vec![*first, *second]),
                    _ => Err(StudyError::TooFewOvershoots),
                }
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
