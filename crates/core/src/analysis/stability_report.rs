//! The result of `dorsal stability` for one configuration as a type: what the CLI prints with `--json`, what the
//! Python package returns and what the report reads, built once from a [`Stability`] and its vehicle. Its field
//! names are the JSON keys (a contract: `tests/stability.rs` pins them).

use nalgebra::Complex;
use serde::Serialize;

use super::stability::{damping_ratio, period_s, time_constant_s, Derivatives, Stability};
use super::trim::Trim;
use crate::model::vehicle::Vehicle;

/// One configuration's straight-line stability: the vehicle, its fin, the speed, both trims, each plane's
/// eigenvalues and criterion, the full system's modes and the linear derivatives.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StabilityReport {
    /// The vehicle's name.
    pub vehicle: String,
    /// The dorsal fin's settings.
    pub dorsal: FinSettings,
    /// The straight run's speed (m/s).
    pub speed_m_s: f64,
    /// The 3- and 6-DOF trims.
    pub trim: Trims,
    /// The sway–yaw pair.
    pub horizontal: HorizontalReport,
    /// The heave–pitch system with θ.
    pub vertical: VerticalReport,
    /// The full system's eight non-trivial modes.
    pub six_dof: SixDofReport,
    /// The linear derivatives of both planes (dimensional SI and prime).
    pub derivatives: Derivatives,
}

/// The dorsal fin's settings as the analysis saw them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FinSettings {
    /// Whether the fin is erected.
    pub deployed: bool,
    /// Body x of its centre (m, positive forward of the CG).
    pub x_m: f64,
    /// Planform area (m²).
    pub area_m2: f64,
    /// Fin angle (deg).
    pub angle_deg: f64,
}

/// The two trims.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Trims {
    /// The 3-DOF (horizontal-plane) trim.
    pub three_dof: TrimReport,
    /// The 6-DOF trim.
    pub six_dof: TrimReport,
}

/// A trim's thrust, velocities and controls (angles in deg).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrimReport {
    /// Thrust (N).
    pub thrust_n: f64,
    /// Surge u (m/s).
    pub surge_m_s: f64,
    /// Sway v (m/s).
    pub sway_m_s: f64,
    /// Heave w (m/s).
    pub heave_m_s: f64,
    /// Roll φ (deg).
    pub roll_deg: f64,
    /// Pitch θ (deg).
    pub pitch_deg: f64,
    /// Rudder δr (deg).
    pub rudder_deg: f64,
    /// Stern planes δs (deg).
    pub stern_plane_deg: f64,
}

/// The sway–yaw pair's eigenvalues, criterion, neutral point and Nomoto model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct HorizontalReport {
    /// Eigenvalues as [re, im] (1/s), slow first.
    pub eigenvalues: [[f64; 2]; 2],
    /// −1/Re λ of each (s).
    pub time_constants_s: [f64; 2],
    /// C = Y′v·N′r − N′v·Y′r; > 0 is straight-line stable.
    pub criterion: f64,
    /// Whether both eigenvalues decay.
    pub stable: bool,
    /// Neutral point x_np = N_v/Y_v (m).
    pub neutral_point_x_m: f64,
    /// Nomoto gain K (1/s).
    pub nomoto_K_per_s: f64,
    /// Nomoto T = T1 + T2 − T3 (s).
    pub nomoto_T_s: f64,
    /// Nomoto T1 (s).
    pub nomoto_T1_s: f64,
    /// Nomoto T2 (s).
    pub nomoto_T2_s: f64,
    /// Nomoto T3, the zero (s).
    pub nomoto_T3_s: f64,
}

/// The heave–pitch system's eigenvalues, their modes and its criterion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VerticalReport {
    /// Eigenvalues as [re, im] (1/s), slow first.
    pub eigenvalues: Vec<[f64; 2]>,
    /// Each eigenvalue's time constant or period and damping.
    pub modes: Vec<ModeTiming>,
    /// C_v = Z′w·M′q − M′w·Z′q (the restoring moment neglected).
    pub criterion: f64,
    /// Whether every eigenvalue decays (with the restoring moment).
    pub stable: bool,
}

