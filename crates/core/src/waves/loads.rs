//! The first-order wave loads on a body of revolution held in the sea (reference `waves.md`, first-order loads):
//! the Froude–Krylov force and moment of the undisturbed pressure, F = −∫_V ∇p dV and M = ∫_V r × (−∇p) dV, and
//! the long-wave (ka ≪ 1) diffraction force, each section's added mass times the water's acceleration at it.
//!
//! Both are integrated along the axis, section by section. For one term p̂·e^(a·r) of the pressure
//! ([`super::WaveComponent::pressure_terms`]), with b the term's wave vector in body axes, the section at x of
//! radius R contributes exactly (a harmonic exponential's integral over a disc):
//! ∫_disc e^(b_y·y + b_z·z) dA = π·R²·D(R²·q), D(u) = Σ (u/4)ⁿ/(n!(n + 1)!) = 2·I₁(√u)/√u, q = b_y² + b_z², and its
//! first moments ∫ y·e^(…) dA = π·R²·2·b_y·R²·D′(R²·q) (z alike). In beam seas q = 0 and a section's mean is its
//! centre's value (the mean-value property); a spheroid's strips sum to the closed form with Φ(k·e·cos β).
//! Fins are thin plates: their volume, and so their Froude–Krylov share, is neglected.

use nalgebra::Vector3;

use super::{Cx, WaveComponent};
use crate::model::added_mass::circle_section_kg_m;
use crate::model::hull::MyringHull;
use crate::model::quadrature::composite_nodes;

/// Equal pieces the axis is cut into (besides the profile's kinks), each with [`NODES_PER_PIECE`] Gauss nodes:
/// exact to machine precision for the profiles' polynomials and the waves' e^(ik·x) down to periods of 1 s.
const PIECES: usize = 8;
/// Gauss–Legendre nodes per piece.
const NODES_PER_PIECE: usize = 16;

/// A body of revolution about its x axis: its radius R(x) (m) between two stations.
pub struct Revolution<'a> {
    radius_m: Box<dyn Fn(f64) -> f64 + 'a>,
    /// The nodes (x, weight) of the axial quadrature.
    nodes: Vec<(f64, f64)>,
}

impl<'a> Revolution<'a> {
    /// A body of radius `radius_m(x)` from `aft_x_m` to `fwd_x_m`, its profile's kinks at `kinks_x_m`.
    pub fn new(radius_m: impl Fn(f64) -> f64 + 'a, aft_x_m: f64, fwd_x_m: f64, kinks_x_m: &[f64]) -> Self {
        let step = (fwd_x_m - aft_x_m) / PIECES as f64;
        let cuts: Vec<f64> = kinks_x_m
            .iter()
            .copied()
            .chain((1..PIECES).map(|i| aft_x_m + i as f64 * step))
            .collect();
        Self {
            radius_m: Box::new(radius_m),
            nodes: composite_nodes(aft_x_m, fwd_x_m, &cuts, NODES_PER_PIECE),
        }
    }

    /// The vehicle's Myring hull between two stations (the model's tail end and nose tip, as its volume), its
    /// origin the centre of buoyancy.
    pub fn hull(hull: &'a MyringHull, aft_x_m: f64, fwd_x_m: f64) -> Self {
        Self::new(|x| hull.radius_m(x), aft_x_m, fwd_x_m, &hull.kinks_x_m())
    }

    /// A prolate spheroid of semi-axes `a_m` (along x) and `b_m`, centred on the origin.
    pub fn spheroid(a_m: f64, b_m: f64) -> Self {
        Self::new(
            move |x: f64| b_m * (1.0 - (x / a_m).powi(2)).max(0.0).sqrt(),
            -a_m,
            a_m,
            &[],
        )
    }

