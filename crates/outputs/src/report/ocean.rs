//! The report's "Currents and guidance" section (reference `currents-guidance.md`): the three line-of-sight laws on
//! one leg in a cross current (cross-track against time, beside the LOS offset the reference predicts), a turning
//! circle carried by a current, and the lawnmower survey with each fin policy in still water and in a current: runs,
//! one figure and Markdown whose verdicts are computed from the numbers.

use std::fmt::Write as _;
use std::path::Path;

use super::error::{OceanStudyError, Result};
use super::maneuvers::{with_report_fin, FIN_X_M};
use super::plots::{figure, line_panel, Series};
use dorsal_core::engine::current::Current;
use dorsal_core::engine::guidance::{Guidance, Law, Waypoint};
use dorsal_core::engine::program::{Maneuver, VehicleChoice};
use dorsal_core::engine::RunResult;
use dorsal_core::maneuvers::mission::MissionReport;
use dorsal_core::maneuvers::survey::{FinPolicy, SurveyReport, SurveySpec};
use dorsal_core::maneuvers::turn::{TurnReport, TurnSpec};
use dorsal_core::maneuvers::{StandardError, StandardManeuver};
use dorsal_core::model::motion::Dof;
use dorsal_core::model::vehicle::Vehicle;
use dorsal_core::simulator::Simulator;

/// The cross current of the guidance study and the survey: speed (m/s), flowing east (90°), across a leg north.
pub const CROSS_CURRENT_M_S: f64 = 0.3;

/// The current of the turning circle: speed (m/s) toward the east.
pub const TURN_CURRENT_M_S: f64 = 0.2;

/// The current across the survey's lanes (m/s, toward the east).
pub const SURVEY_CURRENT_M_S: f64 = 0.2;

/// Length of the guidance study's one leg (m) and its simulated time (s).
const LEG_M: f64 = 400.0;
const LEG_DURATION_S: f64 = 300.0;

/// The offset below which a compensating law counts as converged (m; the 0.3 m).
pub const CONVERGED_M: f64 = 0.3;

/// The three laws, in the order shown.
pub const LAWS: [Law; 3] = [Law::Los, Law::Ilos, Law::Alos];

/// One law's run on the leg.
#[derive(Debug, Clone)]
pub struct LawRun {
    /// The law.
    pub law: Law,
    /// The run.
    pub run: RunResult,
    /// The mission's metrics.
    pub report: MissionReport,
    /// Cross-track error averaged over the last 30 s (m): where the law settles.
    pub settled_m: f64,
    /// When |cross-track| falls below [`CONVERGED_M`] for good (s), if it does.
    pub converged_s: Option<f64>,
}

/// One survey of the study.
#[derive(Debug, Clone)]
pub struct SurveyRun {
    /// When the fin is erected.
    pub fin: FinPolicy,
    /// Whether it ran in the cross current.
    pub current: bool,
    /// The run.
    pub run: RunResult,
    /// Its metrics.
    pub report: SurveyReport,
}

/// One preset's currents-and-guidance studies.
#[derive(Debug, Clone)]
pub struct OceanStudies {
    /// The preset.
    pub preset: String,
    /// LOS, ILOS and ALOS on the leg in the cross current.
    pub laws: Vec<LawRun>,
    /// The LOS offset the reference predicts, Δ·tan(asin(V_c/U)) at the steady speed through the water U (m).
    pub predicted_los_offset_m: f64,
    /// A 20° turn in still water and in the current: runs and reports.
    pub turns: [(RunResult, TurnReport); 2],
    /// The surveys: each fin policy, in still water and in the current.
    pub surveys: Vec<SurveyRun>,
}

fn eastward(speed_m_s: f64) -> Option<Current> {
    Some(Current::uniform(speed_m_s, 90.0))
}

