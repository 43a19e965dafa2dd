//! A lifting fin's planform and its lift-slope model (thesis eq. 59–65, equations note §8; the planform's taper and
//! sweep `../shared/reference/fin-planform.md`).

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
    /// Derives the lifting surface of a fin from its planform (eq. 61–62 and the sweep factor of
    /// [`Planform::lift_slope_per_rad`]), its force acting at body x `x_m`.
    pub fn from_planform(planform: &Planform, lift_slope_a0: f64, cd0: f64, x_m: f64) -> Self {
        Self {
            area_m2: planform.area_m2,
            aspect_ratio: planform.aspect_ratio(),
            lift_slope_per_rad: planform.lift_slope_per_rad(lift_slope_a0),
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
        let planform = Planform::from_area(self.area_m2, self.span_m, 1.0, 0.0);
        LiftingSurface::from_planform(&planform, self.lift_slope_a0, self.cd0, self.x_m)
    }
}

/// A trapezoidal fin's planform standing on the hull (`../shared/reference/fin-planform.md`): span b from the hull to
/// the tip, root chord c_r on the hull, tip chord c_t = λ·c_r and quarter-chord sweep Λ (aft positive). The area is
/// the one given (the lift and drag use it as given, so a fin given by its area keeps its numbers bit for bit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planform {
    /// Planform area S (m²).
    pub area_m2: f64,
    /// Span b from the hull to the tip (m).
    pub span_m: f64,
    /// Root chord c_r on the hull (m).
    pub root_chord_m: f64,
    /// Tip chord c_t (m), 0 ≤ c_t ≤ c_r.
    pub tip_chord_m: f64,
    /// Quarter-chord sweep Λ (rad, the tip aft of the root when positive).
    pub sweep_rad: f64,
}

impl Planform {
    /// The trapezoid of area S, span b and taper λ = c_t/c_r: c_r = 2S/(b·(1 + λ)) (m), so that λ = 1 gives the
    /// rectangle of chord S/b (exactly: the thesis's fin).
    pub fn from_area(area_m2: f64, span_m: f64, taper_ratio: f64, sweep_deg: f64) -> Self {
        let root_chord_m = 2.0 * area_m2 / (span_m * (1.0 + taper_ratio));
        Self {
            area_m2,
            span_m,
            root_chord_m,
            tip_chord_m: taper_ratio * root_chord_m,
            sweep_rad: sweep_deg.to_radians(),
        }
    }

    /// Taper λ = c_t/c_r (dimensionless).
    pub fn taper_ratio(&self) -> f64 {
        self.tip_chord_m / self.root_chord_m
    }

    /// The "double-fin" aspect ratio AR = 2·b²/S (eq. 62): the hull is a reflection plane.
    pub fn aspect_ratio(&self) -> f64 {
        2.0 * self.span_m * self.span_m / self.area_m2
    }

    /// Mean aerodynamic chord c̄ = (2/3)·c_r·(1 + λ + λ²)/(1 + λ) (m).
    pub fn mean_aerodynamic_chord_m(&self) -> f64 {
        let l = self.taper_ratio();
        self.root_chord_m * ((2.0 * (1.0 + l + l * l)) / (3.0 * (1.0 + l)))
    }

    /// Height of the mean aerodynamic chord above the root, ȳ = b·(1 + 2λ)/(3·(1 + λ)) (m): b/2 for a rectangle
    /// (the reference's ȳ = (b/6)·(1 + 2λ)/(1 + λ) is the whole wing's, b its span tip to tip).
    pub fn mean_chord_height_m(&self) -> f64 {
        let l = self.taper_ratio();
        self.span_m * ((1.0 + 2.0 * l) / (3.0 * (1.0 + l)))
    }

    /// How far aft of the root's quarter-chord point the mean aerodynamic chord's quarter-chord point lies,
    /// ȳ·tan Λ (m): where sweep moves the fin's force.
    pub fn sweep_offset_m(&self) -> f64 {
        self.mean_chord_height_m() * self.sweep_rad.tan()
    }

    /// The leading and trailing edges' sweep slopes dx/dy (aft positive): tan Λ_LE = tan Λ + (c_r − c_t)/(4b),
    /// tan Λ_TE = tan Λ_LE − (c_r − c_t)/b.
    fn edge_slopes(&self) -> (f64, f64) {
        let narrowing = (self.root_chord_m - self.tip_chord_m) / self.span_m;
        let leading = self.sweep_rad.tan() + 0.25 * narrowing;
        (leading, leading - narrowing)
    }

