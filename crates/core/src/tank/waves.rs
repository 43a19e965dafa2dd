//! The captive wave test (`dorsal tank waves`): the vehicle held at rest at a depth, heading north, in a regular
//! wave; the dynamometer reads the first-order wave loads of [`crate::waves::loads`] on its hull: the Froude–Krylov
//! force and moment and the long-wave diffraction force (the hull's sections' added mass, its axial added mass −Xu̇,
//! times the water's acceleration). Being linear, each load is a harmonic of the wave's period whose amplitude the
//! test reports exactly; the readings are its time series over whole periods.

use nalgebra::Vector3;
use serde::Serialize;

use crate::model::motion::Model;
use crate::waves::loads::{component_loads, BodyWater, Held, Revolution};
use crate::waves::{Cx, Sea, WaveError};

/// Readings per wave period in the time series.
pub const READINGS_PER_PERIOD: usize = 40;
/// Periods the time series covers.
pub const PERIODS: usize = 3;

/// The wave test's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveTankSpec {
    /// Wave height H, crest to trough (m).
    pub height_m: f64,
    /// Wave period T (s).
    pub period_s: f64,
    /// Direction the wave travels toward (deg, clockwise from north; the vehicle heads north: 180 is head seas).
    pub direction_deg: f64,
    /// Depth of the vehicle's origin, the centre of buoyancy (m, below the mean surface).
    pub depth_m: f64,
    /// The water's depth (m; None: deep water).
    pub water_depth_m: Option<f64>,
    /// Hold an exact prolate spheroid of these semi-axes (a along x, b; m) instead of the vehicle: its strips carry
    /// Lamb's added mass (axial k₁·ρV, cross-flow k₂·ρ·πR²), so that its loads are the closed form's (the reference's
    /// check body: a = 0.8077 m, b = 0.0959 m).
    pub spheroid_m: Option<[f64; 2]>,
}

impl Default for WaveTankSpec {
    fn default() -> Self {
        Self {
            height_m: 1.0,
            period_s: 6.0,
            direction_deg: 180.0,
            depth_m: 2.0,
            water_depth_m: None,
            spheroid_m: None,
        }
    }
}

/// The wave test's result: the wave, and the amplitude of each load (the keys of `dorsal tank waves --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WaveTankReport {
    /// `waves`.
    pub test: &'static str,
    /// Wave height (m).
    pub height_m: f64,
    /// Wave period (s).
    pub period_s: f64,
    /// Direction of travel (deg).
    pub direction_deg: f64,
    /// Depth of the centre of buoyancy (m).
    pub depth_m: f64,
    /// The water's depth (m); absent in deep water.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub water_depth_m: Option<f64>,
    /// The exact spheroid's semi-axes (m), where one was held instead of the vehicle; absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spheroid_m: Option<[f64; 2]>,
    /// Wavenumber k (rad/m).
    pub wavenumber_rad_m: f64,
    /// Wavelength λ = 2π/k (m).
    pub wavelength_m: f64,
    /// The hull's volume V (m³), as `dorsal coeffs --json`'s `volume`.
    pub volume_m3: f64,
    /// The Froude–Krylov heave force's amplitude (N).
    pub froude_krylov_heave_n: f64,
    /// The diffraction heave force's amplitude (N).
    pub diffraction_heave_n: f64,
    /// The heave force's amplitude, Froude–Krylov and diffraction together (N).
    pub heave_force_amplitude_n: f64,
    /// The pitch moment's amplitude about the centre of buoyancy (N·m).
    pub pitch_moment_amplitude_nm: f64,
    /// The surge force's amplitude (N).
    pub surge_force_amplitude_n: f64,
    /// The sway force's amplitude (N).
    pub sway_force_amplitude_n: f64,
    /// The yaw moment's amplitude (N·m).
    pub yaw_moment_amplitude_nm: f64,
    /// The readings over [`PERIODS`] periods.
    #[serde(skip)]
    pub readings: Vec<WaveReading>,
}

/// One reading: the time, the surface elevation above the vehicle and the loads [X, Y, Z, K, M, N] in body axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveReading {
    /// Time (s).
    pub time_s: f64,
    /// Surface elevation above the centre of buoyancy (m, up).
    pub elevation_m: f64,
    /// Froude–Krylov wrench (N, N·m).
    pub froude_krylov: [f64; 6],
    /// Diffraction wrench (N, N·m).
    pub diffraction: [f64; 6],
}

