//! Added mass from strip theory and the prolate spheroid (thesis eq. 19–28, equations note §5).
//!
//! Sectional added mass m_a(x) (kg/m) is integrated over the stations: the hull is a circle, the tail-fin
//! section a circle with two fins (Blevins), and each erected fin (the dorsal, the ventral) adds half the two-fin
//! increment (one fin instead of two) to the sway sections only, of the height of fin each strip meets: its span
//! over a rectangle's chord, less where a tapered or swept planform's edges leave the strip.

use std::f64::consts::PI;

use super::fin::Planform;
use super::hull::Spheroid;
use super::quadrature;
use super::vehicle::{AxialAddedMass, FinTipHeight, FirstMomentSign, Vehicle};

/// Sectional added mass of a circle of radius R (eq. 23): m_a = π·ρ·R² (kg/m).
pub fn circle_section_kg_m(density_kg_m3: f64, radius_m: f64) -> f64 {
    PI * density_kg_m3 * radius_m * radius_m
}

/// Sectional added mass of a circle of radius R with two fins whose tips are a_f from the centreline
/// (eq. 23, Blevins): m_a = π·ρ·(a_f² − R² + R⁴/a_f²) (kg/m).
pub fn finned_section_kg_m(density_kg_m3: f64, radius_m: f64, tip_height_m: f64) -> f64 {
    let (r2, a2) = (radius_m * radius_m, tip_height_m * tip_height_m);
    PI * density_kg_m3 * (a2 - r2 + r2 * r2 / a2)
}

/// Lamb's axial added mass of a prolate spheroid (eq. 25–28): Xu̇ = −α0/(2 − α0)·(4/3)·π·ρ·a·b² (kg),
/// with α0 = 2(1 − e²)/e³·(½·ln((1 + e)/(1 − e)) − e).
pub fn spheroid_axial_kg(density_kg_m3: f64, spheroid: Spheroid, eccentricity: f64) -> f64 {
    let e = eccentricity;
    let alpha0 = 2.0 * (1.0 - e * e) / e.powi(3) * (0.5 * ((1.0 + e) / (1.0 - e)).ln() - e);
    let mass = 4.0 / 3.0 * PI * density_kg_m3 * spheroid.semi_major_m * spheroid.semi_minor_m.powi(2);
    -alpha0 / (2.0 - alpha0) * mass
}

/// Lamb's cross-flow added-mass coefficient k₂ of a prolate spheroid of eccentricity e (Lamb 1932 §373; Newman
/// 1977 §4.15): k₂ = β0/(2 − β0), β0 = 1/e² − (1 − e²)/(2e³)·ln((1 + e)/(1 − e)); its lateral added mass is
/// k₂·ρ·V (strips of circles give k₂ = 1; 0.9487 for a/b = 8.42, the MSS REMUS spheroid).
pub fn spheroid_lateral_coefficient(eccentricity: f64) -> f64 {
    let e = eccentricity;
    let beta0 = 1.0 / (e * e) - (1.0 - e * e) / (2.0 * e.powi(3)) * ((1.0 + e) / (1.0 - e)).ln();
    beta0 / (2.0 - beta0)
}

/// Blevins' axial added mass of an ellipsoid (Prestero): Xu̇ = −4β·ρ·π/3·(d/2)³ (kg).
pub fn blevins_axial_kg(density_kg_m3: f64, beta: f64, max_radius_m: f64) -> f64 {
    -4.0 * beta * density_kg_m3 * PI / 3.0 * max_radius_m.powi(3)
}

/// The added-mass coefficients of the vehicle (SNAME names; kg, kg·m, kg·m²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AddedMass {
    /// Xu̇ (kg).
    pub x_udot: f64,
    /// Yv̇ (kg), with the rudder section and the dorsal fin.
    pub y_vdot: f64,
    /// Zẇ (kg), with the stern-plane section.
    pub z_wdot: f64,
    /// Yṙ (kg·m/rad).
    pub y_rdot: f64,
    /// Nv̇ = Yṙ (kg·m).
    pub n_vdot: f64,
    /// Zq̇ (kg·m/rad).
    pub z_qdot: f64,
    /// Mẇ = Zq̇ (kg·m).
    pub m_wdot: f64,
    /// Mq̇ (kg·m²/rad).
    pub m_qdot: f64,
    /// Nṙ (kg·m²/rad).
    pub n_rdot: f64,
    /// Kṗ (kg·m²/rad).
    pub k_pdot: f64,
    /// Yv̇ of the hull alone, fins excluded (kg): the Munk terms' value in the thesis.
    pub y_vdot_hull: f64,
    /// Zẇ of the hull alone (kg).
    pub z_wdot_hull: f64,
    /// Yṙ of the hull alone (kg·m/rad), same sign convention as `y_rdot`.
    pub y_rdot_hull: f64,
    /// Zq̇ of the hull alone (kg·m/rad).
    pub z_qdot_hull: f64,
    /// The spheroid fitted to the hull (thesis Fig. 7).
    pub ellipsoid: Spheroid,
    /// The eccentricity Xu̇ used (the fitted one unless the vehicle file gives another).
    pub eccentricity: f64,
}

