//! The virtual towing tank: captive-model tests on the nonlinear model (reference
//! `captive-tests-identification.md`; ITTC 7.5-02-06-02). The vehicle rides a carriage at its straight-run trim
//! (speed U; for the vertical tests the 6-DOF trim's pitch, heave velocity and stern planes), its motion prescribed
//! (nothing integrated); a dynamometer reads the loads ([`dynamometer`]) and one documented analysis turns them into
//! derivatives ([`fit`]): static tests by a least-squares polynomial, the planar motion mechanism (PMM) by the first
//! harmonic over whole cycles. Each derivative is given beside the model's own value in the same convention.
//!
//! | test | prescribed (about the trim) | derivatives |
//! |---|---|---|
//! | `static-drift` | β swept: u = U cos β, v = U sin β | Y_v, N_v |
//! | `static-rudder` | δr swept | Y_delta_r, N_delta_r |
//! | `static-fin` | the dorsal fin's angle δd swept (fin erected) | Y_delta_d, N_delta_d |
//! | `rotating-arm` | r swept at v = 0 (r′ = rL/U) | Y_r, N_r |
//! | `static-pitch` | angle of attack α swept at the trim's surge speed: w = w0 + u0·tan α | Z_w, M_w |
//! | `static-stern-planes` | δs swept | Z_delta_s, M_delta_s |
//! | `pure-sway` | y = a sin ωt: v = aω cos ωt | Y_v, N_v; Yvdot, Nvdot |
//! | `pure-yaw` | ψ = ψ₀ sin ωt, v = 0: r = ψ₀ω cos ωt | Y_r, N_r; Yrdot, Nrdot |
//! | `pure-heave` | z = a sin ωt: w = aω cos ωt | Z_w, M_w; Zwdot, Mwdot |
//! | `pure-pitch` | θ = θ₀ sin ωt, w as trimmed: q = θ₀ω cos ωt | Z_q, M_q; Zqdot, Mqdot |

pub mod dynamometer;
pub mod fit;
pub mod waves;

use std::collections::BTreeMap;

use serde::Serialize;

use crate::analysis::stability::Stability;
use crate::analysis::trim::{straight_run, Trim, TrimError};
use crate::model::forces::Controls;
use crate::model::motion::{Dof, Model, State};
use dynamometer::{Convention, Motion};

/// One captive test (serialised by its key, `pure-sway`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TankTest {
    /// Drift angle β swept.
    StaticDrift,
    /// Rudder angle swept.
    StaticRudder,
    /// The dorsal fin's angle swept.
    StaticFin,
    /// Yaw rate swept on a rotating arm.
    RotatingArm,
    /// Angle of attack swept.
    StaticPitch,
    /// Stern-plane angle swept.
    StaticSternPlanes,
    /// PMM: sinusoidal sway.
    PureSway,
    /// PMM: sinusoidal yaw with the model tangent to its path.
    PureYaw,
    /// PMM: sinusoidal heave.
    PureHeave,
    /// PMM: sinusoidal pitch with the model tangent to its path.
    PurePitch,
}

impl TankTest {
    /// Every test, in the order of the command line's list.
    pub const ALL: [TankTest; 10] = [
        TankTest::StaticDrift,
        TankTest::StaticRudder,
        TankTest::StaticFin,
        TankTest::RotatingArm,
        TankTest::StaticPitch,
        TankTest::StaticSternPlanes,
        TankTest::PureSway,
        TankTest::PureYaw,
        TankTest::PureHeave,
        TankTest::PurePitch,
    ];

