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

/// A sea as a maneuver file's `[waves]` table or the `--waves` flag gives it: a regular wave (`height_m`,
/// `period_s`) or an irregular sea (`spectrum`, `hs_m`, `tp_s`, and optionally `gamma`, `spreading`, `seed`,
/// `components`), travelling toward `direction_deg` (clockwise from north, as a current's). The water's depth is
/// the run's seabed (`seabed_depth_m`; none: deep water).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeaState {
    /// A regular wave's height H (m, crest to trough; 0: still water).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_m: Option<f64>,
    /// A regular wave's period T (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period_s: Option<f64>,
    /// The direction the waves travel toward (deg clockwise from north; default 0).
    #[serde(default)]
    pub direction_deg: f64,
    /// An irregular sea's spectrum: `"pm"` (Pierson–Moskowitz) or `"jonswap"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spectrum: Option<String>,
    /// Significant height H_s (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hs_m: Option<f64>,
    /// Peak period T_p (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tp_s: Option<f64>,
    /// JONSWAP's peak enhancement γ (default 3.3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
    /// The directional spreading exponent s of cos^(2s) (none: long-crested).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spreading: Option<f64>,
    /// The seed of the phases and frequencies (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// The number of components (default [`DEFAULT_COMPONENTS`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub components: Option<usize>,
}

/// The keys of `--waves KEY=VALUE,…` and the [`SeaState`] fields they set.
pub const SEA_STATE_KEYS: [(&str, &str); 10] = [
    ("height", "height_m"),
    ("period", "period_s"),
    ("direction", "direction_deg"),
    ("spectrum", "spectrum"),
    ("hs", "hs_m"),
    ("tp", "tp_s"),
    ("gamma", "gamma"),
    ("spreading", "spreading"),
    ("seed", "seed"),
    ("components", "components"),
];

impl SeaState {
    /// Whether it is an irregular sea (a spectrum given).
    pub fn is_irregular(&self) -> bool {
        self.spectrum.is_some()
    }

