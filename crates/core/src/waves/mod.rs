//! Linear (Airy) waves near the surface (reference `waves.md`): the sea as a sum of regular components, each with
//! its dispersion relation ω² = g·k·tanh(k·h), and the undisturbed flow under them, written as sums of harmonic
//! exponentials P̂·e^(a·r) (a complex wave vector with a·a = 0) so that the loads on a body of revolution
//! ([`loads`]) are integrated exactly, section by section.
//!
//! Conventions: NED (x north, y east, z down, z = 0 the mean surface); a component travels toward the direction χ
//! (clockwise from north, as a current's); its phase θ = ω·t − k·(x·cos χ + y·sin χ) + ε and its surface elevation
//! (up) η = A·cos θ.

pub mod loads;

use nalgebra::{Complex, Vector3};
use rand::{Rng, SeedableRng};

/// Gravity g (m/s²), as the vehicle model's weight uses it.
pub const GRAVITY_M_S2: f64 = 9.81;
/// The steepest regular wave that does not break: H/λ ≤ 1/7 (reference `waves.md`, the breaking limit).
pub const MAX_STEEPNESS: f64 = 1.0 / 7.0;
/// The components of an irregular sea (reference `waves.md`; the benchmark sea has 50).
pub const DEFAULT_COMPONENTS: usize = 50;
/// The frequency band an irregular sea's components cover, as multiples of the peak frequency ω_p: [0.5, 3]·ω_p
/// holds more than 99 % of a Pierson–Moskowitz spectrum's energy.
pub const BAND_OF_PEAK: (f64, f64) = (0.5, 3.0);

/// A complex number (the loads' and the field's amplitudes).
pub type Cx = Complex<f64>;

/// One regular component of a sea.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveComponent {
    /// Amplitude A (m): half the height.
    pub amplitude_m: f64,
    /// Angular frequency ω (rad/s).
    pub angular_frequency_rad_s: f64,
    /// Wavenumber k (rad/m), from the dispersion relation.
    pub wavenumber_rad_m: f64,
    /// Direction of travel χ (rad, clockwise from north).
    pub direction_rad: f64,
    /// Phase ε (rad).
    pub phase_rad: f64,
}

/// A spectrum of an irregular sea.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spectrum {
    /// Pierson–Moskowitz: S(ω) = (5/16)·H_s²·ω_p⁴·ω⁻⁵·exp(−(5/4)(ω_p/ω)⁴).
    PiersonMoskowitz,
    /// JONSWAP: S_PM·γ^r·(1 − 0.287·ln γ), r = exp(−(ω − ω_p)²/(2σ²ω_p²)), σ = 0.07 (ω ≤ ω_p) or 0.09
    /// (DNV-RP-C205 §3.5.5).
    Jonswap {
        /// Peak enhancement γ (1 to 7; 3.3 typical).
        gamma: f64,
    },
}

impl Spectrum {
    /// The spectral density S(ω) (m²·s/rad) of a sea of significant height `hs_m` and peak frequency `wp`.
    pub fn density(&self, hs_m: f64, wp: f64, w: f64) -> f64 {
        let pm = 5.0 / 16.0 * hs_m * hs_m * wp.powi(4) * w.powi(-5) * (-1.25 * (wp / w).powi(4)).exp();
        match *self {
            Self::PiersonMoskowitz => pm,
            Self::Jonswap { gamma } => {
                let sigma = if w <= wp { 0.07 } else { 0.09 };
                let r = (-(w - wp).powi(2) / (2.0 * sigma * sigma * wp * wp)).exp();
                pm * gamma.powf(r) * (1.0 - 0.287 * gamma.ln())
            }
        }
    }
}

/// An irregular sea's definition: its spectrum, significant height, peak period, mean direction, directional
/// spreading and seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IrregularSea {
    /// The spectrum.
    pub spectrum: Spectrum,
    /// Significant height H_s (m).
    pub significant_height_m: f64,
    /// Peak period T_p (s).
    pub peak_period_s: f64,
    /// Mean direction of travel (deg, clockwise from north).
    pub direction_deg: f64,
    /// Spreading exponent s of D(θ) ∝ cos^(2s)(θ − θ̄) for |θ − θ̄| < 90° (None: long-crested).
    pub spreading: Option<f64>,
    /// The seed of the phases, the frequencies within their bins and the directions.
    pub seed: u64,
    /// The number of components.
    pub components: usize,
}

