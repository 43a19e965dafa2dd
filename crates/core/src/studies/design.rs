//! The fin designer's optimiser (`dorsal design`, `dorsal.design` in Python): the fin variables (x, angle, area,
//! span, chords, sweep of the dorsal fin, the ventral fin, or a linked pair) within bounds that minimise or maximise
//! one scalar metric of a catalogue maneuver, subject to bounds on other metrics, derivative-free; and a
//! two-objective Pareto front. Method (`docs/design.md`):
//!
//! 1. a space-filling start: a scrambled Halton design of a quarter of the budget, run in parallel;
//! 2. Nelder–Mead (argmin's) from the best distinct starts, one per worker thread, in parallel, each in the unit
//!    cube of the variables (bounds by projection), the constraints as a static penalty, until its share of the
//!    budget is spent;
//! 3. the front: ε-constraint levels of the second objective (evenly between its extremes in the start), each a
//!    constrained problem of its own, and the non-dominated feasible points of every run made.
//!
//! Every run is kept (its variables, its metrics); the best is the best feasible run, never an extrapolation.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use argmin::core::{CostFunction, Executor};
use argmin::solver::neldermead::NelderMead;
use rand::{Rng, SeedableRng};
use rayon::prelude::*;

use crate::maneuvers::keywords::RunOptions;
use crate::maneuvers::standard::ScalarValue;
use crate::maneuvers::{Standard, StandardOutcome};
use crate::model::forces::Controls;
use crate::model::motion::{Model, State};
use crate::model::validation::OverrideError;
use crate::model::vehicle::{DorsalOverride, Vehicle, VehicleError};
use crate::simulator::Simulator;

/// The fin variables a design may vary, by keyword (the CLI's `--vary dorsal-x=…` with `-` for `_`), each with its
/// unit.
pub const VARIABLES: [(&str, &str); 14] = [
    ("dorsal_x", "m"),
    ("dorsal_angle", "deg"),
    ("dorsal_area", "m²"),
    ("dorsal_span", "m"),
    ("dorsal_root_chord", "m"),
    ("dorsal_tip_chord", "m"),
    ("dorsal_sweep", "deg"),
    ("ventral_x", "m"),
    ("ventral_angle", "deg"),
    ("ventral_area", "m²"),
    ("ventral_span", "m"),
    ("ventral_root_chord", "m"),
    ("ventral_tip_chord", "m"),
    ("ventral_sweep", "deg"),
];

/// Metrics a design computes beside the maneuver's own: the straight run's drag at the bare vehicle's steady speed
/// against the bare vehicle's (%), and the straight run's speed with the fins (m/s).
pub const DESIGN_METRICS: [&str; 2] = ["drag_increase_pct", "steady_speed_m_s"];

/// Most runs a design may make.
pub const MAX_BUDGET: usize = 100_000;

/// One varied fin variable and its bounds.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Variable {
    /// Its keyword (one of [`VARIABLES`]).
    pub name: String,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

/// Which way an objective goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Goal {
    /// Smaller is better.
    Minimize,
    /// Larger is better.
    Maximize,
}

/// An objective: a metric and its goal.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Objective {
    /// The metric (a scalar of the maneuver, a variable, or one of [`DESIGN_METRICS`]).
    pub metric: String,
    /// Its goal.
    pub goal: Goal,
}

/// A bound on a metric: `metric <= bound` (`at_most`) or `metric >= bound`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Constraint {
    /// The metric.
    pub metric: String,
    /// Whether the metric must be at most the bound (else at least).
    pub at_most: bool,
    /// The bound.
    pub bound: f64,
}

