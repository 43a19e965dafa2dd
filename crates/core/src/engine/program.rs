//! A maneuver: initial conditions, autopilot settings and a command program (steps fired in order, each by a time
//! or by an event on the state), as written in a maneuver file (`docs/maneuvers.md`) or built by the standard
//! maneuvers. Pure data with its validation; [`crate::engine`] runs it.

use super::current::Current;
use super::guidance::{Guidance, Waypoint};
use serde::{Deserialize, Serialize};

use crate::engine::autopilot::Gains;
pub use crate::engine::error::ProgramError;
use crate::model::motion::Dof;
use crate::model::vehicle::{
    exact_number, short_number, DorsalOverride, PlanformChange, Vehicle, VehicleError, VentralOverride,
};

use super::limits::{MAX_DURATION_S, MAX_RUN_BYTES, MAX_SAMPLE_RATE_HZ, MAX_STEPS};

/// A complete maneuver, as in a maneuver file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Maneuver {
    /// What it is called in summaries and recordings.
    pub name: String,
    /// The vehicle (preset or file) and its dorsal fin; used by `dorsal run`.
    #[serde(default)]
    pub vehicle: VehicleChoice,
    /// Degrees of freedom: 3 (the horizontal plane) or 6.
    pub dof: Dof,
    /// Simulated time (s); the run ends earlier on a `stop` step, a broach or the seabed.
    pub duration_s: f64,
    /// Output sample rate of the time history, CSV and recording (Hz); metrics do not depend on it.
    #[serde(default = "default_sample_rate_hz")]
    pub sample_rate_hz: f64,
    /// Absolute and relative error tolerance of the integrator (the thesis's ode45: 1e-6).
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// The state at t = 0.
    #[serde(default)]
    pub initial: Initial,
    /// Autopilots on at t = 0, and their gains.
    #[serde(default)]
    pub autopilot: AutopilotSettings,
    /// Depth of the seabed (m, z down); hitting it ends the run. None: no seabed.
    #[serde(default)]
    pub seabed_depth_m: Option<f64>,
    /// The ocean current (`[current]`); none: still water.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub current: Option<Current>,
    /// The waves (`[waves]`, docs/waves.md); none: a calm sea. Their water depth is `seabed_depth_m`'s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub waves: Option<crate::waves::SeaState>,
    /// A mission's waypoints (`[[waypoint]]`): the rudder follows the guidance's heading setpoint from t = 0.
    #[serde(default, rename = "waypoint", skip_serializing_if = "Vec::is_empty")]
    pub waypoints: Vec<Waypoint>,
    /// A mission's guidance law and gains (`[guidance]`; default: ALOS).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub guidance: Option<Guidance>,
    /// The standard maneuver whose metrics `dorsal run` reports for this program (the table `--print-maneuver`
    /// writes: `maneuver = "zigzag"` and its parameters). The engine does not read it; the catalogue
    /// ([`crate::maneuvers::Standard`]) does.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub standard: Option<toml::Table>,
    /// The command program, fired in order.
    #[serde(default, rename = "step")]
    pub steps: Vec<Step>,
}

fn default_sample_rate_hz() -> f64 {
    50.0
}

fn default_tolerance() -> f64 {
    1e-6
}

/// The vehicle a maneuver file runs: a preset name or a TOML path, and the dorsal-fin settings of the flags.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleChoice {
    /// Preset name or vehicle-file path (relative to the maneuver file).
    pub preset: String,
    /// Dorsal-fin centre x (m); deploys the fin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dorsal_x_m: Option<f64>,
    /// Dorsal-fin area (m²); deploys the fin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dorsal_area_m2: Option<f64>,
    /// Dorsal-fin angle (deg); deploys the fin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dorsal_angle_deg: Option<f64>,
    /// Whether the fin starts erected, after the fields above (false keeps their geometry for a later `deploy`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dorsal_deployed: Option<bool>,
    /// The dorsal fin's span, chords and sweep (`[vehicle.dorsal_planform]`: `span_m`, `root_chord_m`,
    /// `tip_chord_m`, `sweep_deg`); any deploys the fin.
    #[serde(default, skip_serializing_if = "PlanformChange::is_empty")]
    pub dorsal_planform: PlanformChange,
    /// The ventral fin's changes (`[vehicle.ventral]`: `x_m`, `area_m2`, `angle_deg`, `planform`, `linked`,
    /// `remove`).
    #[serde(default, skip_serializing_if = "VentralOverride::is_empty")]
    pub ventral: VentralOverride,
}

impl VehicleChoice {
    /// `base` (the vehicle `preset` names, found by the caller) with these fin settings applied; an out-of-range
    /// setting names its maneuver field.
    pub fn apply_to(&self, base: &Vehicle) -> Result<Vehicle, ChoiceError> {
        let dorsal = DorsalOverride {
            x_m: self.dorsal_x_m,
            area_m2: self.dorsal_area_m2,
            angle_deg: self.dorsal_angle_deg,
            retract: false,
            planform: self.dorsal_planform,
            ventral: self.ventral,
        };
        let mut vehicle = dorsal.apply(base).map_err(|e| match e {
            VehicleError::OutOfRange { field, value, allowed } => ChoiceError::OutOfRange {
                field: field
                    .replace("dorsal_fin.", "dorsal_")
                    .replace("ventral_fin.", "ventral."),
                value,
                allowed,
            },
            other => ChoiceError::Vehicle(other),
        })?;
        if let Some(deployed) = self.dorsal_deployed {
            vehicle.dorsal_fin.deployed = deployed;
        }
        Ok(vehicle)
    }
}

