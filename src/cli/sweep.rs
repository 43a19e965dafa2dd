//! `dorsal sweep`: turns, zig-zags or pull-outs over a product of parameters, in parallel, as CSV (one row per
//! run, streamed chunk by chunk).

use std::ops::Range;
use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::builder::PossibleValuesParser;
use clap::Args;

use super::args::{flag_of_keyword, load_vehicle, parse_dof, positive};
use super::maneuver::flag_error;
use super::recording::RecordingArgs;
use crate::engine::limits::MAX_SAMPLE_RATE_HZ;
use crate::engine::{RunError, RunResult};
use crate::maneuvers::parameter::name_keywords;
use crate::maneuvers::{ParameterError, Standard};
use crate::model::motion::{Dof, FinnedModel};
use crate::model::validation::OverrideError;
use crate::model::vehicle::{short_number, DEFAULT_PRESET};
use crate::output::{check_distinct, AtomicOutput};
use crate::record;
use crate::studies::maneuver_sweep::{
    parameter_axes, swept_parameters, ManeuverSweep, SweepInputError, SweepRecord, SweepWork, SweptParameter,
    MAX_SWEEP_SAMPLES, MAX_SWEEP_SIMULATED_S,
};
use crate::studies::sweep::{CurrentAxis, FinAxis, ParameterAxis, SweepAxes, SweepError, SweepPoint, FIN_AXES};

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
    /// Write the CSV here (default, or `-`: standard output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Output sample rate (Hz, at most 1000) of the recorded time histories.
    #[arg(long, value_name = "HZ", default_value_t = 50.0, value_parser = positive, allow_hyphen_values = true)]
    pub sample_rate: f64,
    /// The maneuver run at every point: a turn (the default), a zig-zag (the rudder axis is δ) or a pull-out (the
    /// catalogue's maneuvers with swept parameters).
    #[arg(long, default_value = "turn", value_parser = PossibleValuesParser::new(Standard::swept_keys()))]
    pub maneuver: String,
    /// A uniform ocean current at every point: SPEED (m/s) @ the direction it flows toward (deg clockwise from
    /// north); either may be a range to sweep it (`0:0.4:0.1@90`, `0.3@0:180:45`).
    #[arg(long, value_name = "SPEED@DIR", allow_hyphen_values = true)]
    pub current: Option<String>,
    /// Waves at every point (docs/waves.md): `height=H,period=T[,direction=DEG]` or
    /// `spectrum=jonswap|pm,hs=H,tp=T[,…]`, as on the maneuver subcommands.
    #[arg(long, value_name = "KEY=VALUE,…", value_parser = super::args::parse_waves, allow_hyphen_values = true)]
    pub waves: Option<crate::waves::SeaState>,
    #[command(flatten)]
    pub parameters: SweptParameterFlags,
    /// The fins' planforms and the ventral fin: each a value or a range to sweep it.
    #[command(flatten)]
    pub fins: FinAxisFlags,
    #[command(flatten)]
    pub recording: RecordingArgs,
    /// Print the number of points of the sweep (the product of its axes) and exit, running nothing.
    #[arg(long, conflicts_with_all = ["points", "csv", "rrd", "spawn", "connect", "mcap"])]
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

/// A sweep projected to take longer than this (s of wall time) says so before it starts.
const ANNOUNCE_WALL_S: f64 = 20.0;
/// Recording size per sample of a full run (bytes), measured on a 65 s turn (2.1 MB for 3251 samples).
const FULL_BYTES_PER_SAMPLE: f64 = 650.0;
/// Recording size per run of a compact sweep recording (bytes): trajectory, metrics, index; measured.
const COMPACT_BYTES_PER_RUN: f64 = 6_000.0;
/// MCAP log size per sample of a run (bytes), measured on a finned 65 s turn (1.79 MB for 3251 samples).
const MCAP_BYTES_PER_SAMPLE: f64 = 550.0;
/// MCAP log size per run besides its samples (bytes): the hull's and fins' markers, the metadata; measured.
const MCAP_BYTES_PER_RUN: f64 = 27_000.0;

/// Parses `START:STOP:STEP` (inclusive of STOP within rounding) or `a,b,c` or a single number
/// ([`crate::studies::sweep::parse_range`]), naming the flag and its value in an error.
pub fn parse_range(flag: &str, text: &str) -> Result<Vec<f64>> {
    crate::studies::sweep::parse_range(text).map_err(|reason| anyhow::anyhow!("{flag} {text}: {reason}"))
}

