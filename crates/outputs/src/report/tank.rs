//! The report's towing tank (issue 30, items 1–2; `docs/tank.md`): the static drift's force against β with its
//! linear fit and one PMM cycle with its first harmonic, bare and with the fin; and the amplitude study, the error of
//! each PMM derivative against the motion's amplitude at several frequencies, where the linear derivatives stop
//! describing the model.

use std::fmt::Write as _;
use std::path::Path;

use rayon::prelude::*;

use super::error::Result;
use super::plots::{figure, line_panel, Series};
use dorsal_core::model::motion::Model;
use dorsal_core::model::vehicle::{DorsalOverride, Vehicle};
use dorsal_core::tank::{run_tank, TankReport, TankSpec, TankTest};

/// The fin's position of the tank's finned vehicle (m).
const FIN_X_M: f64 = 0.15;

/// The PMM amplitudes of the study: sway and heave paths (m), and the lateral excursion of yaw and pitch (m).
const AMPLITUDES_M: [f64; 9] = [0.0025, 0.005, 0.01, 0.02, 0.05, 0.1, 0.15, 0.2, 0.3];

/// The sway (heave) frequencies of the study (Hz); yaw and pitch run at ω′ = 1 and ω′ = 2.
const SWAY_FREQUENCIES_HZ: [f64; 3] = [0.0125, 0.025, 0.05];

/// Where a derivative's error is read: past this many percent it no longer describes the model.
const THRESHOLD_PCT: f64 = 5.0;

/// One point of the amplitude study: the path amplitude (m), the motion's non-dimensional velocity amplitude, and a
/// derivative's error (%).
pub type AmplitudePoint = (f64, f64, f64);