impl Constraint {
    /// Parses `METRIC<=BOUND` or `METRIC>=BOUND`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let (metric, at_most, bound) = if let Some((m, b)) = text.split_once("<=") {
            (m, true, b)
        } else if let Some((m, b)) = text.split_once(">=") {
            (m, false, b)
        } else {
            return Err(format!("`{text}`: expected METRIC<=BOUND or METRIC>=BOUND"));
        };
        let bound: f64 = bound
            .trim()
            .parse()
            .ok()
            .filter(|b: &f64| b.is_finite())
            .ok_or_else(|| format!("`{text}`: the bound `{}` is not a finite number", bound.trim()))?;
        Ok(Self {
            metric: metric.trim().to_string(),
            at_most,
            bound,
        })
    }

    /// How far a value breaks the bound (0 where it holds; unreached is infinitely far).
    fn violation(&self, value: Option<f64>) -> f64 {
        match value {
            Some(v) if self.at_most => (v - self.bound).max(0.0),
            Some(v) => (self.bound - v).max(0.0),
            None => f64::INFINITY,
        }
    }
}

/// What to design.
#[derive(Debug, Clone)]
pub struct DesignSpec {
    /// The maneuver run at every design (its parameters set, e.g. a 15° turn).
    pub standard: Standard,
    /// The run settings (DOF, sample rate, depth, current) applied to every run.
    pub options: RunOptions,
    /// The objective.
    pub objective: Objective,
    /// The varied variables.
    pub variables: Vec<Variable>,
    /// Bounds on other metrics.
    pub constraints: Vec<Constraint>,
    /// The runs the design may make.
    pub budget: usize,
    /// The seed of the start design.
    pub seed: u64,
    /// Vary the dorsal fin and a linked ventral copy of it together (the tuna's pair): each `dorsal_*` variable
    /// sets both fins.
    pub pair: bool,
    /// A second objective for a Pareto front against the first.
    pub second: Option<Objective>,
}

impl DesignSpec {
    /// The tightest turn: a 3-DOF turn at `rudder_deg` (10 Hz output) whose `radius_m` is minimised over
    /// `variables`, no constraint, seed 1, one fin, no second objective (the report's, the lab's and the tests'
    /// design; set the other fields after). Refused where the rudder is beyond the catalogue's range.
    pub fn tightest_turn(rudder_deg: f64, variables: Vec<Variable>, budget: usize) -> Result<Self, DesignError> {
        let mut standard = Standard::default_of("turn").expect("the catalogue has the turn");
        standard
            .set_parameter("rudder_deg", rudder_deg)
            .map_err(|e| DesignError::Variable {
                name: "rudder".into(),
                reason: e.reason,
            })?;
        standard.set_run_settings(crate::model::motion::Dof::Three, 10.0);
        Ok(Self {
            standard,
            options: RunOptions {
                sample_rate_hz: 10.0,
                ..RunOptions::default()
            },
            objective: Objective {
                metric: "radius_m".into(),
                goal: Goal::Minimize,
            },
            variables,
            constraints: Vec::new(),
            budget,
            seed: 1,
            pair: false,
            second: None,
        })
    }
}

impl Variable {
    /// A variable by its keyword (`dorsal_x`, …) and bounds.
    pub fn new(name: &str, min: f64, max: f64) -> Self {
        Self {
            name: name.into(),
            min,
            max,
        }
    }
}

/// Why a design cannot start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// A variable that is not a fin variable, or bounds that are not a range.
    #[error("{name}: {reason}")]
    Variable {
        /// The variable's keyword.
        name: String,
        /// Why.
        reason: String,
    },
    /// An objective or constraint names a metric the maneuver does not have.
    #[error("{metric}: not a metric of {maneuver} (one of {known})")]
    UnknownMetric {
        /// The name given.
        metric: String,
        /// The maneuver.
        maneuver: &'static str,
        /// The known names.
        known: String,
    },
    /// A budget too small for the variables, or above [`MAX_BUDGET`].
    #[error("budget {budget}: {reason}")]
    Budget {
        /// The budget.
        budget: usize,
        /// Why.
        reason: String,
    },
    /// The base vehicle is not valid.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    /// The maneuver does not run on the bare vehicle (its parameters do not fit it).
    #[error("the maneuver on the bare vehicle: {0}")]
    Bare(String),
    /// No run of the design was feasible.
    #[error(
        "no design of the {runs} runs met the constraints (or reached the metric): widen the bounds or the constraints"
    )]
    NoFeasible {
        /// The runs made.
        runs: usize,
    },
}

