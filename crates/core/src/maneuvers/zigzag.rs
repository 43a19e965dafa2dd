//! The zig-zag (Kempf) maneuver Z δ/ψs in the horizontal plane, or its vertical equivalent in pitch (reference
//! `maneuvering-tests.md` §1; definitions in `docs/metrics.md`): the rudder is put to +δ at t = 0 and reversed
//! each time the heading change reaches ±ψs; the switches are events located on the dense output.

use crate::engine::program::{PlaneCommand, RudderCommand};
use serde::{Deserialize, Serialize};

use super::error::ParameterError;
use super::keywords::{Keywords, RunOptions};
use super::parameter::{Choice, Parameter, ParameterKind};
use super::standard::{
    unknown_parameter, LabControls, LabelledRun, MetricRow, Scalar, Slider, StandardManeuver, Studied, Swept,
};
use super::summary::{live_list, live_value, row, Summary};
use super::turn::{check_duration, check_rudder};
use crate::analysis::stability::HorizontalStability;
use crate::engine::program::{Maneuver, Step, Trigger, VehicleChoice};
use crate::engine::RunResult;
use crate::model::motion::{Dof, State};
use crate::model::vehicle::{exact_number, short_number, Vehicle};

/// Which plane the zig-zag is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Plane {
    /// Rudder ±δ, switching at heading change ±ψs.
    Horizontal,
    /// Stern planes ±δs, switching at pitch ±θs (6-DOF only).
    Vertical,
}

/// A zig-zag to run. In a maneuver file's `[standard]` table: `rudder_deg`, `switch_deg`, `plane`, `switches`,
/// `duration_s`; the DOF and the sample rate are the maneuver's own.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ZigzagSpec {
    /// Rudder (or stern-plane) angle δ (deg); its sign sets the first turn's side.
    pub rudder_deg: f64,
    /// Switching heading change (or pitch) ψs (deg), in (0, 180).
    pub switch_deg: f64,
    /// Plane.
    pub plane: Plane,
    /// Number of switches.
    pub switches: usize,
    /// Degrees of freedom (3 by default, as the thesis's turns; 6 for the vertical plane).
    #[serde(skip)]
    pub dof: Dof,
    /// Fixed duration (s); None: the run stops at the check of yaw after the last switch.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub duration_s: Option<f64>,
    /// Output sample rate (Hz).
    #[serde(skip)]
    pub sample_rate_hz: f64,
}

impl Default for ZigzagSpec {
    fn default() -> Self {
        Self {
            rudder_deg: 10.0,
            switch_deg: 10.0,
            plane: Plane::Horizontal,
            switches: 4,
            dof: Dof::Three,
            duration_s: None,
            sample_rate_hz: 50.0,
        }
    }
}

/// Longest zig-zag without a given duration (s); it normally ends at its last check of yaw long before.
const OPEN_DURATION_S: f64 = 1200.0;

