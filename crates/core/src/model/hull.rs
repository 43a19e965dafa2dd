//! The Myring hull profile R(x) in the body frame and its integral properties (equations note §2,
//! thesis eq. 1–4 and Fig. 7).

use serde::{Deserialize, Serialize};

use super::quadrature;

/// Myring hull parameters (Prestero Table 2.1, Trakht Tables 1–2), lengths in m, angles in rad.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MyringHull {
    /// a: full nose length (m).
    pub nose_length_m: f64,
    /// a_offset: length cut off the nose (m).
    pub nose_offset_m: f64,
    /// b: parallel mid-body length (m).
    pub midbody_length_m: f64,
    /// c: full tail length (m).
    pub tail_length_m: f64,
    /// c_offset: length cut off the tail (m).
    pub tail_offset_m: f64,
    /// n: nose exponent (dimensionless).
    pub nose_exponent: f64,
    /// θ: included tail half-angle (rad).
    pub tail_half_angle_rad: f64,
    /// d: maximum diameter (m).
    pub diameter_m: f64,
    /// Body x of the truncated nose tip (m); the body origin is the centre of buoyancy.
    pub nose_x_m: f64,
}

impl MyringHull {
    /// l_f = a + b − a_offset: distance from the nose tip to the start of the tail (m).
    pub fn tail_start_distance_m(&self) -> f64 {
        self.nose_length_m + self.midbody_length_m - self.nose_offset_m
    }

    /// l = a + b + c − a_offset − c_offset: overall length (m).
    pub fn length_m(&self) -> f64 {
        self.tail_start_distance_m() + self.tail_length_m - self.tail_offset_m
    }

    /// Body x of the tail end (m).
    pub fn tail_x_m(&self) -> f64 {
        self.nose_x_m - self.length_m()
    }

    /// Body x where the nose meets the parallel mid-body (m): x_b of Table 3.
    pub fn nose_end_x_m(&self) -> f64 {
        self.nose_x_m - (self.nose_length_m - self.nose_offset_m)
    }

    /// Body x where the parallel mid-body meets the tail (m): x_t2 of Table 3.
    pub fn tail_start_x_m(&self) -> f64 {
        self.nose_x_m - self.tail_start_distance_m()
    }

    /// Maximum radius d/2 (m).
    pub fn max_radius_m(&self) -> f64 {
        0.5 * self.diameter_m
    }

    /// Hull radius R(x) at body x (m), thesis eq. 1–3 with the tail variable s = x_nose − x − l_f ≥ 0
    /// (flag 1: the printed tail variable has the wrong sign). Zero outside the hull.
    pub fn radius_m(&self, x_m: f64) -> f64 {
        let xi = self.nose_x_m - x_m;
        let (a, d, c) = (self.nose_length_m, self.diameter_m, self.tail_length_m);
        if xi < 0.0 || x_m < self.tail_x_m() {
            return 0.0;
        }
        if xi <= a - self.nose_offset_m {
            let t = (xi + self.nose_offset_m - a) / a;
            return 0.5 * d * (1.0 - t * t).max(0.0).powf(1.0 / self.nose_exponent);
        }
        let l_f = self.tail_start_distance_m();
        if xi <= l_f {
            return 0.5 * d;
        }
        let s = xi - l_f;
        let tan_theta = self.tail_half_angle_rad.tan();
        0.5 * d - (1.5 * d / (c * c) - tan_theta / c) * s * s + (d / c.powi(3) - tan_theta / (c * c)) * s.powi(3)
    }

    /// Body x of the profile's kinks (nose/mid-body and mid-body/tail joints), for composite quadrature.
    pub fn kinks_x_m(&self) -> [f64; 2] {
        [self.tail_start_x_m(), self.nose_end_x_m()]
    }

    /// Plan (projected) area ∫2R dx between `aft_x_m` and `fwd_x_m` (m²).
    pub fn plan_area_m2(&self, aft_x_m: f64, fwd_x_m: f64) -> f64 {
        quadrature::integrate(aft_x_m, fwd_x_m, &self.kinks_x_m(), |x| 2.0 * self.radius_m(x))
    }

    /// Displaced volume ∫πR² dx between `aft_x_m` and `fwd_x_m` (m³).
    pub fn volume_m3(&self, aft_x_m: f64, fwd_x_m: f64) -> f64 {
        quadrature::integrate(aft_x_m, fwd_x_m, &self.kinks_x_m(), |x| {
            std::f64::consts::PI * self.radius_m(x).powi(2)
        })
    }

