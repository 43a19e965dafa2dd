//! The metrics of the running maneuver as they become known: the maneuver's own metrics (the same functions as
//! its subcommand) computed on the run as it stood at the playhead, as labelled rows for the panel.

use crate::engine::RunResult;
use crate::maneuvers::depth_change::DepthChangeMetrics;
use crate::maneuvers::pullout::PulloutMetrics;
use crate::maneuvers::turn_metrics::TurnMetrics;
use crate::maneuvers::zigzag::ZigzagMetrics;

use super::choice::{ManeuverChoice, ManeuverKind};

/// One labelled metric; `None` while it is not known yet.
pub type MetricRow = (String, Option<String>);

/// Shortest run (s) whose metrics are shown: before it every metric is still unknown.
pub const MIN_SPAN_S: f64 = 0.5;

fn value(v: Option<f64>, unit: &str) -> Option<String> {
    v.filter(|x| x.is_finite()).map(|x| format!("{x:.3} {unit}"))
}

fn list(v: &[f64], unit: &str) -> Option<String> {
    (!v.is_empty()).then(|| {
        let items: Vec<String> = v.iter().map(|x| format!("{x:.2}")).collect();
        format!("{} {unit}", items.join(", "))
    })
}

/// The metrics of `choice`'s standard maneuver known at `t_s` of `run`; `None` (a maneuver file, or a maneuver the
/// user took over) shows the turn metrics of a free run.
pub fn live_metrics(choice: Option<&ManeuverChoice>, run: &RunResult, t_s: f64) -> Vec<MetricRow> {
    let run = run.until(t_s);
    if run.end_time_s < MIN_SPAN_S {
        return Vec::new();
    }
    let row = |name: &str, v: Option<String>| (name.to_string(), v);
    let default = ManeuverChoice::default();
    let kind = choice.map_or(ManeuverKind::FreeRun, |c| c.kind);
    let choice = choice.unwrap_or(&default);
    match kind {
        ManeuverKind::FreeRun | ManeuverKind::Turn => {
            let m = TurnMetrics::from_run(&run);
            let mut rows = vec![
                row("yaw rate (late mean)", value(Some(m.yaw_rate_deg_s), "deg/s")),
                row("drift", value(Some(m.drift_deg), "deg")),
                row("radius U/r", value(Some(m.radius_u_over_r_m), "m")),
                row("advance at 90°", value(m.advance_m, "m")),
                row("transfer at 90°", value(m.transfer_m, "m")),
                row("tactical diameter", value(m.tactical_diameter_m, "m")),
            ];
            if kind == ManeuverKind::Turn {
                rows.insert(2, row("radius (circle fit)", value(m.radius_m, "m")));
            }
            if let Some(dz) = m.max_depth_deviation_m {
                rows.push(row("largest depth change", value(Some(dz), "m")));
            }
            rows
        }
        ManeuverKind::Zigzag => {
            let m = ZigzagMetrics::from_run(&run, &choice.zigzag_spec());
            vec![
                row("initial turning time", value(m.initial_turning_time_s, "s")),
                row("overshoots", list(&m.overshoot_deg, "deg")),
                row("switch times", list(&m.switch_times_s, "s")),
                row("period", value(m.period_s, "s")),
                row("largest yaw rate", value(Some(m.max_rate_deg_s), "deg/s")),
            ]
        }
        ManeuverKind::Pullout => {
            let spec = choice.pullout_spec();
            let released = run.end_time_s > spec.turn_duration_s;
            let m = PulloutMetrics::from_run(&run, &spec);
            vec![
                row("steady yaw rate", value(Some(m.yaw_rate_steady_deg_s), "deg/s")),
                row(
                    "yaw rate 10 s after release",
                    value(m.yaw_rate_after_10s_deg_s.filter(|_| released), "deg/s"),
                ),
                row(
                    "residual yaw rate",
                    value(Some(m.residual_yaw_rate_deg_s).filter(|_| released), "deg/s"),
                ),
                row(
                    "decay time constant",
                    value(m.decay_time_constant_s.filter(|_| released), "s"),
                ),
                row(
                    "straight-line stable",
                    released.then(|| if m.stable { "yes" } else { "no" }.to_string()),
                ),
            ]
        }
        ManeuverKind::Spiral => {
            let spec = choice.spiral_spec();
            let done = ((run.end_time_s / spec.hold_s).floor() as usize).min(spec.sequence().len());
            spec.direct_points(&run)
                .into_iter()
                .take(done)
                .map(|p| {
                    (
                        format!("{} {:+.1}°", p.branch, p.rudder_deg),
                        value(Some(p.yaw_rate_deg_s), "deg/s"),
                    )
                })
                .collect()
        }
        ManeuverKind::DepthChange => {
            let m = DepthChangeMetrics::from_run(&run, &choice.depth_change_spec());
            vec![
                row("depth now", value(Some(m.final_depth_m), "m")),
                row("overshoot", value(Some(m.depth_overshoot_m), "m")),
                row("rise time", value(m.rise_time_s, "s")),
                row("settling time", value(m.settling_time_s, "s")),
                row("largest pitch", value(Some(m.max_pitch_deg), "deg")),
            ]
        }
    }
}
