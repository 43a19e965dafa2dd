//! Surveys (reference `currents-guidance.md` §4): the lawnmower's waypoints, a survey completed lane by lane at
//! narrow and wide spacings, in still water and in a cross current, the fin's cost and gain on it, and bad surveys
//! refused by their flag.

mod common;

use common::{dorsal, stderr};
use dorsal::maneuvers::survey::{SurveyReport, SurveySpec};
use dorsal::prelude::*;

#[test]
fn the_lawnmowers_lanes_alternate_and_step_to_starboard() {
    let spec = SurveySpec {
        lanes: 3,
        spacing_m: 10.0,
        length_m: 50.0,
        heading_deg: 90.0,
        ..Default::default()
    };
    let w: Vec<(f64, f64)> = spec.waypoints().iter().map(|w| (w.x_m, w.y_m)).collect();
    // Toward the east first; starboard of east is south (−x).
    let expected = [
        (0.0, 0.0),
        (0.0, 50.0),
        (-10.0, 50.0),
        (-10.0, 0.0),
        (-20.0, 0.0),
        (-20.0, 50.0),
    ];
    for (got, want) in w.iter().zip(expected) {
        assert!((got.0 - want.0).abs() < 1e-9 && (got.1 - want.1).abs() < 1e-9, "{w:?}");
    }
}

#[test]
fn a_survey_is_completed_lane_by_lane_at_narrow_and_wide_spacings_and_in_a_cross_current() {
    let simulator = Simulator::new(Vehicle::default_remus()).unwrap();
    let run = |spacing_m: f64, current: Option<Current>| {
        let spec = SurveySpec {
            spacing_m,
            ..Default::default()
        };
        let mut m = spec.maneuver(VehicleChoice::default());
        m.current = current;
        let run = simulator.run(&m).unwrap();
        SurveyReport::of(&run)
    };
    let (narrow, wide) = (run(8.0, None), run(40.0, None));
    for r in [&narrow, &wide] {
        assert!(r.mission.completed, "{r:?}");
        assert_eq!(r.mission.legs.len(), 7, "4 lanes and the 3 turns between");
        assert_eq!(r.lane_overshoot_m.len(), 3);
    }
    // A narrow spacing (a few tactical diameters) turns harder than the vehicle can: it overshoots farther.
    assert!(narrow.max_lane_overshoot_m.unwrap() > wide.max_lane_overshoot_m.unwrap());
    assert!(wide.mission.survey_time_s > narrow.mission.survey_time_s);
    // ALOS holds the lanes in a cross current too: the lanes' cross-track error stays small.
    let drifting = run(20.0, Some(Current::uniform(0.2, 90.0)));
    assert!(drifting.mission.completed);
    for lane in drifting.mission.legs.iter().step_by(2) {
        assert!(lane.cross_track_final_m.abs() < 0.5, "{lane:?}");
    }
}

