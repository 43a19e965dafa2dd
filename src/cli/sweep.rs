//! `dorsal sweep`: turns, zig-zags or pull-outs over a product of parameters, in parallel, as CSV (one row per
//! run, streamed chunk by chunk).

use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::{Args, ValueEnum};

use super::args::{apply_dorsal, check_rudder, finite, load_vehicle, positive, range_number};
use super::recording::RecordingArgs;
use super::turn::parse_dof;
use crate::maneuver::engine::{self, RunError, RunResult};
use crate::maneuver::program::{VehicleChoice, MAX_DURATION_S};
use crate::maneuver::pullout::{PulloutMetrics, PulloutSpec};
use crate::maneuver::sweep::{for_each_point, turn_row, SweepAxes, SweepError, SweepPoint, SweepRow};
use crate::maneuver::turn::{run_turn, TurnSpec};
use crate::maneuver::zigzag::{ZigzagMetrics, ZigzagSpec};
use crate::model::motion::{Dof, FinnedModel, Model};
use crate::model::vehicle::{DorsalOverride, DEFAULT_PRESET};
use crate::output::{check_distinct, refuse_stdout, AtomicOutput};
use crate::record;

/// Flags of `dorsal sweep`. Each axis is `START:STOP:STEP` (inclusive) or a comma list.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    /// Rudder angles (deg, within the vehicle's limit, ±30° for the presets).
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true)]
    pub rudder: String,
    /// Dorsal-fin angles (deg, within the vehicle's limit, ±45° for the presets); deploys the fin.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true)]
    pub dorsal_angle: Option<String>,
    /// Dorsal-fin centre x (m, positive forward of the CG; the chord must lie on the hull); deploys the fin.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true)]
    pub dorsal_x: Option<String>,
    /// Dorsal-fin areas (m², in (0, 1]; the chord must fit on the hull); deploys the fin.
    #[arg(long, value_name = "RANGE", conflicts_with = "dorsal_area_ratio")]
    pub dorsal_area: Option<String>,
    /// Dorsal-fin area as a multiple of one rudder fin's area (Table 5; in (0, 20]); deploys the fin.
    #[arg(long, value_name = "RANGE")]
    pub dorsal_area_ratio: Option<String>,
    /// Rudder area as a multiple of the vehicle file's (Table 5; in (0, 20]).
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
    /// Simulated time of each run (s, at most 3600).
    #[arg(long, value_name = "S", default_value_t = 65.0, value_parser = positive, allow_negative_numbers = true)]
    pub duration: f64,
    /// Write the CSV here (default, or `-`: standard output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Output sample rate (Hz, at most 1000) of the recorded time histories.
    #[arg(long, value_name = "HZ", default_value_t = 50.0, value_parser = positive, allow_negative_numbers = true)]
    pub sample_rate: f64,
    /// The maneuver run at every point: a turn (the default), a zig-zag (the rudder axis is δ) or a pull-out.
    #[arg(long, value_enum, default_value = "turn")]
    pub maneuver: SweptManeuver,
    /// Zig-zag: the switching heading change ψs (deg, in (0, 180)).
    #[arg(long, value_name = "DEG", default_value_t = 10.0, value_parser = finite, allow_negative_numbers = true)]
    pub switch: f64,
    /// Zig-zag: the number of switches (1 to 100).
    #[arg(long, value_name = "N", default_value_t = 4)]
    pub switches: usize,
    /// Pull-out: the turn's length before the release (s).
    #[arg(long, value_name = "S", default_value_t = 60.0, value_parser = positive, allow_negative_numbers = true)]
    pub turn_duration: f64,
    /// Pull-out: the time after the release (s, at least 10).
    #[arg(long, value_name = "S", default_value_t = 60.0, value_parser = positive, allow_negative_numbers = true)]
    pub after: f64,
    #[command(flatten)]
    pub recording: RecordingArgs,
    /// Record every run's full time series, scene and forces (as `turn --rrd` does) instead of each run's decimated
    /// trajectory and metrics; about 0.7 kB per sample, so large for big sweeps.
    #[arg(long)]
    pub rrd_full: bool,
}

/// The maneuver of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SweptManeuver {
    /// A constant-rudder turn (the turn metrics).
    Turn,
    /// A zig-zag δ/ψs (its overshoots and times).
    Zigzag,
    /// A pull-out from a starboard turn (its decay and residual).
    Pullout,
}

