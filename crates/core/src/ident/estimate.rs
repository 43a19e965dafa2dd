//! The two estimators, one after the other (Jategaonkar 2015, ch. 4 and 6; Klein & Morelli 2006, ch. 5 and 6):
//! **equation error** regresses the smoothed state derivatives on the smoothed states, the input and 1 by ridge
//! regression (the start), and **output error** simulates the candidate model from the record's initial state with
//! its input and minimises the simulated outputs' misfit by Levenberg–Marquardt (the estimate). Output error needs
//! no derivatives and is unbiased by white measurement noise on the outputs; equation error is fast and needs no
//! start.

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector};
use nalgebra034 as na;

use super::smooth::{segments, smooth, Smoothed};
use super::structure::{ModelKind, Regressor, StateVector, Structure, MAX_ORDER};

/// The ridge penalty of equation error, relative to the standardised regressors' unit variance: small enough to
/// leave a well-posed fit as least squares would, large enough to keep collinear regressors finite.
pub const RIDGE: f64 = 1e-6;

/// The measured data the estimators use: times, the input, the measured outputs, the smoothed signals, and the
/// output scales (each output's standard deviation: the misfit is weighed per channel).
#[derive(Debug, Clone)]
pub struct Data<'a> {
    /// The model.
    pub structure: &'a Structure,
    /// Times (s).
    pub time_s: &'a [f64],
    /// The input (rad).
    pub input: Vec<f64>,
    /// The measured outputs, one vector per measured state.
    pub outputs: Vec<Vec<f64>>,
    /// Each output's scale.
    pub scales: Vec<f64>,
    /// The smoothed input and outputs (value, rate, acceleration), cut at the input's steps.
    pub smoothed_input: Smoothed,
    /// The smoothed outputs.
    pub smoothed: Vec<Smoothed>,
    /// The input's step segments.
    pub segments: Vec<(usize, usize)>,
}

impl<'a> Data<'a> {
    /// Smooths the record's input and outputs over `half_width_s`.
    pub fn new(
        structure: &'a Structure,
        time_s: &'a [f64],
        input: Vec<f64>,
        outputs: Vec<Vec<f64>>,
        half_width_s: f64,
    ) -> Self {
        let segments = segments(&input);
        let smoothed_input = smooth(time_s, &input, &segments, half_width_s);
        let smoothed: Vec<Smoothed> = outputs
            .iter()
            .map(|y| smooth(time_s, y, &segments, half_width_s))
            .collect();
        let scales = outputs.iter().map(|y| super::record::standard_deviation(y)).collect();
        Self {
            structure,
            time_s,
            input,
            outputs,
            scales,
            smoothed_input,
            smoothed,
            segments,
        }
    }