#[test]
fn the_fin_costs_drag_energy_on_a_survey_and_the_cli_compares_the_policies() {
    let o = dorsal(&["survey", "--compare", "--json", "--sample-rate", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let share = |k: &str| v[k]["fin_drag_energy_share"].as_f64().unwrap();
    assert!(share("with_fin") > 0.0 && share("without_fin") == 0.0, "{v}");
    assert!(v["with_fin"]["completed"].as_bool().unwrap());
    let print = dorsal(&["survey", "--lanes", "2", "--print-maneuver"]);
    let text = String::from_utf8_lossy(&print.stdout);
    assert!(
        text.contains("[[waypoint]]") && text.contains("maneuver = \"survey\""),
        "{text}"
    );
    for (args, flag) in [
        (vec!["survey", "--lanes", "1"], "--lanes"),
        (vec!["survey", "--spacing", "3"], "--spacing"),
        (vec!["survey", "--length", "-5"], "--length"),
        (vec!["survey", "--fin", "never", "--dorsal-x", "0.1"], "--fin"),
        (vec!["survey", "--guidance", "pursuit"], "--guidance"),
        // Every planform flag erects the fin, and the message names the one given.
        (vec!["survey", "--dorsal-sweep", "10"], "--dorsal-sweep erects the fin"),
        (
            vec!["survey", "--dorsal-tip-chord", "0.02"],
            "--dorsal-tip-chord erects the fin",
        ),
    ] {
        let o = dorsal(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(flag), "{args:?}: {}", stderr(&o));
    }
    let sweep = csv_rows(&dorsal(&[
        "sweep",
        "--maneuver",
        "survey",
        "--rudder",
        "0",
        "--spacing",
        "10,30",
        "--sample-rate",
        "1",
    ]));
    assert_eq!(sweep.len(), 3, "{sweep:?}");
    assert!(
        sweep[0].contains(&"survey_time_s".to_string())
            && sweep[0].ends_with(&["spacing_m".to_string(), "length_m".to_string()])
    );
}

/// The rows of a CSV on standard output.
fn csv_rows(o: &std::process::Output) -> Vec<Vec<String>> {
    assert!(o.status.success(), "{}", stderr(o));
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn the_fin_in_the_turns_is_erected_as_each_turn_starts_and_folded_on_the_new_lane() {
    let o = dorsal(&["survey", "--fin", "turns", "--json", "--sample-rate", "5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let turns: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let share = |args: &[&str]| {
        let o = dorsal(args);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v["fin_drag_energy_share"].as_f64().unwrap()
    };
    let (never, always) = (
        share(&["survey", "--fin", "never", "--json", "--sample-rate", "5"]),
        share(&["survey", "--fin", "always", "--json", "--sample-rate", "5"]),
    );
    let in_turns = turns["fin_drag_energy_share"].as_f64().unwrap();
    assert!(
        never == 0.0 && 0.0 < in_turns && in_turns < 0.5 * always,
        "{never} {in_turns} {always}"
    );
    assert!(turns["completed"].as_bool().unwrap());
    // The events: each of the three turns erects the fin at its start, and it folds once on the next lane.
    let simulator = Simulator::new({
        let mut v = Vehicle::default_remus();
        v.dorsal_fin.deployed = false;
        v
    })
    .unwrap();
    let spec = SurveySpec {
        fin: dorsal::maneuvers::survey::FinPolicy::Turns,
        ..Default::default()
    };
    let run = simulator.run(&spec.maneuver(VehicleChoice::default())).unwrap();
    let labels: Vec<&str> = run.events().iter().map(|e| e.label.as_str()).collect();
    assert_eq!(labels.iter().filter(|l| l.contains("erect")).count(), 3, "{labels:?}");
    assert_eq!(labels.iter().filter(|l| l.contains("fold")).count(), 3, "{labels:?}");
    for e in run.events().iter().filter(|e| e.label.contains("fold")) {
        let sample = run.sample_at(e.time_s + 1e-6);
        assert!(sample.fin_fraction > 0.0, "folding starts from erected");
        let p = e.state.position_m;
        // On a lane: within 1 m of one of the lanes' lines, y = 0, 20, 40, 60 m.
        let lane_y = (p.y / 20.0).round() * 20.0;
        assert!((p.y - lane_y).abs() < 1.0 + 1e-6, "folded at {p}");
    }
}

#[test]
fn a_survey_sweep_runs_each_spacing_in_each_current_and_says_which() {
    let o = dorsal(&[
        "sweep",
        "--maneuver",
        "survey",
        "--rudder",
        "0",
        "--spacing",
        "10,20",
        "--current",
        "0,0.2@90",
        "--sample-rate",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows = csv_rows(&o);
    let header = &rows[0];
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{name} in {header:?}"))
    };
    assert_eq!(
        &header[header.len() - 2..],
        ["current_speed_m_s", "current_direction_deg"]
    );
    assert_eq!(rows.len(), 5, "2 spacings × 2 currents");
    let cell = |r: usize, name: &str| rows[r][col(name)].parse::<f64>().unwrap();
    // Spacing varies fastest, then the current.
    assert_eq!(
        [cell(1, "spacing_m"), cell(2, "spacing_m"), cell(3, "spacing_m")],
        [10.0, 20.0, 10.0]
    );
    assert_eq!([cell(1, "current_speed_m_s"), cell(3, "current_speed_m_s")], [0.0, 0.2]);
    // The still-water rows are the plain sweep's; the current changes the survey.
    let plain = dorsal(&[
        "sweep",
        "--maneuver",
        "survey",
        "--rudder",
        "0",
        "--spacing",
        "10,20",
        "--sample-rate",
        "2",
    ]);
    let plain = csv_rows(&plain);
    for r in 1..=2 {
        assert_eq!(rows[r][..plain[r].len()], plain[r][..], "row {r}");
    }
    assert!(
        cell(3, "max_lane_overshoot_m") > 5.0 * cell(1, "max_lane_overshoot_m"),
        "{rows:?}"
    );
    // Bad currents name the flag.
    for bad in ["0.2", "9@90", "0.2@x"] {
        let o = dorsal(&["sweep", "--maneuver", "survey", "--rudder", "0", "--current", bad]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(stderr(&o).contains("--current"), "{bad}: {}", stderr(&o));
    }
}

/// The survey's `--json` at `rate` Hz with `extra` flags.
fn survey_json(rate: &str, extra: &[&str]) -> serde_json::Value {
    let o = dorsal(&[&["survey", "--sample-rate", rate, "--json"], extra].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn mission_and_survey_metrics_do_not_depend_on_the_sample_rate_and_list_every_leg() {
    // The metrics are of the dense output between the located leg switches: the same at 0.01 Hz (one sample per
    // 100 s) as at 1000 Hz, to rounding (issue 32: 1 leg, 158.8 m and 43 m RMS at 0.01 Hz before).
    let keys = [
        "distance_m",
        "cross_track_rms_m",
        "energy_j",
        "survey_time_s",
        "max_lane_overshoot_m",
    ];
    for extra in [
        &[][..],
        &["--spacing", "5.0001"][..],
        &["--current", "0.3@90", "--guidance", "ilos", "--dof", "6"][..],
    ] {
        let reference = survey_json("1000", extra);
        for rate in ["0.01", "0.5", "50"] {
            let other = survey_json(rate, extra);
            for key in keys {
                let (a, b) = (reference[key].as_f64().unwrap(), other[key].as_f64().unwrap());
                assert!(
                    (a - b).abs() <= 1e-9 * a.abs().max(1.0),
                    "{extra:?} {key} at {rate} Hz: {b} vs {a}"
                );
            }
            let (a, b) = (reference["legs"].as_array().unwrap(), other["legs"].as_array().unwrap());
            assert_eq!(a.len(), b.len(), "{extra:?} at {rate} Hz");
            for (la, lb) in a.iter().zip(b) {
                for key in ["time_s", "distance_m", "cross_track_rms_m", "cross_track_max_m"] {
                    let (x, y) = (la[key].as_f64().unwrap(), lb[key].as_f64().unwrap());
                    assert!(
                        (x - y).abs() <= 1e-9 * x.abs().max(1.0),
                        "{extra:?} leg {la} at {rate} Hz"
                    );
                }
            }
        }
    }
    // Every leg flown, in order, a leg accepted the instant it starts with no time and no distance (5 of 7 before).
    let close = survey_json("50", &["--spacing", "5.0001"]);
    let legs = close["legs"].as_array().unwrap();
    let froms: Vec<u64> = legs.iter().map(|l| l["from"].as_u64().unwrap()).collect();
    assert_eq!(froms, (0..7).collect::<Vec<u64>>());
    assert!(legs
        .iter()
        .any(|l| l["time_s"].as_f64().unwrap() == 0.0 && l["distance_m"].as_f64().unwrap() == 0.0));
    let total: f64 = legs.iter().map(|l| l["time_s"].as_f64().unwrap()).sum();
    assert!((total - close["survey_time_s"].as_f64().unwrap()).abs() < 1e-9);
    // In a 1 m/s current, 13 lanes' 13 legs (7 of 13 before).
    let drifted = survey_json(
        "50",
        &["--lanes", "7", "--spacing", "6", "--length", "60", "--current", "1@90"],
    );
    assert_eq!(drifted["legs"].as_array().unwrap().len(), 13, "{drifted}");
    // A 3-DOF mission has no depth metric at all (not a null).
    assert!(legs.iter().all(|l| l.get("depth_error_rms_m").is_none()));
}

#[test]
fn the_los_against_alos_scenario_reports_the_same_cross_track_at_any_sample_rate() {
    let (_, text) = dorsal::maneuvers::scenario::SHIPPED
        .iter()
        .find(|(name, _)| *name == "los-vs-alos-in-a-cross-current.toml")
        .unwrap();
    let scenario = dorsal::maneuvers::scenario::Scenario::from_toml_str(text).unwrap();
    let simulator = Simulator::new(Vehicle::default_remus()).unwrap();
    let report = |rate: f64| {
        let maneuver = Maneuver {
            sample_rate_hz: rate,
            ..scenario.maneuver.clone()
        };
        dorsal::maneuvers::mission::MissionReport::of(&simulator.run(&maneuver).unwrap()).unwrap()
    };
    let reference = report(1000.0);
    for rate in [0.05, 20.0] {
        let other = report(rate);
        assert_eq!(other.legs.len(), reference.legs.len());
        for (a, b) in reference.legs.iter().zip(&other.legs) {
            assert!(
                (a.cross_track_max_m - b.cross_track_max_m).abs() < 1e-9,
                "{rate} Hz: {b:?} vs {a:?}"
            );
        }
    }
}

#[test]
fn a_survey_too_long_for_a_run_is_refused_before_the_work_naming_what_makes_it_long() {
    // 50 lanes of 5 km: 167,320 s at 1.5 m/s where a run lasts at most 7200 s (it ran and reported "NOT completed"
    // before, issue 32).
    let o = dorsal(&["survey", "--lanes", "50", "--length", "5000", "--json"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("--lanes + --length + --spacing 250980 m") && err.contains("7200 s"),
        "{err}"
    );
    assert!(o.stdout.is_empty());
    // Its sample bound names the survey's time and what sets it, not `--length` alone.
    let o = dorsal(&["survey", "--lanes", "20", "--length", "500", "--sample-rate", "1000"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("the survey's time (from --lanes, --length and --spacing) × --sample-rate"));
    // A sweep over a length that makes it too long says so by the flags too.
    let o = dorsal(&[
        "sweep",
        "--maneuver",
        "survey",
        "--rudder",
        "0",
        "--length",
        "100,5000",
        "--count",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--lanes + --length + --spacing"), "{}", stderr(&o));
}

#[test]
fn the_surveys_text_lists_its_leg_switches_as_its_events() {
    // "events (survey):" had nothing under it (issue 32): the leg switches are its events, at the located times.
    let o = dorsal(&["survey"]);
    let text = String::from_utf8(o.stdout).unwrap();
    let report = survey_json("50", &[]);
    let legs = report["legs"].as_array().unwrap();
    let switches: Vec<&str> = text.lines().filter(|l| l.contains(" ends, leg ")).collect();
    assert_eq!(switches.len(), legs.len() - 1, "{text}");
    let first_end = legs[0]["time_s"].as_f64().unwrap();
    assert!(
        switches[0].contains(&format!("{first_end:8.3} s  leg 0 → 1 ends")),
        "{}",
        switches[0]
    );
}