    /// The sea in water `water_depth_m` deep (None: deep). Refused, naming the field: a regular wave without its
    /// height or period or with a spectrum's field; a spectrum other than `pm` or `jonswap`, without `hs_m` or
    /// `tp_s`, or with a regular wave's field or a `gamma` that is not JONSWAP's; and what [`Sea::regular`] and
    /// [`Sea::irregular`] refuse.
    pub fn sea(&self, water_depth_m: Option<f64>) -> Result<Sea, WaveError> {
        let missing = |field: &'static str, reason: &str| WaveError {
            field,
            value: String::new(),
            reason: reason.into(),
        };
        let Some(spectrum) = &self.spectrum else {
            for (given, field) in [
                (self.hs_m.is_some(), "hs_m"),
                (self.tp_s.is_some(), "tp_s"),
                (self.gamma.is_some(), "gamma"),
                (self.spreading.is_some(), "spreading"),
                (self.seed.is_some(), "seed"),
                (self.components.is_some(), "components"),
            ] {
                if given {
                    return Err(missing(
                        field,
                        "belongs to an irregular sea: give its spectrum (pm or jonswap)",
                    ));
                }
            }
            let height = self
                .height_m
                .ok_or_else(|| missing("height_m", "missing: a regular wave needs its height and period"))?;
            let period = self
                .period_s
                .ok_or_else(|| missing("period_s", "missing: a regular wave needs its height and period"))?;
            return Sea::regular(height, period, self.direction_deg, water_depth_m);
        };
        for (given, field) in [
            (self.height_m.is_some(), "height_m"),
            (self.period_s.is_some(), "period_s"),
        ] {
            if given {
                return Err(missing(
                    field,
                    "belongs to a regular wave: an irregular sea takes hs and tp",
                ));
            }
        }
        let spectrum = match spectrum.as_str() {
            "pm" => {
                if self.gamma.is_some() {
                    return Err(missing("gamma", "belongs to the jonswap spectrum, not pm"));
                }
                Spectrum::PiersonMoskowitz
            }
            "jonswap" => Spectrum::Jonswap {
                gamma: self.gamma.unwrap_or(3.3),
            },
            other => {
                return Err(WaveError {
                    field: "spectrum",
                    value: format!("{other:?}"),
                    reason: "allowed: pm or jonswap".into(),
                })
            }
        };
        let irregular = IrregularSea {
            spectrum,
            significant_height_m: self
                .hs_m
                .ok_or_else(|| missing("hs_m", "missing: an irregular sea needs hs and tp"))?,
            peak_period_s: self
                .tp_s
                .ok_or_else(|| missing("tp_s", "missing: an irregular sea needs hs and tp"))?,
            direction_deg: self.direction_deg,
            spreading: self.spreading,
            seed: self.seed.unwrap_or(1),
            components: self.components.unwrap_or(DEFAULT_COMPONENTS),
        };
        Sea::irregular(&irregular, water_depth_m)
    }

    /// Reads `KEY=VALUE,…` (the keys of [`SEA_STATE_KEYS`]): `height=1,period=6,direction=90` or
    /// `spectrum=jonswap,hs=1.5,tp=7,seed=3`; the error names the key.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut table = toml::Table::new();
        for pair in text.split(',') {
            let (key, value) = pair
                .split_once('=')
                .ok_or_else(|| format!("`{pair}`: expected KEY=VALUE (e.g. height=1,period=6)"))?;
            let key = key.trim();
            let value = value.trim();
            let (_, field) = SEA_STATE_KEYS.iter().find(|(k, _)| *k == key).ok_or_else(|| {
                let keys: Vec<&str> = SEA_STATE_KEYS.iter().map(|(k, _)| *k).collect();
                format!("`{key}` is not a key: expected one of {}", keys.join(", "))
            })?;
            if table.contains_key(*field) {
                return Err(format!("{key} is given twice"));
            }
            let parsed = match *field {
                "spectrum" => toml::Value::String(value.to_string()),
                "seed" | "components" => toml::Value::Integer(
                    value
                        .parse::<i64>()
                        .ok()
                        .filter(|n| *n >= 0)
                        .ok_or_else(|| format!("{key} `{value}`: expected a whole number ≥ 0"))?,
                ),
                _ => toml::Value::Float(
                    value
                        .parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| format!("{key} `{value}`: not a finite number"))?,
                ),
            };
            table.insert(field.to_string(), parsed);
        }
        let state: Self = table.try_into().map_err(|e: toml::de::Error| e.message().to_string())?;
        state.sea(None).map_err(|e| {
            let key = SEA_STATE_KEYS
                .iter()
                .find(|(_, f)| *f == e.field)
                .map_or(e.field, |(k, _)| *k);
            format!(
                "{key}{}: {}",
                if e.value.is_empty() {
                    String::new()
                } else {
                    format!(" {}", e.value)
                },
                e.reason
            )
        })?;
        Ok(state)
    }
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

/// One harmonic-exponential term of a sea's undisturbed dynamic pressure per unit density (m²/s²): p/ρ =
/// Re(c·e^(a·r)·e^(i(ωt + ε))), with r in NED (m) and a·a = 0 ([`WaveComponent::pressure_terms`]). The flow
/// follows from the linearised Euler equation ∂u/∂t = −∇p/ρ: û = i·a·(p̂/ρ)/ω.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressureTerm {
    /// The real coefficient c = g·A·(the term's weight) (m²/s²).
    pub coefficient_m2_s2: f64,
    /// The complex wave vector a (1/m).
    pub wave_vector: Vector3<Cx>,
    /// ω (rad/s).
    pub angular_frequency_rad_s: f64,
    /// ε (rad).
    pub phase_rad: f64,
}

impl PressureTerm {
    /// p̂/ρ at NED position `r_m` and time `t_s`, the time's phase included (m²/s²): p/ρ is its real part.
    pub fn kinematic_pressure(&self, r_m: &Vector3<f64>, t_s: f64) -> Cx {
        let a = &self.wave_vector;
        let exponent =
            a.x * r_m.x + a.y * r_m.y + a.z * r_m.z + Cx::new(0.0, self.angular_frequency_rad_s * t_s + self.phase_rad);
        exponent.exp() * self.coefficient_m2_s2
    }