    /// The test's name on the command line and in the JSON (`static-drift`, …).
    pub fn key(self) -> &'static str {
        match self {
            TankTest::StaticDrift => "static-drift",
            TankTest::StaticRudder => "static-rudder",
            TankTest::StaticFin => "static-fin",
            TankTest::RotatingArm => "rotating-arm",
            TankTest::StaticPitch => "static-pitch",
            TankTest::StaticSternPlanes => "static-stern-planes",
            TankTest::PureSway => "pure-sway",
            TankTest::PureYaw => "pure-yaw",
            TankTest::PureHeave => "pure-heave",
            TankTest::PurePitch => "pure-pitch",
        }
    }

    /// The test of a key ([`TankTest::key`]).
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|t| t.key() == key)
    }

    /// What it does and what it gives, in a line.
    pub fn description(self) -> &'static str {
        match self {
            TankTest::StaticDrift => "drift angle β swept (Y_v, N_v)",
            TankTest::StaticRudder => "rudder angle swept (Y_delta_r, N_delta_r)",
            TankTest::StaticFin => "the dorsal fin's angle swept, the fin erected (Y_delta_d, N_delta_d)",
            TankTest::RotatingArm => {
                "yaw rate swept on a rotating arm (Y_r, N_r; with --drift, at a drift angle, and Y_r_abs_v, N_r_abs_v)"
            }
            TankTest::StaticPitch => "angle of attack swept (Z_w, M_w)",
            TankTest::StaticSternPlanes => "stern-plane angle swept (Z_delta_s, M_delta_s)",
            TankTest::PureSway => "PMM pure sway (Y_v, N_v, Yvdot, Nvdot)",
            TankTest::PureYaw => "PMM pure yaw (Y_r, N_r, Yrdot, Nrdot)",
            TankTest::PureHeave => "PMM pure heave (Z_w, M_w, Zwdot, Mwdot)",
            TankTest::PurePitch => "PMM pure pitch (Z_q, M_q, Zqdot, Mqdot)",
        }
    }

    /// Whether it is a PMM test (harmonic motion), else a static one (a sweep of conditions).
    pub fn is_dynamic(self) -> bool {
        matches!(
            self,
            TankTest::PureSway | TankTest::PureYaw | TankTest::PureHeave | TankTest::PurePitch
        )
    }

    /// Whether it is in the vertical plane (about the 6-DOF trim).
    pub fn is_vertical(self) -> bool {
        matches!(
            self,
            TankTest::StaticPitch | TankTest::StaticSternPlanes | TankTest::PureHeave | TankTest::PurePitch
        )
    }

    /// The default half-range of a static sweep, in its unit (deg; r′ for the rotating arm).
    pub fn default_range(self) -> f64 {
        match self {
            TankTest::RotatingArm => 0.05,
            TankTest::StaticRudder | TankTest::StaticFin | TankTest::StaticSternPlanes => 3.0,
            _ => 2.0,
        }
    }
}

/// Greatest half-range of a static angle sweep (deg): beyond it every fin stalls and the hull's cross-flow
/// dominates, so a polynomial fit no longer gives the slope at zero.
pub const MAX_ANGLE_DEG: f64 = 20.0;

/// Greatest half-range of the rotating arm's r′ = rL/U.
pub const MAX_R_PRIME: f64 = 1.0;

/// Fastest PMM frequency (Hz): ω′ = ωL/U of about 40 for the default vehicle, far past any tank's.
pub const MAX_FREQUENCY_HZ: f64 = 10.0;

/// A captive test's settings. `None` takes the test's default (inside the accurate envelope of Ardeshiri et al.
/// 2020 for the PMM: sway and heave amplitude 0.01 m ≈ 0.0075 L at 0.025 Hz; yaw and pitch a path amplitude of
/// 0.01 m at ω′ = ωL/U = 1, where the cross-flow drag's r|r| adds under 1 % to the in-phase moment).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankSpec {
    /// The test.
    pub test: TankTest,
    /// The carriage speed U (m/s); the vehicle's steady speed where `None`.
    pub speed_m_s: Option<f64>,
    /// What the dynamometer's reading includes.
    pub convention: Convention,
    /// Static tests: the half-range of the swept variable (deg; r′ for the rotating arm).
    pub range: Option<f64>,
    /// Static tests: the number of conditions (at least 5, odd ones include zero).
    pub points: usize,
    /// PMM: the amplitude of the path (m): sway or heave, or the lateral excursion whose tangent gives ψ₀ = aω/U.
    pub amplitude_m: Option<f64>,
    /// PMM: the frequency (Hz).
    pub frequency_hz: Option<f64>,
    /// PMM: whole cycles analysed.
    pub cycles: usize,
    /// PMM: readings per cycle.
    pub samples_per_cycle: usize,
    /// Rotating arm: a drift angle β held on the arm (deg, + to starboard, at most 20° either way): the yaw-rate
    /// derivatives at that drift, and the cross terms `Y_r_abs_v`, `N_r_abs_v` (their change per |v| from β = 0).
    pub drift_deg: Option<f64>,
}