impl ZigzagSpec {
    /// The zig-zag as a maneuver file: the first deflection at t = 0, one step per switch, and (without a fixed
    /// duration) a stop at the heading (or pitch) extreme after the last switch.
    pub fn maneuver(&self, vehicle: VehicleChoice) -> Maneuver {
        let side = if self.rudder_deg < 0.0 { -1.0 } else { 1.0 };
        let delta = self.rudder_deg.abs();
        let vertical = self.plane == Plane::Vertical;
        // A positive stern plane pitches the nose down, so the first vertical switch comes at −θs.
        let first_switch_sign = if vertical { -side } else { side };
        let deflect = |sign: f64| -> Step {
            if vertical {
                Step {
                    plane: Some(PlaneCommand::AngleDeg(sign * delta)),
                    ..Default::default()
                }
            } else {
                Step {
                    rudder: Some(RudderCommand::AngleDeg(sign * delta)),
                    ..Default::default()
                }
            }
        };
        let mut steps = vec![Step {
            label: Some("execute".into()),
            when: Trigger::TimeS(0.0),
            ..deflect(side)
        }];
        for k in 0..self.switches {
            let alternate = if k % 2 == 0 { 1.0 } else { -1.0 };
            let at = first_switch_sign * alternate * self.switch_deg;
            steps.push(Step {
                label: Some(format!("switch {}", k + 1)),
                when: if vertical {
                    Trigger::PitchDeg(at)
                } else {
                    Trigger::HeadingChangeDeg(at)
                },
                ..deflect(-side * alternate)
            });
        }
        if self.duration_s.is_none() {
            steps.push(Step {
                label: Some("check after the last switch".into()),
                when: if vertical {
                    Trigger::PitchRateDegS(0.0)
                } else {
                    Trigger::YawRateDegS(0.0)
                },
                stop: true,
                ..Default::default()
            });
        }
        let plane = if vertical { "vertical " } else { "" };
        let name = format!("{plane}zig-zag {}/{}", self.rudder_deg, self.switch_deg);
        let duration_s = self.duration_s.unwrap_or(OPEN_DURATION_S);
        let mut maneuver = Maneuver::new(name, vehicle, self.dof, duration_s, self.sample_rate_hz, steps);
        if vertical {
            maneuver.autopilot.depth_hold = Some(false);
        }
        maneuver
    }
}

/// The zig-zag's metrics (reference §1). Angles are heading changes (or pitch for the vertical plane).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ZigzagMetrics {
    /// Overshoot after each switch whose check was reached (deg).
    pub overshoot_deg: Vec<f64>,
    /// Time of each switch (s).
    pub switch_times_s: Vec<f64>,
    /// From t = 0 to the first switch (s).
    pub initial_turning_time_s: Option<f64>,
    /// From each switch to the extreme that follows it (s).
    pub time_to_check_s: Vec<f64>,
    /// From the 1st to the 3rd switch (s).
    pub period_s: Option<f64>,
    /// Largest |r| (deg/s) (|q| for the vertical plane).
    pub max_rate_deg_s: f64,
    /// Vertical plane: the depth excursion beyond its value at each switch before the next (m).
    pub depth_overshoot_m: Vec<f64>,
}

impl ZigzagMetrics {
    /// Computes the metrics from the run's events and dense output.
    pub fn from_run(run: &RunResult, spec: &ZigzagSpec) -> Self {
        let vertical = spec.plane == Plane::Vertical;
        let traj = &run.trajectory;
        let end = run.end_time_s;
        let switch_times_s = run.event_times(1..spec.switches + 1);
        let heading0 = run.initial_heading_rad;
        let angle = |s: &State| {
            if vertical {
                s.attitude_rad.y
            } else {
                s.attitude_rad.z - heading0
            }
        };
        let rate = |s: &State| if vertical { s.rate_rad_s.y } else { s.rate_rad_s.z };
        let mut overshoot_deg = Vec::new();
        let mut time_to_check_s = Vec::new();
        let mut depth_overshoot_m = Vec::new();
        for (k, &ts) in switch_times_s.iter().enumerate() {
            let at_switch = traj.state_at(ts);
            let sign = angle(&at_switch).signum();
            let check = traj
                .first_crossing(ts + 1e-9, end, rate)
                .or_else(|| (rate(&traj.state_at(end)).abs() < 1e-9).then_some(end));
            let Some(t_check) = check else { break };
            overshoot_deg.push((sign * angle(&traj.state_at(t_check))).to_degrees() - spec.switch_deg);
            time_to_check_s.push(t_check - ts);
            if vertical {
                let next = switch_times_s.get(k + 1).copied().unwrap_or(end);
                let z0 = at_switch.position_m.z;
                // Nose up (θ > 0 at the switch) means the vehicle was rising: the excursion is upwards.
                let direction = -sign;
                let excursion = traj
                    .max(ts, next, |s| direction * (s.position_m.z - z0))
                    .map_or(0.0, |m| m.1);
                depth_overshoot_m.push(excursion.max(0.0));
            }
        }
        let max_rate_deg_s = traj
            .max(traj.start_s(), end, |s| rate(s).abs())
            .map_or(0.0, |m| m.1.to_degrees());
        Self {
            initial_turning_time_s: switch_times_s.first().copied(),
            period_s: (switch_times_s.len() >= 3).then(|| switch_times_s[2] - switch_times_s[0]),
            overshoot_deg,
            switch_times_s,
            time_to_check_s,
            max_rate_deg_s,
            depth_overshoot_m,
        }
    }
}

