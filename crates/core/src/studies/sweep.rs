//! Sweeps of maneuvers (turning circles by default, any standard maneuver with swept parameters) over any product
//! of rudder angle, dorsal-fin angle, x and area, the fins' planforms and the ventral fin, the area ratios of the thesis's Table 5 and the maneuver's own
//! parameters, in uniform currents of any speeds and directions, run in parallel.

use std::collections::HashMap;

use rayon::prelude::*;

use crate::engine::current::Current;
use crate::engine::RunError;
use crate::model::forces::ForceBreakdown;
use crate::model::motion::{Model, ModelError};
use crate::model::vehicle::{DorsalOverride, Vehicle, VehicleError, VentralOverride};
use crate::simulator::Simulator;

use crate::maneuvers::turn::{run_turn, Turn, TurnSpec};
use crate::maneuvers::turn_metrics::TurnMetrics;
use crate::maneuvers::{ParameterError, Standard};

/// Most runs one sweep may ask for (and most values one range may give).
pub const MAX_RUNS: usize = 200_000;

/// Parses a range `START:STOP:STEP` (inclusive of STOP within rounding, STEP > 0, STOP ≥ START), a list `a,b,c`
/// or a single number; the error says what is wrong with the text.
pub fn parse_range(text: &str) -> Result<Vec<f64>, String> {
    let number = crate::format::parse_finite;
    let values = if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            return Err("a range is START:STOP:STEP".into());
        }
        let (start, stop, step) = (number(parts[0])?, number(parts[1])?, number(parts[2])?);
        if step <= 0.0 {
            return Err("STEP must be greater than 0".into());
        }
        if stop < start {
            return Err("STOP is below START (the sweep would be empty)".into());
        }
        // Counted in floating point first: a tiny STEP must not overflow the count.
        let count = ((stop - start) / step + 1e-9).floor() + 1.0;
        if count.is_nan() || count > MAX_RUNS as f64 {
            return Err(format!(
                "{count:.3e} values, at most {MAX_RUNS} (STEP {step:e} is too small)"
            ));
        }
        let count = count as usize;
        // Rounded to 12 decimals so that 0:0.4:0.1 gives 0.3, not 0.30000000000000004.
        (0..count)
            .map(|i| ((start + i as f64 * step) * 1e12).round() / 1e12)
            .collect()
    } else {
        text.split(',').map(number).collect::<Result<Vec<_>, _>>()?
    };
    if values.is_empty() {
        return Err("empty sweep".into());
    }
    Ok(values)
}

/// The axes of a sweep; `None` leaves that parameter to the vehicle file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SweepAxes {
    /// Rudder angles (deg).
    pub rudder_deg: Vec<f64>,
    /// Dorsal-fin angles (deg).
    pub dorsal_angle_deg: Option<Vec<f64>>,
    /// Dorsal-fin centre x (m).
    pub dorsal_x_m: Option<Vec<f64>>,
    /// Dorsal-fin areas (m²).
    pub dorsal_area_m2: Option<Vec<f64>>,
    /// Dorsal-fin area as a multiple of one rudder fin's area (Table 5).
    pub dorsal_area_ratio: Option<Vec<f64>>,
    /// Rudder area as a multiple of the vehicle file's (Table 5); the span is kept, the chord scales.
    pub rudder_area_ratio: Option<Vec<f64>>,
    /// The swept maneuver's own parameters ([`crate::maneuvers::Swept::SWEPT`]), the first varying fastest; a parameter
    /// not here keeps the maneuver's value.
    pub parameters: Vec<ParameterAxis>,
    /// The uniform currents the maneuver runs in (every speed with every direction); `None`: still water.
    pub current: Option<CurrentAxis>,
    /// The waves every point runs in (docs/waves.md); `None`: a calm sea.
    pub waves: Option<crate::waves::SeaState>,
    /// The fins' planforms and the ventral fin ([`FIN_AXES`]), the first varying fastest, all of them slower than
    /// the maneuver's parameters.
    pub fins: Vec<FinAxis>,
    /// The ventral fin at every point: linked to the dorsal fin or removed (applied with each point's fin
    /// variables, so that a linked copy is made of the point's dorsal fin).
    pub ventral: VentralOverride,
}

