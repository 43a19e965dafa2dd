//! Waypoint guidance (reference `currents-guidance.md` §2–3; Fossen 2021 ch. 12): the path's geometry leg by leg,
//! and the line-of-sight laws that turn the cross-track error into a heading setpoint for the heading autopilot.
//!
//! * Leg k runs from waypoint k to k + 1, at the path angle π_h = atan2(Δy, Δx). Along- and cross-track errors:
//!   x_e = (x − x_k)·cos π_h + (y − y_k)·sin π_h, y_e = −(x − x_k)·sin π_h + (y − y_k)·cos π_h (y_e > 0: starboard
//!   of the path). The next leg starts when the along-track distance left, d_k − x_e, falls below the acceptance
//!   radius R_a; the run ends at the last waypoint.
//! * `los`: ψ_d = π_h − atan(y_e/Δ), look-ahead Δ; no current compensation: in a cross current V_c it settles at
//!   y_e = Δ·tan(asin(V_c/U)).
//! * `ilos` (Børhaug, Pavlov & Pettersen 2008): ψ_d = π_h − atan((y_e + κ·y_int)/Δ),
//!   ẏ_int = Δ·y_e / (Δ² + (y_e + κ·y_int)²).
//! * `alos` (Fossen 2023): ψ_d = π_h − β̂ − atan(y_e/Δ), β̂̇ = γ·Δ·y_e / √(Δ² + y_e²), β̂ projected onto ±β_max.
//!
//! * 3-D ALOS (Fossen & Aguiar 2024), in 6-DOF when every waypoint has a depth and the law is `alos`: the leg's
//!   vertical path angle π_v = atan2(−Δz, L_h) (positive climbing, as the pitch), the depth error z_e below the path,
//!   and the pitch setpoint θ_d = π_v + α̂ + atan(z_e/Δ_v), α̂̇ = γ_v·Δ_v·z_e / √(Δ_v² + z_e²), α̂ projected onto
//!   ±α_max, fed to the pitch loop of the depth autopilot (in place of its depth loop); θ_d is limited as that
//!   loop's command is.
//!
//! Angles are wrapped by the heading autopilot, so a reversed leg turns the short way. The autopilot's derivative
//! acts on the yaw rate, not on the error, so the step of ψ_d at a switch gives no derivative kick: no reference
//! filter is used. The integrator of ILOS and ALOS starts from zero on each leg.

use crate::model::vehicle::exact_number;
use serde::{Deserialize, Serialize};

use super::program::ProgramError;

/// A waypoint of a mission (`[[waypoint]]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Waypoint {
    /// North (earth x) (m).
    pub x_m: f64,
    /// East (earth y) (m).
    pub y_m: f64,
    /// The depth the depth autopilot holds on the leg to it (m, 6-DOF); none: the depth it had.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_m: Option<f64>,
    /// The cruise speed on the leg to it (m/s): the propeller's thrust set to balance the hull's axial drag at this
    /// speed, X_prop = −X_uu·u² (eq. 84), as the vehicle file's cruise speed sets it (the steady speed settles a few
    /// per cent below, where the fins' drag is balanced too); none: the leg before's (the vehicle file's at first).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_m_s: Option<f64>,
}

/// Slowest and fastest cruise speeds a waypoint may ask for (m/s): the REMUS 100's ~1 to 4.5 knots.
pub const WAYPOINT_SPEED_RANGE_M_S: (f64, f64) = (0.5, 2.5);

/// The line-of-sight law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Law {
    /// Proportional LOS, no current compensation.
    Los,
    /// Integral LOS.
    Ilos,
    /// Adaptive LOS (a crab-angle estimate).
    Alos,
}

