//! `dorsal turn`: one constant-rudder turning circle, its metrics and its steady force balance.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use super::args::{check_rudder, finite, positive, VehicleArgs};
use super::recording::RecordingArgs;
use crate::maneuver::balance::grouped;
use crate::maneuver::metrics::TurnMetrics;
use crate::maneuver::turn::{run_turn, Turn, TurnSpec};
use crate::model::motion::{Dof, Model};
use crate::model::vehicle::Vehicle;
use crate::output::AtomicOutput;
use crate::record;

/// Flags of `dorsal turn`.
#[derive(Debug, Clone, Args)]
pub struct TurnArgs {
    /// Rudder angle after the step at t = 0 (deg; positive turns to starboard).
    #[arg(long, value_name = "DEG", value_parser = finite, allow_negative_numbers = true)]
    pub rudder: f64,
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    /// Degrees of freedom: 3 (horizontal plane, the thesis's) or 6 (the full model).
    #[arg(long, value_name = "3|6", default_value = "3", value_parser = parse_dof)]
    pub dof: Dof,
    /// Simulated time (s).
    #[arg(long, value_name = "S", default_value_t = 65.0, value_parser = positive, allow_negative_numbers = true)]
    pub duration: f64,
    /// Output sample rate (Hz) of the time history, CSV and recording.
    #[arg(long, value_name = "HZ", default_value_t = 50.0, value_parser = positive, allow_negative_numbers = true)]
    pub sample_rate: f64,
    /// Print one JSON object instead of the text summary.
    #[arg(long)]
    pub json: bool,
    /// Write the time history as CSV.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    #[command(flatten)]
    pub recording: RecordingArgs,
}

/// Parses `--dof`.
pub fn parse_dof(text: &str) -> Result<Dof, String> {
    match text {
        "3" => Ok(Dof::Three),
        "6" => Ok(Dof::Six),
        _ => Err(format!("`{text}`: expected 3 or 6")),
    }
}

/// Longest simulated time accepted (s).
const MAX_DURATION_S: f64 = 3600.0;

/// Runs `dorsal turn`.
pub fn run(args: &TurnArgs) -> Result<()> {
    let vehicle = args.vehicle.vehicle()?;
    check_rudder("--rudder", args.rudder, &vehicle)?;
    if args.duration > MAX_DURATION_S {
        anyhow::bail!("--duration {}: at most {MAX_DURATION_S} s", args.duration);
    }
    if args.sample_rate > 1000.0 {
        anyhow::bail!("--sample-rate {}: at most 1000 Hz", args.sample_rate);
    }
    let csv = args
        .csv
        .as_deref()
        .map(|p| AtomicOutput::reserve(p, "--csv"))
        .transpose()?;
    let rrd = args.recording.reserve()?;
    let model = Model::new(&vehicle);
    let spec = TurnSpec {
        rudder_deg: args.rudder,
        dof: args.dof,
        duration_s: args.duration,
        sample_interval_s: 1.0 / args.sample_rate,
        ..Default::default()
    };
    let turn = run_turn(&model, &spec)?;
    if let Some(out) = csv {
        out.write_all(time_history_csv(&model, &turn).as_bytes())?;
    }
    if args.recording.wanted() {
        let recording = args.recording.open(rrd, record::blueprint(""))?;
        record::log_turn(&recording.stream, "", &model, &turn)?;
        recording.finish()?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&turn_json(&model, &turn))?);
    } else {
        print!("{}", summary(&vehicle, &model, &turn));
    }
    Ok(())
}

/// The main job without a window: a 10° turning circle of the default vehicle, summarised.
pub fn run_default() -> Result<()> {
    let vehicle = Vehicle::default_remus();
    let model = Model::new(&vehicle);
    let turn = run_turn(&model, &TurnSpec::default())?;
    print!("{}", summary(&vehicle, &model, &turn));
    println!(
        "\n(no display or no viewer in this build: `dorsal --help` lists coeffs, turn, sweep, report and screenshot)"
    );
    Ok(())
}

