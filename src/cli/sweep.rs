//! `dorsal sweep`: turns, zig-zags or pull-outs over a product of parameters, in parallel, as CSV (one row per
//! run, streamed chunk by chunk).

use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::{Args, ValueEnum};

use super::args::parse_dof;
use super::args::{apply_dorsal, check_rudder, load_vehicle, positive, range_number};
use super::maneuver::flag_error;
use super::recording::RecordingArgs;
use crate::engine::program::{Maneuver, Trigger, VehicleChoice, MAX_DURATION_S, MAX_RUN_BYTES, MAX_SAMPLE_RATE_HZ};
use crate::engine::SAMPLE_BYTES;
use crate::engine::{self, RunError, RunResult};
use crate::maneuvers::pullout::{PulloutMetrics, PulloutSpec};
use crate::maneuvers::turn::{run_turn, TurnSpec};
use crate::maneuvers::zigzag::{ZigzagMetrics, ZigzagSpec};
use crate::model::motion::{Dof, FinnedModel, Model};
use crate::model::vehicle::{exact_number, short_number, DorsalOverride, DEFAULT_PRESET};
use crate::output::{check_distinct, refuse_stdout, AtomicOutput};
use crate::record;
use crate::studies::sweep::{for_each_point, turn_row, ManeuverAxes, SweepAxes, SweepError, SweepPoint, SweepRow};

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
    /// A turn's simulated time (s, at most 7200; a range sweeps it).
    #[arg(long, value_name = "RANGE", default_value = "65", allow_hyphen_values = true)]
    pub duration: String,
    /// Write the CSV here (default, or `-`: standard output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Output sample rate (Hz, at most 1000) of the recorded time histories.
    #[arg(long, value_name = "HZ", default_value_t = 50.0, value_parser = positive, allow_negative_numbers = true)]
    pub sample_rate: f64,
    /// The maneuver run at every point: a turn (the default), a zig-zag (the rudder axis is δ) or a pull-out.
    #[arg(long, value_enum, default_value = "turn")]
    pub maneuver: SweptManeuver,
    /// Zig-zag: the switching heading change ψs (deg, in (0, 180); a range sweeps it).
    #[arg(long, value_name = "RANGE", default_value = "10", allow_hyphen_values = true)]
    pub switch: String,
    /// Zig-zag: the number of switches (whole, 1 to 100; a range sweeps it).
    #[arg(long, value_name = "RANGE", default_value = "4", allow_hyphen_values = true)]
    pub switches: String,
    /// Pull-out: the turn's length before the release (s; a range sweeps it).
    #[arg(long, value_name = "RANGE", default_value = "60", allow_hyphen_values = true)]
    pub turn_duration: String,
    /// Pull-out: the time after the release (s, at least 10; turn + after at most 7200; a range sweeps it).
    #[arg(long, value_name = "RANGE", default_value = "60", allow_hyphen_values = true)]
    pub after: String,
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

/// The metric columns of a zig-zag sweep, then its swept parameters.
const ZIGZAG_COLUMNS: &str = "overshoot_1_deg,overshoot_2_deg,initial_turning_time_s,time_to_check_1_s,period_s,\
max_yaw_rate_deg_s,switch_deg,switches";
/// The metric columns of a pull-out sweep, then its swept parameters.
const PULLOUT_COLUMNS: &str = "yaw_rate_steady_deg_s,yaw_rate_after_10s_deg_s,residual_yaw_rate_deg_s,\
decay_time_constant_s,stable,turn_duration_s,after_s";

/// Most runs one sweep may ask for.
const MAX_RUNS: usize = 200_000;
/// Most simulated time a whole sweep may ask for (s: runs × each run's length, estimated).
const MAX_SWEEP_SIMULATED_S: f64 = 1e8;
/// Most output samples a whole sweep may compute (runs × samples per run, estimated).
const MAX_SWEEP_SAMPLES: f64 = 1e9;
/// A sweep projected to take longer than this (s of wall time) says so before it starts.
const ANNOUNCE_WALL_S: f64 = 20.0;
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

