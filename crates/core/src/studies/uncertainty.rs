//! Monte Carlo uncertainty (reference `maneuvering-tests.md` §7): the inputs drawn from their stated distributions,
//! the same draw applied to the bare vehicle and to the vehicle with its fin (paired samples), in parallel and
//! deterministic for a seed; the median and 5–95 % band of each output and of the fin's gain.

use std::collections::BTreeMap;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;

use crate::model::inputs::{self, InputError};
use crate::model::motion::Model;
use crate::model::vehicle::{Distribution, InputDistribution, Vehicle};
use crate::studies::sensitivity::{Measured, StudyError};

/// The median and the 5 % and 95 % quantiles of an output.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Band {
    /// 5 % quantile.
    pub p05: f64,
    /// Median.
    pub median: f64,
    /// 95 % quantile.
    pub p95: f64,
}

impl Band {
    /// The band of a sample (linear interpolation between order statistics).
    pub fn of(mut values: Vec<f64>) -> Self {
        values.sort_by(f64::total_cmp);
        let q = |p: f64| {
            let x = p * (values.len() - 1) as f64;
            let (i, frac) = (x.floor() as usize, x - x.floor());
            let next = values[(i + 1).min(values.len() - 1)];
            values[i] + frac * (next - values[i])
        };
        Self {
            p05: q(0.05),
            median: q(0.5),
            p95: q(0.95),
        }
    }

    /// Width p95 − p05.
    pub fn width(&self) -> f64 {
        self.p95 - self.p05
    }
}

/// The result of a Monte Carlo study.
#[derive(Debug, Clone, PartialEq)]
pub struct Uncertainty {
    /// What was measured.
    pub measured: Measured,
    /// Samples asked for.
    pub samples: usize,
    /// Samples whose vehicle (bare or with fin) could not be evaluated (a drawn value out of range, no trim).
    pub failed: usize,
    /// The seed.
    pub seed: u64,
    /// Nominal outputs, bare and with the fin.
    pub nominal: [Vec<f64>; 2],
    /// Bands per output: bare, with the fin, and the fin's gain 100·(y_fin/y_bare − 1) (%).
    pub bands: [Vec<Band>; 3],
}

/// Most samples one study may ask for.
pub const MAX_SAMPLES: usize = 100_000;

/// A file holding only an `[uncertainty]` table.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct UncertaintyFile {
    uncertainty: BTreeMap<String, InputDistribution>,
}

/// Why no distributions are there to draw from.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DistributionsError {
    /// The vehicle file has none.
    #[error("the vehicle file has no [uncertainty] table: add one or give --uncertainty FILE (docs/stability.md)")]
    NoTable,
    /// The file is not an `[uncertainty]` table alone.
    #[error("{0}")]
    Parse(String),
    /// An entry names nothing of the vehicle, or its spread is out of range.
    #[error(transparent)]
    Vehicle(#[from] crate::model::vehicle::VehicleError),
}

/// The vehicle file's own distributions (its `[uncertainty]` table).
pub fn vehicle_distributions(vehicle: &Vehicle) -> Result<BTreeMap<String, InputDistribution>, DistributionsError> {
    if vehicle.uncertainty.is_empty() {
        return Err(DistributionsError::NoTable);
    }
    Ok(vehicle.uncertainty.clone())
}

/// The distributions of a file holding only an `[uncertainty]` table, checked against `vehicle`.
pub fn distributions_from_toml(
    text: &str,
    vehicle: &Vehicle,
) -> Result<BTreeMap<String, InputDistribution>, DistributionsError> {
    let file: UncertaintyFile = crate::toml_strict::from_str(text).map_err(DistributionsError::Parse)?;
    let mut checked = vehicle.clone();
    checked.uncertainty = file.uncertainty;
    checked.validate()?;
    Ok(checked.uncertainty)
}

/// One sample's outputs: bare and with the fin.
type PairedOutputs = (Vec<f64>, Vec<f64>);

/// One draw's relative factor (1 + spread·z) for each distribution, in the map's order.
fn draw(distributions: &BTreeMap<String, InputDistribution>, rng: &mut ChaCha8Rng) -> Vec<f64> {
    distributions
        .values()
        .map(|d| {
            let z: f64 = match d.distribution {
                Distribution::Normal => loop {
                    let z: f64 = rng.sample(StandardNormal);
                    if z.abs() <= 3.0 {
                        break z;
                    }
                },
                Distribution::Uniform => rng.random_range(-1.0..=1.0),
            };
            1.0 + d.spread_pct / 100.0 * z
        })
        .collect()
}

/// The vehicle with each input scaled by its factor (coefficients about the value this vehicle derives).
fn perturbed(vehicle: &Vehicle, nominal: &BTreeMap<String, f64>, factors: &[f64]) -> Result<Vehicle, InputError> {
    let changes: Vec<(&str, f64)> = nominal
        .iter()
        .zip(factors)
        .map(|((n, v), f)| (n.as_str(), v * f))
        .collect();
    inputs::with_inputs(vehicle, &changes)
}