/// First-order Nomoto model T·ṙ + r = K·δ fitted by least squares to a horizontal run (reference §4, as ShipMMG
/// fits it to a zig-zag): ṙ = a·r + b·δ over the samples, ṙ from the dense trajectory, δ the rudder the surface has;
/// K = −b/a (1/s), T = −1/a (s). `None` when the run has no rudder motion to fit.
pub fn nomoto_fit(run: &RunResult) -> Option<(f64, f64)> {
    let traj = &run.trajectory;
    let h = 1e-5;
    let (start, end) = (traj.start_s() + h, run.end_time_s - h);
    let (mut srr, mut srd, mut sdd, mut syr, mut syd) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for s in run.samples.iter().filter(|s| s.time_s > start && s.time_s < end) {
        let r = s.state.rate_rad_s.z;
        let delta = s.actual.rudder_rad;
        let r_dot = (traj.state_at(s.time_s + h).rate_rad_s.z - traj.state_at(s.time_s - h).rate_rad_s.z) / (2.0 * h);
        srr += r * r;
        srd += r * delta;
        sdd += delta * delta;
        syr += r_dot * r;
        syd += r_dot * delta;
    }
    let det = srr * sdd - srd * srd;
    if det.abs() < 1e-300 || sdd == 0.0 {
        return None;
    }
    let a = (syr * sdd - syd * srd) / det;
    let b = (srr * syd - srd * syr) / det;
    (a < 0.0).then(|| (-b / a, -1.0 / a))
}

/// A Nomoto model's gain and time constant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct Nomoto {
    /// Steady yaw rate per rudder angle (1/s).
    pub K_per_s: f64,
    /// Time constant (s).
    pub T_s: f64,
}

/// What the zig-zag's plane adds to its report.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ZigzagPlaneReport {
    /// The horizontal zig-zag: the largest yaw rate and the Nomoto models.
    Horizontal {
        /// Largest |r| (deg/s).
        max_yaw_rate_deg_s: f64,
        /// Nomoto K, T fitted to this zig-zag (reference §4).
        nomoto_fit: Option<Nomoto>,
        /// Nomoto K, T of the linear model (null where there is no straight-run trim).
        nomoto_linear: Option<Nomoto>,
    },
    /// The vertical zig-zag: the largest pitch rate and the depth excursions.
    Vertical {
        /// Largest |q| (deg/s).
        max_pitch_rate_deg_s: f64,
        /// The depth excursion after each switch (m).
        depth_overshoot_m: Vec<f64>,
    },
}

/// The zig-zag's report: the keys of `dorsal zigzag --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ZigzagReport {
    /// Overshoot after each switch whose check was reached (deg).
    pub overshoot_deg: Vec<f64>,
    /// Time of each switch (s).
    pub switch_times_s: Vec<f64>,
    /// From t = 0 to the first switch (s).
    pub initial_turning_time_s: Option<f64>,
    /// From each switch to the extreme that follows it (s).
    pub time_to_check_s: Vec<f64>,
    /// From the 1st to the 3rd switch (s).
    pub period_s: Option<f64>,
    /// The plane's own metrics.
    #[serde(flatten)]
    pub plane: ZigzagPlaneReport,
}