    /// For a term of body-axes wave vector `b`: i0 = ∫e^(b·ρ) dV and i1 = ∫ρ·e^(b·ρ) dV, section by section
    /// (module docs), and the circle sections' added mass per unit density weighted by e^(b_x·x): ∫πR²·e^(b_x x) dx
    /// and ∫x·πR²·e^(b_x x) dx (m³, m⁴).
    fn integrals(&self, b: &Vector3<Cx>) -> (Cx, Vector3<Cx>, Cx, Cx) {
        let q = b.y * b.y + b.z * b.z;
        let (mut i0, mut i1) = (Cx::new(0.0, 0.0), Vector3::<Cx>::zeros());
        let (mut m0, mut m1) = (Cx::new(0.0, 0.0), Cx::new(0.0, 0.0));
        for &(x, w) in &self.nodes {
            let r = (self.radius_m)(x);
            let along = (b.x * x).exp() * w;
            let area = std::f64::consts::PI * r * r;
            let (d, dd) = disc_mean(q * (r * r));
            let section = along * area * d;
            i0 += section;
            i1.x += section * x;
            let first = along * area * dd * (2.0 * r * r);
            i1.y += first * b.y;
            i1.z += first * b.z;
            let added = along * circle_section_kg_m(1.0, r);
            m0 += added;
            m1 += added * x;
        }
        (i0, i1, m0, m1)
    }

    /// The volume ∫πR² dx (m³).
    pub fn volume_m3(&self) -> f64 {
        self.nodes
            .iter()
            .map(|&(x, w)| w * std::f64::consts::PI * (self.radius_m)(x).powi(2))
            .sum()
    }
}

/// D(u) = Σ (u/4)ⁿ/(n!(n + 1)!) = 2·I₁(√u)/√u and its derivative D′(u), for complex u (a disc's mean of a harmonic
/// exponential, module docs). The series converges for every u; |u| < 1 here needs a few terms.
fn disc_mean(u: Cx) -> (Cx, Cx) {
    let quarter = u / 4.0;
    let (mut term, mut d) = (Cx::new(1.0, 0.0), Cx::new(1.0, 0.0));
    // D′(u) = ¼·Σ_{n≥1} (u/4)^(n−1)/((n − 1)!(n + 1)!).
    let mut dterm = Cx::new(0.125, 0.0);
    let mut dd = dterm;
    for n in 1..40 {
        term *= quarter / (n as f64 * (n + 1) as f64);
        d += term;
        dterm *= quarter / (n as f64 * (n + 2) as f64);
        dd += dterm;
        if term.norm() < 1e-17 * d.norm() && dterm.norm() < 1e-17 * dd.norm() {
            break;
        }
    }
    (d, dd)
}

/// The complex amplitudes of one component's loads on a body held at rest, in body axes (x forward, y starboard,
/// z down; moments about the body's origin): [X, Y, Z, K, M, N] (N, N·m); the load is Re(amplitude·e^(i(ωt + ε))).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComponentLoads {
    /// The Froude–Krylov wrench of the undisturbed pressure.
    pub froude_krylov: [Cx; 6],
    /// The long-wave diffraction wrench: the added mass times the water's acceleration.
    pub diffraction: [Cx; 6],
}

/// Where and how a body is held: its origin's NED position (m) and its heading (rad), level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Held {
    /// The body origin's position in NED (m).
    pub position_m: Vector3<f64>,
    /// Heading ψ (rad).
    pub heading_rad: f64,
}

/// What the diffraction force needs of the body besides its profile: the water's density (kg/m³), the axial
/// added mass −Xu̇ (kg) and the factor on each section's cross-flow added mass, the circle's ρ·π·R²: 1 for the
/// model's strips, Lamb's k₂ for an exact spheroid ([`crate::model::added_mass::spheroid_lateral_coefficient`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyWater {
    /// Water density ρ (kg/m³).
    pub density_kg_m3: f64,
    /// The axial added mass −Xu̇ (kg).
    pub axial_added_mass_kg: f64,
    /// The factor on the strips' cross-flow added mass (1: strips).
    pub cross_flow_factor: f64,
}

