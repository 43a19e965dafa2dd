//! Identification from free-running trials (reference `captive-tests-identification.md`, "Free-running
//! identification"; `docs/identification.md`): a record of a trial (`record`) → a candidate linear model
//! (`structure`: Nomoto 1 or 2, the linear sway–yaw or heave–pitch model) → equation error on smoothed derivatives
//! with ridge regularisation, refined by output error (`estimate`) → intervals by a moving-block bootstrap of the
//! output residuals → the derived quantities `dorsal stability` prints (eigenvalues, A, B, Nomoto's K and T) →
//! a validation score on a second trial. `trial` designs the trials (3-2-1-1, PRBS, zig-zag).
//!
//! From motion alone only A = M⁻¹·N and B = M⁻¹·b are identifiable, never M and N apart: the mass matrix must come
//! from elsewhere (weighing, strip theory, the PMM of `dorsal tank`).

pub mod estimate;
pub mod record;
pub mod smooth;
pub mod structure;
pub mod trial;

use std::collections::BTreeMap;

use nalgebra::{Complex, DMatrix, Matrix2, Vector2};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::analysis::stability::{nomoto_of_sway_yaw, nomoto_of_transfer, sort_slow_first};
use crate::maneuvers::zigzag::Plane;
use estimate::{equation_error, output_error, Data};
use record::{Channel, Record, RecordError};
use structure::{ModelKind, Structure, System};

/// What is identifiable from motion alone, as the report states it.
pub const IDENTIFIABLE: &str = "from motion alone only A = M⁻¹·N and B = M⁻¹·b (and Nomoto's K and T, which follow \
from them) are identifiable; the mass matrix M and the damping N apart need M from elsewhere (weighing, strip \
theory, the PMM of `dorsal tank`), as a fin's area and lift slope appear only as their product";

/// The half-width (s) of the local fit that separates a measured input's level from its noise for the bootstrap:
/// wide, so that the noise keeps its low frequencies (those the vehicle responds to); the input's steps still cut it.
pub const INPUT_LEVEL_HALF_WIDTH_S: f64 = 10.0;

/// Most bootstrap replicates.
pub const MAX_REPLICATES: usize = 10_000;

/// How to identify.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentSpec {
    /// The model.
    pub model: ModelKind,
    /// The plane (vertical: the linear heave–pitch model only).
    pub plane: Plane,
    /// Bootstrap replicates (0: no intervals).
    pub replicates: usize,
    /// The bootstrap's seed.
    pub seed: u64,
    /// The confidence level of the intervals, in (0, 1).
    pub confidence: f64,
    /// The smoothing window's half-width (s) for the equation error's derivatives and the initial state.
    pub smoothing_s: f64,
    /// The bootstrap's block length (s).
    pub block_s: f64,
}

impl IdentSpec {
    /// The defaults for a model in a plane: 200 replicates, seed 1, 95 %, smoothing ±0.5 s, blocks of 1 s.
    pub fn new(model: ModelKind, plane: Plane) -> Self {
        Self {
            model,
            plane,
            replicates: 200,
            seed: 1,
            confidence: 0.95,
            smoothing_s: 0.5,
            block_s: 1.0,
        }
    }

    /// The structure identified.
    fn structure(&self) -> Structure {
        Structure::new(self.model, self.plane == Plane::Vertical)
    }

    /// The channels the model needs from a record.
    pub fn needed_channels(&self) -> Vec<Channel> {
        let s = self.structure();
        let mut channels = s.measured();
        channels.push(s.input);
        channels
    }

    /// The channels used when present: the speed (reported) and, in the horizontal plane, the heading (scored).
    pub fn optional_channels(&self) -> Vec<Channel> {
        match self.plane {
            Plane::Horizontal => vec![Channel::Surge, Channel::Heading],
            Plane::Vertical => vec![Channel::Surge],
        }
    }
}

