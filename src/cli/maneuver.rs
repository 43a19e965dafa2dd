//! The maneuver subcommands, one per maneuver of the catalogue (`dorsal turn`, `dorsal zigzag`, …): their flags
//! built from each maneuver's [`Parameter`]s (name, unit, default, help) beside the flags they share (vehicle and
//! fin, DOF, depth, autopilot, outputs, `--compare`, `--print-maneuver`), and one executor that runs the maneuver
//! (its primary run and its companions) and writes its JSON, text, CSV and recording.

use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::builder::{PossibleValue, PossibleValuesParser};
use clap::{Arg, ArgAction, ArgMatches, Args, Command, FromArgMatches};
use serde_json::Value;

use super::args::{finite, flag_of_keyword, parse_current, parse_dof, parse_waves, positive, VehicleArgs};
use super::recording::{save_mcap, RecordingArgs};
use crate::engine::current::Current;
use crate::engine::history::write_run_csv;
use crate::engine::limits::MAX_SAMPLE_RATE_HZ;
use crate::engine::program::{Maneuver, ProgramError, VehicleChoice};
use crate::engine::RunError;
use crate::maneuvers::comparison::Comparison;
use crate::maneuvers::keywords::{KeywordValue, Keywords, RunOptions, MAX_DEPTH_M};
use crate::maneuvers::parameter::{default_text, name_keywords, SHARED_KEYWORDS};
use crate::maneuvers::{
    FinGiven, Parameter, ParameterError, ParameterKind, Presence, Standard, StandardError, StandardOutcome,
};
use crate::model::motion::Dof;
use crate::model::vehicle::Vehicle;
use crate::output::{check_distinct, refuse_stdout, AtomicOutput};
use crate::record;
use crate::simulator::{Run, Simulator};
use crate::waves::SeaState;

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
    #[arg(long, value_name = "M", value_parser = finite, allow_hyphen_values = true)]
    pub depth: Option<f64>,
    /// 6-DOF: run open loop (no depth autopilot; the stern planes stay at 0).
    #[arg(long)]
    pub no_autopilot: bool,
    /// 6-DOF: let the heading go where the propeller's roll torque takes it, instead of holding it with the rudder
    /// (a maneuver that commands the rudder never holds its heading).
    #[arg(long)]
    pub no_heading_hold: bool,
    /// Output sample rate (Hz, at most 1000) of the time history, CSV and recording; metrics do not depend on it.
    #[arg(long, value_name = "HZ", default_value_t = 50.0, value_parser = positive, allow_hyphen_values = true)]
    pub sample_rate: f64,
    /// A uniform ocean current: SPEED (m/s, at most 3) @ the direction it flows toward (deg clockwise from north =
    /// x); the velocities of the CSV are then over ground, with those through the water, the current, the course
    /// and the crab angle added.
    #[arg(long, value_name = "SPEED@DIR", value_parser = parse_current, allow_hyphen_values = true)]
    pub current: Option<Current>,
    /// Waves (docs/waves.md): a regular wave `height=H,period=T[,direction=DEG]` (m, s, deg toward, clockwise from
    /// north) or an irregular sea `spectrum=jonswap|pm,hs=H,tp=T[,gamma=G,direction=DEG,spreading=S,seed=N,
    /// components=N]`; the water is as deep as the maneuver's seabed (deep without one).
    #[arg(long, value_name = "KEY=VALUE,…", value_parser = parse_waves, allow_hyphen_values = true)]
    pub waves: Option<SeaState>,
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

/// The reserved CSV file, recording file and MCAP log of [`OutputArgs`].
pub type ReservedOutputs = (Option<AtomicOutput>, Option<AtomicOutput>, Option<AtomicOutput>);

impl OutputArgs {
    /// Checks the targets (files only: standard output carries the summary; two outputs never one file) and
    /// reserves them before any work.
    pub fn reserve(&self) -> Result<ReservedOutputs> {
        refuse_stdout("--csv", self.csv.as_deref())?;
        self.recording.refuse_stdout()?;
        let [rrd_path, mcap_path] = self.recording.files();
        check_distinct(&[("--csv", self.csv.as_deref()), rrd_path, mcap_path])?;
        let csv = self
            .csv
            .as_deref()
            .map(|p| AtomicOutput::reserve(p, "--csv"))
            .transpose()?;
        Ok((csv, self.recording.reserve()?, self.recording.reserve_mcap()?))
    }
}