/// The shortest look-ahead Δ (and Δ_v) a mission accepts (m): three quarters of the REMUS 100's 1.33 m hull. LOS
/// steers toward a point Δ along the path; with Δ far below the vehicle's length (and its turning radius, about
/// 3 m at full rudder) the commanded heading swings through ±90° with every centimetre of cross-track error and
/// the vehicle circles about the path instead of following it (issue 32: `lookahead_m = 1e-9` circled).
pub const MIN_LOOKAHEAD_M: f64 = 1.0;

/// A mission's guidance (`[guidance]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Guidance {
    /// The law.
    #[serde(default = "default_law")]
    pub law: Law,
    /// Look-ahead distance Δ (m).
    #[serde(default = "default_lookahead")]
    pub lookahead_m: f64,
    /// Acceptance radius R_a: the next leg starts this far before a waypoint (m).
    #[serde(default = "default_acceptance")]
    pub acceptance_radius_m: f64,
    /// ILOS integral gain κ.
    #[serde(default = "default_kappa")]
    pub ilos_kappa: f64,
    /// ALOS adaptation gain γ (1/s).
    #[serde(default = "default_gamma")]
    pub alos_gamma: f64,
    /// ALOS projection bound on the crab-angle estimate β̂ (deg).
    #[serde(default = "default_max_crab")]
    pub alos_max_crab_deg: f64,
    /// 3-D ALOS: the vertical look-ahead Δ_v (m).
    #[serde(default = "default_lookahead")]
    pub vertical_lookahead_m: f64,
    /// 3-D ALOS: the adaptation gain γ_v of the pitch offset α̂ (1/s).
    #[serde(default = "default_gamma")]
    pub alos_pitch_gamma: f64,
    /// 3-D ALOS: the projection bound on α̂ (deg).
    #[serde(default = "default_max_pitch_offset")]
    pub alos_max_pitch_offset_deg: f64,
}

fn default_law() -> Law {
    Law::Alos
}
fn default_lookahead() -> f64 {
    10.0
}
fn default_acceptance() -> f64 {
    5.0
}
fn default_kappa() -> f64 {
    0.5
}
fn default_gamma() -> f64 {
    0.006
}
fn default_max_crab() -> f64 {
    30.0
}
fn default_max_pitch_offset() -> f64 {
    10.0
}

impl Default for Guidance {
    fn default() -> Self {
        Self {
            law: default_law(),
            lookahead_m: default_lookahead(),
            acceptance_radius_m: default_acceptance(),
            ilos_kappa: default_kappa(),
            alos_gamma: default_gamma(),
            alos_max_crab_deg: default_max_crab(),
            vertical_lookahead_m: default_lookahead(),
            alos_pitch_gamma: default_gamma(),
            alos_max_pitch_offset_deg: default_max_pitch_offset(),
        }
    }
}

/// Where the vehicle is relative to a leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegErrors {
    /// The path angle π_h (rad).
    pub path_rad: f64,
    /// Along-track distance from the leg's start x_e (m).
    pub along_m: f64,
    /// Cross-track error y_e (m, positive to starboard of the path).
    pub cross_m: f64,
    /// The along-track distance left to the leg's end, d_k − x_e (m).
    pub remaining_m: f64,
}

/// The errors of the point (`x_m`, `y_m`) on the leg from `from` to `to` (§2).
pub fn leg_errors(from: &Waypoint, to: &Waypoint, x_m: f64, y_m: f64) -> LegErrors {
    let (dx, dy) = (to.x_m - from.x_m, to.y_m - from.y_m);
    let path_rad = dy.atan2(dx);
    let (s, c) = path_rad.sin_cos();
    let (px, py) = (x_m - from.x_m, y_m - from.y_m);
    let along_m = px * c + py * s;
    LegErrors {
        path_rad,
        along_m,
        cross_m: -px * s + py * c,
        remaining_m: dx.hypot(dy) - along_m,
    }
}

/// Where the vehicle is relative to a leg in the vertical plane (3-D ALOS).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalErrors {
    /// The vertical path angle π_v (rad, positive climbing).
    pub path_rad: f64,
    /// The path's depth at the vehicle's along-track position (m; the ends' depths beyond the leg).
    pub path_depth_m: f64,
    /// The depth error z_e (m, positive below the path), normal to the path.
    pub depth_error_m: f64,
}