/// Why a maneuver file's vehicle settings cannot be applied.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChoiceError {
    /// A fin setting out of range, named by its maneuver field.
    #[error("maneuver field `vehicle.{field}` = {value}: out of range, allowed {allowed}")]
    OutOfRange {
        /// The field under `vehicle.` (`dorsal_x_m`).
        field: String,
        /// The value.
        value: f64,
        /// The allowed range in words.
        allowed: String,
    },
    /// The vehicle with these settings is not valid.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
}

impl Default for VehicleChoice {
    fn default() -> Self {
        Self {
            preset: crate::model::vehicle::DEFAULT_PRESET.to_string(),
            dorsal_x_m: None,
            dorsal_area_m2: None,
            dorsal_angle_deg: None,
            dorsal_deployed: None,
            dorsal_planform: PlanformChange::default(),
            ventral: VentralOverride::default(),
        }
    }
}

/// The state at t = 0: the straight run at its steady speed unless told otherwise.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// Surge speed (m/s); default the zero-rudder steady speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_m_s: Option<f64>,
    /// Depth (m, z down; 6-DOF); default the vehicle file's `environment.default_depth_m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_m: Option<f64>,
    /// Heading (deg).
    #[serde(default)]
    pub heading_deg: f64,
}

/// Which autopilots are on at t = 0, and the gains of all of them.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AutopilotSettings {
    /// Hold the initial depth with the stern planes (default: on in 6-DOF, off in 3-DOF where there is no depth).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_hold: Option<bool>,
    /// Hold the initial heading with the rudder (default: on in 6-DOF unless a step commands the rudder or a yaw
    /// rate, where the propeller's roll torque would otherwise turn the vehicle; off in 3-DOF).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading_hold: Option<bool>,
    /// Controller gains.
    #[serde(default)]
    pub gains: Gains,
}

/// What a step does to the rudder: one command at a time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RudderCommand {
    /// Hold this angle (deg, + turns to starboard); switches the heading and yaw-rate autopilots off.
    AngleDeg(f64),
    /// Hold this heading (deg, absolute) with the heading autopilot.
    HeadingDeg(f64),
    /// Hold this yaw rate (deg/s) with the yaw-rate autopilot (the reverse spiral's).
    YawRateDegS(f64),
}

/// What a step does to the stern planes: one command at a time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlaneCommand {
    /// Hold this angle (deg, + pitches the nose down); switches the depth and pitch autopilots off.
    AngleDeg(f64),
    /// Hold this depth (m) with the depth autopilot (6-DOF).
    DepthM(f64),
    /// Hold this pitch (deg) with the pitch autopilot (6-DOF).
    PitchDeg(f64),
}

/// One step of the program: it waits for its trigger, then applies its commands. In a file, the rudder's command
/// is one of `rudder_deg`, `heading_hold_deg`, `yaw_rate_hold_deg_s`, the stern planes' one of `stern_plane_deg`,
/// `depth_hold_m`, `pitch_hold_deg` ([`StepFields`]).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "StepFields", into = "StepFields")]
pub struct Step {
    /// A name for the event log.
    pub label: Option<String>,
    /// What fires it.
    pub when: Trigger,
    /// The rudder's new command.
    pub rudder: Option<RudderCommand>,
    /// The stern planes' new command.
    pub plane: Option<PlaneCommand>,
    /// Dorsal-fin angle (deg).
    pub dorsal_angle_deg: Option<f64>,
    /// Erect or retract the dorsal fin (over the vehicle's deploy time).
    pub dorsal: Option<FinCommand>,
    /// The propeller's thrust and torque as a fraction of the vehicle file's (1: cruise; [`THRUST_FRACTION_RANGE`]),
    /// held until the next; replaces a mission leg's.
    pub thrust_fraction: Option<f64>,
    /// End the run here.
    pub stop: bool,
}

/// The thrust fractions a step may set: none to three times the cruise thrust (√3 ≈ 1.7 times the cruise speed,
/// past the waypoints' fastest, 2.5 m/s against REMUS's 1.5 m/s).
pub const THRUST_FRACTION_RANGE: (f64, f64) = (0.0, 3.0);

