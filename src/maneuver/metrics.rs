//! Steady-turn and transient metrics of a turning-circle run (thesis §4.2 and Fig. 38).
//!
//! Definitions (also in `docs/metrics.md`):
//! * steady yaw rate r_ss: mean r over the last 10 % of the run;
//! * rise time: first time r reaches 90 % of r_ss after the rudder step at t = 0;
//! * overshoot: (max r − r_ss)/r_ss in %, 0 when r never exceeds r_ss;
//! * settling time: the time after which r stays within 2 % of r_ss;
//! * advance / transfer: earth x / |y| travelled when the heading has changed by 90°; tactical diameter: |y| at 180°;
//! * radius: least-squares (Kåsa) circle through the track after the settling time; also U/r at the end;
//! * drift angle: the angle from the velocity to the heading, β_d = −atan2(v, u), positive in a starboard turn.

use nalgebra::{Matrix3, Vector3};

use super::turn::Sample;

/// Metrics of one turn (SI, angles in degrees where the name says so). `None` when the run never got there.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TurnMetrics {
    /// Least-squares circle radius of the settled track (m).
    pub radius_m: Option<f64>,
    /// U/r at the end of the run (m).
    pub radius_u_over_r_m: f64,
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
}

impl TurnMetrics {
    /// Computes every metric from a run's samples.
    pub fn from_samples(samples: &[Sample]) -> Self {
        let n = samples.len();
        let last = samples[n - 1].state;
        let tail_start = n - (n / 10).max(1);
        let r_ss = samples[tail_start..].iter().map(|s| s.state.rate_rad_s.z).sum::<f64>() / (n - tail_start) as f64;
        let r = |i: usize| samples[i].state.rate_rad_s.z;
        let turning = r_ss.abs() > 1e-9;

        let rise_time_s = turning
            .then(|| {
                (0..n)
                    .find(|&i| r(i) / r_ss >= 0.9)
                    .map(|i| interpolate_crossing(samples, i, |s| s.state.rate_rad_s.z / r_ss, 0.9))
            })
            .flatten();
        let overshoot_pct = if turning {
            let peak = (0..n).map(|i| r(i) / r_ss).fold(f64::MIN, f64::max);
            ((peak - 1.0) * 100.0).max(0.0)
        } else {
            0.0
        };
        let settle_time_s = turning
            .then(|| {
                let outside = (0..n).rev().find(|&i| ((r(i) - r_ss) / r_ss).abs() > 0.02);
                match outside {
                    None => Some(0.0),
                    Some(i) if i + 1 < n - (n / 10).max(1) => Some(samples[i + 1].time_s),
                    Some(_) => None,
                }
            })
            .flatten();

        let heading_change = |deg: f64| -> Option<(f64, f64, f64)> {
            let target = deg.to_radians();
            let i = (0..n).find(|&i| samples[i].state.attitude_rad.z.abs() >= target)?;
            let t = interpolate_crossing(samples, i, |s| s.state.attitude_rad.z.abs(), target);
            let at = |f: &dyn Fn(&Sample) -> f64| interpolate_at(samples, i, t, f);
            Some((t, at(&|s| s.state.position_m.x), at(&|s| s.state.position_m.y).abs()))
        };
        let at_90 = heading_change(90.0);
        let at_180 = heading_change(180.0);

        let settled_from = settle_time_s
            .and_then(|ts| samples.iter().position(|s| s.time_s >= ts))
            .filter(|&i| n - i >= 20)
            .unwrap_or(n - (3 * n / 10).max(1));
        let radius_m = turning.then(|| fit_circle_radius(&samples[settled_from..])).flatten();
        let speed = last.speed_m_s();
        Self {
            radius_m,
            radius_u_over_r_m: if turning {
                speed / last.rate_rad_s.z.abs()
            } else {
                f64::INFINITY
            },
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
        }
    }
}

/// The time at which `value` crosses `level` between samples i − 1 and i (linear interpolation).
fn interpolate_crossing(samples: &[Sample], i: usize, value: impl Fn(&Sample) -> f64, level: f64) -> f64 {
    if i == 0 {
        return samples[0].time_s;
    }
    let (a, b) = (&samples[i - 1], &samples[i]);
    let (va, vb) = (value(a), value(b));
    let fraction = if vb == va {
        1.0
    } else {
        ((level - va) / (vb - va)).clamp(0.0, 1.0)
    };
    a.time_s + fraction * (b.time_s - a.time_s)
}

/// A quantity at time t between samples i − 1 and i (linear interpolation).
fn interpolate_at(samples: &[Sample], i: usize, t: f64, value: &dyn Fn(&Sample) -> f64) -> f64 {
    if i == 0 {
        return value(&samples[0]);
    }
    let (a, b) = (&samples[i - 1], &samples[i]);
    let fraction = if b.time_s == a.time_s {
        1.0
    } else {
        (t - a.time_s) / (b.time_s - a.time_s)
    };
    value(a) + fraction * (value(b) - value(a))
}

/// Kåsa's algebraic least-squares circle through the track: minimises Σ(x² + y² + Dx + Ey + F)²;
/// radius √(D²/4 + E²/4 − F). `None` for a (nearly) straight track.
pub fn fit_circle_radius(samples: &[Sample]) -> Option<f64> {
    if samples.len() < 3 {
        return None;
    }
    // Centre the points first for conditioning.
    let count = samples.len() as f64;
    let (mx, my) = samples.iter().fold((0.0, 0.0), |(a, b), s| {
        (a + s.state.position_m.x, b + s.state.position_m.y)
    });
    let (mx, my) = (mx / count, my / count);
    let mut normal = Matrix3::zeros();
    let mut rhs = Vector3::zeros();
    for s in samples {
        let (x, y) = (s.state.position_m.x - mx, s.state.position_m.y - my);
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
    use crate::model::motion::State;

    #[test]
    fn circle_fit_recovers_a_known_circle_from_an_arc() {
        let samples: Vec<Sample> = (0..50)
            .map(|i| {
                let angle = i as f64 * 0.02;
                let mut state = State::straight(1.0);
                state.position_m.x = 3.0 + 40.0 * angle.cos();
                state.position_m.y = -7.0 + 40.0 * angle.sin();
                Sample {
                    time_s: i as f64,
                    state,
                }
            })
            .collect();
        assert!((fit_circle_radius(&samples).unwrap() - 40.0).abs() < 1e-6);
    }
}