/// One component's loads on `body` held at `held` in water `water_depth_m` deep (None: deep) (module docs).
pub fn component_loads(
    component: &WaveComponent,
    water_depth_m: Option<f64>,
    body: &Revolution,
    held: Held,
    water: BodyWater,
) -> ComponentLoads {
    let rho = water.density_kg_m3;
    let (sin_psi, cos_psi) = held.heading_rad.sin_cos();
    let mut fk = [Cx::new(0.0, 0.0); 6];
    let mut diffraction = [Cx::new(0.0, 0.0); 6];
    for (weight, a) in component.pressure_terms(water_depth_m) {
        // p̂ at the body's origin, and the wave vector in body axes (b = Rᵀ·a, R the heading's rotation).
        let at_origin = a.x * held.position_m.x + a.y * held.position_m.y + a.z * held.position_m.z;
        let p = at_origin.exp() * (rho * super::GRAVITY_M_S2 * component.amplitude_m * weight);
        let b = Vector3::new(a.x * cos_psi + a.y * sin_psi, -a.x * sin_psi + a.y * cos_psi, a.z);
        let (i0, i1, m0, m1) = body.integrals(&b);
        let (m0, m1) = (m0 * rho * water.cross_flow_factor, m1 * rho * water.cross_flow_factor);
        let term = pressure_wrench(p, &b, i0, &i1);
        for k in 0..6 {
            fk[k] += term[k];
        }
        // Acceleration amplitude per unit e^(b_x x) at a section: −b·p̂/ρ.
        let acc = -b * (p / rho);
        diffraction[0] += acc.x * water.axial_added_mass_kg;
        diffraction[1] += acc.y * m0;
        diffraction[2] += acc.z * m0;
        diffraction[4] -= acc.z * m1;
        diffraction[5] += acc.y * m1;
    }
    ComponentLoads {
        froude_krylov: fk,
        diffraction,
    }
}

/// The Froude–Krylov wrench [X, Y, Z, K, M, N] of one pressure term p̂·e^(b·ρ) (p̂ at the body's origin, b its
/// wave vector in body axes) on a body whose integrals are i0 = ∫e^(b·ρ) dV and i1 = ∫ρ·e^(b·ρ) dV:
/// F = −∫∇p dV = −b·p̂·i0, M = ∫ρ × (−∇p) dV = −(i1 × b)·p̂.
fn pressure_wrench(p: Cx, b: &Vector3<Cx>, i0: Cx, i1: &Vector3<Cx>) -> [Cx; 6] {
    let force = -b * (p * i0);
    let moment = -(i1.cross(b)) * p;
    [force.x, force.y, force.z, moment.x, moment.y, moment.z]
}

/// The highest power of the axial wave number kept in [`FroudeKrylovSeries`].
const SERIES_ORDER: usize = 40;

/// A body of revolution's Froude–Krylov integrals as power series of one complex number, for a vehicle that moves
/// (the run's waves, [`crate::engine`]): a pressure term's wave vector has b·b = 0, so a section's disc factor
/// D(q·R²) has q = −b_x², and i0, i1 (module docs) are entire functions of β = b_x alone:
/// i0 = Σ c0ₙ·βⁿ, i1 = (Σ c1ₙ·βⁿ, b_y·Σ c2ₙ·βⁿ, b_z·Σ c2ₙ·βⁿ), their coefficients summed once over the axial
/// quadrature. Evaluated by Horner's rule (the three series side by side) to the order where (|β|·reach)ⁿ/n! <
/// 10⁻¹⁴, they equal the quadrature of [`component_loads`] within 10⁻⁹ (tested) at a few multiplications per term.
#[derive(Debug, Clone, PartialEq)]
pub struct FroudeKrylovSeries {
    /// (c0ₙ, c1ₙ, c2ₙ) for n = 0..=[`SERIES_ORDER`].
    coefficients: [[f64; 3]; SERIES_ORDER + 1],
    /// The farthest station from the origin (m).
    reach_m: f64,
}

