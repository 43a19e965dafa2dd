//! A lawnmower survey (reference `currents-guidance.md` §4): N lanes of length L, spacing s, the first toward
//! `heading_deg`, the others alternating, each next lane to starboard of the last; waypoints at the lane ends, the
//! turn between lanes the short leg from one lane's end to the next one's start. The vehicle follows them by the
//! mission's line-of-sight guidance ([`crate::engine::guidance`]). Its metrics are the mission's
//! ([`MissionReport`]) and the overshoot into each new lane after a turn.

use serde::{Deserialize, Serialize};

use super::error::ParameterError;
use super::keywords::{Keywords, RunOptions};
use super::mission::MissionReport;
use super::parameter::{Choice, Parameter, ParameterKind};
use super::standard::{
    unknown_parameter, FinGiven, LabControls, LabelledRun, MetricRow, Scalar, Slider, StandardManeuver, Studied, Swept,
};
use super::summary::{live_value, row, Summary};
use crate::engine::guidance::{leg_errors, Guidance, Law, Waypoint};
use crate::engine::limits::MAX_DURATION_S;
use crate::engine::program::{FinCommand, Maneuver, Step, Trigger, VehicleChoice};
use crate::engine::RunResult;
use crate::model::motion::{Dof, State};
use crate::model::vehicle::{short_number, Vehicle};

/// A survey to run. In a maneuver file's `[standard]` table: `lanes`, `spacing_m`, `length_m`, `heading_deg`,
/// `law` (the file's own `[[waypoint]]` and `[guidance]` are what runs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SurveySpec {
    /// Number of lanes (2 to 50).
    pub lanes: usize,
    /// Distance between neighbouring lanes (m).
    pub spacing_m: f64,
    /// Length of each lane (m).
    pub length_m: f64,
    /// Heading of the first lane (deg, clockwise from north = x).
    pub heading_deg: f64,
    /// The line-of-sight law.
    pub law: Law,
    /// When the dorsal fin is erected: `turns` erects it as each turn starts and folds it once on the new lane
    /// (the vehicle's fin starting retracted); `never` and `always` leave it as the vehicle has it.
    pub fin: FinPolicy,
    /// 3-DOF or 6-DOF (at depth, the depth autopilot on).
    #[serde(skip)]
    pub dof: Dof,
    /// 6-DOF: the survey's depth (m), given to every waypoint, so that ALOS steers the depth too (3-D ALOS); none:
    /// the depth autopilot holds the start depth.
    #[serde(skip)]
    pub depth_m: Option<f64>,
    /// Output sample rate (Hz).
    #[serde(skip)]
    pub sample_rate_hz: f64,
}

impl Default for SurveySpec {
    fn default() -> Self {
        Self {
            lanes: 4,
            spacing_m: 20.0,
            length_m: 100.0,
            heading_deg: 0.0,
            law: Law::Alos,
            fin: FinPolicy::Never,
            dof: Dof::Three,
            depth_m: None,
            sample_rate_hz: 5.0,
        }
    }
}

/// When a survey erects its dorsal fin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FinPolicy {
    /// Retracted throughout.
    Never,
    /// Erected throughout.
    Always,
    /// Erected as each turn starts, folded once the vehicle is on the new lane (within [`ON_LANE_M`] and
    /// [`ON_LANE_DEG`]).
    Turns,
}

impl FinPolicy {
    /// Its name in files and keywords.
    pub fn key(self) -> &'static str {
        match self {
            FinPolicy::Never => "never",
            FinPolicy::Always => "always",
            FinPolicy::Turns => "turns",
        }
    }
}

/// `--fin turns` folds the fin once the vehicle is this close to the new lane (m) …
pub const ON_LANE_M: f64 = 1.0;
/// … and its heading this close to the lane's (deg).
pub const ON_LANE_DEG: f64 = 10.0;

/// The fraction of a lane, from its start, in which the overshoot after the turn into it is measured.
const OVERSHOOT_PART: f64 = 0.3;

