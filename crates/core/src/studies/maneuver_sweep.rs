//! A sweep of a standard maneuver (`dorsal sweep`, `dorsal.sweep` in Python): every point planned and checked
//! before anything runs, the whole sweep's work estimated and bounded, then the points run in parallel into rows of
//! typed cells, chunk by chunk. The front ends only read their own inputs into [`SweepAxes`] and name the fields of
//! the errors by their flags or keywords.

use std::collections::HashSet;
use std::ops::Range;

use crate::engine::current::Current;
use crate::engine::limits::MAX_RUN_BYTES;
use crate::engine::limits::MAX_SAMPLE_RATE_HZ;
use crate::engine::program::{Maneuver, ProgramError, Trigger, VehicleChoice};
use crate::engine::{RunError, RunResult, SAMPLE_BYTES};
use crate::maneuvers::keywords::{parse_current, KeywordError, KeywordValue, Keywords, DEFAULT_SAMPLE_RATE_HZ};
use crate::maneuvers::standard::ScalarValue;
use crate::maneuvers::turn::check_rudder;
use crate::maneuvers::{Parameter, ParameterError, Standard};
use crate::model::motion::{Dof, FinnedModel, Model, ModelError};
use crate::model::validation::OverrideError;
use crate::model::vehicle::{DorsalOverride, Vehicle, VehicleError};
use crate::simulator::Simulator;
use crate::waves::SeaState;

use super::sweep::{
    for_each_point, CurrentAxis, FinAxis, ParameterAxis, SweepAxes, SweepError, SweepPoint, FIN_AXES, MAX_RUNS,
};

/// Most simulated time a whole sweep may ask for (s: runs × each run's length, estimated).
pub const MAX_SWEEP_SIMULATED_S: f64 = 1e8;
/// Most output samples a whole sweep may compute (runs × samples per run, estimated).
pub const MAX_SWEEP_SAMPLES: f64 = 1e9;
/// Largest area ratio (a multiple of the vehicle file's rudder-fin area) a sweep may give the rudder or the fin.
pub const MAX_AREA_RATIO: f64 = 20.0;
/// The parameter columns every sweep row starts with.
pub const PARAMETER_COLUMNS: [&str; 6] = [
    "rudder_deg",
    "dorsal_deployed",
    "dorsal_angle_deg",
    "dorsal_x_m",
    "dorsal_area_m2",
    "rudder_area_ratio",
];
/// The columns a sweep in a current ends with: the point's current.
pub const CURRENT_COLUMNS: [&str; 2] = ["current_speed_m_s", "current_direction_deg"];

/// Why a sweep is refused before it runs. Each names the library's field (`rudder_deg`, `switch_deg`,
/// `dorsal_area_ratio`, `current`); a front end names it by its flag or keyword.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepInputError {
    /// A value of an axis or a point's maneuver parameter is out of range.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// A value (or range) of a parameter that the swept maneuver does not have.
    #[error("{field}: not a parameter of the maneuver {maneuver}")]
    NotSwept {
        /// The field (`switch_deg`).
        field: &'static str,
        /// The swept maneuver's key.
        maneuver: &'static str,
    },
    /// A current of the current axis is not a current (`0.3@90`: why).
    #[error("current {0}")]
    Current(String),
    /// More points than [`MAX_RUNS`].
    #[error("the sweep asks for {runs} runs, at most {MAX_RUNS}")]
    TooManyRuns {
        /// The points asked for.
        runs: f64,
    },
    /// A shard outside the sweep's points.
    #[error("the points {}:{} are not within the sweep's {count} points", .shard.start, .shard.end)]
    Shard {
        /// The points asked for.
        shard: Range<usize>,
        /// The sweep's points.
        count: usize,
    },
    /// A point's fin changes do not fit the vehicle (the keywords of [`DorsalOverride`]).
    #[error(transparent)]
    Override(OverrideError),
    /// A point's vehicle is out of range.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    /// A point's vehicle has no model (a singular mass matrix).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A point's program is refused (its length, its sample rate: [`ProgramError::field`]).
    #[error(transparent)]
    Program(#[from] ProgramError),
    /// The probe run of [`ManeuverSweep::estimate`] failed.
    #[error(transparent)]
    Probe(#[from] RunError),
    /// A point's run would hold more than a worker thread's share of a run's memory.
    #[error(
        "{samples:.3e} samples per run, {:.0} MB, more than a sweep's run may hold ({:.0} MB: {:.0} MB shared by \
         {threads} threads)", .bytes / 1e6, .share_bytes / 1e6, MAX_RUN_BYTES / 1e6
    )]
    RunTooLarge {
        /// Output samples of the run.
        samples: f64,
        /// Its memory (bytes).
        bytes: f64,
        /// A thread's share (bytes).
        share_bytes: f64,
        /// The worker threads.
        threads: usize,
    },
    /// The whole sweep asks for more simulated time than [`MAX_SWEEP_SIMULATED_S`].
    #[error("the sweep asks for {:.3e} s of simulated time, at most {MAX_SWEEP_SIMULATED_S:e} s", .0.simulated_s)]
    TooMuchSimulatedTime(SweepWork),
    /// The whole sweep asks for more output samples than [`MAX_SWEEP_SAMPLES`].
    #[error("the sweep asks for {:.3e} output samples, at most {MAX_SWEEP_SAMPLES:e}", .0.samples)]
    TooManySamples(SweepWork),
}

