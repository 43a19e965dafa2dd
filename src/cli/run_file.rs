//! `dorsal run FILE.toml`: a maneuver written by the user (`docs/maneuvers.md`): its events, how it ended, the
//! final state, and the CSV and recording of the standard maneuvers.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;

use super::maneuver::{write_csv, OutputArgs};
use crate::engine::program::Maneuver;
use crate::input::{choice_vehicle, maneuver_vehicle};
use crate::maneuvers::mission::MissionReport;
use crate::maneuvers::run_summary::ProgramRun;
use crate::maneuvers::scenario::{parse_maneuver_file, ScenarioGhost};
use crate::maneuvers::{Standard, StandardError};
use crate::model::vehicle::Vehicle;
use crate::record;
use crate::simulator::Simulator;

/// Flags of `dorsal run`.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// The maneuver file (TOML).
    #[arg(value_name = "FILE.toml")]
    pub file: PathBuf,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Runs `dorsal run`.
pub fn run(args: &RunArgs) -> Result<()> {
    let text = crate::input::read_text("the maneuver file", &args.file)?;
    let (maneuver, scenario) = parse_maneuver_file(&text).with_context(|| format!("{}", args.file.display()))?;
    let vehicle = maneuver_vehicle(&maneuver, &args.file).with_context(|| format!("{}", args.file.display()))?;
    // A scenario's ghost vehicle is read and checked too (the lab runs it; no output may replace its file).
    if let Some((_, Some(ScenarioGhost::Vehicle(ghost)))) = &scenario {
        choice_vehicle(ghost, &args.file, "the scenario's ghost.vehicle.preset")
            .with_context(|| format!("{}", args.file.display()))?;
    }
    let standard = Standard::of_maneuver(&maneuver).with_context(|| format!("{}", args.file.display()))?;
    if let Some(standard) = &standard {
        standard.check(&vehicle).map_err(|e| {
            anyhow::anyhow!(
                "{}: maneuver field `standard.{}` {}: {}",
                args.file.display(),
                e.field,
                e.value,
                e.reason
            )
        })?;
    }
    let (csv, rrd, mcap) = args.output.reserve()?;
    let simulator = Simulator::new(vehicle.clone())?;
    let in_file = |e: StandardError| anyhow::Error::new(e).context(format!("{}", args.file.display()));
    let program = ProgramRun::of(&simulator, &maneuver, standard.as_ref()).map_err(in_file)?;
    let run = &program.run;
    let result = run.result();
    if let Some(out) = csv {
        write_csv(out, run)?;
    }
    if args.output.recording.wanted() {
        let recording = args.output.recording.open(rrd, record::blueprint(""))?;
        record::log_run(&recording.stream, "", run.models(), result)?;
        recording.finish()?;
    }
    let label = args.file.file_stem().map_or("run".into(), |s| s.to_string_lossy());
    super::recording::save_mcap(mcap, |w| w.write_run(&label, "", run.models(), result))?;
    if args.output.json {
        crate::cli::stdout::write_json(&program.summary())?;
        return Ok(());
    }
    print_summary(
        &maneuver,
        &vehicle,
        scenario.as_ref().map(|(title, _)| title.as_str()),
        &program,
    )
}

/// The text summary of a file's run: what ran, its events, its end, its mission's legs, its standard maneuver.
fn print_summary(
    maneuver: &Maneuver,
    vehicle: &Vehicle,
    scenario_title: Option<&str>,
    program: &ProgramRun,
) -> Result<()> {
    let (run, result) = (&program.run, program.run.result());
    if let Some(title) = scenario_title {
        crate::outln!("scenario: {title} (its ghost is the lab's: `dorsal view`, Open)");
    }
    crate::outln!("{} — {}, {}-DOF", maneuver.name, vehicle.name, maneuver.dof);
    for e in &result.events {
        let s = &e.state;
        crate::outln!(
            "  t = {:9.4} s  {:<40} heading change {:+8.3}°  yaw rate {:+7.3} deg/s  depth {:.2} m",
            e.time_s,
            e.label,
            (s.attitude_rad.z - result.initial_heading_rad).to_degrees(),
            s.rate_rad_s.z.to_degrees(),
            s.position_m.z
        );
    }
    let last = &result.last().state;
    crate::outln!(
        "  final: heading change {:+.3}°, yaw rate {:+.3} deg/s, speed {:.4} m/s, depth {:.3} m, pitch {:+.2}°",
        (last.attitude_rad.z - result.initial_heading_rad).to_degrees(),
        last.rate_rad_s.z.to_degrees(),
        last.speed_m_s(),
        last.position_m.z,
        last.attitude_rad.y.to_degrees()
    );
    crate::outln!("  {}", result.ending_line());
    if let Some(m) = MissionReport::of(run) {
        print_mission(&m)?;
    }
    if let Some((_, o)) = &program.standard {
        crate::outln!("standard maneuver of the file's [standard] table:");
        crate::out!("{}", o.summary(vehicle));
    }
    Ok(())
}

/// A mission's line and its legs'.
fn print_mission(m: &MissionReport) -> Result<()> {
    crate::outln!(
        "  mission: {} in {:.1} s, {:.1} m over ground, cross-track RMS {:.3} m, energy {:.0} J ({:.1} % against the fin's drag)",
        m.incomplete_reason().map_or("completed".to_string(), |why| format!("not completed ({why})")),
        m.survey_time_s,
        m.distance_m,
        m.cross_track_rms_m,
        m.energy_j,
        100.0 * m.fin_drag_energy_share
    );
    for leg in &m.legs {
        let depth = leg
            .depth_miss_m
            .map_or(String::new(), |d| format!(", depth missed by {d:+.3} m"));
        crate::outln!(
            "    leg {} → {}: {:.1} s, {:.1} m, cross-track RMS {:.3} m, max {:.3} m, final {:+.3} m{depth}",
            leg.from,
            leg.to,
            leg.time_s,
            leg.distance_m,
            leg.cross_track_rms_m,
            leg.cross_track_max_m,
            leg.cross_track_final_m
        );
    }
    Ok(())
}