impl SurveySpec {
    /// The waypoints: the ends of each lane, in the order the vehicle sails them.
    pub fn waypoints(&self) -> Vec<Waypoint> {
        let (s, c) = self.heading_deg.to_radians().sin_cos();
        // Along the first lane (c, s); to its starboard (−s, c).
        let point = |lane: usize, along: f64| {
            let across = lane as f64 * self.spacing_m;
            Waypoint {
                x_m: along * c - across * s,
                y_m: along * s + across * c,
                depth_m: self.depth_m.filter(|_| self.dof == Dof::Six),
                speed_m_s: None,
            }
        };
        (0..self.lanes)
            .flat_map(|lane| {
                let (a, b) = if lane % 2 == 0 {
                    (0.0, self.length_m)
                } else {
                    (self.length_m, 0.0)
                };
                [point(lane, a), point(lane, b)]
            })
            .collect()
    }

    /// The path's length: the lanes and the turns between them (m).
    fn path_m(&self) -> f64 {
        self.lanes as f64 * self.length_m + (self.lanes - 1) as f64 * self.spacing_m
    }

    /// The simulated time allowed: twice the path's length at 1 m/s and two minutes, within the bound.
    fn duration_s(&self) -> f64 {
        (2.0 * self.path_m() + 120.0).min(MAX_DURATION_S)
    }

    /// The steps of `--fin turns`: at the start of each turn (the odd legs) erect the fin; when the next lane
    /// starts, wait until the vehicle is on it, then fold the fin.
    fn fin_steps(&self) -> Vec<Step> {
        (1..2 * self.lanes - 1)
            .step_by(2)
            .flat_map(|turn| {
                [
                    Step {
                        label: Some(format!("turn {}: erect the fin", turn.div_ceil(2))),
                        when: Trigger::LegStarted(turn),
                        dorsal: Some(FinCommand::Deploy),
                        ..Default::default()
                    },
                    Step {
                        label: Some(format!("lane {}", turn.div_ceil(2) + 1)),
                        when: Trigger::LegStarted(turn + 1),
                        ..Default::default()
                    },
                    Step {
                        label: Some("on the lane: fold the fin".into()),
                        when: Trigger::OnPath {
                            cross_track_m: ON_LANE_M,
                            heading_deg: ON_LANE_DEG,
                        },
                        dorsal: Some(FinCommand::Retract),
                        ..Default::default()
                    },
                ]
            })
            .collect()
    }

    /// The survey's program: its waypoints with the law's default gains.
    pub fn maneuver(&self, vehicle: VehicleChoice) -> Maneuver {
        let name = format!(
            "survey: {} lanes of {} m, {} m apart ({})",
            self.lanes,
            short_number(self.length_m),
            short_number(self.spacing_m),
            law_name(self.law)
        );
        let mut m = Maneuver::new(
            name,
            vehicle,
            self.dof,
            self.duration_s(),
            self.sample_rate_hz,
            Vec::new(),
        );
        if self.dof == Dof::Six {
            m.initial.depth_m = self.depth_m;
        }
        m.waypoints = self.waypoints();
        if self.fin == FinPolicy::Turns {
            m.steps = self.fin_steps();
        }
        m.guidance = Some(Guidance {
            law: self.law,
            ..Default::default()
        });
        m
    }
}

fn law_name(law: Law) -> &'static str {
    match law {
        Law::Los => "LOS",
        Law::Ilos => "ILOS",
        Law::Alos => "ALOS",
    }
}

/// A survey's metrics: the mission's, and the overshoot into each lane after a turn.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SurveyReport {
    /// The mission's metrics.
    #[serde(flatten)]
    pub mission: MissionReport,
    /// For each lane after the first that was reached: how far the vehicle went past its line, away from the turn,
    /// in its first 30 % (m).
    pub lane_overshoot_m: Vec<f64>,
    /// The largest of them (m), null with one lane reached.
    pub max_lane_overshoot_m: Option<f64>,
}

