//! What every maneuver subcommand shares: the flags (vehicle and fin, DOF, depth, autopilot, outputs, `--compare`,
//! `--print-maneuver`) and one executor that runs a standard maneuver of the catalogue (its primary run and its
//! companions) and writes its JSON, text, CSV and recording.

use super::args::parse_current;
use crate::engine::current::Current;
use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::Args;
use serde_json::Value;

use super::args::parse_dof;
use super::args::{finite, flag_of_keyword, positive, VehicleArgs};
use super::recording::RecordingArgs;
use crate::engine::history::write_run_csv;
use crate::engine::limits::MAX_SAMPLE_RATE_HZ;
use crate::engine::program::{Maneuver, ProgramError, VehicleChoice};
use crate::engine::RunError;
use crate::maneuvers::catalogue::report_json;
use crate::maneuvers::comparison::Comparison;
use crate::maneuvers::keywords::MAX_DEPTH_M;
use crate::maneuvers::{LabelledRun, ParameterError, Standard, StandardError, StandardManeuver};
use crate::model::motion::Dof;
use crate::model::vehicle::Vehicle;
use crate::output::{check_distinct, refuse_stdout, AtomicOutput};
use crate::record;
use crate::simulator::{Run, Simulator};

/// The flags of every maneuver subcommand.
#[derive(Debug, Clone, Args)]
pub struct ManeuverFlags {
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    /// Degrees of freedom: 3 (horizontal plane) or 6 (at depth, the depth autopilot on).
    #[arg(long, value_name = "3|6", value_parser = parse_dof)]
    pub dof: Option<Dof>,
    /// 6-DOF: the start depth that the depth autopilot holds (m, above the hull's radius and at most 11000; default
    /// the vehicle file's).
    #[arg(long, value_name = "M", value_parser = finite, allow_negative_numbers = true)]
    pub depth: Option<f64>,
    /// 6-DOF: run open loop (no depth autopilot; the stern planes stay at 0).
    #[arg(long)]
    pub no_autopilot: bool,
    /// 6-DOF: let the heading go where the propeller's roll torque takes it, instead of holding it with the rudder
    /// (a maneuver that commands the rudder never holds its heading).
    #[arg(long)]
    pub no_heading_hold: bool,
    /// Output sample rate (Hz, at most 1000) of the time history, CSV and recording; metrics do not depend on it.
    #[arg(long, value_name = "HZ", default_value_t = 50.0, value_parser = positive, allow_negative_numbers = true)]
    pub sample_rate: f64,
    /// A uniform ocean current: SPEED (m/s, at most 3) @ the direction it flows toward (deg clockwise from north =
    /// x); the velocities of the CSV are then over ground, with those through the water, the current, the course
    /// and the crab angle added.
    #[arg(long, value_name = "SPEED@DIR", value_parser = parse_current, allow_hyphen_values = true)]
    pub current: Option<Current>,
    #[command(flatten)]
    pub output: OutputArgs,
    /// Also run without the dorsal fin; print both and the difference (%).
    #[arg(long)]
    pub compare: bool,
    /// Print the equivalent maneuver file (TOML, for `dorsal run`) and exit.
    #[arg(long)]
    pub print_maneuver: bool,
}

/// Where a run's results go: JSON or text on standard output, a CSV time history, a recording.
#[derive(Debug, Clone, Args)]
pub struct OutputArgs {
    /// Print one JSON object instead of the text summary.
    #[arg(long)]
    pub json: bool,
    /// Write the (first run's) time history as CSV.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    #[command(flatten)]
    pub recording: RecordingArgs,
}

/// The reserved CSV file and recording file of [`OutputArgs`].
pub type ReservedOutputs = (Option<AtomicOutput>, Option<AtomicOutput>);

