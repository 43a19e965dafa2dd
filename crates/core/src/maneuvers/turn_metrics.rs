//! Steady-turn and transient metrics of a turning-circle run (thesis §4.2 and Fig. 38), computed on the dense output.
//!
//! Definitions (also in `docs/metrics.md`):
//! * steady yaw rate r_ss: mean r over the last 10 % of the run (and in 6-DOF the steady roll φ_ss likewise);
//! * rise time: first time r reaches 90 % of r_ss after the rudder step at t = 0;
//! * overshoot: (max r − r_ss)/r_ss in %, 0 when r never exceeds r_ss;
//! * settling time: the time after which r stays within 2 % of r_ss;
//! * advance / transfer: earth x / |y| travelled when the heading has changed by 90°; tactical diameter: |y| at 180°;
//! * radius: least-squares (Kåsa) circle through the track after the settling time; also U/r at the end;
//! * drift angle: the angle from the velocity to the heading, β_d = −atan2(v, u), positive in a starboard turn.

use nalgebra::{Matrix3, Vector3};

use crate::engine::trajectory::{Component, Trajectory};
use crate::engine::RunResult;
use crate::model::motion::Dof;

/// Metrics of one turn (SI, angles in degrees where the name says so). `None` when the run never got there.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct TurnMetrics {
    /// Least-squares circle radius of the settled track (m); in a current, of the track relative to the water.
    pub radius_m: Option<f64>,
    /// In a current: how fast the circle drifts over ground (north, east) (m/s), the water's mean velocity at the
    /// vehicle over the settled track.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub circle_drift_m_s: Option<[f64; 2]>,
    /// U/r at the end of the run (m); None where r = 0 (a straight run).
    #[serde(skip)]
    pub radius_u_over_r_m: Option<f64>,
    /// Steady yaw rate (deg/s).
    pub yaw_rate_deg_s: f64,
    /// Steady drift angle (deg).
    pub drift_deg: f64,
    /// Final surge speed u (m/s).
    pub surge_m_s: f64,
    /// Final total speed U (m/s).
    pub speed_m_s: f64,
    /// Advance at 90° heading change (m).
    pub advance_m: Option<f64>,
    /// Transfer at 90° heading change (m).
    pub transfer_m: Option<f64>,
    /// Time to a 90° heading change (s).
    pub time_to_90_deg_s: Option<f64>,
    /// Tactical diameter: transfer at 180° heading change (m).
    pub tactical_diameter_m: Option<f64>,
    /// Settling time of the yaw rate to 2 % (s).
    pub settle_time_s: Option<f64>,
    /// Rise time of the yaw rate to 90 % (s).
    pub rise_time_s: Option<f64>,
    /// Yaw-rate overshoot (%).
    pub overshoot_pct: f64,
    /// 6-DOF: largest |z − z(0)| over the run (m).
    #[serde(skip)]
    pub max_depth_deviation_m: Option<f64>,
    /// 6-DOF: largest |θ| over the run (deg).
    #[serde(skip)]
    pub max_pitch_deg: Option<f64>,
    /// 6-DOF: the steady roll angle φ_ss, the mean φ over the last 10 % of the run as r_ss is (deg).
    #[serde(skip)]
    pub roll_deg: Option<f64>,
}