/// The channels of a reading in the CSV, in order.
pub const WAVE_CHANNELS: [&str; 20] = [
    "time_s",
    "elevation_m",
    "froude_krylov_X_n",
    "froude_krylov_Y_n",
    "froude_krylov_Z_n",
    "froude_krylov_K_nm",
    "froude_krylov_M_nm",
    "froude_krylov_N_nm",
    "diffraction_X_n",
    "diffraction_Y_n",
    "diffraction_Z_n",
    "diffraction_K_nm",
    "diffraction_M_nm",
    "diffraction_N_nm",
    "X_n",
    "Y_n",
    "Z_n",
    "K_nm",
    "M_nm",
    "N_nm",
];

impl WaveReading {
    /// The reading's values in [`WAVE_CHANNELS`]' order (the totals last).
    pub fn channels(&self) -> [f64; 20] {
        let mut row = [0.0; 20];
        row[0] = self.time_s;
        row[1] = self.elevation_m;
        for k in 0..6 {
            row[2 + k] = self.froude_krylov[k];
            row[8 + k] = self.diffraction[k];
            row[14 + k] = self.froude_krylov[k] + self.diffraction[k];
        }
        row
    }
}

/// Why the wave test cannot run: the sea (its field named) or the depth.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WaveTankError {
    /// The wave cannot be.
    #[error(transparent)]
    Sea(#[from] WaveError),
    /// The vehicle held too shallow (its hull or its erected fin breaks the surface).
    #[error("depth_m {value}: {reason}")]
    Depth {
        /// The depth given.
        value: String,
        /// What is allowed.
        reason: String,
    },
    /// Water too shallow for the vehicle held in it.
    #[error("water_depth_m {value}: {reason}")]
    Seabed {
        /// The water depth given.
        value: String,
        /// What is allowed.
        reason: String,
    },
    /// A spheroid that is not a prolate one.
    #[error("spheroid_m {value}: {reason}")]
    Spheroid {
        /// The semi-axes given.
        value: String,
        /// What is allowed.
        reason: String,
    },
}

