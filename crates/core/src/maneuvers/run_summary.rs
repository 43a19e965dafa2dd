//! What `dorsal run --json` prints of any run, as a type: its events with the state at each, how and when it
//! ended, its final state, the depth and pitch excursions, and, where the program is a standard maneuver's or a
//! mission's, their metrics. Field names are the JSON keys (`tests/cli.rs` pins them).

use serde::Serialize;

use super::catalogue::{Standard, StandardOutcome};
use super::error::StandardError;
use super::mission::MissionReport;
use super::standard::LabelledRun;
use super::turn_metrics::TurnMetrics;
use crate::engine::program::Maneuver;
use crate::engine::RunResult;
use crate::model::motion::{Dof, State};
use crate::simulator::{Run, Simulator};

/// The summary of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    /// The maneuver's name.
    pub name: String,
    /// Its degrees of freedom (3 or 6).
    pub dof: Dof,
    /// How it ended (`duration`, `stop`, `broached`, `seabed`, `last_waypoint`).
    pub ended_by: &'static str,
    /// When it ended (s).
    pub end_time_s: f64,
    /// The program's steps that fired, in order.
    pub events: Vec<EventSummary>,
    /// The state at the end.
    #[serde(rename = "final")]
    pub final_state: StateSummary,
    /// The largest depth excursion from the start (m); 6-DOF only (absent in 3-DOF).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_depth_deviation_m: Option<f64>,
    /// The largest |pitch| (deg); 6-DOF only (absent in 3-DOF).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_pitch_deg: Option<f64>,
    /// The standard maneuver of the file's `[standard]` table, where it has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub standard: Option<&'static str>,
    /// That maneuver's metrics (its subcommand's `--json`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub metrics: Option<serde_json::Value>,
    /// The mission's metrics, where the program follows waypoints.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mission: Option<MissionReport>,
}

/// One fired step.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EventSummary {
    /// When (s).
    pub time_s: f64,
    /// The step's index in the program.
    pub step: usize,
    /// Its label, or its trigger in words.
    pub label: String,
    /// The state at that instant.
    pub state: StateSummary,
}

/// A state as a run's summary reports it (angles in deg, the heading as the change from the start).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StateSummary {
    /// North (m).
    pub x_m: f64,
    /// East (m).
    pub y_m: f64,
    /// Depth (m).
    pub depth_m: f64,
    /// ψ − ψ0 (deg).
    pub heading_change_deg: f64,
    /// θ (deg).
    pub pitch_deg: f64,
    /// φ (deg).
    pub roll_deg: f64,
    /// Speed through the water (m/s).
    pub speed_m_s: f64,
    /// r (deg/s).
    pub yaw_rate_deg_s: f64,
}

impl StateSummary {
    /// State `s` of a run that started at heading `heading0_rad`.
    pub fn of(s: &State, heading0_rad: f64) -> Self {
        Self {
            x_m: s.position_m.x,
            y_m: s.position_m.y,
            depth_m: s.position_m.z,
            heading_change_deg: (s.attitude_rad.z - heading0_rad).to_degrees(),
            pitch_deg: s.attitude_rad.y.to_degrees(),
            roll_deg: s.attitude_rad.x.to_degrees(),
            speed_m_s: s.speed_m_s(),
            yaw_rate_deg_s: s.rate_rad_s.z.to_degrees(),
        }
    }
}

impl RunSummary {
    /// The summary of `run` (its mission's metrics where it follows waypoints; no standard maneuver's).
    pub fn of(run: &Run) -> Self {
        let mut summary = Self::of_result(run.result());
        summary.mission = MissionReport::of(run);
        summary
    }

    /// The summary of an engine result, without a mission's metrics.
    pub fn of_result(run: &RunResult) -> Self {
        let heading0 = run.initial_heading_rad;
        let m = TurnMetrics::from_run(run);
        Self {
            name: run.maneuver.name.clone(),
            dof: run.maneuver.dof,
            ended_by: run.ended_by.key(),
            end_time_s: run.end_time_s,
            events: run
                .events
                .iter()
                .map(|e| EventSummary {
                    time_s: e.time_s,
                    step: e.step,
                    label: e.label.clone(),
                    state: StateSummary::of(&e.state, heading0),
                })
                .collect(),
            final_state: StateSummary::of(&run.last().state, heading0),
            max_depth_deviation_m: m.max_depth_deviation_m,
            max_pitch_deg: m.max_pitch_deg,
            standard: None,
            metrics: None,
            mission: None,
        }
    }
}

/// A maneuver program run as `dorsal run` runs it: the program on the simulator and, where the file has a
/// `[standard]` table, that maneuver's companion runs, metrics and summary.
#[derive(Debug, Clone)]
pub struct ProgramRun {
    /// The program's run (the standard maneuver's primary run).
    pub run: Run,
    /// The standard maneuver's key and outcome, where the program is one.
    pub standard: Option<(&'static str, StandardOutcome)>,
}

impl ProgramRun {
    /// Runs `maneuver` on `simulator`, as the standard maneuver `standard` where the file has one (its parameters
    /// checked by the caller, who names them).
    pub fn of(simulator: &Simulator, maneuver: &Maneuver, standard: Option<&Standard>) -> Result<Self, StandardError> {
        Ok(match standard {
            Some(s) => {
                let outcome = s.run_program(simulator, maneuver)?;
                Self {
                    run: outcome.runs[0].run.clone(),
                    standard: Some((s.key(), outcome)),
                }
            }
            None => Self {
                run: simulator.run(maneuver)?,
                standard: None,
            },
        })
    }

    /// Every run made: the standard maneuver's (the primary first), or the program's alone, labelled by its name.
    pub fn runs(&self) -> Vec<LabelledRun> {
        match &self.standard {
            Some((_, outcome)) => outcome.runs.clone(),
            None => vec![LabelledRun {
                label: self.run.maneuver().name.clone(),
                run: self.run.clone(),
            }],
        }
    }

    /// The summary `dorsal run --json` prints.
    pub fn summary(&self) -> RunSummary {
        let mut summary = RunSummary::of(&self.run);
        if let Some((key, outcome)) = &self.standard {
            summary.standard = Some(key);
            summary.metrics = Some(outcome.json.clone());
        }
        summary
    }
}