/// The vertical errors of the point (`x_m`, `y_m`, `depth_m`) on the leg from `from` to `to`; `None` unless both
/// have a depth.
pub fn vertical_errors(from: &Waypoint, to: &Waypoint, x_m: f64, y_m: f64, depth_m: f64) -> Option<VerticalErrors> {
    let (z0, z1) = (from.depth_m?, to.depth_m?);
    let length = (to.x_m - from.x_m).hypot(to.y_m - from.y_m);
    let along = leg_errors(from, to, x_m, y_m).along_m;
    let path_rad = (-(z1 - z0)).atan2(length);
    let path_depth_m = z0 + (z1 - z0) * (along / length).clamp(0.0, 1.0);
    Some(VerticalErrors {
        path_rad,
        path_depth_m,
        depth_error_m: (depth_m - path_depth_m) * path_rad.cos(),
    })
}

/// The leg of each point of a track, in order: the engine's switching rule replayed (a leg ends when the
/// along-track distance left falls to the acceptance radius; the last leg never ends).
pub fn leg_of_each(
    waypoints: &[Waypoint],
    guidance: &Guidance,
    points: impl Iterator<Item = (f64, f64)>,
) -> Vec<usize> {
    let last = waypoints.len().saturating_sub(2);
    let mut leg = 0;
    points
        .map(|(x, y)| {
            while leg < last
                && leg_errors(&waypoints[leg], &waypoints[leg + 1], x, y).remaining_m - guidance.acceptance_radius_m
                    <= 0.0
            {
                leg += 1;
            }
            leg
        })
        .collect()
}

/// The propeller's thrust fraction on each leg (from waypoint k to k + 1): (u_k+1/u_c)² for the cruise speed
/// u_k+1 the leg's end waypoint asks for, carried on from the leg before where it names none (1 at first: the
/// vehicle file's cruise speed `cruise_speed_m_s` = u_c).
pub fn leg_thrust_fractions(waypoints: &[Waypoint], cruise_speed_m_s: f64) -> Vec<f64> {
    let mut fraction = 1.0;
    waypoints
        .iter()
        .skip(1)
        .map(|w| {
            if let Some(u) = w.speed_m_s {
                fraction = (u / cruise_speed_m_s).powi(2);
            }
            fraction
        })
        .collect()
}

impl Guidance {
    /// The heading setpoint ψ_d (rad) of the law on a leg with errors `e`, and the rate of its integrator state
    /// (`integral`: ILOS's y_int in m, ALOS's β̂ in rad; unused by LOS).
    pub fn heading_setpoint(&self, e: &LegErrors, integral: f64) -> (f64, f64) {
        let delta = self.lookahead_m;
        let y = e.cross_m;
        match self.law {
            Law::Los => (e.path_rad - (y / delta).atan(), 0.0),
            Law::Ilos => {
                let shifted = y + self.ilos_kappa * integral;
                let rate = delta * y / (delta * delta + shifted * shifted);
                (e.path_rad - (shifted / delta).atan(), rate)
            }
            Law::Alos => {
                let bound = self.alos_max_crab_deg.to_radians();
                let mut rate = self.alos_gamma * delta * y / (delta * delta + y * y).sqrt();
                // Projection: the estimate stays within ±bound.
                if (integral >= bound && rate > 0.0) || (integral <= -bound && rate < 0.0) {
                    rate = 0.0;
                }
                (e.path_rad - integral.clamp(-bound, bound) - (y / delta).atan(), rate)
            }
        }
    }

    /// Whether a 6-DOF mission on `waypoints` is steered in depth by 3-D ALOS (the law `alos`, every waypoint with
    /// a depth).
    pub fn steers_depth(&self, waypoints: &[Waypoint]) -> bool {
        self.law == Law::Alos && waypoints.iter().all(|w| w.depth_m.is_some())
    }

