//! The report's standard-maneuver sections: zig-zags 10/10 and 20/20, the pull-out, the direct spiral, a 6-DOF turn
//! at depth with the depth autopilot and a depth change, for one preset with and without the dorsal fin: runs,
//! figures and Markdown with prose computed from the numbers.

use std::fmt::Write as _;
use std::path::Path;

use super::error::{ManeuverStudyError, Result};
use super::plots::{figure, line_panel, Series};
use dorsal_core::analysis::stability::HorizontalStability;
use dorsal_core::engine::RunResult;
use dorsal_core::maneuvers::depth_change::{DepthChangeMetrics, DepthChangeSpec};
use dorsal_core::maneuvers::pullout::{PulloutMetrics, PulloutSpec};
use dorsal_core::maneuvers::spiral::{loop_width_deg, SpiralPoint, SpiralSpec};
use dorsal_core::maneuvers::turn::TurnSpec;
use dorsal_core::maneuvers::turn_metrics::TurnMetrics;
use dorsal_core::maneuvers::zigzag::{ZigzagReport, ZigzagSpec};
use dorsal_core::maneuvers::{StandardError, StandardManeuver};
use dorsal_core::model::motion::Dof;
use dorsal_core::model::vehicle::{DorsalOverride, Vehicle, VehicleError};
use dorsal_core::simulator::Simulator;

/// The fin of the maneuver sections: erected at x = 0.15 m (Table 5's station) and not deflected, so that it
/// changes the vehicle's stability without biasing the maneuver to one side.
pub const FIN_X_M: f64 = 0.15;

/// One configuration's maneuvers.
#[derive(Debug, Clone)]
pub struct ManeuverSet {
    /// `bare` or `fin`.
    pub label: &'static str,
    /// Zig-zag 10/10 run and metrics.
    pub zigzag_10: (RunResult, ZigzagReport),
    /// Zig-zag 20/20 run and metrics.
    pub zigzag_20: (RunResult, ZigzagReport),
    /// Pull-out from 10° starboard: run and metrics.
    pub pullout: (RunResult, PulloutMetrics),
    /// The direct spiral's points.
    pub spiral: Vec<SpiralPoint>,
    /// The slow sway–yaw eigenvalue's time constant of the linearised straight run (s).
    pub linear_time_constant_s: f64,
    /// 6-DOF turn at 20° at depth with the depth autopilot: run and metrics.
    pub turn_6dof: (RunResult, TurnMetrics),
    /// Depth change 10 → 20 m: run and metrics.
    pub depth_change: (RunResult, DepthChangeMetrics),
}

/// One preset's maneuver studies, bare and with the fin.
#[derive(Debug, Clone)]
pub struct ManeuverStudies {
    /// The preset name.
    pub preset: String,
    /// Without and with the fin.
    pub sets: [ManeuverSet; 2],
}

/// Runs a standard maneuver through the catalogue (its program, its companions, its metrics); the primary run's
/// result with the metrics.
fn standard<S: StandardManeuver>(simulator: &Simulator, spec: &S) -> Result<(RunResult, S::Metrics), StandardError> {
    let runs = spec.run_on(simulator, &|m| m)?;
    let metrics = spec.metrics(&runs);
    Ok((runs[0].run.result().clone(), metrics))
}

fn set(label: &'static str, vehicle: &Vehicle) -> Result<ManeuverSet, ManeuverStudyError> {
    let simulator = Simulator::new(vehicle.clone())?;
    let zig = |delta: f64| {
        let spec = ZigzagSpec {
            rudder_deg: delta,
            switch_deg: delta,
            sample_rate_hz: 20.0,
            ..Default::default()
        };
        standard(&simulator, &spec)
    };
    let (pull_run, pull) = standard(
        &simulator,
        &PulloutSpec {
            sample_rate_hz: 10.0,
            ..Default::default()
        },
    )?;
    let spiral = SpiralSpec {
        rudder_deg: (0..21).map(|i| 25.0 - 2.5 * f64::from(i)).collect(),
        reverse: false,
        hold_s: 60.0,
        dof: Dof::Three,
        sample_rate_hz: 1.0,
    };
    let turn = TurnSpec {
        rudder_deg: 20.0,
        dof: Dof::Six,
        duration_s: 120.0,
        sample_interval_s: 0.1,
        ..Default::default()
    };
    let depth = DepthChangeSpec {
        from_m: Some(10.0),
        to_m: 20.0,
        duration_s: 90.0,
        sample_rate_hz: 10.0,
    };
    let (turn_run, turn_report) = standard(&simulator, &turn)?;
    Ok(ManeuverSet {
        label,
        zigzag_10: zig(10.0)?,
        zigzag_20: zig(20.0)?,
        pullout: (pull_run, pull.first),
        spiral: standard(&simulator, &spiral)?.1.points,
        linear_time_constant_s: HorizontalStability::of_straight_run(simulator.model())
            .map_or(f64::NAN, |l| l.slow_time_constant_s()),
        turn_6dof: (turn_run, turn_report.metrics),
        depth_change: standard(&simulator, &depth)?,
    })
}

