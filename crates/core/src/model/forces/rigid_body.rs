//! Rigid-body Coriolis and centripetal ("gyroscopic") terms (thesis eq. 14–18, equations note §4 and §12).

use super::kinematics::{Kinematics, Wrench};
use crate::model::coefficients::Coefficients;

/// −[m(ν₂×ν₁ + ν₂×(ν₂×r_G)); ν₂×(I·ν₂) + m·r_G×(ν₂×ν₁)] (N, N·m): the velocity terms of the Newton–Euler
/// equations about the origin with the CG at r_G. With r_G = (0, 0, z_G) it is the note's §12 G vector,
/// e.g. X = −m(wq − vr + z_G·pr), Y = −m(ur − wp + z_G·qr), N = (Ixx − Iyy)·pq.
pub fn gyroscopic(c: &Coefficients, k: &Kinematics) -> Wrench {
    let m = c.mass_kg;
    let (v1, v2, rg) = (k.velocity_m_s, k.rate_rad_s, c.center_of_gravity_m);
    let inertia_times_rate = c.inertia_kg_m2.component_mul(&v2);
    let transport = v2.cross(&v1);
    let force = -m * (transport + v2.cross(&v2.cross(&rg)));
    let moment = -(v2.cross(&inertia_times_rate) + m * rg.cross(&transport));
    Wrench::new(force.x, force.y, force.z, moment.x, moment.y, moment.z)
}