/// One leg north from the origin, `LEG_M` long, flown by `law` in the cross current.
fn leg(law: Law) -> Maneuver {
    let mut m = Maneuver::new(
        format!("one leg in a cross current ({law:?})"),
        VehicleChoice::default(),
        Dof::Three,
        LEG_DURATION_S,
        5.0,
        Vec::new(),
    );
    m.waypoints = [0.0, LEG_M]
        .map(|x_m| Waypoint {
            x_m,
            y_m: 0.0,
            depth_m: None,
            speed_m_s: None,
        })
        .to_vec();
    m.guidance = Some(Guidance {
        law,
        ..Default::default()
    });
    m.current = eastward(CROSS_CURRENT_M_S);
    m
}

/// Runs a standard maneuver through the catalogue in `current`: its primary run and its metrics.
fn standard_in<S: StandardManeuver>(
    simulator: &Simulator,
    spec: &S,
    current: Option<Current>,
) -> Result<(RunResult, S::Metrics), StandardError> {
    let runs = spec.run_on(simulator, &|m| Maneuver {
        current: current.clone(),
        ..m
    })?;
    let metrics = spec.metrics(&runs);
    Ok((runs[0].run.result().clone(), metrics))
}

fn law_run(simulator: &Simulator, law: Law) -> Result<LawRun, OceanStudyError> {
    let run = simulator.run(&leg(law))?;
    let report = MissionReport::of(&run).expect("a leg is a mission");
    let result = run.result().clone();
    let track = result.track().expect("a leg is a mission");
    let tail: Vec<f64> = result
        .samples
        .iter()
        .zip(&track)
        .filter(|(s, _)| s.time_s >= result.end_time_s - 30.0)
        .map(|(_, p)| p.errors.cross_m)
        .collect();
    let settled_m = tail.iter().sum::<f64>() / tail.len().max(1) as f64;
    let last_out = result
        .samples
        .iter()
        .zip(&track)
        .rposition(|(_, p)| p.errors.cross_m.abs() >= CONVERGED_M);
    let converged_s = match last_out {
        None => Some(0.0),
        Some(i) if i + 1 < result.samples.len() => Some(result.samples[i + 1].time_s),
        Some(_) => None,
    };
    Ok(LawRun {
        law,
        run: result,
        report,
        settled_m,
        converged_s,
    })
}

/// Runs the studies of one preset: the fin, where a survey erects it, at [`FIN_X_M`], not deflected.
pub fn run_ocean_studies(preset: &str) -> Result<OceanStudies, OceanStudyError> {
    let bare = Vehicle::preset(preset)?;
    let finned = with_report_fin(&bare)?;
    let mut folded = finned.clone();
    folded.dorsal_fin.deployed = false;
    let simulator = Simulator::new(bare.clone())?;
    let laws = LAWS
        .iter()
        .map(|&law| law_run(&simulator, law))
        .collect::<Result<Vec<_>, _>>()?;
    let u = simulator.model().steady_speed_m_s();
    let delta = Guidance::default().lookahead_m;
    let predicted_los_offset_m = delta * (CROSS_CURRENT_M_S / u).asin().tan();
    let turn = TurnSpec {
        rudder_deg: 20.0,
        duration_s: 120.0,
        sample_interval_s: 0.2,
        ..Default::default()
    };
    let turns = [
        standard_in(&simulator, &turn, None)?,
        standard_in(&simulator, &turn, eastward(TURN_CURRENT_M_S))?,
    ];
    let mut surveys = Vec::new();
    for current in [false, true] {
        for (fin, vehicle) in [
            (FinPolicy::Never, &bare),
            (FinPolicy::Always, &finned),
            (FinPolicy::Turns, &folded),
        ] {
            let simulator = Simulator::new(vehicle.clone())?;
            let spec = SurveySpec {
                fin,
                ..Default::default()
            };
            let (run, report) = standard_in(
                &simulator,
                &spec,
                current.then(|| eastward(SURVEY_CURRENT_M_S)).flatten(),
            )?;
            surveys.push(SurveyRun {
                fin,
                current,
                run,
                report,
            });
        }
    }
    Ok(OceanStudies {
        preset: preset.to_string(),
        laws,
        predicted_los_offset_m,
        turns,
        surveys,
    })
}

