//! `dorsal design`: the fin designer's optimiser (`crate::studies::design`, `docs/design.md`): the fin variables
//! within bounds that minimise or maximise a metric of a catalogue maneuver under bounds on others, and a Pareto
//! front against a second objective; the best design as a vehicle file, every run or the front as CSV.

use std::collections::BTreeMap;
use std::path::PathBuf;

use anyhow::{anyhow, bail, Result};
use clap::builder::PossibleValuesParser;
use clap::Args;

use super::args::{finite, flag_of_keyword, parse_dof, positive, VehicleArgs};
use super::recording::RecordingArgs;
use crate::maneuvers::keywords::RunOptions;
use crate::maneuvers::Standard;
use crate::model::motion::Dof;
use crate::output::{check_distinct, refuse_stdout, AtomicOutput};
use crate::studies::design::{
    design, design_vehicle, Constraint, Design, DesignError, DesignPoint, DesignSpec, Goal, Objective, Variable,
};
use crate::studies::maneuver_sweep::{swept_parameters, SweptParameter};

/// Flags of `dorsal design`.
#[derive(Debug, Clone, Args)]
pub struct DesignArgs {
    /// The maneuver run at every design (the catalogue's maneuvers with parameters to set).
    #[arg(long, default_value = "turn", value_parser = PossibleValuesParser::new(Standard::swept_keys()))]
    pub maneuver: String,
    /// The rudder angle (deg): the turn's, the zig-zag's δ, the pull-out's (default the maneuver's).
    #[arg(long, value_name = "DEG", value_parser = finite, allow_hyphen_values = true)]
    pub rudder: Option<f64>,
    #[command(flatten)]
    pub parameters: DesignParameterFlags,
    /// Minimise this metric: one of the maneuver's (`radius_m`, `overshoot_1_deg`, `energy_j`, …), a variable, or
    /// `drag_increase_pct` (the straight run's drag at the bare vehicle's speed, % over the bare vehicle's) or
    /// `steady_speed_m_s`.
    #[arg(
        long,
        value_name = "METRIC",
        required_unless_present = "maximize",
        conflicts_with = "maximize"
    )]
    pub minimize: Option<String>,
    /// Maximise this metric (as --minimize).
    #[arg(long, value_name = "METRIC")]
    pub maximize: Option<String>,
    /// The varied fin variables and their bounds, `NAME=MIN:MAX,…`: dorsal-x, dorsal-angle, dorsal-area,
    /// dorsal-span, dorsal-root-chord, dorsal-tip-chord, dorsal-sweep and the same of the ventral fin (ventral-x, …).
    #[arg(long, value_name = "NAME=MIN:MAX,...", allow_hyphen_values = true)]
    pub vary: String,
    /// Bounds on metrics, `METRIC<=BOUND` or `METRIC>=BOUND` (comma-separated or repeated), e.g.
    /// `drag_increase_pct<=3`, `dorsal_span<=0.19`.
    #[arg(long, value_name = "METRIC<=BOUND", allow_hyphen_values = true)]
    pub constraint: Vec<String>,
    /// Runs the design may make (at least 5 per variable plus one).
    #[arg(long, value_name = "RUNS", default_value_t = 200)]
    pub budget: usize,
    /// Seed of the start design.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,
    /// Vary the dorsal fin and a linked copy of it below the hull together (the tuna's pair): every dorsal-*
    /// variable sets both.
    #[arg(long)]
    pub pair: bool,
    /// A second objective, `min:METRIC` or `max:METRIC`: the Pareto front of the two (ε-constraint levels).
    #[arg(long, value_name = "min|max:METRIC")]
    pub pareto: Option<String>,
    /// Degrees of freedom: 3 or 6.
    #[arg(long, value_name = "3|6", default_value = "3", value_parser = parse_dof)]
    pub dof: Dof,
    /// Output sample rate of each run (Hz, at most 1000; the metrics are computed on the dense output).
    #[arg(long, value_name = "HZ", default_value_t = 10.0, value_parser = positive, allow_hyphen_values = true)]
    pub sample_rate: f64,
    /// Print one JSON object (`best`, `runs`, `front`, …) instead of a summary.
    #[arg(long)]
    pub json: bool,
    /// Write the best design's vehicle file (TOML) here.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Write every run (its variables and metrics) as CSV here.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write the Pareto front as CSV here (needs --pareto).
    #[arg(long, value_name = "FILE", requires = "pareto")]
    pub front: Option<PathBuf>,
    /// Draw the front (or, without --pareto, every feasible run against the straight-run drag) with the best
    /// design and the bare vehicle marked, as a PNG here.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
    /// The best design's maneuver beside the bare vehicle's (`with_fin/…`, `without_fin/…`), as `--compare` records.
    #[command(flatten)]
    pub recording: RecordingArgs,
    /// The base vehicle and its fins (the variables not varied stay as these flags set them).
    #[command(flatten)]
    pub vehicle: VehicleArgs,
}