/// The swept maneuvers' own parameters as flags, from the catalogue ([`swept_parameters`]): `--duration`,
/// `--switch`, … each a range (`START:STOP:STEP` or a list) defaulting to the parameter's default.
#[derive(Debug, Clone, Default)]
pub struct SweptParameterFlags {
    /// Each parameter given on the command line, with its text, in the catalogue's order.
    pub given: Vec<(SweptParameter, String)>,
}

impl clap::FromArgMatches for SweptParameterFlags {
    fn from_arg_matches(matches: &clap::ArgMatches) -> Result<Self, clap::Error> {
        // Only the flags given: one the maneuver does not have is refused; one not given is the maneuver's own.
        let given = swept_parameters()
            .into_iter()
            .filter(|s| matches.value_source(s.parameter.keyword) == Some(clap::parser::ValueSource::CommandLine))
            .filter_map(|s| Some((s, matches.get_one::<String>(s.parameter.keyword)?.clone())))
            .collect();
        Ok(Self { given })
    }

    fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(matches)?;
        Ok(())
    }
}

/// The flag of a swept maneuver's parameter `s` (`--duration`, …): its help from the catalogue, for
/// `--maneuver KEY`, with `suffix` after it.
pub fn parameter_arg(s: &SweptParameter, value_name: &'static str, suffix: &str) -> clap::Arg {
    let help = name_keywords(s.parameter.help, &[], flag_of_keyword);
    let mut first = help.chars();
    let help = first
        .next()
        .map_or(String::new(), |c| c.to_lowercase().chain(first).collect());
    clap::Arg::new(s.parameter.keyword)
        .long(flag_of_keyword(s.parameter.keyword).trim_start_matches('-').to_string())
        .value_name(value_name)
        .help(format!("--maneuver {}: {help}{suffix}", s.maneuver))
}

/// The fins' variables as flags (`--dorsal-span`, …, `--ventral-sweep`, [`FIN_AXES`]), each a value or a range
/// that sweeps it, and the ventral fin's `--ventral-linked` and `--no-ventral` (the same at every point).
#[derive(Debug, Clone, Default)]
pub struct FinAxisFlags {
    /// Each fin variable given, by its keyword, with its text.
    pub given: Vec<(&'static str, String)>,
    /// The ventral fin follows the dorsal's.
    pub ventral_linked: bool,
    /// No ventral fin.
    pub no_ventral: bool,
}

impl clap::FromArgMatches for FinAxisFlags {
    fn from_arg_matches(matches: &clap::ArgMatches) -> Result<Self, clap::Error> {
        Ok(Self {
            given: FIN_AXES
                .iter()
                .filter_map(|&(name, _)| matches.get_one::<String>(name).map(|text| (name, text.clone())))
                .collect(),
            ventral_linked: matches.get_flag("ventral_linked"),
            no_ventral: matches.get_flag("no_ventral"),
        })
    }

    fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(matches)?;
        Ok(())
    }
}

impl Args for FinAxisFlags {
    fn augment_args(command: clap::Command) -> clap::Command {
        let units: std::collections::HashMap<&str, &str> = crate::studies::design::VARIABLES.into_iter().collect();
        let command = FIN_AXES.iter().fold(command, |command, &(name, _)| {
            let (fin, what) = name.split_once('_').expect("a fin variable is FIN_WHAT");
            let flag = flag_of_keyword(name);
            command.arg(
                clap::Arg::new(name)
                    .long(flag.trim_start_matches('-').to_string())
                    .value_name("RANGE")
                    .allow_hyphen_values(true)
                    .help(format!(
                        "{}{}-fin {} ({}, as `dorsal turn`'s {flag}) at every point; a range sweeps it",
                        fin[..1].to_uppercase(),
                        &fin[1..],
                        what.replace('_', " "),
                        units[name]
                    )),
            )
        });
        let ventral: Vec<&str> = FIN_AXES
            .iter()
            .map(|(n, _)| *n)
            .filter(|n| n.starts_with("ventral_"))
            .collect();
        command
            .arg(
                clap::Arg::new("ventral_linked")
                    .long("ventral-linked")
                    .action(clap::ArgAction::SetTrue)
                    .conflicts_with("ventral_angle")
                    .help(
                        "The ventral fin's angle and erection follow the dorsal fin's (the tuna's pair; a vehicle \
                         without one gets a copy of its dorsal fin below the hull)",
                    ),
            )
            .arg(
                clap::Arg::new("no_ventral")
                    .long("no-ventral")
                    .action(clap::ArgAction::SetTrue)
                    .conflicts_with_all(ventral.into_iter().chain(["ventral_linked"]))
                    .help("No ventral fin"),
            )
    }