/// A step as a maneuver file writes it: each command its own field.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepFields {
    /// A name for the event log.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    /// What fires it.
    pub when: Trigger,
    /// Rudder angle (deg); switches the heading and yaw-rate autopilots off.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rudder_deg: Option<f64>,
    /// Stern-plane angle (deg); switches the depth and pitch autopilots off.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stern_plane_deg: Option<f64>,
    /// Dorsal-fin angle (deg).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dorsal_angle_deg: Option<f64>,
    /// Erect or retract the dorsal fin (over the vehicle's deploy time).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dorsal: Option<FinCommand>,
    /// The propeller's thrust fraction (1: the vehicle file's cruise thrust).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thrust_fraction: Option<f64>,
    /// Hold this heading (deg, absolute) with the heading autopilot.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading_hold_deg: Option<f64>,
    /// Hold this yaw rate (deg/s) with the yaw-rate autopilot (the reverse spiral's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yaw_rate_hold_deg_s: Option<f64>,
    /// Hold this depth (m) with the depth autopilot (6-DOF).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_hold_m: Option<f64>,
    /// Hold this pitch (deg) with the pitch autopilot (6-DOF).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pitch_hold_deg: Option<f64>,
    /// End the run here.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub stop: bool,
}

impl TryFrom<StepFields> for Step {
    type Error = String;
    fn try_from(f: StepFields) -> Result<Self, String> {
        let one = |commands: [Option<f64>; 3], names: [&str; 3]| -> Result<Option<(usize, f64)>, String> {
            let given: Vec<(usize, f64)> = commands
                .iter()
                .enumerate()
                .filter_map(|(i, c)| c.map(|v| (i, v)))
                .collect();
            match given.as_slice() {
                [] => Ok(None),
                [one] => Ok(Some(*one)),
                _ => Err(format!(
                    "give at most one of {}, {} and {}",
                    names[0], names[1], names[2]
                )),
            }
        };
        let rudder = one(
            [f.rudder_deg, f.heading_hold_deg, f.yaw_rate_hold_deg_s],
            ["rudder_deg", "heading_hold_deg", "yaw_rate_hold_deg_s"],
        )?
        .map(|(i, v)| match i {
            0 => RudderCommand::AngleDeg(v),
            1 => RudderCommand::HeadingDeg(v),
            _ => RudderCommand::YawRateDegS(v),
        });
        let plane = one(
            [f.stern_plane_deg, f.depth_hold_m, f.pitch_hold_deg],
            ["stern_plane_deg", "depth_hold_m", "pitch_hold_deg"],
        )?
        .map(|(i, v)| match i {
            0 => PlaneCommand::AngleDeg(v),
            1 => PlaneCommand::DepthM(v),
            _ => PlaneCommand::PitchDeg(v),
        });
        Ok(Step {
            label: f.label,
            when: f.when,
            rudder,
            plane,
            dorsal_angle_deg: f.dorsal_angle_deg,
            dorsal: f.dorsal,
            thrust_fraction: f.thrust_fraction,
            stop: f.stop,
        })
    }
}

impl From<Step> for StepFields {
    fn from(s: Step) -> Self {
        let rudder = |want: fn(RudderCommand) -> Option<f64>| s.rudder.and_then(want);
        let plane = |want: fn(PlaneCommand) -> Option<f64>| s.plane.and_then(want);
        StepFields {
            label: s.label.clone(),
            when: s.when,
            rudder_deg: rudder(|c| {
                if let RudderCommand::AngleDeg(v) = c {
                    Some(v)
                } else {
                    None
                }
            }),
            heading_hold_deg: rudder(|c| {
                if let RudderCommand::HeadingDeg(v) = c {
                    Some(v)
                } else {
                    None
                }
            }),
            yaw_rate_hold_deg_s: rudder(|c| {
                if let RudderCommand::YawRateDegS(v) = c {
                    Some(v)
                } else {
                    None
                }
            }),
            stern_plane_deg: plane(|c| {
                if let PlaneCommand::AngleDeg(v) = c {
                    Some(v)
                } else {
                    None
                }
            }),
            depth_hold_m: plane(|c| if let PlaneCommand::DepthM(v) = c { Some(v) } else { None }),
            pitch_hold_deg: plane(|c| {
                if let PlaneCommand::PitchDeg(v) = c {
                    Some(v)
                } else {
                    None
                }
            }),
            dorsal_angle_deg: s.dorsal_angle_deg,
            dorsal: s.dorsal,
            thrust_fraction: s.thrust_fraction,
            stop: s.stop,
        }
    }
}

impl Step {
    /// The rudder angle it sets (deg), if it sets one.
    pub fn rudder_angle_deg(&self) -> Option<f64> {
        match self.rudder {
            Some(RudderCommand::AngleDeg(v)) => Some(v),
            _ => None,
        }
    }

    /// The stern-plane angle it sets (deg), if it sets one.
    pub fn plane_angle_deg(&self) -> Option<f64> {
        match self.plane {
            Some(PlaneCommand::AngleDeg(v)) => Some(v),
            _ => None,
        }
    }

    /// Whether it engages an autopilot (heading, yaw rate, depth or pitch).
    pub fn engages_autopilot(&self) -> bool {
        !matches!(self.rudder, None | Some(RudderCommand::AngleDeg(_)))
            || !matches!(self.plane, None | Some(PlaneCommand::AngleDeg(_)))
    }
}