/// What a sweep asks for, estimated before it starts ([`ManeuverSweep::estimate`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepWork {
    /// Runs (points).
    pub runs: usize,
    /// Simulated time of all runs (s).
    pub simulated_s: f64,
    /// Output samples of all runs.
    pub samples: f64,
    /// Wall time projected on this machine's threads (s).
    pub wall_s: f64,
}

/// One cell of a sweep's row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SweepCell {
    /// A value of the point as given or as its vehicle has it (written in full).
    Given(f64),
    /// A metric of the point's run.
    Metric(ScalarValue),
}

impl SweepCell {
    /// The CSV cell: a given value in full, a metric with its decimals (empty where the run did not reach it).
    pub fn csv(&self) -> String {
        match self {
            SweepCell::Given(v) => v.to_string(),
            SweepCell::Metric(value) => value.cell(),
        }
    }
}

/// One row of a sweep: the point and its cells, in the order of [`ManeuverSweep::columns`].
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRecord {
    /// The point.
    pub point: SweepPoint,
    /// Its cells.
    pub cells: Vec<SweepCell>,
}

impl SweepRecord {
    /// The CSV line (with its newline).
    pub fn csv_line(&self) -> String {
        let cells: Vec<String> = self.cells.iter().map(SweepCell::csv).collect();
        format!("{}\n", cells.join(","))
    }
}

/// Called after each point's run, from any worker thread: the point, its models, its run and its row.
pub type RecordObserver<'a> = &'a (dyn Fn(&SweepPoint, &FinnedModel, &RunResult, &SweepRecord) + Sync);

/// A planned sweep: the base vehicle, the swept maneuver with its run settings, the axes and the points (all or a
/// shard), every point's vehicle and maneuver checked.
#[derive(Debug, Clone)]
pub struct ManeuverSweep {
    vehicle: Vehicle,
    standard: Standard,
    axes: SweepAxes,
    points: Vec<SweepPoint>,
    standards: Vec<Standard>,
    durations_s: Vec<f64>,
}

/// The program of a point's maneuver, in its current and the sweep's waves.
fn point_maneuver(standard: &Standard, current: Option<Current>, waves: &Option<SeaState>) -> Maneuver {
    Maneuver {
        current,
        waves: waves.clone(),
        ..standard.maneuver(VehicleChoice::default())
    }
}

/// Whether the maneuver ends by an event (a zig-zag at its last check of yaw: its duration is only a bound).
fn event_ended(standard: &Standard) -> bool {
    point_maneuver(standard, None, &None).steps.iter().any(|s| s.stop)
}

/// The swept maneuver's own parameter axes among `given` (any of the catalogue's swept fields), each value checked
/// against the maneuver, in the maneuver's own order; a swept parameter not given is a single value, the
/// maneuver's own (so that the rows always name every swept parameter). A parameter the maneuver does not have is
/// refused, a single value as a range.
pub fn parameter_axes(
    standard: &Standard,
    vehicle: &Vehicle,
    given: Vec<ParameterAxis>,
) -> Result<Vec<ParameterAxis>, SweepInputError> {
    if let Some(axis) = given.iter().find(|a| !standard.swept().contains(&a.field)) {
        return Err(SweepInputError::NotSwept {
            field: axis.field,
            maneuver: standard.key(),
        });
    }
    // Each value is checked with the other axes at their smallest (a sum of parameters, the pull-out's turn and
    // after, is refused only where no point can hold it; each point is checked again as it is planned).
    let mut smallest = standard.clone();
    for axis in &given {
        smallest.set_parameter(axis.field, axis.values.iter().copied().fold(f64::INFINITY, f64::min))?;
    }
    for axis in &given {
        for &v in &axis.values {
            let mut probe = smallest.clone();
            probe.set_parameter(axis.field, v)?;
            probe.check(vehicle)?;
        }
    }
    let mut axes = given;
    for &field in standard.swept() {
        if !axes.iter().any(|a| a.field == field) {
            let value = standard.parameter(field).expect("a swept parameter has a value");
            axes.push(ParameterAxis {
                field,
                values: vec![value],
            });
        }
    }
    axes.sort_by_key(|a| standard.swept().iter().position(|f| *f == a.field));
    Ok(axes)
}