/// The report's finned vehicle: `bare` with its fin erected at [`FIN_X_M`], not deflected.
pub fn with_report_fin(bare: &Vehicle) -> Result<Vehicle, VehicleError> {
    DorsalOverride {
        x_m: Some(FIN_X_M),
        angle_deg: Some(0.0),
        ..Default::default()
    }
    .apply(bare)
}

/// Runs every maneuver of a preset, bare and with the fin at [`FIN_X_M`], 0°.
pub fn run_maneuver_studies(preset: &str) -> Result<ManeuverStudies, ManeuverStudyError> {
    let bare = Vehicle::preset(preset)?;
    let finned = with_report_fin(&bare)?;
    Ok(ManeuverStudies {
        preset: preset.to_string(),
        sets: [set("bare", &bare)?, set("fin", &finned)?],
    })
}

fn history(run: &RunResult, value: impl Fn(&dorsal_core::engine::RunSample) -> f64) -> Vec<(f64, f64)> {
    run.samples.iter().map(|s| (s.time_s, value(s))).collect()
}

/// The zig-zags: heading change and rudder against time, 10/10 (top) and 20/20 (bottom), one column per preset.
pub fn zigzag_figure(path: &Path, all: &[&ManeuverStudies]) -> Result<()> {
    figure(path, 2, all.len(), &|panels| {
        let mut layouts = Vec::new();
        for (row, name) in ["10/10", "20/20"].iter().enumerate() {
            for (col, st) in all.iter().enumerate() {
                let mut series = Vec::new();
                for set in &st.sets {
                    let (run, _) = if row == 0 { &set.zigzag_10 } else { &set.zigzag_20 };
                    let h0 = run.initial_heading_rad;
                    series.push(Series {
                        name: format!("heading change, {}", set.label),
                        points: history(run, |s| (s.state.attitude_rad.z - h0).to_degrees()),
                    });
                    series.push(Series {
                        name: format!("rudder, {}", set.label),
                        points: history(run, |s| s.actual.rudder_rad.to_degrees()),
                    });
                }
                layouts.push(line_panel(
                    &panels[row * all.len() + col],
                    &format!("{} — zig-zag {name}", st.preset),
                    "time (s)",
                    "angle (deg)",
                    &series,
                    false,
                )?);
            }
        }
        Ok(layouts)
    })
}

/// The pull-out (top: yaw rate against time) and the direct spiral (bottom: steady yaw rate against rudder).
pub fn pullout_spiral_figure(path: &Path, all: &[&ManeuverStudies]) -> Result<()> {
    figure(path, 2, all.len(), &|panels| {
        let mut layouts = Vec::new();
        for (col, st) in all.iter().enumerate() {
            let pull: Vec<Series> = st
                .sets
                .iter()
                .map(|set| Series {
                    name: set.label.to_string(),
                    points: history(&set.pullout.0, |s| s.state.rate_rad_s.z.to_degrees()),
                })
                .collect();
            layouts.push(line_panel(
                &panels[col],
                &format!("{} — pull-out from 10°", st.preset),
                "time (s)",
                "yaw rate (deg/s)",
                &pull,
                false,
            )?);
            let mut spiral = Vec::new();
            for set in &st.sets {
                for branch in ["down", "up"] {
                    spiral.push(Series {
                        name: format!("{}, {branch}", set.label),
                        points: set
                            .spiral
                            .iter()
                            .filter(|p| p.branch == branch)
                            .map(|p| (p.rudder_deg, p.yaw_rate_deg_s))
                            .collect(),
                    });
                }
            }
            layouts.push(line_panel(
                &panels[all.len() + col],
                &format!("{} — direct spiral", st.preset),
                "rudder (deg)",
                "steady yaw rate (deg/s)",
                &spiral,
                false,
            )?);
        }
        Ok(layouts)
    })
}

