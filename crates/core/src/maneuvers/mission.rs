//! A mission's metrics (reference `currents-guidance.md` §4): per leg its time, distance over ground and
//! cross-track error; for the whole mission whether it reached its last waypoint, its survey time, distance and
//! propulsive energy E = ∫ X_prop·u_r dt with the share spent against the dorsal fin's drag. The leg switches are located on the dense output by the engine's own switching rule
//! ([`crate::engine::RunResult::leg_spans`]), and every statistic is of the dense output between them (time
//! averages, the path's length, Gauss–Legendre integrals), so that none depends on the output's sample rate.

use serde::Serialize;

use super::standard::MetricRow;
use super::summary::{live_value, row};
use crate::engine::guidance::{leg_errors, leg_thrust_fractions};
use crate::engine::{EndedBy, LegSpan, RunResult};
use crate::model::forces::Controls;
use crate::model::forces::Family;
use crate::model::motion::{Dof, State};
use crate::simulator::Run;

/// One leg's metrics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LegReport {
    /// The waypoint it starts from (0-based).
    pub from: usize,
    /// The waypoint it goes to.
    pub to: usize,
    /// Time on the leg (s).
    pub time_s: f64,
    /// Distance over ground on the leg (m).
    pub distance_m: f64,
    /// RMS cross-track error (m).
    pub cross_track_rms_m: f64,
    /// Largest |cross-track error| (m).
    pub cross_track_max_m: f64,
    /// Cross-track error at the leg's end (m, positive to starboard).
    pub cross_track_final_m: f64,
    /// RMS depth error from the depth setpoint (m): 6-DOF with the depth autopilot only (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub depth_error_rms_m: Option<f64>,
    /// How far the leg's end is from its waypoint's depth (m, positive below it): 6-DOF with a waypoint depth only
    /// (absent otherwise). A waypoint is reached within the acceptance cylinder: the acceptance radius R_a
    /// horizontally (the switching rule) and R_a of its depth.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub depth_miss_m: Option<f64>,
}

/// A mission's metrics: the keys of its `--json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MissionReport {
    /// Whether it reached its last waypoint, and every waypoint with a depth (6-DOF) within the acceptance
    /// radius of that depth (the acceptance cylinder; [`LegReport::depth_miss_m`]).
    pub completed: bool,
    /// Whether it reached its last waypoint's acceptance circle (the run ended there), whatever the depths.
    #[serde(skip)]
    pub reached_last_waypoint: bool,
    /// The legs it sailed, in order.
    pub legs: Vec<LegReport>,
    /// RMS cross-track error over the whole mission (m).
    pub cross_track_rms_m: f64,
    /// Time to the last waypoint, or of the whole run if it did not get there (s).
    pub survey_time_s: f64,
    /// Distance over ground (m).
    pub distance_m: f64,
    /// Propulsive work ∫ X_prop·u_r dt (J).
    pub energy_j: f64,
    /// The share of it spent against the dorsal fin's drag, ∫ max(0, −X_fin)·u_r dt / E.
    pub fin_drag_energy_share: f64,
}

