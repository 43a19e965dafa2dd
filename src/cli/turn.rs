//! `dorsal turn`: one constant-rudder turning circle, its metrics and its steady force balance.

use std::fmt::Write as _;

use anyhow::Result;
use clap::Args;

use super::args::{check_rudder, finite, positive};
use super::maneuver::{run_one, LabelledRun, ManeuverFlags, Study};
use crate::analysis::balance::grouped;
use crate::engine::program::{Maneuver, VehicleChoice, MAX_DURATION_S};
use crate::engine::RunResult;
use crate::maneuvers::turn::{run_turn, TurnSpec};
use crate::maneuvers::turn_metrics::TurnMetrics;
use crate::model::motion::{Dof, FinnedModel, Model};
use crate::model::vehicle::{exact_number, Vehicle};

/// Flags of `dorsal turn`.
#[derive(Debug, Clone, Args)]
pub struct TurnArgs {
    /// Rudder angle after the step at t = 0 (deg; positive turns to starboard).
    #[arg(long, value_name = "DEG", value_parser = finite, allow_negative_numbers = true)]
    pub rudder: f64,
    /// Simulated time (s, at most 7200).
    #[arg(long, value_name = "S", default_value_t = 65.0, value_parser = positive, allow_negative_numbers = true)]
    pub duration: f64,
    #[command(flatten)]
    pub flags: ManeuverFlags,
}

impl TurnArgs {
    fn spec(&self) -> TurnSpec {
        TurnSpec {
            rudder_deg: self.rudder,
            dof: self.flags.dof.unwrap_or(Dof::Three),
            duration_s: self.duration,
            sample_interval_s: 1.0 / self.flags.sample_rate,
            ..Default::default()
        }
    }
}

impl Study for TurnArgs {
    fn primary(&self, vehicle: VehicleChoice) -> Maneuver {
        self.spec().maneuver(vehicle)
    }

    fn run(&self, vehicle: &Vehicle, flags: &ManeuverFlags) -> Result<Vec<LabelledRun>> {
        Ok(vec![run_one(
            vehicle,
            &flags.apply(self.primary(flags.choice())),
            "turn",
        )?])
    }

    fn metrics(&self, runs: &[LabelledRun]) -> serde_json::Value {
        turn_json(&runs[0].models, &runs[0].run, self.rudder)
    }

    fn summary(&self, vehicle: &Vehicle, runs: &[LabelledRun], _metrics: &serde_json::Value) -> String {
        summary(vehicle, &runs[0].models, &runs[0].run, self.rudder)
    }
}

/// Parses `--dof`.
pub fn parse_dof(text: &str) -> Result<Dof, String> {
    match text {
        "3" => Ok(Dof::Three),
        "6" => Ok(Dof::Six),
        _ => Err(format!("`{text}`: expected 3 or 6")),
    }
}

/// Runs `dorsal turn`.
pub fn run(args: &TurnArgs) -> Result<()> {
    let vehicle = args.flags.vehicle.vehicle()?;
    check_rudder("--rudder", args.rudder, &vehicle)?;
    if args.duration > MAX_DURATION_S {
        anyhow::bail!("--duration {}: at most {MAX_DURATION_S} s", exact_number(args.duration));
    }
    super::maneuver::execute(args, &args.flags)
}

/// The main job without a window: a 10° turning circle of the default vehicle, summarised.
pub fn run_default() -> Result<()> {
    let vehicle = Vehicle::default_remus();
    let model = Model::new(&vehicle);
    let turn = run_turn(&model, &TurnSpec::default())?;
    crate::out!(
        "{}",
        summary(&vehicle, &FinnedModel::fixed(model), &turn.run, turn.spec.rudder_deg)
    );
    crate::outln!(
        "\n(no display or no viewer in this build: `dorsal --help` lists the maneuvers, coeffs, sweep, report and screenshot)"
    );
    Ok(())
}