/// One run of a design: its variables and its metrics.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DesignPoint {
    /// The variables' values, by keyword.
    pub variables: BTreeMap<String, f64>,
    /// The maneuver's scalars and the design metrics (null where the run did not reach one).
    pub metrics: BTreeMap<String, Option<f64>>,
    /// Whether every constraint holds.
    pub feasible: bool,
}

/// A design's outcome.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Design {
    /// The maneuver's key.
    pub maneuver: &'static str,
    /// The objective.
    pub objective: Objective,
    /// The second objective of the front, if any (absent without one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub second: Option<Objective>,
    /// The variables and bounds.
    pub variables: Vec<Variable>,
    /// The constraints.
    pub constraints: Vec<Constraint>,
    /// Whether the dorsal variables set a linked pair.
    pub pair: bool,
    /// The best feasible run.
    pub best: DesignPoint,
    /// The bare vehicle's metrics (its fins retracted, the ventral removed).
    pub bare: BTreeMap<String, Option<f64>>,
    /// The runs made (maneuver runs; designs the vehicle refuses are not runs).
    pub runs: usize,
    /// The budget given.
    pub budget: usize,
    /// The seed.
    pub seed: u64,
    /// The Pareto front (feasible, non-dominated in the two objectives), sorted by the first; empty without a second
    /// objective.
    pub front: Vec<DesignPoint>,
    /// Every run, in the order made.
    #[serde(skip)]
    pub history: Vec<DesignPoint>,
}

/// The metrics of one run of the maneuver: its scalars (the sweep's columns), then every other number at the top of
/// its `--json` (`energy_j`, …).
fn outcome_metrics(standard: &Standard, outcome: &StandardOutcome) -> BTreeMap<String, Option<f64>> {
    let mut metrics = BTreeMap::new();
    if let Some(primary) = outcome.runs.first() {
        for s in standard.scalars(primary.run.result()) {
            let value = match s.value {
                ScalarValue::Number { value, .. } => value,
                ScalarValue::Flag(b) => Some(f64::from(u8::from(b))),
            };
            metrics.insert(s.name.to_string(), value);
        }
    }
    if let Some(object) = outcome.json.as_object() {
        for (key, value) in object {
            if let Some(v) = value.as_f64() {
                metrics.entry(key.clone()).or_insert(Some(v));
            }
        }
    }
    metrics
}

/// The vehicle of one design: the base with the variables' values as fin changes (a pair mirrors the dorsal's to a
/// linked ventral fin).
pub fn design_vehicle(base: &Vehicle, values: &BTreeMap<String, f64>, pair: bool) -> Result<Vehicle, OverrideError> {
    let mut change = DorsalOverride::default();
    for (name, &value) in values {
        set_variable(&mut change, name, value);
        if pair {
            if let Some(own) = name.strip_prefix("dorsal_") {
                if own != "angle" {
                    set_variable(&mut change, &format!("ventral_{own}"), value);
                }
            }
        }
    }
    if pair {
        change.ventral.linked = true;
        if change.x_m.is_none() {
            // The pair stands at one x: the dorsal fin's.
            change.x_m = Some(base.dorsal_fin.x_m);
        }
        change.ventral.x_m = change.ventral.x_m.or(change.x_m);
    } else if change == DorsalOverride::default() {
        change.x_m = Some(base.dorsal_fin.x_m);
    }
    change.apply_given(base)
}