/// Depth keeping: the 6-DOF turn at 20° (top: depth) and the depth change 10 → 20 m (bottom: depth and pitch).
pub fn depth_figure(path: &Path, all: &[&ManeuverStudies]) -> Result<()> {
    figure(path, 2, all.len(), &|panels| {
        let mut layouts = Vec::new();
        for (col, st) in all.iter().enumerate() {
            let turn: Vec<Series> = st
                .sets
                .iter()
                .map(|set| Series {
                    name: format!("depth, {}", set.label),
                    points: history(&set.turn_6dof.0, |s| s.state.position_m.z),
                })
                .collect();
            layouts.push(line_panel(
                &panels[col],
                &format!("{} — 6-DOF turn at 20°, depth autopilot", st.preset),
                "time (s)",
                "depth (m)",
                &turn,
                false,
            )?);
            let mut change = Vec::new();
            for set in &st.sets {
                change.push(Series {
                    name: format!("depth (m), {}", set.label),
                    points: history(&set.depth_change.0, |s| s.state.position_m.z),
                });
                change.push(Series {
                    name: format!("pitch (deg), {}", set.label),
                    points: history(&set.depth_change.0, |s| s.state.attitude_rad.y.to_degrees()),
                });
                change.push(Series {
                    name: format!("stern planes (deg), {}", set.label),
                    points: history(&set.depth_change.0, |s| s.actual.stern_plane_rad.to_degrees()),
                });
            }
            layouts.push(line_panel(
                &panels[all.len() + col],
                &format!("{} — depth change 10 → 20 m", st.preset),
                "time (s)",
                "depth (m), angle (deg)",
                &change,
                false,
            )?);
        }
        Ok(layouts)
    })
}

fn opt(v: Option<f64>) -> String {
    v.map_or("—".to_string(), |v| format!("{v:.2}"))
}

fn change_pct(with: f64, without: f64) -> f64 {
    100.0 * (with / without - 1.0)
}

fn more_or_less(delta_pct: f64, more: &str, less: &str) -> String {
    if delta_pct.abs() < 0.5 {
        "barely changes it".to_string()
    } else if delta_pct > 0.0 {
        format!("{more} by {:.0} %", delta_pct.abs())
    } else {
        format!("{less} by {:.0} %", delta_pct.abs())
    }
}

/// The Markdown of the maneuver sections.
pub fn markdown(all: &[&ManeuverStudies]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "## Standard maneuvers, with and without the fin\n");
    let _ = writeln!(
        s,
        "Regenerated with the report. \"fin\" is the dorsal fin erected at x = {FIN_X_M} m, not deflected; definitions in [docs/metrics.md](../metrics.md), the maneuvers in [docs/maneuvers.md](../maneuvers.md). Zig-zags, pull-out and spiral are 3-DOF, as the thesis's turns; the turn at depth and the depth change are 6-DOF with the depth autopilot.\n"
    );
    zigzags(&mut s, all);
    pullout_and_spiral(&mut s, all);
    depth_keeping(&mut s, all);
    s
}

/// The zig-zags 10/10 and 20/20: the table and what the fin does to the first overshoot.
fn zigzags(s: &mut String, all: &[&ManeuverStudies]) {
    let _ = writeln!(s, "### Zig-zag 10/10 and 20/20\n\n![zig-zags](zigzag.png)\n");
    let _ = writeln!(s, "| model | zig-zag | fin | 1st overshoot (deg) | 2nd overshoot (deg) | initial turning time (s) | period (s) | max yaw rate (deg/s) |\n|---|---|---|---|---|---|---|---|");
    for st in all {
        for (name, pick) in [("10/10", 0), ("20/20", 1)] {
            for set in &st.sets {
                let m = if pick == 0 { &set.zigzag_10.1 } else { &set.zigzag_20.1 };
                let _ = writeln!(
                    s,
                    "| {} | {name} | {} | {} | {} | {} | {} | {:.2} |",
                    st.preset,
                    set.label,
                    opt(m.overshoot_deg.first().copied()),
                    opt(m.overshoot_deg.get(1).copied()),
                    opt(m.initial_turning_time_s),
                    opt(m.period_s),
                    m.max_rate_deg_s()
                );
            }
        }
    }
    s.push('\n');
    for st in all {
        let [bare, fin] = &st.sets;
        let (a, b) = (&fin.zigzag_10.1, &bare.zigzag_10.1);
        if let (Some(x), Some(y)) = (a.overshoot_deg.first(), b.overshoot_deg.first()) {
            let delta = change_pct(*x, *y);
            let why = if delta > 0.5 {
                "the vehicle is less directionally stable with it: the fin's sway force ahead of the CG (N_v grows with x_d) outweighs the yaw damping its lift adds, so the heading swings further before it is checked"
            } else if delta < -0.5 {
                "the vehicle is better damped in yaw with it: the damping its lift adds (N_r grows with x_d²) outweighs its destabilising sway moment ahead of the CG"
            } else {
                "its damping and its destabilising sway moment ahead of the CG nearly cancel"
            };
            let _ = writeln!(
                s,
                "* **{}**: the fin {} the first 10/10 overshoot ({y:.2}° → {x:.2}°) and {} the initial turning time: {why}.",
                st.preset,
                more_or_less(delta, "raises", "lowers"),
                more_or_less(
                    change_pct(a.initial_turning_time_s.unwrap_or(f64::NAN), b.initial_turning_time_s.unwrap_or(f64::NAN)),
                    "lengthens",
                    "shortens"
                ),
            );
        }
    }
}