/// The `--json` object of a turn: the metrics, the steady force balance by group, and in 6-DOF the depth and
/// pitch deviations.
pub fn turn_json(models: &FinnedModel, run: &RunResult, rudder_deg: f64) -> serde_json::Value {
    let m = TurnMetrics::from_run(run);
    let breakdown = run.forces_at(models, run.samples.len() - 1);
    let forces: serde_json::Map<String, serde_json::Value> = grouped(&breakdown)
        .into_iter()
        .map(|(name, w)| (name.to_string(), serde_json::json!({ "X": w[0], "Y": w[1], "N": w[5] })))
        .collect();
    let last = run.last();
    let mut json = serde_json::json!({
        "radius_m": m.radius_m,
        "radius_u_over_r_m": finite_or_null(m.radius_u_over_r_m),
        "yaw_rate_deg_s": m.yaw_rate_deg_s,
        "drift_deg": m.drift_deg,
        "surge_m_s": m.surge_m_s,
        "speed_m_s": m.speed_m_s,
        "advance_m": m.advance_m,
        "transfer_m": m.transfer_m,
        "time_to_90_deg_s": m.time_to_90_deg_s,
        "tactical_diameter_m": m.tactical_diameter_m,
        "settle_time_s": m.settle_time_s,
        "rise_time_s": m.rise_time_s,
        "overshoot_pct": m.overshoot_pct,
        "forces": forces,
        "rudder_deg": rudder_deg,
        "dorsal_deployed": last.fin_fraction > 0.0,
        "dorsal_angle_deg": last.actual.dorsal_rad.to_degrees(),
        "dof": run.maneuver.dof,
        "duration_s": run.maneuver.duration_s,
        "vehicle": models.nearest(last.fin_fraction).vehicle.name,
    });
    if run.maneuver.dof() == Dof::Six {
        let map = json.as_object_mut().expect("an object");
        map.insert("depth_m".into(), serde_json::json!(last.state.position_m.z));
        map.insert(
            "max_depth_deviation_m".into(),
            serde_json::json!(m.max_depth_deviation_m),
        );
        map.insert("max_pitch_deg".into(), serde_json::json!(m.max_pitch_deg));
        map.insert(
            "depth_autopilot".into(),
            serde_json::json!(run.maneuver.depth_hold_at_start()),
        );
    }
    json
}

fn finite_or_null(value: f64) -> Option<f64> {
    value.is_finite().then_some(value)
}

fn fmt_opt(value: Option<f64>, unit: &str) -> String {
    value.map_or("not reached".to_string(), |v| format!("{v:.2} {unit}"))
}

/// The text summary of a turn.
pub fn summary(vehicle: &Vehicle, models: &FinnedModel, run: &RunResult, rudder_deg: f64) -> String {
    let m = TurnMetrics::from_run(run);
    let mut s = String::new();
    let dorsal = format!("dorsal fin {}", vehicle.dorsal_fin.describe());
    let dof = format!("{}-DOF", run.maneuver.dof);
    let _ = writeln!(
        s,
        "{} — rudder {:+.1}°, {dorsal}, {dof}, {:.0} s",
        vehicle.name, rudder_deg, run.maneuver.duration_s
    );
    let _ = writeln!(
        s,
        "  turning radius   {} (circle fit), {:.2} m (U/r)",
        fmt_opt(m.radius_m, "m"),
        m.radius_u_over_r_m
    );
    let _ = writeln!(s, "  yaw rate         {:.3} deg/s", m.yaw_rate_deg_s);
    let _ = writeln!(s, "  drift angle      {:.3} deg", m.drift_deg);
    let _ = writeln!(s, "  surge / speed    {:.4} / {:.4} m/s", m.surge_m_s, m.speed_m_s);
    let _ = writeln!(
        s,
        "  advance          {}   transfer {}   (at 90°, reached at {})",
        fmt_opt(m.advance_m, "m"),
        fmt_opt(m.transfer_m, "m"),
        fmt_opt(m.time_to_90_deg_s, "s")
    );
    let _ = writeln!(s, "  tactical diam.   {}", fmt_opt(m.tactical_diameter_m, "m"));
    let _ = writeln!(
        s,
        "  rise time (90 %) {}   overshoot {:.2} %   settling (2 %) {}",
        fmt_opt(m.rise_time_s, "s"),
        m.overshoot_pct,
        fmt_opt(m.settle_time_s, "s")
    );
    if let (Some(depth), Some(pitch)) = (m.max_depth_deviation_m, m.max_pitch_deg) {
        let _ =
            writeln!(
            s,
            "  depth            {:.3} m at the end, largest deviation {depth:.3} m, largest |pitch| {pitch:.2}° ({})",
            run.last().state.position_m.z,
            if run.maneuver.depth_hold_at_start() { "depth autopilot" } else { "open loop" }
        );
    }
    let _ = writeln!(s, "  steady force balance (N, N·m):");
    let _ = writeln!(s, "    {:<14} {:>10} {:>10} {:>10}", "group", "X", "Y", "N");
    let breakdown = run.forces_at(models, run.samples.len() - 1);
    for (name, w) in grouped(&breakdown) {
        let _ = writeln!(s, "    {:<14} {:>10.4} {:>10.4} {:>10.4}", name, w[0], w[1], w[5]);
    }
    let total = breakdown.total();
    let _ = writeln!(
        s,
        "    {:<14} {:>10.4} {:>10.4} {:>10.4}",
        "sum", total[0], total[1], total[5]
    );
    s
}
