//! The report's stability section: the fin's root locus (the sway–yaw eigenvalues, the criterion C and the neutral
//! point against the fin's x) for both presets, and prose whose verdicts are computed from the numbers.

use std::fmt::Write;
use std::path::Path;

use anyhow::{anyhow, Result};
use rayon::prelude::*;

use super::plots::{figure, line_panel, Series};
use crate::maneuver::stability::HorizontalStability;
use crate::model::motion::Model;
use crate::model::vehicle::{DorsalOverride, Vehicle};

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
    let bare = HorizontalStability::of_straight_run(&Model::new(&base))?;
    let points = (0..POINTS)
        .into_par_iter()
        .map(|i| {
            let x = aft + (fwd - aft) * i as f64 / (POINTS - 1) as f64;
            let vehicle = DorsalOverride {
                x_m: Some(x),
                ..Default::default()
            }
            .apply(&base)?;
            Ok((x, HorizontalStability::of_straight_run(&Model::new(&vehicle))?))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(RootLocus { preset, bare, points })
}

/// Three panels per preset: both eigenvalues, C, and the neutral point against fin x, each with the bare value.
pub fn root_locus_figure(path: &Path, loci: &[RootLocus]) -> Result<()> {
    figure(path, loci.len(), 3, &|panels| {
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
                    "C",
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
                line_panel(
                    &panels[row * 3 + col],
                    &format!("{} — {title}", locus.preset),
                    "dorsal-fin x (m)",
                    y_label,
                    series,
                    false,
                )?;
            }
        }
        Ok(())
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
        )
        .map_err(|e| anyhow!(e))?;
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
        .map_err(|e| anyhow!(e))?;
    }
    Ok(md)
}