impl TankSpec {
    /// The test with every default.
    pub fn new(test: TankTest) -> Self {
        Self {
            test,
            speed_m_s: None,
            convention: Convention::Hydrodynamic,
            range: None,
            points: 21,
            amplitude_m: None,
            frequency_hz: None,
            cycles: 3,
            samples_per_cycle: 200,
            drift_deg: None,
        }
    }
}

/// Why a captive test cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TankError {
    /// A setting out of its range, named by its field (`range`, `amplitude_m`, …).
    #[error("{field} {value}: {reason}")]
    Setting {
        /// The field.
        field: &'static str,
        /// Its value, as given.
        value: String,
        /// Why it is refused.
        reason: String,
    },
    /// The carriage's straight run cannot be trimmed.
    #[error(transparent)]
    Trim(#[from] TrimError),
    /// The readings give no finite value of a derivative: the motion too small or too fast to measure.
    #[error("the readings give no finite {derivative}: the motion is too small or too fast to measure")]
    NotFinite {
        /// The derivative.
        derivative: &'static str,
    },
}

/// A refused setting, its value as given (in exponent form when very large or small).
fn refuse(field: &'static str, value: f64, reason: impl Into<String>) -> TankError {
    let value = if value != 0.0 && !(1e-4..1e6).contains(&value.abs()) {
        format!("{value:e}")
    } else {
        value.to_string()
    };
    TankError::Setting {
        field,
        value,
        reason: reason.into(),
    }
}

/// One derivative the test measured, beside the model's own value in the same convention (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Derivative {
    /// The measured value.
    pub value: f64,
    /// Its standard error from the fit's residual.
    pub std_error: f64,
    /// The model's own value: its force Jacobian at the trim (`dorsal stability`'s derivatives, converted to the
    /// convention) or its added mass (`dorsal coeffs`).
    pub model: f64,
    /// (value − model)/|model| (%).
    pub error_pct: f64,
}

impl Derivative {
    fn new(value: f64, std_error: f64, model: f64) -> Self {
        Self {
            value,
            std_error,
            model,
            error_pct: 100.0 * (value - model) / model.abs(),
        }
    }
}

/// One reading of the dynamometer: the prescribed motion and the loads (body axes, SI; angles in rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading {
    /// Time (s; the condition's index for a static test).
    pub time_s: f64,
    /// The swept variable's value in its unit (static tests: deg, or r′), or the phase ωt (rad) of a PMM test.
    pub condition: f64,
    /// The motion.
    pub motion: Motion,
    /// The loads X, Y, Z, K, M, N (N, N·m).
    pub loads: [f64; 6],
}

/// The readings' channels, as `dorsal tank --csv` writes them and Python's arrays are named: the SIMMAN 2014 set
/// (t, X, Y, N, x, y, ψ, u, v, r, u̇, v̇, ṙ) with the vertical plane's (Z, K, M, z, θ, w, q, ẇ, q̇), angles in deg.
pub const READING_CHANNELS: [&str; 23] = [
    "t_s",
    "condition",
    "X_n",
    "Y_n",
    "Z_n",
    "K_nm",
    "M_nm",
    "N_nm",
    "x_m",
    "y_m",
    "z_m",
    "pitch_deg",
    "heading_deg",
    "u_m_s",
    "v_m_s",
    "w_m_s",
    "q_deg_s",
    "r_deg_s",
    "udot_m_s2",
    "vdot_m_s2",
    "wdot_m_s2",
    "qdot_deg_s2",
    "rdot_deg_s2",
];