/// Checks the axes that do not depend on the maneuver: every rudder angle within the vehicle's limit, the area
/// ratios in (0, [`MAX_AREA_RATIO`]], every current a current.
fn check_axes(axes: &SweepAxes, vehicle: &Vehicle) -> Result<(), SweepInputError> {
    for &r in &axes.rudder_deg {
        check_rudder("rudder_deg", r, vehicle)?;
    }
    for (field, ratios) in [
        ("rudder_area_ratio", &axes.rudder_area_ratio),
        ("dorsal_area_ratio", &axes.dorsal_area_ratio),
    ] {
        if let Some(bad) = ratios.iter().flatten().find(|r| !(**r > 0.0 && **r <= MAX_AREA_RATIO)) {
            return Err(ParameterError::new(
                field,
                bad.to_string(),
                format!("allowed (0, {MAX_AREA_RATIO}] (a multiple of the vehicle file's rudder-fin area)"),
            )
            .into());
        }
    }
    for axis in &axes.fins {
        // The signs the fin flags' own parsers hold (a span, a root chord, an area above 0; a tip chord from 0).
        let tip = axis.name.ends_with("_tip_chord");
        let sized = tip || ["_span", "_root_chord", "_area"].iter().any(|s| axis.name.ends_with(s));
        if let Some(bad) = axis.values.iter().find(|&&v| sized && !(v > 0.0 || (tip && v == 0.0))) {
            let allowed = if tip {
                "must be 0 or more"
            } else {
                "must be greater than 0"
            };
            return Err(ParameterError::new(axis.name, bad.to_string(), allowed).into());
        }
    }
    if let Some(CurrentAxis {
        speeds_m_s,
        directions_deg,
    }) = &axes.current
    {
        for &speed in speeds_m_s {
            for &direction in directions_deg {
                parse_current(&format!("{speed}@{direction}")).map_err(SweepInputError::Current)?;
            }
        }
    }
    Ok(())
}

impl ManeuverSweep {
    /// The points of a sweep of `standard` over `axes` on `vehicle`, the axes checked (the rudder angles, the
    /// ratios, the currents, the count) but no point's vehicle or maneuver yet: what `--count` counts.
    pub fn points(vehicle: &Vehicle, axes: &SweepAxes) -> Result<Vec<SweepPoint>, SweepInputError> {
        check_axes(axes, vehicle)?;
        let runs = axes.count();
        if runs > MAX_RUNS as f64 {
            return Err(SweepInputError::TooManyRuns { runs });
        }
        Ok(axes.points())
    }

    /// Plans the sweep of `standard` (with its run settings) over `axes` on `vehicle`, only the points of `shard`
    /// where one is given (their indices and rows are the whole sweep's): every point's vehicle (each distinct one
    /// once) and maneuver checked, and its run within a worker thread's share of a run's memory. The maneuver's
    /// parameter axes are those of [`parameter_axes`].
    pub fn plan(
        vehicle: Vehicle,
        standard: Standard,
        axes: SweepAxes,
        shard: Option<Range<usize>>,
    ) -> Result<Self, SweepInputError> {
        let mut points = Self::points(&vehicle, &axes)?;
        if let Some(shard) = shard {
            if shard.start >= shard.end || shard.end > points.len() {
                return Err(SweepInputError::Shard {
                    shard,
                    count: points.len(),
                });
            }
            points = points[shard].to_vec();
        }
        let mut checked = HashSet::new();
        for p in points.iter().filter(|p| checked.insert(p.vehicle_key())) {
            let mut dorsal = p.dorsal;
            if let Some(ratio) = p.dorsal_area_ratio {
                dorsal = DorsalOverride {
                    area_m2: Some(ratio * vehicle.rudder.area_m2),
                    ..dorsal
                };
            }
            dorsal.apply_given(&vehicle).map_err(SweepInputError::Override)?;
            p.vehicle(&vehicle)?;
        }
        let threads = rayon::current_num_threads();
        let share_bytes = MAX_RUN_BYTES / threads as f64;
        let bounded_by_memory = !event_ended(&standard);
        let mut standards = Vec::with_capacity(points.len());
        let mut durations_s = Vec::with_capacity(points.len());
        for p in &points {
            let point_standard = p.standard(&standard, &axes)?;
            point_standard.check(&vehicle)?;
            let maneuver = point_maneuver(&point_standard, p.current(), &axes.waves);
            maneuver.validate()?;
            let samples = maneuver.sample_count();
            let bytes = samples * SAMPLE_BYTES as f64;
            if bounded_by_memory && bytes > share_bytes {
                return Err(SweepInputError::RunTooLarge {
                    samples,
                    bytes,
                    share_bytes,
                    threads,
                });
            }
            durations_s.push(maneuver.duration_s);
            standards.push(point_standard);
        }
        Ok(Self {
            vehicle,
            standard,
            axes,
            points,
            standards,
            durations_s,
        })
    }

