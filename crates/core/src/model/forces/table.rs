//! Prestero's (2001) published force model, for the `remus100-prestero2001-table` preset: his table of combined
//! coefficients (parameters note §7) in place of the geometry-derived families, so that the derived and the
//! published models can be compared on one vehicle.
//!
//! His equations (Prestero §3.5–3.6) are linear in his coefficients: cross-flow drag Yvv·v|v| + Yrr·r|r| …, lift
//! terms that combine the body, the fins and the Munk moment (Yuv·uv, Yur·ur, …), added-mass cross terms (Xwq·wq, …)
//! and linear fin forces Yuudr·u²·δr. The rigid body, the hydrostatics, the propulsion and the dorsal fin stay
//! dorsal's; the added masses, Xuu, Kpp, X_prop and K_prop come through the vehicle file's `[coefficients]`.
//!
//! Prestero's δr has the opposite sense to dorsal's (equations note §9): his +δr turns the vehicle to port. So his
//! rudder terms enter with δr_Prestero = −δr. His δs has dorsal's sense.

use super::kinematics::{wrench, Kinematics, Wrench};

pub use crate::model::published::PublishedTable;

/// Added-mass cross terms (N, N·m): X = Xwq·wq + Xqq·q² + Xvr·vr + Xrr·r², Y = Ywp·wp + Ypq·pq,
/// Z = Zvp·vp + Zrp·rp, M = Mvp·vp + Mrp·rp, N = Nwp·wp + Npq·pq (Prestero eq. 3.31–3.36 terms).
pub fn added_mass(t: &PublishedTable, k: &Kinematics) -> Wrench {
    let (_, v, w) = (k.velocity_m_s.x, k.velocity_m_s.y, k.velocity_m_s.z);
    let (p, q, r) = (k.rate_rad_s.x, k.rate_rad_s.y, k.rate_rad_s.z);
    wrench(
        t.Xwq * w * q + t.Xqq * q * q + t.Xvr * v * r + t.Xrr * r * r,
        t.Ywp * w * p + t.Ypq * p * q,
        t.Zvp * v * p + t.Zrp * r * p,
        0.0,
        t.Mvp * v * p + t.Mrp * r * p,
        t.Nwp * w * p + t.Npq * p * q,
    )
}

/// Combined lift (N, N·m): Y = Yuv·uv + Yur·ur, Z = Zuw·uw + Zuq·uq, M = Muw·uw + Muq·uq, N = Nuv·uv + Nur·ur
/// (body lift, fin lift and the Munk moment together, as the table gives them).
pub fn lift(t: &PublishedTable, k: &Kinematics) -> Wrench {
    let (u, v, w) = (k.velocity_m_s.x, k.velocity_m_s.y, k.velocity_m_s.z);
    let (q, r) = (k.rate_rad_s.y, k.rate_rad_s.z);
    wrench(
        0.0,
        t.Yuv * u * v + t.Yur * u * r,
        t.Zuw * u * w + t.Zuq * u * q,
        0.0,
        t.Muw * u * w + t.Muq * u * q,
        t.Nuv * u * v + t.Nur * u * r,
    )
}

/// Cross-flow drag (N, N·m): Y = Yvv·v|v| + Yrr·r|r|, Z = Zww·w|w| + Zqq·q|q|, M = Mww·w|w| + Mqq·q|q|,
/// N = Nvv·v|v| + Nrr·r|r|, and the roll drag K = Kpp·p|p| (`kpp`, from the vehicle's coefficients).
pub fn crossflow(t: &PublishedTable, kpp: f64, k: &Kinematics) -> Wrench {
    let (v, w) = (k.velocity_m_s.y, k.velocity_m_s.z);
    let (p, q, r) = (k.rate_rad_s.x, k.rate_rad_s.y, k.rate_rad_s.z);
    let sq = |x: f64| x * x.abs();
    wrench(
        0.0,
        t.Yvv * sq(v) + t.Yrr * sq(r),
        t.Zww * sq(w) + t.Zqq * sq(q),
        kpp * sq(p),
        t.Mww * sq(w) + t.Mqq * sq(q),
        t.Nvv * sq(v) + t.Nrr * sq(r),
    )
}

/// The rudders (N, N·m): Y = Yuudr·u²·δr_P, N = Nuudr·u²·δr_P with Prestero's δr_P = −δr.
pub fn rudder(t: &PublishedTable, k: &Kinematics, rudder_rad: f64) -> Wrench {
    let u = k.velocity_m_s.x;
    let prestero_rudder = -rudder_rad;
    wrench(
        0.0,
        t.Yuudr * u * u * prestero_rudder,
        0.0,
        0.0,
        0.0,
        t.Nuudr * u * u * prestero_rudder,
    )
}

/// The stern planes (N, N·m): Z = Zuuds·u²·δs, M = Muuds·u²·δs (his δs has dorsal's sense).
pub fn stern_planes(t: &PublishedTable, k: &Kinematics, stern_plane_rad: f64) -> Wrench {
    let u = k.velocity_m_s.x;
    wrench(
        0.0,
        0.0,
        t.Zuuds * u * u * stern_plane_rad,
        0.0,
        t.Muuds * u * u * stern_plane_rad,
        0.0,
    )
}
