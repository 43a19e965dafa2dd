//! The report's stability section: the fin's root locus (the sway–yaw eigenvalues, the criterion C and the neutral
//! point against the fin's x) for both presets, and prose whose verdicts are computed from the numbers.

use std::fmt::Write;
use std::path::Path;

use rayon::prelude::*;

use super::error::{ReportError, Result};
use super::plots::{bar_panel, figure, line_panel, Series};
use dorsal_core::analysis::stability::HorizontalStability;
use dorsal_core::maneuvers::turn::{run_turn, TurnSpec};
use dorsal_core::model::motion::Model;
use dorsal_core::model::vehicle::{DorsalOverride, Vehicle};
use dorsal_core::simulator::Simulator;
use dorsal_core::studies::sensitivity::{sensitivity, Measured, Sensitivity};
use dorsal_core::studies::uncertainty::{monte_carlo, Band};

/// The root locus of one preset: the bare vehicle and the fin (file area, 0°) at each x.
pub struct RootLocus {
    /// Preset name.
    pub preset: &'static str,
    /// The bare vehicle.
    pub bare: HorizontalStability,
    /// (fin x (m), its linearisation).
    pub points: Vec<(f64, HorizontalStability)>,
}

/// Fin positions per locus.
const POINTS: usize = 60;

