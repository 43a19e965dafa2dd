//! The `dorsal` command line: subcommands, flags and JSON keys are a contract that outside scripts rely on.

pub mod args;
pub mod coeffs;
pub mod design;
pub mod fmu;
pub mod identify;
pub mod maneuver;
pub mod recording;
pub mod report;
pub mod run_file;
#[cfg(feature = "viewer")]
pub mod screenshot;
pub mod sensitivity;
pub mod stability;
pub mod stdout;
pub mod sweep;
pub mod tank;
pub mod trial;
pub mod uncertainty;
#[cfg(feature = "viewer")]
pub mod view;

use clap::{Parser, Subcommand};

/// dorsal: the REMUS 100 AUV with a retractable, rotatable dorsal fin (Trakht 2019 / Prestero 2001).
#[derive(Debug, Parser)]
#[command(name = "dorsal", version, about, long_about = None)]
pub struct Cli {
    /// What to do; with none, the viewer opens where there is a display, else a headless 10° turning circle is run
    /// and summarised.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print every derived hydrodynamic coefficient with units, beside Prestero's published value.
    Coeffs(coeffs::CoeffsArgs),
    /// Run a maneuver file (TOML: initial state, timed and event-triggered commands; docs/maneuvers.md).
    Run(run_file::RunArgs),
    /// Trim the straight run and report its linear stability: eigenvalues and modes, criteria, neutral point,
    /// Nomoto K and T, the linear derivatives; ranges of fin x, area, angle and speed give one row per point.
    Stability(stability::StabilityArgs),
    /// A captive-model test in the virtual towing tank (static drift, rudder, fin, pitch and stern planes, the
    /// rotating arm, the PMM's pure sway, yaw, heave and pitch): the derivatives it measures beside the model's.
    Tank(tank::TankArgs),
    /// Design a free-running trial that excites the dynamics (the 3-2-1-1 multistep, a PRBS, a zig-zag) and print
    /// it as a maneuver file.
    Trial(trial::TrialArgs),
    /// Identify Nomoto's K and T or the linear model's A and B from a trial's record (equation error refined by
    /// output error, bootstrap intervals, correlation), scored on a second trial.
    Identify(identify::IdentifyArgs),
    /// The elasticity of a turn's, zig-zag's or stability's outputs to every input and derived coefficient.
    Sensitivity(sensitivity::SensitivityArgs),
    /// Monte Carlo over the vehicle's input distributions: the bands of the outputs and of the fin's gain.
    Uncertainty(uncertainty::UncertaintyArgs),
    /// Run turning circles over a product of rudder angle and dorsal-fin angle, x and area, in parallel.
    Sweep(Box<sweep::SweepArgs>),
    /// Design a fin: the fin variables within bounds that minimise or maximise a maneuver's metric under bounds on
    /// others (Nelder–Mead from a space-filling start, in parallel), and a Pareto front against a second objective.
    Design(Box<design::DesignArgs>),
    /// Regenerate the thesis's studies for both models as PNG plots and a Markdown report.
    Report(report::ReportArgs),
    /// Export the vehicle as an FMI 3.0 co-simulation FMU (its inputs the rudder, stern planes, propeller and fin;
    /// its outputs the CSV's columns), for FMPy, OpenModelica or the Open Simulation Platform (docs/fmu.md).
    Fmu(fmu::FmuArgs),
    /// Open the interactive 3D viewer (the default with a display).
    #[cfg(feature = "viewer")]
    View(view::ViewArgs),
    /// Render one frame of the 3D scene offscreen to a PNG (no window needed).
    #[cfg(feature = "viewer")]
    Screenshot(screenshot::ScreenshotArgs),
}

/// The main job: the viewer where there is a display (and the viewer is built), else a 10° turning circle of the
/// default vehicle, summarised.
fn default_job() -> anyhow::Result<()> {
    #[cfg(feature = "viewer")]
    if crate::viewer::platform::display_available() {
        use crate::model::vehicle::{Vehicle, DEFAULT_PRESET};
        let vehicle = Vehicle::default_remus();
        let settings = crate::ui::settings::ViewerSettings::from_vehicle(&vehicle, 10.0);
        let lab = crate::viewer::lab::Lab::new(vehicle, DEFAULT_PRESET.to_string(), settings)?;
        return crate::viewer::run(lab, (1600, 900), None);
    }
    let simulator = crate::simulator::Simulator::new(crate::model::vehicle::Vehicle::default_remus())?;
    let spec = crate::maneuvers::turn::TurnSpec::default();
    let run = simulator.run(&spec.maneuver(crate::engine::program::VehicleChoice::default()))?;
    crate::out!(
        "{}",
        crate::maneuvers::turn::summary(simulator.vehicle(), &run, spec.rudder_deg)
    );
    crate::outln!(
        "\n(no display or no viewer in this build: `dorsal --help` lists the maneuvers, coeffs, sweep, report and screenshot)"
    );
    Ok(())
}