/// Sets one variable of a fin change (a keyword of [`VARIABLES`]).
pub(crate) fn set_variable(change: &mut DorsalOverride, name: &str, value: f64) {
    let v = Some(value);
    match name {
        "dorsal_x" => change.x_m = v,
        "dorsal_angle" => change.angle_deg = v,
        "dorsal_area" => change.area_m2 = v,
        "dorsal_span" => change.planform.span_m = v,
        "dorsal_root_chord" => change.planform.root_chord_m = v,
        "dorsal_tip_chord" => change.planform.tip_chord_m = v,
        "dorsal_sweep" => change.planform.sweep_deg = v,
        "ventral_x" => change.ventral.x_m = v,
        "ventral_angle" => change.ventral.angle_deg = v,
        "ventral_area" => change.ventral.area_m2 = v,
        "ventral_span" => change.ventral.planform.span_m = v,
        "ventral_root_chord" => change.ventral.planform.root_chord_m = v,
        "ventral_tip_chord" => change.ventral.planform.tip_chord_m = v,
        "ventral_sweep" => change.ventral.planform.sweep_deg = v,
        _ => unreachable!("variables are checked against VARIABLES"),
    }
}

/// `drag_increase_pct` of `vehicle` against the bare `base`: the straight run's drag at the bare vehicle's steady
/// speed, the fins at their angles, in % over the bare vehicle's.
pub fn drag_increase_pct(bare: &Model, vehicle: &Model) -> f64 {
    let speed = bare.steady_speed_m_s();
    let reference = straight_drag_n(bare, speed);
    100.0 * (straight_drag_n(vehicle, speed) - reference) / reference
}

/// The straight run's drag (N) of `model` at `speed_m_s`, its fins at their file's angles, no thrust: −ΣX.
fn straight_drag_n(model: &Model, speed_m_s: f64) -> f64 {
    let controls = Controls {
        thrust_fraction: 0.0,
        ..model.controls(0.0)
    };
    -model.forces(&State::straight(speed_m_s), &controls).total()[0]
}

/// The runs of a design, counted and kept.
struct Evaluator<'a> {
    spec: &'a DesignSpec,
    base: &'a Vehicle,
    bare: &'a Model,
    runs: AtomicUsize,
    /// Every run with its tag (the search that made it, its place in that search), sorted by it at the end so that
    /// the history does not depend on the threads' timing.
    history: Mutex<Vec<((usize, usize), DesignPoint)>>,
}

impl Evaluator<'_> {
    /// Runs the design at `values` (in the variables' units); `None` where the vehicle refuses it (not a run) or
    /// the budget is spent.
    fn evaluate(&self, values: &[f64], tag: (usize, usize)) -> Option<DesignPoint> {
        if self.spent() {
            return None;
        }
        let named: BTreeMap<String, f64> = self
            .spec
            .variables
            .iter()
            .zip(values)
            .map(|(v, &x)| (v.name.clone(), x))
            .collect();
        let vehicle = design_vehicle(self.base, &named, self.spec.pair).ok()?;
        let simulator = Simulator::new(vehicle).ok()?;
        if self.runs.fetch_add(1, Ordering::SeqCst) >= self.spec.budget {
            self.runs.fetch_sub(1, Ordering::SeqCst);
            return None;
        }
        let mut metrics = match self.spec.standard.run_with(&simulator, &self.spec.options) {
            Ok(outcome) => outcome_metrics(&self.spec.standard, &outcome),
            Err(_) => BTreeMap::new(),
        };
        let model = simulator.model();
        metrics.insert("drag_increase_pct".into(), Some(drag_increase_pct(self.bare, model)));
        metrics.insert("steady_speed_m_s".into(), Some(model.steady_speed_m_s()));
        for (name, value) in &named {
            metrics.insert(name.clone(), Some(*value));
        }
        let feasible = self
            .spec
            .constraints
            .iter()
            .all(|c| c.violation(metrics.get(&c.metric).copied().flatten()) == 0.0)
            && metrics.get(&self.spec.objective.metric).copied().flatten().is_some();
        let point = DesignPoint {
            variables: named,
            metrics,
            feasible,
        };
        self.history.lock().expect("no run panics").push((tag, point.clone()));
        Some(point)
    }

    fn spent(&self) -> bool {
        self.runs.load(Ordering::SeqCst) >= self.spec.budget
    }
}

