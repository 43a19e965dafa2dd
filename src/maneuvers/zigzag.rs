//! The zig-zag (Kempf) maneuver Z δ/ψs in the horizontal plane, or its vertical equivalent in pitch (reference
//! `maneuvering-tests.md` §1; definitions in `docs/metrics.md`): the rudder is put to +δ at t = 0 and reversed
//! each time the heading change reaches ±ψs; the switches are events located on the dense output.

use serde::Serialize;

use crate::engine::program::{Maneuver, Step, Trigger, VehicleChoice};
use crate::engine::RunResult;
use crate::model::motion::{Dof, State};

/// Which plane the zig-zag is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Plane {
    /// Rudder ±δ, switching at heading change ±ψs.
    Horizontal,
    /// Stern planes ±δs, switching at pitch ±θs (6-DOF only).
    Vertical,
}

/// A zig-zag to run.
#[derive(Debug, Clone, Copy, PartialEq)]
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
    pub dof: Dof,
    /// Fixed duration (s); None: the run stops at the check of yaw after the last switch.
    pub duration_s: Option<f64>,
    /// Output sample rate (Hz).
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
                    stern_plane_deg: Some(sign * delta),
                    ..Default::default()
                }
            } else {
                Step {
                    rudder_deg: Some(sign * delta),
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