impl SurveyReport {
    /// The report of a survey's run.
    pub fn of(run: &crate::simulator::Run) -> Self {
        let result = run.result();
        let lane_overshoot_m = lane_overshoots(result);
        Self {
            mission: MissionReport::of(run).unwrap_or_else(|| MissionReport::empty(result)),
            max_lane_overshoot_m: lane_overshoot_m.iter().copied().reduce(f64::max),
            lane_overshoot_m,
        }
    }
}

/// The overshoot into each lane after the first (legs 2, 4, …): how far the vehicle goes past the lane's line, to
/// the side away from the turn it came from (the side it was on as the lane began), while less than 30 % along the
/// lane (m; 0 when it never crosses), on the dense output over the lane's located span.
fn lane_overshoots(result: &RunResult) -> Vec<f64> {
    let (Some((waypoints, _)), Some(spans)) = (result.maneuver.mission(), result.leg_spans()) else {
        return Vec::new();
    };
    let trajectory = &result.trajectory;
    spans
        .iter()
        .filter(|span| span.leg > 0 && span.leg % 2 == 0)
        .map(|span| {
            let (from, to) = (&waypoints[span.leg], &waypoints[span.leg + 1]);
            let errors = |s: &State| leg_errors(from, to, s.position_m.x, s.position_m.y);
            let length = (to.x_m - from.x_m).hypot(to.y_m - from.y_m);
            let side = errors(&trajectory.state_at(span.start_s)).cross_m.signum();
            let early_end = trajectory
                .first_crossing(span.start_s, span.end_s, |s| {
                    errors(s).along_m - OVERSHOOT_PART * length
                })
                .unwrap_or(span.end_s);
            trajectory
                .max(span.start_s, early_end, |s| -side * errors(s).cross_m)
                .map_or(0.0, |(_, m)| m.max(0.0))
        })
        .collect()
}

impl StandardManeuver for SurveySpec {
    const KEY: &'static str = "survey";

    const DESCRIPTION: &'static str =
        "Run a lawnmower survey by waypoint guidance (LOS, ILOS, ALOS) and report its legs, \
         cross-track, time and energy";