/// The cost of a design that is refused, does not reach the metric or comes after the budget is spent: finite, so
/// that the simplex's statistics stay numbers.
const WORST_COST: f64 = 1e300;

/// The penalised cost of a point (minimised): the objective (negated to maximise) plus a static penalty of the
/// constraints' violations scaled by `scale` (the objective's spread in the start), `extra` the ε bound of a front.
fn cost(point: &DesignPoint, objective: &Objective, constraints: &[Constraint], scale: f64) -> f64 {
    let Some(value) = point.metrics.get(&objective.metric).copied().flatten() else {
        return f64::INFINITY;
    };
    let signed = match objective.goal {
        Goal::Minimize => value,
        Goal::Maximize => -value,
    };
    let violation: f64 = constraints
        .iter()
        .map(|c| c.violation(point.metrics.get(&c.metric).copied().flatten()) / c.bound.abs().max(1e-9))
        .sum();
    if violation.is_infinite() {
        return f64::INFINITY;
    }
    signed + 1e3 * scale * violation
}

/// The signed objective of a feasible point (smaller is better).
fn signed_objective(point: &DesignPoint, objective: &Objective) -> Option<f64> {
    let v = point.metrics.get(&objective.metric).copied().flatten()?;
    Some(match objective.goal {
        Goal::Minimize => v,
        Goal::Maximize => -v,
    })
}

/// A Nelder–Mead problem in the unit cube: a point is projected on the cube and scaled to the variables' bounds.
struct UnitCube<'a, 'b> {
    evaluator: &'a Evaluator<'b>,
    objective: &'a Objective,
    constraints: &'a [Constraint],
    scale: f64,
    /// The runs this search may make (a fixed share, so that parallel searches are deterministic).
    allowance: usize,
    /// The runs it made.
    used: AtomicUsize,
    /// Its tag among the searches.
    task: usize,
}

impl CostFunction for UnitCube<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, unit: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        // A spent budget, a design the vehicle refuses: the worst finite cost (argmin's simplex needs numbers; the
        // search runs out of iterations at once, making no more runs).
        if self.used.load(Ordering::SeqCst) >= self.allowance {
            return Ok(WORST_COST);
        }
        let values = scaled(&self.evaluator.spec.variables, unit);
        let tag = (self.task, self.used.load(Ordering::SeqCst));
        Ok(self.evaluator.evaluate(&values, tag).map_or(WORST_COST, |p| {
            self.used.fetch_add(1, Ordering::SeqCst);
            cost(&p, self.objective, self.constraints, self.scale).min(WORST_COST)
        }))
    }
}

/// The unit-cube point `unit`, projected on the cube, in the variables' units.
fn scaled(variables: &[Variable], unit: &[f64]) -> Vec<f64> {
    variables
        .iter()
        .zip(unit)
        .map(|(v, &u)| v.min + u.clamp(0.0, 1.0) * (v.max - v.min))
        .collect()
}

/// The point's position in the unit cube.
fn unit_of(variables: &[Variable], point: &DesignPoint) -> Vec<f64> {
    variables
        .iter()
        .map(|v| (point.variables[&v.name] - v.min) / (v.max - v.min))
        .collect()
}

/// The first `count` points of a Halton sequence in `dims` dimensions, each coordinate shifted by a random offset
/// (Cranley–Patterson rotation, seeded): a space-filling start.
fn halton(count: usize, dims: usize, seed: u64) -> Vec<Vec<f64>> {
    const PRIMES: [u32; 14] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let shifts: Vec<f64> = (0..dims).map(|_| rng.random::<f64>()).collect();
    (1..=count)
        .map(|i| {
            (0..dims)
                .map(|d| {
                    let base = f64::from(PRIMES[d]);
                    let (mut f, mut r, mut n) = (1.0, 0.0, i as f64);
                    while n > 0.0 {
                        f /= base;
                        r += f * (n % base);
                        n = (n / base).floor();
                    }
                    (r + shifts[d]).fract()
                })
                .collect()
        })
        .collect()
}