impl OutputArgs {
    /// Checks the targets (files only: standard output carries the summary; two outputs never one file) and
    /// reserves them before any work.
    pub fn reserve(&self) -> Result<ReservedOutputs> {
        let rrd_path = self.recording.rrd.as_deref();
        refuse_stdout("--csv", self.csv.as_deref())?;
        refuse_stdout("--rrd", rrd_path)?;
        check_distinct(&[("--csv", self.csv.as_deref()), ("--rrd", rrd_path)])?;
        let csv = self
            .csv
            .as_deref()
            .map(|p| AtomicOutput::reserve(p, "--csv"))
            .transpose()?;
        Ok((csv, self.recording.reserve()?))
    }
}

/// How a maneuver subcommand names what it sets: its DOF without `--dof`, the flag of its runs' length, and the
/// flag of each of its parameters (the catalogue's keyword with `--`: `rudder_deg` is `--rudder`).
pub struct FlagNames {
    /// The DOF when `--dof` is not given.
    pub default_dof: Dof,
    /// The flag that sets the length of the runs, for messages.
    pub duration: &'static str,
    /// (keyword, parameter field) pairs: [`StandardManeuver::KEYWORDS`].
    pub keywords: &'static [(&'static str, &'static str)],
}

impl FlagNames {
    /// A parameter's problem named by its flag (`--rudder 0: a zig-zag needs a rudder angle`).
    pub fn parameter_error(&self, e: ParameterError) -> anyhow::Error {
        let flag = self
            .keywords
            .iter()
            .find(|(_, field)| *field == e.field)
            .map_or(e.field.to_string(), |(keyword, _)| flag_of_keyword(keyword));
        anyhow::anyhow!("{flag} {}: {}", e.value, e.reason)
    }
}

fn lines(out: &mut String, indent: &str, value: &Value) {
    if let Value::Object(map) = value {
        for (key, v) in map {
            match v {
                Value::Object(_) => {
                    out.push_str(&format!("{indent}  {key}:\n"));
                    lines(out, &format!("{indent}  "), v);
                }
                _ => out.push_str(&format!("{indent}  {key:<28} {}\n", short(v))),
            }
        }
    }
}

/// A JSON value in a few characters: numbers to 4 significant decimals, arrays inline.
fn short(v: &Value) -> String {
    match v {
        Value::Number(n) => n.as_f64().map_or(n.to_string(), |f| format!("{f:.4}")),
        Value::Array(items) if items.len() > 12 => format!("[{} values]", items.len()),
        Value::Array(items) => format!("[{}]", items.iter().map(short).collect::<Vec<_>>().join(", ")),
        Value::Null => "—".to_string(),
        other => other.to_string(),
    }
}

/// How a maneuver file names the `--vehicle` given: a preset by its name, a file by its absolute path, so that the
/// file runs from any folder.
fn vehicle_reference(given: &str) -> String {
    if crate::model::vehicle::PRESET_NAMES.contains(&given) {
        return given.to_string();
    }
    std::path::Path::new(given)
        .canonicalize()
        .map_or_else(|_| given.to_string(), |p| p.to_string_lossy().into_owned())
}

impl ManeuverFlags {
    /// The vehicle choice these flags make (for maneuver files).
    pub fn choice(&self) -> VehicleChoice {
        VehicleChoice {
            preset: vehicle_reference(&self.vehicle.vehicle),
            dorsal_x_m: self.vehicle.dorsal_x,
            dorsal_area_m2: self.vehicle.dorsal_area,
            dorsal_angle_deg: self.vehicle.dorsal_angle,
            dorsal_deployed: self.vehicle.no_dorsal.then_some(false),
        }
    }

    /// Checks the flags that every study shares (`default_dof`: the study's DOF without `--dof`).
    pub fn check(&self, default_dof: Dof) -> Result<()> {
        if self.sample_rate > MAX_SAMPLE_RATE_HZ {
            bail!("--sample-rate {}: at most {MAX_SAMPLE_RATE_HZ} Hz", self.sample_rate);
        }
        if let Some(depth) = self.depth {
            if !(0.0..=MAX_DEPTH_M).contains(&depth) {
                bail!("--depth {depth}: allowed [0, {MAX_DEPTH_M}] m");
            }
        }
        if self.dof.unwrap_or(default_dof) == Dof::Three {
            for (given, flag) in [
                (self.depth.is_some(), "--depth"),
                (self.no_autopilot, "--no-autopilot"),
                (self.no_heading_hold, "--no-heading-hold"),
            ] {
                if given {
                    bail!("{flag}: needs --dof 6");
                }
            }
        }
        Ok(())
    }