/// The full 6-DOF system's eigenvalues and the motion each belongs to.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SixDofReport {
    /// Eigenvalues as [re, im] (1/s).
    pub eigenvalues: Vec<[f64; 2]>,
    /// Each one's motion (`surge`, `sway-yaw`, `heave-pitch`, `roll`).
    pub modes: Vec<&'static str>,
    /// Each one's time constant or period and damping.
    pub details: Vec<ModeTiming>,
    /// Whether every eigenvalue decays.
    pub stable: bool,
}

/// How an eigenvalue's motion evolves: an oscillation or an exponential.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ModeTiming {
    /// A complex pair.
    Oscillatory {
        /// 2π/|Im λ| (s).
        period_s: f64,
        /// ζ = −Re λ/|λ|.
        damping_ratio: f64,
    },
    /// A real eigenvalue.
    Exponential {
        /// −1/Re λ (s); negative when the mode grows.
        time_constant_s: f64,
    },
}

impl ModeTiming {
    /// The timing of eigenvalue `lambda` (1/s).
    pub fn of(lambda: Complex<f64>) -> Self {
        match period_s(lambda) {
            Some(period_s) => Self::Oscillatory {
                period_s,
                damping_ratio: damping_ratio(lambda),
            },
            None => Self::Exponential {
                time_constant_s: time_constant_s(lambda),
            },
        }
    }
}

impl TrimReport {
    /// A trim's numbers, angles in degrees.
    pub fn of(trim: &Trim) -> Self {
        let s = &trim.state;
        Self {
            thrust_n: trim.thrust_n,
            surge_m_s: s.velocity_m_s.x,
            sway_m_s: s.velocity_m_s.y,
            heave_m_s: s.velocity_m_s.z,
            roll_deg: s.attitude_rad.x.to_degrees(),
            pitch_deg: s.attitude_rad.y.to_degrees(),
            rudder_deg: trim.controls.rudder_rad.to_degrees(),
            stern_plane_deg: trim.controls.stern_plane_rad.to_degrees(),
        }
    }
}

impl FinSettings {
    /// The settings of `vehicle`'s dorsal fin.
    pub fn of(vehicle: &Vehicle) -> Self {
        let d = &vehicle.dorsal_fin;
        Self {
            deployed: d.deployed,
            x_m: d.x_m,
            area_m2: d.area_m2,
            angle_deg: d.angle_deg,
        }
    }
}

/// An eigenvalue as `[re, im]` (1/s).
fn pair(lambda: &Complex<f64>) -> [f64; 2] {
    [lambda.re, lambda.im]
}

impl StabilityReport {
    /// The report of analysis `s` of `vehicle`.
    pub fn new(s: &Stability, vehicle: &Vehicle) -> Self {
        let h = &s.horizontal;
        let [t1, t2, t3] = h.nomoto_t1_t2_t3_s;
        let six: Vec<Complex<f64>> = s.six_dof.iter().map(|m| m.eigenvalue).collect();
        Self {
            vehicle: vehicle.name.clone(),
            dorsal: FinSettings::of(vehicle),
            speed_m_s: s.speed_m_s,
            trim: Trims {
                three_dof: TrimReport::of(&h.trim),
                six_dof: TrimReport::of(&s.trim_6dof),
            },
            horizontal: HorizontalReport {
                eigenvalues: h.eigenvalues.map(|l| pair(&l)),
                time_constants_s: h.eigenvalues.map(time_constant_s),
                criterion: h.criterion,
                stable: h.stable(),
                neutral_point_x_m: h.neutral_point_x_m,
                nomoto_K_per_s: h.nomoto_k_per_s,
                nomoto_T_s: h.nomoto_t_s(),
                nomoto_T1_s: t1,
                nomoto_T2_s: t2,
                nomoto_T3_s: t3,
            },
            vertical: VerticalReport {
                eigenvalues: s.vertical.eigenvalues.iter().map(pair).collect(),
                modes: s.vertical.eigenvalues.iter().map(|&l| ModeTiming::of(l)).collect(),
                criterion: s.vertical.criterion,
                stable: s.vertical.stable(),
            },
            six_dof: SixDofReport {
                eigenvalues: six.iter().map(pair).collect(),
                modes: s.six_dof.iter().map(|m| m.kind.name()).collect(),
                details: six.iter().map(|&l| ModeTiming::of(l)).collect(),
                stable: six.iter().all(|l| l.re < 0.0),
            },
            derivatives: s.derivatives,
        }
    }
}