/// The maneuver axes of the flags, each value checked, naming its flag.
fn maneuver_axes(args: &SweepArgs) -> Result<ManeuverAxes> {
    let all = |flag: &str, text: &str, ok: &dyn Fn(f64) -> bool, allowed: &str| -> Result<Vec<f64>> {
        let values = parse_range(flag, text)?;
        if let Some(bad) = values.iter().find(|v| !ok(**v)) {
            bail!("{flag} {}: allowed {allowed}", exact_number(*bad));
        }
        Ok(values)
    };
    let (zigzag, pullout, turn) = (
        args.maneuver == SweptManeuver::Zigzag,
        args.maneuver == SweptManeuver::Pullout,
        args.maneuver == SweptManeuver::Turn,
    );
    // Another maneuver's parameter is not swept: a range of it is refused, a single value ignored (its default
    // stands), as before the parameters were axes.
    let maneuver = args.maneuver.to_possible_value().expect("no skipped variant");
    let only = |flag: &str, default: &'static str, given: &str, applies: bool| -> Result<String> {
        if applies {
            return Ok(given.to_string());
        }
        if parse_range(flag, given)?.len() > 1 {
            bail!("{flag} {given}: not a parameter of --maneuver {}", maneuver.get_name());
        }
        Ok(default.to_string())
    };
    let duration = only("--duration", "65", &args.duration, turn)?;
    let switch = only("--switch", "10", &args.switch, zigzag)?;
    let switches = only("--switches", "4", &args.switches, zigzag)?;
    let turn_duration = only("--turn-duration", "60", &args.turn_duration, pullout)?;
    let after = only("--after", "60", &args.after, pullout)?;
    let max = short_number(MAX_DURATION_S);
    let axes = ManeuverAxes {
        duration_s: all(
            "--duration",
            &duration,
            &|v| v > 0.0 && v <= MAX_DURATION_S,
            &format!("(0, {max}] s"),
        )?,
        switch_deg: all("--switch", &switch, &|v| v > 0.0 && v < 180.0, "(0, 180) deg")?,
        switches: all(
            "--switches",
            &switches,
            &|v| v.fract() == 0.0 && (1.0..=100.0).contains(&v),
            "whole numbers 1 to 100",
        )?
        .into_iter()
        .map(|v| v as usize)
        .collect(),
        turn_duration_s: all(
            "--turn-duration",
            &turn_duration,
            &|v| v > 0.0 && v <= MAX_DURATION_S,
            &format!("(0, {max}] s"),
        )?,
        after_s: all(
            "--after",
            &after,
            &|v| (10.0..=MAX_DURATION_S).contains(&v),
            &format!("[10, {max}] s"),
        )?,
    };
    let longest_pullout =
        axes.turn_duration_s.iter().copied().fold(0.0, f64::max) + axes.after_s.iter().copied().fold(0.0, f64::max);
    if pullout && longest_pullout > MAX_DURATION_S {
        bail!(
            "--turn-duration + --after: {} s, at most {max} s",
            short_number(longest_pullout)
        );
    }
    Ok(axes)
}

/// The flag that sets the length of the swept maneuver's runs.
fn duration_flag(args: &SweepArgs) -> &'static str {
    match args.maneuver {
        SweptManeuver::Turn => "--duration",
        SweptManeuver::Zigzag => "the zig-zag's length (--switches)",
        SweptManeuver::Pullout => "--turn-duration + --after",
    }
}

/// The maneuver of a sweep point (for the turn: the maneuver [`run_turn`] runs).
fn point_maneuver(args: &SweepArgs, p: &SweepPoint) -> Maneuver {
    let m = &p.maneuver;
    match args.maneuver {
        SweptManeuver::Turn => turn_spec(args, p).maneuver(VehicleChoice::default()),
        SweptManeuver::Zigzag => zigzag_spec(args, p).maneuver(VehicleChoice::default()),
        SweptManeuver::Pullout => PulloutSpec {
            rudder_deg: p.rudder_deg,
            turn_duration_s: m.turn_duration_s,
            after_s: m.after_s,
            dof: args.dof,
            sample_rate_hz: args.sample_rate,
        }
        .maneuver(VehicleChoice::default()),
    }
}

