//! `dorsal sweep`: turning circles over a product of parameters, in parallel, as CSV (one row per run).

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::Args;

use super::args::{apply_dorsal, check_rudder, load_vehicle, positive};
use super::recording::RecordingArgs;
use super::turn::parse_dof;
use crate::maneuver::sweep::{run_sweep, SweepAxes, SweepRow};
use crate::maneuver::turn::TurnSpec;
use crate::model::motion::Dof;
use crate::model::vehicle::{DorsalOverride, DEFAULT_PRESET};
use crate::output::AtomicOutput;
use crate::record;

/// Flags of `dorsal sweep`. Each axis is `START:STOP:STEP` (inclusive) or a comma list.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    /// Rudder angles (deg).
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true)]
    pub rudder: String,
    /// Dorsal-fin angles (deg); deploys the fin.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true)]
    pub dorsal_angle: Option<String>,
    /// Dorsal-fin centre x (m, positive forward of the CG); deploys the fin.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true)]
    pub dorsal_x: Option<String>,
    /// Dorsal-fin areas (m²); deploys the fin.
    #[arg(long, value_name = "RANGE", conflicts_with = "dorsal_area_ratio")]
    pub dorsal_area: Option<String>,
    /// Dorsal-fin area as a multiple of one rudder fin's area (Table 5); deploys the fin.
    #[arg(long, value_name = "RANGE")]
    pub dorsal_area_ratio: Option<String>,
    /// Rudder area as a multiple of the vehicle file's (Table 5).
    #[arg(long, value_name = "RANGE")]
    pub rudder_area_ratio: Option<String>,
    /// Retract the dorsal fin.
    #[arg(long, conflicts_with_all = ["dorsal_angle", "dorsal_x", "dorsal_area", "dorsal_area_ratio"])]
    pub no_dorsal: bool,
    /// Vehicle file (TOML) or preset name.
    #[arg(long, value_name = "FILE|PRESET", default_value = DEFAULT_PRESET)]
    pub vehicle: String,
    /// Degrees of freedom: 3 or 6.
    #[arg(long, value_name = "3|6", default_value = "3", value_parser = parse_dof)]
    pub dof: Dof,
    /// Simulated time of each run (s).
    #[arg(long, value_name = "S", default_value_t = 65.0, value_parser = positive, allow_negative_numbers = true)]
    pub duration: f64,
    /// Write the CSV here (default: standard output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Output sample rate (Hz) of the recorded time histories.
    #[arg(long, value_name = "HZ", default_value_t = 50.0, value_parser = positive, allow_negative_numbers = true)]
    pub sample_rate: f64,
    #[command(flatten)]
    pub recording: RecordingArgs,
}

/// Most runs one sweep may ask for.
const MAX_RUNS: usize = 200_000;

/// Parses `START:STOP:STEP` (inclusive of STOP within rounding) or `a,b,c` or a single number.
pub fn parse_range(flag: &str, text: &str) -> Result<Vec<f64>> {
    let number = |s: &str| -> Result<f64> {
        let v: f64 = s
            .trim()
            .parse()
            .map_err(|_| anyhow::anyhow!("{flag} {text}: `{s}` is not a number"))?;
        if !v.is_finite() {
            bail!("{flag} {text}: `{s}` is not a finite number");
        }
        Ok(v)
    };
    let values = if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            bail!("{flag} {text}: a range is START:STOP:STEP");
        }
        let (start, stop, step) = (number(parts[0])?, number(parts[1])?, number(parts[2])?);
        if step <= 0.0 {
            bail!("{flag} {text}: STEP must be greater than 0");
        }
        if stop < start {
            bail!("{flag} {text}: STOP is below START (the sweep would be empty)");
        }
        let count = ((stop - start) / step + 1e-9).floor() as usize + 1;
        if count > MAX_RUNS {
            bail!("{flag} {text}: {count} values, at most {MAX_RUNS}");
        }
        // Rounded to 12 decimals so that 0:0.4:0.1 gives 0.3, not 0.30000000000000004.
        (0..count)
            .map(|i| ((start + i as f64 * step) * 1e12).round() / 1e12)
            .collect()
    } else {
        text.split(',').map(number).collect::<Result<Vec<_>>>()?
    };
    if values.is_empty() {
        bail!("{flag} {text}: empty sweep");
    }
    Ok(values)
}

