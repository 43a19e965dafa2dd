//! What every force family takes and gives: the body's motion (velocities and attitude) and a body-frame wrench.

use nalgebra::{Vector3, Vector6};

/// A body-frame force and moment (X, Y, Z in N; K, M, N in N·m).
pub type Wrench = Vector6<f64>;

/// The motion the forces depend on: body velocities and the tilt (roll and pitch). No force depends on the
/// heading ψ, so its sine and cosine are not taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// Linear body velocity (u, v, w) (m/s).
    pub velocity_m_s: Vector3<f64>,
    /// Angular body rate (p, q, r) (rad/s).
    pub rate_rad_s: Vector3<f64>,
    /// sin φ, cos φ.
    pub roll: (f64, f64),
    /// sin θ, cos θ.
    pub pitch: (f64, f64),
}

/// Builds a wrench from its six components (N, N·m).
pub fn wrench(x: f64, y: f64, z: f64, k: f64, m: f64, n: f64) -> Wrench {
    Wrench::new(x, y, z, k, m, n)
}
