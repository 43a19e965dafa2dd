//! What every force family takes and gives: the body's motion (velocities and attitude) and a body-frame wrench.

use nalgebra::{Vector3, Vector6};

use crate::model::conventions::AttitudeTrig;

/// A body-frame force and moment (X, Y, Z in N; K, M, N in N·m).
pub type Wrench = Vector6<f64>;

/// The motion the forces depend on: body velocities and attitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// Linear body velocity (u, v, w) (m/s).
    pub velocity_m_s: Vector3<f64>,
    /// Angular body rate (p, q, r) (rad/s).
    pub rate_rad_s: Vector3<f64>,
    /// Sines and cosines of the attitude (φ, θ, ψ).
    pub attitude: AttitudeTrig,
}

/// Builds a wrench from its six components (N, N·m).
pub fn wrench(x: f64, y: f64, z: f64, k: f64, m: f64, n: f64) -> Wrench {
    Wrench::new(x, y, z, k, m, n)
}