impl AddedMass {
    /// Strip-theory and spheroid added mass of a vehicle (eq. 22–28).
    pub fn of(vehicle: &Vehicle) -> Self {
        let rho = vehicle.environment.water_density_kg_m3;
        let hull = &vehicle.hull;
        let st = &vehicle.stations;
        let (aft, fwd) = (st.tail_end_x_m, st.nose_tip_x_m);
        let in_fin_section = |x: f64| x >= st.fin_section_aft_x_m && x <= st.fin_section_fwd_x_m;
        let tip_height = |x: f64, span_m: f64| fin_tip_height_m(vehicle, x, span_m);
        let fins = erected_fins(vehicle);
        let hull_section = |x: f64| circle_section_kg_m(rho, hull.radius_m(x));
        let tail_section = |x: f64, span_m: f64| {
            if in_fin_section(x) {
                finned_section_kg_m(rho, hull.radius_m(x), tip_height(x, span_m))
            } else {
                hull_section(x)
            }
        };
        // Sway sections: rudders in the tail-fin section; each erected fin adds half the two-fin increment of the
        // height of fin its strip meets.
        let sway_section = |x: f64| {
            let mut m = tail_section(x, vehicle.rudder.span_m);
            for fin in &fins {
                let height = fin.height_at_m(x);
                if height > 0.0 {
                    let r = hull.radius_m(x);
                    m += 0.5 * (finned_section_kg_m(rho, r, r + height) - circle_section_kg_m(rho, r));
                }
            }
            m
        };
        let heave_section = |x: f64| tail_section(x, vehicle.stern_plane.span_m);

        let mut breaks = vec![st.fin_section_aft_x_m, st.fin_section_fwd_x_m];
        breaks.extend(hull.kinks_x_m());
        for fin in &fins {
            breaks.extend(fin.corners_x_m());
        }
        let integral = |f: &dyn Fn(f64) -> f64| quadrature::integrate(aft, fwd, &breaks, f);

        let y_vdot = -integral(&sway_section);
        let z_wdot = -integral(&heave_section);
        let sway_first = integral(&|x| x * sway_section(x));
        let heave_first = integral(&|x| x * heave_section(x));
        let sign = match vehicle.model.first_moment_sign {
            FirstMomentSign::StripTheory => 1.0,
            FirstMomentSign::ThesisPublished => -1.0,
        };
        let y_rdot = -sign * sway_first;
        let z_qdot = sign * heave_first;
        let n_rdot = -integral(&|x| x * x * sway_section(x));
        let m_qdot = -integral(&|x| x * x * heave_section(x));

        let k_pdot = roll_added_inertia(vehicle, &fins);

        let hull_only = -integral(&hull_section);
        let hull_first = integral(&|x| x * hull_section(x));
        let ellipsoid = hull.ellipsoid_fit(aft, fwd);
        let (x_udot, eccentricity) = axial_added_mass(vehicle, ellipsoid);
        Self {
            x_udot,
            y_vdot,
            z_wdot,
            y_rdot,
            n_vdot: y_rdot,
            z_qdot,
            m_wdot: z_qdot,
            m_qdot,
            n_rdot,
            k_pdot,
            y_vdot_hull: hull_only,
            z_wdot_hull: hull_only,
            y_rdot_hull: -sign * hull_first,
            z_qdot_hull: sign * hull_first,
            ellipsoid,
            eccentricity,
        }
    }
}

