//! Constant thrust and propeller torque (thesis eq. 84–85, equations note §11).

use super::kinematics::{wrench, Wrench};
use crate::model::coefficients::Coefficients;

/// Propulsion (N, N·m): X = f·X_prop, K = f·K_prop, with `thrust_fraction` f of the vehicle file's thrust
/// (1: X_prop = −X_uu·u_c², eq. 84, and K_prop, eq. 85). A propeller at a fixed advance ratio has thrust and torque
/// both ∝ n², so the torque scales with the thrust.
pub fn thrust_and_torque(c: &Coefficients, thrust_fraction: f64) -> Wrench {
    wrench(
        thrust_fraction * c.x_prop_n,
        0.0,
        0.0,
        thrust_fraction * c.k_prop_nm,
        0.0,
        0.0,
    )
}