/// Runs `samples` paired draws. Each sample's random stream depends only on (seed, index), so the result does not
/// depend on the number of threads.
pub fn monte_carlo(
    measured: Measured,
    bare: &Vehicle,
    with_fin: &Vehicle,
    distributions: &BTreeMap<String, InputDistribution>,
    samples: usize,
    seed: u64,
) -> Result<Uncertainty, StudyError> {
    let [nominal_bare, nominal_fin] = measured.nominal(bare, with_fin)?;
    // The nominal value of each entry per configuration (a coefficient's is the one that vehicle derives), in the
    // order of the distributions, as the factors are drawn.
    let nominal_of = |v: &Vehicle| -> Result<BTreeMap<String, f64>, StudyError> {
        let all = inputs::all(v, &Model::new(v)?);
        distributions
            .keys()
            .map(|name| {
                all.iter()
                    .find(|i| &i.name == name)
                    .map(|i| (name.clone(), i.value))
                    .ok_or_else(|| StudyError::UnknownInput(name.clone()))
            })
            .collect()
    };
    let nominal = [nominal_of(bare)?, nominal_of(with_fin)?];
    let outcomes: Vec<Option<PairedOutputs>> = (0..samples)
        .into_par_iter()
        .map(|i| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(i as u64);
            let factors = draw(distributions, &mut rng);
            let one = |config: usize, vehicle: &Vehicle| -> Option<Vec<f64>> {
                let v = perturbed(vehicle, &nominal[config], &factors).ok()?;
                measured.evaluate(&v).ok()
            };
            Some((one(0, bare)?, one(1, with_fin)?))
        })
        .collect();
    let good: Vec<PairedOutputs> = outcomes.into_iter().flatten().collect();
    if good.is_empty() {
        return Err(StudyError::NoSample);
    }
    let outputs = nominal_bare.len();
    let column = |f: &dyn Fn(&PairedOutputs) -> f64| Band::of(good.iter().map(f).collect());
    let bands = [
        (0..outputs).map(|k| column(&|s| s.0[k])).collect(),
        (0..outputs).map(|k| column(&|s| s.1[k])).collect(),
        (0..outputs)
            .map(|k| column(&|s| 100.0 * (s.1[k] / s.0[k] - 1.0)))
            .collect(),
    ];
    Ok(Uncertainty {
        measured,
        samples,
        failed: samples - good.len(),
        seed,
        nominal: [nominal_bare, nominal_fin],
        bands,
    })
}

/// Bands by the output they belong to.
pub type BandsByOutput = BTreeMap<&'static str, Band>;

/// What `dorsal uncertainty --json` prints: the outputs, the draws, the distributions, the nominal values and each
/// configuration's bands. Field names are the JSON keys.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct UncertaintyReport {
    /// The outputs' keys, in order.
    pub outputs: Vec<&'static str>,
    /// Samples asked for.
    pub samples: usize,
    /// Samples that could not be evaluated.
    pub failed: usize,
    /// The seed.
    pub seed: u64,
    /// The distributions drawn from, by input.
    pub inputs: BTreeMap<String, InputDistribution>,
    /// The nominal outputs (in the outputs' order).
    pub nominal: NominalOutputs,
    /// The bare vehicle's bands.
    pub bare: BandsByOutput,
    /// The bands with the fin.
    pub with_fin: BandsByOutput,
    /// The bands of the fin's gain 100·(y_fin/y_bare − 1) (%).
    pub fin_gain_pct: BandsByOutput,
}

/// The nominal outputs of an uncertainty study, in the outputs' order.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct NominalOutputs {
    /// Bare.
    pub bare: Vec<f64>,
    /// With the fin.
    pub with_fin: Vec<f64>,
    /// The fin's gain (%).
    pub fin_gain_pct: Vec<f64>,
}

impl Uncertainty {
    /// The fin's nominal gain 100·(y_fin/y_bare − 1) per output (%).
    pub fn nominal_gain_pct(&self) -> Vec<f64> {
        self.nominal[0]
            .iter()
            .zip(&self.nominal[1])
            .map(|(bare, fin)| 100.0 * (fin / bare - 1.0))
            .collect()
    }
}

impl UncertaintyReport {
    /// The report of study `u`, drawn from `distributions`.
    pub fn new(u: &Uncertainty, distributions: &BTreeMap<String, InputDistribution>) -> Self {
        let outputs = u.measured.outputs();
        let bands = |c: usize| outputs.iter().copied().zip(u.bands[c].iter().copied()).collect();
        Self {
            samples: u.samples,
            failed: u.failed,
            seed: u.seed,
            inputs: distributions.clone(),
            nominal: NominalOutputs {
                bare: u.nominal[0].clone(),
                with_fin: u.nominal[1].clone(),
                fin_gain_pct: u.nominal_gain_pct(),
            },
            bare: bands(0),
            with_fin: bands(1),
            fin_gain_pct: bands(2),
            outputs,
        }
    }
}