/// A message with its control characters (ESC, CR, NUL, … from a file's labels or a flag's value) escaped, so that
/// it prints as written and cannot move the cursor or recolour the terminal; line breaks stay.
pub fn printable(message: &str) -> String {
    message
        .chars()
        .map(|c| match c {
            '\n' => "\n".to_string(),
            c if c.is_control() => c.escape_default().to_string(),
            c => c.to_string(),
        })
        .collect()
}

/// The command line: the subcommands above with one per maneuver of the catalogue after `coeffs`
/// ([`maneuver::commands`]).
pub fn command() -> clap::Command {
    use clap::CommandFactory;
    let derived = Cli::command();
    let names: Vec<String> = derived.get_subcommands().map(|c| c.get_name().to_string()).collect();
    let maneuvers = maneuver::commands();
    let after = maneuvers.len();
    let mut command = maneuvers
        .into_iter()
        .enumerate()
        .fold(derived, |command, (i, m)| command.subcommand(m.display_order(1 + i)));
    for (i, name) in names.iter().enumerate() {
        let order = if i == 0 { 0 } else { after + i };
        command = command.mut_subcommand(name, |s| s.display_order(order));
    }
    command
}

/// Prints a parse error or `--help`/`--version` and gives the exit code (0 for those, 2 for an error).
fn parse_exit(e: clap::Error) -> std::process::ExitCode {
    // `--help` and `--version` print to standard output: a failed write is an error too.
    if let Err(io) = e.print() {
        eprintln!("error: standard output: cannot write: {io}");
        return std::process::ExitCode::from(2);
    }
    std::process::ExitCode::from(if e.use_stderr() { 2 } else { 0 })
}

/// Runs the command line; returns the process exit code (0, or 2 on any error, with the message on stderr).
pub fn main() -> std::process::ExitCode {
    use clap::FromArgMatches;
    crate::interrupt::enable();
    let matches = match command().try_get_matches() {
        Ok(matches) => matches,
        Err(e) => return parse_exit(e),
    };
    let done = match matches.subcommand() {
        Some((key, sub)) if crate::maneuvers::Standard::KEYS.contains(&key) => maneuver::run(key, sub),
        _ => match Cli::from_arg_matches(&matches) {
            Ok(cli) => dispatch(cli),
            Err(e) => return parse_exit(e),
        },
    };
    match done {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", printable(&format!("{e:#}")));
            std::process::ExitCode::from(2)
        }
    }
}

/// Runs a parsed command line.
pub fn dispatch(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Some(Command::Coeffs(a)) => coeffs::run(&a),
        Some(Command::Run(a)) => run_file::run(&a),
        Some(Command::Sweep(a)) => sweep::run(&a),
        Some(Command::Design(a)) => design::run(&a),
        Some(Command::Stability(a)) => stability::run(&a),
        Some(Command::Tank(a)) => tank::run(&a),
        Some(Command::Trial(a)) => trial::run(&a),
        Some(Command::Identify(a)) => identify::run(&a),
        Some(Command::Sensitivity(a)) => sensitivity::run(&a),
        Some(Command::Uncertainty(a)) => uncertainty::run(&a),
        Some(Command::Report(a)) => report::run(&a),
        Some(Command::Fmu(a)) => fmu::run(&a),
        #[cfg(feature = "viewer")]
        Some(Command::Screenshot(a)) => screenshot::run(&a),
        #[cfg(feature = "viewer")]
        Some(Command::View(a)) => view::run(&a),
        None => default_job(),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_command_line_is_well_formed_with_every_maneuver_after_coeffs() {
        // clap's own checks of every subcommand and flag (the deferred maneuver flags built too).
        let command = super::command();
        command.clone().debug_assert();
        let mut listed: Vec<(usize, String)> = command
            .get_subcommands()
            .map(|s| (s.get_display_order(), s.get_name().to_string()))
            .collect();
        listed.sort();
        let names: Vec<&str> = listed.iter().map(|(_, n)| n.as_str()).collect();
        let keys = crate::maneuvers::Standard::KEYS;
        assert_eq!(names[0], "coeffs");
        assert_eq!(&names[1..=keys.len()], keys);
        assert_eq!(names[keys.len() + 1], "run");
    }
}