    /// The pitch setpoint θ_d (rad, before the pitch command's limit) of 3-D ALOS and the rate of its offset α̂
    /// (`offset`, rad).
    pub fn pitch_setpoint(&self, e: &VerticalErrors, offset: f64) -> (f64, f64) {
        let delta = self.vertical_lookahead_m;
        let z = e.depth_error_m;
        let bound = self.alos_max_pitch_offset_deg.to_radians();
        let mut rate = self.alos_pitch_gamma * delta * z / (delta * delta + z * z).sqrt();
        if (offset >= bound && rate > 0.0) || (offset <= -bound && rate < 0.0) {
            rate = 0.0;
        }
        (e.path_rad + offset.clamp(-bound, bound) + (z / delta).atan(), rate)
    }

    /// Checks the gains and the legs against the acceptance radius, naming the field.
    pub fn validate(&self, waypoints: &[Waypoint]) -> Result<(), ProgramError> {
        let bad = |field: &str, reason: String| ProgramError {
            field: field.into(),
            reason,
        };
        let positive = |field: &str, v: f64, max: f64| -> Result<(), ProgramError> {
            if !(v.is_finite() && v > 0.0 && v <= max) {
                return Err(bad(field, format!("{}: allowed (0, {max}]", exact_number(v))));
            }
            Ok(())
        };
        for (field, delta) in [
            ("guidance.lookahead_m", self.lookahead_m),
            ("guidance.vertical_lookahead_m", self.vertical_lookahead_m),
        ] {
            if !(delta.is_finite() && (MIN_LOOKAHEAD_M..=1000.0).contains(&delta)) {
                return Err(bad(
                    field,
                    format!(
                        "{}: allowed [{MIN_LOOKAHEAD_M}, 1000] m (a look-ahead shorter than about the vehicle's length \
                         steers it in circles about the path)",
                        exact_number(delta)
                    ),
                ));
            }
        }
        positive("guidance.acceptance_radius_m", self.acceptance_radius_m, 1000.0)?;
        positive("guidance.ilos_kappa", self.ilos_kappa, 100.0)?;
        positive("guidance.alos_gamma", self.alos_gamma, 10.0)?;
        positive("guidance.alos_max_crab_deg", self.alos_max_crab_deg, 90.0)?;
        positive("guidance.alos_pitch_gamma", self.alos_pitch_gamma, 10.0)?;
        positive(
            "guidance.alos_max_pitch_offset_deg",
            self.alos_max_pitch_offset_deg,
            45.0,
        )?;
        if waypoints.len() < 2 {
            return Err(bad(
                "waypoint",
                format!("{} given: a mission needs at least two waypoints", waypoints.len()),
            ));
        }
        for (i, w) in waypoints.iter().enumerate() {
            for (name, v) in [("x_m", w.x_m), ("y_m", w.y_m)] {
                if !(v.is_finite() && v.abs() <= 1e6) {
                    return Err(bad(
                        &format!("waypoint[{i}].{name}"),
                        format!("{}: allowed [-1e6, 1e6] m", exact_number(v)),
                    ));
                }
            }
            if let Some(d) = w.depth_m {
                if !(d.is_finite() && d > 0.0 && d <= 11_000.0) {
                    return Err(bad(
                        &format!("waypoint[{i}].depth_m"),
                        format!("{d}: allowed (0, 11000] m (below the surface)"),
                    ));
                }
            }
            if let Some(u) = w.speed_m_s {
                let (lo, hi) = WAYPOINT_SPEED_RANGE_M_S;
                if !(u.is_finite() && (lo..=hi).contains(&u)) {
                    return Err(bad(
                        &format!("waypoint[{i}].speed_m_s"),
                        format!("{u}: allowed [{lo}, {hi}] m/s"),
                    ));
                }
            }
        }
        for (i, pair) in waypoints.windows(2).enumerate() {
            let length = (pair[1].x_m - pair[0].x_m).hypot(pair[1].y_m - pair[0].y_m);
            if length <= self.acceptance_radius_m {
                return Err(bad(
                    &format!("waypoint[{}]", i + 1),
                    format!(
                        "{length:.3} m from the one before: a leg must be longer than guidance.acceptance_radius_m ({} m)",
                        self.acceptance_radius_m
                    ),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wp(x_m: f64, y_m: f64) -> Waypoint {
        Waypoint {
            x_m,
            y_m,
            depth_m: None,
            speed_m_s: None,
        }
    }

    #[test]
    fn the_errors_of_a_leg_are_along_and_across_its_path() {
        // A leg toward the east: π_h = 90°; a point 3 m south of it and 4 m along is 3 m to starboard.
        let e = leg_errors(&wp(0.0, 0.0), &wp(0.0, 100.0), -3.0, 4.0);
        assert!((e.path_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((e.along_m - 4.0).abs() < 1e-12 && (e.cross_m - 3.0).abs() < 1e-12);
        assert!((e.remaining_m - 96.0).abs() < 1e-12);
    }

    #[test]
    fn each_law_steers_back_toward_the_path() {
        let e = leg_errors(&wp(0.0, 0.0), &wp(100.0, 0.0), 10.0, 5.0);
        for law in [Law::Los, Law::Ilos, Law::Alos] {
            let g = Guidance {
                law,
                ..Default::default()
            };
            let (psi, rate) = g.heading_setpoint(&e, 0.0);
            assert!(psi < 0.0, "{law:?}: 5 m to starboard steers to port: {psi}");
            if law != Law::Los {
                assert!(rate > 0.0, "{law:?}: the integral grows with a starboard error");
            }
        }
        // ALOS's projection holds the estimate at its bound.
        let g = Guidance::default();
        let bound = g.alos_max_crab_deg.to_radians();
        assert_eq!(g.heading_setpoint(&e, bound).1, 0.0);
    }

    #[test]
    fn bad_missions_are_named_by_their_field() {
        let g = Guidance::default();
        assert_eq!(g.validate(&[wp(0.0, 0.0)]).unwrap_err().field, "waypoint");
        assert_eq!(
            g.validate(&[wp(0.0, 0.0), wp(3.0, 0.0)]).unwrap_err().field,
            "waypoint[1]"
        );
        let bad = Guidance {
            lookahead_m: 0.0,
            ..Default::default()
        };
        assert_eq!(
            bad.validate(&[wp(0.0, 0.0), wp(50.0, 0.0)]).unwrap_err().field,
            "guidance.lookahead_m"
        );
        let above = [
            wp(0.0, 0.0),
            Waypoint {
                depth_m: Some(-1.0),
                ..wp(50.0, 0.0)
            },
        ];
        assert_eq!(g.validate(&above).unwrap_err().field, "waypoint[1].depth_m");
        for speed in [0.1, 3.0, f64::NAN] {
            let fast = [
                wp(0.0, 0.0),
                Waypoint {
                    speed_m_s: Some(speed),
                    ..wp(50.0, 0.0)
                },
            ];
            assert_eq!(g.validate(&fast).unwrap_err().field, "waypoint[1].speed_m_s", "{speed}");
        }
    }

    #[test]
    fn a_legs_thrust_follows_its_end_waypoints_speed_and_carries_on() {
        let at = |speed_m_s: Option<f64>| Waypoint {
            speed_m_s,
            ..wp(0.0, 0.0)
        };
        let w = [at(Some(2.0)), at(None), at(Some(1.0)), at(None), at(Some(2.0))];
        // The first waypoint's speed is no leg's: the vehicle starts at the file's cruise speed (2 m/s here).
        assert_eq!(leg_thrust_fractions(&w, 2.0), vec![1.0, 0.25, 0.25, 1.0]);
    }
}