/// Why identification fails.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IdentError {
    /// The record cannot be used.
    #[error(transparent)]
    Record(#[from] RecordError),
    /// A setting is out of range.
    #[error("{field} {value}: {reason}")]
    Setting {
        /// The setting (`IdentSpec`'s field).
        field: &'static str,
        /// Its value.
        value: String,
        /// What is allowed.
        reason: String,
    },
    /// The input does not move, or the response does not.
    #[error("{0}")]
    NotExcited(String),
    /// The fitted model diverges on the record.
    #[error("the {model} model diverges when simulated on the record: the record does not fit a linear model")]
    Diverged {
        /// The model's key.
        model: &'static str,
    },
}

/// The quantities `dorsal stability` prints, of one parameter vector.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Derived {
    /// Eigenvalues of A as [re, im] (1/s), the slowest first.
    pub eigenvalues: Vec<[f64; 2]>,
    /// The state matrix A (1/s), states as in `states`.
    #[serde(rename = "A")]
    pub a: Vec<Vec<f64>>,
    /// The input matrix B (one column: per s per rad of rudder or stern planes).
    #[serde(rename = "B")]
    pub b: Vec<Vec<f64>>,
    /// Nomoto's gain K (1/s; horizontal plane).
    #[serde(rename = "nomoto_K_per_s", skip_serializing_if = "Option::is_none")]
    pub nomoto_k_per_s: Option<f64>,
    /// Nomoto's first-order T = T1 + T2 − T3 (s).
    #[serde(rename = "nomoto_T_s", skip_serializing_if = "Option::is_none")]
    pub nomoto_t_s: Option<f64>,
    /// Nomoto's T1 (s; second-order and linear models).
    #[serde(rename = "nomoto_T1_s", skip_serializing_if = "Option::is_none")]
    pub nomoto_t1_s: Option<f64>,
    /// Nomoto's T2 (s).
    #[serde(rename = "nomoto_T2_s", skip_serializing_if = "Option::is_none")]
    pub nomoto_t2_s: Option<f64>,
    /// Nomoto's zero T3 (s).
    #[serde(rename = "nomoto_T3_s", skip_serializing_if = "Option::is_none")]
    pub nomoto_t3_s: Option<f64>,
}

impl Derived {
    /// Of a structure's parameters.
    fn of(structure: &Structure, p: &[f64]) -> Self {
        let System { a, b, .. } = structure.system(p);
        let mut eigenvalues: Vec<Complex<f64>> = a.complex_eigenvalues().iter().copied().collect();
        sort_slow_first(&mut eigenvalues);
        let (k, t, t123) = match structure.kind {
            ModelKind::Nomoto1 => (Some(-b[0] / a[(0, 0)]), Some(-1.0 / a[(0, 0)]), None),
            ModelKind::Nomoto2 => {
                let (k, t123) = nomoto_of_transfer(-a[(0, 0)], -a[(1, 0)], b[0], b[1]);
                (Some(k), Some(t123[0] + t123[1] - t123[2]), Some(t123))
            }
            ModelKind::Linear if a.nrows() == 2 => {
                let (k, t123) = nomoto_of_sway_yaw(&Matrix2::from_fn(|i, j| a[(i, j)]), &Vector2::new(b[0], b[1]));
                (Some(k), Some(t123[0] + t123[1] - t123[2]), Some(t123))
            }
            ModelKind::Linear => (None, None, None),
        };
        Self {
            eigenvalues: eigenvalues.iter().map(|e| [e.re, e.im]).collect(),
            a: rows(&a),
            b: b.iter().map(|v| vec![*v]).collect(),
            nomoto_k_per_s: k,
            nomoto_t_s: t,
            nomoto_t1_s: t123.map(|t| t[0]),
            nomoto_t2_s: t123.map(|t| t[1]),
            nomoto_t3_s: t123.map(|t| t[2]),
        }
    }