fn law_name(law: Law) -> &'static str {
    match law {
        Law::Los => "LOS",
        Law::Ilos => "ILOS",
        Law::Alos => "ALOS",
    }
}

fn fin_name(fin: FinPolicy) -> &'static str {
    match fin {
        FinPolicy::Never => "never",
        FinPolicy::Always => "always",
        FinPolicy::Turns => "turns",
    }
}

fn track(run: &RunResult) -> Vec<(f64, f64)> {
    // Plan view with north up and east to the right: (east, north).
    run.samples
        .iter()
        .map(|s| (s.state.position_m.y, s.state.position_m.x))
        .collect()
}

/// The figure (`currents_guidance.png`): per preset (columns), the cross-track error of each law against time with
/// the LOS prediction (top), the turning circle in still water and carried by the current (middle), and the
/// survey's track with the fin never and in the turns, in the current (bottom).
pub fn figure_ocean(path: &Path, all: &[&OceanStudies]) -> Result<()> {
    let n = all.len();
    figure(path, 3, n, &|panels| {
        let mut layouts = Vec::new();
        for (col, st) in all.iter().enumerate() {
            let mut series: Vec<Series> = st
                .laws
                .iter()
                .map(|l| {
                    let track = l.run.track().unwrap_or_default();
                    Series {
                        name: law_name(l.law).to_string(),
                        points: l
                            .run
                            .samples
                            .iter()
                            .zip(&track)
                            .map(|(s, p)| (s.time_s, p.errors.cross_m))
                            .collect(),
                    }
                })
                .collect();
            series.push(Series {
                name: "LOS predicted, Δ·tan(asin(Vc/U))".into(),
                points: vec![
                    (0.0, st.predicted_los_offset_m),
                    (LEG_DURATION_S, st.predicted_los_offset_m),
                ],
            });
            layouts.push(line_panel(
                &panels[col],
                &format!("{} — one leg, {CROSS_CURRENT_M_S} m/s cross current", st.preset),
                "time (s)",
                "cross-track error (m, east +)",
                &series,
                false,
            )?);
            let turns: Vec<Series> = st
                .turns
                .iter()
                .zip(["still water", "in the current"])
                .map(|((run, _), name)| Series {
                    name: name.into(),
                    points: track(run),
                })
                .collect();
            layouts.push(line_panel(
                &panels[n + col],
                &format!("20° turn, {TURN_CURRENT_M_S} m/s current toward east"),
                "east (m)",
                "north (m)",
                &turns,
                true,
            )?);
            let surveys: Vec<Series> = st
                .surveys
                .iter()
                .filter(|s| s.current && s.fin != FinPolicy::Always)
                .map(|s| Series {
                    name: format!("fin {}", fin_name(s.fin)),
                    points: track(&s.run),
                })
                .collect();
            layouts.push(line_panel(
                &panels[2 * n + col],
                &format!("survey, {SURVEY_CURRENT_M_S} m/s current across the lanes"),
                "east (m)",
                "north (m)",
                &surveys,
                true,
            )?);
        }
        Ok(layouts)
    })
}

fn pct(with: f64, without: f64) -> f64 {
    100.0 * (with / without - 1.0)
}

fn opt(v: Option<f64>, decimals: usize) -> String {
    v.map_or("—".into(), |v| format!("{v:.decimals$}"))
}

/// The verdict on a fin policy against the fin folded throughout, from the survey time and energy changes.
fn fin_verdict(time_pct: f64, energy_pct: f64) -> &'static str {
    let pays = |p: f64| p < -0.5;
    let costs = |p: f64| p > 0.5;
    match (pays(time_pct) || pays(energy_pct), costs(time_pct) || costs(energy_pct)) {
        (true, false) => "pays",
        (false, true) => "costs",
        (true, true) => "trades time against energy",
        (false, false) => "changes neither by more than 0.5 %",
    }
}

