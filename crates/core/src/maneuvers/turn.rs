//! A constant-rudder turning circle from the straight-run steady state (thesis §4.2): one maneuver of the engine
//! (the rudder steps at t = 0 and is held), with the turn's metrics from the dense output.

use crate::engine::program::RudderCommand;
use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use crate::model::forces::groups::grouped;
use crate::model::forces::{Controls, ForceBreakdown};
use crate::model::integrate::Tolerances;
use crate::model::motion::{Dof, Model};
use crate::model::vehicle::{exact_number, Vehicle};
use crate::simulator::{Run, Simulator};

use super::error::ParameterError;
use super::keywords::{Keywords, RunOptions};
use super::parameter::{Parameter, ParameterKind};
use super::standard::{
    unknown_parameter, LabControls, LabelledRun, MetricRow, Scalar, Slider, StandardManeuver, Studied, Swept,
};
use super::summary::{live_value, row};
use super::turn_metrics::TurnMetrics;
use crate::engine::limits::MAX_DURATION_S;
use crate::engine::program::{Maneuver, Step, Trigger, VehicleChoice};
use crate::engine::{RunError, RunResult, RunSample};

/// What to simulate. In a maneuver file's `[standard]` table: `rudder_deg` and `duration_s`; the rest is the
/// maneuver's own (`dof`, `sample_rate_hz`, `tolerance`, `initial`, `autopilot`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurnSpec {
    /// Rudder angle after the step at t = 0 (deg).
    pub rudder_deg: f64,
    /// 3-DOF (the thesis's default) or 6-DOF (at depth, the depth autopilot on unless `open_loop`).
    #[serde(skip, default = "three_dof")]
    pub dof: Dof,
    /// Simulated time (s); the thesis runs 65 s.
    #[serde(default = "default_duration_s")]
    pub duration_s: f64,
    /// Output sample interval (s).
    #[serde(skip, default = "default_interval_s")]
    pub sample_interval_s: f64,
    /// 6-DOF without the depth autopilot (stern planes at 0).
    #[serde(skip)]
    pub open_loop: bool,
    /// 6-DOF start depth (m); None: the vehicle file's.
    #[serde(skip)]
    pub depth_m: Option<f64>,
    /// Integrator tolerances (the thesis's ode45: 1e-6).
    #[serde(skip)]
    pub tolerances: Tolerances,
}

fn three_dof() -> Dof {
    Dof::Three
}

fn default_duration_s() -> f64 {
    65.0
}

fn default_interval_s() -> f64 {
    0.02
}

impl Default for TurnSpec {
    fn default() -> Self {
        Self {
            rudder_deg: 10.0,
            dof: Dof::Three,
            duration_s: default_duration_s(),
            sample_interval_s: default_interval_s(),
            open_loop: false,
            depth_m: None,
            tolerances: Tolerances::default(),
        }
    }
}

impl TurnSpec {
    /// The turn as a maneuver: rudder to δ at t = 0, held for the duration.
    pub fn maneuver(&self, vehicle: VehicleChoice) -> Maneuver {
        let step = Step {
            label: Some("rudder step".into()),
            when: Trigger::TimeS(0.0),
            rudder: Some(RudderCommand::AngleDeg(self.rudder_deg)),
            ..Default::default()
        };
        let name = format!("turn, rudder {:+}°", self.rudder_deg);
        let mut m = Maneuver::new(
            name,
            vehicle,
            self.dof,
            self.duration_s,
            1.0 / self.sample_interval_s,
            vec![step],
        );
        m.tolerance = self.tolerances.relative;
        m.initial.depth_m = self.depth_m;
        if self.open_loop {
            m.autopilot.depth_hold = Some(false);
        }
        m
    }
}

/// A finished turning-circle run.
#[derive(Debug, Clone)]
pub struct Turn {
    /// What was simulated.
    pub spec: TurnSpec,
    /// The engine's result.
    pub run: RunResult,
    /// Steady and transient metrics.
    pub metrics: TurnMetrics,
}

impl Turn {
    /// The samples.
    pub fn samples(&self) -> &[RunSample] {
        &self.run.samples
    }

    /// The controls held during the turn (after the step).
    pub fn controls(&self) -> Controls {
        self.run.last().actual
    }

    /// The force breakdown at one sample.
    pub fn forces_at(&self, model: &Model, index: usize) -> ForceBreakdown {
        let s = &self.run.samples[index];
        model.forces(&s.state, &s.actual)
    }

    /// The final sample.
    pub fn last(&self) -> &RunSample {
        self.run.last()
    }
}