    /// Nomoto's K (1/s), T, T1, T2 and T3 (s) by name, those the model has.
    pub fn nomoto(&self) -> [(&'static str, Option<f64>); 5] {
        [
            ("K (1/s)", self.nomoto_k_per_s),
            ("T (s)", self.nomoto_t_s),
            ("T1 (s)", self.nomoto_t1_s),
            ("T2 (s)", self.nomoto_t2_s),
            ("T3 (s)", self.nomoto_t3_s),
        ]
    }

    /// Every number, flattened in a fixed order (for the intervals).
    fn flatten(&self) -> Vec<f64> {
        let mut v: Vec<f64> = self.eigenvalues.iter().flatten().copied().collect();
        v.extend(self.a.iter().flatten());
        v.extend(self.b.iter().flatten());
        v.extend(
            [
                self.nomoto_k_per_s,
                self.nomoto_t_s,
                self.nomoto_t1_s,
                self.nomoto_t2_s,
                self.nomoto_t3_s,
            ]
            .into_iter()
            .flatten(),
        );
        v
    }
}

/// The rows of a matrix.
fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows()).map(|i| m.row(i).iter().copied().collect()).collect()
}

/// The intervals of the derived quantities, each [low, high], keyed as the values with `_interval` added.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DerivedIntervals {
    /// Of each eigenvalue: [[re_low, re_high], [im_low, im_high]].
    pub eigenvalues_interval: Vec<[[f64; 2]; 2]>,
    /// Of each entry of A.
    #[serde(rename = "A_interval")]
    pub a_interval: Vec<Vec<[f64; 2]>>,
    /// Of each entry of B.
    #[serde(rename = "B_interval")]
    pub b_interval: Vec<Vec<[f64; 2]>>,
    /// Of K.
    #[serde(rename = "nomoto_K_per_s_interval", skip_serializing_if = "Option::is_none")]
    pub nomoto_k_per_s_interval: Option<[f64; 2]>,
    /// Of T.
    #[serde(rename = "nomoto_T_s_interval", skip_serializing_if = "Option::is_none")]
    pub nomoto_t_s_interval: Option<[f64; 2]>,
    /// Of T1.
    #[serde(rename = "nomoto_T1_s_interval", skip_serializing_if = "Option::is_none")]
    pub nomoto_t1_s_interval: Option<[f64; 2]>,
    /// Of T2.
    #[serde(rename = "nomoto_T2_s_interval", skip_serializing_if = "Option::is_none")]
    pub nomoto_t2_s_interval: Option<[f64; 2]>,
    /// Of T3.
    #[serde(rename = "nomoto_T3_s_interval", skip_serializing_if = "Option::is_none")]
    pub nomoto_t3_s_interval: Option<[f64; 2]>,
}

impl DerivedIntervals {
    /// The intervals of Nomoto's K, T, T1, T2 and T3, in the order of [`Derived::nomoto`].
    pub fn nomoto(&self) -> [Option<[f64; 2]>; 5] {
        [
            self.nomoto_k_per_s_interval,
            self.nomoto_t_s_interval,
            self.nomoto_t1_s_interval,
            self.nomoto_t2_s_interval,
            self.nomoto_t3_s_interval,
        ]
    }

    /// From the flattened intervals, shaped as `like`.
    fn shaped(like: &Derived, flat: &[[f64; 2]]) -> Self {
        let mut it = flat.iter().copied();
        let mut next = || it.next().expect("one interval per number");
        let eigenvalues_interval = like.eigenvalues.iter().map(|_| [next(), next()]).collect();
        let a_interval = like.a.iter().map(|r| r.iter().map(|_| next()).collect()).collect();
        let b_interval = like.b.iter().map(|r| r.iter().map(|_| next()).collect()).collect();
        let mut opt = |v: Option<f64>| v.map(|_| next());
        Self {
            eigenvalues_interval,
            a_interval,
            b_interval,
            nomoto_k_per_s_interval: opt(like.nomoto_k_per_s),
            nomoto_t_s_interval: opt(like.nomoto_t_s),
            nomoto_t1_s_interval: opt(like.nomoto_t1_s),
            nomoto_t2_s_interval: opt(like.nomoto_t2_s),
            nomoto_t3_s_interval: opt(like.nomoto_t3_s),
        }
    }
}

