//! Axial drag, cross-flow drag integrated along the hull with the local velocity, and roll drag
//! (thesis eq. 33–40, equations note §6).

use super::{wrench, Kinematics, Wrench};
use crate::model::coefficients::Coefficients;

/// Axial hull drag X = Xuu·u|u| (N), eq. 33–34.
pub fn axial(c: &Coefficients, k: &Kinematics) -> Wrench {
    let u = k.velocity_m_s.x;
    wrench(c.xuu * u * u.abs(), 0.0, 0.0, 0.0, 0.0, 0.0)
}

/// Cross-flow drag (N, N·m), eq. 35–40: the hull strips with v_a = v + x·r, w_a = w − x·q,
/// Y = −Σ½ρCdc·2R·v_a|v_a|·dx, Z likewise, N = ∫x·dY, M = −∫x·dZ; the rudder pair (2S·Cdf at x_r, sway),
/// the stern-plane pair (2S·Cdf at x_s, heave), the dorsal fin (S·Cdf at x_d, sway; its height gives K) and the
/// roll drag K = Kpp·p|p|.
pub fn crossflow(c: &Coefficients, k: &Kinematics) -> Wrench {
    let (v, w) = (k.velocity_m_s.y, k.velocity_m_s.z);
    let (p, q, r) = (k.rate_rad_s.x, k.rate_rad_s.y, k.rate_rad_s.z);
    let (mut y, mut z, mut m, mut n) = (0.0, 0.0, 0.0, 0.0);
    for strip in &c.crossflow_strips {
        let va = v + strip.x_m * r;
        let wa = w - strip.x_m * q;
        let dy = -strip.drag_factor_kg_m * va * va.abs();
        let dz = -strip.drag_factor_kg_m * wa * wa.abs();
        y += dy;
        z += dz;
        n += strip.x_m * dy;
        m -= strip.x_m * dz;
    }
    let half_rho = 0.5 * c.density_kg_m3;
    let xr = c.rudder.x_m;
    let vr = v + xr * r;
    let dy_rudder = -half_rho * c.rudder_crossflow_cd * 2.0 * c.rudder.area_m2 * vr * vr.abs();
    let xs = c.stern_plane.x_m;
    let ws = w - xs * q;
    let dz_stern = -half_rho * c.stern_plane_crossflow_cd * 2.0 * c.stern_plane.area_m2 * ws * ws.abs();
    y += dy_rudder;
    n += xr * dy_rudder;
    z += dz_stern;
    m -= xs * dz_stern;
    let mut roll = c.kpp * p * p.abs();
    if let Some(fin) = &c.dorsal {
        let xd = fin.surface.x_m;
        let vd = v + xd * r;
        let dy = -half_rho * fin.crossflow_cd * fin.surface.area_m2 * vd * vd.abs();
        y += dy;
        n += xd * dy;
        roll -= fin.z_m * dy;
    }
    wrench(0.0, y, z, roll, m, n)
}