    const PARAMETERS: &'static [Parameter] = &[
        Parameter::new("lanes", "lanes", ParameterKind::Count, "N", "Number of lanes (2 to 50)"),
        Parameter::new(
            "spacing",
            "spacing_m",
            ParameterKind::Number,
            "M",
            "Distance between neighbouring lanes (m, beyond the acceptance radius of 5 m, at most 1000)",
        ),
        Parameter::new(
            "length",
            "length_m",
            ParameterKind::Number,
            "M",
            "Length of each lane (m, beyond 5, at most 5000)",
        ),
        Parameter::new(
            "heading",
            "heading_deg",
            ParameterKind::Number,
            "DEG",
            "Heading of the first lane (deg, clockwise from north = x); the next lanes lie to its starboard",
        ),
        Parameter::new(
            "guidance",
            "law",
            ParameterKind::Choice {
                choices: &[
                    Choice {
                        name: "los",
                        help: "Proportional LOS (no current compensation)",
                    },
                    Choice {
                        name: "ilos",
                        help: "Integral LOS",
                    },
                    Choice {
                        name: "alos",
                        help: "Adaptive LOS",
                    },
                ],
            },
            "GUIDANCE",
            "The line-of-sight law",
        ),
        Parameter::new(
            "fin",
            "fin",
            ParameterKind::Choice {
                choices: &[
                    Choice {
                        name: "never",
                        help: "Retracted throughout (as `no_dorsal`)",
                    },
                    Choice {
                        name: "always",
                        help: "Erected throughout (the vehicle file's fin, or the one the dorsal keywords give)",
                    },
                    Choice {
                        name: "turns",
                        help: "Erected as each turn starts, folded once on the new lane (|y_e| < 1 m, heading \
                               within 10°)",
                    },
                ],
            },
            "FIN",
            "When the dorsal fin is erected (compared with the fin and without it: always, or turns, against never)",
        ),
    ];

    const RUN_LENGTH: &'static str = "the survey's time (from `lanes`, `length` and `spacing`)";

    fn from_keywords(kw: &mut Keywords, options: &RunOptions) -> Result<Self, ParameterError> {
        let default = Self::default();
        let law = match kw.choice("guidance", &["los", "ilos", "alos"])? {
            Some("los") => Law::Los,
            Some("ilos") => Law::Ilos,
            Some(_) => Law::Alos,
            None => default.law,
        };
        let fin = match kw.choice("fin", &["never", "always", "turns"])? {
            Some("always") => FinPolicy::Always,
            Some("turns") => FinPolicy::Turns,
            Some(_) => FinPolicy::Never,
            None => default.fin,
        };
        Ok(Self {
            lanes: kw.count("lanes")?.unwrap_or(default.lanes),
            spacing_m: kw.number("spacing")?.unwrap_or(default.spacing_m),
            length_m: kw.number("length")?.unwrap_or(default.length_m),
            heading_deg: kw.number("heading")?.unwrap_or(default.heading_deg),
            law,
            fin,
            dof: options.dof.unwrap_or(default.dof),
            depth_m: options.depth_m,
            sample_rate_hz: options.sample_rate_hz,
        })
    }

    fn fin_deployed(&self) -> Option<bool> {
        // Erected throughout, or retracted at the start (the program erects it in each turn).
        Some(self.fin == FinPolicy::Always)
    }

    fn check_fin(&self, fin: FinGiven) -> Result<(), ParameterError> {
        match self.fin {
            FinPolicy::Always | FinPolicy::Turns if fin.retracted => {
                Err(ParameterError::new("fin", self.fin.key(), "conflicts with `no_dorsal`"))
            }
            FinPolicy::Never => match &fin.erected_by {
                Some(keyword) => Err(ParameterError::new(
                    "fin",
                    "never",
                    format!("`{keyword}` erects the fin; give `fin` always (or leave the fin's geometry out)"),
                )),
                None => Ok(()),
            },
            _ => Ok(()),
        }
    }

    fn with_fin(&self) -> Self {
        let mut with = *self;
        if with.fin == FinPolicy::Never {
            with.fin = FinPolicy::Always;
        }
        with
    }

    type Metrics = SurveyReport;

    fn check(&self, vehicle: &Vehicle) -> Result<(), ParameterError> {
        if !(2..=50).contains(&self.lanes) {
            return Err(ParameterError::new("lanes", self.lanes, "allowed 2 to 50"));
        }
        let radius = Guidance::default().acceptance_radius_m;
        for (field, value, max) in [
            ("spacing_m", self.spacing_m, 1000.0),
            ("length_m", self.length_m, 5000.0),
        ] {
            if !(value.is_finite() && value > radius && value <= max) {
                return Err(ParameterError::new(
                    field,
                    value,
                    format!("allowed ({radius}, {max}] m (longer than the acceptance radius)"),
                ));
            }
        }
        if !(self.heading_deg.is_finite() && self.heading_deg.abs() <= 360.0) {
            return Err(ParameterError::new(
                "heading_deg",
                self.heading_deg,
                "allowed [-360, 360] deg",
            ));
        }
        // A path the vehicle cannot fly within a run's longest time at its cruise speed is refused before the work.
        let path = self.path_m();
        let speed = vehicle.propulsion.cruise_speed_m_s;
        if path / speed > MAX_DURATION_S {
            return Err(ParameterError::new(
                "lanes + length_m + spacing_m",
                format!("{} m", short_number(path)),
                format!(
                    "a path of lanes × length + (lanes − 1) × spacing = {} m takes {} s at the cruise speed of {} \
                     m/s, beyond the {} s a run may last: fewer, shorter or closer lanes",
                    short_number(path),
                    short_number(path / speed),
                    short_number(speed),
                    short_number(MAX_DURATION_S)
                ),
            ));
        }
        Ok(())
    }

    fn maneuver(&self, vehicle: VehicleChoice) -> Maneuver {
        SurveySpec::maneuver(self, vehicle)
    }

    fn metrics(&self, runs: &[LabelledRun]) -> SurveyReport {
        SurveyReport::of(&runs[0].run)
    }

    fn summary(&self, vehicle: &Vehicle, runs: &[LabelledRun], m: &SurveyReport) -> String {
        let what = format!(
            "survey: {} lanes of {} m, {} m apart, first toward {}°, {} guidance",
            self.lanes,
            short_number(self.length_m),
            short_number(self.spacing_m),
            short_number(self.heading_deg),
            law_name(self.law)
        );
        let mut s = Summary::new(vehicle, &what, runs);
        let r = &m.mission;
        s.line(&match r.incomplete_reason() {
            None => "completed: reached the last waypoint".to_string(),
            Some(why) => format!("NOT completed: {why}"),
        });
        s.metric(
            "survey time",
            &Some(r.survey_time_s),
            "s",
            "to the last waypoint (or the run's end)",
        );
        s.metric("distance", &Some(r.distance_m), "m", "over ground");
        s.metric(
            "cross-track RMS",
            &Some(r.cross_track_rms_m),
            "m",
            "over the whole survey",
        );
        s.metric(
            "largest overshoot",
            &m.max_lane_overshoot_m,
            "m",
            "past a new lane's line after a turn",
        );
        s.metric("energy", &Some(r.energy_j), "J", "propulsive work ∫ X_prop·u_r dt");
        s.metric(
            "fin drag share",
            &Some(100.0 * r.fin_drag_energy_share),
            "%",
            "of the energy spent against the dorsal fin's drag",
        );
        s.events(runs);
        s.finish()
    }

    fn set_run_settings(&mut self, dof: Dof, sample_rate_hz: f64) {
        self.dof = dof;
        self.sample_rate_hz = sample_rate_hz;
    }

    fn scalars(&self, primary: &RunResult) -> Vec<Scalar> {
        let overshoot = lane_overshoots(primary);
        vec![
            Scalar::flag("completed", primary.ended_by == crate::engine::EndedBy::LastWaypoint),
            Scalar::number("survey_time_s", primary.end_time_s),
            Scalar::number("max_lane_overshoot_m", overshoot.iter().copied().reduce(f64::max)),
        ]
    }
}