    /// Applies the flags to a maneuver: DOF (when given), sample rate, depth, autopilot.
    pub fn apply(&self, mut maneuver: Maneuver) -> Maneuver {
        if let Some(dof) = self.dof {
            maneuver.dof = dof;
        }
        maneuver.sample_rate_hz = self.sample_rate;
        if self.depth.is_some() {
            maneuver.initial.depth_m = self.depth;
        }
        if self.no_autopilot {
            maneuver.autopilot.depth_hold = Some(false);
        }
        if self.no_heading_hold {
            maneuver.autopilot.heading_hold = Some(false);
        }
        maneuver
    }
}

/// A maneuver's problem named by the flag that set the field, where a flag did (`sample_rate_hz` is
/// `--sample-rate`; `duration_s` is `duration_flag`, the study's own: `--duration`, `--hold`, …); other errors
/// pass unchanged.
pub fn flag_error(e: anyhow::Error, duration_flag: &str) -> anyhow::Error {
    let program = e
        .chain()
        .find_map(|c| {
            c.downcast_ref::<RunError>()
                .map(|r| match r {
                    RunError::Program(p) => Some(p.clone()),
                    RunError::Integration(_) | RunError::Model(_) => None,
                })
                .or_else(|| c.downcast_ref::<ProgramError>().map(|p| Some(p.clone())))
        })
        .flatten();
    let flag = match program.as_ref().map(|p| p.field.as_str()) {
        Some("sample_rate_hz") => "--sample-rate".to_string(),
        Some("duration_s × sample_rate_hz") => format!("{duration_flag} × --sample-rate:"),
        Some("duration_s") => duration_flag.to_string(),
        Some("initial.depth_m") => "--depth".to_string(),
        _ => return e,
    };
    anyhow::anyhow!("{flag} {}", program.expect("matched").reason)
}

/// Writes a run's time history ([`write_run_csv`]) into a reserved output, a chunk at a time, and puts it in place.
pub fn write_csv(mut out: AtomicOutput, run: &Run) -> Result<()> {
    write_run_csv(run.models(), run.result(), &mut |chunk: &str| {
        out.append(chunk.as_bytes())
    })?;
    Ok(out.commit()?)
}

/// The standard maneuver `params` as a maneuver file's `[standard]` table.
pub fn standard_table<S: StandardManeuver + Into<Standard>>(params: &S) -> toml::Table {
    toml::Table::try_from(Into::<Standard>::into(params.clone())).expect("parameters serialise as a table")
}