/// Runs the wave test on `model`'s vehicle (its hull; an erected fin is held below the surface but its thin plate's
/// wave loads are neglected, module docs of [`crate::waves::loads`]).
pub fn run_wave_tank(model: &Model, spec: &WaveTankSpec) -> Result<WaveTankReport, WaveTankError> {
    let hull = &model.vehicle.hull;
    if let Some([a, b]) = spec.spheroid_m {
        if !(a.is_finite() && b.is_finite() && b > 0.0 && a > b && a <= 100.0) {
            return Err(WaveTankError::Spheroid {
                value: format!(
                    "{},{}",
                    crate::model::vehicle::exact_number(a),
                    crate::model::vehicle::exact_number(b)
                ),
                reason: "allowed: semi-axes A,B (m) of a prolate spheroid, 0 < B < A ≤ 100".into(),
            });
        }
    }
    let half_height = spec.spheroid_m.map_or(hull.max_radius_m(), |[_, b]| b);
    if let Some(h) = spec.water_depth_m {
        let bottom = spec.depth_m + half_height;
        if h.is_finite() && h > 0.0 && bottom >= h {
            return Err(WaveTankError::Seabed {
                value: crate::model::vehicle::exact_number(h),
                reason: format!(
                    "the hull held at {} m reaches {} m down: the water must be deeper",
                    crate::model::vehicle::short_number(spec.depth_m),
                    crate::model::vehicle::short_number(bottom)
                ),
            });
        }
    }
    let sea = Sea::regular(spec.height_m, spec.period_s, spec.direction_deg, spec.water_depth_m)?;
    let fin = &model.vehicle.dorsal_fin;
    let fin_top = if spec.spheroid_m.is_some() {
        half_height
    } else if fin.deployed {
        (hull.radius_m(fin.x_m) + fin.span_m).max(hull.max_radius_m())
    } else {
        hull.max_radius_m()
    };
    let depth_text = crate::model::vehicle::exact_number(spec.depth_m);
    if !(spec.depth_m.is_finite() && spec.depth_m > fin_top && spec.depth_m <= 11_000.0) {
        return Err(WaveTankError::Depth {
            value: depth_text,
            reason: format!(
                "allowed ({}, 11000] m: the hull{} stays below the mean surface",
                crate::model::vehicle::short_number(fin_top),
                if model.vehicle.dorsal_fin.deployed {
                    " and its erected fin"
                } else {
                    ""
                }
            ),
        });
    }
    let stations = &model.vehicle.stations;
    let c = &model.coefficients;
    let (body, water, volume_m3) = match spec.spheroid_m {
        None => (
            Revolution::hull(hull, stations.tail_end_x_m, stations.nose_tip_x_m),
            BodyWater {
                density_kg_m3: c.density_kg_m3,
                axial_added_mass_kg: -c.added_mass.x_udot,
                cross_flow_factor: 1.0,
            },
            c.volume_m3,
        ),
        Some([a, b]) => {
            use crate::model::added_mass::{spheroid_axial_kg, spheroid_lateral_coefficient};
            let e = (1.0 - (b / a).powi(2)).sqrt();
            let shape = crate::model::hull::Spheroid {
                semi_major_m: a,
                semi_minor_m: b,
            };
            (
                Revolution::spheroid(a, b),
                BodyWater {
                    density_kg_m3: c.density_kg_m3,
                    axial_added_mass_kg: -spheroid_axial_kg(c.density_kg_m3, shape, e),
                    cross_flow_factor: spheroid_lateral_coefficient(e),
                },
                4.0 / 3.0 * std::f64::consts::PI * a * b * b,
            )
        }
    };
    let held = Held {
        position_m: Vector3::new(0.0, 0.0, spec.depth_m),
        heading_rad: 0.0,
    };
    let zero = [Cx::new(0.0, 0.0); 6];
    let (loads, w, k) = match sea.components.first() {
        Some(component) => (
            component_loads(component, sea.water_depth_m, &body, held, water),
            component.angular_frequency_rad_s,
            component.wavenumber_rad_m,
        ),
        None => {
            // Still water: no load; the wave's k as a wave of this period would have it.
            let w = std::f64::consts::TAU / spec.period_s;
            let zeros = crate::waves::loads::ComponentLoads {
                froude_krylov: zero,
                diffraction: zero,
            };
            (zeros, w, crate::waves::wavenumber(w, spec.water_depth_m))
        }
    };
    let total: [Cx; 6] = std::array::from_fn(|i| loads.froude_krylov[i] + loads.diffraction[i]);
    let count = READINGS_PER_PERIOD * PERIODS + 1;
    let readings = (0..count)
        .map(|i| {
            let t = i as f64 * spec.period_s / READINGS_PER_PERIOD as f64;
            let turn = Cx::from_polar(1.0, w * t);
            WaveReading {
                time_s: t,
                elevation_m: sea.elevation_m(0.0, 0.0, t),
                froude_krylov: std::array::from_fn(|j| (loads.froude_krylov[j] * turn).re),
                diffraction: std::array::from_fn(|j| (loads.diffraction[j] * turn).re),
            }
        })
        .collect();
    Ok(WaveTankReport {
        test: "waves",
        height_m: spec.height_m,
        period_s: spec.period_s,
        direction_deg: spec.direction_deg,
        depth_m: spec.depth_m,
        water_depth_m: spec.water_depth_m,
        spheroid_m: spec.spheroid_m,
        wavenumber_rad_m: k,
        wavelength_m: std::f64::consts::TAU / k,
        volume_m3,
        froude_krylov_heave_n: loads.froude_krylov[2].norm(),
        diffraction_heave_n: loads.diffraction[2].norm(),
        heave_force_amplitude_n: total[2].norm(),
        pitch_moment_amplitude_nm: total[4].norm(),
        surge_force_amplitude_n: total[0].norm(),
        sway_force_amplitude_n: total[1].norm(),
        yaw_moment_amplitude_nm: total[5].norm(),
        readings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::vehicle::Vehicle;

    fn model() -> Model {
        Model::new(&Vehicle::default_remus()).unwrap()
    }

    #[test]
    fn beam_seas_heave_the_remus_by_rho_g_k_v_a_and_decay_as_e_to_the_minus_kz() {
        // The acceptance: ρ·g·k·V·A·e^(−kz) within 1 % (V the coefficients' volume), the 2 m / 4 m ratio e^(−2k).
        let m = model();
        let at = |depth_m| {
            let spec = WaveTankSpec {
                direction_deg: 90.0,
                depth_m,
                ..Default::default()
            };
            run_wave_tank(&m, &spec).unwrap()
        };
        let (two, four) = (at(2.0), at(4.0));
        let k = two.wavenumber_rad_m;
        let expected = m.coefficients.density_kg_m3 * 9.81 * k * two.volume_m3 * 0.5 * (-2.0 * k).exp();
        assert!((two.froude_krylov_heave_n / expected - 1.0).abs() < 1e-6, "{two:?}");
        let ratio = four.froude_krylov_heave_n / two.froude_krylov_heave_n;
        assert!((ratio / (-2.0 * k).exp() - 1.0).abs() < 1e-9, "{ratio}");
        // Every load follows e^(−kz) in deep water.
        for (a, b) in [
            (two.heave_force_amplitude_n, four.heave_force_amplitude_n),
            (two.sway_force_amplitude_n, four.sway_force_amplitude_n),
            (two.yaw_moment_amplitude_nm, four.yaw_moment_amplitude_nm),
        ] {
            assert!((b / a / (-2.0 * k).exp() - 1.0).abs() < 1e-9, "{a} {b}");
        }
    }

    #[test]
    fn the_time_series_is_the_amplitude_and_still_water_has_no_load() {
        let m = model();
        let r = run_wave_tank(&m, &WaveTankSpec::default()).unwrap();
        let peak = r
            .readings
            .iter()
            .map(|x| (x.froude_krylov[2] + x.diffraction[2]).abs())
            .fold(0.0, f64::max);
        // 40 readings a period: the sampled peak within cos(π/40) of the amplitude.
        assert!(peak <= r.heave_force_amplitude_n * (1.0 + 1e-12));
        assert!(peak >= r.heave_force_amplitude_n * (std::f64::consts::PI / 40.0).cos() - 1e-9);
        assert_eq!(r.readings.len(), READINGS_PER_PERIOD * PERIODS + 1);
        let calm = run_wave_tank(
            &m,
            &WaveTankSpec {
                height_m: 0.0,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(calm.heave_force_amplitude_n, 0.0);
        assert!(calm
            .readings
            .iter()
            .all(|x| x.channels()[1..].iter().all(|v| *v == 0.0)));
    }

    #[test]
    fn the_exact_spheroid_held_in_the_tank_gives_the_references_check_numbers() {
        // The MSS spheroid at 2 m in a 6 s head sea, per metre of amplitude: 28.0 N Froude–Krylov, 54.5 N with
        // diffraction (Lamb's k₂); its volume ρV = 31.90 kg.
        let m = model();
        let r = run_wave_tank(
            &m,
            &WaveTankSpec {
                height_m: 2.0,
                spheroid_m: Some([0.8077, 0.0959]),
                ..Default::default()
            },
        )
        .unwrap();
        assert!(
            (m.coefficients.density_kg_m3 * r.volume_m3 - 31.90).abs() < 0.01,
            "{r:?}"
        );
        assert!((r.froude_krylov_heave_n - 28.0).abs() < 0.06, "{r:?}");
        assert!((r.heave_force_amplitude_n - 54.5).abs() < 0.1, "{r:?}");
        for bad in [[0.1, 0.2], [0.5, 0.0], [f64::NAN, 0.1], [0.1, 0.1]] {
            let spec = WaveTankSpec {
                spheroid_m: Some(bad),
                ..Default::default()
            };
            assert!(
                matches!(run_wave_tank(&m, &spec), Err(WaveTankError::Spheroid { .. })),
                "{bad:?}"
            );
        }
    }

    #[test]
    fn a_vehicle_held_too_shallow_is_refused() {
        let m = model();
        let e = run_wave_tank(
            &m,
            &WaveTankSpec {
                depth_m: 0.05,
                ..Default::default()
            },
        )
        .unwrap_err();
        assert!(matches!(e, WaveTankError::Depth { .. }), "{e}");
        let deep = run_wave_tank(
            &m,
            &WaveTankSpec {
                water_depth_m: Some(2.0),
                ..Default::default()
            },
        );
        assert!(matches!(deep, Err(WaveTankError::Seabed { .. })), "{deep:?}");
    }
}