/// The subcommand of each maneuver of the catalogue, in its order: `dorsal KEY` and its description; its flags
/// are built when it is invoked (`maneuver_flags`).
pub fn commands() -> Vec<Command> {
    Standard::KEYS
        .iter()
        .map(|key| {
            let standard = Standard::default_of(key).expect("a key of the catalogue");
            Command::new(*key).about(standard.description()).defer(maneuver_flags)
        })
        .collect()
}

/// The flags of the maneuver subcommand `command`: its parameters' (from [`Standard::parameters`]) and the shared
/// [`ManeuverFlags`].
fn maneuver_flags(command: Command) -> Command {
    let standard = Standard::default_of(command.get_name()).expect("a subcommand of the catalogue");
    let defaults = serde_json::to_value(&standard).expect("parameters serialise");
    let command = standard.parameters().iter().fold(command, |command, p| {
        command.arg(parameter_arg(p, standard.parameters(), &defaults))
    });
    // After the shared flags, whose own doc comment would be the subcommand's help.
    ManeuverFlags::augment_args(command).about(standard.description())
}

/// A parameter's flag: `--KEYWORD` with its value name, parser, default and help.
fn parameter_arg(p: &Parameter, parameters: &[Parameter], defaults: &Value) -> Arg {
    let arg = Arg::new(p.keyword)
        .long(flag_of_keyword(p.keyword).trim_start_matches('-').to_string())
        .help(name_keywords(p.help, parameters, flag_of_keyword))
        .required(p.presence == Presence::Required);
    let arg = match default_text(p, defaults) {
        Some(default) => arg.default_value(default),
        None => arg,
    };
    if p.kind == ParameterKind::Switch {
        return arg.action(ArgAction::SetTrue);
    }
    // Values may start with a hyphen: a negative number in any form (clap's own test misses −1e-5), or a bad
    // value refused by its parser, naming the flag.
    let valued = arg.value_name(p.value_name).allow_hyphen_values(true);
    match p.kind {
        ParameterKind::Number => valued.value_parser(finite),
        ParameterKind::Positive => valued.value_parser(positive),
        ParameterKind::Count => valued.value_parser(clap::value_parser!(usize)),
        ParameterKind::Choice { choices } => {
            valued.value_parser(PossibleValuesParser::new(choices.iter().map(|c| {
                PossibleValue::new(c.name).help(name_keywords(c.help, parameters, flag_of_keyword))
            })))
        }
        ParameterKind::Switch | ParameterKind::Angles { .. } => valued,
    }
}

/// The keywords of the parameters given on the command line (and of those with defaults).
fn parameter_keywords(standard: &Standard, matches: &ArgMatches) -> Keywords {
    let mut kw = Keywords::new();
    for p in standard.parameters() {
        let value = match p.kind {
            ParameterKind::Number | ParameterKind::Positive => {
                matches.get_one::<f64>(p.keyword).map(|v| KeywordValue::Number(*v))
            }
            ParameterKind::Count => matches
                .get_one::<usize>(p.keyword)
                .map(|n| KeywordValue::Integer(i64::try_from(*n).unwrap_or(i64::MAX))),
            ParameterKind::Choice { .. } | ParameterKind::Angles { .. } => matches
                .get_one::<String>(p.keyword)
                .map(|t| KeywordValue::Text(t.clone())),
            ParameterKind::Switch => matches.get_flag(p.keyword).then_some(KeywordValue::Flag(true)),
        };
        if let Some(value) = value {
            kw.insert(p.keyword, value);
        }
    }
    kw
}