    /// The points planned (all, or the shard's).
    pub fn planned(&self) -> &[SweepPoint] {
        &self.points
    }

    /// The axes.
    pub fn axes(&self) -> &SweepAxes {
        &self.axes
    }

    /// The swept maneuver with its run settings.
    pub fn standard(&self) -> &Standard {
        &self.standard
    }

    /// The columns of the rows: the parameters, the maneuver's scalars (named by `metric_names`, those of
    /// [`ManeuverSweep::estimate`]), the swept maneuver parameters, the fin variables swept (only where there are)
    /// and, in a current, the current.
    pub fn columns(&self, metric_names: &[&'static str]) -> Vec<&'static str> {
        PARAMETER_COLUMNS
            .iter()
            .copied()
            .chain(metric_names.iter().copied())
            .chain(self.axes.parameters.iter().map(|a| a.field))
            .chain(self.axes.fins.iter().map(FinAxis::column))
            .chain(CURRENT_COLUMNS.iter().copied().filter(|_| self.axes.current.is_some()))
            .collect()
    }

    /// Estimates the work of the planned points and refuses a sweep beyond [`MAX_SWEEP_SIMULATED_S`] or
    /// [`MAX_SWEEP_SAMPLES`]; returns it with the names of the maneuver's scalars (the row's metric columns).
    ///
    /// A maneuver that ends at its duration lasts it; one that ends by an event (a zig-zag) is measured on the
    /// first point's vehicle by a probe of its longest point (the smallest rudder, every swept parameter at its
    /// largest). The probe, at the sweep's sample rate and in the fastest current, also times this machine (up to
    /// 30 s of the longest run; an event-ended sweep on the slower of its longest and its busiest, largest-rudder,
    /// run).
    pub fn estimate(&self) -> Result<(SweepWork, Vec<&'static str>), SweepInputError> {
        let model = Model::new(&self.points[0].vehicle(&self.vehicle)?)?;
        let current = self.axes.current.as_ref().map(|c| {
            let fastest = c.speeds_m_s.iter().copied().fold(0.0, f64::max);
            Current::uniform(fastest, c.directions_deg[0])
        });
        let by_event = event_ended(&self.standards[0]);
        let by_rudder = |pick: fn(f64, f64) -> bool| {
            self.axes
                .rudder_deg
                .iter()
                .copied()
                .reduce(|a, b| if pick(b.abs(), a.abs()) { b } else { a })
                .expect("a sweep has a rudder angle")
        };
        let probe_standard = if by_event {
            let mut longest = self.standards[0].clone();
            longest.set_parameter("rudder_deg", by_rudder(|b, a| b < a))?;
            for axis in &self.axes.parameters {
                let largest = axis.values.iter().copied().fold(f64::MIN, f64::max);
                longest.set_parameter(axis.field, largest)?;
            }
            longest
        } else {
            let longest = (0..self.durations_s.len())
                .max_by(|&a, &b| self.durations_s[a].total_cmp(&self.durations_s[b]))
                .expect("a sweep has points");
            self.standards[longest].clone()
        };
        let mut probe = point_maneuver(&probe_standard, current.clone(), &self.axes.waves);
        if !by_event {
            probe.duration_s = probe.duration_s.min(30.0);
            probe
                .steps
                .retain(|s| !matches!(s.when, Trigger::TimeS(t) if t > probe.duration_s));
        }
        let simulator = Simulator::of_model(model.clone());
        let timed = |maneuver: &Maneuver| -> Result<(RunResult, f64), RunError> {
            let started = std::time::Instant::now();
            let run = simulator.run(maneuver)?.into_result();
            let wall_per_simulated = started.elapsed().as_secs_f64() / run.end_time_s.max(1e-3);
            Ok((run, wall_per_simulated))
        };
        let (run, mut wall_per_simulated) = timed(&probe)?;
        if by_event {
            let mut busiest = self.standards[0].clone();
            busiest.set_parameter("rudder_deg", by_rudder(|b, a| b > a))?;
            wall_per_simulated = wall_per_simulated.max(timed(&point_maneuver(&busiest, current, &self.axes.waves))?.1);
        }
        let names = probe_standard.scalars(&run).iter().map(|s| s.name).collect();
        // Every event-ended run is given the probe's (the longest) length.
        let length = |&d: &f64| if by_event { run.end_time_s } else { d };
        let simulated_s: f64 = self.durations_s.iter().map(length).sum();
        let sample_rate_hz = probe.sample_rate_hz;
        let work = SweepWork {
            runs: self.durations_s.len(),
            simulated_s,
            samples: self.durations_s.iter().map(|d| length(d) * sample_rate_hz + 1.0).sum(),
            wall_s: simulated_s * wall_per_simulated / rayon::current_num_threads().max(1) as f64,
        };
        if work.simulated_s > MAX_SWEEP_SIMULATED_S {
            return Err(SweepInputError::TooMuchSimulatedTime(work));
        }
        if work.samples > MAX_SWEEP_SAMPLES {
            return Err(SweepInputError::TooManySamples(work));
        }
        Ok((work, names))
    }

    /// Runs the planned points in parallel (one model per distinct vehicle), chunk by chunk, handing each chunk's
    /// rows in point order to `sink` and each run to `observe` (from its worker thread).
    pub fn run(
        &self,
        observe: RecordObserver,
        sink: &mut dyn FnMut(Vec<SweepRecord>) -> Result<(), SweepError>,
    ) -> Result<(), SweepError> {
        let first = self.points.first().map_or(0, |p| p.index);
        let each = |p: &SweepPoint, simulator: &Simulator| -> Result<SweepRecord, SweepError> {
            let standard = &self.standards[p.index - first];
            let model = simulator.model();
            let done = simulator
                .run(&point_maneuver(standard, p.current(), &self.axes.waves))
                .map_err(|source| SweepError::Diverged {
                    rudder_deg: p.rudder_deg,
                    source,
                })?;
            let run = done.result();
            let record = SweepRecord {
                point: *p,
                cells: parameter_cells(p, model)
                    .into_iter()
                    .chain(standard.scalars(run).iter().map(|s| SweepCell::Metric(s.value)))
                    .chain(
                        p.parameters[..self.axes.parameters.len()]
                            .iter()
                            .map(|v| SweepCell::Given(*v)),
                    )
                    .chain(p.fins[..self.axes.fins.len()].iter().map(|v| SweepCell::Given(*v)))
                    .chain(p.current.iter().flatten().map(|v| SweepCell::Given(*v)))
                    .collect(),
            };
            observe(p, simulator.models(), run, &record);
            Ok(record)
        };
        for_each_point(&self.vehicle, &self.points, &each, sink)
    }
}

/// A swept maneuver's own parameter that a sweep may vary: the parameter, the maneuver whose it is (the first of
/// the catalogue that sweeps it) and its default there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweptParameter {
    /// The maneuver's key.
    pub maneuver: &'static str,
    /// The parameter (its keyword, field, unit and meaning).
    pub parameter: &'static Parameter,
    /// Its value in the maneuver's default parameters.
    pub default: f64,
}

/// The swept maneuvers' own parameters (each swept maneuver's [`Standard::swept`] fields, under its
/// [`Standard::parameters`]), from the catalogue, each once, in the catalogue's order.
pub fn swept_parameters() -> Vec<SweptParameter> {
    let mut swept: Vec<SweptParameter> = Vec::new();
    for key in Standard::swept_keys() {
        let standard = Standard::default_of(key).expect("a key of the catalogue");
        for parameter in standard.parameters() {
            if standard.swept().contains(&parameter.field) && !swept.iter().any(|s| s.parameter == parameter) {
                swept.push(SweptParameter {
                    maneuver: key,
                    parameter,
                    default: standard
                        .parameter(parameter.field)
                        .expect("a swept parameter reads back"),
                });
            }
        }
    }
    swept
}

/// The keyword of a sweep's field (`rudder_deg` is `rudder`, `switch_deg` is `switch`; a sum of fields is the sum
/// of their keywords); a field without one is itself.
pub fn keyword_of_field(field: &str) -> String {
    let swept = swept_parameters();
    field
        .split(" + ")
        .map(|f| match f {
            "rudder_deg" => "rudder",
            _ => swept
                .iter()
                .find(|s| s.parameter.field == f)
                .map_or(f, |s| s.parameter.keyword),
        })
        .collect::<Vec<_>>()
        .join(" + ")
}

/// A sweep asked for by keywords (Python's `dorsal.sweep`): the swept maneuver with its run settings, the axes
/// and whether the fin is retracted.
#[derive(Debug, Clone)]
pub struct SweepKeywords {
    /// The swept maneuver (`maneuver`, default `turn`) with `dof` (default 3) and `sample_rate` (Hz, default 50).
    pub standard: Standard,
    /// The axes: `rudder` (required) and any of `dorsal_angle`, `dorsal_x`, `dorsal_area`, `dorsal_area_ratio`,
    /// `rudder_area_ratio`, the fins' variables ([`FIN_AXES`]: `dorsal_span`, …, `ventral_sweep`; with
    /// `ventral_linked` or `no_ventral`), the swept parameters' keywords ([`swept_parameters`]), each a number, a list
    /// or a text `START:STOP:STEP` / `a,b,c`; `current` a text `SPEED@DIR` (either a range) or `(speed,
    /// direction)`.
    pub axes: SweepAxes,
    /// `no_dorsal`: the fin retracted (it conflicts with the fin's axes).
    pub no_dorsal: bool,
}

impl SweepKeywords {
    /// Takes a sweep's keywords from `kw` (any left over is refused, naming it); every error names its keyword.
    pub fn take(mut kw: Keywords) -> Result<Self, KeywordError> {
        let range = super::sweep::parse_range;
        let rudder_deg = kw
            .numbers("rudder", range)?
            .ok_or_else(|| ParameterError::new("rudder", "", "required: the rudder angles (deg)"))?;
        let key = kw.choice("maneuver", &Standard::swept_keys())?.unwrap_or("turn");
        let mut standard = Standard::default_of(key).expect("a key of the catalogue");
        let dof = match kw.count("dof")? {
            None | Some(3) => Dof::Three,
            Some(6) => Dof::Six,
            Some(other) => return Err(ParameterError::new("dof", other, "expected 3 or 6").into()),
        };
        let sample_rate_hz = kw.positive("sample_rate")?.unwrap_or(DEFAULT_SAMPLE_RATE_HZ);
        if sample_rate_hz > MAX_SAMPLE_RATE_HZ {
            let reason = format!("at most {MAX_SAMPLE_RATE_HZ} Hz");
            return Err(ParameterError::new("sample_rate", sample_rate_hz, reason).into());
        }
        standard.set_run_settings(dof, sample_rate_hz);
        let mut parameters = Vec::new();
        for swept in swept_parameters() {
            if let Some(values) = kw.numbers(swept.parameter.keyword, range)? {
                parameters.push(ParameterAxis {
                    field: swept.parameter.field,
                    values,
                });
            }
        }
        let current = match kw.take("current") {
            None => None,
            Some(KeywordValue::Text(text)) => {
                let bad = |reason: String| ParameterError::new("current", format!("{text:?}"), reason);
                let (speeds, directions) = text
                    .split_once('@')
                    .ok_or_else(|| bad("expected SPEED@DIR (either a range)".into()))?;
                Some(CurrentAxis {
                    speeds_m_s: range(speeds).map_err(bad)?,
                    directions_deg: range(directions).map_err(bad)?,
                })
            }
            Some(KeywordValue::Numbers(v)) if v.len() == 2 => Some(CurrentAxis {
                speeds_m_s: vec![v[0]],
                directions_deg: vec![v[1]],
            }),
            Some(other) => {
                let reason = "expected (speed_m_s, direction_deg) or 'SPEED@DIR'";
                return Err(ParameterError::new("current", other, reason).into());
            }
        };
        let axes = SweepAxes {
            rudder_deg,
            dorsal_angle_deg: kw.numbers("dorsal_angle", range)?,
            dorsal_x_m: kw.numbers("dorsal_x", range)?,
            dorsal_area_m2: kw.numbers("dorsal_area", range)?,
            dorsal_area_ratio: kw.numbers("dorsal_area_ratio", range)?,
            rudder_area_ratio: kw.numbers("rudder_area_ratio", range)?,
            parameters,
            current,
            waves: match kw.take("waves") {
                None => None,
                Some(KeywordValue::Text(text)) => Some(
                    SeaState::parse(&text)
                        .map_err(|reason| ParameterError::new("waves", format!("{text:?}"), reason))?,
                ),
                Some(other) => {
                    return Err(ParameterError::new("waves", other, "expected 'height=H,period=T[,…]'").into())
                }
            },
            fins: FIN_AXES
                .iter()
                .filter_map(|&(name, _)| {
                    Some(
                        kw.numbers(name, range)
                            .transpose()?
                            .map(|values| FinAxis { name, values }),
                    )
                })
                .collect::<Result<_, _>>()?,
            ventral: crate::model::vehicle::VentralOverride {
                linked: kw.flag("ventral_linked")?,
                remove: kw.flag("no_ventral")?,
                ..Default::default()
            },
        };
        let ventral_given = axes.fins.iter().map(|a| a.name).filter(|n| n.starts_with("ventral_"));
        let linked = axes.ventral.linked.then_some("ventral_linked");
        if let Some(name) = ventral_given.chain(linked).find(|_| axes.ventral.remove) {
            return Err(ParameterError::new("no_ventral", "", format!("conflicts with {name}")).into());
        }
        if axes.dorsal_area_m2.is_some() && axes.dorsal_area_ratio.is_some() {
            return Err(ParameterError::new("dorsal_area", "", "conflicts with dorsal_area_ratio").into());
        }
        let no_dorsal = kw.flag("no_dorsal")?;
        let fin_axes = [
            ("dorsal_angle", axes.dorsal_angle_deg.is_some()),
            ("dorsal_x", axes.dorsal_x_m.is_some()),
            ("dorsal_area", axes.dorsal_area_m2.is_some()),
            ("dorsal_area_ratio", axes.dorsal_area_ratio.is_some()),
        ];
        let dorsal_planform = axes.fins.iter().find(|a| a.name.starts_with("dorsal_")).map(|a| a.name);
        let fin_axes = fin_axes.into_iter().chain(dorsal_planform.map(|name| (name, true)));
        if let Some((name, _)) = fin_axes.clone().find(|(_, given)| no_dorsal && *given) {
            let reason = format!("conflicts with {name} (which erects the fin)");
            return Err(ParameterError::new("no_dorsal", "", reason).into());
        }
        kw.finish("sweep")?;
        Ok(Self {
            standard,
            axes,
            no_dorsal,
        })
    }
}

/// The parameter cells of a point ([`PARAMETER_COLUMNS`]): the rudder, the fin as the point's model has it (its
/// angle 0 where retracted), the rudder area ratio.
fn parameter_cells(p: &SweepPoint, model: &Model) -> [SweepCell; 6] {
    let fin = &model.vehicle.dorsal_fin;
    [
        SweepCell::Given(p.rudder_deg),
        SweepCell::Metric(ScalarValue::Flag(fin.deployed)),
        SweepCell::Given(if fin.deployed { fin.angle_deg } else { 0.0 }),
        SweepCell::Given(fin.x_m),
        SweepCell::Given(fin.area_m2),
        SweepCell::Given(p.rudder_area_ratio),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vehicle() -> Vehicle {
        Vehicle::preset(crate::model::vehicle::DEFAULT_PRESET).unwrap()
    }

    fn turn_axes(rudder_deg: Vec<f64>) -> SweepAxes {
        SweepAxes {
            rudder_deg,
            ..SweepAxes::default()
        }
    }

    #[test]
    fn a_planned_turn_sweep_gives_one_row_per_point_in_order_with_the_turn_columns() {
        let mut standard = Standard::default_of("turn").unwrap();
        standard.set_run_settings(crate::model::motion::Dof::Three, 10.0);
        let mut axes = turn_axes(vec![-10.0, 10.0, 20.0]);
        axes.parameters = parameter_axes(&standard, &vehicle(), vec![]).unwrap();
        let sweep = ManeuverSweep::plan(vehicle(), standard, axes, None).unwrap();
        let (work, names) = sweep.estimate().unwrap();
        assert_eq!(work.runs, 3);
        assert_eq!(work.simulated_s, 3.0 * 65.0);
        let columns = sweep.columns(&names);
        assert_eq!(&columns[..6], &PARAMETER_COLUMNS);
        assert!(columns.contains(&"tactical_diameter_m"), "{columns:?}");
        assert_eq!(columns.last(), Some(&"duration_s"), "every swept parameter is a column");
        let mut rows = Vec::new();
        sweep
            .run(&|_, _, _, _| {}, &mut |chunk| {
                rows.extend(chunk);
                Ok(())
            })
            .unwrap();
        assert_eq!(rows.len(), 3);
        assert!(rows.iter().all(|r| r.cells.len() == columns.len()));
        let rudders: Vec<f64> = rows.iter().map(|r| r.point.rudder_deg).collect();
        assert_eq!(rudders, [-10.0, 10.0, 20.0]);
        // Mirrored rudders turn the same circle.
        let diameter = columns.iter().position(|c| *c == "tactical_diameter_m").unwrap();
        assert_eq!(rows[0].cells[diameter].csv(), rows[1].cells[diameter].csv());
        assert!(rows[0].csv_line().starts_with("-10,true,") || rows[0].csv_line().starts_with("-10,false,"));
    }

    #[test]
    fn bad_axes_are_refused_naming_their_field() {
        let standard = Standard::default_of("turn").unwrap();
        let refused = |axes: SweepAxes| ManeuverSweep::plan(vehicle(), standard.clone(), axes, None).unwrap_err();
        match refused(turn_axes(vec![10.0, 99.0])) {
            SweepInputError::Parameter(e) => assert_eq!((e.field, e.value.as_str()), ("rudder_deg", "99")),
            e => panic!("{e:?}"),
        }
        match refused(SweepAxes {
            rudder_area_ratio: Some(vec![0.0]),
            ..turn_axes(vec![10.0])
        }) {
            SweepInputError::Parameter(e) => assert_eq!(e.field, "rudder_area_ratio"),
            e => panic!("{e:?}"),
        }
        let axes = SweepAxes {
            current: Some(CurrentAxis {
                speeds_m_s: vec![-1.0],
                directions_deg: vec![0.0],
            }),
            ..turn_axes(vec![10.0])
        };
        assert!(matches!(refused(axes), SweepInputError::Current(_)));
        let shard = ManeuverSweep::plan(vehicle(), standard.clone(), turn_axes(vec![10.0]), Some(0..2));
        assert!(matches!(shard, Err(SweepInputError::Shard { count: 1, .. })));
    }

    #[test]
    fn another_maneuvers_parameter_is_refused_a_single_value_as_a_range_and_the_rest_default() {
        let turn = Standard::default_of("turn").unwrap();
        let axis = |values: Vec<f64>| ParameterAxis {
            field: "switch_deg",
            values,
        };
        for values in [vec![10.0, 20.0], vec![10.0]] {
            assert_eq!(
                parameter_axes(&turn, &vehicle(), vec![axis(values)]),
                Err(SweepInputError::NotSwept {
                    field: "switch_deg",
                    maneuver: "turn"
                })
            );
        }
        let duration = ParameterAxis {
            field: "duration_s",
            values: vec![turn.parameter("duration_s").unwrap()],
        };
        assert_eq!(parameter_axes(&turn, &vehicle(), Vec::new()), Ok(vec![duration]));
    }

    #[test]
    fn every_swept_parameter_reads_back_what_is_set_and_has_a_keyword() {
        for key in Standard::swept_keys() {
            let mut standard = Standard::default_of(key).unwrap();
            assert!(!standard.swept().is_empty(), "{key}");
            for &field in standard.swept() {
                let value = standard.parameter(field).unwrap() + 1.0;
                standard.set_parameter(field, value).unwrap();
                assert_eq!(standard.parameter(field), Some(value), "{key} {field}");
                assert!(swept_parameters().iter().any(|s| s.parameter.field == field), "{field}");
            }
            assert_eq!(standard.parameter("rudder_deg"), None, "{key}");
        }
        assert_eq!(keyword_of_field("turn_duration_s + after_s"), "turn_duration + after");
        assert_eq!(keyword_of_field("rudder_deg"), "rudder");
    }

    #[test]
    fn keywords_make_the_axes_and_refuse_what_a_sweep_does_not_take() {
        let mut kw = Keywords::new();
        kw.insert("rudder", KeywordValue::Text("5:15:5".into()));
        kw.insert("maneuver", KeywordValue::Text("zigzag".into()));
        kw.insert("switch", KeywordValue::Numbers(vec![10.0, 20.0]));
        kw.insert("current", KeywordValue::Text("0:0.2:0.1@90".into()));
        let request = SweepKeywords::take(kw.clone()).unwrap();
        assert_eq!(request.standard.key(), "zigzag");
        assert_eq!(request.axes.rudder_deg, [5.0, 10.0, 15.0]);
        assert_eq!(request.axes.parameters[0].values, [10.0, 20.0]);
        assert_eq!(request.axes.current.as_ref().unwrap().speeds_m_s, [0.0, 0.1, 0.2]);
        kw.insert("fin_x", KeywordValue::Number(0.1));
        assert!(matches!(
            SweepKeywords::take(kw.clone()),
            Err(KeywordError::Unexpected { keyword, .. }) if keyword == "fin_x"
        ));
        let mut kw = Keywords::new();
        kw.insert("rudder", KeywordValue::Number(10.0));
        kw.insert("dorsal_x", KeywordValue::Number(0.1));
        kw.insert("no_dorsal", KeywordValue::Flag(true));
        assert!(matches!(SweepKeywords::take(kw), Err(KeywordError::Parameter(p)) if p.field == "no_dorsal"));
    }

    #[test]
    fn a_shard_keeps_the_whole_sweeps_indices() {
        let standard = Standard::default_of("turn").unwrap();
        let sweep =
            ManeuverSweep::plan(vehicle(), standard, turn_axes(vec![5.0, 10.0, 15.0, 20.0]), Some(1..3)).unwrap();
        let indices: Vec<usize> = sweep.planned().iter().map(|p| p.index).collect();
        assert_eq!(indices, [1, 2]);
        assert_eq!(sweep.planned()[0].rudder_deg, 10.0);
    }
}