/// Why a sea cannot be: the field named, the value given, what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} {value}: {reason}")]
pub struct WaveError {
    /// The field (`waves.height_m`).
    pub field: &'static str,
    /// The value given.
    pub value: String,
    /// What is wrong and what is allowed.
    pub reason: String,
}

fn refuse(field: &'static str, value: f64, reason: impl Into<String>) -> WaveError {
    WaveError {
        field,
        value: crate::model::vehicle::exact_number(value),
        reason: reason.into(),
    }
}

/// The wavenumber k (rad/m) of angular frequency `w` (rad/s) in water `depth_m` deep (None: deep water), from
/// ω² = g·k·tanh(k·h) by Newton's method from the deep-water k = ω²/g (reference `waves.md`, dispersion).
pub fn wavenumber(w: f64, depth_m: Option<f64>) -> f64 {
    let deep = w * w / GRAVITY_M_S2;
    let Some(h) = depth_m else {
        return deep;
    };
    // f(k) = g·k·tanh(kh) − ω², increasing and convex in k: Newton from above the root converges monotonically.
    let mut k = deep.max(w / (GRAVITY_M_S2 * h).sqrt());
    for _ in 0..100 {
        let t = (k * h).tanh();
        let f = GRAVITY_M_S2 * k * t - w * w;
        let df = GRAVITY_M_S2 * (t + k * h * (1.0 - t * t));
        let step = f / df;
        k -= step;
        if step.abs() <= 1e-14 * k {
            break;
        }
    }
    k
}

/// The sea: its components and the water's depth (None: deep water).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sea {
    /// The regular components (none: still water).
    pub components: Vec<WaveComponent>,
    /// The water's depth h (m; None: deep water).
    pub water_depth_m: Option<f64>,
}

impl Sea {
    /// One regular wave of `height_m` (crest to trough), `period_s`, travelling toward `direction_deg`, in water
    /// `water_depth_m` deep (None: deep); a height of 0 is still water. Refused: a height or depth that is not a
    /// finite number ≥ 0 (> 0 for the depth), a period ≤ 0, a wave steeper than H/λ = 1/7 (it breaks).
    pub fn regular(
        height_m: f64,
        period_s: f64,
        direction_deg: f64,
        water_depth_m: Option<f64>,
    ) -> Result<Self, WaveError> {
        if !(height_m.is_finite() && height_m >= 0.0) {
            return Err(refuse(
                "height_m",
                height_m,
                "allowed: a height of 0 m (still water) or more",
            ));
        }
        if !(period_s.is_finite() && period_s > 0.0) {
            return Err(refuse("period_s", period_s, "allowed: more than 0 s"));
        }
        if !direction_deg.is_finite() {
            return Err(refuse("direction_deg", direction_deg, "not a finite number"));
        }
        check_depth(water_depth_m)?;
        if height_m == 0.0 {
            return Ok(Self {
                components: Vec::new(),
                water_depth_m,
            });
        }
        let w = std::f64::consts::TAU / period_s;
        let k = wavenumber(w, water_depth_m);
        let steepness = height_m * k / std::f64::consts::TAU;
        if steepness > MAX_STEEPNESS {
            return Err(refuse(
                "height_m",
                height_m,
                format!(
                    "too steep for a wave of period {} s: H/λ = {} over the breaking limit 1/7 (λ = {} m: at most {} \
                     m high; or a longer period)",
                    crate::model::vehicle::short_number(period_s),
                    crate::model::vehicle::short_number(steepness),
                    crate::model::vehicle::short_number(std::f64::consts::TAU / k),
                    crate::model::vehicle::short_number(MAX_STEEPNESS * std::f64::consts::TAU / k)
                ),
            ));
        }
        Ok(Self {
            components: vec![WaveComponent {
                amplitude_m: 0.5 * height_m,
                angular_frequency_rad_s: w,
                wavenumber_rad_m: k,
                direction_rad: direction_deg.to_radians(),
                phase_rad: 0.0,
            }],
            water_depth_m,
        })
    }