/// The Markdown of the section.
pub fn markdown(all: &[&OceanStudies]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "## Currents and guidance\n");
    let _ = writeln!(
        s,
        "Regenerated with the report (definitions: `currents-guidance.md` of the reference; the mission format in [docs/maneuvers.md](../maneuvers.md)). All runs 3-DOF; currents uniform and steady, flowing toward the east (90°).\n"
    );
    let _ = writeln!(s, "![currents and guidance](currents_guidance.png)\n");
    los_laws(&mut s, all);
    turn_in_current(&mut s, all);
    survey_table(&mut s, all);
    let largest = survey_verdicts(&mut s, all);
    let tightest = all
        .iter()
        .flat_map(|st| st.turns.iter().filter_map(|(_, r)| r.metrics.tactical_diameter_m))
        .fold(f64::INFINITY, f64::min);
    let _ = writeln!(
        s,
        "\nNo policy changes the survey time or energy by more than {largest:.1} %. The lane turns are set by the guidance (the look-ahead and the 20 m spacing), wider than the vehicle's own tightest turn (a {tightest:.1} m tactical diameter at 20° of rudder), so a fin that tightens the turn has little to give on this survey."
    );
    s
}

/// The LOS, ILOS and ALOS laws on one leg in a cross current: their table and what each does.
fn los_laws(s: &mut String, all: &[&OceanStudies]) {
    let _ = writeln!(
        s,
        "### LOS, ILOS and ALOS on one leg in a cross current\n\nOne {LEG_M} m leg north in a {CROSS_CURRENT_M_S} m/s current toward the east, each law with its default gains (look-ahead Δ = {} m). Settled: the cross-track error averaged over the last 30 s; converged: when |y_e| falls below {CONVERGED_M} m for good.\n",
        Guidance::default().lookahead_m
    );
    let _ = writeln!(
        s,
        "| model | law | settled cross-track (m) | converged (s) | cross-track RMS (m) |\n|---|---|---|---|---|"
    );
    for st in all {
        for l in &st.laws {
            let _ = writeln!(
                s,
                "| {} | {} | {:+.3} | {} | {:.3} |",
                st.preset,
                law_name(l.law),
                l.settled_m,
                opt(l.converged_s, 1),
                l.report.cross_track_rms_m
            );
        }
    }
    s.push('\n');
    for st in all {
        let los = &st.laws[0];
        let error_pct = 100.0 * (los.settled_m / st.predicted_los_offset_m - 1.0);
        let compensating: Vec<String> = st.laws[1..]
            .iter()
            .map(|l| match l.converged_s {
                Some(t) => format!("{} within {CONVERGED_M} m after {t:.0} s", law_name(l.law)),
                None => format!(
                    "{} not within {CONVERGED_M} m in {LEG_DURATION_S:.0} s",
                    law_name(l.law)
                ),
            })
            .collect();
        let _ = writeln!(
            s,
            "- **{}**: LOS settles {:.2} m downstream of the path, {:+.1} % from the predicted Δ·tan(asin(V_c/U)) = {:.2} m: it has no integral action, so it holds exactly the offset whose look-ahead angle gives the crab the current needs. {}.",
            st.preset,
            los.settled_m,
            error_pct,
            st.predicted_los_offset_m,
            compensating.join("; ")
        );
    }
}

