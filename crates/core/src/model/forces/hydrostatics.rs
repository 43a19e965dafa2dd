//! Weight and buoyancy resolved in the body frame (thesis eq. 75–83, equations note §10).

use super::kinematics::{wrench, Kinematics, Wrench};
use crate::model::coefficients::Coefficients;

/// Restoring forces (N, N·m): X = −(W − B)sinθ, Y = (W − B)cosθ·sinφ, Z = (W − B)cosθ·cosφ,
/// K = (y_G·W − y_B·B)cosθcosφ − (z_G·W − z_B·B)cosθ·sinφ, M = −(z_G·W − z_B·B)sinθ − (x_G·W − x_B·B)cosθcosφ,
/// N = (x_G·W − x_B·B)cosθ·sinφ + (y_G·W − y_B·B)sinθ.
pub fn restoring(c: &Coefficients, k: &Kinematics) -> Wrench {
    let (w, b) = (c.weight_n, c.buoyancy_n);
    let (g, bc) = (c.center_of_gravity_m, c.center_of_buoyancy_m);
    let ((sp, cp), (st, ct)) = (k.attitude.roll, k.attitude.pitch);
    let (mx, my, mz) = (g.x * w - bc.x * b, g.y * w - bc.y * b, g.z * w - bc.z * b);
    wrench(
        -(w - b) * st,
        (w - b) * ct * sp,
        (w - b) * ct * cp,
        my * ct * cp - mz * ct * sp,
        -mz * st - mx * ct * cp,
        mx * ct * sp + my * st,
    )
}
