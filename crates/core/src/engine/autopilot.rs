//! Autopilots (the structure of Fossen's MSS REMUS 100; reference `maneuvering-tests.md` §5): heading (PID on the
//! rudder), yaw rate (PI on the rudder, for Bech's reverse spiral), depth (successive loops: depth → commanded
//! pitch → stern planes) and pitch. Every output is saturated; the integrators stop while the output is saturated
//! in the direction the error pushes (conditional-integration anti-windup).
//!
//! Signs follow [`crate::model::conventions`]: a positive rudder turns to starboard (ψ grows), a positive stern
//! plane pitches the nose down (θ falls), z is down and θ > 0 is nose up (a vehicle going forward nose up rises).

use serde::{Deserialize, Serialize};

use crate::engine::error::ProgramError;

/// Controller gains (SI: rad, m, s). The defaults give a well-damped response on the REMUS 100 presets; their
/// step responses are measured by the tests of [`crate::engine`] and written in `docs/maneuvers.md`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Gains {
    /// Heading: rudder per heading error (rad/rad).
    pub heading_kp: f64,
    /// Heading: rudder per yaw rate (rad per rad/s).
    pub heading_kd: f64,
    /// Heading: rudder per integrated heading error (rad per rad·s).
    pub heading_ki: f64,
    /// Yaw rate: rudder per yaw-rate error (rad per rad/s).
    pub yaw_rate_kp: f64,
    /// Yaw rate: rudder per integrated yaw-rate error (rad per rad).
    pub yaw_rate_ki: f64,
    /// Depth: commanded pitch per depth error (rad/m).
    pub depth_kp: f64,
    /// Depth: commanded pitch per integrated depth error (rad per m·s).
    pub depth_ki: f64,
    /// Depth: largest commanded pitch (deg).
    pub max_pitch_command_deg: f64,
    /// Pitch: stern plane per pitch error (rad/rad).
    pub pitch_kp: f64,
    /// Pitch: stern plane per pitch rate (rad per rad/s).
    pub pitch_kd: f64,
    /// Pitch: stern plane per integrated pitch error (rad per rad·s).
    pub pitch_ki: f64,
}

impl Default for Gains {
    fn default() -> Self {
        Self {
            heading_kp: 0.5,
            heading_kd: 0.8,
            heading_ki: 0.01,
            yaw_rate_kp: 1.0,
            yaw_rate_ki: 1.0,
            depth_kp: 0.5,
            depth_ki: 0.05,
            max_pitch_command_deg: 25.0,
            pitch_kp: 5.0,
            pitch_kd: 3.0,
            pitch_ki: 1.0,
        }
    }
}

impl Gains {
    /// Every gain finite and non-negative, the pitch limit in (0, 60]°.
    pub fn validate(&self) -> Result<(), ProgramError> {
        for (name, value) in [
            ("heading_kp", self.heading_kp),
            ("heading_kd", self.heading_kd),
            ("heading_ki", self.heading_ki),
            ("yaw_rate_kp", self.yaw_rate_kp),
            ("yaw_rate_ki", self.yaw_rate_ki),
            ("depth_kp", self.depth_kp),
            ("depth_ki", self.depth_ki),
            ("pitch_kp", self.pitch_kp),
            ("pitch_kd", self.pitch_kd),
            ("pitch_ki", self.pitch_ki),
        ] {
            if !(value.is_finite() && (0.0..=100.0).contains(&value)) {
                return Err(ProgramError {
                    field: format!("autopilot.gains.{name}"),
                    reason: format!("{value} is out of range, allowed [0, 100]"),
                });
            }
        }
        let limit = self.max_pitch_command_deg;
        if !(limit.is_finite() && limit > 0.0 && limit <= 60.0) {
            return Err(ProgramError {
                field: "autopilot.gains.max_pitch_command_deg".into(),
                reason: format!("{limit} is out of range, allowed (0, 60] deg"),
            });
        }
        Ok(())
    }
}

/// A saturated PID output and the rate its integrator state should follow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopOutput {
    /// The output after saturation.
    pub output: f64,
    /// d/dt of the integrated error: the error, or 0 while the output saturates in the error's direction.
    pub integrator_rate: f64,
}

/// u = −(kp·e + kd·ė + ki·∫e), saturated at ±limit; the integrator holds while saturation and the error agree.
pub fn pid(error: f64, error_rate: f64, integral: f64, kp: f64, kd: f64, ki: f64, limit: f64) -> LoopOutput {
    let raw = -(kp * error + kd * error_rate + ki * integral);
    let output = raw.clamp(-limit, limit);
    let winding = raw != output && (-error).signum() == raw.signum();
    LoopOutput {
        output,
        integrator_rate: if winding { 0.0 } else { error },
    }
}

/// The heading error ψ − ψd wrapped to (−π, π] (rad).
pub fn heading_error_rad(heading_rad: f64, setpoint_rad: f64) -> f64 {
    let e = (heading_rad - setpoint_rad).rem_euclid(std::f64::consts::TAU);
    if e > std::f64::consts::PI {
        e - std::f64::consts::TAU
    } else {
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heading_error_wraps_to_the_short_way_round() {
        assert!((heading_error_rad(0.1, -0.1) - 0.2).abs() < 1e-12);
        assert!((heading_error_rad(3.0, -3.0) - (6.0 - std::f64::consts::TAU)).abs() < 1e-12);
        assert!((heading_error_rad(7.0, 0.0) - (7.0 - std::f64::consts::TAU)).abs() < 1e-12);
    }

    #[test]
    fn pid_saturates_and_stops_winding_up() {
        let out = pid(1.0, 0.0, 0.0, 10.0, 0.0, 0.0, 0.5);
        assert_eq!(out.output, -0.5);
        assert_eq!(out.integrator_rate, 0.0);
        let inside = pid(0.01, 0.0, 0.0, 10.0, 0.0, 1.0, 0.5);
        assert!((inside.output + 0.1).abs() < 1e-12);
        assert_eq!(inside.integrator_rate, 0.01);
    }
}