/// Runs a turning circle on `simulator`: the vehicle cruises straight at its steady speed, the rudder steps at
/// t = 0.
pub fn run_turn(simulator: &Simulator, spec: &TurnSpec) -> Result<Turn, RunError> {
    let run = simulator.run(&spec.maneuver(VehicleChoice::default()))?.into_result();
    let metrics = TurnMetrics::from_run(&run);
    Ok(Turn {
        spec: *spec,
        run,
        metrics,
    })
}

/// One force family's steady loads in the horizontal plane (N, N, N·m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct PlanarLoads {
    /// Surge force (N).
    pub X: f64,
    /// Sway force (N).
    pub Y: f64,
    /// Yaw moment (N·m).
    pub N: f64,
}

/// What a 6-DOF turn adds: where the depth went, and the steady roll.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TurnDepth {
    /// Depth at the end (m).
    pub depth_m: f64,
    /// Largest |z − z(0)| (m).
    pub max_depth_deviation_m: Option<f64>,
    /// Largest |θ| (deg).
    pub max_pitch_deg: Option<f64>,
    /// The steady roll angle φ_ss (deg, positive starboard down): the mean over the last 10 % of the run.
    pub roll_deg: f64,
    /// Whether the depth autopilot held it.
    pub depth_autopilot: bool,
}

/// The turn's report: its metrics ([`TurnMetrics`]), the steady force balance by family, what was run; the keys of
/// `dorsal turn --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TurnReport {
    /// The turn's metrics.
    #[serde(flatten)]
    pub metrics: TurnMetrics,
    /// U/r at the end (m); null where r = 0.
    pub radius_u_over_r_m: Option<f64>,
    /// The steady force balance at the end, by family.
    pub forces: BTreeMap<String, PlanarLoads>,
    /// The rudder angle (deg).
    pub rudder_deg: f64,
    /// Whether the dorsal fin was erected at the end.
    pub dorsal_deployed: bool,
    /// The dorsal fin's angle at the end (deg).
    pub dorsal_angle_deg: f64,
    /// 3 or 6.
    pub dof: u8,
    /// The simulated time asked for (s).
    pub duration_s: f64,
    /// The vehicle's name.
    pub vehicle: String,
    /// 6-DOF: the depth.
    #[serde(flatten)]
    pub depth: Option<TurnDepth>,
}

impl TurnReport {
    /// The report of a turn run.
    pub fn of(run: &Run, rudder_deg: f64) -> Self {
        let r = run.result();
        let metrics = TurnMetrics::from_run(r);
        let breakdown = run.forces_at_sample(run.samples().len() - 1);
        let forces = grouped(&breakdown)
            .into_iter()
            .map(|(name, w)| {
                let loads = PlanarLoads {
                    X: w[0],
                    Y: w[1],
                    N: w[5],
                };
                (name.to_string(), loads)
            })
            .collect();
        let last = r.last();
        let depth = (r.maneuver.dof() == Dof::Six).then(|| TurnDepth {
            depth_m: last.state.position_m.z,
            max_depth_deviation_m: metrics.max_depth_deviation_m,
            max_pitch_deg: metrics.max_pitch_deg,
            roll_deg: metrics.roll_deg.unwrap_or(0.0),
            depth_autopilot: r.maneuver.depth_hold_at_start(),
        });
        Self {
            radius_u_over_r_m: metrics.radius_u_over_r_m,
            metrics,
            forces,
            rudder_deg,
            dorsal_deployed: last.fin_fraction > 0.0,
            dorsal_angle_deg: last.actual.dorsal_rad.to_degrees(),
            dof: r.maneuver.dof.count(),
            duration_s: r.maneuver.duration_s,
            vehicle: run.models().nearest(last.fin_fraction).vehicle.name.clone(),
            depth,
        }
    }
}

impl StandardManeuver for TurnSpec {
    const KEY: &'static str = "turn";

    const DESCRIPTION: &'static str =
        "Run a constant-rudder turning circle and report its steady and transient metrics and force balance";

