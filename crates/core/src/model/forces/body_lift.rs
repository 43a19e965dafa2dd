//! Hoerner body lift and its moment (thesis eq. 41–52, equations note §7).

use super::kinematics::{wrench, Kinematics, Wrench};
use crate::model::coefficients::Coefficients;

/// Body lift Y = Yuv_b·uv, Z = Zuw_b·uw at the centre of pressure x_cp: N = x_cp·Y, M = −x_cp·Z (N, N·m).
pub fn hoerner(c: &Coefficients, k: &Kinematics) -> Wrench {
    let (u, v, w) = (k.velocity_m_s.x, k.velocity_m_s.y, k.velocity_m_s.z);
    let y = c.yuv_body * u * v;
    let z = c.zuw_body * u * w;
    wrench(0.0, y, z, 0.0, -c.x_cp_m * z, c.x_cp_m * y)
}