    /// An irregular sea: `sea.components` components over [`BAND_OF_PEAK`]·ω_p in equal bins, each at a frequency
    /// drawn uniformly within its bin (so that the sum does not repeat every 2π/Δω), with amplitude
    /// A_i = √(2·S(ω_i)·Δω) and a uniform random phase; with spreading, each its own direction drawn from
    /// cos^(2s)(θ − θ̄) by rejection. Refused: a height ≤ 0 (no energy), a period ≤ 0, γ outside [1, 7], a
    /// spreading exponent outside (0, 100], no components or more than 1000.
    pub fn irregular(sea: &IrregularSea, water_depth_m: Option<f64>) -> Result<Self, WaveError> {
        let hs = sea.significant_height_m;
        if !(hs.is_finite() && hs > 0.0) {
            return Err(refuse(
                "hs_m",
                hs,
                "allowed: more than 0 m (a spectrum with no energy is still water)",
            ));
        }
        let tp = sea.peak_period_s;
        if !(tp.is_finite() && tp > 0.0) {
            return Err(refuse("tp_s", tp, "allowed: more than 0 s"));
        }
        if !sea.direction_deg.is_finite() {
            return Err(refuse("direction_deg", sea.direction_deg, "not a finite number"));
        }
        if let Spectrum::Jonswap { gamma } = sea.spectrum {
            if !(1.0..=7.0).contains(&gamma) {
                return Err(refuse(
                    "gamma",
                    gamma,
                    "allowed: [1, 7] (3.3 typical; 1 is Pierson–Moskowitz)",
                ));
            }
        }
        if let Some(s) = sea.spreading {
            if !(s > 0.0 && s <= 100.0) {
                return Err(refuse(
                    "spreading",
                    s,
                    "allowed: (0, 100] (cos^(2s); larger is narrower)",
                ));
            }
        }
        if !(1..=1000).contains(&sea.components) {
            return Err(refuse("components", sea.components as f64, "allowed: 1 to 1000"));
        }
        check_depth(water_depth_m)?;
        let mut rng = rand::rngs::StdRng::seed_from_u64(sea.seed);
        let wp = std::f64::consts::TAU / tp;
        let (lo, hi) = (BAND_OF_PEAK.0 * wp, BAND_OF_PEAK.1 * wp);
        let dw = (hi - lo) / sea.components as f64;
        let mean = sea.direction_deg.to_radians();
        let components = (0..sea.components)
            .map(|i| {
                let w = lo + (i as f64 + rng.random::<f64>()) * dw;
                let direction_rad = match sea.spreading {
                    None => mean,
                    Some(s) => loop {
                        let offset = (rng.random::<f64>() - 0.5) * std::f64::consts::PI;
                        if rng.random::<f64>() <= offset.cos().powf(2.0 * s) {
                            break mean + offset;
                        }
                    },
                };
                WaveComponent {
                    amplitude_m: (2.0 * sea.spectrum.density(hs, wp, w) * dw).sqrt(),
                    angular_frequency_rad_s: w,
                    wavenumber_rad_m: wavenumber(w, water_depth_m),
                    direction_rad,
                    phase_rad: rng.random::<f64>() * std::f64::consts::TAU,
                }
            })
            .collect();
        Ok(Self {
            components,
            water_depth_m,
        })
    }

    /// Whether the water is still (no component).
    pub fn is_calm(&self) -> bool {
        self.components.is_empty()
    }

    /// The surface elevation η (m, up) at the north, east position `(x_m, y_m)` and time `t_s`.
    pub fn elevation_m(&self, x_m: f64, y_m: f64, t_s: f64) -> f64 {
        self.components
            .iter()
            .map(|c| c.amplitude_m * c.phase_at(x_m, y_m, t_s).cos())
            .sum()
    }
}

fn check_depth(water_depth_m: Option<f64>) -> Result<(), WaveError> {
    match water_depth_m {
        Some(h) if !(h.is_finite() && h > 0.0) => Err(refuse("water_depth_m", h, "allowed: more than 0 m")),
        _ => Ok(()),
    }
}