    const PARAMETERS: &'static [Parameter] = &[
        Parameter::new(
            "rudder",
            "rudder_deg",
            ParameterKind::Number,
            "DEG",
            "Rudder angle after the step at t = 0 (deg; positive turns to starboard)",
        )
        .required()
        .positional(),
        Parameter::new(
            "duration",
            "duration_s",
            ParameterKind::Positive,
            "S",
            "Simulated time (s, at most 7200)",
        ),
    ];

    fn from_keywords(kw: &mut Keywords, options: &RunOptions) -> Result<Self, ParameterError> {
        let default = Self::default();
        Ok(Self {
            rudder_deg: kw
                .number("rudder")?
                .ok_or_else(|| ParameterError::new("rudder", "", "required: the rudder angle (deg)"))?,
            dof: options.dof.unwrap_or(default.dof),
            duration_s: kw.positive("duration")?.unwrap_or(default.duration_s),
            sample_interval_s: 1.0 / options.sample_rate_hz,
            ..default
        })
    }

    type Metrics = TurnReport;

    fn check(&self, vehicle: &Vehicle) -> Result<(), ParameterError> {
        check_rudder("rudder_deg", self.rudder_deg, vehicle)?;
        check_duration("duration_s", self.duration_s)
    }

    fn maneuver(&self, vehicle: VehicleChoice) -> Maneuver {
        TurnSpec::maneuver(self, vehicle)
    }

    fn metrics(&self, runs: &[LabelledRun]) -> TurnReport {
        TurnReport::of(&runs[0].run, self.rudder_deg)
    }

    fn summary(&self, vehicle: &Vehicle, runs: &[LabelledRun], _metrics: &TurnReport) -> String {
        summary(vehicle, &runs[0].run, self.rudder_deg)
    }

    fn set_run_settings(&mut self, dof: Dof, sample_rate_hz: f64) {
        self.dof = dof;
        self.sample_interval_s = 1.0 / sample_rate_hz;
    }

    fn scalars(&self, primary: &RunResult) -> Vec<Scalar> {
        let m = TurnMetrics::from_run(primary);
        vec![
            Scalar::number("radius_m", m.radius_m),
            Scalar::number("radius_u_over_r_m", m.radius_u_over_r_m),
            Scalar::number("yaw_rate_deg_s", m.yaw_rate_deg_s),
            Scalar::number("drift_deg", m.drift_deg),
            Scalar::number("surge_m_s", m.surge_m_s),
            Scalar::number("speed_m_s", m.speed_m_s),
            Scalar::number("advance_m", m.advance_m),
            Scalar::number("transfer_m", m.transfer_m),
            Scalar::number("time_to_90_deg_s", m.time_to_90_deg_s),
            Scalar::number("tactical_diameter_m", m.tactical_diameter_m),
            Scalar::number("settle_time_s", m.settle_time_s),
            Scalar::number("rise_time_s", m.rise_time_s),
            Scalar::with_decimals("overshoot_pct", m.overshoot_pct, 4),
        ]
    }
}

impl LabControls for TurnSpec {
    fn sliders(&self) -> Vec<Slider> {
        vec![
            Slider::new("rudder (deg)", self.rudder_deg, -30.0..=30.0),
            Slider::new("duration (s)", self.duration_s, 5.0..=600.0),
        ]
    }

    fn set_slider(&mut self, index: usize, value: f64) {
        match index {
            0 => self.rudder_deg = value,
            _ => self.duration_s = value,
        }
    }

    fn live_rows(&self, run: &RunResult) -> Vec<MetricRow> {
        live_rows(run, true)
    }
}

impl Swept for TurnSpec {
    const SWEPT: &'static [&'static str] = &["duration_s"];

    fn set_parameter(&mut self, field: &str, value: f64) -> Result<(), ParameterError> {
        match field {
            "rudder_deg" => self.rudder_deg = value,
            "duration_s" => self.duration_s = value,
            _ => return Err(unknown_parameter(field, Self::KEY)),
        }
        Ok(())
    }

    fn parameter(&self, field: &str) -> Option<f64> {
        (field == "duration_s").then_some(self.duration_s)
    }
}

impl Studied for TurnSpec {
    /// The steady turn: its yaw rate, its radius U/r (`radius_m`: defined however short the run), drift, surge.
    const STUDIED: &'static [(&'static str, &'static str)] = &[
        ("yaw_rate_deg_s", "yaw_rate_deg_s"),
        ("radius_m", "radius_u_over_r_m"),
        ("drift_deg", "drift_deg"),
        ("surge_m_s", "surge_m_s"),
    ];

    fn studied_at(rudder_deg: f64) -> Option<Self> {
        Some(Self {
            rudder_deg,
            sample_interval_s: 1.0,
            ..Default::default()
        })
    }
}

/// A rudder angle within the vehicle's limit, named by its parameter.
pub fn check_rudder(field: &'static str, rudder_deg: f64, vehicle: &Vehicle) -> Result<(), ParameterError> {
    let limit = vehicle.limits.max_rudder_deg;
    if !rudder_deg.is_finite() || rudder_deg.abs() > limit {
        return Err(ParameterError::new(
            field,
            exact_number(rudder_deg),
            format!("beyond the vehicle's rudder limit ±{limit}° (limits.max_rudder_deg)"),
        ));
    }
    Ok(())
}