/// Runs `dorsal KEY` (a maneuver of the catalogue) with its parsed flags.
pub fn run(key: &str, matches: &ArgMatches) -> Result<()> {
    let flags = ManeuverFlags::from_arg_matches(matches)?;
    let default = Standard::default_of(key).expect("a subcommand of the catalogue");
    let options = flags.options();
    let mut kw = parameter_keywords(&default, matches);
    let standard = Standard::from_keywords(key, &mut kw, &options)
        .expect("a key of the catalogue")
        .map_err(|mut e| {
            // A text's value as typed (the keywords' reading quotes it).
            if let Ok(Some(typed)) = matches.try_get_one::<String>(e.field) {
                e.value.clone_from(typed);
            }
            parameter_error(&default, e)
        })?;
    let v = &flags.vehicle;
    let fin = FinGiven {
        retracted: v.no_dorsal,
        erected_by: [
            ("dorsal_x", v.dorsal_x),
            ("dorsal_area", v.dorsal_area),
            ("dorsal_angle", v.dorsal_angle),
            ("dorsal_span", v.fins.dorsal_span),
            ("dorsal_root_chord", v.fins.dorsal_root_chord),
            ("dorsal_tip_chord", v.fins.dorsal_tip_chord),
            ("dorsal_sweep", v.fins.dorsal_sweep),
        ]
        .into_iter()
        .find_map(|(keyword, value)| value.map(|_| keyword.to_string())),
    };
    // `--compare` runs the parameters that erect the fin against the fin retracted.
    let standard = if flags.compare { standard.with_fin() } else { standard };
    standard.check_fin(fin).map_err(|e| parameter_error(&standard, e))?;
    execute(&standard, &flags, &options)
}

