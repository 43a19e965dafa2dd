//! A depth change in 6-DOF with the depth autopilot (reference `maneuvering-tests.md` §5; definitions in
//! `docs/metrics.md`): the depth setpoint steps from the start depth to the target at t = 0.

use crate::engine::program::PlaneCommand;
use serde::{Deserialize, Serialize};

use super::error::ParameterError;
use super::keywords::{Keywords, RunOptions};
use super::parameter::{Parameter, ParameterKind};
use super::standard::{LabControls, LabelledRun, MetricRow, Slider, StandardManeuver, Studied, Swept};
use super::summary::{live_value, row, Summary};
use super::turn::check_duration;
use crate::engine::program::{Maneuver, Step, Trigger, VehicleChoice};
use crate::engine::RunResult;
use crate::model::motion::Dof;
use crate::model::vehicle::{short_number, Vehicle};

/// A depth change to run. In a maneuver file's `[standard]` table: `to_m`, `duration_s` (the start depth is the
/// maneuver's `initial.depth_m`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DepthChangeSpec {
    /// Start depth (m); None: the vehicle file's default depth.
    #[serde(skip)]
    pub from_m: Option<f64>,
    /// Target depth (m).
    pub to_m: f64,
    /// Simulated time (s).
    pub duration_s: f64,
    /// Output sample rate (Hz).
    #[serde(skip)]
    pub sample_rate_hz: f64,
}

impl Default for DepthChangeSpec {
    /// 20 m from the vehicle file's depth, 120 s.
    fn default() -> Self {
        Self {
            from_m: None,
            to_m: 20.0,
            duration_s: 120.0,
            sample_rate_hz: 50.0,
        }
    }
}

/// The settling band: ±max(2 % of the change, 0.1 m).
pub fn settle_band_m(change_m: f64) -> f64 {
    (0.02 * change_m.abs()).max(0.1)
}

impl DepthChangeSpec {
    /// The depth change as a maneuver file.
    pub fn maneuver(&self, vehicle: VehicleChoice) -> Maneuver {
        let step = Step {
            label: Some("new depth setpoint".into()),
            when: Trigger::TimeS(0.0),
            plane: Some(PlaneCommand::DepthM(self.to_m)),
            ..Default::default()
        };
        let name = format!("depth change to {} m", self.to_m);
        let mut m = Maneuver::new(
            name,
            vehicle,
            Dof::Six,
            self.duration_s,
            self.sample_rate_hz,
            vec![step],
        );
        m.initial.depth_m = self.from_m;
        m
    }
}

/// The depth change's metrics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DepthChangeMetrics {
    /// Start depth (m).
    pub from_m: f64,
    /// Target depth (m).
    pub to_m: f64,
    /// Largest excursion beyond the target, in the direction of the change (m, ≥ 0).
    pub depth_overshoot_m: f64,
    /// The same as a percentage of the change.
    pub depth_overshoot_pct: f64,
    /// Largest |θ| (deg).
    pub max_pitch_deg: f64,
    /// Largest |θ| beyond the depth loop's pitch-command limit (deg, ≥ 0).
    pub pitch_overshoot_deg: f64,
    /// From 10 % to 90 % of the change (s).
    pub rise_time_s: Option<f64>,
    /// Time after which the depth stays within the band (s); None if it never settles.
    pub settling_time_s: Option<f64>,
    /// The settling band (± m).
    pub settle_band_m: f64,
    /// Depth at the end (m).
    pub final_depth_m: f64,
    /// Stern-plane angle once a second: [time (s), angle (deg)].
    pub stern_plane_history: Vec<[f64; 2]>,
}

impl DepthChangeMetrics {
    /// Computes the metrics from the run's dense output and samples.
    pub fn from_run(run: &RunResult, spec: &DepthChangeSpec) -> Self {
        let traj = &run.trajectory;
        let (start, end) = (traj.start_s(), run.end_time_s);
        let from = traj.state_at(start).position_m.z;
        let change = spec.to_m - from;
        let direction = change.signum();
        let fraction = |z: f64| if change == 0.0 { 1.0 } else { (z - from) / change };
        let overshoot = traj
            .max(start, end, |s| direction * (s.position_m.z - spec.to_m))
            .map_or(0.0, |m| m.1.max(0.0));
        let max_pitch = traj
            .max(start, end, |s| s.attitude_rad.y.abs())
            .map_or(0.0, |m| m.1.to_degrees());
        let t10 = traj.first_crossing(start, end, |s| fraction(s.position_m.z) - 0.1);
        let t90 = traj.first_crossing(start, end, |s| fraction(s.position_m.z) - 0.9);
        let band = settle_band_m(change);
        let mut edges = traj.crossings(start, end, |s| s.position_m.z - spec.to_m - band);
        edges.extend(traj.crossings(start, end, |s| s.position_m.z - spec.to_m + band));
        let inside_at_end = (traj.state_at(end).position_m.z - spec.to_m).abs() <= band;
        let settling_time_s = inside_at_end.then(|| edges.into_iter().fold(start, f64::max));
        let mut next_second = 0.0;
        let mut history = Vec::new();
        for s in &run.samples {
            if s.time_s >= next_second - 1e-9 {
                history.push([s.time_s, s.actual.stern_plane_rad.to_degrees()]);
                next_second += 1.0;
            }
        }
        Self {
            from_m: from,
            to_m: spec.to_m,
            depth_overshoot_m: overshoot,
            depth_overshoot_pct: if change == 0.0 {
                0.0
            } else {
                100.0 * overshoot / change.abs()
            },
            max_pitch_deg: max_pitch,
            pitch_overshoot_deg: (max_pitch - run.maneuver.autopilot.gains.max_pitch_command_deg).max(0.0),
            rise_time_s: t10.zip(t90).map(|(a, b)| b - a),
            settling_time_s,
            settle_band_m: band,
            final_depth_m: traj.state_at(end).position_m.z,
            stern_plane_history: history,
        }
    }
}