fn turn_spec(args: &SweepArgs, p: &SweepPoint) -> TurnSpec {
    TurnSpec {
        rudder_deg: p.rudder_deg,
        dof: args.dof,
        duration_s: p.maneuver.duration_s,
        sample_interval_s: 1.0 / args.sample_rate,
        ..Default::default()
    }
}

fn zigzag_spec(args: &SweepArgs, p: &SweepPoint) -> ZigzagSpec {
    ZigzagSpec {
        rudder_deg: p.rudder_deg,
        switch_deg: p.maneuver.switch_deg,
        switches: p.maneuver.switches,
        dof: args.dof,
        sample_rate_hz: args.sample_rate,
        ..Default::default()
    }
}

/// What a sweep asks for, estimated before it starts: the simulated time and output samples of all its runs, and
/// the wall time projected from one probe run on this machine.
struct Work {
    runs: usize,
    simulated_s: f64,
    samples: f64,
    wall_s: f64,
}

impl Work {
    /// Estimates the work of `points`, whose maneuvers last `durations_s`: a turn or a pull-out lasts its duration;
    /// a zig-zag ends at its last check of yaw (its duration is only a bound), whose time is measured on the base
    /// vehicle by a probe of its longest point (the smallest rudder, the widest and most switches). The probe, run
    /// at the sweep's sample rate, also times this machine (for the others up to 30 s of the longest run).
    fn estimate(args: &SweepArgs, base: &Model, points: &[SweepPoint], durations_s: &[f64]) -> Result<Self> {
        let zigzag = args.maneuver == SweptManeuver::Zigzag;
        let key = |i: usize| {
            let p = &points[i];
            if zigzag {
                p.maneuver.switches as f64 * p.maneuver.switch_deg / p.rudder_deg.abs()
            } else {
                durations_s[i]
            }
        };
        let longest = (0..points.len())
            .max_by(|&a, &b| key(a).partial_cmp(&key(b)).unwrap_or(std::cmp::Ordering::Equal))
            .expect("a sweep has points");
        let mut probe = point_maneuver(args, &points[longest]);
        if !zigzag {
            probe.duration_s = probe.duration_s.min(30.0);
            probe
                .steps
                .retain(|s| !matches!(s.when, Trigger::TimeS(t) if t > probe.duration_s));
        }
        let models = FinnedModel::fixed(base.clone());
        let timed = |maneuver: &Maneuver| -> Result<(RunResult, f64)> {
            let started = std::time::Instant::now();
            let run =
                engine::run(&base.vehicle, &models, maneuver).map_err(|e| flag_error(e.into(), duration_flag(args)))?;
            let per_simulated = started.elapsed().as_secs_f64() / run.end_time_s.max(1e-3);
            Ok((run, per_simulated))
        };
        let (run, mut wall_per_simulated) = timed(&probe)?;
        if zigzag {
            // The longest zig-zag may switch seldom; the largest rudder switches most often and costs the most per
            // simulated second: the machine is timed on the slower of the two.
            let busiest = (0..points.len())
                .max_by(|&a, &b| points[a].rudder_deg.abs().total_cmp(&points[b].rudder_deg.abs()))
                .expect("a sweep has points");
            wall_per_simulated = wall_per_simulated.max(timed(&point_maneuver(args, &points[busiest]))?.1);
        }
        // Every zig-zag is given the probe's (the longest) length.
        let length = |&d: &f64| if zigzag { run.end_time_s } else { d };
        let simulated_s: f64 = durations_s.iter().map(length).sum();
        let threads = rayon::current_num_threads().max(1) as f64;
        Ok(Self {
            runs: points.len(),
            simulated_s,
            samples: durations_s.iter().map(|d| length(d) * args.sample_rate + 1.0).sum(),
            wall_s: simulated_s * wall_per_simulated / threads,
        })
    }