/// A simulated time in (0, [`MAX_DURATION_S`]], named by its parameter.
pub fn check_duration(field: &'static str, duration_s: f64) -> Result<(), ParameterError> {
    if !(duration_s.is_finite() && duration_s > 0.0 && duration_s <= MAX_DURATION_S) {
        return Err(ParameterError::new(
            field,
            exact_number(duration_s),
            format!("allowed (0, {MAX_DURATION_S}] s"),
        ));
    }
    Ok(())
}

/// The turn's metrics known so far (`circle_fit`: with the fitted radius, which only a held turn has).
pub fn live_rows(run: &RunResult, circle_fit: bool) -> Vec<MetricRow> {
    let m = TurnMetrics::from_run(run);
    let mut rows = vec![
        row("yaw rate (late mean)", live_value(Some(m.yaw_rate_deg_s), "deg/s")),
        row("drift", live_value(Some(m.drift_deg), "deg")),
        row("radius U/r", live_value(m.radius_u_over_r_m, "m")),
        row("advance at 90°", live_value(m.advance_m, "m")),
        row("transfer at 90°", live_value(m.transfer_m, "m")),
        row("tactical diameter", live_value(m.tactical_diameter_m, "m")),
    ];
    if circle_fit {
        rows.insert(2, row("radius (circle fit)", live_value(m.radius_m, "m")));
    }
    if let Some(dz) = m.max_depth_deviation_m {
        rows.push(row("largest depth change", live_value(Some(dz), "m")));
    }
    rows
}

fn fmt_opt(value: Option<f64>, unit: &str) -> String {
    value.map_or("not reached".to_string(), |v| format!("{v:.2} {unit}"))
}

/// The text summary of a turn.
pub fn summary(vehicle: &Vehicle, run: &Run, rudder_deg: f64) -> String {
    let r = run.result();
    let m = TurnMetrics::from_run(r);
    let mut s = String::new();
    let dorsal = format!("dorsal fin {}", vehicle.dorsal_fin.describe());
    let dof = format!("{}-DOF", r.maneuver.dof);
    let _ = writeln!(
        s,
        "{} — rudder {:+.1}°, {dorsal}, {dof}, {:.0} s",
        vehicle.name, rudder_deg, r.maneuver.duration_s
    );
    let _ = writeln!(
        s,
        "  turning radius   {} (circle fit), {} (U/r)",
        fmt_opt(m.radius_m, "m"),
        m.radius_u_over_r_m
            .map_or("infinite (no yaw rate)".to_string(), |v| format!("{v:.2} m"))
    );
    let _ = writeln!(s, "  yaw rate         {:.3} deg/s", m.yaw_rate_deg_s);
    let _ = writeln!(s, "  drift angle      {:.3} deg", m.drift_deg);
    let _ = writeln!(s, "  surge / speed    {:.4} / {:.4} m/s", m.surge_m_s, m.speed_m_s);
    let _ = writeln!(
        s,
        "  advance          {}   transfer {}   (at 90°, reached at {})",
        fmt_opt(m.advance_m, "m"),
        fmt_opt(m.transfer_m, "m"),
        fmt_opt(m.time_to_90_deg_s, "s")
    );
    let _ = writeln!(s, "  tactical diam.   {}", fmt_opt(m.tactical_diameter_m, "m"));
    let _ = writeln!(
        s,
        "  rise time (90 %) {}   overshoot {:.2} %   settling (2 %) {}",
        fmt_opt(m.rise_time_s, "s"),
        m.overshoot_pct,
        fmt_opt(m.settle_time_s, "s")
    );
    if let (Some(depth), Some(pitch)) = (m.max_depth_deviation_m, m.max_pitch_deg) {
        let _ =
            writeln!(
            s,
            "  depth            {:.3} m at the end, largest deviation {depth:.3} m, largest |pitch| {pitch:.2}° ({})",
            r.last().state.position_m.z,
            if r.maneuver.depth_hold_at_start() { "depth autopilot" } else { "open loop" }
        );
    }
    let _ = writeln!(s, "  steady force balance (N, N·m):");
    let _ = writeln!(s, "    {:<14} {:>10} {:>10} {:>10}", "group", "X", "Y", "N");
    let breakdown = run.forces_at_sample(run.samples().len() - 1);
    for (name, w) in grouped(&breakdown) {
        let _ = writeln!(s, "    {:<14} {:>10.4} {:>10.4} {:>10.4}", name, w[0], w[1], w[5]);
    }
    let total = breakdown.total();
    let _ = writeln!(
        s,
        "    {:<14} {:>10.4} {:>10.4} {:>10.4}",
        "sum", total[0], total[1], total[5]
    );
    s
}