impl MissionReport {
    /// Why it is not completed, in words (`None` when it is).
    pub fn incomplete_reason(&self) -> Option<&'static str> {
        match (self.completed, self.reached_last_waypoint) {
            (true, _) => None,
            (false, true) => Some("a waypoint's depth missed by more than the acceptance radius"),
            (false, false) => Some("the run ended first"),
        }
    }

    /// The report of a run that had no waypoints: not completed, no legs.
    pub fn empty(result: &crate::engine::RunResult) -> Self {
        Self {
            completed: false,
            reached_last_waypoint: false,
            legs: Vec::new(),
            cross_track_rms_m: 0.0,
            survey_time_s: result.end_time_s,
            distance_m: 0.0,
            energy_j: 0.0,
            fin_drag_energy_share: 0.0,
        }
    }

    /// The report of a mission's run; `None` for a run without waypoints. Every number is of the dense output
    /// between the located leg switches ([`RunResult::leg_spans`]), so none depends on the output's sample rate.
    pub fn of(run: &Run) -> Option<Self> {
        let result = run.result();
        let (waypoints, guidance) = result.maneuver.mission()?;
        let spans = result.leg_spans()?;
        let legs: Vec<LegReport> = spans.iter().map(|span| leg_report(result, span)).collect();
        let total_s: f64 = legs.iter().map(|l| l.time_s).sum();
        let cross_track_rms_m = if total_s > 0.0 {
            (legs.iter().map(|l| l.cross_track_rms_m.powi(2) * l.time_s).sum::<f64>() / total_s).sqrt()
        } else {
            legs.first().map_or(0.0, |l| l.cross_track_final_m.abs())
        };
        // The propulsive power X_prop·u and the power against the fin's drag max(0, −X_fin)·u (W), the thrust
        // the leg's (set at each switch), the fin's angle and erection held from the output sample before.
        let thrust = leg_thrust_fractions(waypoints, run.models().nearest(1.0).vehicle.propulsion.cruise_speed_m_s);
        let (mut energy, mut fin_energy) = (0.0, 0.0);
        for span in &spans {
            let power = |family: Family, t: f64, state: &State| {
                let sample = result.sample_at(t);
                let controls = Controls {
                    thrust_fraction: thrust.get(span.leg).copied().unwrap_or(1.0),
                    ..sample.actual
                };
                let x = run.models().forces(state, &controls, sample.fin_fraction).get(family)[0];
                let x = if family == Family::Propulsion { x } else { (-x).max(0.0) };
                x * state.velocity_m_s.x
            };
            energy += result
                .trajectory
                .integral(span.start_s, span.end_s, |t, s| power(Family::Propulsion, t, s));
            fin_energy += result
                .trajectory
                .integral(span.start_s, span.end_s, |t, s| power(Family::DorsalFin, t, s));
        }
        let radius = guidance.acceptance_radius_m;
        let depths_reached = legs.iter().all(|l| l.depth_miss_m.is_none_or(|m| m.abs() <= radius));
        Some(Self {
            completed: result.ended_by == EndedBy::LastWaypoint && depths_reached,
            reached_last_waypoint: result.ended_by == EndedBy::LastWaypoint,
            cross_track_rms_m,
            survey_time_s: result.end_time_s,
            distance_m: legs.iter().map(|l| l.distance_m).sum(),
            legs,
            energy_j: energy,
            fin_drag_energy_share: if energy > 0.0 { fin_energy / energy } else { 0.0 },
        })
    }
}

/// The metrics of one leg flown, on the dense output over its span: the time, the distance over ground, the
/// cross-track error's time RMS, largest magnitude and final value, and the depth error's time RMS from the leg's
/// depth setpoint in 6-DOF (its waypoint's depth, else the depth held before).
fn leg_report(result: &RunResult, span: &LegSpan) -> LegReport {
    let (waypoints, _) = result.maneuver.mission().expect("a mission's leg");
    let (from, to) = (&waypoints[span.leg], &waypoints[span.leg + 1]);
    let cross = |s: &State| leg_errors(from, to, s.position_m.x, s.position_m.y).cross_m;
    let trajectory = &result.trajectory;
    let (a, b) = (span.start_s, span.end_s);
    let at_end = cross(&trajectory.state_at(b));
    let depth_setpoint = waypoints[..=span.leg + 1]
        .iter()
        .rev()
        .find_map(|w| w.depth_m)
        .or(result.samples.first().and_then(|s| s.setpoints.depth_m));
    let six_dof = result.maneuver.dof() == Dof::Six;
    LegReport {
        from: span.leg,
        to: span.leg + 1,
        time_s: b - a,
        distance_m: trajectory.path_length_m(a, b),
        cross_track_rms_m: trajectory.mean(a, b, |s| cross(s).powi(2)).sqrt(),
        cross_track_max_m: trajectory
            .max(a, b, |s| cross(s).abs())
            .map_or(at_end.abs(), |(_, m)| m),
        cross_track_final_m: at_end,
        depth_error_rms_m: depth_setpoint
            .filter(|_| six_dof)
            .map(|d| trajectory.mean(a, b, |s| (s.position_m.z - d).powi(2)).sqrt()),
        depth_miss_m: to
            .depth_m
            .filter(|_| six_dof)
            .map(|d| trajectory.state_at(b).position_m.z - d),
    }
}

/// What the lab shows of a mission as it goes (a run as it stood at the playhead): the leg, the cross-track error
/// now and its RMS so far, and the survey time once the last waypoint is reached; empty for a run without
/// waypoints.
pub fn live_rows(run: &RunResult) -> Vec<MetricRow> {
    let (Some((waypoints, _)), Some(track)) = (run.maneuver.mission(), run.track()) else {
        return Vec::new();
    };
    let Some(now) = track.last() else {
        return Vec::new();
    };
    let rms = (track.iter().map(|p| p.errors.cross_m.powi(2)).sum::<f64>() / track.len() as f64).sqrt();
    let completed = run.ended_by == EndedBy::LastWaypoint;
    vec![
        row("leg", Some(format!("{} of {}", now.leg + 1, waypoints.len() - 1))),
        row("cross-track now", live_value(Some(now.errors.cross_m), "m")),
        row("cross-track RMS", live_value(Some(rms), "m")),
        row("survey time", live_value(completed.then_some(run.end_time_s), "s")),
    ]
}