/// The free parameters: names, values, the bootstrap's standard deviation and interval.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Parameters {
    /// Names (`A_vr` is A's entry of v̇ in r; `c_*` the constant of a row).
    pub names: Vec<&'static str>,
    /// Values.
    pub value: Vec<f64>,
    /// The bootstrap's standard deviation (absent without a bootstrap).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub std_error: Option<Vec<f64>>,
    /// The bootstrap's interval.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub interval: Option<Vec<[f64; 2]>>,
}

/// The equation-error start.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EquationErrorReport {
    /// Its derived quantities.
    #[serde(flatten)]
    pub derived: Derived,
    /// The parameters.
    pub parameters: Vec<f64>,
    /// The condition number of the standardised regressors: the multicollinearity of the states and the input.
    pub condition_number: f64,
}

/// How well the model fits a record: the NRMSE (RMS error over the measured range) of each output, and of ψ.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Score {
    /// Samples compared.
    pub samples: usize,
    /// Per output (`v`, `r`, `w`, `q`, `pitch`) and `psi` (the heading: the simulated yaw rate integrated).
    pub nrmse: BTreeMap<&'static str, f64>,
}

/// The output-error fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fit {
    /// The scaled residuals' RMS (each output divided by its standard deviation).
    pub residual_rms: f64,
    /// The fit's score on its own record.
    #[serde(flatten)]
    pub score: Score,
    /// Residual evaluations made.
    pub evaluations: usize,
    /// Levenberg–Marquardt converged.
    pub converged: bool,
}

/// The bootstrap's settings and outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bootstrap {
    /// Replicates refitted.
    pub replicates: usize,
    /// Replicates whose fit diverged (left out).
    pub failed: usize,
    /// The block length (s).
    pub block_length_s: f64,
    /// The seed.
    pub seed: u64,
    /// The intervals' confidence level.
    pub confidence: f64,
}

/// An identification: the estimate (the keys of `dorsal stability --json`), its intervals, its parameters with their
/// correlation and condition number, the equation-error start, the fit's score and (with a second record) the
/// validation score.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Identification {
    /// The model's key.
    pub model: &'static str,
    /// The plane.
    pub plane: Plane,
    /// The states (channel keys), the order of A's rows.
    pub states: Vec<&'static str>,
    /// The input (channel key).
    pub input: &'static str,
    /// Samples.
    pub samples: usize,
    /// The record's duration (s).
    pub duration_s: f64,
    /// Its median sample rate (Hz).
    pub sample_rate_hz: f64,
    /// The mean surge speed (m/s), if the record has u.
    pub speed_m_s: Option<f64>,
    /// The estimate.
    #[serde(flatten)]
    pub derived: Derived,
    /// Its intervals (absent without a bootstrap).
    #[serde(flatten)]
    pub intervals: Option<DerivedIntervals>,
    /// The free parameters.
    pub parameters: Parameters,
    /// The parameters' correlation matrix (from the output error's sensitivities).
    pub correlation: Vec<Vec<f64>>,
    /// The condition number of the normalised sensitivities: large when parameters trade off.
    pub condition_number: f64,
    /// The equation-error start.
    pub equation_error: EquationErrorReport,
    /// The fit.
    pub fit: Fit,
    /// The bootstrap.
    pub bootstrap: Option<Bootstrap>,
    /// The score on a second record (`validate`).
    pub validation: Option<Score>,
    /// What the record can and cannot give.
    pub identifiable: &'static str,
}