impl StandardManeuver for DepthChangeSpec {
    const KEY: &'static str = "depth-change";

    const DESCRIPTION: &'static str =
        "Run a 6-DOF depth change with the depth autopilot and report overshoot, rise and settling";

    const PARAMETERS: &'static [Parameter] = &[
        Parameter::new(
            "to",
            "to_m",
            ParameterKind::Number,
            "M",
            "Target depth (m, 0 to 11000; the hull must stay below the surface)",
        )
        .required()
        .positional(),
        Parameter::new(
            "from_",
            "from_m",
            ParameterKind::Number,
            "M",
            "Start depth (m; default `depth`, else the vehicle file's environment.default_depth_m)",
        )
        .optional(),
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
        if options.dof == Some(Dof::Three) {
            return Err(ParameterError::new("dof", "3", "a depth change is a 6-DOF maneuver"));
        }
        if options.no_autopilot {
            return Err(ParameterError::new(
                "no_autopilot",
                "",
                "a depth change is made by the depth autopilot",
            ));
        }
        Ok(Self {
            from_m: kw.number("from_")?.or(options.depth_m).or(default.from_m),
            to_m: kw
                .number("to")?
                .ok_or_else(|| ParameterError::new("to", "", "required: the new depth (m)"))?,
            duration_s: kw.positive("duration")?.unwrap_or(default.duration_s),
            sample_rate_hz: options.sample_rate_hz,
        })
    }

    type Metrics = DepthChangeMetrics;

    fn check(&self, vehicle: &Vehicle) -> Result<(), ParameterError> {
        let radius = 0.5 * vehicle.hull.diameter_m;
        let whose = [
            ("to_m", Some(self.to_m), "the target depth"),
            (
                "from_m",
                self.from_m,
                "the start depth (`from_`, or `depth` where `from_` is not given)",
            ),
        ];
        for (field, value, what) in whose {
            if let Some(v) = value {
                if !(v > radius && v <= 11_000.0) {
                    return Err(ParameterError::new(
                        field,
                        v,
                        format!("{what} is allowed in ({radius}, 11000] m (the hull must stay below the surface)"),
                    ));
                }
            }
        }
        check_duration("duration_s", self.duration_s)
    }

    fn maneuver(&self, vehicle: VehicleChoice) -> Maneuver {
        DepthChangeSpec::maneuver(self, vehicle)
    }

    fn label(&self) -> &'static str {
        "depth_change"
    }

    fn metrics(&self, runs: &[LabelledRun]) -> DepthChangeMetrics {
        DepthChangeMetrics::from_run(runs[0].run.result(), self)
    }

    fn summary(&self, vehicle: &Vehicle, runs: &[LabelledRun], m: &DepthChangeMetrics) -> String {
        let what = format!(
            "depth change {} → {} m by the depth autopilot",
            short_number(m.from_m),
            short_number(self.to_m)
        );
        let mut s = Summary::new(vehicle, &what, runs);
        s.metric("rise time", &m.rise_time_s, "s", "10 % to 90 % of the change");
        s.metric(
            "settling time",
            &m.settling_time_s,
            "s",
            &format!("into ±{} m of the target for good", short_number(m.settle_band_m)),
        );
        s.metric("depth overshoot", &m.depth_overshoot_m, "m", "beyond the target");
        s.metric("depth overshoot", &m.depth_overshoot_pct, "%", "of the change");
        s.metric("largest pitch", &m.max_pitch_deg, "deg", "largest |θ| on the way");
        s.metric(
            "pitch overshoot",
            &m.pitch_overshoot_deg,
            "deg",
            "|θ| beyond the depth loop's pitch-command limit",
        );
        s.metric("final depth", &m.final_depth_m, "m", "at the end");
        s.line("(the stern planes' history: --json, --csv)");
        s.events(runs);
        s.finish()
    }

    /// A depth change is always 6-DOF.
    fn set_run_settings(&mut self, _dof: Dof, sample_rate_hz: f64) {
        self.sample_rate_hz = sample_rate_hz;
    }

    fn adopt(&mut self, maneuver: &Maneuver) {
        self.from_m = maneuver.initial.depth_m;
        self.sample_rate_hz = maneuver.sample_rate_hz;
    }
}

impl LabControls for DepthChangeSpec {
    fn sliders(&self) -> Vec<Slider> {
        vec![
            Slider::new("new depth (m)", self.to_m, 1.0..=100.0),
            Slider::new("duration (s)", self.duration_s, 10.0..=600.0),
        ]
    }

    fn set_slider(&mut self, index: usize, value: f64) {
        match index {
            0 => self.to_m = value,
            _ => self.duration_s = value,
        }
    }

    fn live_rows(&self, run: &RunResult) -> Vec<MetricRow> {
        let m = DepthChangeMetrics::from_run(run, self);
        vec![
            row("depth now", live_value(Some(m.final_depth_m), "m")),
            row("overshoot", live_value(Some(m.depth_overshoot_m), "m")),
            row("rise time", live_value(m.rise_time_s, "s")),
            row("settling time", live_value(m.settling_time_s, "s")),
            row("largest pitch", live_value(Some(m.max_pitch_deg), "deg")),
        ]
    }
}

impl Swept for DepthChangeSpec {}

impl Studied for DepthChangeSpec {}