impl ZigzagReport {
    /// The largest |r| (deg/s) of a horizontal zig-zag, |q| of a vertical one.
    pub fn max_rate_deg_s(&self) -> f64 {
        match self.plane {
            ZigzagPlaneReport::Horizontal { max_yaw_rate_deg_s, .. } => max_yaw_rate_deg_s,
            ZigzagPlaneReport::Vertical {
                max_pitch_rate_deg_s, ..
            } => max_pitch_rate_deg_s,
        }
    }

    /// The report of a zig-zag run.
    pub fn of(run: &crate::simulator::Run, spec: &ZigzagSpec) -> Self {
        let m = ZigzagMetrics::from_run(run.result(), spec);
        let plane = match spec.plane {
            Plane::Horizontal => {
                let fit = nomoto_fit(run.result()).map(|(k, t)| Nomoto { K_per_s: k, T_s: t });
                let model = run.models().nearest(run.result().last().fin_fraction);
                let linear = HorizontalStability::of_straight_run(model).ok().map(|l| Nomoto {
                    K_per_s: l.nomoto_k_per_s,
                    T_s: l.nomoto_t_s(),
                });
                ZigzagPlaneReport::Horizontal {
                    max_yaw_rate_deg_s: m.max_rate_deg_s,
                    nomoto_fit: fit,
                    nomoto_linear: linear,
                }
            }
            Plane::Vertical => ZigzagPlaneReport::Vertical {
                max_pitch_rate_deg_s: m.max_rate_deg_s,
                depth_overshoot_m: m.depth_overshoot_m.clone(),
            },
        };
        Self {
            overshoot_deg: m.overshoot_deg,
            switch_times_s: m.switch_times_s,
            initial_turning_time_s: m.initial_turning_time_s,
            time_to_check_s: m.time_to_check_s,
            period_s: m.period_s,
            plane,
        }
    }
}

impl StandardManeuver for ZigzagSpec {
    const KEY: &'static str = "zigzag";

    const DESCRIPTION: &'static str =
        "Run a zig-zag Z δ/ψs (horizontal, or vertical in 6-DOF) and report its overshoots, switch times and period";