/// The pull-out and the direct spiral: the table and what the fin does to straight-line stability.
fn pullout_and_spiral(s: &mut String, all: &[&ManeuverStudies]) {
    let _ = writeln!(
        s,
        "\n### Pull-out and direct spiral\n\n![pull-out and spiral](pullout_spiral.png)\n"
    );
    let _ = writeln!(s, "| model | fin | steady yaw rate (deg/s) | 10 s after release (deg/s) | residual (deg/s) | decay time constant (s) | slow eigenvalue's time constant (s) | stable | spiral loop width (deg) |\n|---|---|---|---|---|---|---|---|---|");
    for st in all {
        for set in &st.sets {
            let m = &set.pullout.1;
            let _ = writeln!(
                s,
                "| {} | {} | {:.2} | {} | {:.4} | {} | {:.2} | {} | {:.1} |",
                st.preset,
                set.label,
                m.yaw_rate_steady_deg_s,
                opt(m.yaw_rate_after_10s_deg_s),
                m.residual_yaw_rate_deg_s,
                opt(m.decay_time_constant_s),
                set.linear_time_constant_s,
                if m.stable { "yes" } else { "no" },
                loop_width_deg(&set.spiral)
            );
        }
    }
    s.push('\n');
    for st in all {
        let [bare, fin] = &st.sets;
        let (a, b) = (
            fin.pullout.1.decay_time_constant_s,
            bare.pullout.1.decay_time_constant_s,
        );
        let verdict = match (fin.pullout.1.stable, loop_width_deg(&fin.spiral)) {
            (true, 0.0) => "stays straight-line stable (no spiral loop)".to_string(),
            (_, w) => format!("loses straight-line stability (spiral loop {w:.1}° wide)"),
        };
        let why = match (a, b) {
            (Some(x), Some(y)) if x < y => "the erected fin makes the straight run more stable (a faster return to straight after the rudder is released): it turns the vehicle through its deflection and its added lift, not by destabilising it",
            (Some(_), Some(_)) => "the erected fin makes the straight run less stable (a slower return to straight): part of its turning gain is bought with directional stability, a reason to retract it for straight running",
            _ => "the decay could not be fitted",
        };
        let _ = writeln!(
            s,
            "* **{}**: with the fin the vehicle {verdict}; its yaw-rate decay after the pull-out {} ({} s → {} s): {why}.",
            st.preset,
            match (a, b) {
                (Some(x), Some(y)) => more_or_less(change_pct(x, y), "slows", "quickens"),
                _ => "cannot be fitted".to_string(),
            },
            opt(b),
            opt(a)
        );
    }
}

/// Depth keeping: a 6-DOF turn at depth and a depth change.
fn depth_keeping(s: &mut String, all: &[&ManeuverStudies]) {
    let _ = writeln!(
        s,
        "\n### Depth keeping: a 6-DOF turn at depth and a depth change\n\n![depth](depth.png)\n"
    );
    let _ = writeln!(s, "| model | fin | 6-DOF turn at 20°: yaw rate (deg/s) | largest depth deviation (m) | largest pitch (deg) | depth change 10 → 20 m: overshoot (m) | rise time (s) | settling time (s) |\n|---|---|---|---|---|---|---|---|");
    for st in all {
        for set in &st.sets {
            let (t, d) = (&set.turn_6dof.1, &set.depth_change.1);
            let _ = writeln!(
                s,
                "| {} | {} | {:.2} | {} | {} | {:.3} | {} | {} |",
                st.preset,
                set.label,
                t.yaw_rate_deg_s,
                opt(t.max_depth_deviation_m),
                opt(t.max_pitch_deg),
                d.depth_overshoot_m,
                opt(d.rise_time_s),
                opt(d.settling_time_s)
            );
        }
    }
    let _ = writeln!(
        s,
        "\nThe depth autopilot (docs/maneuvers.md) keeps the positively buoyant vehicle at its depth through the turn, where the open-loop 6-DOF run rises and broaches; the fin, acting in the horizontal plane, changes the turn's yaw rate and hence the roll and the vertical load the planes must hold, but not the depth loop's behaviour.\n"
    );
}