/// Nelder–Mead from `start` (unit cube) with an initial simplex of edge `edge`, until the budget is spent or the
/// simplex has collapsed.
fn local_search(problem: UnitCube<'_, '_>, start: &[f64], edge: f64) {
    let mut simplex = vec![start.to_vec()];
    for d in 0..start.len() {
        let mut vertex = start.to_vec();
        // Step inward from a bound, so the simplex does not collapse on it.
        vertex[d] = if start[d] + edge <= 1.0 {
            start[d] + edge
        } else {
            start[d] - edge
        };
        simplex.push(vertex);
    }
    let Ok(solver) = NelderMead::new(simplex).with_sd_tolerance(1e-10) else {
        return;
    };
    // Every iteration makes at least one run until the budget is spent: the budget bounds the iterations.
    let iterations = 2 * problem.allowance as u64 + 10;
    let _ = Executor::new(problem, solver)
        .configure(|s| s.max_iters(iterations))
        .run();
}

/// Runs the design on `base`.
pub fn design(base: &Vehicle, spec: &DesignSpec) -> Result<Design, DesignError> {
    check(spec)?;
    let bare_vehicle = base.without_fins();
    let bare = Simulator::new(bare_vehicle)?;
    let bare_outcome = spec
        .standard
        .run_with(&bare, &spec.options)
        .map_err(|e| DesignError::Bare(e.to_string()))?;
    let mut bare_metrics = outcome_metrics(&spec.standard, &bare_outcome);
    let mut known: Vec<String> = bare_metrics.keys().cloned().collect();
    known.extend(DESIGN_METRICS.iter().map(|s| s.to_string()));
    known.extend(VARIABLES.iter().map(|(v, _)| v.to_string()));
    for metric in std::iter::once(&spec.objective.metric)
        .chain(spec.second.iter().map(|s| &s.metric))
        .chain(spec.constraints.iter().map(|c| &c.metric))
    {
        if !known.contains(metric) {
            return Err(DesignError::UnknownMetric {
                metric: metric.clone(),
                maneuver: spec.standard.key(),
                known: known.join(", "),
            });
        }
    }
    let bare_speed_m_s = bare.model().steady_speed_m_s();
    let evaluator = Evaluator {
        spec,
        base,
        bare: bare.model(),
        runs: AtomicUsize::new(0),
        history: Mutex::new(Vec::new()),
    };
    let dims = spec.variables.len();
    let mut problems: Vec<(Objective, Vec<Constraint>)> = vec![(spec.objective.clone(), spec.constraints.clone())];
    // 1. The start: a quarter of the budget (at least 4 per variable), space-filling, in parallel.
    let start_count = (spec.budget / 4).max(4 * dims).min(spec.budget);
    halton(start_count, dims, spec.seed)
        .par_iter()
        .enumerate()
        .for_each(|(k, unit)| {
            evaluator.evaluate(&scaled(&spec.variables, unit), (0, k));
        });
    let start: Vec<DesignPoint> = sorted(&evaluator.history.lock().expect("no run panics"));
    let spread = |objective: &Objective| {
        let values: Vec<f64> = start.iter().filter_map(|p| signed_objective(p, objective)).collect();
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        if hi > lo {
            hi - lo
        } else {
            1.0
        }
    };
    if let Some(second) = &spec.second {
        // 3. ε-constraint levels of the second objective between its extremes in the start.
        let values: Vec<f64> = start
            .iter()
            .filter(|p| p.feasible)
            .filter_map(|p| p.metrics.get(&second.metric).copied().flatten())
            .collect();
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        if lo.is_finite() && hi > lo {
            for k in 1..FRONT_LEVELS {
                let level = lo + (hi - lo) * k as f64 / FRONT_LEVELS as f64;
                let mut constraints = spec.constraints.clone();
                constraints.push(Constraint {
                    metric: second.metric.clone(),
                    at_most: second.goal == Goal::Minimize,
                    bound: level,
                });
                problems.push((spec.objective.clone(), constraints));
            }
        }
    }
    // 2. Local searches: per problem, from its best distinct starts, one per thread, in parallel.
    let threads = rayon::current_num_threads().max(1);
    let tasks: Vec<(usize, Vec<f64>)> = problems
        .iter()
        .enumerate()
        .flat_map(|(i, (objective, constraints))| {
            let scale = spread(objective);
            let mut ranked: Vec<&DesignPoint> = start.iter().collect();
            ranked.sort_by(|a, b| {
                cost(a, objective, constraints, scale).total_cmp(&cost(b, objective, constraints, scale))
            });
            let mut chosen: Vec<Vec<f64>> = Vec::new();
            for p in ranked {
                let unit = unit_of(&spec.variables, p);
                // Distinct basins: starts at least a tenth of the cube's diagonal apart.
                if chosen.iter().all(|c| distance(c, &unit) > 0.1 * (dims as f64).sqrt()) {
                    chosen.push(unit);
                }
                if chosen.len() == threads.min(2) {
                    break;
                }
            }
            chosen.into_iter().map(move |u| (i, u))
        })
        .collect();
    let share = (spec.budget - evaluator.runs.load(Ordering::SeqCst)) / tasks.len().max(1);
    tasks.par_iter().enumerate().for_each(|(task, (i, unit))| {
        let (objective, constraints) = &problems[*i];
        local_search(
            UnitCube {
                evaluator: &evaluator,
                objective,
                constraints,
                scale: spread(objective),
                allowance: share,
                used: AtomicUsize::new(0),
                task: 1 + task,
            },
            unit,
            0.15,
        );
    });
    // Leftover budget (every search converged early): more local searches from the best so far, one at a time.
    let mut restarts = 0;
    while !evaluator.spent() && restarts < 8 {
        restarts += 1;
        let history = sorted(&evaluator.history.lock().expect("no run panics"));
        let Some(best) = best_of(&history, &spec.objective) else {
            break;
        };
        let before = evaluator.runs.load(Ordering::SeqCst);
        local_search(
            UnitCube {
                evaluator: &evaluator,
                objective: &spec.objective,
                constraints: &spec.constraints,
                scale: spread(&spec.objective),
                allowance: spec.budget - before,
                used: AtomicUsize::new(0),
                task: 1 + tasks.len() + restarts as usize,
            },
            &unit_of(&spec.variables, &best),
            0.05 / f64::from(restarts),
        );
        if evaluator.runs.load(Ordering::SeqCst) == before {
            break;
        }
    }
    let history = sorted(&evaluator.history.into_inner().expect("no run panics"));
    let runs = evaluator.runs.load(Ordering::SeqCst);
    let best = best_of(&history, &spec.objective).ok_or(DesignError::NoFeasible { runs })?;
    let front = spec
        .second
        .as_ref()
        .map(|second| pareto_front(&history, &spec.objective, second))
        .unwrap_or_default();
    bare_metrics.insert("drag_increase_pct".into(), Some(0.0));
    bare_metrics.insert("steady_speed_m_s".into(), Some(bare_speed_m_s));
    Ok(Design {
        maneuver: spec.standard.key(),
        objective: spec.objective.clone(),
        second: spec.second.clone(),
        variables: spec.variables.clone(),
        constraints: spec.constraints.clone(),
        pair: spec.pair,
        best,
        bare: bare_metrics,
        runs,
        budget: spec.budget,
        seed: spec.seed,
        front,
        history,
    })
}