impl RudderCommand {
    /// The file field that gives it, and its value.
    pub fn field(self) -> (&'static str, f64) {
        match self {
            RudderCommand::AngleDeg(v) => ("rudder_deg", v),
            RudderCommand::HeadingDeg(v) => ("heading_hold_deg", v),
            RudderCommand::YawRateDegS(v) => ("yaw_rate_hold_deg_s", v),
        }
    }
}

impl PlaneCommand {
    /// The file field that gives it, and its value.
    pub fn field(self) -> (&'static str, f64) {
        match self {
            PlaneCommand::AngleDeg(v) => ("stern_plane_deg", v),
            PlaneCommand::DepthM(v) => ("depth_hold_m", v),
            PlaneCommand::PitchDeg(v) => ("pitch_hold_deg", v),
        }
    }
}

/// Erect or retract the dorsal fin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FinCommand {
    /// Erect it.
    Deploy,
    /// Retract it.
    Retract,
}

/// What fires a step. Time triggers fire exactly; state triggers are located on the integrator's dense output
/// when their quantity crosses the value (from either side).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Trigger {
    /// At this simulation time (s).
    TimeS(f64),
    /// This long after the previous step fired (s).
    AfterS(f64),
    /// When the heading change ψ − ψ(0) crosses this value (deg).
    HeadingChangeDeg(f64),
    /// When the pitch θ crosses this value (deg, nose up positive).
    PitchDeg(f64),
    /// When the depth z crosses this value (m).
    DepthM(f64),
    /// When the yaw rate r crosses this value (deg/s); 0 marks a heading extreme.
    YawRateDegS(f64),
    /// When the pitch rate q crosses this value (deg/s); 0 marks a pitch extreme.
    PitchRateDegS(f64),
    /// When the yaw rate is steady: |ṙ| falls below the tolerance, at least `min_s` after the previous step.
    YawRateSteady {
        /// |ṙ| below this (deg/s²).
        tolerance_deg_s2: f64,
        /// Not before this long after the previous step (s).
        min_s: f64,
    },
    /// When the mission's leg k starts (0-based: leg k runs from waypoint k to k + 1).
    LegStarted(usize),
    /// When the vehicle is on its mission leg's path: |cross-track error| below `cross_track_m` and its heading
    /// within `heading_deg` of the path.
    OnPath {
        /// The largest |y_e| (m).
        cross_track_m: f64,
        /// The largest |ψ − π_h| (deg).
        heading_deg: f64,
    },
}

/// The conditions a step's `when` table takes (exactly one), as written in a maneuver file.
pub const TRIGGER_KEYS: [&str; 10] = [
    "time_s",
    "after_s",
    "heading_change_deg",
    "pitch_deg",
    "depth_m",
    "yaw_rate_deg_s",
    "pitch_rate_deg_s",
    "yaw_rate_steady",
    "leg_started",
    "on_path",
];

