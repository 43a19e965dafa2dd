//! `dorsal run FILE.toml`: a maneuver written by the user (`docs/maneuvers.md`): its events, how it ended, the
//! final state, and the CSV and recording of the standard maneuvers.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use serde_json::json;

use super::maneuver::{write_csv, OutputArgs};
use crate::engine::program::Maneuver;
use crate::engine::RunResult;
use crate::input::{choice_vehicle, maneuver_vehicle};
use crate::lab::scenario::{Scenario, ScenarioGhost};
use crate::maneuvers::mission::MissionReport;
use crate::maneuvers::turn_metrics::TurnMetrics;
use crate::maneuvers::{Standard, StandardError, StandardOutcome};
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

/// The `--json` object of a run: the events with the state at each, how it ended, the final state.
pub fn run_json(run: &RunResult) -> serde_json::Value {
    let heading0 = run.initial_heading_rad;
    let state_json = |s: &crate::model::motion::State| {
        json!({
            "x_m": s.position_m.x, "y_m": s.position_m.y, "depth_m": s.position_m.z,
            "heading_change_deg": (s.attitude_rad.z - heading0).to_degrees(),
            "pitch_deg": s.attitude_rad.y.to_degrees(), "roll_deg": s.attitude_rad.x.to_degrees(),
            "speed_m_s": s.speed_m_s(), "yaw_rate_deg_s": s.rate_rad_s.z.to_degrees(),
        })
    };
    let events: Vec<serde_json::Value> = run
        .events
        .iter()
        .map(|e| json!({ "time_s": e.time_s, "step": e.step, "label": e.label, "state": state_json(&e.state) }))
        .collect();
    let m = TurnMetrics::from_run(run);
    json!({
        "name": run.maneuver.name,
        "dof": run.maneuver.dof,
        "ended_by": run.ended_by.key(),
        "end_time_s": run.end_time_s,
        "events": events,
        "final": state_json(&run.last().state),
        "max_depth_deviation_m": m.max_depth_deviation_m,
        "max_pitch_deg": m.max_pitch_deg,
    })
}

/// What a scenario adds to its maneuver: its title and its ghost.
pub type ScenarioParts = (String, Option<ScenarioGhost>);

/// A maneuver file, or a scenario (`assets/scenarios/`: a `[maneuver]` table with a title and a caption), whose
/// maneuver is run and whose title and ghost are returned; a vehicle file is refused, saying what it is.
pub fn parse(text: &str) -> Result<(Maneuver, Option<ScenarioParts>)> {
    let table = text.parse::<toml::Table>().unwrap_or_default();
    if table.contains_key("hull") && table.contains_key("dorsal_fin") {
        anyhow::bail!(
            "a vehicle file, not a maneuver: give it as --vehicle FILE to a maneuver subcommand, or name it in a \
             maneuver file's [vehicle] preset"
        );
    }
    if table.contains_key("maneuver") {
        let scenario = Scenario::from_toml_str(text)?;
        Ok((scenario.maneuver, Some((scenario.title, scenario.ghost))))
    } else {
        Ok((Maneuver::from_toml_str(text)?, None))
    }
}

/// Runs `dorsal run`.
pub fn run(args: &RunArgs) -> Result<()> {
    let text = crate::input::read_text("the maneuver file", &args.file)?;
    let (maneuver, scenario) = parse(&text).with_context(|| format!("{}", args.file.display()))?;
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
    let (csv, rrd) = args.output.reserve()?;
    let simulator = Simulator::new(vehicle.clone())?;
    let in_file = |e: StandardError| anyhow::Error::new(e).context(format!("{}", args.file.display()));
    let outcome: Option<StandardOutcome> = standard
        .as_ref()
        .map(|s| s.run_program(&simulator, &maneuver))
        .transpose()
        .map_err(in_file)?;
    let run = match &outcome {
        Some(o) => o.runs[0].run.clone(),
        None => simulator.run(&maneuver).map_err(|e| in_file(e.into()))?,
    };
    match &outcome {
        Some(o) => super::capture::keep_runs(None, &o.runs),
        None => super::capture::keep_runs(
            None,
            &[crate::maneuvers::LabelledRun {
                label: maneuver.name.clone(),
                run: run.clone(),
            }],
        ),
    }
    let result = run.result();
    if let Some(out) = csv {
        write_csv(out, &run)?;
    }
    if args.output.recording.wanted() {
        let recording = args.output.recording.open(rrd, record::blueprint(""))?;
        record::log_run(&recording.stream, "", run.models(), result)?;
        recording.finish()?;
    }
    if args.output.json {
        let mut json = run_json(result);
        if let (Some(o), Some(standard), serde_json::Value::Object(map)) = (&outcome, &standard, &mut json) {
            map.insert("standard".into(), serde_json::Value::from(standard.key()));
            map.insert("metrics".into(), o.json.clone());
        }
        if let (Some(mission), serde_json::Value::Object(map)) = (MissionReport::of(&run), &mut json) {
            map.insert("mission".into(), serde_json::to_value(mission)?);
        }
        crate::cli::stdout::write_json(&json)?;
    } else {
        if let Some((title, _)) = &scenario {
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
        if let Some(m) = MissionReport::of(&run) {
            crate::outln!(
                "  mission: {} in {:.1} s, {:.1} m over ground, cross-track RMS {:.3} m, energy {:.0} J ({:.1} % against the fin's drag)",
                if m.completed { "completed" } else { "not completed" },
                m.survey_time_s,
                m.distance_m,
                m.cross_track_rms_m,
                m.energy_j,
                100.0 * m.fin_drag_energy_share
            );
            for leg in &m.legs {
                crate::outln!(
                    "    leg {} → {}: {:.1} s, {:.1} m, cross-track RMS {:.3} m, max {:.3} m, final {:+.3} m",
                    leg.from,
                    leg.to,
                    leg.time_s,
                    leg.distance_m,
                    leg.cross_track_rms_m,
                    leg.cross_track_max_m,
                    leg.cross_track_final_m
                );
            }
        }
        if let Some(o) = &outcome {
            crate::outln!("standard maneuver of the file's [standard] table:");
            crate::out!("{}", o.summary);
        }
    }
    Ok(())
}