/// A parameter's problem named by its flag (`--rudder 0: a zig-zag needs a rudder angle`): the field or keyword
/// of a parameter, or a shared keyword (`dof`, `no_autopilot`); keywords in its reason named as flags too.
fn parameter_error(standard: &Standard, e: ParameterError) -> anyhow::Error {
    let flag_of = |field: &str| {
        standard
            .parameters()
            .iter()
            .find(|p| p.field == field || p.keyword == field)
            .map(|p| flag_of_keyword(p.keyword))
            .unwrap_or_else(|| match SHARED_KEYWORDS.contains(&field) {
                true => flag_of_keyword(field),
                false => field.to_string(),
            })
    };
    // A sum of fields (`turn_duration_s + after_s`) is the sum of their flags.
    let flag = e.field.split(" + ").map(flag_of).collect::<Vec<_>>().join(" + ");
    let reason = name_keywords(&e.reason, standard.parameters(), flag_of_keyword);
    match e.value.as_str() {
        "" => anyhow::anyhow!("{flag}: {reason}"),
        value => anyhow::anyhow!("{flag} {value}: {reason}"),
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

impl ManeuverFlags {
    /// The vehicle choice these flags make (for maneuver files).
    pub fn choice(&self) -> VehicleChoice {
        self.vehicle.choice()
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

    /// The run's shared settings these flags give (checked by [`ManeuverFlags::check`] in the flags' words).
    pub fn options(&self) -> RunOptions {
        RunOptions {
            dof: self.dof,
            depth_m: self.depth,
            no_autopilot: self.no_autopilot,
            no_heading_hold: self.no_heading_hold,
            sample_rate_hz: self.sample_rate,
            current: self.current.clone(),
            waves: self.waves.clone(),
        }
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
        Some(field) if field.starts_with("waves.") => {
            let field = &field["waves.".len()..];
            let key = crate::waves::SEA_STATE_KEYS
                .iter()
                .find(|(_, f)| *f == field)
                .map_or(field, |(k, _)| *k);
            format!("--waves {key}")
        }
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

/// Runs a standard maneuver with the shared flags and their settings `options`: prints the maneuver file, or runs
/// it (and without the fin for `--compare`), then writes the CSV, the recording and the JSON or text summary.
fn execute(standard: &Standard, flags: &ManeuverFlags, options: &RunOptions) -> Result<()> {
    let length_flag = name_keywords(standard.run_length(), standard.parameters(), flag_of_keyword);
    let default_dof = standard.maneuver(VehicleChoice::default()).dof();
    flags.check(default_dof)?;
    let mut vehicle = flags.vehicle.vehicle()?;
    if let Some(deployed) = standard.fin_deployed() {
        vehicle.dorsal_fin.deployed = deployed;
    }
    let primary = primary_program(standard, flags, options, &vehicle, &length_flag)?;
    if flags.print_maneuver {
        // A maneuver file, as it is.
        crate::cli::stdout::write(&primary.to_toml_string())?;
        return Ok(());
    }
    let (csv, rrd, mcap) = flags.output.reserve()?;
    let run_on = |vehicle: &Vehicle, program: &Maneuver| -> Result<StandardOutcome> {
        let simulator = Simulator::new(vehicle.clone())?;
        standard.run_program(&simulator, program).map_err(|e| {
            let name = primary.name.clone();
            match e {
                StandardError::Run(e) => flag_error(anyhow::Error::new(e).context(name), &length_flag),
                StandardError::Parameter(e) => parameter_error(standard, e),
                StandardError::Vehicle(e) => anyhow::Error::new(e),
            }
        })
    };
    let outcome = run_on(&vehicle, &primary)?;
    let bare = if flags.compare {
        let bare = vehicle.without_fins();
        // Without the fin throughout: the program's fin commands (a survey's fin in the turns) left out too.
        Some(run_on(&bare, &primary.without_fin_commands())?)
    } else {
        None
    };
    if let (Some(out), Some(first)) = (csv, outcome.runs.first()) {
        write_csv(out, &first.run)?;
    }
    let bare_runs = bare.as_ref().map(|o| o.runs.as_slice());
    if flags.output.recording.wanted() {
        let blueprint = record::file::runs_blueprint(outcome.runs.len() == 1 && bare_runs.is_none());
        let recording = flags.output.recording.open(rrd, blueprint)?;
        record::file::log_runs(&recording.stream, &outcome.runs, bare_runs)?;
        recording.finish()?;
    }
    save_mcap(mcap, |w| w.write_runs(&outcome.runs, bare_runs))?;
    print_results(flags, &vehicle, outcome, bare)
}

/// The primary program of the flags (checked, with the flags' settings and its `[standard]` table), naming the
/// flag of a bad value.
fn primary_program(
    standard: &Standard,
    flags: &ManeuverFlags,
    options: &RunOptions,
    vehicle: &Vehicle,
    length_flag: &str,
) -> Result<Maneuver> {
    if let Some(depth) = flags.depth {
        let radius = 0.5 * vehicle.hull.diameter_m;
        if depth <= radius {
            let depth = dorsal_core::model::vehicle::exact_number(depth);
            bail!("--depth {depth}: the hull (radius {radius} m) breaks the surface; allowed ({radius}, 11000] m");
        }
    }
    standard.check(vehicle).map_err(|e| parameter_error(standard, e))?;
    let mut choice = flags.choice();
    if let Some(deployed) = standard.fin_deployed() {
        choice.dorsal_deployed = Some(deployed);
    }
    let mut primary = options.apply(standard.maneuver(choice));
    primary.standard = Some(toml::Table::try_from(standard).expect("parameters serialise as a table"));
    primary.validate().map_err(|e| flag_error(e.into(), length_flag))?;
    Ok(primary)
}

/// The JSON or the text summary of the runs, with the fin and, for `--compare`, without it.
fn print_results(
    flags: &ManeuverFlags,
    vehicle: &Vehicle,
    outcome: StandardOutcome,
    bare: Option<StandardOutcome>,
) -> Result<()> {
    match bare {
        None if flags.output.json => crate::cli::stdout::write_json(&outcome.json)?,
        None => {
            crate::out!("{}", outcome.summary(vehicle));
            for r in &outcome.runs {
                crate::outln!("  {} ({})", r.run.result().ending_line(), r.label);
            }
        }
        Some(without) => {
            let comparison = Comparison::new(outcome.json.clone(), without.json.clone());
            if flags.output.json {
                crate::cli::stdout::write_json(&comparison)?;
            } else {
                crate::outln!("== with the dorsal fin ({})", vehicle.dorsal_fin.describe());
                crate::out!("{}", outcome.summary(vehicle));
                crate::outln!("== without the fin");
                let bare = vehicle.without_fins();
                crate::out!("{}", without.summary(&bare));
                crate::outln!("== difference, with vs without (%)");
                let mut s = String::new();
                lines(&mut s, "", &comparison.difference_pct);
                crate::out!("{s}");
            }
        }
    }
    Ok(())
}