impl TurnMetrics {
    /// Computes every metric from a run's dense output (so they do not depend on the output sample rate).
    pub fn from_run(run: &RunResult) -> Self {
        let traj = &run.trajectory;
        let (start, end) = (traj.start_s(), run.end_time_s);
        let span = end - start;
        let last = traj.state_at(end);
        let tail_start = end - 0.1 * span;
        // Each function below reads one component (index in [x, y, z, φ, θ, ψ, u, v, w, p, q, r]): evaluated alone.
        let r_ss = traj.component_mean(tail_start, end, Component(R, |r| r));
        let turning = r_ss.abs() > 1e-9;
        let ratio_of = |level: f64| Component(R, move |r: f64| r / r_ss - level);

        let rise_time_s = turning
            .then(|| traj.component_first_crossing(start, end, ratio_of(0.9)))
            .flatten();
        let overshoot_pct = if turning {
            let peak = traj
                .component_max(start, end, Component(R, |r| r / r_ss))
                .map_or(1.0, |(_, v)| v);
            ((peak - 1.0) * 100.0).max(0.0)
        } else {
            0.0
        };
        let settle_time_s = turning
            .then(|| settle_time_s(traj, (start, end), tail_start, r_ss))
            .flatten();

        let heading0 = run.initial_heading_rad;
        let heading_change = |deg: f64| -> Option<(f64, f64, f64)> {
            let target = deg.to_radians();
            let t =
                traj.component_first_crossing(start, end, Component(PSI, |psi: f64| (psi - heading0).abs() - target))?;
            let s = traj.state_at(t);
            Some((t, s.position_m.x, s.position_m.y.abs()))
        };
        let at_90 = heading_change(90.0);
        let at_180 = heading_change(180.0);

        let settled_from = settle_time_s
            .filter(|&ts| (end - ts) / CIRCLE_FIT_INTERVAL_S >= 20.0)
            .unwrap_or(end - 0.3 * span);
        let mut track = traj.positions_on_grid(settled_from, end, CIRCLE_FIT_INTERVAL_S);
        // In a current the circle is drawn in the water: the track less the water's displacement is closed.
        let circle_drift_m_s = (run.maneuver.current.is_some() && run.samples.len() >= 2)
            .then(|| circle_in_the_water(run, &mut track, settled_from, end));
        let radius_m = turning.then(|| fit_circle_radius(&track)).flatten();
        let speed = last.speed_m_s();
        let six_dof = run.maneuver.dof() == Dof::Six;
        let depth0 = traj.state_at(start).position_m.z;
        Self {
            radius_m,
            circle_drift_m_s,
            radius_u_over_r_m: turning.then(|| speed / last.rate_rad_s.z.abs()),
            yaw_rate_deg_s: r_ss.to_degrees(),
            drift_deg: last.drift_rad().to_degrees(),
            surge_m_s: last.velocity_m_s.x,
            speed_m_s: speed,
            advance_m: at_90.map(|a| a.1),
            transfer_m: at_90.map(|a| a.2),
            time_to_90_deg_s: at_90.map(|a| a.0),
            tactical_diameter_m: at_180.map(|a| a.2),
            settle_time_s,
            rise_time_s,
            overshoot_pct,
            max_depth_deviation_m: six_dof
                .then(|| {
                    traj.component_max(start, end, Component(Z, |z: f64| (z - depth0).abs()))
                        .map(|m| m.1)
                })
                .flatten(),
            roll_deg: six_dof.then(|| {
                traj.component_mean(tail_start, end, Component(PHI, |phi| phi))
                    .to_degrees()
            }),
            max_pitch_deg: six_dof
                .then(|| {
                    traj.component_max(start, end, Component(THETA, |theta: f64| theta.abs()))
                        .map(|m| m.1.to_degrees())
                })
                .flatten(),
        }
    }
}

/// The settling time (s): after which the yaw rate stays within 2 % of its steady value `r_ss` for good, found
/// over `span` before the steady tail (from `tail_start`); `None` where it settles only in the tail.
fn settle_time_s(traj: &Trajectory, span: (f64, f64), tail_start: f64, r_ss: f64) -> Option<f64> {
    let (start, end) = span;
    let ratio_of = |level: f64| Component(R, move |r: f64| r / r_ss - level);
    let mut edges = traj.component_crossings(start, end, ratio_of(1.02));
    edges.extend(traj.component_crossings(start, end, ratio_of(0.98)));
    let outside_at_start = (traj.state_at(start).rate_rad_s.z / r_ss - 1.0).abs() > 0.02;
    match edges.into_iter().reduce(f64::max) {
        Some(t) if t < tail_start => Some(t),
        Some(_) => None,
        None if outside_at_start => None,
        None => Some(0.0),
    }
}

