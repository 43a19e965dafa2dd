//! `dorsal sweep`: turns, zig-zags or pull-outs over a product of parameters, in parallel, as CSV (one row per
//! run, streamed chunk by chunk).

use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::builder::PossibleValuesParser;
use clap::Args;

use super::args::{apply_dorsal, check_rudder, load_vehicle, positive};
use super::args::{parse_current, parse_dof};
use super::maneuver::flag_error;
use super::recording::RecordingArgs;
use crate::engine::current::Current;
use crate::engine::limits::{MAX_RUN_BYTES, MAX_SAMPLE_RATE_HZ};
use crate::engine::program::{Maneuver, Trigger, VehicleChoice};
use crate::engine::SAMPLE_BYTES;
use crate::engine::{self, RunError, RunResult};
use crate::maneuvers::{ParameterError, Standard};
use crate::model::motion::{Dof, FinnedModel, Model};
use crate::model::vehicle::{short_number, DorsalOverride, Vehicle, DEFAULT_PRESET};
use crate::output::{check_distinct, refuse_stdout, AtomicOutput};
use crate::record;
use crate::studies::sweep::{for_each_point, CurrentAxis, ParameterAxis, SweepAxes, SweepError, SweepPoint, MAX_RUNS};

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
    /// The maneuver run at every point: a turn (the default), a zig-zag (the rudder axis is δ) or a pull-out (the
    /// catalogue's maneuvers with swept parameters).
    #[arg(long, default_value = "turn", value_parser = PossibleValuesParser::new(Standard::swept_keys()))]
    pub maneuver: String,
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
    /// A uniform ocean current at every point: SPEED (m/s) @ the direction it flows toward (deg clockwise from
    /// north); either may be a range to sweep it (`0:0.4:0.1@90`, `0.3@0:180:45`).
    #[arg(long, value_name = "SPEED@DIR", allow_hyphen_values = true)]
    pub current: Option<String>,
    /// Survey: the distance between lanes (m; a range sweeps it).
    #[arg(long, value_name = "RANGE", default_value = "20")]
    pub spacing: String,
    /// Survey: the length of each lane (m; a range sweeps it).
    #[arg(long, value_name = "RANGE", default_value = "100")]
    pub length: String,
    #[command(flatten)]
    pub recording: RecordingArgs,
    /// Print the number of points of the sweep (the product of its axes) and exit, running nothing.
    #[arg(long, conflicts_with_all = ["points", "csv", "rrd", "spawn", "connect"])]
    pub count: bool,
    /// Run only the points START to END of the product (0-based, END excluded; the rudder angle varies fastest):
    /// a shard of the sweep, whose rows are those of the whole sweep (the header is printed with every shard).
    #[arg(long, value_name = "START:END")]
    pub points: Option<String>,
    /// Record every run's full time series, scene and forces (as `turn --rrd` does) instead of each run's decimated
    /// trajectory and metrics; about 0.7 kB per sample, so large for big sweeps.
    #[arg(long)]
    pub rrd_full: bool,
}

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

/// Parses `START:STOP:STEP` (inclusive of STOP within rounding) or `a,b,c` or a single number
/// ([`crate::studies::sweep::parse_range`]), naming the flag and its value in an error.
pub fn parse_range(flag: &str, text: &str) -> Result<Vec<f64>> {
    crate::studies::sweep::parse_range(text).map_err(|reason| anyhow::anyhow!("{flag} {text}: {reason}"))
}

/// The flags of the swept maneuvers' own parameters, with the field each sets and the text given.
fn parameter_flags(args: &SweepArgs) -> [(&'static str, &'static str, &str); 7] {
    [
        ("--duration", "duration_s", &args.duration),
        ("--switch", "switch_deg", &args.switch),
        ("--switches", "switches", &args.switches),
        ("--turn-duration", "turn_duration_s", &args.turn_duration),
        ("--after", "after_s", &args.after),
        ("--spacing", "spacing_m", &args.spacing),
        ("--length", "length_m", &args.length),
    ]
}

