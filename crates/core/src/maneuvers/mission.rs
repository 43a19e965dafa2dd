//! A mission's metrics (reference `currents-guidance.md` §4): per leg its time, distance over ground and
//! cross-track error; for the whole mission whether it reached its last waypoint, its survey time, distance and
//! propulsive energy E = ∫ X_prop·u_r dt with the share spent against the dorsal fin's drag. The leg of each output
//! sample is found by the engine's own switching rule ([`crate::engine::RunResult::track`]); the statistics
//! are over the output samples.

use serde::Serialize;

use super::standard::MetricRow;
use super::summary::{live_value, row};
use crate::engine::{EndedBy, RunResult, TrackPoint};
use crate::model::forces::Family;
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
    /// RMS depth error from the depth setpoint (m, 6-DOF with the depth autopilot), else null.
    pub depth_error_rms_m: Option<f64>,
}

/// A mission's metrics: the keys of its `--json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MissionReport {
    /// Whether it reached its last waypoint.
    pub completed: bool,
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
    /// The report of a run that had no waypoints: not completed, no legs.
    pub fn empty(result: &crate::engine::RunResult) -> Self {
        Self {
            completed: false,
            legs: Vec::new(),
            cross_track_rms_m: 0.0,
            survey_time_s: result.end_time_s,
            distance_m: 0.0,
            energy_j: 0.0,
            fin_drag_energy_share: 0.0,
        }
    }

    /// The report of a mission's run; `None` for a run without waypoints.
    pub fn of(run: &Run) -> Option<Self> {
        let result = run.result();
        let track = result.track()?;
        let samples = &result.samples;
        // The propulsive power and the power against the fin's drag at each sample (W), each evaluated once.
        let powers: Vec<(f64, f64)> = (0..samples.len())
            .map(|i| {
                let f = run.forces_at_sample(i);
                let u = samples[i].state.velocity_m_s.x;
                (
                    f.get(Family::Propulsion)[0] * u,
                    (-f.get(Family::DorsalFin)[0]).max(0.0) * u,
                )
            })
            .collect();
        let mut legs: Vec<LegReport> = Vec::new();
        let (mut energy, mut fin_energy, mut distance, mut square_sum) = (0.0, 0.0, 0.0, 0.0);
        let mut start = 0;
        for i in 0..samples.len() {
            square_sum += track[i].errors.cross_m.powi(2);
            if i > 0 {
                let dt = samples[i].time_s - samples[i - 1].time_s;
                let (pa, pb) = (powers[i - 1], powers[i]);
                energy += 0.5 * (pa.0 + pb.0) * dt;
                fin_energy += 0.5 * (pa.1 + pb.1) * dt;
                distance += (samples[i].state.position_m.xy() - samples[i - 1].state.position_m.xy()).norm();
            }
            let leg_ends = i + 1 == samples.len() || track[i + 1].leg != track[i].leg;
            if leg_ends {
                legs.push(leg_report(run, &track, start, i));
                start = i;
            }
        }
        let completed = result.ended_by == EndedBy::LastWaypoint;
        Some(Self {
            completed,
            legs,
            cross_track_rms_m: (square_sum / samples.len().max(1) as f64).sqrt(),
            survey_time_s: result.end_time_s,
            distance_m: distance,
            energy_j: energy,
            fin_drag_energy_share: if energy > 0.0 { fin_energy / energy } else { 0.0 },
        })
    }
}

/// The metrics of the leg sailed from sample `first` to sample `last` (the samples on it, the switch between).
fn leg_report(run: &Run, track: &[TrackPoint], first: usize, last: usize) -> LegReport {
    let samples = run.samples();
    let k = track[last].leg;
    let on_leg: Vec<usize> = (first..=last).filter(|&i| track[i].leg == k).collect();
    let cross: Vec<f64> = on_leg.iter().map(|&i| track[i].errors.cross_m).collect();
    let depth_errors: Vec<f64> = on_leg
        .iter()
        .filter_map(|&i| samples[i].setpoints.depth_m.map(|d| samples[i].state.position_m.z - d))
        .collect();
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt();
    LegReport {
        from: k,
        to: k + 1,
        time_s: samples[last].time_s - samples[first].time_s,
        distance_m: (first + 1..=last)
            .map(|i| (samples[i].state.position_m.xy() - samples[i - 1].state.position_m.xy()).norm())
            .sum(),
        cross_track_rms_m: rms(&cross),
        cross_track_max_m: cross.iter().fold(0.0, |m: f64, c| m.max(c.abs())),
        cross_track_final_m: cross.last().copied().unwrap_or(0.0),
        depth_error_rms_m: (!depth_errors.is_empty()).then(|| rms(&depth_errors)),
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