/// The fin variables a sweep varies beside the dorsal fin's angle, x and area: the planforms and the ventral
/// (anal) fin, by their keywords (the design's, [`super::design::VARIABLES`]) with their columns in the rows.
pub const FIN_AXES: [(&str, &str); 11] = [
    ("dorsal_span", "dorsal_span_m"),
    ("dorsal_root_chord", "dorsal_root_chord_m"),
    ("dorsal_tip_chord", "dorsal_tip_chord_m"),
    ("dorsal_sweep", "dorsal_sweep_deg"),
    ("ventral_x", "ventral_x_m"),
    ("ventral_angle", "ventral_angle_deg"),
    ("ventral_area", "ventral_area_m2"),
    ("ventral_span", "ventral_span_m"),
    ("ventral_root_chord", "ventral_root_chord_m"),
    ("ventral_tip_chord", "ventral_tip_chord_m"),
    ("ventral_sweep", "ventral_sweep_deg"),
];

/// What tells one sweep point's vehicle from another's: the bits of its fin's x, area, angle, area ratio, rudder
/// area ratio and fin variables.
pub type VehicleKey = [u64; 5 + FIN_AXES.len()];

/// The values of one fin variable of [`FIN_AXES`].
#[derive(Debug, Clone, PartialEq)]
pub struct FinAxis {
    /// Its keyword (`dorsal_span`).
    pub name: &'static str,
    /// Its values.
    pub values: Vec<f64>,
}

impl FinAxis {
    /// Its column in the rows (`dorsal_span_m`).
    pub fn column(&self) -> &'static str {
        FIN_AXES
            .iter()
            .find(|(name, _)| *name == self.name)
            .map(|(_, column)| *column)
            .expect("a fin axis is one of FIN_AXES")
    }
}

/// The uniform currents of a sweep: every speed with every direction.
#[derive(Debug, Clone, PartialEq)]
pub struct CurrentAxis {
    /// Speeds (m/s).
    pub speeds_m_s: Vec<f64>,
    /// Directions the water flows toward (deg clockwise from north = x).
    pub directions_deg: Vec<f64>,
}

impl CurrentAxis {
    /// Every (speed, direction), the speed varying fastest.
    fn combinations(&self) -> Vec<[f64; 2]> {
        self.directions_deg
            .iter()
            .flat_map(|&d| self.speeds_m_s.iter().map(move |&s| [s, d]))
            .collect()
    }

    /// Whether it varies (more than one speed or direction).
    fn varies(&self) -> bool {
        self.speeds_m_s.len() * self.directions_deg.len() > 1
    }
}

/// Most maneuver parameters one sweep varies at once.
pub const MAX_SWEPT_PARAMETERS: usize = 4;

/// The values of one of the swept maneuver's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterAxis {
    /// Its field name (`switch_deg`).
    pub field: &'static str,
    /// Its values.
    pub values: Vec<f64>,
}

impl ParameterAxis {
    /// Its name in a point's path: the field without its unit (`switch_deg` is `switch`).
    fn path_name(&self) -> &'static str {
        ["_deg", "_s", "_m", "_hz"]
            .iter()
            .find_map(|unit| self.field.strip_suffix(unit))
            .unwrap_or(self.field)
    }
}

/// One point of a sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepPoint {
    /// Position in the sweep (0-based, rudder angle varying fastest).
    pub index: usize,
    /// Rudder angle (deg).
    pub rudder_deg: f64,
    /// Dorsal-fin changes (any given value deploys the fin).
    pub dorsal: DorsalOverride,
    /// Dorsal area as a multiple of the rudder fin's area, if swept that way.
    pub dorsal_area_ratio: Option<f64>,
    /// Rudder area multiple (1 = the vehicle file's).
    pub rudder_area_ratio: f64,
    /// The maneuver's own parameters, in the order of [`SweepAxes::parameters`].
    pub parameters: [f64; MAX_SWEPT_PARAMETERS],
    /// The uniform current, [speed (m/s), direction it flows toward (deg)]; `None`: still water.
    pub current: Option<[f64; 2]>,
    /// The fin variables' values, in the order of [`SweepAxes::fins`] (also set in `dorsal`).
    pub fins: [f64; FIN_AXES.len()],
}