    fn augment_args_for_update(command: clap::Command) -> clap::Command {
        Self::augment_args(command)
    }
}

impl Args for SweptParameterFlags {
    fn augment_args(command: clap::Command) -> clap::Command {
        swept_parameters().into_iter().fold(command, |command, s| {
            command.arg(
                parameter_arg(&s, "RANGE", "; a range sweeps it")
                    .default_value(short_number(s.default))
                    .allow_hyphen_values(true),
            )
        })
    }

    fn augment_args_for_update(command: clap::Command) -> clap::Command {
        Self::augment_args(command)
    }
}

/// The flags of the swept maneuvers' own parameters, with the field each sets and the text given.
fn parameter_flags(args: &SweepArgs) -> Vec<(String, &'static str, &str)> {
    args.parameters
        .given
        .iter()
        .map(|(s, text)| (flag_of_keyword(s.parameter.keyword), s.parameter.field, text.as_str()))
        .collect()
}

/// The flag that sets a field (`rudder_deg` is `--rudder`; a sum of fields is the sum of their flags).
fn flag_of(field: &str) -> String {
    field
        .split(" + ")
        .map(|f| match f {
            "rudder_deg" => "--rudder".to_string(),
            "rudder_area_ratio" | "dorsal_area_ratio" => flag_of_keyword(f),
            _ if FIN_AXES.iter().any(|(name, _)| *name == f) => flag_of_keyword(f),
            // Any of the catalogue's parameters (a survey's `lanes`, which is no axis, named in its path's length).
            _ => Standard::swept_keys()
                .iter()
                .flat_map(|key| Standard::default_of(key).expect("a key of the catalogue").parameters())
                .find(|p| p.field == f)
                .map_or_else(|| f.to_string(), |p| flag_of_keyword(p.keyword)),
        })
        .collect::<Vec<_>>()
        .join(" + ")
}

/// A parameter error named by its flag.
fn parameter_error(e: ParameterError) -> anyhow::Error {
    anyhow::anyhow!("{} {}: {}", flag_of(e.field), e.value, e.reason)
}

/// The swept maneuver with the sweep's DOF and sample rate.
fn base_standard(args: &SweepArgs) -> Standard {
    let mut standard = Standard::default_of(&args.maneuver).expect("clap admits only the catalogue's keys");
    standard.set_run_settings(args.dof, args.sample_rate);
    standard
}

/// The flags that set the length of the swept maneuver's runs.
fn duration_flag(base: &Standard) -> String {
    flag_of(&base.swept().join(" + "))
}

/// The currents of `--current SPEED@DIR`, either a range (checked as currents by the sweep's plan).
fn current_axis(text: &str) -> Result<CurrentAxis> {
    let Some((speeds, directions)) = text.split_once('@') else {
        bail!("--current {text}: expected SPEED@DIR (m/s @ degrees toward, clockwise from north; either a range), e.g. 0.3@90");
    };
    Ok(CurrentAxis {
        speeds_m_s: parse_range("--current", speeds)?,
        directions_deg: parse_range("--current", directions)?,
    })
}

