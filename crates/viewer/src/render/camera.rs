//! Orbit and follow cameras in the NED world frame (z down): drag to orbit, wheel to zoom.

use glam::{Mat4, Vec3};

/// How the camera's target moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CameraMode {
    /// The target follows the vehicle.
    Follow,
    /// The target stays where it is; orbit freely.
    Orbit,
}

/// A camera orbiting a target point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitCamera {
    /// Azimuth of the camera around the target, from north towards east (rad).
    pub azimuth_rad: f32,
    /// Elevation above the horizontal plane (rad).
    pub elevation_rad: f32,
    /// Distance from the target (m).
    pub distance_m: f32,
    /// The point looked at (earth frame, m).
    pub target_m: Vec3,
    /// Follow or orbit.
    pub mode: CameraMode,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self {
            azimuth_rad: 200f32.to_radians(),
            elevation_rad: 25f32.to_radians(),
            distance_m: 4.0,
            target_m: Vec3::ZERO,
            mode: CameraMode::Follow,
        }
    }
}

/// Vertical field of view (rad).
const FOV_Y_RAD: f32 = 0.75;

impl OrbitCamera {
    /// Camera position (earth frame, m).
    pub fn eye_m(&self) -> Vec3 {
        let (se, ce) = self.elevation_rad.sin_cos();
        let (sa, ca) = self.azimuth_rad.sin_cos();
        // Up is −z in NED.
        self.target_m + self.distance_m * Vec3::new(ce * ca, ce * sa, -se)
    }

    /// clip_from_world for a viewport of the given aspect ratio (width / height).
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        let view = glam::camera::rh::view::look_at_mat4(self.eye_m(), self.target_m, Vec3::new(0.0, 0.0, -1.0));
        // wgpu's clip space: z in [0, 1], y up (glam's "directx" convention).
        let proj = glam::camera::rh::proj::directx::perspective(FOV_Y_RAD, aspect.max(1e-3), 0.05, 2000.0);
        proj * view
    }

    /// Orbits by a mouse drag of (dx, dy) pixels.
    pub fn drag(&mut self, dx: f32, dy: f32) {
        self.azimuth_rad -= dx * 0.008;
        self.elevation_rad = (self.elevation_rad + dy * 0.008).clamp(-1.4, 1.5);
    }

    /// Zooms by wheel steps (positive: closer).
    pub fn zoom(&mut self, steps: f32) {
        self.distance_m = (self.distance_m * (-0.12 * steps).exp()).clamp(0.6, 400.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_projects_to_the_centre_and_zoom_is_bounded() {
        let mut cam = OrbitCamera {
            target_m: Vec3::new(3.0, -2.0, 1.0),
            ..Default::default()
        };
        let clip = cam.clip_from_world(1.5) * cam.target_m.extend(1.0);
        assert!((clip.x / clip.w).abs() < 1e-5 && (clip.y / clip.w).abs() < 1e-5);
        assert!(
            cam.eye_m().z < cam.target_m.z,
            "the default camera looks down from above"
        );
        cam.zoom(1000.0);
        assert_eq!(cam.distance_m, 0.6);
    }
}