    /// The same record with other signals (a bootstrap replicate), its input's segments and its outputs' scales
    /// kept: only the start is smoothed (the initial state: all that output error needs).
    pub fn resampled(&self, input: Vec<f64>, outputs: Vec<Vec<f64>>, half_width_s: f64) -> Data<'a> {
        let t = self.time_s;
        let m = t
            .iter()
            .position(|&ti| ti > t[0] + 2.0 * half_width_s)
            .unwrap_or(t.len())
            .max(8)
            .min(t.len());
        let segments: Vec<(usize, usize)> = self
            .segments
            .iter()
            .filter(|(start, _)| *start < m)
            .map(|&(start, end)| (start, end.min(m)))
            .collect();
        let smoothed_input = smooth(&t[..m], &input[..m], &segments, half_width_s);
        let smoothed = outputs
            .iter()
            .map(|y| smooth(&t[..m], &y[..m], &segments, half_width_s))
            .collect();
        Data {
            structure: self.structure,
            time_s: t,
            input,
            outputs,
            scales: self.scales.clone(),
            smoothed_input,
            smoothed,
            segments: self.segments.clone(),
        }
    }

    /// The initial state of parameters `p`: the smoothed outputs at t0; Nomoto 2's unmeasured x2 = ṙ − A_rr·r − b1·δ.
    pub fn initial_state(&self, p: &[f64]) -> StateVector {
        let mut x0 = [0.0; MAX_ORDER];
        for (x, s) in x0.iter_mut().zip(&self.smoothed) {
            *x = s.value[0];
        }
        if self.structure.kind == ModelKind::Nomoto2 {
            x0[1] = self.smoothed[0].rate[0] - p[0] * x0[0] - p[2] * self.input[0];
        }
        x0
    }

    /// The outputs simulated with parameters `p`; None if the model diverges.
    pub fn simulate(&self, p: &[f64]) -> Option<Vec<StateVector>> {
        self.structure
            .system(p)
            .simulate(self.time_s, &self.input, self.initial_state(p))
    }

    /// The number of residuals: every output at every sample after the first.
    fn residual_count(&self) -> usize {
        (self.time_s.len() - 1) * self.outputs.len()
    }

    /// The scaled misfit (simulated − measured)/scale of every output at every sample after the first.
    fn residuals(&self, p: &[f64]) -> Option<Vec<f64>> {
        let states = self.simulate(p)?;
        let m = self.outputs.len();
        let mut r = Vec::with_capacity((states.len() - 1) * m);
        for (k, x) in states.iter().enumerate().skip(1) {
            for (j, (y, scale)) in self.outputs.iter().zip(&self.scales).enumerate() {
                r.push((x[j] - y[k]) / scale);
            }
        }
        Some(r)
    }
}

/// The scaled misfit given to a diverging simulation.
const DIVERGED_MISFIT: f64 = 1e6;

/// An equation-error estimate: the parameters and the standardised regressors' condition number.
#[derive(Debug, Clone, PartialEq)]
pub struct EquationError {
    /// The parameters, in the structure's order.
    pub parameters: Vec<f64>,
    /// The condition number of the standardised regressor matrix (states and input) of the first row: large when
    /// the states move together (multicollinearity).
    pub condition_number: f64,
}

/// Equation error: each row of ẋ = A·x + B·δ + c regressed on the smoothed states, input and 1 (Nomoto 2: r̈ on
/// ṙ, r, δ, 1 within the input's segments, and b1 from the jumps of ṙ at the input's steps, Δṙ = b1·Δδ).
pub fn equation_error(data: &Data) -> EquationError {
    let s = data.structure;
    let n = data.time_s.len();
    let mut p = vec![0.0; s.parameter_count()];
    let mut condition_number = f64::NAN;
    for (row, params) in s.rows() {
        let nomoto2 = s.kind == ModelKind::Nomoto2;
        // The regressand and the regressors of this row.
        let (target, columns): (Vec<f64>, Vec<(usize, Vec<f64>)>) = if nomoto2 {
            if row == 0 {
                continue;
            }
            let r = &data.smoothed[0];
            let cols = vec![
                (0, r.rate.clone()),
                (1, r.value.clone()),
                (3, data.smoothed_input.value.clone()),
                (4, vec![1.0; n]),
            ];
            (r.acceleration.clone(), cols)
        } else {
            let cols = params
                .iter()
                .map(|&index| {
                    let column = match s.regressor(index) {
                        Regressor::State(j) => data.smoothed[j].value.clone(),
                        Regressor::Input => data.smoothed_input.value.clone(),
                        Regressor::Constant => vec![1.0; n],
                    };
                    (index, column)
                })
                .collect();
            (data.smoothed[row].rate.clone(), cols)
        };
        let (theta, cond) = ridge(&target, &columns.iter().map(|(_, c)| c.as_slice()).collect::<Vec<_>>());
        if condition_number.is_nan() {
            condition_number = cond;
        }
        for ((index, _), value) in columns.iter().zip(theta) {
            p[*index] = value;
        }
    }
    if s.kind == ModelKind::Nomoto2 {
        p[2] = rate_jump_gain(data);
    }
    EquationError {
        parameters: p,
        condition_number,
    }
}