/// Runs `dorsal sweep`.
pub fn run(args: &SweepArgs) -> Result<()> {
    let opt = |flag: &str, v: &Option<String>| v.as_deref().map(|t| parse_range(flag, t)).transpose();
    let axes = SweepAxes {
        rudder_deg: parse_range("--rudder", &args.rudder)?,
        dorsal_angle_deg: opt("--dorsal-angle", &args.dorsal_angle)?,
        dorsal_x_m: opt("--dorsal-x", &args.dorsal_x)?,
        dorsal_area_m2: opt("--dorsal-area", &args.dorsal_area)?,
        dorsal_area_ratio: opt("--dorsal-area-ratio", &args.dorsal_area_ratio)?,
        rudder_area_ratio: opt("--rudder-area-ratio", &args.rudder_area_ratio)?,
    };
    let mut base = load_vehicle(&args.vehicle)?;
    if args.no_dorsal {
        base.dorsal_fin.deployed = false;
    }
    for &r in &axes.rudder_deg {
        check_rudder("--rudder", r, &base)?;
    }
    for ratio in axes
        .rudder_area_ratio
        .iter()
        .flatten()
        .chain(axes.dorsal_area_ratio.iter().flatten())
    {
        if *ratio <= 0.0 || *ratio > 20.0 {
            bail!("area ratio {ratio}: allowed (0, 20]");
        }
    }
    let points = axes.points();
    if points.len() > MAX_RUNS {
        bail!("the sweep asks for {} runs, at most {MAX_RUNS}", points.len());
    }
    // Check every point's vehicle before any work, naming the flag of a bad value.
    for p in &points {
        let mut dorsal = p.dorsal;
        if let Some(ratio) = p.dorsal_area_ratio {
            dorsal = DorsalOverride {
                area_m2: Some(ratio * base.rudder.area_m2),
                ..dorsal
            };
        }
        apply_dorsal(&dorsal, &base)?;
        p.vehicle(&base)?;
    }
    let out = args
        .csv
        .as_deref()
        .map(|p| AtomicOutput::reserve(p, "--csv"))
        .transpose()?;
    if args.sample_rate > 1000.0 {
        bail!("--sample-rate {}: at most 1000 Hz", args.sample_rate);
    }
    let rrd = args.recording.reserve()?;
    let recording = match args.recording.wanted() {
        true => Some(args.recording.open(rrd, rerun::blueprint::Blueprint::auto())?),
        false => None,
    };
    let record_errors = std::sync::Mutex::new(Vec::new());
    let bar = indicatif::ProgressBar::new(points.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta}")
            .expect("the template is valid"),
    );
    let spec = TurnSpec {
        dof: args.dof,
        duration_s: args.duration,
        sample_interval_s: 1.0 / args.sample_rate,
        ..Default::default()
    };
    let rows = run_sweep(&base, &points, &spec, &|point, model, turn| {
        if let Some(rec) = &recording {
            let prefix = format!("runs/{}", point.path(&axes));
            if let Err(e) = record::log_turn(&rec.stream, &prefix, model, turn) {
                record_errors.lock().expect("no poisoned lock").push(e.to_string());
            }
        }
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    if let Some(e) = record_errors.into_inner().expect("no poisoned lock").into_iter().next() {
        bail!("--rrd: recording failed: {e}");
    }
    if let Some(rec) = recording {
        rec.finish()?;
    }
    let text = sweep_csv(&rows);
    match out {
        Some(out) => out.write_all(text.as_bytes())?,
        None => print!("{text}"),
    }
    Ok(())
}

/// The sweep's CSV: the parameters and the turn metrics as columns (empty cells where not reached).
pub fn sweep_csv(rows: &[SweepRow]) -> String {
    let mut s = String::from(
        "rudder_deg,dorsal_deployed,dorsal_angle_deg,dorsal_x_m,dorsal_area_m2,rudder_area_ratio,radius_m,radius_u_over_r_m,yaw_rate_deg_s,drift_deg,surge_m_s,speed_m_s,advance_m,transfer_m,time_to_90_deg_s,tactical_diameter_m,settle_time_s,rise_time_s,overshoot_pct\n",
    );
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6}"));
    for r in rows {
        let m = &r.metrics;
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{:.6},{:.6},{:.6},{:.6},{:.6},{},{},{},{},{},{},{:.4}",
            r.point.rudder_deg,
            r.dorsal_deployed,
            r.dorsal_angle_deg,
            r.dorsal_x_m,
            r.dorsal_area_m2,
            r.point.rudder_area_ratio,
            opt(m.radius_m),
            m.radius_u_over_r_m,
            m.yaw_rate_deg_s,
            m.drift_deg,
            m.surge_m_s,
            m.speed_m_s,
            opt(m.advance_m),
            opt(m.transfer_m),
            opt(m.time_to_90_deg_s),
            opt(m.tactical_diameter_m),
            opt(m.settle_time_s),
            opt(m.rise_time_s),
            m.overshoot_pct
        );
    }
    s
}