/// One PMM test's error of each derivative along the amplitudes.
#[derive(Debug, Clone)]
pub struct AmplitudeCurve {
    /// The test.
    pub test: TankTest,
    /// The vehicle: "bare" or "fin at 0.15 m".
    pub vehicle: &'static str,
    /// The frequency (Hz, or ω′ for yaw and pitch) it ran at, in words.
    pub frequency: String,
    /// (derivative, [(path amplitude m, the motion's non-dimensional velocity amplitude, error %)]): v′ = aω/U
    /// (sway, heave) or r′ = ψ₀ωL/U = aω²L/U² (yaw, pitch).
    pub errors: Vec<(&'static str, Vec<AmplitudePoint>)>,
}

/// The tank's studies of the default model.
#[derive(Debug, Clone)]
pub struct TankStudies {
    /// Static drift, bare and with the fin.
    pub drift: Vec<(&'static str, TankReport)>,
    /// Pure sway at the defaults, bare and with the fin.
    pub sway: Vec<(&'static str, TankReport)>,
    /// The amplitude study.
    pub curves: Vec<AmplitudeCurve>,
}

/// Runs the tank's studies on the default preset (bare, and with the fin at 0.15 m).
pub fn run_tank_studies() -> Result<TankStudies> {
    let base = Vehicle::default_remus();
    let finned = DorsalOverride {
        x_m: Some(FIN_X_M),
        ..Default::default()
    }
    .apply(&base)?;
    let models = [("bare", Model::new(&base)?), ("fin at 0.15 m", Model::new(&finned)?)];
    let one = |test: TankTest| -> Result<Vec<(&'static str, TankReport)>> {
        models
            .iter()
            .map(|(label, m)| Ok((*label, run_tank(m, &TankSpec::new(test))?)))
            .collect()
    };
    let mut runs = Vec::new();
    for (label, model) in &models {
        for test in [
            TankTest::PureSway,
            TankTest::PureYaw,
            TankTest::PureHeave,
            TankTest::PurePitch,
        ] {
            let yaw_like = matches!(test, TankTest::PureYaw | TankTest::PurePitch);
            let frequencies: Vec<(String, Option<f64>)> = if yaw_like {
                // ω′ = ωL/U at the steady speed.
                let per_prime = model.steady_speed_m_s() / (std::f64::consts::TAU * model.vehicle.hull.length_m());
                [1.0, 2.0]
                    .iter()
                    .map(|w| (format!("ω′ = {w}"), Some(w * per_prime)))
                    .collect()
            } else {
                SWAY_FREQUENCIES_HZ
                    .iter()
                    .map(|f| (format!("{f} Hz"), Some(*f)))
                    .collect()
            };
            for (name, f) in frequencies {
                runs.push((*label, model, test, name, f));
            }
        }
    }
    let curves = runs
        .par_iter()
        .map(|(label, model, test, name, frequency)| {
            let yaw_like = matches!(test, TankTest::PureYaw | TankTest::PurePitch);
            let mut errors: Vec<(&'static str, Vec<AmplitudePoint>)> = Vec::new();
            for a in AMPLITUDES_M {
                let spec = TankSpec {
                    amplitude_m: Some(a),
                    frequency_hz: *frequency,
                    ..TankSpec::new(*test)
                };
                // An amplitude beyond the test's limits (a path angle over 20°) ends the curve.
                let Ok(report) = run_tank(model, &spec) else { break };
                let omega = std::f64::consts::TAU * report.frequency_hz.unwrap_or(0.0);
                let u = report.speed_m_s;
                let velocity_prime = if yaw_like {
                    a * omega * omega * model.vehicle.hull.length_m() / (u * u)
                } else {
                    a * omega / u
                };
                for (derivative, d) in &report.derivatives {
                    match errors.iter_mut().find(|(n, _)| n == derivative) {
                        Some((_, points)) => points.push((a, velocity_prime, d.error_pct)),
                        None => errors.push((derivative, vec![(a, velocity_prime, d.error_pct)])),
                    }
                }
            }
            Ok(AmplitudeCurve {
                test: *test,
                vehicle: label,
                frequency: name.clone(),
                errors,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(TankStudies {
        drift: one(TankTest::StaticDrift)?,
        sway: one(TankTest::PureSway)?,
        curves,
    })
}

/// `tank.png`: Y and N against β with the linear fit, and one pure-sway cycle of Y and N with its first harmonic.
pub fn tank_figure(path: &Path, s: &TankStudies) -> Result<()> {
    figure(path, 2, 2, &|panels| {
        let mut layouts = Vec::new();
        for (col, (load, derivative, unit)) in [(1usize, "Y_v", "Y (N)"), (5, "N_v", "N (N·m)")].iter().enumerate() {
            let mut series = Vec::new();
            for (label, r) in &s.drift {
                let slope = r.derivatives[derivative].value;
                series.push(Series {
                    name: format!("dynamometer, {label}"),
                    points: r.readings.iter().map(|x| (x.condition, x.loads[*load])).collect(),
                });
                series.push(Series {
                    name: format!("slope at 0, {derivative}·v, {label}"),
                    points: r
                        .readings
                        .iter()
                        .map(|x| (x.condition, slope * r.speed_m_s * x.condition.to_radians().sin()))
                        .collect(),
                });
            }
            layouts.push(line_panel(
                &panels[col],
                &format!("static drift: {} against β", &unit[..1]),
                "drift angle β (deg)",
                unit,
                &series,
                false,
            )?);
        }
        for (col, (load, unit)) in [(1usize, "Y (N)"), (5, "N (N·m)")].iter().enumerate() {
            let mut series = Vec::new();
            for (label, r) in &s.sway {
                let cycle: Vec<_> = r
                    .readings
                    .iter()
                    .filter(|x| x.condition < std::f64::consts::TAU)
                    .collect();
                let all = &r.readings;
                let n = all.len() as f64;
                let fc = 2.0 / n * all.iter().map(|x| x.loads[*load] * x.condition.cos()).sum::<f64>();
                let fs = 2.0 / n * all.iter().map(|x| x.loads[*load] * x.condition.sin()).sum::<f64>();
                series.push(Series {
                    name: format!("dynamometer, {label}"),
                    points: cycle.iter().map(|x| (x.condition, x.loads[*load])).collect(),
                });
                series.push(Series {
                    name: format!("first harmonic, {label}"),
                    points: cycle
                        .iter()
                        .map(|x| (x.condition, fc * x.condition.cos() + fs * x.condition.sin()))
                        .collect(),
                });
            }
            layouts.push(line_panel(
                &panels[2 + col],
                &format!("pure sway (PMM): one cycle of {}", &unit[..1]),
                "phase ωt (rad)",
                unit,
                &series,
                false,
            )?);
        }
        Ok(layouts)
    })
}

/// `tank_amplitude.png`: the error of the damping derivatives of each PMM test against the motion's non-dimensional
/// velocity amplitude (v′ or r′), one line per vehicle, derivative and frequency.
pub fn amplitude_figure(path: &Path, s: &TankStudies) -> Result<()> {
    let tests = [
        TankTest::PureSway,
        TankTest::PureYaw,
        TankTest::PureHeave,
        TankTest::PurePitch,
    ];
    figure(path, 2, 2, &|panels| {
        let mut layouts = Vec::new();
        for (i, test) in tests.iter().enumerate() {
            let mut series = Vec::new();
            for c in s.curves.iter().filter(|c| c.test == *test) {
                for (derivative, points) in &c.errors {
                    if derivative.contains("dot") {
                        continue;
                    }
                    series.push(Series {
                        name: format!("{derivative}, {}, {}", c.vehicle, c.frequency),
                        points: points.iter().map(|(_, angle, e)| (*angle, e.abs())).collect(),
                    });
                }
            }
            layouts.push(line_panel(
                &panels[i],
                &format!("{}: damping derivatives' error", test.key()),
                if matches!(test, TankTest::PureYaw | TankTest::PurePitch) {
                    "rate amplitude r′ = aω²L/U²"
                } else {
                    "velocity amplitude v′ = aω/U"
                },
                "|error| (%)",
                &series,
                false,
            )?);
        }
        Ok(layouts)
    })
}

/// The largest difference (percentage points) between two runs of one test, vehicle and derivative at the same
/// non-dimensional velocity amplitude (equal to 1e-12): zero for a quasi-steady model.
fn frequency_spread(s: &TankStudies) -> f64 {
    let mut spread: f64 = 0.0;
    for a in &s.curves {
        for b in s.curves.iter().filter(|b| b.test == a.test && b.vehicle == a.vehicle) {
            for ((name, pa), (_, pb)) in a.errors.iter().zip(&b.errors) {
                debug_assert_eq!(
                    name,
                    &b.errors.iter().find(|(n, _)| n == name).expect("same derivatives").0
                );
                for p in pa {
                    for q in pb.iter().filter(|q| (q.1 - p.1).abs() < 1e-12 * p.1.abs().max(1e-12)) {
                        spread = spread.max((p.2 - q.2).abs());
                    }
                }
            }
        }
    }
    spread
}

/// The section's Markdown: the figures, and the amplitude where each derivative first passes 5 %, computed.
pub fn markdown(s: &TankStudies) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "## The towing tank\n");
    let _ = writeln!(
        out,
        "Captive tests on the default model (`dorsal tank`, [docs/tank.md](../tank.md)): the vehicle on a carriage at its steady speed, its motion prescribed, the hydrodynamic loads read. Bare, and with the fin at x = {FIN_X_M} m.\n"
    );
    let _ = writeln!(out, "![static drift and a PMM cycle](tank.png)\n");
    for (label, r) in &s.drift {
        if let Some(last) = r.readings.last() {
            let linear = r.derivatives["Y_v"].value * r.speed_m_s * last.condition.to_radians().sin();
            let _ = writeln!(
                out,
                "Static drift, {label}: the derivative is the slope at β = 0 (dashed); at β = {:.0}° the side force is {:.1} % beyond that line, the hull's cross-flow drag (∝ v|v|) that the fit's nonlinear term takes.\n",
                last.condition,
                100.0 * (last.loads[1] / linear - 1.0)
            );
        }
    }
    let _ = writeln!(
        out,
        "| test | vehicle | derivative | measured | model | error |\n|---|---|---|---|---|---|"
    );
    for (test, reports) in [("static drift", &s.drift), ("pure sway", &s.sway)] {
        for (label, r) in reports {
            for (name, d) in &r.derivatives {
                let _ = writeln!(
                    out,
                    "| {test} | {label} | {name} | {:.4} | {:.4} | {:+.4} % |",
                    d.value, d.model, d.error_pct
                );
            }
        }
    }
    let _ = writeln!(out, "\n### The amplitude study\n");
    let _ = writeln!(
        out,
        "Each PMM test at path amplitudes from {} m to {} m, at three frequencies (sway, heave) or ω′ = 1 and 2 (yaw, pitch), bare and with the fin; a test whose path angle would pass 20° is not run. dorsal's model is quasi-steady (no memory, no free surface), so what moves a derivative away from the model's linearisation is its own nonlinearity: the hull's cross-flow drag (∝ v|v| along the hull), the fins' sin α and induced drag, the Munk and body-lift terms with the speed. Plotted against the motion's non-dimensional velocity amplitude (v′ = aω/U for sway and heave, r′ = aω²L/U² for yaw and pitch) the curves of one test at different frequencies fall together: the error depends on the velocity amplitude, not on the frequency.\n",
        AMPLITUDES_M[0],
        AMPLITUDES_M[AMPLITUDES_M.len() - 1]
    );
    let _ = writeln!(out, "![the amplitude study](tank_amplitude.png)\n");
    let _ = writeln!(
        out,
        "The curves' agreement, computed: at the same velocity amplitude (a path amplitude doubled at half the frequency for sway and heave) two runs' errors differ by at most {:.1e} percentage points.\n",
        frequency_spread(s)
    );
    let _ = writeln!(
        out,
        "The smallest velocity amplitude (v′ or r′) at which each derivative's error passes {THRESHOLD_PCT} % over every frequency run (with the path amplitude and the frequency that reach it); \"—\" where it stays within {THRESHOLD_PCT} % over the whole study.\n"
    );
    let _ = writeln!(
        out,
        "| test | vehicle | derivative | passes 5 % at v′ or r′ | path amplitude | frequency |\n|---|---|---|---|---|---|"
    );
    let mut keys: Vec<(TankTest, &str, &str)> = Vec::new();
    for c in &s.curves {
        for (name, _) in &c.errors {
            if !keys.contains(&(c.test, c.vehicle, name)) {
                keys.push((c.test, c.vehicle, name));
            }
        }
    }
    for (test, vehicle, name) in keys {
        let first = s
            .curves
            .iter()
            .filter(|c| c.test == test && c.vehicle == vehicle)
            .flat_map(|c| {
                c.errors
                    .iter()
                    .filter(|(n, _)| *n == name)
                    .flat_map(|(_, points)| points.iter().find(|(_, _, e)| e.abs() > THRESHOLD_PCT))
                    .map(move |p| (p, &c.frequency))
            })
            .min_by(|a, b| a.0 .1.total_cmp(&b.0 .1));
        let cells = first.map_or("— | — | —".to_string(), |((a, angle, _), f)| {
            format!("{angle:.4} | {a} m | {f}")
        });
        let _ = writeln!(out, "| {} | {vehicle} | {name} | {cells} |", test.key());
    }
    out
}
