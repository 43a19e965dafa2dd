//! Bech's pull-out test (reference `maneuvering-tests.md` §2; definitions in `docs/metrics.md`): a steady turn at
//! ±δ, then the rudder back to 0. A straight-line-stable vehicle's yaw rate decays to zero, roughly as
//! exp(λ_slow·t); an unstable one keeps a residual yaw rate.

use serde::Serialize;

use crate::engine::program::{Maneuver, Step, Trigger, VehicleChoice};
use crate::engine::RunResult;
use crate::model::motion::Dof;

/// A pull-out to run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulloutSpec {
    /// Rudder angle of the turn (deg).
    pub rudder_deg: f64,
    /// Length of the turn before the release (s).
    pub turn_duration_s: f64,
    /// Time after the release (s).
    pub after_s: f64,
    /// Degrees of freedom.
    pub dof: Dof,
    /// Output sample rate (Hz).
    pub sample_rate_hz: f64,
}

impl Default for PulloutSpec {
    fn default() -> Self {
        Self {
            rudder_deg: 10.0,
            turn_duration_s: 60.0,
            after_s: 60.0,
            dof: Dof::Three,
            sample_rate_hz: 50.0,
        }
    }
}

/// The residual yaw rate below which the vehicle counts as straight-line stable (deg/s).
pub const STABLE_RESIDUAL_DEG_S: f64 = 0.05;

impl PulloutSpec {
    /// The pull-out as a maneuver file.
    pub fn maneuver(&self, vehicle: VehicleChoice) -> Maneuver {
        Maneuver::new(
            format!("pull-out from rudder {:+}°", self.rudder_deg),
            vehicle,
            self.dof,
            self.turn_duration_s + self.after_s,
            self.sample_rate_hz,
            vec![
                Step {
                    label: Some("turn".into()),
                    when: Trigger::TimeS(0.0),
                    rudder_deg: Some(self.rudder_deg),
                    ..Default::default()
                },
                Step {
                    label: Some("release".into()),
                    when: Trigger::TimeS(self.turn_duration_s),
                    rudder_deg: Some(0.0),
                    ..Default::default()
                },
            ],
        )
    }

    /// The same pull-out from the mirrored turn.
    pub fn mirrored(&self) -> Self {
        Self {
            rudder_deg: -self.rudder_deg,
            ..*self
        }
    }
}

/// The pull-out's metrics for one side.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PulloutMetrics {
    /// Mean yaw rate over the last 10 % of the turn, before the release (deg/s).
    pub yaw_rate_steady_deg_s: f64,
    /// Yaw rate 10 s after the release (deg/s).
    pub yaw_rate_after_10s_deg_s: Option<f64>,
    /// Yaw rate at the end of the run (deg/s).
    pub residual_yaw_rate_deg_s: f64,
    /// Time constant of the late, linear decay: −1/slope of ln|r| while |r| falls from 2 % to 0.1 % of its value
    /// at the release (s; earlier, the quadratic cross-flow damping and the speed's recovery make the decay
    /// faster); None when it does not decay that far.
    pub decay_time_constant_s: Option<f64>,
    /// |residual| below [`STABLE_RESIDUAL_DEG_S`].
    pub stable: bool,
}

impl PulloutMetrics {
    /// Computes the metrics from the run's dense output.
    pub fn from_run(run: &RunResult, spec: &PulloutSpec) -> Self {
        let traj = &run.trajectory;
        let release = spec.turn_duration_s.min(run.end_time_s);
        let end = run.end_time_s;
        let r = |t: f64| traj.state_at(t).rate_rad_s.z;
        let steady = traj.mean(0.9 * release, release, |s| s.rate_rad_s.z);
        let at_release = r(release).abs();
        let mut points = Vec::new();
        let step = 0.05;
        let mut t = release;
        while t <= end {
            let value = r(t).abs();
            if value <= 0.02 * at_release && value >= 0.001 * at_release {
                points.push((t, value.ln()));
            }
            if value < 0.001 * at_release {
                break;
            }
            t += step;
        }
        let decay_time_constant_s = (points.len() >= 10)
            .then(|| {
                let n = points.len() as f64;
                let (mt, my) = points.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
                let (sxy, sxx) = points.iter().fold((0.0, 0.0), |(a, b), p| {
                    (a + (p.0 - mt) * (p.1 - my), b + (p.0 - mt).powi(2))
                });
                let slope = sxy / sxx;
                (slope < 0.0).then(|| -1.0 / slope)
            })
            .flatten();
        let residual = r(end).to_degrees();
        Self {
            yaw_rate_steady_deg_s: steady.to_degrees(),
            yaw_rate_after_10s_deg_s: (release + 10.0 <= end).then(|| r(release + 10.0).to_degrees()),
            residual_yaw_rate_deg_s: residual,
            decay_time_constant_s,
            stable: residual.abs() < STABLE_RESIDUAL_DEG_S,
        }
    }
}
