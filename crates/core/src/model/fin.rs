//! A lifting fin's planform and its lift-slope model (thesis eq. 59–65, equations note §8).

use serde::{Deserialize, Serialize};

/// One fin of a tail pair (rudder or stern plane): planform, station and force coefficients.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TailFin {
    /// Planform area of one fin, S_fin (m²).
    pub area_m2: f64,
    /// Span of one fin from the hull to the tip, b_fin (m).
    pub span_m: f64,
    /// Body x of the fin's centre of pressure, x_fin (m).
    pub x_m: f64,
    /// Section lift-slope factor a0 of eq. 61 (dimensionless, 0.9 for Trakht and Prestero).
    pub lift_slope_a0: f64,
    /// Fin cross-flow drag coefficient Cdf (dimensionless, Whicker & Fehlner 0.56).
    pub crossflow_cd: f64,
    /// Zero-lift (skin-friction) drag coefficient CD0 (dimensionless, Hoerner 0.02).
    pub cd0: f64,
}

/// The lifting-surface numbers a fin's force model needs, derived from its planform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiftingSurface {
    /// Planform area of one fin (m²).
    pub area_m2: f64,
    /// Effective ("double-fin") aspect ratio AR = 2·b²/S (eq. 62): the hull acts as a reflection plane.
    pub aspect_ratio: f64,
    /// Lift slope CLα = [1/(2π·a0) + 1/(π·AR)]⁻¹ (eq. 61), per rad.
    pub lift_slope_per_rad: f64,
    /// Zero-lift drag coefficient CD0.
    pub cd0: f64,
    /// Body x of the centre of pressure (m).
    pub x_m: f64,
}

impl LiftingSurface {
    /// Derives the lifting surface of a fin from its planform (eq. 61–62).
    pub fn from_planform(area_m2: f64, span_m: f64, lift_slope_a0: f64, cd0: f64, x_m: f64) -> Self {
        let aspect_ratio = 2.0 * span_m * span_m / area_m2;
        let pi = std::f64::consts::PI;
        let lift_slope_per_rad = 1.0 / (1.0 / (2.0 * pi * lift_slope_a0) + 1.0 / (pi * aspect_ratio));
        Self {
            area_m2,
            aspect_ratio,
            lift_slope_per_rad,
            cd0,
            x_m,
        }
    }

    /// Drag coefficient CD = CD0 + CL²/(π·AR) (eq. 64–65): skin friction plus induced drag.
    pub fn drag_coefficient(&self, lift_coefficient: f64) -> f64 {
        self.cd0 + lift_coefficient * lift_coefficient / (std::f64::consts::PI * self.aspect_ratio)
    }
}

impl TailFin {
    /// The lifting surface of one fin of this pair.
    pub fn lifting_surface(&self) -> LiftingSurface {
        LiftingSurface::from_planform(self.area_m2, self.span_m, self.lift_slope_a0, self.cd0, self.x_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trakht_fin_aspect_ratio_and_lift_slope() {
        // validation-public §1: AR = 2.8685, CLα = 3.4746 /rad.
        let fin = LiftingSurface::from_planform(0.0062, 0.0943, 0.9, 0.02, -0.623);
        assert!((fin.aspect_ratio - 2.8685).abs() < 5e-4);
        assert!((fin.lift_slope_per_rad - 3.4746).abs() < 5e-4);
    }

    #[test]
    fn induced_drag_grows_with_lift() {
        let fin = LiftingSurface::from_planform(0.0062, 0.0943, 0.9, 0.02, -0.623);
        assert_eq!(fin.drag_coefficient(0.0), 0.02);
        assert!(fin.drag_coefficient(0.5) > fin.drag_coefficient(0.2));
        assert_eq!(fin.drag_coefficient(0.5), fin.drag_coefficient(-0.5));
    }
}