    /// Least-squares ellipse R(x) ≈ b·√(1 − x²/a²) through the profile between the stations, centred on the
    /// origin (thesis Fig. 7), used for the axial added mass. Radial residuals on evenly spaced points: for a given a
    /// the best b is linear, and a is found by golden-section search. (The thesis prints a = 0.744, b = 0.1026.)
    pub fn ellipsoid_fit(&self, aft_x_m: f64, fwd_x_m: f64) -> Spheroid {
        // Studies that vary one input at a time (sensitivity, uncertainty, root loci) derive many models of one hull:
        // each thread remembers its last fit, a pure function of these arguments.
        thread_local! {
            static LAST: std::cell::RefCell<Option<(MyringHull, f64, f64, Spheroid)>> =
                const { std::cell::RefCell::new(None) };
        }
        let remembered = LAST.with_borrow(|last| match last {
            Some((hull, aft, fwd, fit)) if hull == self && *aft == aft_x_m && *fwd == fwd_x_m => Some(*fit),
            _ => None,
        });
        if let Some(fit) = remembered {
            return fit;
        }
        let fit = self.fit_ellipsoid(aft_x_m, fwd_x_m);
        LAST.set(Some((self.clone(), aft_x_m, fwd_x_m, fit)));
        fit
    }

    /// The fit itself (see [`MyringHull::ellipsoid_fit`]).
    fn fit_ellipsoid(&self, aft_x_m: f64, fwd_x_m: f64) -> Spheroid {
        const SAMPLES: usize = 401;
        let points: Vec<(f64, f64)> = (0..SAMPLES)
            .map(|i| {
                let x = aft_x_m + (fwd_x_m - aft_x_m) * i as f64 / (SAMPLES - 1) as f64;
                (x, self.radius_m(x))
            })
            .collect();
        let best_minor_for = |major: f64| -> (f64, f64) {
            let shape = |x: f64| (1.0 - (x / major).powi(2)).max(0.0).sqrt();
            let (num, den) = points
                .iter()
                .fold((0.0, 0.0), |(n, d), &(x, r)| (n + shape(x) * r, d + shape(x).powi(2)));
            let minor = num / den;
            let residual = points.iter().map(|&(x, r)| (minor * shape(x) - r).powi(2)).sum();
            (minor, residual)
        };
        let half_extent = aft_x_m.abs().max(fwd_x_m.abs());
        let (mut lo, mut hi) = (half_extent, 3.0 * half_extent);
        // Golden-section search, one new evaluation per iteration.
        let golden = 0.5 * (5f64.sqrt() - 1.0);
        let (mut a1, mut a2) = (hi - golden * (hi - lo), lo + golden * (hi - lo));
        let (mut f1, mut f2) = (best_minor_for(a1).1, best_minor_for(a2).1);
        for _ in 0..60 {
            if f1 < f2 {
                (hi, a2, f2) = (a2, a1, f1);
                a1 = hi - golden * (hi - lo);
                f1 = best_minor_for(a1).1;
            } else {
                (lo, a1, f1) = (a1, a2, f2);
                a2 = lo + golden * (hi - lo);
                f2 = best_minor_for(a2).1;
            }
        }
        let major = 0.5 * (lo + hi);
        Spheroid {
            semi_major_m: major,
            semi_minor_m: best_minor_for(major).0,
        }
    }
}

/// A prolate spheroid of semi-axes a ≥ b (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spheroid {
    /// Semi-major axis a (m).
    pub semi_major_m: f64,
    /// Semi-minor axis b (m).
    pub semi_minor_m: f64,
}

impl Spheroid {
    /// Eccentricity e = √(1 − (b/a)²) (thesis eq. 28).
    pub fn eccentricity(&self) -> f64 {
        (1.0 - (self.semi_minor_m / self.semi_major_m).powi(2)).sqrt()
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub fn remus_hull() -> MyringHull {
        MyringHull {
            nose_length_m: 0.191,
            nose_offset_m: 0.0165,
            midbody_length_m: 0.654,
            tail_length_m: 0.541,
            tail_offset_m: 0.0368,
            nose_exponent: 2.0,
            tail_half_angle_rad: 0.436,
            diameter_m: 0.191,
            nose_x_m: 0.6105,
        }
    }

    #[test]
    fn profile_matches_the_equations_note_check_values() {
        let hull = remus_hull();
        assert!((hull.radius_m(0.61) - 0.0394).abs() < 5e-5);
        assert!((hull.radius_m(-0.62) - 0.0514).abs() < 5e-5);
        assert!((hull.radius_m(-0.721) - 0.0167).abs() < 5e-5);
        assert_eq!(hull.radius_m(0.0), 0.0955);
        assert!((hull.length_m() - 1.3327).abs() < 1e-9);
    }

    #[test]
    fn ellipsoid_fit_is_close_to_the_thesis_fit() {
        // Thesis Fig. 7: a = 0.744, b = 0.1026 (its fitting details are not printed).
        let hull = remus_hull();
        let fit = hull.ellipsoid_fit(-0.721, 0.61);
        assert!((fit.semi_major_m - 0.744).abs() < 0.015, "a = {}", fit.semi_major_m);
        assert!((fit.semi_minor_m - 0.1026).abs() < 0.0015, "b = {}", fit.semi_minor_m);
    }

    #[test]
    fn tail_profile_shrinks_monotonically() {
        let hull = remus_hull();
        let mut previous = hull.radius_m(hull.tail_start_x_m());
        let mut x = hull.tail_start_x_m();
        while x > hull.tail_x_m() {
            x -= 0.01;
            let r = hull.radius_m(x);
            assert!(r <= previous + 1e-15 && r <= 0.0955, "R({x}) = {r} grew");
            previous = r;
        }
    }
}