/// The swept maneuvers' own parameters as single-valued flags (`--duration`, `--switch`, …), from the catalogue.
#[derive(Debug, Clone, Default)]
pub struct DesignParameterFlags {
    /// Each parameter given, with its value.
    pub given: Vec<(SweptParameter, f64)>,
}

impl clap::FromArgMatches for DesignParameterFlags {
    fn from_arg_matches(matches: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let given = swept_parameters()
            .into_iter()
            .filter_map(|s| matches.get_one::<f64>(s.parameter.keyword).map(|v| (s, *v)))
            .collect();
        Ok(Self { given })
    }

    fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(matches)?;
        Ok(())
    }
}

impl Args for DesignParameterFlags {
    fn augment_args(command: clap::Command) -> clap::Command {
        swept_parameters().into_iter().fold(command, |command, s| {
            command.arg(
                super::sweep::parameter_arg(&s, "VALUE", "")
                    .value_parser(finite)
                    .allow_hyphen_values(true),
            )
        })
    }

    fn augment_args_for_update(command: clap::Command) -> clap::Command {
        Self::augment_args(command)
    }
}

/// `--vary NAME=MIN:MAX,…` as variables (flags' dashes as the keywords' underscores).
fn parse_vary(text: &str) -> Result<Vec<Variable>> {
    text.split(',')
        .filter(|s| !s.trim().is_empty())
        .map(|item| {
            let (name, bounds) = item
                .split_once('=')
                .ok_or_else(|| anyhow!("--vary {item}: expected NAME=MIN:MAX"))?;
            let (min, max) = bounds
                .split_once(':')
                .ok_or_else(|| anyhow!("--vary {item}: expected NAME=MIN:MAX"))?;
            let number = |t: &str| -> Result<f64> { finite(t).map_err(|reason| anyhow!("--vary {item}: {reason}")) };
            Ok(Variable {
                name: name.trim().trim_start_matches("--").replace('-', "_"),
                min: number(min)?,
                max: number(max)?,
            })
        })
        .collect()
}

/// `min:METRIC` or `max:METRIC`.
fn parse_objective(text: &str) -> Result<Objective> {
    let (goal, metric) = match text.split_once(':') {
        Some(("min", m)) => (Goal::Minimize, m),
        Some(("max", m)) => (Goal::Maximize, m),
        _ => bail!("--pareto {text}: expected min:METRIC or max:METRIC"),
    };
    Ok(Objective {
        metric: metric.to_string(),
        goal,
    })
}

/// The maneuver with the flags' rudder and parameters, the DOF and the sample rate.
fn standard(args: &DesignArgs) -> Result<Standard> {
    let mut standard = Standard::default_of(&args.maneuver).expect("clap admits only the catalogue's keys");
    standard.set_run_settings(args.dof, args.sample_rate);
    if let Some(rudder) = args.rudder {
        standard
            .set_parameter("rudder_deg", rudder)
            .map_err(|e| anyhow!("--rudder {rudder}: {}", e.reason))?;
    }
    for (s, value) in &args.parameters.given {
        let flag = flag_of_keyword(s.parameter.keyword);
        if s.maneuver != args.maneuver && standard.parameter(s.parameter.field).is_none() {
            bail!("{flag} {value}: not a parameter of the maneuver {}", args.maneuver);
        }
        standard
            .set_parameter(s.parameter.field, *value)
            .map_err(|e| anyhow!("{flag} {value}: {}", e.reason))?;
    }
    Ok(standard)
}