/// In a current the circle is drawn in the water: `track` (sampled from `settled_from` to `end`) less the water's
/// displacement, which closes it; returns the circle's drift over ground (m/s, north and east).
fn circle_in_the_water(run: &RunResult, track: &mut [(f64, f64)], settled_from: f64, end: f64) -> [f64; 2] {
    let times = (0..track.len() - 1)
        .map(|i| settled_from + i as f64 * CIRCLE_FIT_INTERVAL_S)
        .chain(std::iter::once(end));
    let uniform = run.current.as_ref().and_then(|c| c.field().uniform_velocity_ned());
    let displacement: Vec<(f64, f64)> = match uniform {
        Some(v) => times.map(|t| (v.x * t, v.y * t)).collect(),
        None => {
            let cumulative = water_displacements_m(run);
            times.map(|t| water_displacement_at(run, &cumulative, t)).collect()
        }
    };
    for (p, d) in track.iter_mut().zip(&displacement) {
        *p = (p.0 - d.0, p.1 - d.1);
    }
    let (first, last) = (displacement[0], displacement[displacement.len() - 1]);
    let span = (end - settled_from).max(1e-9);
    [(last.0 - first.0) / span, (last.1 - first.1) / span]
}

/// The water's displacement ∫₀ᵗ v_c dt (north, east) (m) at each sample of the run: the trapezoid rule (exact for
/// a uniform current, to the sample interval for one that varies).
fn water_displacements_m(run: &RunResult) -> Vec<(f64, f64)> {
    let mut total = (0.0, 0.0);
    let mut out = Vec::with_capacity(run.samples.len());
    out.push(total);
    for pair in run.samples.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let dt = b.time_s - a.time_s;
        let mean = 0.5 * (run.current_at(a) + run.current_at(b));
        total = (total.0 + mean.x * dt, total.1 + mean.y * dt);
        out.push(total);
    }
    out
}

/// The water's displacement at `t_s`, linear between the samples' (`cumulative`: [`water_displacements_m`]).
fn water_displacement_at(run: &RunResult, cumulative: &[(f64, f64)], t_s: f64) -> (f64, f64) {
    let i = run
        .samples
        .partition_point(|s| s.time_s <= t_s)
        .clamp(1, run.samples.len().max(2) - 1);
    let (a, b) = (&run.samples[i - 1], &run.samples[i]);
    let s = ((t_s - a.time_s) / (b.time_s - a.time_s).max(1e-12)).clamp(0.0, 1.0);
    let (p, q) = (cumulative[i - 1], cumulative[i]);
    (p.0 + s * (q.0 - p.0), p.1 + s * (q.1 - p.1))
}

/// Indices of z, θ, ψ and r in the 12-state layout.
const Z: usize = 2;
const PHI: usize = 3;
const THETA: usize = 4;
const PSI: usize = 5;
const R: usize = 11;

/// Spacing of the dense-output points the circle is fitted through (s).
const CIRCLE_FIT_INTERVAL_S: f64 = 0.05;

/// Kåsa's algebraic least-squares circle through the track points (x, y): minimises Σ(x² + y² + Dx + Ey + F)²;
/// radius √(D²/4 + E²/4 − F). `None` for a (nearly) straight track.
pub fn fit_circle_radius(points: &[(f64, f64)]) -> Option<f64> {
    if points.len() < 3 {
        return None;
    }
    // Centre the points first for conditioning.
    let count = points.len() as f64;
    let (mx, my) = points.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (mx, my) = (mx / count, my / count);
    let mut normal = Matrix3::zeros();
    let mut rhs = Vector3::zeros();
    for p in points {
        let (x, y) = (p.0 - mx, p.1 - my);
        let row = Vector3::new(x, y, 1.0);
        normal += row * row.transpose();
        rhs -= row * (x * x + y * y);
    }
    let solution = normal.lu().solve(&rhs)?;
    let (d, e, f) = (solution.x, solution.y, solution.z);
    let r2 = 0.25 * (d * d + e * e) - f;
    (r2.is_finite() && r2 > 0.0 && r2 < 1e12).then(|| r2.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_fit_recovers_a_known_circle_from_an_arc() {
        let points: Vec<(f64, f64)> = (0..50)
            .map(|i| {
                let angle = i as f64 * 0.02;
                (3.0 + 40.0 * angle.cos(), -7.0 + 40.0 * angle.sin())
            })
            .collect();
        assert!((fit_circle_radius(&points).unwrap() - 40.0).abs() < 1e-6);
    }
}
