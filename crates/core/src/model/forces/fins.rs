//! Lift and drag of the rudder pair, the stern-plane pair and the dorsal fin from their effective angle of
//! attack (thesis eq. 53–73, equations note §8–9; the dorsal and ventral fins as §15 reads chapter 5).

use super::kinematics::{wrench, Kinematics, Wrench};
use crate::model::coefficients::{Coefficients, FinSurface};
use crate::model::fin::LiftingSurface;
use crate::model::vehicle::FinInflowSpeed;

/// A fin's force in its own plane: the axial part X and the cross part F (along +y for a vertical fin, +z for a
/// horizontal one), both in N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InPlaneForce {
    /// Axial force X (N).
    pub axial_n: f64,
    /// Cross force along the fin's normal axis (N).
    pub cross_n: f64,
}

/// Lift and drag of a fin of total area `area_m2` meeting the inflow (u, V) at deflection δ (eq. 56–68):
/// β = atan2(V, u), α = β + δ, CL = CLα·sin α, L = ½ρ·A·Ve²·CL, D = ½ρ·A·Ve²·(CD0 + CL²/(π·AR)),
/// X = L·sin β − D·cos β, F = −L·cos β − D·sin β. Ve² = u² + V² (or u² with the `surge` reading, flag 8).
pub fn in_plane(
    c: &Coefficients,
    surface: &LiftingSurface,
    area_m2: f64,
    u: f64,
    cross_velocity: f64,
    deflection_rad: f64,
) -> InPlaneForce {
    let speed_sq = u * u + cross_velocity * cross_velocity;
    if speed_sq == 0.0 {
        return InPlaneForce {
            axial_n: 0.0,
            cross_n: 0.0,
        };
    }
    let effective_speed_sq = match c.fin_inflow_speed {
        FinInflowSpeed::Total => speed_sq,
        FinInflowSpeed::Surge => u * u,
    };
    let speed = speed_sq.sqrt();
    let (sin_beta, cos_beta) = (cross_velocity / speed, u / speed);
    // sin α = sin(β + δ) without the atan2: β = atan2(V, u) has sin β = V/U, cos β = u/U.
    let (sin_delta, cos_delta) = deflection_rad.sin_cos();
    let cl = surface.lift_slope_per_rad * (sin_beta * cos_delta + cos_beta * sin_delta);
    let dynamic = 0.5 * c.density_kg_m3 * area_m2 * effective_speed_sq;
    let lift = dynamic * cl;
    let drag = dynamic * surface.drag_coefficient(cl);
    InPlaneForce {
        axial_n: lift * sin_beta - drag * cos_beta,
        cross_n: -lift * cos_beta - drag * sin_beta,
    }
}

/// The rudder pair (upper and lower fin, area 2S) at x_r with V_f = v + r·x_r (eq. 54–68): X, Y and N = x_r·Y.
pub fn rudder_pair(c: &Coefficients, k: &Kinematics, rudder_rad: f64) -> Wrench {
    let s = &c.rudder;
    let (u, v, r) = (k.velocity_m_s.x, k.velocity_m_s.y, k.rate_rad_s.z);
    let f = in_plane(c, s, 2.0 * s.area_m2, u, v + r * s.x_m, rudder_rad);
    wrench(f.axial_n, f.cross_n, 0.0, 0.0, 0.0, s.x_m * f.cross_n)
}

/// The stern-plane pair (area 2S) at x_s with W_f = w − q·x_s (eq. 69–73): X, Z and M = −x_s·Z. The drag's
/// z-part follows first principles (flag 9).
pub fn stern_plane_pair(c: &Coefficients, k: &Kinematics, stern_plane_rad: f64) -> Wrench {
    let s = &c.stern_plane;
    let (u, w, q) = (k.velocity_m_s.x, k.velocity_m_s.z, k.rate_rad_s.y);
    let f = in_plane(c, s, 2.0 * s.area_m2, u, w - q * s.x_m, stern_plane_rad);
    wrench(f.axial_n, 0.0, f.cross_n, 0.0, -s.x_m * f.cross_n, 0.0)
}

/// One erected fin (area S) at its centre of pressure x_f, z_f with V = v + r·x_f and α = β + δ (ch. 5, flag 11):
/// X, Y, N = x_f·Y and the roll moment K = −z_f·Y (a fin above the axis, z_f < 0, rolls the vehicle one way, one
/// below it the other).
fn erected_fin(c: &Coefficients, k: &Kinematics, fin: &FinSurface, angle_rad: f64) -> Wrench {
    let s = &fin.surface;
    let (u, v, r) = (k.velocity_m_s.x, k.velocity_m_s.y, k.rate_rad_s.z);
    let f = in_plane(c, s, s.area_m2, u, v + r * s.x_m, angle_rad);
    wrench(f.axial_n, f.cross_n, 0.0, -fin.z_m * f.cross_n, 0.0, s.x_m * f.cross_n)
}

/// The dorsal fin at its angle δd: [`erected_fin`]; zero when retracted.
pub fn dorsal(c: &Coefficients, k: &Kinematics, dorsal_rad: f64) -> Wrench {
    c.dorsal
        .as_ref()
        .map_or_else(Wrench::zeros, |fin| erected_fin(c, k, fin, dorsal_rad))
}

/// The ventral (anal) fin below the hull: [`erected_fin`] at the dorsal fin's angle δd when linked, at its own
/// vehicle-file angle otherwise; zero when absent or retracted.
pub fn ventral(c: &Coefficients, k: &Kinematics, dorsal_rad: f64) -> Wrench {
    c.ventral.as_ref().map_or_else(Wrench::zeros, |fin| {
        let angle = if fin.linked { dorsal_rad } else { fin.angle_rad };
        erected_fin(c, k, fin, angle)
    })
}