/// The flag that sets a parameter field (`rudder_deg` is `--rudder`; a sum of fields is the sum of their flags).
fn flag_of(args: &SweepArgs, field: &str) -> String {
    field
        .split(" + ")
        .map(|f| match f {
            "rudder_deg" => "--rudder".to_string(),
            _ => parameter_flags(args)
                .iter()
                .find(|(_, name, _)| *name == f)
                .map_or_else(|| f.to_string(), |(flag, _, _)| flag.to_string()),
        })
        .collect::<Vec<_>>()
        .join(" + ")
}

/// A parameter error named by its flag.
fn parameter_error(args: &SweepArgs, e: ParameterError) -> anyhow::Error {
    anyhow::anyhow!("{} {}: {}", flag_of(args, e.field), e.value, e.reason)
}

/// The swept maneuver with the sweep's DOF and sample rate.
fn base_standard(args: &SweepArgs) -> Standard {
    let mut standard = Standard::default_of(&args.maneuver).expect("clap admits only the catalogue's keys");
    standard.set_run_settings(args.dof, args.sample_rate);
    standard
}

/// The axes of the swept maneuver's parameters from their flags, each value checked against the maneuver (naming
/// its flag). Another maneuver's parameter is not swept: a range of it is refused, a single value ignored.
fn parameter_axes(args: &SweepArgs, base: &Standard, vehicle: &Vehicle) -> Result<Vec<ParameterAxis>> {
    let mut axes = Vec::new();
    for (flag, field, given) in parameter_flags(args) {
        let values = parse_range(flag, given)?;
        if !base.swept().contains(&field) {
            if values.len() > 1 {
                bail!("{flag} {given}: not a parameter of --maneuver {}", args.maneuver);
            }
            continue;
        }
        for &v in &values {
            let mut probe = base.clone();
            probe
                .set_parameter(field, v)
                .and_then(|()| probe.check(vehicle))
                .map_err(|e| parameter_error(args, e))?;
        }
        axes.push(ParameterAxis { field, values });
    }
    // In the maneuver's own order (its columns').
    axes.sort_by_key(|a| base.swept().iter().position(|f| *f == a.field));
    Ok(axes)
}

/// The flags that set the length of the swept maneuver's runs.
fn duration_flag(args: &SweepArgs, base: &Standard) -> String {
    flag_of(args, &base.swept().join(" + "))
}

/// The program of a point's maneuver, in its current.
fn point_maneuver(standard: &Standard, current: Option<Current>) -> Maneuver {
    Maneuver {
        current,
        ..standard.maneuver(VehicleChoice::default())
    }
}