/// Identifies `spec.model` from a record.
pub fn identify(record: &Record, spec: &IdentSpec) -> Result<Identification, IdentError> {
    check_spec(spec)?;
    let structure = spec.structure();
    let data = data_of(record, &structure, spec)?;
    let p_count = structure.parameter_count();
    let min = (10 * p_count).max(record::MIN_SAMPLES);
    if record.len() < min {
        return Err(RecordError::TooFewSamples {
            samples: record.len(),
            min,
        }
        .into());
    }
    let start = equation_error(&data);
    let diverged = IdentError::Diverged {
        model: spec.model.key(),
    };
    // Output error from the equation-error start; from a stable first guess if that one diverges.
    let oe = output_error(&data, &start.parameters)
        .or_else(|| output_error(&data, &stable_guess(&structure)))
        .ok_or(diverged.clone())?;
    let (correlation, condition_number) = estimate::correlation(&data, &oe.parameters).ok_or(diverged.clone())?;
    let derived = Derived::of(&structure, &oe.parameters);
    let states = data.simulate(&oe.parameters).ok_or(diverged)?;
    let score = score(&data, record, &states);
    let (bootstrap, intervals, parameters) = if spec.replicates > 0 {
        let (b, intervals, parameters) = bootstrap(&data, spec, &oe.parameters, &states, &derived);
        (Some(b), Some(intervals), parameters)
    } else {
        let names = structure.names();
        let parameters = Parameters {
            names,
            value: oe.parameters.clone(),
            std_error: None,
            interval: None,
        };
        (None, None, parameters)
    };
    let t = record.time_s();
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    Ok(Identification {
        model: spec.model.key(),
        plane: spec.plane,
        states: structure.states.iter().flatten().map(|c| c.key()).collect(),
        input: structure.input.key(),
        samples: record.len(),
        duration_s: t[t.len() - 1] - t[0],
        sample_rate_hz: 1.0 / steps[steps.len() / 2],
        speed_m_s: record
            .channel(Channel::Surge)
            .map(|u| u.iter().sum::<f64>() / u.len() as f64),
        derived,
        intervals,
        parameters,
        correlation,
        condition_number,
        equation_error: EquationErrorReport {
            derived: Derived::of(&structure, &start.parameters),
            parameters: start.parameters,
            condition_number: start.condition_number,
        },
        fit: Fit {
            residual_rms: oe.residual_rms,
            score,
            evaluations: oe.evaluations,
            converged: oe.converged,
        },
        bootstrap,
        validation: None,
        identifiable: IDENTIFIABLE,
    })
}

impl Identification {
    /// Scores the identified model on a second record (its own input and initial state): sets `validation`.
    pub fn validate(&mut self, record: &Record, spec: &IdentSpec) -> Result<(), IdentError> {
        let structure = spec.structure();
        let data = data_of(record, &structure, spec)?;
        let states = data
            .simulate(&self.parameters.value)
            .ok_or(IdentError::Diverged { model: self.model })?;
        self.validation = Some(score(&data, record, &states));
        Ok(())
    }
}

/// Checks the settings.
fn check_spec(spec: &IdentSpec) -> Result<(), IdentError> {
    let setting = |field: &'static str, value: f64, reason: &str| IdentError::Setting {
        field,
        value: value.to_string(),
        reason: reason.to_string(),
    };
    if spec.plane == Plane::Vertical && spec.model != ModelKind::Linear {
        return Err(IdentError::Setting {
            field: "plane",
            value: "vertical".into(),
            reason: format!(
                "{} is a yaw model: the vertical plane has the linear model only",
                spec.model.key()
            ),
        });
    }
    if spec.replicates > MAX_REPLICATES {
        return Err(setting("replicates", spec.replicates as f64, "at most 10000"));
    }
    if !(spec.confidence > 0.0 && spec.confidence < 1.0) {
        return Err(setting("confidence", spec.confidence, "in (0, 1)"));
    }
    if !(spec.smoothing_s.is_finite() && spec.smoothing_s > 0.0 && spec.smoothing_s <= 60.0) {
        return Err(setting("smoothing_s", spec.smoothing_s, "in (0, 60] s"));
    }
    if !(spec.block_s.is_finite() && spec.block_s > 0.0 && spec.block_s <= 600.0) {
        return Err(setting("block_s", spec.block_s, "in (0, 600] s"));
    }
    Ok(())
}