/// A turning circle in still water and in a current: the table and the circle's drift.
fn turn_in_current(s: &mut String, all: &[&OceanStudies]) {
    let _ = writeln!(
        s,
        "\n### A turning circle in a current\n\nA 20° turn for 120 s in still water and in a {TURN_CURRENT_M_S} m/s current. Relative to the water the circle is the same; over ground it drifts with the current.\n"
    );
    let _ = writeln!(s, "| model | water | radius (m) | circle drift north, east (m/s) | tactical diameter (m) |\n|---|---|---|---|---|");
    for st in all {
        for ((_, r), name) in st.turns.iter().zip(["still", "current"]) {
            let drift = r
                .metrics
                .circle_drift_m_s
                .map_or("—".into(), |[n, e]| format!("{n:+.3}, {e:+.3}"));
            let _ = writeln!(
                s,
                "| {} | {name} | {} | {drift} | {} |",
                st.preset,
                opt(r.metrics.radius_m, 3),
                opt(r.metrics.tactical_diameter_m, 2)
            );
        }
    }
    s.push('\n');
    for st in all {
        let [(_, still), (_, moving)] = &st.turns;
        if let (Some(a), Some(b), Some([n, e])) = (
            still.metrics.radius_m,
            moving.metrics.radius_m,
            moving.metrics.circle_drift_m_s,
        ) {
            let _ = writeln!(
                s,
                "- **{}**: the radius relative to the water is {:.3} m against {:.3} m in still water ({:+.2} %); the circle's centre drifts at {:.3} m/s toward {:.0}°, the current's {TURN_CURRENT_M_S} m/s toward 90°.",
                st.preset,
                b,
                a,
                pct(b, a),
                n.hypot(e),
                e.atan2(n).to_degrees().rem_euclid(360.0)
            );
        }
    }
}

/// The fin policies on a survey: the table of each run.
fn survey_table(s: &mut String, all: &[&OceanStudies]) {
    let _ = writeln!(
        s,
        "\n### The fin on a survey\n\nA lawnmower of 4 lanes of 100 m, 20 m apart, flown by ALOS, in still water and in a {SURVEY_CURRENT_M_S} m/s current across the lanes. The fin (x = {FIN_X_M} m, not deflected) never erected, always erected, or erected in each turn and folded once on the new lane (`dorsal survey --fin turns`). Energy: the propulsive work ∫X_prop·u_r dt; overshoot: the largest excursion past a new lane's line.\n"
    );
    let _ = writeln!(s, "| model | current | fin | survey time (s) | energy (J) | fin drag share (%) | max overshoot (m) | cross-track RMS (m) |\n|---|---|---|---|---|---|---|---|");
    for st in all {
        for r in &st.surveys {
            let m = &r.report.mission;
            let _ = writeln!(
                s,
                "| {} | {} | {} | {:.1} | {:.0} | {:.2} | {} | {:.3} |",
                st.preset,
                if r.current { "0.2 m/s" } else { "none" },
                fin_name(r.fin),
                m.survey_time_s,
                m.energy_j,
                100.0 * m.fin_drag_energy_share,
                opt(r.report.max_lane_overshoot_m, 3),
                m.cross_track_rms_m
            );
        }
    }
    s.push('\n');
}

/// What each fin policy does against the fin folded throughout; returns the largest change of the survey time
/// or energy (%).
fn survey_verdicts(s: &mut String, all: &[&OceanStudies]) -> f64 {
    // The largest change any fin policy makes to the survey time or energy (%).
    let mut largest = 0.0_f64;
    for st in all {
        for current in [false, true] {
            let of = |fin: FinPolicy| {
                st.surveys
                    .iter()
                    .find(|r| r.current == current && r.fin == fin)
                    .map(|r| &r.report)
                    .expect("every policy ran")
            };
            let never = of(FinPolicy::Never);
            let verdicts: Vec<String> = [FinPolicy::Always, FinPolicy::Turns]
                .iter()
                .map(|&fin| {
                    let r = of(fin);
                    let time = pct(r.mission.survey_time_s, never.mission.survey_time_s);
                    let energy = pct(r.mission.energy_j, never.mission.energy_j);
                    largest = largest.max(time.abs()).max(energy.abs());
                    let overshoot = match (r.max_lane_overshoot_m, never.max_lane_overshoot_m) {
                        (Some(a), Some(b)) if b > 0.0 => format!(", overshoot {:+.1} %", pct(a, b)),
                        _ => String::new(),
                    };
                    format!(
                        "fin {} {} (time {time:+.2} %, energy {energy:+.2} %{overshoot})",
                        fin_name(fin),
                        fin_verdict(time, energy)
                    )
                })
                .collect();
            let _ = writeln!(
                s,
                "- **{}**, {}: against the fin folded throughout, {}.",
                st.preset,
                if current { "in the current" } else { "in still water" },
                verdicts.join("; ")
            );
        }
    }
    largest
}