/// The ε levels of a front (the unconstrained problem and `FRONT_LEVELS − 1` bounds of the second objective).
const FRONT_LEVELS: usize = 6;

/// The runs in the order of their tags.
fn sorted(tagged: &[((usize, usize), DesignPoint)]) -> Vec<DesignPoint> {
    let mut list: Vec<&((usize, usize), DesignPoint)> = tagged.iter().collect();
    list.sort_by_key(|(tag, _)| *tag);
    list.into_iter().map(|(_, p)| p.clone()).collect()
}

/// Euclidean distance in the unit cube.
fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

/// The best feasible point of `history` (the first of equals).
fn best_of(history: &[DesignPoint], objective: &Objective) -> Option<DesignPoint> {
    history
        .iter()
        .filter(|p| p.feasible)
        .filter_map(|p| signed_objective(p, objective).map(|v| (v, p)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, p)| p.clone())
}

/// The feasible points of `history` that no other feasible point ε-dominates in the two objectives (ε a thousandth
/// of each one's spread), sorted by the first.
pub fn pareto_front(history: &[DesignPoint], first: &Objective, second: &Objective) -> Vec<DesignPoint> {
    let scored: Vec<(f64, f64, &DesignPoint)> = history
        .iter()
        .filter(|p| p.feasible)
        .filter_map(|p| Some((signed_objective(p, first)?, signed_objective(p, second)?, p)))
        .collect();
    // ε-dominance, ε a thousandth of each objective's spread: a point better by less than that in one objective
    // does not keep a point that is clearly worse in the other on the front.
    let spread = |k: usize| {
        let values = scored.iter().map(|p| if k == 0 { p.0 } else { p.1 });
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
        1e-3 * (hi - lo).max(0.0)
    };
    let (e1, e2) = (spread(0), spread(1));
    let mut front: Vec<(f64, f64, &DesignPoint)> = scored
        .iter()
        .filter(|(a, b, _)| {
            !scored
                .iter()
                .any(|(c, d, _)| *c <= a + e1 && *d <= b + e2 && (*c < a - e1 || *d < b - e2))
        })
        .copied()
        .collect();
    front.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
    front.dedup_by(|x, y| x.0 == y.0 && x.1 == y.1);
    front.into_iter().map(|(_, _, p)| p.clone()).collect()
}