    /// Refuses work beyond the sweep's bounds, with the projected wall time.
    fn check(&self) -> Result<()> {
        let per_run = self.simulated_s / self.runs as f64;
        if self.simulated_s > MAX_SWEEP_SIMULATED_S {
            bail!(
                "the sweep asks for {} runs × {} s = {:.3e} s of simulated time, at most {:e} s (projected {} \
                 here); sweep fewer points or shorter runs",
                self.runs,
                short_number(per_run),
                self.simulated_s,
                MAX_SWEEP_SIMULATED_S,
                duration_text(self.wall_s)
            );
        }
        if self.samples > MAX_SWEEP_SAMPLES {
            bail!(
                "the sweep asks for {} runs × {:.3e} samples = {:.3e} output samples, at most {:e} (projected {} \
                 here); lower --sample-rate (the metrics do not depend on it)",
                self.runs,
                self.samples / self.runs as f64,
                self.samples,
                MAX_SWEEP_SAMPLES,
                duration_text(self.wall_s)
            );
        }
        Ok(())
    }
}

/// A wall time in words: `40 s`, `3.5 min`, `2.1 h`.
fn duration_text(s: f64) -> String {
    if s < 90.0 {
        format!("{s:.0} s")
    } else if s < 5400.0 {
        format!("{:.1} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

/// Runs `dorsal sweep`.
pub fn run(args: &SweepArgs) -> Result<()> {
    let opt = |flag: &str, v: &Option<String>| v.as_deref().map(|t| parse_range(flag, t)).transpose();
    if args.sample_rate > MAX_SAMPLE_RATE_HZ {
        bail!(
            "--sample-rate {}: at most {MAX_SAMPLE_RATE_HZ} Hz",
            short_number(args.sample_rate)
        );
    }
    let axes = SweepAxes {
        rudder_deg: parse_range("--rudder", &args.rudder)?,
        dorsal_angle_deg: opt("--dorsal-angle", &args.dorsal_angle)?,
        dorsal_x_m: opt("--dorsal-x", &args.dorsal_x)?,
        dorsal_area_m2: opt("--dorsal-area", &args.dorsal_area)?,
        dorsal_area_ratio: opt("--dorsal-area-ratio", &args.dorsal_area_ratio)?,
        rudder_area_ratio: opt("--rudder-area-ratio", &args.rudder_area_ratio)?,
        maneuver: maneuver_axes(args)?,
    };
    let mut base = load_vehicle("--vehicle", &args.vehicle)?;
    if args.no_dorsal {
        base.dorsal_fin.deployed = false;
    }
    for &r in &axes.rudder_deg {
        check_rudder("--rudder", r, &base)?;
    }
    if args.maneuver != SweptManeuver::Turn && axes.rudder_deg.contains(&0.0) {
        bail!("--rudder: a zig-zag or pull-out needs a rudder angle, not 0");
    }
    for (flag, ratios) in [
        ("--rudder-area-ratio", &axes.rudder_area_ratio),
        ("--dorsal-area-ratio", &axes.dorsal_area_ratio),
    ] {
        if let Some(bad) = ratios.iter().flatten().find(|r| !(**r > 0.0 && **r <= 20.0)) {
            bail!("{flag} {bad}: allowed (0, 20] (a multiple of the vehicle file's rudder-fin area)");
        }
    }
    let runs = axes.count();
    if runs > MAX_RUNS as f64 {
        bail!("the sweep asks for {runs} runs, at most {MAX_RUNS}");
    }
    let points = axes.points();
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
    // Each point's maneuver within a run's bounds (its memory), named by the flag; the worker threads hold a run
    // each at once, so a sweep's run may hold a thread's share of one run's memory.
    let share = MAX_RUN_BYTES / rayon::current_num_threads() as f64;
    let mut durations_s = Vec::with_capacity(points.len());
    for p in &points {
        let maneuver = point_maneuver(args, p);
        durations_s.push(maneuver.duration_s);
        maneuver
            .validate()
            .map_err(|e| flag_error(RunError::from(e).into(), duration_flag(args)))?;
        let bytes = maneuver.sample_count() * SAMPLE_BYTES as f64;
        if args.maneuver != SweptManeuver::Zigzag && bytes > share {
            bail!(
                "{} × --sample-rate: {:.3e} samples per run, {:.0} MB, more than a sweep's run may hold ({:.0} MB: \
                 {:.0} MB shared by {} threads); lower --sample-rate (the metrics do not depend on it)",
                duration_flag(args),
                maneuver.sample_count(),
                bytes / 1e6,
                share / 1e6,
                MAX_RUN_BYTES / 1e6,
                rayon::current_num_threads()
            );
        }
    }
    let work = Work::estimate(args, &Model::new(&points[0].vehicle(&base)?)?, &points, &durations_s)?;
    work.check()?;
    // `--csv -` is standard output, as no --csv.
    let csv_path = args.csv.as_deref().filter(|p| p.as_os_str() != "-");
    refuse_stdout("--rrd", args.recording.rrd.as_deref())?;
    check_distinct(&[("--csv", csv_path), ("--rrd", args.recording.rrd.as_deref())])?;
    let mut out = csv_path.map(|p| AtomicOutput::reserve(p, "--csv")).transpose()?;
    let rrd = args.recording.reserve()?;
    if args.recording.wanted() {
        let bytes = if args.rrd_full {
            work.samples * FULL_BYTES_PER_SAMPLE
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
    if work.wall_s > ANNOUNCE_WALL_S {
        eprintln!(
            "sweep: {} runs, {:.3e} s simulated: projected {} on {} threads",
            work.runs,
            work.simulated_s,
            duration_text(work.wall_s),
            rayon::current_num_threads()
        );
    }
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
                .map_err(|e| SweepError::Output(format!("{:#}", anyhow::Error::from(e)))),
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
                let turn = run_turn(model, &turn_spec(args, p)).map_err(diverged)?;
                let row = format!(
                    "{},{}\n",
                    row_csv(&turn_row(p, model, &turn)).trim_end(),
                    p.maneuver.duration_s
                );
                observe(p, &models, &turn.run, &row);
                return Ok(row);
            }
            SweptManeuver::Zigzag => {
                let spec = zigzag_spec(args, p);
                let run = run_maneuver(point_maneuver(args, p))?;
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
                (
                    run,
                    format!("{cells},{},{}", p.maneuver.switch_deg, p.maneuver.switches),
                )
            }
            SweptManeuver::Pullout => {
                let spec = PulloutSpec {
                    rudder_deg: p.rudder_deg,
                    turn_duration_s: p.maneuver.turn_duration_s,
                    after_s: p.maneuver.after_s,
                    dof: args.dof,
                    sample_rate_hz: args.sample_rate,
                };
                let run = run_maneuver(point_maneuver(args, p))?;
                let m = PulloutMetrics::from_run(&run, &spec);
                let numbers = [
                    Some(m.yaw_rate_steady_deg_s),
                    m.yaw_rate_after_10s_deg_s,
                    Some(m.residual_yaw_rate_deg_s),
                    m.decay_time_constant_s,
                ]
                .map(cell)
                .join(",");
                let (turn, after) = (p.maneuver.turn_duration_s, p.maneuver.after_s);
                (run, format!("{numbers},{},{turn},{after}", m.stable))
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
/// The metric columns of a turn sweep, then the turn's swept parameter.
const TURN_COLUMNS: &str = "radius_m,radius_u_over_r_m,yaw_rate_deg_s,drift_deg,surge_m_s,speed_m_s,advance_m,transfer_m,time_to_90_deg_s,tactical_diameter_m,settle_time_s,rise_time_s,overshoot_pct,duration_s";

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