/// The `--json` object of a turn: the metrics and the steady force balance by group.
pub fn turn_json(model: &Model, turn: &Turn) -> serde_json::Value {
    let m = &turn.metrics;
    let breakdown = turn.forces_at(model, turn.samples().len() - 1);
    let forces: serde_json::Map<String, serde_json::Value> = grouped(&breakdown)
        .into_iter()
        .map(|(name, w)| (name.to_string(), serde_json::json!({ "X": w[0], "Y": w[1], "N": w[5] })))
        .collect();
    serde_json::json!({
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
        "rudder_deg": turn.spec.rudder_deg,
        "dorsal_deployed": model.coefficients.dorsal.is_some(),
        "dorsal_angle_deg": turn.controls().dorsal_rad.to_degrees(),
        "dof": turn.spec.dof.count(),
        "duration_s": turn.spec.duration_s,
        "vehicle": model.vehicle.name,
    })
}

fn finite_or_null(value: f64) -> Option<f64> {
    value.is_finite().then_some(value)
}

fn fmt_opt(value: Option<f64>, unit: &str) -> String {
    value.map_or("not reached".to_string(), |v| format!("{v:.2} {unit}"))
}

/// The text summary of a turn.
pub fn summary(vehicle: &Vehicle, model: &Model, turn: &Turn) -> String {
    let m: &TurnMetrics = &turn.metrics;
    let mut s = String::new();
    let dorsal = format!("dorsal fin {}", vehicle.dorsal_fin.describe());
    let dof = format!("{}-DOF", turn.spec.dof.count());
    let _ = writeln!(
        s,
        "{} — rudder {:+.1}°, {dorsal}, {dof}, {:.0} s",
        vehicle.name, turn.spec.rudder_deg, turn.spec.duration_s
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
    let _ = writeln!(s, "  steady force balance (N, N·m):");
    let _ = writeln!(s, "    {:<14} {:>10} {:>10} {:>10}", "group", "X", "Y", "N");
    let breakdown = turn.forces_at(model, turn.samples().len() - 1);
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

/// The time history as CSV: state, angles and each group's X, Y, N at every sample.
pub fn time_history_csv(model: &Model, turn: &Turn) -> String {
    let mut s = String::from(
        "time_s,x_m,y_m,z_m,roll_deg,pitch_deg,heading_deg,u_m_s,v_m_s,w_m_s,p_deg_s,q_deg_s,r_deg_s,speed_m_s,drift_deg,rudder_deg,dorsal_deg",
    );
    let groups = grouped(&turn.forces_at(model, 0));
    for (name, _) in &groups {
        let _ = write!(s, ",{name}_X_n,{name}_Y_n,{name}_N_nm");
    }
    s.push('\n');
    let (rudder, dorsal) = (
        turn.controls().rudder_rad.to_degrees(),
        turn.controls().dorsal_rad.to_degrees(),
    );
    for (i, sample) in turn.samples().iter().enumerate() {
        let st = &sample.state;
        let (p, a, v, w) = (st.position_m, st.attitude_rad, st.velocity_m_s, st.rate_rad_s);
        let _ = write!(
            s,
            "{:.4},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{rudder},{dorsal}",
            sample.time_s,
            p.x,
            p.y,
            p.z,
            a.x.to_degrees(),
            a.y.to_degrees(),
            a.z.to_degrees(),
            v.x,
            v.y,
            v.z,
            w.x.to_degrees(),
            w.y.to_degrees(),
            w.z.to_degrees(),
            st.speed_m_s(),
            st.drift_rad().to_degrees()
        );
        for (_, f) in grouped(&turn.forces_at(model, i)) {
            let _ = write!(s, ",{:.6},{:.6},{:.6}", f[0], f[1], f[5]);
        }
        s.push('\n');
    }
    s
}
