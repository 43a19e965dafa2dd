//! Axial drag, cross-flow drag integrated along the hull with the local velocity, and roll drag
//! (thesis eq. 33–40, equations note §6).

use super::kinematics::{wrench, Kinematics, Wrench};
use crate::model::coefficients::{Coefficients, CrossflowStrip};

/// Axial hull drag X = Xuu·u|u| (N), eq. 33–34.
pub fn axial(c: &Coefficients, k: &Kinematics) -> Wrench {
    let u = k.velocity_m_s.x;
    wrench(c.xuu * u * u.abs(), 0.0, 0.0, 0.0, 0.0, 0.0)
}

/// (∫ s|s| dx, ∫ x·s|s| dx) over [a, b] for the linear flow s(x) = s0 + slope·x (m³/s², m⁴/s²). On each side of
/// the zero of s the integrands are polynomials of degree 2 and 3, so two Gauss points per side are exact.
pub fn signed_square_integrals(a: f64, b: f64, s0: f64, slope: f64) -> (f64, f64) {
    let zero = if slope != 0.0 { -s0 / slope } else { f64::NAN };
    let cuts = if zero > a && zero < b { [a, zero, b] } else { [a, b, b] };
    let offset = 1.0 / 3f64.sqrt();
    let (mut g1, mut g2) = (0.0, 0.0);
    for piece in cuts.windows(2) {
        let (half, mid) = (0.5 * (piece[1] - piece[0]), 0.5 * (piece[1] + piece[0]));
        for x in [mid - half * offset, mid + half * offset] {
            let s = s0 + slope * x;
            let f = s * s.abs() * half;
            g1 += f;
            g2 += x * f;
        }
    }
    (g1, g2)
}

/// Cross-flow drag (N, N·m), eq. 35–40: the hull strips with v_a = v + x·r, w_a = w − x·q,
/// Y = −Σ½ρCdc·2R·v_a|v_a|·dx, Z likewise, N = ∫x·dY, M = −∫x·dZ; the rudder pair (2S·Cdf at x_r, sway),
/// the stern-plane pair (2S·Cdf at x_s, heave), each erected fin (S·Cdf at its x, sway; its height gives K) and the
/// roll drag K = Kpp·p|p|.
pub fn crossflow(c: &Coefficients, k: &Kinematics) -> Wrench {
    let (v, w) = (k.velocity_m_s.y, k.velocity_m_s.z);
    let (p, q, r) = (k.rate_rad_s.x, k.rate_rad_s.y, k.rate_rad_s.z);
    // Four independent partial sums per load (lanes), so the strips do not wait on one addition chain.
    let mut lanes = [[0.0f64; 4]; 4];
    let mut add_strip = |lane: usize, strip: &CrossflowStrip| {
        let va = v + strip.x_m * r;
        let wa = w - strip.x_m * q;
        let dy = -strip.drag_factor_kg_m * va * va.abs();
        let dz = -strip.drag_factor_kg_m * wa * wa.abs();
        lanes[0][lane] += dy;
        lanes[1][lane] += dz;
        lanes[2][lane] += strip.x_m * dy;
        lanes[3][lane] -= strip.x_m * dz;
    };
    let chunks = c.crossflow_strips.chunks_exact(4);
    let rest = chunks.remainder();
    for chunk in chunks {
        for (lane, strip) in chunk.iter().enumerate() {
            add_strip(lane, strip);
        }
    }
    for strip in rest {
        add_strip(0, strip);
    }
    let total = |l: [f64; 4]| (l[0] + l[1]) + (l[2] + l[3]);
    let (mut y, mut z, mut n, mut m) = (total(lanes[0]), total(lanes[1]), total(lanes[2]), total(lanes[3]));
    let mid = &c.midbody;
    let (sway, sway_moment) = signed_square_integrals(mid.aft_x_m, mid.fwd_x_m, v, r);
    let (heave, heave_moment) = signed_square_integrals(mid.aft_x_m, mid.fwd_x_m, w, -q);
    y -= mid.drag_factor_kg_m2 * sway;
    n -= mid.drag_factor_kg_m2 * sway_moment;
    z -= mid.drag_factor_kg_m2 * heave;
    m += mid.drag_factor_kg_m2 * heave_moment;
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
    for fin in c.dorsal.iter().chain(&c.ventral) {
        let xd = fin.surface.x_m;
        let vd = v + xd * r;
        let dy = -half_rho * fin.crossflow_cd * fin.surface.area_m2 * vd * vd.abs();
        y += dy;
        n += xd * dy;
        roll -= fin.z_m * dy;
    }
    wrench(0.0, y, z, roll, m, n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::quadrature::integrate;

    #[test]
    fn exact_midbody_integrals_match_fine_quadrature_across_the_flow_zero() {
        for (s0, slope) in [(0.05, 0.4), (-0.14, 0.38), (0.3, 0.0), (0.0, -0.2), (1e-9, 1e-12)] {
            let (g1, g2) = signed_square_integrals(-0.218, 0.437, s0, slope);
            let zero = if slope != 0.0 { -s0 / slope } else { 10.0 };
            let f = |x: f64| (s0 + slope * x) * (s0 + slope * x).abs();
            let e1 = integrate(-0.218, 0.437, &[zero], f);
            let e2 = integrate(-0.218, 0.437, &[zero], |x| x * f(x));
            assert!((g1 - e1).abs() < 1e-14 + 1e-12 * e1.abs(), "{s0} {slope}: {g1} vs {e1}");
            assert!((g2 - e2).abs() < 1e-14 + 1e-12 * e2.abs(), "{s0} {slope}: {g2} vs {e2}");
        }
    }
}