/// Computes the locus over the x range the fin's chord fits in.
pub fn root_locus(preset: &'static str) -> Result<RootLocus> {
    let base = Vehicle::preset(preset)?;
    let chord = base.dorsal_fin.area_m2 / base.dorsal_fin.span_m;
    let (aft, fwd) = (
        base.stations.tail_end_x_m + 0.5 * chord + 1e-3,
        base.stations.nose_tip_x_m - 0.5 * chord - 1e-3,
    );
    let bare = HorizontalStability::of_straight_run(&Model::new(&base)?)?;
    let points = (0..POINTS)
        .into_par_iter()
        .map(|i| {
            let x = aft + (fwd - aft) * i as f64 / (POINTS - 1) as f64;
            let vehicle = DorsalOverride {
                x_m: Some(x),
                ..Default::default()
            }
            .apply(&base)?;
            Ok((x, HorizontalStability::of_straight_run(&Model::new(&vehicle)?)?))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(RootLocus { preset, bare, points })
}

/// Three panels per preset: both eigenvalues, C, and the neutral point against fin x, each with the bare value.
pub fn root_locus_figure(path: &Path, loci: &[RootLocus]) -> Result<()> {
    figure(path, loci.len(), 3, &|panels| {
        let mut layouts = Vec::new();
        for (row, locus) in loci.iter().enumerate() {
            let along = |f: &dyn Fn(&HorizontalStability) -> f64| -> Vec<(f64, f64)> {
                locus.points.iter().map(|(x, s)| (*x, f(s))).collect()
            };
            let flat = |v: f64| -> Vec<(f64, f64)> {
                let (a, b) = (locus.points[0].0, locus.points[locus.points.len() - 1].0);
                vec![(a, v), (b, v)]
            };
            let panels_of = [
                (
                    "sway–yaw eigenvalues",
                    "Re λ (1/s)",
                    vec![
                        Series {
                            name: "slow, with fin".into(),
                            points: along(&|s| s.eigenvalues[0].re),
                        },
                        Series {
                            name: "fast, with fin".into(),
                            points: along(&|s| s.eigenvalues[1].re),
                        },
                        Series {
                            name: "slow, bare".into(),
                            points: flat(locus.bare.eigenvalues[0].re),
                        },
                        Series {
                            name: "fast, bare".into(),
                            points: flat(locus.bare.eigenvalues[1].re),
                        },
                    ],
                ),
                (
                    "criterion C = det N′",
                    "C (dimensionless)",
                    vec![
                        Series {
                            name: "with fin".into(),
                            points: along(&|s| s.criterion),
                        },
                        Series {
                            name: "bare".into(),
                            points: flat(locus.bare.criterion),
                        },
                    ],
                ),
                (
                    "neutral point",
                    "x_np (m)",
                    vec![
                        Series {
                            name: "with fin".into(),
                            points: along(&|s| s.neutral_point_x_m),
                        },
                        Series {
                            name: "bare".into(),
                            points: flat(locus.bare.neutral_point_x_m),
                        },
                    ],
                ),
            ];
            for (col, (title, y_label, series)) in panels_of.iter().enumerate() {
                layouts.push(line_panel(
                    &panels[row * 3 + col],
                    &format!("{} — {title}", locus.preset),
                    "dorsal-fin x (m)",
                    y_label,
                    series,
                    false,
                )?);
            }
        }
        Ok(layouts)
    })
}

/// The section's Markdown: the ranges over the locus and what they mean, computed.
pub fn markdown(loci: &[RootLocus]) -> Result<String> {
    let mut md = String::from("## Linear stability and the fin's root locus\n\n");
    md.push_str(
        "`dorsal stability` trims the straight run and linearises the model's own forces about it (docs/stability.md). \
         The figure moves the fin (its file area, 0°) along the hull; the flat lines are the bare vehicle.\n\n\
         ![root locus](root_locus.png)\n\n",
    );
    md.push_str("| preset | bare C | C with fin: min … max | bare slow τ (s) | with fin: τ range (s) | x_np bare (m) | x_np range (m) |\n");
    md.push_str("|---|---|---|---|---|---|---|\n");
    for l in loci {
        let range = |f: &dyn Fn(&HorizontalStability) -> f64| {
            l.points
                .iter()
                .map(|(_, s)| f(s))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)))
        };
        let c = range(&|s| s.criterion);
        let tau = range(&|s| s.slow_time_constant_s());
        let np = range(&|s| s.neutral_point_x_m);
        writeln!(
            md,
            "| {} | {:.3e} | {:.3e} … {:.3e} | {:.2} | {:.2} … {:.2} | {:+.3} | {:+.3} … {:+.3} |",
            l.preset,
            l.bare.criterion,
            c.0,
            c.1,
            l.bare.slow_time_constant_s(),
            tau.0,
            tau.1,
            l.bare.neutral_point_x_m,
            np.0,
            np.1
        )?;
    }
    md.push('\n');
    for l in loci {
        let all_stable = l.points.iter().all(|(_, s)| s.criterion > 0.0);
        let raises = l.points.iter().all(|(_, s)| s.criterion > l.bare.criterion);
        writeln!(
            md,
            "- **{}**: the bare vehicle is {} (C = {:.2e}, slow time constant {:.1} s). With the fin anywhere on the hull \
             it is {}{}.",
            l.preset,
            if l.bare.criterion > 0.0 { "straight-line stable" } else { "straight-line unstable" },
            l.bare.criterion,
            l.bare.slow_time_constant_s(),
            if all_stable { "stable" } else { "unstable at some positions" },
            if raises {
                ", and more stable than bare at every position: the fin's sway damping outweighs its destabilising \
                 N_v even far forward"
            } else {
                ""
            }
        )
        ?;
    }
    Ok(md)
}

/// The slow sway–yaw eigenvalue against the fin's area (at its file x, 0°) and angle (file x and area).
pub struct FinSweeps {
    /// Preset name.
    pub preset: &'static str,
    /// The bare vehicle's slow eigenvalue (1/s).
    pub bare_slow: f64,
    /// (area m², slow Re λ, C).
    pub by_area: Vec<(f64, f64, f64)>,
    /// (angle deg, slow Re λ, C).
    pub by_angle: Vec<(f64, f64, f64)>,
}