/// Runs a standard maneuver with the shared flags (`settle`: the flags applied to its program): prints the
/// maneuver file, or runs it (and without the fin for `--compare`), then writes the CSV, the recording and the
/// JSON or text summary.
pub fn execute<S: StandardManeuver + Into<Standard>>(
    params: &S,
    flags: &ManeuverFlags,
    names: &FlagNames,
    settle: &dyn Fn(Maneuver) -> Maneuver,
) -> Result<()> {
    flags.check(names.default_dof)?;
    let vehicle = flags.vehicle.vehicle()?;
    let primary = primary_program(params, flags, names, settle, &vehicle)?;
    if flags.print_maneuver {
        // A maneuver file, as it is.
        crate::cli::stdout::write(&primary.to_toml_string())?;
        return Ok(());
    }
    let (csv, rrd) = flags.output.reserve()?;
    let run_on = |vehicle: &Vehicle, program: &Maneuver| -> Result<Vec<LabelledRun>> {
        let simulator = Simulator::new(vehicle.clone())?;
        params.run_program(&simulator, program).map_err(|e| {
            let name = primary.name.clone();
            match e {
                StandardError::Run(e) => flag_error(anyhow::Error::new(e).context(name), names.duration),
                StandardError::Parameter(e) => names.parameter_error(e),
                StandardError::Vehicle(e) => anyhow::Error::new(e),
            }
        })
    };
    let runs = run_on(&vehicle, &primary)?;
    let bare_runs = if flags.compare {
        let mut bare = vehicle.clone();
        bare.dorsal_fin.deployed = false;
        // Without the fin throughout: the program's fin commands (a survey's fin in the turns) left out too.
        Some((bare.clone(), run_on(&bare, &primary.without_fin_commands())?))
    } else {
        None
    };
    if let (Some(out), Some(first)) = (csv, runs.first()) {
        write_csv(out, &first.run)?;
    }
    if flags.output.recording.wanted() {
        let bare = bare_runs.as_ref().map(|(_, r)| r.as_slice());
        let blueprint = record::file::runs_blueprint(runs.len() == 1 && bare.is_none());
        let recording = flags.output.recording.open(rrd, blueprint)?;
        record::file::log_runs(&recording.stream, &runs, bare)?;
        recording.finish()?;
    }
    print_results(
        params,
        flags,
        &vehicle,
        &runs,
        bare_runs.as_ref().map(|(v, r)| (v, r.as_slice())),
    )
}

/// The primary program of the flags (checked, with the flags' current and its `[standard]` table), naming the flag
/// of a bad value.
fn primary_program<S: StandardManeuver + Into<Standard>>(
    params: &S,
    flags: &ManeuverFlags,
    names: &FlagNames,
    settle: &dyn Fn(Maneuver) -> Maneuver,
    vehicle: &Vehicle,
) -> Result<Maneuver> {
    if let Some(depth) = flags.depth {
        let radius = 0.5 * vehicle.hull.diameter_m;
        if depth <= radius {
            bail!("--depth {depth}: the hull (radius {radius} m) breaks the surface; allowed ({radius}, 11000] m");
        }
    }
    params.check(vehicle).map_err(|e| names.parameter_error(e))?;
    let mut primary = settle(params.maneuver(flags.choice()));
    if flags.current.is_some() {
        primary.current.clone_from(&flags.current);
    }
    primary.standard = Some(standard_table(params));
    primary.validate().map_err(|e| flag_error(e.into(), names.duration))?;
    Ok(primary)
}

/// The JSON or the text summary of the runs, with the fin and, for `--compare`, without it.
fn print_results<S: StandardManeuver>(
    params: &S,
    flags: &ManeuverFlags,
    vehicle: &Vehicle,
    runs: &[LabelledRun],
    bare_runs: Option<(&Vehicle, &[LabelledRun])>,
) -> Result<()> {
    let typed = params.metrics(runs);
    let metrics = report_json(&typed, runs);
    match bare_runs {
        None if flags.output.json => crate::cli::stdout::write_json(&metrics)?,
        None => {
            crate::out!("{}", params.summary(vehicle, runs, &typed));
            for r in runs {
                crate::outln!("  {} ({})", r.run.result().ending_line(), r.label);
            }
        }
        Some((bare, bare_runs)) => {
            let bare_typed = params.metrics(bare_runs);
            let without = report_json(&bare_typed, bare_runs);
            let comparison = Comparison::new(metrics, without);
            if flags.output.json {
                crate::cli::stdout::write_json(&comparison)?;
            } else {
                crate::outln!("== with the dorsal fin ({})", vehicle.dorsal_fin.describe());
                crate::out!("{}", params.summary(vehicle, runs, &typed));
                crate::outln!("== without the fin");
                crate::out!("{}", params.summary(bare, bare_runs, &bare_typed));
                crate::outln!("== difference, with vs without (%)");
                let mut s = String::new();
                lines(&mut s, "", &comparison.difference_pct);
                crate::out!("{s}");
            }
        }
    }
    Ok(())
}