    /// The height of fin that the hull's strip at `x_m` meets (m), the root chord centred on `station_x_m`: the
    /// span interval whose chord covers x, 0 off the planform (the strip-theory section's fin, `added_mass`).
    pub fn height_at_m(&self, station_x_m: f64, x_m: f64) -> f64 {
        let (leading, trailing) = self.edge_slopes();
        let half = 0.5 * self.root_chord_m;
        // x ≤ x_LE(y) = station + c_r/2 − y·tan Λ_LE and x ≥ x_TE(y) = station − c_r/2 − y·tan Λ_TE.
        let (lo_a, hi_a) = below(station_x_m + half - x_m, leading);
        let (lo_b, hi_b) = below(x_m - station_x_m + half, -trailing);
        let lo = lo_a.max(lo_b).max(0.0);
        let hi = hi_a.min(hi_b).min(self.span_m);
        (hi - lo).max(0.0)
    }

    /// The body x of the planform's corners: root trailing and leading edge, tip trailing and leading edge (m).
    pub fn corners_x_m(&self, station_x_m: f64) -> [f64; 4] {
        let (leading, trailing) = self.edge_slopes();
        let half = 0.5 * self.root_chord_m;
        let b = self.span_m;
        [
            station_x_m - half,
            station_x_m + half,
            station_x_m - half - b * trailing,
            station_x_m + half - b * leading,
        ]
    }

    /// The lift slope (per rad): eq. 61, CLα = [1/(2π·a0) + 1/(π·AR)]⁻¹, times the Helmbold sweep factor
    /// H(AR, Λ_c/2(Λ)) / H(AR, Λ_c/2(0)), H = 2π·AR/(2 + √(AR²·(1 + tan²Λ_c/2)/a0² + 4)) (DATCOM; κ = a0), with
    /// the half-chord sweep tan Λ_c/2 = tan Λ − (1 − λ)/(AR·(1 + λ)). The factor is 1 at Λ = 0 for every taper,
    /// so an unswept fin has eq. 61 exactly.
    pub fn lift_slope_per_rad(&self, lift_slope_a0: f64) -> f64 {
        let pi = std::f64::consts::PI;
        let ar = self.aspect_ratio();
        let unswept = 1.0 / (1.0 / (2.0 * pi * lift_slope_a0) + 1.0 / (pi * ar));
        if self.sweep_rad == 0.0 {
            return unswept;
        }
        let l = self.taper_ratio();
        let helmbold = |tan_quarter: f64| {
            let tan_half = tan_quarter - (1.0 - l) / (ar * (1.0 + l));
            2.0 * pi * ar
                / (2.0 + (ar * ar * (1.0 + tan_half * tan_half) / (lift_slope_a0 * lift_slope_a0) + 4.0).sqrt())
        };
        unswept * helmbold(self.sweep_rad.tan()) / helmbold(0.0)
    }
}

/// The interval of y with y·slope ≤ room (unbounded where the slope allows).
fn below(room: f64, slope: f64) -> (f64, f64) {
    if slope > 0.0 {
        (f64::NEG_INFINITY, room / slope)
    } else if slope < 0.0 {
        (room / slope, f64::INFINITY)
    } else if room >= 0.0 {
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        (f64::INFINITY, f64::NEG_INFINITY)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trakht_fin_aspect_ratio_and_lift_slope() {
        // validation-public §1: AR = 2.8685, CLα = 3.4746 /rad.
        let fin = LiftingSurface::from_planform(&Planform::from_area(0.0062, 0.0943, 1.0, 0.0), 0.9, 0.02, -0.623);
        assert!((fin.aspect_ratio - 2.8685).abs() < 5e-4);
        assert!((fin.lift_slope_per_rad - 3.4746).abs() < 5e-4);
    }

    #[test]
    fn induced_drag_grows_with_lift() {
        let fin = LiftingSurface::from_planform(&Planform::from_area(0.0062, 0.0943, 1.0, 0.0), 0.9, 0.02, -0.623);
        assert_eq!(fin.drag_coefficient(0.0), 0.02);
        assert!(fin.drag_coefficient(0.5) > fin.drag_coefficient(0.2));
        assert_eq!(fin.drag_coefficient(0.5), fin.drag_coefficient(-0.5));
    }
}