/// The metric columns of a zig-zag sweep.
const ZIGZAG_COLUMNS: &str =
    "overshoot_1_deg,overshoot_2_deg,initial_turning_time_s,time_to_check_1_s,period_s,max_yaw_rate_deg_s";
/// The metric columns of a pull-out sweep.
const PULLOUT_COLUMNS: &str =
    "yaw_rate_steady_deg_s,yaw_rate_after_10s_deg_s,residual_yaw_rate_deg_s,decay_time_constant_s,stable";

/// Most runs one sweep may ask for.
const MAX_RUNS: usize = 200_000;
/// Most samples one run of a sweep may hold (--duration × --sample-rate): about 224 MB per worker thread.
const MAX_SAMPLES_PER_RUN: f64 = 1e6;
/// Most samples a whole sweep may compute (runs × samples per run).
const MAX_SWEEP_SAMPLES: f64 = 1e9;
/// Recording size per sample of a full run (bytes), measured on a 65 s turn (2.1 MB for 3251 samples).
const FULL_BYTES_PER_SAMPLE: f64 = 650.0;
/// Recording size per run of a compact sweep recording (bytes): trajectory, metrics, index; measured.
const COMPACT_BYTES_PER_RUN: f64 = 6_000.0;

/// Parses `START:STOP:STEP` (inclusive of STOP within rounding) or `a,b,c` or a single number.
pub fn parse_range(flag: &str, text: &str) -> Result<Vec<f64>> {
    let number = |s: &str| range_number(flag, text, s);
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
        // Counted in floating point first: a tiny STEP must not overflow the count.
        let count = ((stop - start) / step + 1e-9).floor() + 1.0;
        if count.is_nan() || count > MAX_RUNS as f64 {
            bail!("{flag} {text}: {count:.3e} values, at most {MAX_RUNS} (STEP {step:e} is too small)");
        }
        let count = count as usize;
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
    let mut base = load_vehicle("--vehicle", &args.vehicle)?;
    if args.no_dorsal {
        base.dorsal_fin.deployed = false;
    }
    for &r in &axes.rudder_deg {
        check_rudder("--rudder", r, &base)?;
    }
    for (flag, ratios) in [
        ("--rudder-area-ratio", &axes.rudder_area_ratio),
        ("--dorsal-area-ratio", &axes.dorsal_area_ratio),
    ] {
        if let Some(bad) = ratios.iter().flatten().find(|r| !(**r > 0.0 && **r <= 20.0)) {
            bail!("{flag} {bad}: allowed (0, 20] (a multiple of the vehicle file's rudder-fin area)");
        }
    }
    let points = axes.points();
    if points.len() > MAX_RUNS {
        bail!("the sweep asks for {} runs, at most {MAX_RUNS}", points.len());
    }
    if args.duration > MAX_DURATION_S {
        bail!("--duration {}: at most {MAX_DURATION_S} s", args.duration);
    }
    // Bounded work: the samples of one run are held in memory, and the whole sweep's are computed.
    let per_run = match args.maneuver {
        SweptManeuver::Pullout => args.turn_duration + args.after,
        _ => args.duration,
    } * args.sample_rate
        + 1.0;
    if per_run > MAX_SAMPLES_PER_RUN {
        bail!(
            "--duration × --sample-rate: {per_run:.3e} samples per run, at most {MAX_SAMPLES_PER_RUN:e} (lower \
             --sample-rate; the metrics do not depend on it)"
        );
    }
    let total = per_run * points.len() as f64;
    if total > MAX_SWEEP_SAMPLES {
        bail!(
            "the sweep asks for {} runs × {per_run:.3e} samples = {total:.3e} samples, at most {MAX_SWEEP_SAMPLES:e}",
            points.len()
        );
    }
    // Check every distinct vehicle of the points before any work, naming the flag of a bad value.
    let mut checked = std::collections::HashSet::new();
    for p in points.iter().filter(|p| checked.insert(p.vehicle_key())) {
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
    match args.maneuver {
        SweptManeuver::Zigzag if !(args.switch > 0.0 && args.switch < 180.0) => {
            bail!("--switch {}: allowed (0, 180) deg", args.switch)
        }
        SweptManeuver::Zigzag if !(1..=100).contains(&args.switches) => {
            bail!("--switches {}: allowed 1 to 100", args.switches)
        }
        SweptManeuver::Zigzag | SweptManeuver::Pullout if axes.rudder_deg.contains(&0.0) => {
            bail!("--rudder: a zig-zag or pull-out needs a rudder angle, not 0")
        }
        SweptManeuver::Pullout if args.after < 10.0 => bail!("--after {}: at least 10 s", args.after),
        SweptManeuver::Pullout if args.turn_duration + args.after > MAX_DURATION_S => {
            bail!("--turn-duration + --after: at most {MAX_DURATION_S} s")
        }
        _ => {}
    }
    // `--csv -` is standard output, as no --csv.
    let csv_path = args.csv.as_deref().filter(|p| p.as_os_str() != "-");
    refuse_stdout("--rrd", args.recording.rrd.as_deref())?;
    check_distinct(&[("--csv", csv_path), ("--rrd", args.recording.rrd.as_deref())])?;
    let mut out = csv_path.map(|p| AtomicOutput::reserve(p, "--csv")).transpose()?;
    if args.sample_rate > 1000.0 {
        bail!("--sample-rate {}: at most 1000 Hz", args.sample_rate);
    }
    let rrd = args.recording.reserve()?;
    if args.recording.wanted() {
        let bytes = if args.rrd_full {
            total * FULL_BYTES_PER_SAMPLE
        } else {
            points.len() as f64 * COMPACT_BYTES_PER_RUN
        };
        eprintln!(
            "recording: about {:.1} MB ({} runs, {})",
            bytes / 1e6,
            points.len(),
            if args.rrd_full {
                "full time series"
            } else {
                "decimated trajectories and metrics; --rrd-full for every sample"
            }
        );
    }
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
    let header: Vec<&str> = PARAMETER_COLUMNS
        .split(',')
        .chain(columns_of(args.maneuver).split(','))
        .collect();
    let observe = |point: &SweepPoint, models: &FinnedModel, run: &RunResult, row: &str| {
        if let Some(rec) = &recording {
            let path = point.path(&axes);
            let logged = if args.rrd_full {
                record::log_run(&rec.stream, &format!("runs/{path}"), models, run)
            } else {
                record::log_sweep_run(&rec.stream, point.index, &path, run, &header, row)
            };
            if let Err(e) = logged {
                record_errors.lock().expect("no poisoned lock").push(e.to_string());
            }
        }
        bar.inc(1);
    };
    let columns = columns_of(args.maneuver);
    let mut write = |text: &str| -> Result<(), SweepError> {
        match out.as_mut() {
            Some(out) => out
                .append(text.as_bytes())
                .map_err(|e| SweepError::Output(format!("--csv: {e:#}"))),
            None => super::stdout::write(text).map_err(|e| SweepError::Output(format!("{e:#}"))),
        }
    };
    write(&format!("{PARAMETER_COLUMNS},{columns}\n"))?;
    let each = |p: &SweepPoint, model: &Model| -> Result<String, SweepError> {
        let diverged = |source: RunError| SweepError::Diverged {
            rudder_deg: p.rudder_deg,
            source,
        };
        let models = FinnedModel::fixed(model.clone());
        let run_maneuver = |maneuver| engine::run(&model.vehicle, &models, &maneuver).map_err(diverged);
        let (run, cells) = match args.maneuver {
            SweptManeuver::Turn => {
                let spec = TurnSpec {
                    rudder_deg: p.rudder_deg,
                    dof: args.dof,
                    duration_s: args.duration,
                    sample_interval_s: 1.0 / args.sample_rate,
                    ..Default::default()
                };
                let turn = run_turn(model, &spec).map_err(diverged)?;
                let row = row_csv(&turn_row(p, model, &turn));
                observe(p, &models, &turn.run, &row);
                return Ok(row);
            }
            SweptManeuver::Zigzag => {
                let spec = ZigzagSpec {
                    rudder_deg: p.rudder_deg,
                    switch_deg: args.switch,
                    switches: args.switches,
                    dof: args.dof,
                    sample_rate_hz: args.sample_rate,
                    ..Default::default()
                };
                let run = run_maneuver(spec.maneuver(VehicleChoice::default()))?;
                let m = ZigzagMetrics::from_run(&run, &spec);
                let cells = [
                    m.overshoot_deg.first().copied(),
                    m.overshoot_deg.get(1).copied(),
                    m.initial_turning_time_s,
                    m.time_to_check_s.first().copied(),
                    m.period_s,
                    Some(m.max_rate_deg_s),
                ]
                .map(cell)
                .join(",");
                (run, cells)
            }
            SweptManeuver::Pullout => {
                let spec = PulloutSpec {
                    rudder_deg: p.rudder_deg,
                    turn_duration_s: args.turn_duration,
                    after_s: args.after,
                    dof: args.dof,
                    sample_rate_hz: args.sample_rate,
                };
                let run = run_maneuver(spec.maneuver(VehicleChoice::default()))?;
                let m = PulloutMetrics::from_run(&run, &spec);
                let numbers = [
                    Some(m.yaw_rate_steady_deg_s),
                    m.yaw_rate_after_10s_deg_s,
                    Some(m.residual_yaw_rate_deg_s),
                    m.decay_time_constant_s,
                ]
                .map(cell)
                .join(",");
                (run, format!("{numbers},{}", m.stable))
            }
        };
        let row = format!("{},{cells}\n", parameter_cells(p, model));
        observe(p, &models, &run, &row);
        Ok(row)
    };
    for_each_point(&base, &points, &each, &mut |rows| write(&rows.concat()))?;
    bar.finish_and_clear();
    if let Some(e) = record_errors.into_inner().expect("no poisoned lock").into_iter().next() {
        bail!("--rrd: recording failed: {e}");
    }
    if let Some(rec) = recording {
        rec.finish()?;
    }
    if let Some(out) = out {
        out.commit()?;
    }
    Ok(())
}

/// The metric columns of a swept maneuver.
fn columns_of(maneuver: SweptManeuver) -> &'static str {
    match maneuver {
        SweptManeuver::Turn => TURN_COLUMNS,
        SweptManeuver::Zigzag => ZIGZAG_COLUMNS,
        SweptManeuver::Pullout => PULLOUT_COLUMNS,
    }
}