impl WaveComponent {
    /// The phase θ = ω·t − k·(x·cos χ + y·sin χ) + ε at a north, east position and a time (rad).
    pub fn phase_at(&self, x_m: f64, y_m: f64, t_s: f64) -> f64 {
        let (s, c) = self.direction_rad.sin_cos();
        self.angular_frequency_rad_s * t_s - self.wavenumber_rad_m * (x_m * c + y_m * s) + self.phase_rad
    }

    /// The undisturbed dynamic pressure of this component per unit ρ·g·A as a sum of harmonic exponentials: terms
    /// (c, a) with p̂(r) = ρ·g·A·Σ c·e^(a·r) (r in NED, m), so that p = Re(p̂·e^(i(ωt + ε))). Deep water: one term,
    /// a = (−ik·cos χ, −ik·sin χ, −k); depth h: cosh(k(h − z))/cosh(kh) = c₊·e^(−kz) + c₋·e^(kz) with
    /// c₊ = 1/(1 + e^(−2kh)), c₋ = e^(−2kh)/(1 + e^(−2kh)) (reference `waves.md`, the finite-depth forms).
    pub fn pressure_terms(&self, water_depth_m: Option<f64>) -> Vec<(f64, Vector3<Cx>)> {
        let k = self.wavenumber_rad_m;
        let (s, c) = self.direction_rad.sin_cos();
        let horizontal =
            |vertical: f64| Vector3::new(Cx::new(0.0, -k * c), Cx::new(0.0, -k * s), Cx::new(vertical, 0.0));
        match water_depth_m {
            None => vec![(1.0, horizontal(-k))],
            Some(h) => {
                let e = (-2.0 * k * h).exp();
                vec![(1.0 / (1.0 + e), horizontal(-k)), (e / (1.0 + e), horizontal(k))]
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sea_that_cannot_be_is_refused_naming_its_field() {
        assert_eq!(Sea::regular(-1.0, 6.0, 0.0, None).unwrap_err().field, "height_m");
        assert_eq!(Sea::regular(1.0, 0.0, 0.0, None).unwrap_err().field, "period_s");
        assert_eq!(
            Sea::regular(1.0, 6.0, f64::NAN, None).unwrap_err().field,
            "direction_deg"
        );
        // H/λ > 1/7: a 2 s wave is 6.24 m long, so 1 m high is too steep.
        let steep = Sea::regular(1.0, 2.0, 0.0, None).unwrap_err();
        assert!(steep.field == "height_m" && steep.reason.contains("1/7"), "{steep}");
        assert!(Sea::regular(0.0, 6.0, 0.0, None).unwrap().is_calm());
        assert_eq!(
            Sea::regular(1.0, 6.0, 0.0, Some(0.0)).unwrap_err().field,
            "water_depth_m"
        );
    }

    #[test]
    fn an_irregular_sea_holds_its_spectrums_energy_and_is_seeded() {
        // m0 = Σ A²/2 = H_s²/16 less the tails outside [0.5, 3]·ω_p (under 1 % for Pierson–Moskowitz).
        for spectrum in [Spectrum::PiersonMoskowitz, Spectrum::Jonswap { gamma: 3.3 }] {
            let spec = IrregularSea {
                spectrum,
                significant_height_m: 2.0,
                peak_period_s: 8.0,
                direction_deg: 45.0,
                spreading: Some(2.0),
                seed: 7,
                components: 200,
            };
            let sea = Sea::irregular(&spec, None).unwrap();
            let m0: f64 = sea.components.iter().map(|c| 0.5 * c.amplitude_m.powi(2)).sum();
            assert!((m0 / 0.25 - 1.0).abs() < 0.03, "{spectrum:?}: m0 {m0}");
            assert_eq!(sea, Sea::irregular(&spec, None).unwrap());
            assert_ne!(sea, Sea::irregular(&IrregularSea { seed: 8, ..spec }, None).unwrap());
            assert!(sea
                .components
                .iter()
                .all(|c| (c.direction_rad - 45f64.to_radians()).abs() < 0.5 * std::f64::consts::PI));
        }
        let none = IrregularSea {
            spectrum: Spectrum::PiersonMoskowitz,
            significant_height_m: 0.0,
            peak_period_s: 8.0,
            direction_deg: 0.0,
            spreading: None,
            seed: 1,
            components: 50,
        };
        assert_eq!(Sea::irregular(&none, None).unwrap_err().field, "hs_m");
    }
}