/// b1 of Nomoto 2 from the yaw rate's jumps at the input's steps (least squares of Δṙ = b1·Δδ); 0 without steps.
fn rate_jump_gain(data: &Data) -> f64 {
    let r = &data.smoothed[0];
    let (mut num, mut den) = (0.0, 0.0);
    for pair in data.segments.windows(2) {
        let (before, after) = (pair[0].1 - 1, pair[1].0);
        let dt = data.time_s[after] - data.time_s[before];
        let jump = r.rate[after] - (r.rate[before] + r.acceleration[before] * dt);
        let step = data.input[after] - data.input[before];
        num += jump * step;
        den += step * step;
    }
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}

/// Ridge regression of `target` on `columns` (a column of ones is the unpenalised intercept; a constant column
/// otherwise carries nothing and gets 0): the coefficients and the condition number of the standardised
/// non-constant regressors.
fn ridge(target: &[f64], columns: &[&[f64]]) -> (Vec<f64>, f64) {
    let n = target.len();
    let intercept = columns.iter().position(|c| c.iter().all(|&v| v == 1.0));
    let mean = |c: &[f64]| c.iter().sum::<f64>() / n as f64;
    let mut keep = Vec::new();
    let mut scales = Vec::new();
    for (j, c) in columns.iter().enumerate() {
        if Some(j) == intercept {
            continue;
        }
        let sd = super::record::standard_deviation(c);
        if sd > 0.0 {
            keep.push(j);
            scales.push(sd);
        }
    }
    // Centre (the intercept absorbs the means) and standardise.
    let y_mean = if intercept.is_some() { mean(target) } else { 0.0 };
    let centres: Vec<f64> = keep
        .iter()
        .map(|&j| if intercept.is_some() { mean(columns[j]) } else { 0.0 })
        .collect();
    let x = DMatrix::from_fn(n, keep.len(), |i, k| (columns[keep[k]][i] - centres[k]) / scales[k]);
    let y = DVector::from_fn(n, |i, _| target[i] - y_mean);
    let svd = x.clone().svd(false, false);
    let cond = svd.singular_values.max() / svd.singular_values.min();
    let normal = x.transpose() * &x + DMatrix::identity(keep.len(), keep.len()) * (RIDGE * n as f64);
    let standardised = normal
        .cholesky()
        .map(|c| c.solve(&(x.transpose() * y)))
        .unwrap_or_else(|| DVector::zeros(keep.len()));
    let mut theta = vec![0.0; columns.len()];
    for (k, &j) in keep.iter().enumerate() {
        theta[j] = standardised[k] / scales[k];
    }
    if let Some(i) = intercept {
        let centre: f64 = keep.iter().zip(&centres).map(|(&j, c)| theta[j] * c).sum();
        theta[i] = y_mean - centre;
    }
    (theta, cond)
}

/// An output-error estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputError {
    /// The parameters.
    pub parameters: Vec<f64>,
    /// The scaled residuals' root mean square.
    pub residual_rms: f64,
    /// Residual evaluations Levenberg–Marquardt made.
    pub evaluations: usize,
    /// Whether it converged.
    pub converged: bool,
}

/// Output error: Levenberg–Marquardt (`levenberg-marquardt`, MINPACK's lmder) on the scaled output misfit from
/// `start`, with forward-difference sensitivities. None if the model diverges at the start.
pub fn output_error(data: &Data, start: &[f64]) -> Option<OutputError> {
    data.residuals(start)?;
    let problem = Problem {
        data,
        p: start.to_vec(),
        typical: start.iter().map(|v| v.abs()).collect(),
    };
    let (problem, report) = LevenbergMarquardt::new().with_patience(200).minimize(problem);
    let residuals = data.residuals(&problem.p)?;
    Some(OutputError {
        residual_rms: (residuals.iter().map(|r| r * r).sum::<f64>() / residuals.len() as f64).sqrt(),
        parameters: problem.p,
        evaluations: report.number_of_evaluations,
        converged: report.termination.was_successful(),
    })
}