impl FroudeKrylovSeries {
    /// The series of `body`.
    pub fn new(body: &Revolution) -> Self {
        let mut coefficients = [[0.0; 3]; SERIES_ORDER + 1];
        let mut reach_m: f64 = 0.0;
        for &(x, w) in &body.nodes {
            reach_m = reach_m.max(x.abs());
            let r2 = (body.radius_m)(x).powi(2);
            let area = std::f64::consts::PI * r2 * w;
            // e^(βx) = Σ xʲβʲ/j!; D(−β²R²) = Σ (−R²/4)ᵐβ²ᵐ/(m!(m+1)!); D′(−β²R²) = ¼Σ (−R²/4)ᵐβ²ᵐ/(m!(m+2)!).
            let mut axial = [0.0; SERIES_ORDER + 1];
            axial[0] = 1.0;
            for j in 1..=SERIES_ORDER {
                axial[j] = axial[j - 1] * x / j as f64;
            }
            let (mut d, mut dd) = (1.0, 0.125);
            for m in 0..=SERIES_ORDER / 2 {
                if m > 0 {
                    d *= -r2 / 4.0 / (m as f64 * (m + 1) as f64);
                    dd *= -r2 / 4.0 / (m as f64 * (m + 2) as f64);
                }
                for (j, power) in axial[..=SERIES_ORDER - 2 * m].iter().enumerate() {
                    let n = j + 2 * m;
                    coefficients[n][0] += area * power * d;
                    coefficients[n][1] += area * x * power * d;
                    coefficients[n][2] += area * 2.0 * r2 * power * dd;
                }
            }
        }
        Self { coefficients, reach_m }
    }

    /// The Froude–Krylov wrench of one pressure term p̂·e^(b·ρ) (p̂ at the body's origin, `b` in body axes) (N, N·m).
    pub fn wrench(&self, p: Cx, b: &Vector3<Cx>) -> [Cx; 6] {
        self.wrench_to_order(p, b, self.order(b.x.norm()))
    }

    /// The order that holds at every attitude for a term of wave vector `a` (|b_x| ≤ |a|, its Hermitian norm:
    /// √2·k for a wave of wavenumber k).
    pub fn order_for(&self, a: &Vector3<Cx>) -> usize {
        self.order(a.norm())
    }

    /// [`FroudeKrylovSeries::wrench`] summed to `order` (from [`FroudeKrylovSeries::order_for`]).
    pub fn wrench_to_order(&self, p: Cx, b: &Vector3<Cx>, order: usize) -> [Cx; 6] {
        let beta = b.x;
        let zero = Cx::new(0.0, 0.0);
        let [i0, first, side] = self.coefficients[..=order]
            .iter()
            .rev()
            .fold([zero; 3], |[a, b, c], k| {
                [a * beta + k[0], b * beta + k[1], c * beta + k[2]]
            });
        let i1 = Vector3::new(first, b.y * side, b.z * side);
        pressure_wrench(p, b, i0, &i1)
    }

    /// The order where the series' terms fall below 10⁻¹⁴ of the first for |β| = `beta_rad_m` (at most
    /// [`SERIES_ORDER`]: wavelengths down to about the body's length).
    fn order(&self, beta_rad_m: f64) -> usize {
        let x = beta_rad_m * self.reach_m;
        let mut term = 1.0;
        for n in 1..=SERIES_ORDER {
            term *= x / n as f64;
            if term < 1e-14 {
                return n;
            }
        }
        SERIES_ORDER
    }