    const PARAMETERS: &'static [Parameter] = &[
        Parameter::new(
            "rudder",
            "rudder_deg",
            ParameterKind::Number,
            "DEG",
            "Rudder (or stern-plane) angle δ (deg, within the vehicle's limit, not 0); its sign picks the first side",
        )
        .positional(),
        Parameter::new(
            "switch",
            "switch_deg",
            ParameterKind::Number,
            "DEG",
            "Switching heading change (or pitch) ψs (deg, in (0, 180); in (0, 60] for the vertical plane)",
        )
        .positional(),
        Parameter::new(
            "plane",
            "plane",
            ParameterKind::Choice {
                choices: &[
                    Choice {
                        name: "horizontal",
                        help: "Rudder, switching on the heading change",
                    },
                    Choice {
                        name: "vertical",
                        help: "Stern planes, switching on the pitch (6-DOF)",
                    },
                ],
            },
            "PLANE",
            "Plane of the zig-zag",
        ),
        Parameter::new(
            "switches",
            "switches",
            ParameterKind::Count,
            "N",
            "Number of switches (1 to 100)",
        ),
        Parameter::new(
            "duration",
            "duration_s",
            ParameterKind::Positive,
            "S",
            "Run this long (s, at most 7200) instead of stopping at the check of yaw after the last switch",
        )
        .optional(),
    ];

    fn from_keywords(kw: &mut Keywords, options: &RunOptions) -> Result<Self, ParameterError> {
        let default = Self::default();
        let plane = match kw.choice("plane", &["horizontal", "vertical"])? {
            Some("vertical") => Plane::Vertical,
            Some(_) => Plane::Horizontal,
            None => default.plane,
        };
        if plane == Plane::Vertical && options.dof == Some(Dof::Three) {
            return Err(ParameterError::new("plane", "vertical", "needs `dof` 6"));
        }
        Ok(Self {
            rudder_deg: kw.number("rudder")?.unwrap_or(default.rudder_deg),
            switch_deg: kw.number("switch")?.unwrap_or(default.switch_deg),
            plane,
            switches: kw.count("switches")?.unwrap_or(default.switches),
            dof: options.dof.unwrap_or(if plane == Plane::Vertical {
                Dof::Six
            } else {
                default.dof
            }),
            duration_s: kw.positive("duration")?.or(default.duration_s),
            sample_rate_hz: options.sample_rate_hz,
        })
    }

    type Metrics = ZigzagReport;

    fn check(&self, vehicle: &Vehicle) -> Result<(), ParameterError> {
        if self.rudder_deg == 0.0 {
            return Err(ParameterError::new("rudder_deg", 0, "a zig-zag needs a rudder angle"));
        }
        check_rudder("rudder_deg", self.rudder_deg, vehicle)?;
        // A heading change switches below a half turn; a pitch at most at 60° (the vertical plane's own bound).
        let (allowed, ok) = if self.plane == Plane::Vertical {
            ("(0, 60]", self.switch_deg > 0.0 && self.switch_deg <= 60.0)
        } else {
            ("(0, 180)", self.switch_deg > 0.0 && self.switch_deg < 180.0)
        };
        if !ok {
            return Err(ParameterError::new(
                "switch_deg",
                exact_number(self.switch_deg),
                format!("allowed {allowed} deg"),
            ));
        }
        if !(1..=100).contains(&self.switches) {
            return Err(ParameterError::new("switches", self.switches, SWITCHES_ALLOWED));
        }
        if let Some(d) = self.duration_s {
            check_duration("duration_s", d)?;
        }
        Ok(())
    }

    fn maneuver(&self, vehicle: VehicleChoice) -> Maneuver {
        ZigzagSpec::maneuver(self, vehicle)
    }

    fn metrics(&self, runs: &[LabelledRun]) -> ZigzagReport {
        ZigzagReport::of(&runs[0].run, self)
    }

    fn summary(&self, vehicle: &Vehicle, runs: &[LabelledRun], m: &ZigzagReport) -> String {
        let vertical = self.plane == Plane::Vertical;
        let (plane, angle, switch) = if vertical {
            ("vertical zig-zag, stern planes", "pitch", "θs")
        } else {
            ("zig-zag, rudder", "heading change", "ψs")
        };
        let what = format!(
            "{plane} ±{}° switching at ±{}° of {angle}, {} switches",
            short_number(self.rudder_deg.abs()),
            short_number(self.switch_deg),
            self.switches
        );
        let mut s = Summary::new(vehicle, &what, runs);
        s.metric(
            "overshoots",
            &m.overshoot_deg,
            "deg",
            &format!("{angle} beyond ±{switch} after each switch"),
        );
        if let ZigzagPlaneReport::Vertical { depth_overshoot_m, .. } = &m.plane {
            s.metric(
                "depth excursions",
                depth_overshoot_m,
                "m",
                "largest depth change after each switch",
            );
        }
        s.metric(
            "switch times",
            &m.switch_times_s,
            "s",
            &format!("when the {angle} reached ±{switch}"),
        );
        s.metric(
            "initial turning time",
            &m.initial_turning_time_s,
            "s",
            "from the execute to the first switch",
        );
        s.metric(
            "times to check",
            &m.time_to_check_s,
            "s",
            &format!("each switch to the {angle} extreme after it"),
        );
        s.metric("period", &m.period_s, "s", "one whole cycle (first to third switch)");
        match &m.plane {
            ZigzagPlaneReport::Vertical {
                max_pitch_rate_deg_s, ..
            } => {
                s.metric("largest rate", max_pitch_rate_deg_s, "deg/s", "largest |q|");
            }
            ZigzagPlaneReport::Horizontal {
                max_yaw_rate_deg_s,
                nomoto_fit,
                nomoto_linear,
            } => {
                s.metric("largest rate", max_yaw_rate_deg_s, "deg/s", "largest |r|");
                for (n, how) in [
                    (nomoto_fit, "fitted to this response"),
                    (nomoto_linear, "of the linear model"),
                ] {
                    s.metric(
                        "Nomoto K",
                        &n.map(|n| n.K_per_s),
                        "1/s",
                        &format!("steady yaw rate per rudder angle, {how}"),
                    );
                    s.metric("Nomoto T", &n.map(|n| n.T_s), "s", &format!("time constant, {how}"));
                }
            }
        }
        s.events(runs);
        s.finish()
    }

    fn set_run_settings(&mut self, dof: Dof, sample_rate_hz: f64) {
        self.dof = dof;
        self.sample_rate_hz = sample_rate_hz;
    }

    fn scalars(&self, primary: &RunResult) -> Vec<Scalar> {
        let m = ZigzagMetrics::from_run(primary, self);
        vec![
            Scalar::number("overshoot_1_deg", m.overshoot_deg.first().copied()),
            Scalar::number("overshoot_2_deg", m.overshoot_deg.get(1).copied()),
            Scalar::number("initial_turning_time_s", m.initial_turning_time_s),
            Scalar::number("time_to_check_1_s", m.time_to_check_s.first().copied()),
            Scalar::number("period_s", m.period_s),
            Scalar::number("max_yaw_rate_deg_s", m.max_rate_deg_s),
        ]
    }
}