/// The currents of `--current SPEED@DIR`, either a range, each combination checked against a current's bounds.
fn current_axis(text: &str) -> Result<CurrentAxis> {
    let Some((speeds, directions)) = text.split_once('@') else {
        bail!("--current {text}: expected SPEED@DIR (m/s @ degrees toward, clockwise from north; either a range), e.g. 0.3@90");
    };
    let axis = CurrentAxis {
        speeds_m_s: parse_range("--current", speeds)?,
        directions_deg: parse_range("--current", directions)?,
    };
    for &speed in &axis.speeds_m_s {
        for &direction in &axis.directions_deg {
            parse_current(&format!("{speed}@{direction}")).map_err(|e| anyhow::anyhow!("--current {e}"))?;
        }
    }
    Ok(axis)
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
    /// Estimates the work of `points` (their maneuvers `standards`, lasting `durations_s`): a maneuver that ends
    /// at its duration lasts it; one that ends by an event (the zig-zag at its last check of yaw: its duration is
    /// only a bound) is measured on the base vehicle by a probe of its longest point (the smallest rudder, every
    /// swept parameter at its largest). The probe, run at the sweep's sample rate, also times this machine (for the
    /// others up to 30 s of the longest run). Returns the work and the probe's scalar output names.
    fn estimate(
        args: &SweepArgs,
        model: &Model,
        axes: &SweepAxes,
        standards: &[Standard],
        durations_s: &[f64],
    ) -> Result<(Self, Vec<&'static str>)> {
        // The probe runs in the fastest of the currents (the first direction).
        let current = axes.current.as_ref().map(|c| {
            let fastest = c.speeds_m_s.iter().copied().fold(0.0, f64::max);
            Current::uniform(fastest, c.directions_deg[0])
        });
        let event_ended = point_maneuver(&standards[0], current.clone())
            .steps
            .iter()
            .any(|s| s.stop);
        let length_flag = duration_flag(args, &standards[0]);
        let by_rudder = |pick: fn(f64, f64) -> bool| {
            axes.rudder_deg
                .iter()
                .copied()
                .reduce(|a, b| if pick(b.abs(), a.abs()) { b } else { a })
                .expect("a sweep has a rudder angle")
        };
        let probe_standard = if event_ended {
            let mut longest = standards[0].clone();
            longest
                .set_parameter("rudder_deg", by_rudder(|b, a| b < a))
                .map_err(|e| parameter_error(args, e))?;
            for axis in &axes.parameters {
                let largest = axis.values.iter().copied().fold(f64::MIN, f64::max);
                longest
                    .set_parameter(axis.field, largest)
                    .map_err(|e| parameter_error(args, e))?;
            }
            longest
        } else {
            let longest = (0..durations_s.len())
                .max_by(|&a, &b| durations_s[a].total_cmp(&durations_s[b]))
                .expect("a sweep has points");
            standards[longest].clone()
        };
        let mut probe = point_maneuver(&probe_standard, current.clone());
        if !event_ended {
            probe.duration_s = probe.duration_s.min(30.0);
            probe
                .steps
                .retain(|s| !matches!(s.when, Trigger::TimeS(t) if t > probe.duration_s));
        }
        let models = FinnedModel::fixed(model.clone());
        let timed = |maneuver: &Maneuver| -> Result<(RunResult, f64)> {
            let started = std::time::Instant::now();
            let run = engine::run(&model.vehicle, &models, maneuver).map_err(|e| flag_error(e.into(), &length_flag))?;
            let per_simulated = started.elapsed().as_secs_f64() / run.end_time_s.max(1e-3);
            Ok((run, per_simulated))
        };
        let (run, mut wall_per_simulated) = timed(&probe)?;
        if event_ended {
            // The longest run may switch seldom; the largest rudder switches most often and costs the most per
            // simulated second: the machine is timed on the slower of the two.
            let mut busiest = standards[0].clone();
            busiest
                .set_parameter("rudder_deg", by_rudder(|b, a| b > a))
                .map_err(|e| parameter_error(args, e))?;
            wall_per_simulated = wall_per_simulated.max(timed(&point_maneuver(&busiest, current))?.1);
        }
        let columns = probe_standard.scalars(&run).iter().map(|s| s.name).collect();
        // Every event-ended run is given the probe's (the longest) length.
        let length = |&d: &f64| if event_ended { run.end_time_s } else { d };
        let simulated_s: f64 = durations_s.iter().map(length).sum();
        let threads = rayon::current_num_threads().max(1) as f64;
        let work = Self {
            runs: durations_s.len(),
            simulated_s,
            samples: durations_s.iter().map(|d| length(d) * args.sample_rate + 1.0).sum(),
            wall_s: simulated_s * wall_per_simulated / threads,
        };
        Ok((work, columns))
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

/// The points START:END of `--points` (0-based, END excluded, at least one), within a sweep of `count` points.
fn parse_shard(text: &str, count: usize) -> Result<(usize, usize)> {
    let parsed = text
        .split_once(':')
        .and_then(|(a, b)| Some((a.trim().parse::<usize>().ok()?, b.trim().parse::<usize>().ok()?)));
    let Some((start, end)) = parsed else {
        bail!("--points {text}: expected START:END (whole numbers, 0-based, END excluded)");
    };
    if start >= end || end > count {
        bail!("--points {text}: allowed 0 <= START < END <= {count} (the sweep has {count} points)");
    }
    Ok((start, end))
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
    let mut base = load_vehicle("--vehicle", &args.vehicle)?;
    if args.no_dorsal {
        base.dorsal_fin.deployed = false;
    }
    let standard = base_standard(args);
    let axes = SweepAxes {
        rudder_deg: parse_range("--rudder", &args.rudder)?,
        dorsal_angle_deg: opt("--dorsal-angle", &args.dorsal_angle)?,
        dorsal_x_m: opt("--dorsal-x", &args.dorsal_x)?,
        dorsal_area_m2: opt("--dorsal-area", &args.dorsal_area)?,
        dorsal_area_ratio: opt("--dorsal-area-ratio", &args.dorsal_area_ratio)?,
        rudder_area_ratio: opt("--rudder-area-ratio", &args.rudder_area_ratio)?,
        parameters: parameter_axes(args, &standard, &base)?,
        current: args.current.as_deref().map(current_axis).transpose()?,
    };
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
    let runs = axes.count();
    if runs > MAX_RUNS as f64 {
        bail!("the sweep asks for {runs} runs, at most {MAX_RUNS}");
    }
    let mut points = axes.points();
    if args.count {
        crate::outln!("{}", points.len());
        return Ok(());
    }
    // A shard keeps its points' indices (their rows and recording paths are the whole sweep's).
    let first = match &args.points {
        Some(text) => {
            let (start, end) = parse_shard(text, points.len())?;
            points = points[start..end].to_vec();
            start
        }
        None => 0,
    };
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
    // Each point's maneuver checked (its parameters together) and within a run's bounds (its memory), named by the
    // flag; the worker threads hold a run each at once, so a sweep's run may hold a thread's share of one run's
    // memory. An event-ended maneuver (a zig-zag) is bounded by its probe instead.
    let share = MAX_RUN_BYTES / rayon::current_num_threads() as f64;
    let length_flag = duration_flag(args, &standard);
    let event_ended = point_maneuver(&standard, None).steps.iter().any(|s| s.stop);
    let mut standards = Vec::with_capacity(points.len());
    let mut durations_s = Vec::with_capacity(points.len());
    for p in &points {
        let point_standard = p
            .standard(&standard, &axes)
            .and_then(|s| s.check(&base).map(|()| s))
            .map_err(|e| parameter_error(args, e))?;
        let maneuver = point_maneuver(&point_standard, p.current());
        durations_s.push(maneuver.duration_s);
        maneuver
            .validate()
            .map_err(|e| flag_error(RunError::from(e).into(), &length_flag))?;
        let bytes = maneuver.sample_count() * SAMPLE_BYTES as f64;
        if !event_ended && bytes > share {
            bail!(
                "{length_flag} × --sample-rate: {:.3e} samples per run, {:.0} MB, more than a sweep's run may hold \
                 ({:.0} MB: {:.0} MB shared by {} threads); lower --sample-rate (the metrics do not depend on it)",
                maneuver.sample_count(),
                bytes / 1e6,
                share / 1e6,
                MAX_RUN_BYTES / 1e6,
                rayon::current_num_threads()
            );
        }
        standards.push(point_standard);
    }
    let (work, columns) = Work::estimate(
        args,
        &Model::new(&points[0].vehicle(&base)?)?,
        &axes,
        &standards,
        &durations_s,
    )?;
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
        .chain(columns)
        .chain(axes.parameters.iter().map(|a| a.field))
        .chain(CURRENT_COLUMNS.iter().copied().filter(|_| axes.current.is_some()))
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
    let mut write = |text: &str| -> Result<(), SweepError> {
        match out.as_mut() {
            Some(out) => out
                .append(text.as_bytes())
                .map_err(|e| SweepError::Output(format!("{:#}", anyhow::Error::from(e)))),
            None => super::stdout::write(text).map_err(|e| SweepError::Output(format!("{e:#}"))),
        }
    };
    write(&format!("{}\n", header.join(",")))?;
    let each = |p: &SweepPoint, model: &Model| -> Result<String, SweepError> {
        let standard = &standards[p.index - first];
        let models = FinnedModel::fixed(model.clone());
        let run = engine::run(&model.vehicle, &models, &point_maneuver(standard, p.current())).map_err(|source| {
            SweepError::Diverged {
                rudder_deg: p.rudder_deg,
                source,
            }
        })?;
        let cells: Vec<String> = standard
            .scalars(&run)
            .iter()
            .map(|s| s.cell())
            .chain(p.parameters[..axes.parameters.len()].iter().map(|v| v.to_string()))
            .chain(p.current.iter().flatten().map(|v| v.to_string()))
            .collect();
        let row = format!("{},{}\n", parameter_cells(p, model), cells.join(","));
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

/// The columns a sweep in a current ends with: the point's current.
const CURRENT_COLUMNS: [&str; 2] = ["current_speed_m_s", "current_direction_deg"];

/// The parameter columns every sweep row starts with.
const PARAMETER_COLUMNS: &str =
    "rudder_deg,dorsal_deployed,dorsal_angle_deg,dorsal_x_m,dorsal_area_m2,rudder_area_ratio";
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