    /// The water's complex velocity û = i·a·(p̂/ρ)/ω for a kinematic pressure `p` at the point (m/s, NED).
    pub fn velocity(&self, p: Cx) -> Vector3<Cx> {
        self.wave_vector * (Cx::new(0.0, 1.0) * p / self.angular_frequency_rad_s)
    }
}

impl Sea {
    /// Every component's pressure terms, flattened (the run's waves sum them at each instant).
    pub fn terms(&self) -> Vec<PressureTerm> {
        self.components
            .iter()
            .flat_map(|c| {
                c.pressure_terms(self.water_depth_m)
                    .into_iter()
                    .map(move |(weight, a)| PressureTerm {
                        coefficient_m2_s2: GRAVITY_M_S2 * c.amplitude_m * weight,
                        wave_vector: a,
                        angular_frequency_rad_s: c.angular_frequency_rad_s,
                        phase_rad: c.phase_rad,
                    })
            })
            .collect()
    }

    /// The undisturbed water's velocity (m/s) and local acceleration ∂u/∂t (m/s²) in NED at `r_m`, time `t_s`.
    pub fn flow_at(&self, r_m: &Vector3<f64>, t_s: f64) -> (Vector3<f64>, Vector3<f64>) {
        let (mut velocity, mut acceleration) = (Vector3::zeros(), Vector3::zeros());
        for term in self.terms() {
            let u = term.velocity(term.kinematic_pressure(r_m, t_s));
            velocity += u.map(|c| c.re);
            acceleration += u.map(|c| (c * Cx::new(0.0, term.angular_frequency_rad_s)).re);
        }
        (velocity, acceleration)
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
    fn the_flow_is_airys_and_obeys_the_euler_equation() {
        // Deep water, a 1 m high 6 s wave toward north, at 3 m depth: u = ωA·e^(−kz)·cos θ along the travel and
        // w (down) = ωA·e^(−kz)·sin θ (Airy: up is −ωA·e^(kz_up)·sin θ, and ∂η/∂t is the surface's up velocity).
        let sea = Sea::regular(1.0, 6.0, 0.0, None).unwrap();
        let c = sea.components[0];
        let (w, k, a) = (c.angular_frequency_rad_s, c.wavenumber_rad_m, c.amplitude_m);
        for t in [0.0, 0.7, 2.1, 4.4] {
            let r = Vector3::new(5.0, -3.0, 3.0);
            let theta = c.phase_at(r.x, r.y, t);
            let (u, acc) = sea.flow_at(&r, t);
            let scale = w * a * (-k * 3.0).exp();
            assert!((u.x - scale * theta.cos()).abs() < 1e-12, "{u:?}");
            assert!(u.y.abs() < 1e-12 && (u.z - scale * theta.sin()).abs() < 1e-12, "{u:?}");
            // ∂u/∂t = −∇p/ρ, the gradient by central differences of p/ρ = Re(Σ p̂/ρ).
            let p = |r: Vector3<f64>| -> f64 { sea.terms().iter().map(|term| term.kinematic_pressure(&r, t).re).sum() };
            for axis in 0..3 {
                let mut step = Vector3::zeros();
                step[axis] = 1e-4;
                let gradient = (p(r + step) - p(r - step)) / 2e-4;
                assert!(
                    (acc[axis] + gradient).abs() < 1e-6,
                    "axis {axis}: {} vs {}",
                    acc[axis],
                    -gradient
                );
            }
            // The surface rises at the water's up velocity there (z = 0, linear theory).
            let up = -sea.flow_at(&Vector3::new(r.x, r.y, 0.0), t).0.z;
            let rise = (sea.elevation_m(r.x, r.y, t + 1e-5) - sea.elevation_m(r.x, r.y, t - 1e-5)) / 2e-5;
            assert!((up - rise).abs() < 1e-6, "{up} vs {rise}");
        }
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