/// The parameters' correlation matrix at `p` ((JᵀJ)⁻¹ of the output error's sensitivities J, scaled to a unit
/// diagonal) and the condition number of J with unit-norm columns: how far the record separates the parameters.
pub fn correlation(data: &Data, p: &[f64]) -> Option<(Vec<Vec<f64>>, f64)> {
    let problem = Problem {
        data,
        p: p.to_vec(),
        typical: p.iter().map(|v| v.abs()).collect(),
    };
    Some(correlation_and_condition(&problem.sensitivities()?))
}

/// The correlation of the parameters ((JᵀJ)⁻¹ scaled to a unit diagonal) and the condition number of J with
/// unit-norm columns.
fn correlation_and_condition(j: &DMatrix<f64>) -> (Vec<Vec<f64>>, f64) {
    let p = j.ncols();
    let mut scaled = j.clone();
    for mut column in scaled.column_iter_mut() {
        let norm = column.norm();
        if norm > 0.0 {
            column /= norm;
        }
    }
    let svd = scaled.clone().svd(false, false);
    let condition = svd.singular_values.max() / svd.singular_values.min();
    let info = scaled.transpose() * &scaled;
    let cov = info
        .pseudo_inverse(1e-14)
        .unwrap_or_else(|_| DMatrix::from_element(p, p, f64::NAN));
    let correlation = (0..p)
        .map(|a| {
            (0..p)
                .map(|b| cov[(a, b)] / (cov[(a, a)] * cov[(b, b)]).sqrt())
                .collect()
        })
        .collect();
    (correlation, condition)
}

/// The least-squares problem of output error for `levenberg-marquardt` (its nalgebra, 0.34).
struct Problem<'d, 'a> {
    data: &'d Data<'a>,
    p: Vec<f64>,
    typical: Vec<f64>,
}

impl Problem<'_, '_> {
    /// The Jacobian of the scaled residuals by forward differences (a relative step of 1e-7).
    fn sensitivities(&self) -> Option<DMatrix<f64>> {
        let base = self.data.residuals(&self.p)?;
        let mut j = DMatrix::zeros(base.len(), self.p.len());
        for i in 0..self.p.len() {
            let h = 1e-7 * self.p[i].abs().max(self.typical[i]).max(1e-9);
            let mut p = self.p.clone();
            p[i] += h;
            let shifted = self.data.residuals(&p)?;
            for (k, (a, b)) in shifted.iter().zip(&base).enumerate() {
                j[(k, i)] = (a - b) / h;
            }
        }
        Some(j)
    }
}

impl LeastSquaresProblem<f64, na::Dyn, na::Dyn> for Problem<'_, '_> {
    type ResidualStorage = na::VecStorage<f64, na::Dyn, na::U1>;
    type JacobianStorage = na::VecStorage<f64, na::Dyn, na::Dyn>;
    type ParameterStorage = na::VecStorage<f64, na::Dyn, na::U1>;

    fn set_params(&mut self, x: &na::DVector<f64>) {
        self.p = x.iter().copied().collect();
    }

    fn params(&self) -> na::DVector<f64> {
        na::DVector::from_column_slice(&self.p)
    }

    /// A trial step where the model diverges gets a misfit far above any fit's, so that the step is refused
    /// (Levenberg–Marquardt would stop at an unanswered step).
    fn residuals(&self) -> Option<na::DVector<f64>> {
        let misfit = self
            .data
            .residuals(&self.p)
            .unwrap_or_else(|| vec![DIVERGED_MISFIT; self.data.residual_count()]);
        Some(na::DVector::from_vec(misfit))
    }

    fn jacobian(&self) -> Option<na::DMatrix<f64>> {
        let j = self.sensitivities()?;
        Some(na::DMatrix::from_column_slice(j.nrows(), j.ncols(), j.as_slice()))
    }
}
