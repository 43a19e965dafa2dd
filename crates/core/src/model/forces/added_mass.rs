//! Added-mass Coriolis and Munk terms (thesis eq. 32 and Table 4, equations note §5.3).

use super::kinematics::{wrench, Kinematics, Wrench};
use crate::model::coefficients::Coefficients;

/// The velocity-dependent added-mass forces (N, N·m), with the accelerations in the mass matrix:
/// X = −Yv̇·vr − Yṙ·r² + Zẇ·wq + Zq̇·q²; Y = Xu̇·ur − Zẇ·wp − Zq̇·pq; Z = −Xu̇·uq + Yv̇·vp + Yṙ·rp; K = 0;
/// M = Muw_a·uw − Zq̇·uq − Yṙ·vp + (Kṗ − Nṙ)·rp; N = Nuv_a·uv + Yṙ·ur + Zq̇·wp − (Kṗ − Mq̇)·pq.
/// The Munk moments Muw_a and Nuv_a, and the other convective terms (Yv̇, Zẇ, Yṙ, Zq̇ here), use the added mass
/// the model options choose (flag 5); Xu̇, Kṗ, Mq̇ and Nṙ are the mass matrix's.
pub fn coriolis_and_munk(c: &Coefficients, k: &Kinematics) -> Wrench {
    let (a, cv) = (&c.added_mass, &c.convective);
    let (u, v, w) = (k.velocity_m_s.x, k.velocity_m_s.y, k.velocity_m_s.z);
    let (p, q, r) = (k.rate_rad_s.x, k.rate_rad_s.y, k.rate_rad_s.z);
    wrench(
        -cv.y_vdot * v * r - cv.y_rdot * r * r + cv.z_wdot * w * q + cv.z_qdot * q * q,
        a.x_udot * u * r - cv.z_wdot * w * p - cv.z_qdot * p * q,
        -a.x_udot * u * q + cv.y_vdot * v * p + cv.y_rdot * r * p,
        0.0,
        c.muw_munk * u * w - cv.z_qdot * u * q - cv.y_rdot * v * p + (a.k_pdot - a.n_rdot) * r * p,
        c.nuv_munk * u * v + cv.y_rdot * u * r + cv.z_qdot * w * p - (a.k_pdot - a.m_qdot) * p * q,
    )
}