    /// The shortest wavelength whose series converges to rounding within [`SERIES_ORDER`] terms (m): k·reach ≤ 6,
    /// λ ≥ π·reach/3 (6⁴⁰/40! ≈ 2·10⁻¹⁷), about the body's half-length; far beyond the long-wave diffraction's
    /// domain (docs/waves.md), which the run's waves warn of no further.
    pub fn shortest_wavelength_m(&self) -> f64 {
        std::f64::consts::PI * self.reach_m / 3.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::waves::{wavenumber, Sea};

    const RHO: f64 = 1025.0;
    /// MSS's REMUS spheroid (reference `waves.md`, check numbers).
    const A: f64 = 0.8077;
    const B: f64 = 0.0959;

    fn phi(l: f64) -> f64 {
        if l.abs() < 1e-4 {
            return 1.0 - l * l / 10.0;
        }
        3.0 * (l.sin() - l * l.cos()) / l.powi(3)
    }

    fn psi(l: f64) -> f64 {
        if l.abs() < 1e-2 {
            return 0.2 - l * l / 70.0;
        }
        3.0 * ((3.0 - l * l) * l.sin() - 3.0 * l * l.cos()) / l.powi(5)
    }

    fn water() -> BodyWater {
        BodyWater {
            density_kg_m3: RHO,
            axial_added_mass_kg: 0.0,
            cross_flow_factor: 1.0,
        }
    }

    /// Held at `depth` heading north, a unit-amplitude wave of `period` toward `direction_deg`.
    fn loads(
        body: &Revolution,
        period: f64,
        direction_deg: f64,
        depth: f64,
        water_depth: Option<f64>,
    ) -> ComponentLoads {
        let sea = Sea::regular(2.0, period, direction_deg, water_depth).unwrap();
        let held = Held {
            position_m: Vector3::new(0.0, 0.0, depth),
            heading_rad: 0.0,
        };
        component_loads(&sea.components[0], water_depth, body, held, water())
    }

    #[test]
    fn the_spheroids_strips_give_its_closed_form_froude_krylov_heave_and_pitch() {
        // Head seas (β = 0, the wave toward north along the axis), periods 3–12 s, depths 1–10 m: within 1 % of
        // F = ρgkVΦ(ke)e^(−kz), M = ρgk²Ve²Ψ(ke)e^(−kz) (reference `waves.md`).
        let body = Revolution::spheroid(A, B);
        let volume = 4.0 / 3.0 * std::f64::consts::PI * A * B * B;
        assert!((body.volume_m3() / volume - 1.0).abs() < 1e-10, "{}", body.volume_m3());
        let e = (A * A - B * B).sqrt();
        for period in [3.0, 4.0, 6.0, 9.0, 12.0] {
            for depth in [1.0, 2.0, 5.0, 10.0] {
                let k = wavenumber(std::f64::consts::TAU / period, None);
                let l = loads(&body, period, 0.0, depth, None);
                let decay = (-k * depth).exp();
                let heave = RHO * 9.81 * k * volume * phi(k * e) * decay;
                let pitch = RHO * 9.81 * k * k * volume * e * e * psi(k * e) * decay;
                let (z, m) = (l.froude_krylov[2].norm(), l.froude_krylov[4].norm());
                assert!(
                    (z / heave - 1.0).abs() < 1e-6,
                    "T {period} z {depth}: heave {z} vs {heave}"
                );
                assert!(
                    (m / pitch - 1.0).abs() < 1e-6,
                    "T {period} z {depth}: pitch {m} vs {pitch}"
                );
            }
        }
    }

    #[test]
    fn the_exact_spheroids_diffraction_gives_the_reference_heave_with_lambs_added_mass() {
        // Lamb's k₂ = 0.9487 for the MSS spheroid (a/b = 8.42); with it the long-wave heave force tends to
        // (1 + k₂) times the Froude–Krylov force, and at 2 m, 6 s it is 54.5 N per metre of amplitude.
        let e = (1.0 - (B / A).powi(2)).sqrt();
        let k2 = crate::model::added_mass::spheroid_lateral_coefficient(e);
        assert!((k2 - 0.9487).abs() < 1e-4, "{k2}");
        let exact = BodyWater {
            cross_flow_factor: k2,
            ..water()
        };
        let body = Revolution::spheroid(A, B);
        let at = |period: f64| {
            let sea = Sea::regular(2.0, period, 0.0, None).unwrap();
            let held = Held {
                position_m: Vector3::new(0.0, 0.0, 2.0),
                heading_rad: 0.0,
            };
            component_loads(&sea.components[0], None, &body, held, exact)
        };
        let long = at(40.0);
        let ratio = (long.froude_krylov[2] + long.diffraction[2]).norm() / long.froude_krylov[2].norm();
        assert!((ratio - (1.0 + k2)).abs() < 1e-3, "{ratio}");
        let six = at(6.0);
        let heave = (six.froude_krylov[2] + six.diffraction[2]).norm();
        assert!((heave - 54.5).abs() < 0.1, "{heave} N");
        assert!((six.froude_krylov[2].norm() - 28.0).abs() < 0.06);
    }

    #[test]
    fn the_check_numbers_of_the_reference_per_metre_of_amplitude() {
        // ρV = 31.90 kg; head seas at 2 m: T = 6 s 28.0 N, T = 4 s 47.4 N; at 1 m, 6 s: 31.3 N.
        let body = Revolution::spheroid(A, B);
        assert!(
            (RHO * body.volume_m3() - 31.90).abs() < 0.01,
            "{}",
            RHO * body.volume_m3()
        );
        for (period, depth, newtons) in [(6.0, 2.0, 28.0), (4.0, 2.0, 47.4), (6.0, 1.0, 31.3), (4.0, 1.0, 61.0)] {
            let z = loads(&body, period, 0.0, depth, None).froude_krylov[2].norm();
            assert!((z - newtons).abs() < 0.06, "T {period} s at {depth} m: {z} N");
        }
    }

    #[test]
    fn in_beam_seas_any_body_of_revolution_has_the_centre_value_heave_and_the_depth_decay() {
        // ρ·g·k·V·A·e^(−kz) exactly for the REMUS hull; between 2 m and 4 m the ratio is e^(−2k).
        let hull = crate::model::vehicle::Vehicle::default_remus().hull;
        let body = Revolution::hull(&hull, hull.tail_x_m(), hull.nose_x_m);
        let k = wavenumber(std::f64::consts::TAU / 6.0, None);
        let volume = hull.volume_m3(hull.tail_x_m(), hull.nose_x_m);
        let at = |depth| loads(&body, 6.0, 90.0, depth, None).froude_krylov[2].norm();
        let expected = RHO * 9.81 * k * volume * (-2.0 * k).exp();
        assert!((at(2.0) / expected - 1.0).abs() < 1e-9, "{} vs {expected}", at(2.0));
        assert!((at(4.0) / at(2.0) / (-2.0 * k).exp() - 1.0).abs() < 1e-9);
        // Beam seas push sideways, not along: the surge force and the pitch moment vanish.
        let l = loads(&body, 6.0, 90.0, 2.0, None);
        assert!(l.froude_krylov[0].norm() < 1e-9 * at(2.0), "{:?}", l.froude_krylov);
    }

    #[test]
    fn long_waves_add_the_added_mass_to_the_heave_force_and_deep_water_is_the_long_depth_limit() {
        // ka ≪ 1 (T = 40 s): FK tends to ρV·a, diffraction to m_a·a with m_a = ρ∫πR² (strips): their ratio → 1.
        let body = Revolution::spheroid(A, B);
        let l = loads(&body, 40.0, 0.0, 2.0, None);
        let ratio = l.diffraction[2].norm() / l.froude_krylov[2].norm();
        assert!((ratio - 1.0).abs() < 1e-3, "{ratio}");
        // Water 1000 m deep is deep water for a 6 s wave (k·h ≈ 112).
        let deep = loads(&body, 6.0, 30.0, 2.0, None);
        let finite = loads(&body, 6.0, 30.0, 2.0, Some(1000.0));
        for k in 0..6 {
            assert!(
                (deep.froude_krylov[k] - finite.froude_krylov[k]).norm() < 1e-9 * (1.0 + deep.froude_krylov[k].norm())
            );
        }
        // In 5 m of water, beam seas (each term's section mean is its centre value): the heave force is
        // ρ·g·V·k·sinh(k(h − z))/cosh(kh), k from ω² = g·k·tanh(kh) (0.165 1/m at 6 s, against 0.112 deep).
        let shallow = loads(&body, 6.0, 90.0, 2.0, Some(5.0)).froude_krylov[2].norm();
        let k = wavenumber(std::f64::consts::TAU / 6.0, Some(5.0));
        assert!(
            (k - 0.165).abs() < 1e-3
                && (9.81 * k * (5.0 * k).tanh() - (std::f64::consts::TAU / 6.0).powi(2)).abs() < 1e-12
        );
        let expected = RHO * 9.81 * body.volume_m3() * k * (k * 3.0).sinh() / (k * 5.0).cosh();
        assert!((shallow / expected - 1.0).abs() < 1e-9, "{shallow} vs {expected}");
    }

    #[test]
    fn the_series_equals_the_quadrature_at_any_attitude_and_wavelength() {
        // Body-axes wave vectors of a deep-water term (b·b = 0) turned by heading, pitch and roll, for wavelengths
        // from 200 m down to the series' shortest: the series' wrench equals the section-by-section quadrature.
        let hull = crate::model::vehicle::Vehicle::default_remus().hull;
        let body = Revolution::hull(&hull, hull.tail_x_m(), hull.nose_x_m);
        let series = FroudeKrylovSeries::new(&body);
        let shortest = series.shortest_wavelength_m();
        assert!(shortest > 0.2 && shortest < 1.0, "{shortest}");
        for wavelength in [200.0, 56.2, 10.0, 3.0, 1.2 * shortest] {
            let k = std::f64::consts::TAU / wavelength;
            for (heading, pitch, roll) in [(0.0, 0.0, 0.0), (0.5, 0.2, 0.0), (-2.0, -0.4, 0.3), (1.3, 1.0, -1.0)] {
                let attitude = crate::model::conventions::AttitudeTrig::new(roll, pitch, heading);
                let body_from_world = attitude.world_from_body().transpose().map(|x| Cx::new(x, 0.0));
                let a = Vector3::new(Cx::new(0.0, -k * 0.6), Cx::new(0.0, -k * 0.8), Cx::new(-k, 0.0));
                let b = body_from_world * a;
                let p = Cx::new(300.0, -120.0);
                let (i0, i1, _, _) = body.integrals(&b);
                let exact = pressure_wrench(p, &b, i0, &i1);
                let fast = series.wrench(p, &b);
                let scale = exact.iter().map(|c| c.norm()).fold(0.0, f64::max);
                for (e, f) in exact.iter().zip(&fast) {
                    assert!((e - f).norm() < 1e-9 * scale, "λ {wavelength} m: {e} vs {f}");
                }
            }
        }
    }

    #[test]
    fn a_mirrored_wave_mirrors_the_loads() {
        // A wave toward 30° and one toward −30° on a body heading north: the same heave, opposite sway and yaw.
        let hull = crate::model::vehicle::Vehicle::default_remus().hull;
        let body = Revolution::hull(&hull, hull.tail_x_m(), hull.nose_x_m);
        let (p, s) = (loads(&body, 5.0, 30.0, 3.0, None), loads(&body, 5.0, -30.0, 3.0, None));
        let close = |a: Cx, b: Cx| (a - b).norm() < 1e-9 * (1.0 + a.norm());
        assert!(close(p.froude_krylov[2], s.froude_krylov[2]) && close(p.froude_krylov[1], -s.froude_krylov[1]));
        assert!(close(p.froude_krylov[5], -s.froude_krylov[5]) && close(p.froude_krylov[4], s.froude_krylov[4]));
    }
}
