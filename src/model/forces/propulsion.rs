//! Constant thrust and propeller torque (thesis eq. 84–85, equations note §11).

use super::{wrench, Wrench};
use crate::model::coefficients::Coefficients;

/// Propulsion (N, N·m): X = X_prop, K = K_prop.
pub fn thrust_and_torque(c: &Coefficients) -> Wrench {
    wrench(c.x_prop_n, 0.0, 0.0, c.k_prop_nm, 0.0, 0.0)
}