/// The estimators' data of a record: its input and outputs, checked for excitation.
fn data_of<'a>(record: &'a Record, structure: &'a Structure, spec: &IdentSpec) -> Result<Data<'a>, IdentError> {
    let missing = |c: Channel| RecordError::MissingColumn {
        channel: c.key(),
        description: c.description(),
        column: c.key().to_string(),
    };
    let input = record
        .channel(structure.input)
        .ok_or(missing(structure.input))?
        .to_vec();
    let outputs = structure
        .measured()
        .into_iter()
        .map(|c| record.channel(c).map(<[f64]>::to_vec).ok_or(missing(c)))
        .collect::<Result<Vec<_>, _>>()?;
    let (surface, dynamics) = match spec.plane {
        Plane::Horizontal => ("rudder", "yaw"),
        Plane::Vertical => ("stern planes", "heave–pitch"),
    };
    if record::standard_deviation(&input) < 1e-9 {
        return Err(IdentError::NotExcited(format!(
            "the {surface} do{} not excite the {dynamics} dynamics: {} is constant over the record",
            if spec.plane == Plane::Horizontal { "es" } else { "" },
            structure.input.description()
        )));
    }
    for (c, y) in structure.measured().into_iter().zip(&outputs) {
        if record::standard_deviation(y) < 1e-12 {
            return Err(IdentError::NotExcited(format!(
                "{} ({}) is constant over the record: nothing to identify",
                c.description(),
                c.key()
            )));
        }
    }
    Ok(Data::new(structure, record.time_s(), input, outputs, spec.smoothing_s))
}

/// A stable first guess: A = −I/s, B and c zero (with the structure's fixed kinematics).
fn stable_guess(structure: &Structure) -> Vec<f64> {
    structure
        .names()
        .iter()
        .map(|n| match *n {
            "A_rr" | "A_vv" | "A_ww" | "A_qq" | "minus_a1" | "minus_a0" => -1.0,
            _ => 0.0,
        })
        .collect()
}

/// The NRMSE of each output, and of ψ where the record has the heading (horizontal).
fn score(data: &Data, record: &Record, states: &[structure::StateVector]) -> Score {
    let mut nrmse = BTreeMap::new();
    let measured = data.structure.measured();
    for (j, c) in measured.iter().enumerate() {
        let simulated: Vec<f64> = states.iter().map(|x| x[j]).collect();
        nrmse.insert(c.key(), normalised_rms(&simulated, &data.outputs[j]));
    }
    if let (Some(psi), Some(j)) = (
        record.channel(Channel::Heading),
        measured.iter().position(|c| *c == Channel::YawRate),
    ) {
        let t = data.time_s;
        let mut simulated = vec![psi[0]];
        for k in 1..t.len() {
            let dt = t[k] - t[k - 1];
            simulated.push(simulated[k - 1] + 0.5 * dt * (states[k][j] + states[k - 1][j]));
        }
        nrmse.insert("psi", normalised_rms(&simulated, psi));
    }
    Score {
        samples: data.time_s.len(),
        nrmse,
    }
}

/// RMS(simulated − measured) / (max − min of measured).
fn normalised_rms(simulated: &[f64], measured: &[f64]) -> f64 {
    let (lo, hi) = measured
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    let rms = (simulated
        .iter()
        .zip(measured)
        .map(|(s, m)| (s - m).powi(2))
        .sum::<f64>()
        / measured.len() as f64)
        .sqrt();
    rms / (hi - lo)
}