/// The flag or keyword of a design error's field (`dorsal_x` is `--vary dorsal-x`).
fn design_error(e: DesignError) -> anyhow::Error {
    match e {
        DesignError::Variable { name, reason } if name == "vary" => anyhow!("--vary: {reason}"),
        DesignError::Variable { name, reason } => anyhow!("--vary {}: {reason}", name.replace('_', "-")),
        DesignError::Budget { budget, reason } => anyhow!("--budget {budget}: {reason}"),
        DesignError::UnknownMetric {
            metric,
            maneuver,
            known,
        } => {
            anyhow!("{metric}: not a metric of {maneuver}; one of {known}")
        }
        e => anyhow!(e),
    }
}

/// Runs `dorsal design`.
pub fn run(args: &DesignArgs) -> Result<()> {
    refuse_stdout("--out", args.out.as_deref())?;
    refuse_stdout("--csv", args.csv.as_deref())?;
    refuse_stdout("--front", args.front.as_deref())?;
    refuse_stdout("--plot", args.plot.as_deref())?;
    args.recording.refuse_stdout()?;
    let [rrd_path, mcap_path] = args.recording.files();
    check_distinct(&[
        ("--out", args.out.as_deref()),
        ("--csv", args.csv.as_deref()),
        ("--front", args.front.as_deref()),
        ("--plot", args.plot.as_deref()),
        rrd_path,
        mcap_path,
    ])?;
    let base = args.vehicle.vehicle()?;
    let standard = standard(args)?;
    standard
        .check(&base)
        .map_err(|e| anyhow!("{} {}: {}", flag_of_field(e.field), e.value, e.reason))?;
    let objective = match (&args.minimize, &args.maximize) {
        (Some(m), _) => Objective {
            metric: m.clone(),
            goal: Goal::Minimize,
        },
        (None, Some(m)) => Objective {
            metric: m.clone(),
            goal: Goal::Maximize,
        },
        (None, None) => unreachable!("clap requires one"),
    };
    let constraints = args
        .constraint
        .iter()
        .flat_map(|c| c.split(','))
        .filter(|c| !c.trim().is_empty())
        .map(|c| Constraint::parse(c).map_err(|reason| anyhow!("--constraint {reason}")))
        .collect::<Result<Vec<_>>>()?;
    let options = RunOptions {
        dof: Some(args.dof),
        sample_rate_hz: args.sample_rate,
        ..RunOptions::default()
    };
    let spec = DesignSpec {
        standard,
        options,
        objective,
        variables: parse_vary(&args.vary)?,
        constraints,
        budget: args.budget,
        seed: args.seed,
        pair: args.pair,
        second: args.pareto.as_deref().map(parse_objective).transpose()?,
    };
    let outputs = [
        args.out
            .as_deref()
            .map(|p| AtomicOutput::reserve(p, "--out"))
            .transpose()?,
        args.csv
            .as_deref()
            .map(|p| AtomicOutput::reserve(p, "--csv"))
            .transpose()?,
        args.front
            .as_deref()
            .map(|p| AtomicOutput::reserve(p, "--front"))
            .transpose()?,
    ];
    let plot = args
        .plot
        .as_deref()
        .map(|p| AtomicOutput::reserve_named(p, "--plot"))
        .transpose()?;
    let rrd = args.recording.reserve()?;
    let mcap = args.recording.reserve_mcap()?;
    let result = design(&base, &spec).map_err(design_error)?;
    let [out, csv, front] = outputs;
    if args.recording.wanted() || mcap.is_some() {
        let best = design_vehicle(&base, &result.best.variables, spec.pair)
            .map_err(|e| anyhow!("the best design's vehicle: {}", e.message(flag_of_keyword)))?;
        let run = |vehicle: crate::model::vehicle::Vehicle| -> Result<_> {
            let simulator = crate::simulator::Simulator::new(vehicle)?;
            Ok(spec.standard.run_with(&simulator, &spec.options)?)
        };
        let (with, without) = (run(best)?, run(base.without_fins())?);
        if args.recording.wanted() {
            let recording = args.recording.open(rrd, crate::record::file::runs_blueprint(false))?;
            crate::record::file::log_runs(&recording.stream, &with.runs, Some(&without.runs))?;
            recording.finish()?;
        }
        super::recording::save_mcap(mcap, |w| w.write_runs(&with.runs, Some(&without.runs)))?;
    }
    if let Some(plot) = plot {
        crate::report::fins::design_figure(plot.temp_path(), &result).map_err(|e| {
            anyhow!(
                "--plot {}: {}",
                plot.target().display(),
                plot.without_temp_name(&e.to_string())
            )
        })?;
        plot.commit()?;
    }
    if let Some(out) = out {
        let vehicle = design_vehicle(&base, &result.best.variables, spec.pair)
            .map_err(|e| anyhow!("the best design's vehicle: {}", e.message(flag_of_keyword)))?;
        out.write_all(vehicle.to_toml_string().as_bytes())?;
    }
    if let Some(csv) = csv {
        csv.write_all(points_csv(&result, &result.history).as_bytes())?;
    }
    if let Some(front) = front {
        front.write_all(points_csv(&result, &result.front).as_bytes())?;
    }
    if args.json {
        crate::cli::stdout::write_json(&result)?;
    } else {
        crate::out!("{}", summary(&result));
    }
    Ok(())
}