/// Checks each `[step.when]` of a maneuver's table before serde reads it, so that two conditions or an unknown one
/// are named with the conditions a trigger takes (serde would say only "wanted exactly 1 element").
pub fn check_triggers(maneuver: &toml::Table) -> Result<(), ProgramError> {
    let Some(toml::Value::Array(steps)) = maneuver.get("step") else {
        return Ok(());
    };
    let takes = TRIGGER_KEYS.join(", ");
    for (i, step) in steps.iter().enumerate() {
        let Some(toml::Value::Table(when)) = step.get("when") else {
            continue;
        };
        let keys: Vec<&str> = when.keys().map(String::as_str).collect();
        if let Some(unknown) = keys.iter().find(|k| !TRIGGER_KEYS.contains(k)) {
            return Err(bad(
                format!("step[{i}].when.{unknown}"),
                format!("unknown condition; a trigger takes exactly one of {takes}"),
            ));
        }
        if keys.len() != 1 {
            return Err(bad(
                format!("step[{i}].when"),
                format!(
                    "{} conditions ({}); a trigger takes exactly one of {takes}",
                    keys.len(),
                    keys.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

impl Default for Trigger {
    fn default() -> Self {
        Trigger::TimeS(0.0)
    }
}

impl Trigger {
    /// A short description for the event log.
    pub fn describe(&self) -> String {
        match *self {
            Trigger::TimeS(t) => format!("t = {t} s"),
            Trigger::AfterS(t) => format!("{t} s after the previous step"),
            Trigger::HeadingChangeDeg(v) => format!("heading change crosses {v}°"),
            Trigger::PitchDeg(v) => format!("pitch crosses {v}°"),
            Trigger::DepthM(v) => format!("depth crosses {v} m"),
            Trigger::YawRateDegS(v) => format!("yaw rate crosses {v} deg/s"),
            Trigger::PitchRateDegS(v) => format!("pitch rate crosses {v} deg/s"),
            Trigger::YawRateSteady { tolerance_deg_s2, .. } => {
                format!("yaw rate steady (|ṙ| < {tolerance_deg_s2} deg/s²)")
            }
            Trigger::LegStarted(k) => format!("leg {k} starts"),
            Trigger::OnPath {
                cross_track_m,
                heading_deg,
            } => format!("on the path (|y_e| < {cross_track_m} m, heading within {heading_deg}°)"),
        }
    }

    /// Whether the trigger is a quantity of the vertical plane, which a 3-DOF run does not have.
    fn is_vertical(&self) -> bool {
        matches!(
            self,
            Trigger::PitchDeg(_) | Trigger::DepthM(_) | Trigger::PitchRateDegS(_)
        )
    }
}

fn bad(field: impl Into<String>, reason: impl Into<String>) -> ProgramError {
    ProgramError {
        field: field.into(),
        reason: reason.into(),
    }
}

/// A sea's refusal as the maneuver's: `waves.FIELD` (the water's depth is `seabed_depth_m`).
pub(crate) fn wave_error(e: &crate::waves::WaveError) -> ProgramError {
    let field = if e.field == "water_depth_m" {
        "seabed_depth_m".to_string()
    } else {
        format!("waves.{}", e.field)
    };
    let value = if e.value.is_empty() {
        String::new()
    } else {
        format!("{} ", e.value)
    };
    bad(field, format!("{value}{}", e.reason))
}

fn check_range(field: &str, value: f64, min: f64, max: f64, unit: &str) -> Result<(), ProgramError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(())
    } else {
        Err(bad(
            field,
            format!(
                "{} is out of range, allowed [{}, {}] {unit}",
                exact_number(value),
                short_number(min),
                short_number(max)
            ),
        ))
    }
}

impl Maneuver {
    /// A maneuver from the straight run with the default autopilots (depth hold in 6-DOF) and tolerance, no seabed,
    /// in still water.
    pub fn new(
        name: String,
        vehicle: VehicleChoice,
        dof: Dof,
        duration_s: f64,
        sample_rate_hz: f64,
        steps: Vec<Step>,
    ) -> Self {
        Self {
            name,
            vehicle,
            dof,
            duration_s,
            sample_rate_hz,
            tolerance: default_tolerance(),
            initial: Initial::default(),
            autopilot: AutopilotSettings::default(),
            seabed_depth_m: None,
            current: None,
            waves: None,
            waypoints: Vec::new(),
            guidance: None,
            standard: None,
            steps,
        }
    }

    /// Parses a maneuver file, rejecting unknown fields (the message names the line and the key).
    pub fn from_toml_str(text: &str) -> Result<Self, ProgramError> {
        let table: toml::Table = toml::from_str(text).map_err(|e| bad("(file)", e.to_string().trim_end()))?;
        check_triggers(&table)?;
        let maneuver: Maneuver = crate::toml_strict::from_str(text).map_err(|e| bad("(file)", e))?;
        maneuver.validate()?;
        Ok(maneuver)
    }

    /// The maneuver as a maneuver file.
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a maneuver always serialises")
    }

    /// Degrees of freedom.
    pub fn dof(&self) -> Dof {
        self.dof
    }

    /// Whether the heading autopilot holds the initial heading at t = 0 ([`AutopilotSettings::heading_hold`]).
    pub fn heading_hold_at_start(&self) -> bool {
        self.autopilot.heading_hold.unwrap_or_else(|| {
            self.dof() == Dof::Six
                && !self.steps.iter().any(|s| {
                    matches!(
                        s.rudder,
                        Some(RudderCommand::AngleDeg(_) | RudderCommand::YawRateDegS(_))
                    )
                })
        })
    }

    /// The output samples of the whole duration (the initial one included).
    pub fn sample_count(&self) -> f64 {
        (self.duration_s * self.sample_rate_hz).ceil() + 1.0
    }

    /// Refuses a maneuver whose samples alone, over its whole duration, would hold more than [`MAX_RUN_BYTES`],
    /// when nothing but a broach or the seabed can end it earlier (a `stop` step may: the engine then bounds it as
    /// it runs).
    pub fn check_memory(&self) -> Result<(), ProgramError> {
        let bytes = self.sample_count() * super::sample::SAMPLE_BYTES as f64;
        if bytes > MAX_RUN_BYTES && !self.steps.iter().any(|s| s.stop) {
            return Err(bad(
                "duration_s × sample_rate_hz",
                format!(
                    "{} s × {} Hz = {:.3e} samples, {:.0} MB, more than one run may hold ({:.0} MB); lower the sample \
                     rate (the metrics do not depend on it)",
                    short_number(self.duration_s),
                    short_number(self.sample_rate_hz),
                    self.sample_count(),
                    bytes / 1e6,
                    MAX_RUN_BYTES / 1e6
                ),
            ));
        }
        Ok(())
    }

    /// The mission's waypoints and guidance, if it is one (waypoints given).
    pub fn mission(&self) -> Option<(&[Waypoint], Guidance)> {
        (!self.waypoints.is_empty()).then(|| (self.waypoints.as_slice(), self.guidance.unwrap_or_default()))
    }

    /// The program with its dorsal-fin commands (erect, retract, angle) left out: what the vehicle without its fin
    /// runs beside it.
    pub fn without_fin_commands(&self) -> Maneuver {
        let mut m = self.clone();
        for step in &mut m.steps {
            step.dorsal = None;
            step.dorsal_angle_deg = None;
        }
        m
    }

    /// Whether the depth autopilot is on at t = 0.
    pub fn depth_hold_at_start(&self) -> bool {
        self.dof() == Dof::Six && self.autopilot.depth_hold.unwrap_or(true)
    }

    /// Checks every number and the order of the time triggers, naming the first field that fails. Control
    /// angles are checked against the vehicle's limits by [`Maneuver::check_limits`].
    pub fn validate(&self) -> Result<(), ProgramError> {
        self.validate_from(0)
    }

    /// [`Maneuver::validate`] of a program whose first `first` steps were valid in a program with the same
    /// settings and no longer a duration (a program changed as it plays): its settings and its later steps, the
    /// first of them after the earlier steps' last time trigger.
    pub fn validate_from(&self, first: usize) -> Result<(), ProgramError> {
        self.validate_settings()?;
        self.autopilot.gains.validate()?;
        self.check_memory()?;
        if self.steps.len() > MAX_STEPS {
            return Err(bad("step", format!("{} steps: at most {MAX_STEPS}", self.steps.len())));
        }
        let first = first.min(self.steps.len());
        let mut last_time_s = self.steps[..first].iter().fold(0.0, |last, s| match s.when {
            Trigger::TimeS(t) => t,
            Trigger::AfterS(t) => last + t,
            _ => last,
        });
        for (i, step) in self.steps.iter().enumerate().skip(first) {
            self.validate_trigger(i, step, &mut last_time_s)?;
            self.validate_commands(i, step)?;
        }
        Ok(())
    }

    /// The run's settings, its start, its water (current, seabed) and its mission.
    fn validate_settings(&self) -> Result<(), ProgramError> {
        check_range("duration_s", self.duration_s, 1e-3, MAX_DURATION_S, "s")?;
        check_range("sample_rate_hz", self.sample_rate_hz, 0.01, MAX_SAMPLE_RATE_HZ, "Hz")?;
        check_range("tolerance", self.tolerance, 1e-12, 1e-2, "")?;
        if let Some(speed) = self.initial.speed_m_s {
            check_range("initial.speed_m_s", speed, 0.05, 10.0, "m/s")?;
        }
        if let Some(depth) = self.initial.depth_m {
            check_range("initial.depth_m", depth, 0.0, 11_000.0, "m")?;
        }
        check_range("initial.heading_deg", self.initial.heading_deg, -360.0, 360.0, "deg")?;
        if let Some(current) = &self.current {
            current.validate()?;
        }
        if let Some(waves) = &self.waves {
            waves.sea(self.seabed_depth_m).map_err(|e| wave_error(&e))?;
        }
        if !self.waypoints.is_empty() || self.guidance.is_some() {
            self.guidance.unwrap_or_default().validate(&self.waypoints)?;
        }
        if let Some(seabed) = self.seabed_depth_m {
            check_range("seabed_depth_m", seabed, 0.1, 11_000.0, "m")?;
            if let Some((i, d)) = self
                .waypoints
                .iter()
                .enumerate()
                .find_map(|(i, w)| w.depth_m.filter(|&d| d >= seabed).map(|d| (i, d)))
            {
                return Err(bad(
                    format!("waypoint[{i}].depth_m"),
                    format!("{d} m: at or below the seabed (seabed_depth_m = {seabed} m)"),
                ));
            }
        }
        Ok(())
    }

    /// Step `i`'s trigger; a time trigger after the last one (`last_time_s`, advanced).
    fn validate_trigger(&self, i: usize, step: &Step, last_time_s: &mut f64) -> Result<(), ProgramError> {
        let field = |name: &str| format!("step[{i}].{name}");
        match step.when {
            Trigger::TimeS(t) => {
                check_range(
                    &field("when.time_s"),
                    t,
                    0.0,
                    self.duration_s,
                    "s (within the duration)",
                )?;
                if t < *last_time_s {
                    return Err(bad(
                        field("when.time_s"),
                        format!("{t} s is in the past: an earlier step fires at {} s", *last_time_s),
                    ));
                }
                *last_time_s = t;
            }
            Trigger::AfterS(t) => {
                check_range(&field("when.after_s"), t, 0.0, self.duration_s, "s")?;
                *last_time_s += t;
            }
            Trigger::HeadingChangeDeg(v) => check_range(&field("when.heading_change_deg"), v, -1e5, 1e5, "deg")?,
            Trigger::PitchDeg(v) => check_range(&field("when.pitch_deg"), v, -89.0, 89.0, "deg")?,
            Trigger::DepthM(v) => check_range(&field("when.depth_m"), v, 0.0, 11_000.0, "m")?,
            Trigger::YawRateDegS(v) => check_range(&field("when.yaw_rate_deg_s"), v, -360.0, 360.0, "deg/s")?,
            Trigger::PitchRateDegS(v) => check_range(&field("when.pitch_rate_deg_s"), v, -360.0, 360.0, "deg/s")?,
            Trigger::YawRateSteady {
                tolerance_deg_s2,
                min_s,
            } => {
                check_range(
                    &field("when.yaw_rate_steady.tolerance_deg_s2"),
                    tolerance_deg_s2,
                    1e-9,
                    100.0,
                    "deg/s²",
                )?;
                check_range(&field("when.yaw_rate_steady.min_s"), min_s, 0.0, self.duration_s, "s")?;
            }
            Trigger::LegStarted(k) => {
                let legs = self.waypoints.len().saturating_sub(1);
                if k >= legs {
                    return Err(bad(
                        field("when.leg_started"),
                        format!("{k}: the mission has {legs} legs (0 to {})", legs.saturating_sub(1)),
                    ));
                }
            }
            Trigger::OnPath {
                cross_track_m,
                heading_deg,
            } => {
                if self.waypoints.is_empty() {
                    return Err(bad(field("when.on_path"), "needs a mission: give [[waypoint]] entries"));
                }
                check_range(&field("when.on_path.cross_track_m"), cross_track_m, 1e-3, 1000.0, "m")?;
                check_range(&field("when.on_path.heading_deg"), heading_deg, 1e-3, 180.0, "deg")?;
            }
        }
        Ok(())
    }

    /// Step `i`'s commands: in range, and the vertical plane's only in 6-DOF.
    fn validate_commands(&self, i: usize, step: &Step) -> Result<(), ProgramError> {
        let field = |name: &str| format!("step[{i}].{name}");
        if step.when.is_vertical() && self.dof() == Dof::Three {
            return Err(bad(field("when"), "a pitch or depth trigger needs dof = 6"));
        }
        if self.dof() == Dof::Three {
            if let Some(plane) = step.plane {
                return Err(bad(field(plane.field().0), "the vertical plane needs dof = 6"));
            }
        }
        let (rudder, plane) = (
            step.rudder.map(RudderCommand::field),
            step.plane.map(PlaneCommand::field),
        );
        for (name, value) in rudder
            .into_iter()
            .chain(plane)
            .chain(step.dorsal_angle_deg.map(|v| ("dorsal_angle_deg", v)))
        {
            let (min, max, unit) = match name {
                "heading_hold_deg" => (-1e5, 1e5, "deg"),
                "yaw_rate_hold_deg_s" => (-90.0, 90.0, "deg/s"),
                "depth_hold_m" => (0.0, 11_000.0, "m"),
                "pitch_hold_deg" => (-60.0, 60.0, "deg"),
                _ => (-90.0, 90.0, "deg"),
            };
            check_range(&field(name), value, min, max, unit)?;
        }
        if let Some(f) = step.thrust_fraction {
            let (min, max) = THRUST_FRACTION_RANGE;
            check_range(&field("thrust_fraction"), f, min, max, "of the cruise thrust")?;
        }
        Ok(())
    }

    /// Checks the program's control angles against the vehicle's limits.
    pub fn check_limits(&self, max_rudder_deg: f64, max_dorsal_deg: f64) -> Result<(), ProgramError> {
        self.check_limits_from(0, max_rudder_deg, max_dorsal_deg)
    }

    /// [`Maneuver::check_limits`] of the steps from `first` on.
    pub fn check_limits_from(
        &self,
        first: usize,
        max_rudder_deg: f64,
        max_dorsal_deg: f64,
    ) -> Result<(), ProgramError> {
        for (i, step) in self.steps.iter().enumerate().skip(first) {
            for (name, value, limit, field) in [
                (
                    "rudder_deg",
                    step.rudder_angle_deg(),
                    max_rudder_deg,
                    "limits.max_rudder_deg",
                ),
                (
                    "stern_plane_deg",
                    step.plane_angle_deg(),
                    max_rudder_deg,
                    "limits.max_rudder_deg",
                ),
                (
                    "dorsal_angle_deg",
                    step.dorsal_angle_deg,
                    max_dorsal_deg,
                    "limits.max_dorsal_angle_deg",
                ),
            ] {
                if let Some(v) = value {
                    if v.abs() > limit {
                        return Err(bad(
                            format!("step[{i}].{name}"),
                            format!("{v}° is beyond the vehicle's limit ±{limit}° ({field})"),
                        ));
                    }
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ZIGZAG: &str = r#"
name = "zig-zag 10/10"
dof = 3
duration_s = 60.0

[[step]]
when = { time_s = 0.0 }
rudder_deg = 10.0

[[step]]
when = { heading_change_deg = 10.0 }
rudder_deg = -10.0

[[step]]
when = { yaw_rate_steady = { tolerance_deg_s2 = 0.01, min_s = 5.0 } }
dorsal = "deploy"
"#;

    #[test]
    fn a_file_round_trips_through_toml() {
        let m = Maneuver::from_toml_str(ZIGZAG).unwrap();
        assert_eq!(m.steps.len(), 3);
        assert_eq!(m.steps[1].when, Trigger::HeadingChangeDeg(10.0));
        assert_eq!(m.steps[2].dorsal, Some(FinCommand::Deploy));
        assert_eq!(Maneuver::from_toml_str(&m.to_toml_string()).unwrap(), m);
    }

    #[test]
    fn errors_name_the_field() {
        let unknown = ZIGZAG.replace("rudder_deg = -10.0", "ruder_deg = -10.0");
        let e = Maneuver::from_toml_str(&unknown).unwrap_err().to_string();
        assert!(e.contains("ruder_deg") && e.contains("line"), "{e}");
        let missing = ZIGZAG.replace("duration_s = 60.0", "");
        assert!(Maneuver::from_toml_str(&missing)
            .unwrap_err()
            .to_string()
            .contains("duration_s"));
        let bad_event = ZIGZAG.replace("heading_change_deg = 10.0", "heading_cange_deg = 10.0");
        assert!(Maneuver::from_toml_str(&bad_event)
            .unwrap_err()
            .to_string()
            .contains("heading_cange_deg"));
        let past = format!("{ZIGZAG}\n[[step]]\nwhen = {{ time_s = 20.0 }}\nrudder_deg = 0.0\n[[step]]\nwhen = {{ time_s = 10.0 }}\nstop = true\n");
        let e = Maneuver::from_toml_str(&past).unwrap_err();
        assert_eq!(e.field, "step[4].when.time_s", "{e}");
        let vertical = ZIGZAG.replace("heading_change_deg = 10.0", "pitch_deg = 5.0");
        assert_eq!(Maneuver::from_toml_str(&vertical).unwrap_err().field, "step[1].when");
    }

    #[test]
    fn a_trigger_with_two_or_unknown_conditions_names_them_and_lists_the_conditions() {
        let two = ZIGZAG.replace(
            "when = { heading_change_deg = 10.0 }",
            "when = { heading_change_deg = 10.0, time_s = 3.0 }",
        );
        let e = Maneuver::from_toml_str(&two).unwrap_err();
        assert_eq!(e.field, "step[1].when", "{e}");
        assert!(
            e.reason.contains("2 conditions") && e.reason.contains("yaw_rate_steady"),
            "{e}"
        );
        let unknown = ZIGZAG.replace("heading_change_deg = 10.0", "heading = 10.0");
        let e = Maneuver::from_toml_str(&unknown).unwrap_err();
        assert_eq!(e.field, "step[1].when.heading", "{e}");
        assert!(e.reason.contains("exactly one of time_s, after_s"), "{e}");
    }

    #[test]
    fn every_listed_condition_is_one_the_trigger_reads() {
        // A mission, so that its triggers have legs to read.
        let waypoints = "[[waypoint]]\nx_m = 0.0\ny_m = 0.0\n[[waypoint]]\nx_m = 100.0\ny_m = 0.0\n\
                         [[waypoint]]\nx_m = 100.0\ny_m = 100.0\n";
        for key in TRIGGER_KEYS {
            let value = match key {
                "yaw_rate_steady" => "{ tolerance_deg_s2 = 0.01, min_s = 1.0 }",
                "leg_started" => "1",
                "on_path" => "{ cross_track_m = 1.0, heading_deg = 5.0 }",
                _ => "1.0",
            };
            let text = format!(
                "name = \"t\"\ndof = 6\nduration_s = 10.0\n[[step]]\nwhen = {{ {key} = {value} }}\n{waypoints}"
            );
            let m = Maneuver::from_toml_str(&text).unwrap_or_else(|e| panic!("{key}: {e}"));
            let written = m.to_toml_string();
            assert!(written.contains(key), "{key} is written back as such: {written}");
        }
    }

    #[test]
    fn arrays_for_tables_are_refused() {
        for (from, to, field) in [
            (
                "duration_s = 60.0",
                "duration_s = 60.0\ninitial = [0.3, 50.0, 45.0]",
                "initial",
            ),
            (
                "duration_s = 60.0",
                "duration_s = 60.0\nautopilot = [true, true]",
                "autopilot",
            ),
            (
                "duration_s = 60.0",
                "duration_s = 60.0\nvehicle = [\"remus100-trakht2019\"]",
                "vehicle",
            ),
            ("min_s = 5.0 }", "min_s = 5.0 }\n", "(none)"),
            (
                "{ tolerance_deg_s2 = 0.01, min_s = 5.0 }",
                "[0.01, 5.0]",
                "step[2].when.yaw_rate_steady",
            ),
        ] {
            let text = ZIGZAG.replace(from, to);
            match Maneuver::from_toml_str(&text) {
                Ok(_) => assert_eq!(field, "(none)", "{text} must be refused"),
                Err(e) => assert!(
                    e.reason.contains(&format!("field `{field}`: takes a table")),
                    "{field}: {e}"
                ),
            }
        }
        let gains = ZIGZAG.replace("duration_s = 60.0", "duration_s = 60.0\n[autopilot]\ngains = [1.0]");
        assert!(Maneuver::from_toml_str(&gains)
            .unwrap_err()
            .reason
            .contains("`autopilot.gains`: takes a table"));
        let steps = "name = \"s\"\ndof = 3\nduration_s = 10.0\nstep = [[\"turn\", { time_s = 0.0 }, 10.0]]\n";
        assert!(Maneuver::from_toml_str(steps)
            .unwrap_err()
            .reason
            .contains("`step[0]`: takes a table"));
    }
}