/// The moving-block bootstrap (Künsch 1989) of output error: each replicate adds to the fitted outputs blocks of
/// the fit's residuals, and to the input the same blocks of its own noise (the input less its smoothed self, so an
/// input measured with noise is as uncertain in the replicates as in the record), re-estimates the initial state,
/// refits from the estimate, and gives its derived quantities; the intervals are their percentiles.
fn bootstrap(
    data: &Data,
    spec: &IdentSpec,
    estimate: &[f64],
    fitted: &[structure::StateVector],
    derived: &Derived,
) -> (Bootstrap, DerivedIntervals, Parameters) {
    let n = data.time_s.len();
    let t = data.time_s;
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    let block = ((spec.block_s / dt).round() as usize).clamp(1, (n / 4).max(1));
    let m = data.outputs.len();
    let residuals: Vec<Vec<f64>> = (0..m)
        .map(|j| (0..n).map(|k| data.outputs[j][k] - fitted[k][j]).collect())
        .collect();
    let level = smooth::smooth(t, &data.input, &data.segments, INPUT_LEVEL_HALF_WIDTH_S).value;
    let input_noise: Vec<f64> = (0..n).map(|k| data.input[k] - level[k]).collect();
    let replicate = |index: usize| -> Option<(Vec<f64>, Vec<f64>)> {
        let mut rng = ChaCha8Rng::seed_from_u64(spec.seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ index as u64);
        let mut order = Vec::with_capacity(n + block);
        while order.len() < n {
            let start = rng.random_range(0..=n - block);
            order.extend(start..start + block);
        }
        order.truncate(n);
        let outputs: Vec<Vec<f64>> = (0..m)
            .map(|j| (0..n).map(|k| fitted[k][j] + residuals[j][order[k]]).collect())
            .collect();
        let input: Vec<f64> = (0..n).map(|k| data.input[k] + input_noise[order[k]]).collect();
        let resampled = data.resampled(input, outputs, spec.smoothing_s);
        let fit = output_error(&resampled, estimate)?;
        let d = Derived::of(data.structure, &fit.parameters);
        Some((fit.parameters, d.flatten()))
    };
    let results: Vec<Option<(Vec<f64>, Vec<f64>)>> = map_indices(spec.replicates, replicate);
    let (params, flats): (Vec<Vec<f64>>, Vec<Vec<f64>>) = results.iter().flatten().cloned().unzip();
    let failed = spec.replicates - params.len();
    let alpha = 1.0 - spec.confidence;
    let interval_of = |values: Vec<f64>| -> [f64; 2] {
        let mut v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        [percentile(&v, alpha / 2.0), percentile(&v, 1.0 - alpha / 2.0)]
    };
    let width = derived.flatten().len();
    let flat_intervals: Vec<[f64; 2]> = (0..width)
        .map(|i| interval_of(flats.iter().map(|f| f[i]).collect()))
        .collect();
    let p_count = estimate.len();
    let parameters = Parameters {
        names: data.structure.names(),
        value: estimate.to_vec(),
        std_error: Some(
            (0..p_count)
                .map(|i| record::standard_deviation(&params.iter().map(|p| p[i]).collect::<Vec<_>>()))
                .collect(),
        ),
        interval: Some(
            (0..p_count)
                .map(|i| interval_of(params.iter().map(|p| p[i]).collect()))
                .collect(),
        ),
    };
    (
        Bootstrap {
            replicates: spec.replicates,
            failed,
            block_length_s: block as f64 * dt,
            seed: spec.seed,
            confidence: spec.confidence,
        },
        DerivedIntervals::shaped(derived, &flat_intervals),
        parameters,
    )
}

/// The `q` quantile of sorted values (linear interpolation); NaN if none.
fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let x = q * (sorted.len() - 1) as f64;
    let (i, frac) = (x.floor() as usize, x.fract());
    let next = sorted[(i + 1).min(sorted.len() - 1)];
    sorted[i] + frac * (next - sorted[i])
}

/// `f` of 0..count, on every core (one thread on the page).
fn map_indices<T: Send>(count: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    use rayon::prelude::*;
    (0..count).into_par_iter().map(f).collect()
}