/// The flag of a maneuver field.
fn flag_of_field(field: &str) -> String {
    match field {
        "rudder_deg" => "--rudder".into(),
        f => swept_parameters()
            .iter()
            .find(|s| s.parameter.field == f)
            .map_or_else(|| f.to_string(), |s| flag_of_keyword(s.parameter.keyword)),
    }
}

/// Points as CSV: the variables, then every metric, in the names' order (empty where a run did not reach one).
fn points_csv(design: &Design, points: &[DesignPoint]) -> String {
    let variables: Vec<&str> = design.variables.iter().map(|v| v.name.as_str()).collect();
    let metrics: Vec<&String> = points
        .first()
        .map(|p| p.metrics.keys().filter(|k| !variables.contains(&k.as_str())).collect())
        .unwrap_or_default();
    let mut s = variables.join(",");
    for m in &metrics {
        s.push(',');
        s.push_str(m);
    }
    s.push_str(",feasible\n");
    for p in points {
        let mut cells: Vec<String> = variables.iter().map(|v| p.variables[*v].to_string()).collect();
        cells.extend(metrics.iter().map(|m| {
            p.metrics
                .get(*m)
                .copied()
                .flatten()
                .map_or_else(String::new, |v| v.to_string())
        }));
        cells.push(p.feasible.to_string());
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// The text summary: the best design, its objective beside the bare vehicle's, the runs made.
fn summary(design: &Design) -> String {
    let objective = &design.objective.metric;
    let value = |m: &BTreeMap<String, Option<f64>>, k: &str| {
        m.get(k)
            .copied()
            .flatten()
            .map_or_else(|| "—".to_string(), |v| format!("{v:.6}"))
    };
    let mut s = format!(
        "design over {} ({} {objective}) — {} runs of a budget of {}, seed {}\n",
        design.maneuver,
        match design.objective.goal {
            Goal::Minimize => "minimise",
            Goal::Maximize => "maximise",
        },
        design.runs,
        design.budget,
        design.seed
    );
    s += "  best:";
    for (name, v) in &design.best.variables {
        s += &format!(" {} = {v:.6}", name.replace('_', "-"));
    }
    s += &format!(
        "\n  {objective}: {} (bare vehicle: {})\n",
        value(&design.best.metrics, objective),
        value(&design.bare, objective)
    );
    for c in &design.constraints {
        s += &format!(
            "  {} = {} ({} {})\n",
            c.metric,
            value(&design.best.metrics, &c.metric),
            if c.at_most { "≤" } else { "≥" },
            c.bound
        );
    }
    if let Some(second) = &design.second {
        s += &format!(
            "  Pareto front of {objective} against {}: {} designs\n",
            second.metric,
            design.front.len()
        );
    }
    s
}
