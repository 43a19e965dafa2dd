//! The sign conventions of dorsal, written down once (equations note §1, §3 and §9).
//!
//! * **Earth frame** (NED-like): x north / forward of the start, y east / starboard, z down.
//! * **Body frame** (SNAME): origin at the centre of buoyancy, x forward along the axis, y starboard, z down.
//!   The centre of gravity lies at `r_G = (0, 0, z_G)` below it.
//! * **Euler angles** φ, θ, ψ (roll, pitch, yaw), ZYX order: ψ > 0 is nose to starboard, θ > 0 nose up,
//!   φ > 0 starboard side down.
//! * **Body rates** p, q, r about x, y, z: r > 0 turns the nose to starboard.
//! * **Rudder angle** δr > 0 turns the rudders' trailing edges to starboard: at zero inflow the rudder pair pushes
//!   the tail to port (Y < 0 at x < 0), so N > 0 and the vehicle turns to **starboard** (Trakht eq. 56–57, 66–68;
//!   Fossen's sense; Prestero's δr has the opposite sign, so his Yuudr/Nuudr are never added).
//!   The effective angle of attack is α = β + δ with the inflow angle β = atan2(V_f, u).
//! * **Stern-plane angle** δs > 0 turns the trailing edges down: the planes push the tail up (Z < 0) and pitch the nose
//!   down (M < 0), as in Fossen. The force follows first principles (flag 9 of the equations note).
//! * **Dorsal-fin angle** δd > 0 turns the fin's trailing edge the way δr > 0 turns the rudder's: at zero inflow it
//!   pushes its station to port. A fin forward of the origin with δd < 0 (counter-rotated to δr > 0) helps the
//!   starboard turn.
//! * Units are SI inside; degrees appear only at the edges (vehicle-file fields and CLI flags named `_deg`).

use nalgebra::{Matrix3, Vector3};

/// Sines and cosines of the Euler angles, computed once per evaluation and shared by R1, R2 and the hydrostatics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeTrig {
    /// sin φ, cos φ.
    pub roll: (f64, f64),
    /// sin θ, cos θ.
    pub pitch: (f64, f64),
    /// sin ψ, cos ψ.
    pub yaw: (f64, f64),
}

impl AttitudeTrig {
    /// The trigonometry of (φ, θ, ψ) in rad.
    pub fn new(roll_rad: f64, pitch_rad: f64, yaw_rad: f64) -> Self {
        Self {
            roll: roll_rad.sin_cos(),
            pitch: pitch_rad.sin_cos(),
            yaw: yaw_rad.sin_cos(),
        }
    }

    /// Body-to-earth rotation R1(φ, θ, ψ) (thesis eq. T8, equations note §3): `world_from_body`.
    pub fn world_from_body(&self) -> Matrix3<f64> {
        let ((sp, cp), (st, ct), (ss, cs)) = (self.roll, self.pitch, self.yaw);
        Matrix3::new(
            cs * ct,
            -ss * cp + cs * st * sp,
            ss * sp + cs * cp * st,
            ss * ct,
            cs * cp + sp * st * ss,
            -cs * sp + st * ss * cp,
            -st,
            ct * sp,
            ct * cp,
        )
    }

    /// Body rates to Euler-angle rates R2(φ, θ) (thesis eq. T10, equations note §3); singular at θ = ±90°.
    pub fn euler_rates_from_body_rates(&self, rates: Vector3<f64>) -> Vector3<f64> {
        let ((sp, cp), (st, ct)) = (self.roll, self.pitch);
        let tt = st / ct;
        Vector3::new(
            rates.x + sp * tt * rates.y + cp * tt * rates.z,
            cp * rates.y - sp * rates.z,
            (sp * rates.y + cp * rates.z) / ct,
        )
    }
}

/// Converts degrees (the unit of vehicle files and flags) to radians (the unit of the model).
pub fn rad_from_deg(deg: f64) -> f64 {
    deg.to_radians()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positive_yaw_points_the_nose_to_starboard() {
        let nose = AttitudeTrig::new(0.0, 0.0, 30f64.to_radians()).world_from_body() * Vector3::x();
        assert!(nose.y > 0.0 && nose.x > 0.0);
    }

    #[test]
    fn positive_pitch_raises_the_nose() {
        let nose = AttitudeTrig::new(0.0, 10f64.to_radians(), 0.0).world_from_body() * Vector3::x();
        assert!(nose.z < 0.0, "z is down, so a raised nose has z < 0");
    }

    #[test]
    fn positive_roll_puts_the_starboard_side_down() {
        let starboard = AttitudeTrig::new(10f64.to_radians(), 0.0, 0.0).world_from_body() * Vector3::y();
        assert!(starboard.z > 0.0);
    }

    #[test]
    fn rotation_is_orthonormal() {
        let r = AttitudeTrig::new(0.3, -0.2, 1.1).world_from_body();
        assert!((r * r.transpose() - Matrix3::identity()).norm() < 1e-14);
        assert!((r.determinant() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn level_yaw_rate_is_heading_rate() {
        let rates = AttitudeTrig::new(0.0, 0.0, 0.0).euler_rates_from_body_rates(Vector3::new(0.0, 0.0, 0.2));
        assert_eq!(rates, Vector3::new(0.0, 0.0, 0.2));
    }
}