/// Sweeps a preset's fin area (0.002 … 0.04 m²) and angle (−20° … 20°).
pub fn fin_sweeps(preset: &'static str) -> Result<FinSweeps> {
    let base = Vehicle::preset(preset)?;
    let slow_of = |dorsal: DorsalOverride| -> Result<(f64, f64)> {
        let s = HorizontalStability::of_straight_run(&Model::new(&dorsal.apply(&base)?)?)?;
        Ok((s.eigenvalues[0].re, s.criterion))
    };
    let by_area = (0..=19)
        .into_par_iter()
        .map(|i| {
            let area = 0.002 + 0.002 * f64::from(i);
            let (slow, c) = slow_of(DorsalOverride {
                area_m2: Some(area),
                ..Default::default()
            })?;
            Ok((area, slow, c))
        })
        .collect::<Result<Vec<_>>>()?;
    let by_angle = (-10..=10)
        .into_par_iter()
        .map(|i| {
            let angle = 2.0 * f64::from(i);
            let (slow, c) = slow_of(DorsalOverride {
                angle_deg: Some(angle),
                ..Default::default()
            })?;
            Ok((angle, slow, c))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(FinSweeps {
        preset,
        bare_slow: HorizontalStability::of_straight_run(&Model::new(&base)?)?.eigenvalues[0].re,
        by_area,
        by_angle,
    })
}

/// Two panels per preset: the slow eigenvalue against the fin's area and against its angle.
pub fn fin_sweeps_figure(path: &Path, sweeps: &[FinSweeps]) -> Result<()> {
    figure(path, sweeps.len(), 2, &|panels| {
        let mut layouts = Vec::new();
        for (row, s) in sweeps.iter().enumerate() {
            for (col, (points, label)) in [
                (&s.by_area, "dorsal-fin area (m²), at x = 0.15 m, 0°"),
                (&s.by_angle, "dorsal-fin angle (deg), at x = 0.15 m"),
            ]
            .into_iter()
            .enumerate()
            {
                let (a, b) = (points[0].0, points[points.len() - 1].0);
                layouts.push(line_panel(
                    &panels[row * 2 + col],
                    &format!("{} — slow sway–yaw eigenvalue", s.preset),
                    label,
                    "Re λ (1/s)",
                    &[
                        Series {
                            name: "with fin".into(),
                            points: points.iter().map(|p| (p.0, p.1)).collect(),
                        },
                        Series {
                            name: "bare".into(),
                            points: vec![(a, s.bare_slow), (b, s.bare_slow)],
                        },
                    ],
                    false,
                )?);
            }
        }
        Ok(layouts)
    })
}

/// Inputs shown in a tornado chart.
const TORNADO_BARS: usize = 14;

/// The sensitivity of the default vehicle's 10° turn, bare and with the fin at 0.15 m, 0°.
pub fn turn_sensitivity() -> Result<Sensitivity> {
    let bare = Vehicle::default_remus();
    let mut fin = bare.clone();
    fin.dorsal_fin.deployed = true;
    sensitivity(
        Measured::maneuver("turn", 10.0).expect("the turn is studied"),
        &bare,
        &fin,
        0.01,
    )
    .map_err(ReportError::from)
}

/// Tornado charts of the yaw rate's elasticities, bare and with the fin (the inputs the bare vehicle ranks highest).
pub fn tornado_figure(path: &Path, s: &Sensitivity) -> Result<()> {
    let value = |r: &Result<
        dorsal_core::studies::sensitivity::Elasticities,
        dorsal_core::studies::sensitivity::StudyError,
    >| { r.as_ref().map_or(0.0, |e| e.central[0]) };
    let mut rows: Vec<_> = s.inputs.iter().filter(|r| r.bare.is_ok()).collect();
    rows.sort_by(|a, b| value(&b.bare).abs().total_cmp(&value(&a.bare).abs()));
    rows.truncate(TORNADO_BARS);
    figure(path, 1, 2, &|panels| {
        let mut layouts = Vec::new();
        for (i, (label, pick)) in [("bare", 0), ("with the fin (x = 0.15 m, 0°)", 1)]
            .into_iter()
            .enumerate()
        {
            let bars: Vec<(String, f64)> = rows
                .iter()
                .map(|r| {
                    (
                        r.input.name.clone(),
                        value(if pick == 0 { &r.bare } else { &r.with_fin }),
                    )
                })
                .collect();
            layouts.push(bar_panel(
                &panels[i],
                &format!("10° turn yaw rate, {label}"),
                "elasticity (∂y/∂p)(p/y), dimensionless",
                &bars,
            )?);
        }
        Ok(layouts)
    })
}

/// The Monte Carlo band of a fin configuration's yaw-rate gain at rudder 10°.
pub struct GainBand {
    /// Preset name.
    pub preset: &'static str,
    /// The configuration in words.
    pub fin: String,
    /// The nominal gain (%).
    pub nominal_pct: f64,
    /// Its band (%).
    pub band: Band,
}

/// Samples per Monte Carlo band in the report.
const REPORT_SAMPLES: usize = 300;

/// The gain bands of the thesis's two fin claims (fin forward at 0°; counter-rotated −10° against rudder +10°).
pub fn gain_bands(preset: &'static str) -> Result<Vec<GainBand>> {
    let bare = Vehicle::preset(preset)?;
    [(0.15, 0.0), (0.15, -10.0)]
        .into_iter()
        .map(|(x, angle)| {
            let fin = DorsalOverride {
                x_m: Some(x),
                angle_deg: Some(angle),
                ..Default::default()
            }
            .apply(&bare)?;
            let u = monte_carlo(
                Measured::maneuver("turn", 10.0).expect("the turn is studied"),
                &bare,
                &fin,
                &bare.uncertainty,
                REPORT_SAMPLES,
                1,
            )?;
            Ok(GainBand {
                preset,
                fin: format!("x = {x} m, {angle:+}°"),
                nominal_pct: 100.0 * (u.nominal[1][0] / u.nominal[0][0] - 1.0),
                band: u.bands[2][0],
            })
        })
        .collect()
}

/// One model's numbers in the derived-versus-table comparison.
pub struct ModelSummary {
    /// Preset name.
    pub preset: &'static str,
    /// Sway–yaw linearisation.
    pub stability: HorizontalStability,
    /// (rudder deg, yaw rate deg/s, radius m).
    pub turns: Vec<(f64, f64, f64)>,
}

/// The numbers of one preset for the derived-versus-table comparison.
pub fn model_summary(preset: &'static str) -> Result<ModelSummary> {
    let simulator = Simulator::new(Vehicle::preset(preset)?)?;
    let model = simulator.model();
    let turns = [5.0, 10.0, 20.0]
        .into_iter()
        .map(|rudder_deg| {
            let t = run_turn(
                &simulator,
                &TurnSpec {
                    rudder_deg,
                    ..Default::default()
                },
            )?;
            let radius = t.metrics.radius_u_over_r_m.unwrap_or(f64::INFINITY);
            Ok((rudder_deg, t.metrics.yaw_rate_deg_s, radius))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(ModelSummary {
        preset,
        stability: HorizontalStability::of_straight_run(model)?,
        turns,
    })
}

/// The Markdown of the figures after the root locus: fin area and angle, the tornado, the Monte Carlo bands and
/// the derived-versus-table comparison.
pub fn markdown_more(s: &Sensitivity, bands: &[GainBand], models: &[ModelSummary]) -> Result<String> {
    let mut md = String::from(
        "\n### The fin's area and angle\n\nThe slow sway–yaw eigenvalue against the fin's area and angle (at x = 0.15 m); \
         an angled fin is linearised about its own straight-run trim (rudder and drift that cancel the fin).\n\n\
         ![fin area and angle](fin_area_angle.png)\n\n### Which inputs decide the turn\n\n",
    );
    let top = s
        .inputs
        .iter()
        .filter_map(|r| r.bare.as_ref().ok().map(|e| (r, e.central[0])))
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .ok_or_else(|| ReportError::Write("the sensitivity study has no input".into()))?;
    writeln!(
        md,
        "Elasticities of the default vehicle's 10° turn yaw rate (±1 %): the largest is `{}` ({:+.2}). `dorsal sensitivity` \
         lists every input and coefficient.\n\n![tornado](tornado.png)\n",
        top.0.input.name, top.1
    )
    ?;
    monte_carlo_bands(&mut md, bands)?;
    prestero_models(&mut md, models)?;
    Ok(md)
}

/// The Monte Carlo bands of the fin's gain and whether each stands out of the model's own spread.
fn monte_carlo_bands(md: &mut String, bands: &[GainBand]) -> Result<()> {
    md.push_str("### Is the fin's gain larger than the model's own uncertainty?\n\n");
    writeln!(
        md,
        "{REPORT_SAMPLES} paired Monte Carlo samples over the preset's `[uncertainty]` table (all spreads assumed, see the \
         vehicle files), rudder 10°, yaw-rate gain of the fin over the bare vehicle on the same draw:\n"
    )
    ?;
    md.push_str("| preset | fin | nominal gain (%) | 5 % | median | 95 % | stands out of the band? |\n|---|---|---|---|---|---|---|\n");
    for b in bands {
        let verdict = if b.band.p05 > 0.0 {
            "yes: the whole band is a gain"
        } else if b.band.p95 < 0.0 {
            "yes: the whole band is a loss"
        } else {
            "no: the band spans zero"
        };
        writeln!(
            md,
            "| {} | {} | {:+.2} | {:+.2} | {:+.2} | {:+.2} | {verdict} |",
            b.preset, b.fin, b.nominal_pct, b.band.p05, b.band.median, b.band.p95
        )?;
    }
    let counter: Vec<String> = bands
        .iter()
        .filter(|b| b.fin.ends_with("-10°"))
        .map(|b| format!("{:+.1} % ({})", b.band.median, b.preset))
        .collect();
    writeln!(
        md,
        "\nThe thesis claims \"up to 25 %\" more yaw rate with the fin turned against the rudder; at x = 0.15 m, −10° the \
         median gain here is {}, and the table says whether it is distinguishable from the spread the model's own \
         inputs allow.\n",
        counter.join(", ")
    )
    ?;
    Ok(())
}

/// Prestero's model derived from his geometry beside his published table.
fn prestero_models(md: &mut String, models: &[ModelSummary]) -> Result<()> {
    md.push_str("### Prestero's model: derived from his geometry, and his published table\n\n");
    md.push_str("| preset | slow λ (1/s) | fast λ (1/s) | C | K (1/s) | yaw rate 5° / 10° / 20° (deg/s) | radius 5° / 10° / 20° (m) |\n|---|---|---|---|---|---|---|\n");
    for m in models {
        let [slow, fast] = m.stability.eigenvalues;
        let rates: Vec<String> = m.turns.iter().map(|t| format!("{:.2}", t.1)).collect();
        let radii: Vec<String> = m.turns.iter().map(|t| format!("{:.2}", t.2)).collect();
        writeln!(
            md,
            "| {} | {:+.4} | {:+.4} | {:+.3e} | {:.2} | {} | {} |",
            m.preset,
            slow.re,
            fast.re,
            m.stability.criterion,
            m.stability.nomoto_k_per_s,
            rates.join(" / "),
            radii.join(" / ")
        )?;
    }
    if let Some(table) = models.iter().find(|m| m.preset.ends_with("-table")) {
        writeln!(
            md,
            "\nTaken literally (with dorsal's rigid body, hydrostatics and thrust), Prestero's published table is {}: \
             C = {:.2e}. Its yaw damping Nur = −2.00 kg·m/rad and lift slope Yuudr = 9.64 kg/(m·rad), about one fin's \
             lift where the geometry gives two fins' (parameters note §7), leave N_v·Y_r (Y_r with the rigid body's \
             −m·u) larger than Y_v·N_r.",
            if table.stability.stable() {
                "straight-line stable"
            } else {
                "straight-line unstable"
            },
            table.stability.criterion
        )?;
    }
    Ok(())
}