impl LabControls for SurveySpec {
    fn sliders(&self) -> Vec<Slider> {
        vec![
            Slider::new("lanes", self.lanes as f64, 2.0..=10.0),
            Slider::new("spacing (m)", self.spacing_m, 6.0..=100.0),
            Slider::new("length (m)", self.length_m, 20.0..=500.0),
        ]
    }

    fn set_slider(&mut self, index: usize, value: f64) {
        match index {
            0 => self.lanes = value.round().clamp(2.0, 50.0) as usize,
            1 => self.spacing_m = value,
            _ => self.length_m = value,
        }
    }

    fn live_rows(&self, run: &RunResult) -> Vec<MetricRow> {
        // The mission's rows, the overshoot into the lanes before the survey time.
        let mut rows = super::mission::live_rows(run);
        let overshoot = lane_overshoots(run).into_iter().reduce(f64::max);
        let at = rows.len().saturating_sub(1);
        rows.insert(at, row("largest overshoot", live_value(overshoot, "m")));
        rows
    }
}

impl Swept for SurveySpec {
    const SWEPT: &'static [&'static str] = &["spacing_m", "length_m"];

    fn set_parameter(&mut self, field: &str, value: f64) -> Result<(), ParameterError> {
        match field {
            "spacing_m" => self.spacing_m = value,
            "length_m" => self.length_m = value,
            // A survey has no rudder angle of its own: the sweep's rudder axis must be a single 0.
            "rudder_deg" if value == 0.0 => {}
            "rudder_deg" => {
                return Err(ParameterError::new(
                    "rudder_deg",
                    value,
                    "a survey is steered by its guidance: sweep --rudder 0",
                ))
            }
            _ => return Err(unknown_parameter(field, Self::KEY)),
        }
        Ok(())
    }

    fn parameter(&self, field: &str) -> Option<f64> {
        match field {
            "spacing_m" => Some(self.spacing_m),
            "length_m" => Some(self.length_m),
            _ => None,
        }
    }
}

impl Studied for SurveySpec {}