/// The spec's own checks: known variables with bounds, a budget the start can use.
fn check(spec: &DesignSpec) -> Result<(), DesignError> {
    if spec.variables.is_empty() {
        return Err(DesignError::Variable {
            name: "vary".into(),
            reason: format!(
                "give at least one variable (one of {})",
                VARIABLES.map(|v| v.0).join(", ")
            ),
        });
    }
    for (i, v) in spec.variables.iter().enumerate() {
        if !VARIABLES.iter().any(|(name, _)| *name == v.name) {
            return Err(DesignError::Variable {
                name: v.name.clone(),
                reason: format!("not a fin variable (one of {})", VARIABLES.map(|v| v.0).join(", ")),
            });
        }
        if spec.variables[..i].iter().any(|w| w.name == v.name) {
            return Err(DesignError::Variable {
                name: v.name.clone(),
                reason: "given twice".into(),
            });
        }
        if !(v.min.is_finite() && v.max.is_finite() && v.min < v.max) {
            return Err(DesignError::Variable {
                name: v.name.clone(),
                reason: format!("bounds {}:{}: expected MIN:MAX with MIN < MAX", v.min, v.max),
            });
        }
        if spec.pair && v.name.starts_with("ventral_") {
            return Err(DesignError::Variable {
                name: v.name.clone(),
                reason: "a pair's ventral fin follows the dorsal's variables: vary dorsal_* only".into(),
            });
        }
    }
    let least = 4 * spec.variables.len() + spec.variables.len() + 1;
    if spec.budget < least || spec.budget > MAX_BUDGET {
        return Err(DesignError::Budget {
            budget: spec.budget,
            reason: format!("allowed {least} (a start of 4 runs per variable and a simplex) to {MAX_BUDGET} runs"),
        });
    }
    Ok(())
}