/// A number cell (empty when not reached).
fn cell(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| format!("{v:.6}"))
}

/// The parameter columns every sweep row starts with.
const PARAMETER_COLUMNS: &str =
    "rudder_deg,dorsal_deployed,dorsal_angle_deg,dorsal_x_m,dorsal_area_m2,rudder_area_ratio";
/// The metric columns of a turn sweep.
const TURN_COLUMNS: &str = "radius_m,radius_u_over_r_m,yaw_rate_deg_s,drift_deg,surge_m_s,speed_m_s,advance_m,transfer_m,time_to_90_deg_s,tactical_diameter_m,settle_time_s,rise_time_s,overshoot_pct";

/// The parameter cells of a point: the rudder, the fin as the point's model has it, the rudder area ratio.
fn parameter_cells(p: &SweepPoint, model: &Model) -> String {
    let fin = &model.vehicle.dorsal_fin;
    format!(
        "{},{},{},{},{},{}",
        p.rudder_deg,
        fin.deployed,
        if fin.deployed { fin.angle_deg } else { 0.0 },
        fin.x_m,
        fin.area_m2,
        p.rudder_area_ratio
    )
}

/// One CSV row of a turn sweep: the parameters and the turn metrics (empty cells where not reached).
pub fn row_csv(r: &SweepRow) -> String {
    let m = &r.metrics;
    format!(
        "{},{},{},{},{},{},{},{:.6},{:.6},{:.6},{:.6},{:.6},{},{},{},{},{},{},{:.4}\n",
        r.point.rudder_deg,
        r.dorsal_deployed,
        r.dorsal_angle_deg,
        r.dorsal_x_m,
        r.dorsal_area_m2,
        r.point.rudder_area_ratio,
        cell(m.radius_m),
        m.radius_u_over_r_m,
        m.yaw_rate_deg_s,
        m.drift_deg,
        m.surge_m_s,
        m.speed_m_s,
        cell(m.advance_m),
        cell(m.transfer_m),
        cell(m.time_to_90_deg_s),
        cell(m.tactical_diameter_m),
        cell(m.settle_time_s),
        cell(m.rise_time_s),
        m.overshoot_pct
    )
}