impl Reading {
    /// Its values in the order of [`READING_CHANNELS`].
    pub fn channels(&self) -> [f64; 23] {
        let s = &self.motion.state;
        let a = self.motion.acceleration;
        [
            self.time_s,
            self.condition,
            self.loads[0],
            self.loads[1],
            self.loads[2],
            self.loads[3],
            self.loads[4],
            self.loads[5],
            s.position_m.x,
            s.position_m.y,
            s.position_m.z,
            s.attitude_rad.y.to_degrees(),
            s.attitude_rad.z.to_degrees(),
            s.velocity_m_s.x,
            s.velocity_m_s.y,
            s.velocity_m_s.z,
            s.rate_rad_s.y.to_degrees(),
            s.rate_rad_s.z.to_degrees(),
            a[0],
            a[1],
            a[2],
            a[4].to_degrees(),
            a[5].to_degrees(),
        ]
    }
}

/// What a captive test gives.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TankReport {
    /// The test's key.
    pub test: &'static str,
    /// What the readings include (`hydrodynamic`, `stability`).
    pub convention: &'static str,
    /// The carriage speed (m/s).
    pub speed_m_s: f64,
    /// Whether the dorsal fin is erected.
    pub dorsal_deployed: bool,
    /// The derivatives, keyed by `dorsal stability`'s and `dorsal coeffs`'s names.
    pub derivatives: BTreeMap<&'static str, Derivative>,
    /// The rms of the fit's residual over both loads (N, N·m).
    pub residual_rms: f64,
    /// Static tests: the half-range swept (deg, or r′).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range: Option<f64>,
    /// PMM: the path amplitude (m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub amplitude_m: Option<f64>,
    /// PMM: the frequency (Hz).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frequency_hz: Option<f64>,
    /// PMM: the non-dimensional frequency ω′ = ωL/U.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frequency_prime: Option<f64>,
    /// The readings.
    #[serde(skip)]
    pub readings: Vec<Reading>,
}

/// The carriage's reference: the trim of the plane the test is in, and the model's derivatives there.
struct Carriage<'a> {
    model: &'a Model,
    trim: Trim,
    stability: Stability,
    convention: Convention,
}

impl Carriage<'_> {
    /// The reading at a motion relative to the trim.
    fn read(&self, motion: &Motion) -> [f64; 6] {
        dynamometer::read(self.model, self.convention, motion)
    }

    /// The model's own slope of load `row` along a perturbation of the trim, in the test's convention: the
    /// stability derivative (every load) less, for the hydrodynamic convention, the rigid-body terms'.
    fn model_slope(&self, stability_value: f64, row: usize, perturb: impl Fn(&mut State, &mut Controls, f64)) -> f64 {
        match self.convention {
            Convention::Stability => stability_value,
            Convention::Hydrodynamic => {
                stability_value - dynamometer::rigid_body_slope(self.model, &self.trim, row, perturb)
            }
        }
    }
}

/// Runs a captive test on the model.
pub fn run_tank(model: &Model, spec: &TankSpec) -> Result<TankReport, TankError> {
    let deployed = model.coefficients.dorsal.is_some();
    if spec.test == TankTest::StaticFin && !deployed {
        return Err(TankError::Setting {
            field: "dorsal",
            value: "retracted".into(),
            reason: "static-fin sweeps the angle of the fin erected".into(),
        });
    }
    if let Some(u) = spec.speed_m_s {
        if !(u.is_finite() && (0.1..=10.0).contains(&u)) {
            return Err(refuse("speed_m_s", u, "the carriage speed is in [0.1, 10] m/s"));
        }
    }
    let trim3 = straight_run(model, spec.speed_m_s, Dof::Three)?;
    let trim = if spec.test.is_vertical() {
        straight_run(model, Some(trim3.speed_m_s), Dof::Six)?
    } else {
        trim3
    };
    let stability = Stability::analyse(model, Some(trim3.speed_m_s))?;
    let carriage = Carriage {
        model,
        trim,
        stability,
        convention: spec.convention,
    };
    let mut report = if spec.test.is_dynamic() {
        pmm(&carriage, spec)?
    } else {
        static_test(&carriage, spec)?
    };
    report.dorsal_deployed = deployed;
    if let Some((name, _)) = report
        .derivatives
        .iter()
        .find(|(_, d)| !(d.value.is_finite() && d.std_error.is_finite()))
    {
        return Err(TankError::NotFinite { derivative: name });
    }
    Ok(report)
}