/// The axes of the flags, each text read as a range naming its flag.
fn axes_of(args: &SweepArgs) -> Result<SweepAxes> {
    let opt = |flag: &str, v: &Option<String>| v.as_deref().map(|t| parse_range(flag, t)).transpose();
    let parameters = parameter_flags(args)
        .into_iter()
        .map(|(flag, field, given)| {
            Ok(ParameterAxis {
                field,
                values: parse_range(&flag, given)?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(SweepAxes {
        rudder_deg: parse_range("--rudder", &args.rudder)?,
        dorsal_angle_deg: opt("--dorsal-angle", &args.dorsal_angle)?,
        dorsal_x_m: opt("--dorsal-x", &args.dorsal_x)?,
        dorsal_area_m2: opt("--dorsal-area", &args.dorsal_area)?,
        dorsal_area_ratio: opt("--dorsal-area-ratio", &args.dorsal_area_ratio)?,
        rudder_area_ratio: opt("--rudder-area-ratio", &args.rudder_area_ratio)?,
        parameters,
        current: args.current.as_deref().map(current_axis).transpose()?,
        waves: args.waves.clone(),
        fins: args
            .fins
            .given
            .iter()
            .map(|&(name, ref text)| {
                Ok(FinAxis {
                    name,
                    values: parse_range(&flag_of_keyword(name), text)?,
                })
            })
            .collect::<Result<_>>()?,
        ventral: crate::model::vehicle::VentralOverride {
            linked: args.fins.ventral_linked,
            remove: args.fins.no_ventral,
            ..Default::default()
        },
    })
}

/// A refused sweep in the command line's words: each field named by its flag.
fn input_error(args: &SweepArgs, standard: &Standard, e: SweepInputError) -> anyhow::Error {
    let length_flag = duration_flag(standard);
    match e {
        SweepInputError::Parameter(e) => parameter_error(e),
        SweepInputError::NotSwept { field, .. } => {
            let (flag, _, given) = parameter_flags(args)
                .into_iter()
                .find(|(_, f, _)| *f == field)
                .expect("only the flags' fields are given");
            anyhow::anyhow!("{flag} {given}: not a parameter of --maneuver {}", args.maneuver)
        }
        SweepInputError::Current(reason) => anyhow::anyhow!("--current {reason}"),
        SweepInputError::Override(OverrideError::Vehicle(e)) | SweepInputError::Vehicle(e) => anyhow::Error::new(e),
        SweepInputError::Override(e) => anyhow::anyhow!(e.message(flag_of_keyword)),
        SweepInputError::Program(e) => flag_error(RunError::from(e).into(), &length_flag),
        SweepInputError::Probe(e) => flag_error(e.into(), &length_flag),
        SweepInputError::RunTooLarge { .. } => {
            anyhow::anyhow!("{length_flag} × --sample-rate: {e}; lower --sample-rate (the metrics do not depend on it)")
        }
        SweepInputError::TooMuchSimulatedTime(w) => anyhow::anyhow!(
            "the sweep asks for {} runs × {} s = {:.3e} s of simulated time, at most {:e} s (projected {} here); \
             sweep fewer points or shorter runs",
            w.runs,
            short_number(w.simulated_s / w.runs as f64),
            w.simulated_s,
            MAX_SWEEP_SIMULATED_S,
            duration_text(w.wall_s)
        ),
        SweepInputError::TooManySamples(w) => anyhow::anyhow!(
            "the sweep asks for {} runs × {:.3e} samples = {:.3e} output samples, at most {:e} (projected {} here); \
             lower --sample-rate (the metrics do not depend on it)",
            w.runs,
            w.samples / w.runs as f64,
            w.samples,
            MAX_SWEEP_SAMPLES,
            duration_text(w.wall_s)
        ),
        e @ (SweepInputError::TooManyRuns { .. } | SweepInputError::Shard { .. } | SweepInputError::Model(_)) => {
            anyhow::Error::new(e)
        }
    }
}

/// The points START:END of `--points` (0-based, END excluded, at least one), within a sweep of `count` points.
fn parse_shard(text: &str, count: usize) -> Result<Range<usize>> {
    let parsed = text
        .split_once(':')
        .and_then(|(a, b)| Some((a.trim().parse::<usize>().ok()?, b.trim().parse::<usize>().ok()?)));
    let Some((start, end)) = parsed else {
        bail!("--points {text}: expected START:END (whole numbers, 0-based, END excluded)");
    };
    if start >= end || end > count {
        bail!("--points {text}: allowed 0 <= START < END <= {count} (the sweep has {count} points)");
    }
    Ok(start..end)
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

/// The planned sweep of the flags, or `None` where `--count` printed its points.
fn plan(args: &SweepArgs) -> Result<Option<ManeuverSweep>> {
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
    let refused = |e| input_error(args, &standard, e);
    let mut axes = axes_of(args)?;
    axes.parameters = parameter_axes(&standard, &base, std::mem::take(&mut axes.parameters)).map_err(refused)?;
    let count = ManeuverSweep::points(&base, &axes).map_err(refused)?.len();
    if args.count {
        crate::outln!("{count}");
        return Ok(None);
    }
    let shard = args
        .points
        .as_deref()
        .map(|text| parse_shard(text, count))
        .transpose()?;
    ManeuverSweep::plan(base, standard.clone(), axes, shard)
        .map(Some)
        .map_err(refused)
}

/// Says how large the recording will be.
fn announce_recording(args: &SweepArgs, runs: usize, work: &SweepWork) {
    let bytes = if args.rrd_full {
        work.samples * FULL_BYTES_PER_SAMPLE
    } else {
        runs as f64 * COMPACT_BYTES_PER_RUN
    };
    eprintln!(
        "recording: about {:.1} MB ({runs} runs, {})",
        bytes / 1e6,
        if args.rrd_full {
            "full time series"
        } else {
            "decimated trajectories and metrics; --rrd-full for every sample"
        }
    );
}

/// Runs `dorsal sweep`.
pub fn run(args: &SweepArgs) -> Result<()> {
    let Some(sweep) = plan(args)? else {
        return Ok(());
    };
    let (work, metric_names) = sweep.estimate().map_err(|e| input_error(args, sweep.standard(), e))?;
    // `--csv -` is standard output, as no --csv.
    let csv_path = args.csv.as_deref().filter(|p| p.as_os_str() != "-");
    args.recording.refuse_stdout()?;
    let [rrd_path, mcap_path] = args.recording.files();
    check_distinct(&[("--csv", csv_path), rrd_path, mcap_path])?;
    let mut out = csv_path.map(|p| AtomicOutput::reserve(p, "--csv")).transpose()?;
    let rrd = args.recording.reserve()?;
    // Every run in full, under `/runs/<point's path>`, written one run at a time as the runs finish.
    let mcap = args
        .recording
        .reserve_mcap()?
        .map(dorsal_outputs::mcap::McapWriter::create)
        .transpose()?
        .map(std::sync::Mutex::new);
    if mcap.is_some() {
        let runs = sweep.planned().len();
        let bytes = work.samples * MCAP_BYTES_PER_SAMPLE + runs as f64 * MCAP_BYTES_PER_RUN;
        eprintln!("mcap: about {:.1} MB ({runs} runs, every sample)", bytes / 1e6);
    }
    if args.recording.wanted() {
        announce_recording(args, sweep.planned().len(), &work);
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
    let mcap_errors = std::sync::Mutex::new(Vec::new());
    let bar = indicatif::ProgressBar::new(sweep.planned().len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta}")
            .expect("the template is valid"),
    );
    let header = sweep.columns(&metric_names);
    let observe = |point: &SweepPoint, models: &FinnedModel, run: &RunResult, record: &SweepRecord| {
        if let Some(rec) = &recording {
            let path = point.path(sweep.axes());
            let logged = if args.rrd_full {
                record::log_run(&rec.stream, &format!("runs/{path}"), models, run)
            } else {
                record::log_sweep_run(&rec.stream, point.index, &path, run, &header, &record.csv_line())
            };
            if let Err(e) = logged {
                record_errors.lock().expect("no poisoned lock").push(e.to_string());
            }
        }
        if let Some(mcap) = &mcap {
            let path = point.path(sweep.axes());
            let written = mcap
                .lock()
                .expect("no poisoned lock")
                .write_run(&path, &path, models, run);
            if let Err(e) = written {
                mcap_errors.lock().expect("no poisoned lock").push(e.to_string());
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
    sweep.run(&observe, &mut |rows| {
        write(&rows.iter().map(SweepRecord::csv_line).collect::<String>())
    })?;
    bar.finish_and_clear();
    if let Some(e) = record_errors.into_inner().expect("no poisoned lock").into_iter().next() {
        bail!("--rrd: recording failed: {e}");
    }
    if let Some(e) = mcap_errors.into_inner().expect("no poisoned lock").into_iter().next() {
        bail!("{e}");
    }
    if let Some(rec) = recording {
        rec.finish()?;
    }
    if let Some(mcap) = mcap {
        mcap.into_inner().expect("no poisoned lock").finish()?;
    }
    if let Some(out) = out {
        out.commit()?;
    }
    Ok(())
}