impl SweepAxes {
    /// How many points [`SweepAxes::points`] would make, counted in floating point without making them (a product
    /// of long axes must be refused before it is built).
    pub fn count(&self) -> f64 {
        let opt = |axis: &Option<Vec<f64>>| axis.as_ref().map_or(1, Vec::len);
        [
            self.rudder_deg.len(),
            opt(&self.dorsal_angle_deg),
            opt(&self.dorsal_x_m),
            opt(&self.dorsal_area_m2),
            opt(&self.dorsal_area_ratio),
            opt(&self.rudder_area_ratio),
        ]
        .into_iter()
        .chain(self.parameters.iter().map(|a| a.values.len()))
        .chain(self.current.iter().map(|c| c.speeds_m_s.len() * c.directions_deg.len()))
        .chain(self.fins.iter().map(|a| a.values.len()))
        .map(|n| n as f64)
        .product()
    }

    /// Every combination, rudder angle varying fastest.
    pub fn points(&self) -> Vec<SweepPoint> {
        let opt = |axis: &Option<Vec<f64>>| -> Vec<Option<f64>> {
            axis.as_ref()
                .map_or(vec![None], |values| values.iter().copied().map(Some).collect())
        };
        let mut points = Vec::new();
        let currents: Vec<Option<[f64; 2]>> = self
            .current
            .as_ref()
            .map_or(vec![None], |c| c.combinations().into_iter().map(Some).collect());
        for current in currents {
            for (fins, fin_change) in self.fin_combinations() {
                for parameters in self.parameter_combinations() {
                    for rudder_ratio in opt(&self.rudder_area_ratio) {
                        for area in opt(&self.dorsal_area_m2) {
                            for area_ratio in opt(&self.dorsal_area_ratio) {
                                for x in opt(&self.dorsal_x_m) {
                                    for angle in opt(&self.dorsal_angle_deg) {
                                        for &rudder in &self.rudder_deg {
                                            points.push(SweepPoint {
                                                index: points.len(),
                                                rudder_deg: rudder,
                                                dorsal: DorsalOverride {
                                                    x_m: x,
                                                    area_m2: area,
                                                    angle_deg: angle,
                                                    ..fin_change
                                                },
                                                dorsal_area_ratio: area_ratio,
                                                rudder_area_ratio: rudder_ratio.unwrap_or(1.0),
                                                parameters,
                                                current,
                                                fins,
                                            });
                                        }
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        points
    }

    /// Every combination of the fin variables, the first varying fastest: the values and the fin change they make.
    fn fin_combinations(&self) -> Vec<([f64; FIN_AXES.len()], DorsalOverride)> {
        let fixed = DorsalOverride {
            ventral: self.ventral,
            ..DorsalOverride::default()
        };
        let mut combinations = vec![([0.0; FIN_AXES.len()], fixed)];
        for (i, axis) in self.fins.iter().enumerate() {
            combinations = axis
                .values
                .iter()
                .flat_map(|&v| {
                    combinations.iter().map(move |(values, change)| {
                        let (mut values, mut change) = (*values, *change);
                        values[i] = v;
                        super::design::set_variable(&mut change, axis.name, v);
                        (values, change)
                    })
                })
                .collect();
        }
        combinations
    }

    /// Every combination of the maneuver's parameters, the first varying fastest.
    fn parameter_combinations(&self) -> Vec<[f64; MAX_SWEPT_PARAMETERS]> {
        assert!(
            self.parameters.len() <= MAX_SWEPT_PARAMETERS,
            "a sweep varies at most {MAX_SWEPT_PARAMETERS} maneuver parameters"
        );
        let mut combinations = vec![[0.0; MAX_SWEPT_PARAMETERS]];
        for (i, axis) in self.parameters.iter().enumerate() {
            combinations = axis
                .values
                .iter()
                .flat_map(|&v| {
                    combinations.iter().map(move |c| {
                        let mut c = *c;
                        c[i] = v;
                        c
                    })
                })
                .collect();
        }
        combinations
    }
}

impl SweepPoint {
    /// The standard maneuver of this point: `base` with the point's rudder angle and parameters.
    pub fn standard(&self, base: &Standard, axes: &SweepAxes) -> Result<Standard, ParameterError> {
        let mut standard = base.clone();
        standard.set_parameter("rudder_deg", self.rudder_deg)?;
        for (axis, &value) in axes.parameters.iter().zip(&self.parameters) {
            standard.set_parameter(axis.field, value)?;
        }
        Ok(standard)
    }

    /// The uniform current of this point (`None`: still water).
    pub fn current(&self) -> Option<Current> {
        self.current
            .map(|[speed, direction]| Current::uniform(speed, direction))
    }

    /// The vehicle of this point: the base with the rudder scaled and the dorsal changes applied.
    pub fn vehicle(&self, base: &Vehicle) -> Result<Vehicle, VehicleError> {
        let mut vehicle = base.clone();
        vehicle.rudder.area_m2 *= self.rudder_area_ratio;
        let mut dorsal = self.dorsal;
        if let Some(ratio) = self.dorsal_area_ratio {
            dorsal.area_m2 = Some(ratio * base.rudder.area_m2);
        }
        dorsal.apply(&vehicle)
    }

    /// An entity-path-friendly name of this point, naming the swept axes (`rudder_10/fin_-10/x_0.15`).
    pub fn path(&self, axes: &SweepAxes) -> String {
        let mut parts = vec![format!("rudder_{}", self.rudder_deg)];
        let d = &self.dorsal;
        if let (Some(_), Some(a)) = (&axes.dorsal_angle_deg, d.angle_deg) {
            parts.push(format!("fin_{a}"));
        }
        if let (Some(_), Some(x)) = (&axes.dorsal_x_m, d.x_m) {
            parts.push(format!("x_{x}"));
        }
        if let (Some(_), Some(area)) = (&axes.dorsal_area_m2, d.area_m2) {
            parts.push(format!("area_{area}"));
        }
        if let (Some(_), Some(ratio)) = (&axes.dorsal_area_ratio, self.dorsal_area_ratio) {
            parts.push(format!("fin_area_ratio_{ratio}"));
        }
        if axes.rudder_area_ratio.is_some() {
            parts.push(format!("rudder_area_ratio_{}", self.rudder_area_ratio));
        }
        for (axis, value) in axes.parameters.iter().zip(self.parameters) {
            if axis.values.len() > 1 {
                parts.push(format!("{}_{value}", axis.path_name()));
            }
        }
        for (axis, value) in axes.fins.iter().zip(self.fins) {
            if axis.values.len() > 1 {
                parts.push(format!("{}_{value}", axis.name));
            }
        }
        if let (Some(axis), Some([speed, direction])) = (&axes.current, self.current) {
            if axis.varies() {
                parts.push(format!("current_{speed}_toward_{direction}"));
            }
        }
        parts.join("/")
    }

    /// A key for the vehicle of this point (everything but the rudder angle, which is a control).
    pub fn vehicle_key(&self) -> VehicleKey {
        let bits = |v: Option<f64>| v.map_or(u64::MAX, f64::to_bits);
        let mut key = [0; 5 + FIN_AXES.len()];
        key[..5].copy_from_slice(&[
            bits(self.dorsal.x_m),
            bits(self.dorsal.area_m2),
            bits(self.dorsal.angle_deg),
            bits(self.dorsal_area_ratio),
            self.rudder_area_ratio.to_bits(),
        ]);
        for (k, v) in key[5..].iter_mut().zip(self.fins) {
            *k = v.to_bits();
        }
        key
    }
}

/// A sweep's failure at one point.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// The output of a chunk could not be written.
    #[error("{0}")]
    Output(String),
    /// The point's vehicle is invalid.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    /// The point's simulation diverged.
    #[error("rudder {rudder_deg}°: {source}")]
    Diverged {
        /// Rudder angle of the failing point (deg).
        rudder_deg: f64,
        /// The divergence.
        source: RunError,
    },
    /// The point's vehicle has no model (a singular mass matrix).
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// One row of a sweep's results.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepRow {
    /// The point.
    pub point: SweepPoint,
    /// Whether the dorsal fin was deployed.
    pub dorsal_deployed: bool,
    /// The dorsal angle used (deg).
    pub dorsal_angle_deg: f64,
    /// The dorsal x used (m).
    pub dorsal_x_m: f64,
    /// The dorsal area used (m²).
    pub dorsal_area_m2: f64,
    /// The turn's metrics.
    pub metrics: TurnMetrics,
    /// The force breakdown at the end of the run (the steady turn).
    pub steady_forces: ForceBreakdown,
}

/// Called after each turn of a sweep (from any worker thread): progress bars, recordings.
pub type SweepObserver<'a> = &'a (dyn Fn(&SweepPoint, &Model, &Turn) + Sync);

/// Points per chunk of [`for_each_point`]: a chunk's results are handed on before the next chunk starts, so a
/// sweep's memory is bounded by one chunk whatever its size.
pub const CHUNK_POINTS: usize = 512;

/// Runs `each` on every point in parallel (one simulator per distinct vehicle, its model derived once), chunk by
/// chunk, and hands each chunk's results, in point order, to `sink`.
pub fn for_each_point<T: Send>(
    base: &Vehicle,
    points: &[SweepPoint],
    each: &(dyn Fn(&SweepPoint, &Simulator) -> Result<T, SweepError> + Sync),
    sink: &mut dyn FnMut(Vec<T>) -> Result<(), SweepError>,
) -> Result<(), SweepError> {
    let mut vehicles: HashMap<VehicleKey, SweepPoint> = HashMap::new();
    for p in points {
        vehicles.entry(p.vehicle_key()).or_insert(*p);
    }
    // Each point's vehicle is checked as it is made (`SweepPoint::vehicle`): its model is the simulator's.
    let simulators: HashMap<VehicleKey, Simulator> = vehicles
        .into_par_iter()
        .map(|(key, p)| Ok((key, Simulator::of_model(Model::new(&p.vehicle(base)?)?))))
        .collect::<Result<_, VehicleError>>()?;
    for chunk in points.chunks(CHUNK_POINTS) {
        let results = chunk
            .par_iter()
            .map(|p| each(p, &simulators[&p.vehicle_key()]))
            .collect::<Result<Vec<T>, SweepError>>()?;
        sink(results)?;
    }
    Ok(())
}

/// The row of a finished turn.
pub fn turn_row(point: &SweepPoint, model: &Model, turn: &Turn) -> SweepRow {
    let fin = &model.vehicle.dorsal_fin;
    SweepRow {
        point: *point,
        dorsal_deployed: fin.deployed,
        dorsal_angle_deg: if fin.deployed { fin.angle_deg } else { 0.0 },
        dorsal_x_m: fin.x_m,
        dorsal_area_m2: fin.area_m2,
        metrics: turn.metrics,
        steady_forces: turn.forces_at(model, turn.samples().len() - 1),
    }
}

/// Runs a turn at every point in parallel, calling `observer` after each run.
pub fn run_sweep(
    base: &Vehicle,
    points: &[SweepPoint],
    spec: &TurnSpec,
    observer: SweepObserver,
) -> Result<Vec<SweepRow>, SweepError> {
    let mut rows = Vec::with_capacity(points.len());
    for_each_point(
        base,
        points,
        &|p, simulator| {
            let turn_spec = TurnSpec {
                rudder_deg: p.rudder_deg,
                ..*spec
            };
            let turn = run_turn(simulator, &turn_spec).map_err(|source| SweepError::Diverged {
                rudder_deg: p.rudder_deg,
                source,
            })?;
            observer(p, simulator.model(), &turn);
            Ok(turn_row(p, simulator.model(), &turn))
        },
        &mut |chunk| {
            rows.extend(chunk);
            Ok(())
        },
    )?;
    Ok(rows)
}