/// A static test: `points` conditions across ±range, each load fitted by c0 + c1·x + c2·x|x| + c3·x³.
fn static_test(carriage: &Carriage, spec: &TankSpec) -> Result<TankReport, TankError> {
    let test = spec.test;
    let range = spec.range.unwrap_or(test.default_range());
    let max = if test == TankTest::RotatingArm {
        MAX_R_PRIME
    } else {
        MAX_ANGLE_DEG
    };
    if !(range.is_finite() && range > 0.0 && range <= max) {
        let reason = if test == TankTest::RotatingArm {
            format!("the arm's half-range of r' = rL/U is in (0, {MAX_R_PRIME}]")
        } else {
            format!("the half-range is in (0, {MAX_ANGLE_DEG}]°: beyond it every fin stalls")
        };
        return Err(refuse("range", range, reason));
    }
    if !(5..=10_001).contains(&spec.points) {
        return Err(refuse(
            "points",
            spec.points as f64,
            "a static test takes 5 to 10001 conditions",
        ));
    }
    let drift = match spec.drift_deg {
        Some(b) if test != TankTest::RotatingArm => {
            return Err(refuse("drift_deg", b, "a drift angle is held on the rotating arm only"));
        }
        Some(b) if !(b.is_finite() && b != 0.0 && b.abs() <= MAX_ANGLE_DEG) => {
            return Err(refuse(
                "drift_deg",
                b,
                format!("the arm's drift angle is in [−{MAX_ANGLE_DEG}, {MAX_ANGLE_DEG}]°, not 0"),
            ));
        }
        other => other.map(f64::to_radians),
    };
    let d = &carriage.stability.derivatives;
    let model = carriage.model;
    let trim = carriage.trim;
    let u0 = trim.speed_m_s;
    let length = model.vehicle.hull.length_m();
    let (rows, names, stab): ([usize; 2], [&'static str; 2], [f64; 2]) = match test {
        TankTest::StaticDrift => ([1, 5], ["Y_v", "N_v"], [d.Y_v, d.N_v]),
        TankTest::StaticRudder => ([1, 5], ["Y_delta_r", "N_delta_r"], [d.Y_delta_r, d.N_delta_r]),
        TankTest::StaticFin => ([1, 5], ["Y_delta_d", "N_delta_d"], fin_slopes(model, &trim)),
        TankTest::RotatingArm => ([1, 5], ["Y_r", "N_r"], [d.Y_r, d.N_r]),
        TankTest::StaticPitch => ([2, 4], ["Z_w", "M_w"], [d.Z_w, d.M_w]),
        _ => ([2, 4], ["Z_delta_s", "M_delta_s"], [d.Z_delta_s, d.M_delta_s]),
    };
    // The swept variable x (SI: m/s, rad, rad/s) of condition value c (deg, or r′), and the motion there.
    let x_of = |c: f64| match test {
        TankTest::StaticDrift => u0 * c.to_radians().sin(),
        TankTest::StaticPitch => u0 * c.to_radians().tan(),
        TankTest::RotatingArm => c * u0 / length,
        _ => c.to_radians(),
    };
    let motion_at = |c: f64| {
        let mut m = Motion::at(&trim);
        let a = c.to_radians();
        match test {
            TankTest::StaticDrift => {
                m.state.velocity_m_s.x = u0 * a.cos();
                m.state.velocity_m_s.y = u0 * a.sin();
            }
            // The model pitched by α against the trim's flow at the trim's surge speed: w = w0 + u0·tan α. (Turning
            // the whole flow by α would also change u by −w0·α, at first order where the 6-DOF trim has w0 ≠ 0,
            // and bias Z_w by Z_u·w0/u0: 0.47 % for the default vehicle.)
            TankTest::StaticPitch => m.state.velocity_m_s.z += u0 * a.tan(),
            TankTest::RotatingArm => {
                m.state.rate_rad_s.z = c * u0 / length;
                if let Some(beta) = drift {
                    m.state.velocity_m_s.x = u0 * beta.cos();
                    m.state.velocity_m_s.y = u0 * beta.sin();
                }
            }
            TankTest::StaticRudder => m.controls.rudder_rad += a,
            TankTest::StaticFin => m.controls.dorsal_rad += a,
            _ => m.controls.stern_plane_rad += a,
        }
        m
    };
    let n = spec.points;
    let readings: Vec<Reading> = (0..n)
        .map(|k| {
            // Symmetric by construction: the k-th from either end are exact opposites.
            let c = range * (2.0 * k as f64 - (n - 1) as f64) / (n - 1) as f64;
            let motion = motion_at(c);
            Reading {
                time_s: k as f64,
                condition: c,
                loads: carriage.read(&motion),
                motion,
            }
        })
        .collect();
    let xs: Vec<f64> = readings.iter().map(|r| x_of(r.condition)).collect();
    let mut derivatives = BTreeMap::new();
    let mut residual_sq = 0.0;
    for ((row, name), stab_value) in rows.into_iter().zip(names).zip(stab) {
        let ys: Vec<f64> = readings.iter().map(|r| r.loads[row]).collect();
        let fitted = fit::odd_polynomial(&xs, &ys);
        residual_sq += fitted.residual_rms.powi(2);
        let model_value = carriage.model_slope(stab_value, row, |s, c, h| match test {
            TankTest::StaticDrift => s.velocity_m_s.y += h,
            TankTest::StaticPitch => s.velocity_m_s.z += h,
            TankTest::RotatingArm => s.rate_rad_s.z += h,
            TankTest::StaticRudder => c.rudder_rad += h,
            TankTest::StaticFin => c.dorsal_rad += h,
            _ => c.stern_plane_rad += h,
        });
        let model_value = match drift {
            // The model's own slope at the drift: a central difference of the dynamometer's reading in r.
            Some(_) => {
                let h = 1e-6;
                let at = |r: f64| carriage.read(&motion_at(r * length / u0))[row];
                (at(h) - at(-h)) / (2.0 * h)
            }
            None => model_value,
        };
        derivatives.insert(name, Derivative::new(fitted.slope, fitted.slope_std_error, model_value));
    }
    if let Some(beta) = drift {
        // The cross terms: the yaw-rate derivatives' change per |v| from the arm without drift (even in β: the
        // vehicle is symmetric port–starboard, so a drift either way changes Y_r and N_r alike).
        let straight = static_test(
            carriage,
            &TankSpec {
                drift_deg: None,
                ..*spec
            },
        )?;
        let v = (u0 * beta.sin()).abs();
        for (name, cross) in [("Y_r", "Y_r_abs_v"), ("N_r", "N_r_abs_v")] {
            let (at, zero) = (&derivatives[name], &straight.derivatives[name]);
            let std_error = (at.std_error.powi(2) + zero.std_error.powi(2)).sqrt() / v;
            let value = Derivative::new((at.value - zero.value) / v, std_error, (at.model - zero.model) / v);
            derivatives.insert(cross, value);
        }
    }
    Ok(TankReport {
        test: test.key(),
        convention: carriage.convention.key(),
        speed_m_s: u0,
        dorsal_deployed: false,
        derivatives,
        residual_rms: (residual_sq / 2.0).sqrt(),
        range: Some(range),
        amplitude_m: None,
        frequency_hz: None,
        frequency_prime: None,
        readings,
    })
}

/// The model's own slopes of Y and N with the dorsal fin's angle at the trim (central differences of its forces,
/// as the stability derivatives are), with every load: the stability convention.
fn fin_slopes(model: &Model, trim: &Trim) -> [f64; 2] {
    let h = 1e-7;
    let load = |delta: f64| {
        let mut c = trim.controls;
        c.dorsal_rad += delta;
        model.forces(&trim.state, &c).total()
    };
    let slope = (load(h) - load(-h)) / (2.0 * h);
    [slope[1], slope[5]]
}

/// A PMM test: the loads over whole cycles of the harmonic motion, their first harmonic giving the damping
/// derivatives (in phase with the velocity) and the added masses (in phase with the acceleration).
fn pmm(carriage: &Carriage, spec: &TankSpec) -> Result<TankReport, TankError> {
    let test = spec.test;
    let model = carriage.model;
    let trim = carriage.trim;
    let u0 = trim.speed_m_s;
    let length = model.vehicle.hull.length_m();
    let yaw_like = matches!(test, TankTest::PureYaw | TankTest::PurePitch);
    let amplitude = spec.amplitude_m.unwrap_or(0.01);
    let frequency = spec.frequency_hz.unwrap_or(if yaw_like {
        u0 / (std::f64::consts::TAU * length)
    } else {
        0.025
    });
    if !(amplitude.is_finite() && amplitude > 0.0) {
        return Err(refuse(
            "amplitude_m",
            amplitude,
            "the amplitude is a positive length (m)",
        ));
    }
    if amplitude > 0.25 * length {
        return Err(refuse(
            "amplitude_m",
            amplitude,
            format!(
                "at most a quarter of the hull's length ({:.3} m): the motion would not be small",
                0.25 * length
            ),
        ));
    }
    if !(frequency.is_finite() && frequency > 0.0 && frequency <= MAX_FREQUENCY_HZ) {
        return Err(refuse(
            "frequency_hz",
            frequency,
            format!("the frequency is in (0, {MAX_FREQUENCY_HZ}] Hz"),
        ));
    }
    let omega = std::f64::consts::TAU * frequency;
    // ψ₀ (or θ₀) of the model tangent to a path of lateral (or vertical) amplitude a.
    let angle_amplitude = amplitude * omega / u0;
    if yaw_like && angle_amplitude > 20f64.to_radians() {
        return Err(refuse(
            "amplitude_m",
            amplitude,
            format!(
                "its angle amplitude aω/U is {:.1}° at this frequency: at most 20°",
                angle_amplitude.to_degrees()
            ),
        ));
    }
    if !(1..=1000).contains(&spec.cycles) {
        return Err(refuse("cycles", spec.cycles as f64, "1 to 1000 whole cycles"));
    }
    if !(16..=100_000).contains(&spec.samples_per_cycle) {
        return Err(refuse(
            "samples_per_cycle",
            spec.samples_per_cycle as f64,
            "16 to 100000 readings a cycle",
        ));
    }
    // The motion's velocity amplitude (m/s or rad/s): v, r, w or q = A cos ωt, its rate −Aω sin ωt.
    let velocity_amplitude = if yaw_like {
        angle_amplitude * omega
    } else {
        amplitude * omega
    };
    let count = spec.cycles * spec.samples_per_cycle;
    let period = 1.0 / frequency;
    let readings: Vec<Reading> = (0..count)
        .map(|k| {
            let t = k as f64 * period / spec.samples_per_cycle as f64;
            let phase = omega * t;
            let (velocity, rate) = (
                velocity_amplitude * phase.cos(),
                -velocity_amplitude * omega * phase.sin(),
            );
            let mut motion = Motion::at(&trim);
            let s = &mut motion.state;
            match test {
                TankTest::PureSway => {
                    s.position_m.y = amplitude * phase.sin();
                    s.velocity_m_s.y = velocity;
                    motion.acceleration[1] = rate;
                }
                TankTest::PureYaw => {
                    s.attitude_rad.z = angle_amplitude * phase.sin();
                    s.rate_rad_s.z = velocity;
                    motion.acceleration[5] = rate;
                }
                TankTest::PureHeave => {
                    s.position_m.z += amplitude * phase.sin();
                    s.velocity_m_s.z += velocity;
                    motion.acceleration[2] = rate;
                }
                _ => {
                    s.attitude_rad.y += angle_amplitude * phase.sin();
                    s.rate_rad_s.y = velocity;
                    motion.acceleration[4] = rate;
                }
            }
            Reading {
                time_s: t,
                condition: phase,
                loads: carriage.read(&motion),
                motion,
            }
        })
        .collect();
    let d = &carriage.stability.derivatives;
    let a = &model.coefficients.added_mass;
    type Perturb = fn(&mut State, &mut Controls, f64);
    type Names = [&'static str; 2];
    let (rows, damping, added, stab, mass, perturb): ([usize; 2], Names, Names, [f64; 2], [f64; 2], Perturb) =
        match test {
            TankTest::PureSway => (
                [1, 5],
                ["Y_v", "N_v"],
                ["Yvdot", "Nvdot"],
                [d.Y_v, d.N_v],
                [a.y_vdot, a.n_vdot],
                |s, _, h| s.velocity_m_s.y += h,
            ),
            TankTest::PureYaw => (
                [1, 5],
                ["Y_r", "N_r"],
                ["Yrdot", "Nrdot"],
                [d.Y_r, d.N_r],
                [a.y_rdot, a.n_rdot],
                |s, _, h| s.rate_rad_s.z += h,
            ),
            TankTest::PureHeave => (
                [2, 4],
                ["Z_w", "M_w"],
                ["Zwdot", "Mwdot"],
                [d.Z_w, d.M_w],
                [a.z_wdot, a.m_wdot],
                |s, _, h| s.velocity_m_s.z += h,
            ),
            _ => (
                [2, 4],
                ["Z_q", "M_q"],
                ["Zqdot", "Mqdot"],
                [d.Z_q, d.M_q],
                [a.z_qdot, a.m_qdot],
                |s, _, h| s.rate_rad_s.y += h,
            ),
        };
    let phases: Vec<f64> = readings.iter().map(|r| r.condition).collect();
    let mut derivatives = BTreeMap::new();
    let mut residual_sq = 0.0;
    for k in 0..2 {
        let loads: Vec<f64> = readings.iter().map(|r| r.loads[rows[k]]).collect();
        let h = fit::first_harmonic(&phases, &loads);
        residual_sq += h.residual_rms.powi(2);
        // F = D·(A cos ωt) + M_A·(−Aω sin ωt) + …: F_c = D·A, F_s = −M_A·A·ω.
        let model_damping = carriage.model_slope(stab[k], rows[k], perturb);
        derivatives.insert(
            damping[k],
            Derivative::new(
                h.cosine / velocity_amplitude,
                h.std_error / velocity_amplitude,
                model_damping,
            ),
        );
        let scale = velocity_amplitude * omega;
        derivatives.insert(added[k], Derivative::new(-h.sine / scale, h.std_error / scale, mass[k]));
    }
    Ok(TankReport {
        test: test.key(),
        convention: carriage.convention.key(),
        speed_m_s: u0,
        dorsal_deployed: false,
        derivatives,
        residual_rms: (residual_sq / 2.0).sqrt(),
        range: None,
        amplitude_m: Some(amplitude),
        frequency_hz: Some(frequency),
        frequency_prime: Some(omega * length / u0),
        readings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_test_is_found_by_its_key_and_the_keys_are_distinct() {
        for (i, test) in TankTest::ALL.into_iter().enumerate() {
            assert_eq!(TankTest::from_key(test.key()), Some(test));
            assert!(TankTest::ALL[..i].iter().all(|t| t.key() != test.key()));
            assert!(test.is_dynamic() == test.key().starts_with("pure-"), "{}", test.key());
        }
        assert_eq!(TankTest::from_key("towing"), None);
    }
}