/// The height of a tail fin's tip above the centre line at `x` (m): the hull's radius plus the span, or the
/// vehicle file's fixed height (model option `fin_tip_height`; the finned sections of eq. 22–24).
fn fin_tip_height_m(vehicle: &Vehicle, x: f64, span_m: f64) -> f64 {
    match vehicle.model.fin_tip_height {
        FinTipHeight::HullRadiusPlusSpan {} => vehicle.hull.radius_m(x) + span_m,
        FinTipHeight::Fixed { height_m } => height_m,
    }
}

/// An erected fin's planform at its station, for the strip integrals.
struct StationedFin {
    planform: Planform,
    station_x_m: f64,
}

impl StationedFin {
    /// The height of fin the strip at `x_m` meets (m).
    fn height_at_m(&self, x_m: f64) -> f64 {
        self.planform.height_at_m(self.station_x_m, x_m)
    }

    /// The planform's corners (m): the strip integrals' breakpoints.
    fn corners_x_m(&self) -> [f64; 4] {
        self.planform.corners_x_m(self.station_x_m)
    }

    /// The fin's extent along the hull (aft, forward; m).
    fn extent_x_m(&self) -> (f64, f64) {
        let c = self.corners_x_m();
        (c[0].min(c[2]), c[1].max(c[3]))
    }
}

/// The vehicle's erected fins (dorsal, ventral) at their stations.
fn erected_fins(vehicle: &Vehicle) -> Vec<StationedFin> {
    vehicle
        .erected_fins()
        .map(|(_, fin, _)| StationedFin {
            planform: fin.planform(),
            station_x_m: fin.x_m,
        })
        .collect()
}

/// Kṗ (eq. 24, kg·m²/rad): −∫(2/π)ρ·a_f⁴ over the tail-fin section; each erected fin adds half of that over its
/// extent, a_f = R + its height at the strip.
fn roll_added_inertia(vehicle: &Vehicle, fins: &[StationedFin]) -> f64 {
    let rho = vehicle.environment.water_density_kg_m3;
    let (hull, st) = (&vehicle.hull, &vehicle.stations);
    let mut k_pdot = -quadrature::integrate(st.fin_section_aft_x_m, st.fin_section_fwd_x_m, &[], |x| {
        2.0 / PI * rho * fin_tip_height_m(vehicle, x, vehicle.rudder.span_m).powi(4)
    });
    for fin in fins {
        let (aft, fwd) = fin.extent_x_m();
        let mut breaks = hull.kinks_x_m().to_vec();
        breaks.extend(fin.corners_x_m());
        k_pdot -= quadrature::integrate(aft, fwd, &breaks, |x| {
            let height = fin.height_at_m(x);
            if height > 0.0 {
                rho / PI * (hull.radius_m(x) + height).powi(4)
            } else {
                0.0
            }
        });
    }
    k_pdot
}

/// The axial added mass Xu̇ (kg, eq. 25–28) and the eccentricity it used: of the fitted spheroid, of a given
/// eccentricity, or Blevins's.
fn axial_added_mass(vehicle: &Vehicle, ellipsoid: Spheroid) -> (f64, f64) {
    let rho = vehicle.environment.water_density_kg_m3;
    let hull = &vehicle.hull;
    match vehicle.model.axial_added_mass {
        AxialAddedMass::SpheroidFit {} => {
            let e = ellipsoid.eccentricity();
            (spheroid_axial_kg(rho, ellipsoid, e), e)
        }
        AxialAddedMass::SpheroidEccentricity { eccentricity } => {
            (spheroid_axial_kg(rho, ellipsoid, eccentricity), eccentricity)
        }
        AxialAddedMass::Blevins { beta } => (
            blevins_axial_kg(rho, beta, hull.max_radius_m()),
            ellipsoid.eccentricity(),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finned_section_reduces_to_circle_without_fins() {
        assert!((finned_section_kg_m(1025.0, 0.05, 0.05) - circle_section_kg_m(1025.0, 0.05)).abs() < 1e-12);
        assert!(finned_section_kg_m(1025.0, 0.05, 0.15) > circle_section_kg_m(1025.0, 0.05));
    }

    #[test]
    fn sphere_has_half_its_displaced_mass() {
        // e → 0: α0 → 2/3, so Xu̇ → −½·(4/3)πρR³.
        let sphere = Spheroid {
            semi_major_m: 1.0,
            semi_minor_m: 1.0,
        };
        let expected = -0.5 * 4.0 / 3.0 * PI * 1000.0;
        assert!((spheroid_axial_kg(1000.0, sphere, 1e-3) - expected).abs() / expected.abs() < 1e-4);
    }
}