impl LabControls for ZigzagSpec {
    fn sliders(&self) -> Vec<Slider> {
        vec![
            Slider::new("switches", self.switches as f64, 1.0..=12.0),
            Slider::new("rudder (deg)", self.rudder_deg, -30.0..=30.0),
            Slider::new("switch heading (deg)", self.switch_deg, 1.0..=45.0),
        ]
    }

    fn set_slider(&mut self, index: usize, value: f64) {
        match index {
            0 => self.switches = value.round().max(1.0) as usize,
            1 => self.rudder_deg = value,
            _ => self.switch_deg = value,
        }
    }

    fn live_rows(&self, run: &RunResult) -> Vec<MetricRow> {
        let m = ZigzagMetrics::from_run(run, self);
        vec![
            row("initial turning time", live_value(m.initial_turning_time_s, "s")),
            row("overshoots", live_list(&m.overshoot_deg, "deg")),
            row("switch times", live_list(&m.switch_times_s, "s")),
            row("period", live_value(m.period_s, "s")),
            row("largest yaw rate", live_value(Some(m.max_rate_deg_s), "deg/s")),
        ]
    }
}

impl Swept for ZigzagSpec {
    const SWEPT: &'static [&'static str] = &["switch_deg", "switches"];

    fn set_parameter(&mut self, field: &str, value: f64) -> Result<(), ParameterError> {
        match field {
            "rudder_deg" => self.rudder_deg = value,
            "switch_deg" => self.switch_deg = value,
            "switches" if value.fract() == 0.0 && (1.0..=100.0).contains(&value) => self.switches = value as usize,
            "switches" => return Err(ParameterError::new("switches", exact_number(value), SWITCHES_ALLOWED)),
            _ => return Err(unknown_parameter(field, Self::KEY)),
        }
        Ok(())
    }

    fn parameter(&self, field: &str) -> Option<f64> {
        match field {
            "switch_deg" => Some(self.switch_deg),
            "switches" => Some(self.switches as f64),
            _ => None,
        }
    }
}

impl Studied for ZigzagSpec {
    /// The δ/δ zig-zag's first and second overshoots.
    const STUDIED: &'static [(&'static str, &'static str)] = &[
        ("overshoot_1_deg", "overshoot_1_deg"),
        ("overshoot_2_deg", "overshoot_2_deg"),
    ];

    fn studied_at(rudder_deg: f64) -> Option<Self> {
        Some(Self {
            rudder_deg,
            switch_deg: rudder_deg,
            sample_rate_hz: 1.0,
            ..Default::default()
        })
    }
}

/// The allowed numbers of switches.
const SWITCHES_ALLOWED: &str = "allowed whole numbers 1 to 100";
