//! The library's front door and catalogue: a simulator refuses a bad vehicle, a run answers the state and the forces
//! at any time and equals the engine's samples, every standard maneuver's file reports the subcommand's metrics (an
//! edited file too), the report keys are pinned, and no module but the CLI's imports the CLI.

mod common;

use common::{dorsal, json, stderr};
use dorsal::maneuvers::catalogue::report_json;
use dorsal::maneuvers::{LabelledRun, StandardError};
use dorsal::prelude::*;

/// The keys of each standard maneuver's `--json` object, as the issues named them (3-DOF, horizontal).
const KEYS: &[(&str, &[&str])] = &[
    (
        "turn",
        &[
            "advance_m",
            "dof",
            "dorsal_angle_deg",
            "dorsal_deployed",
            "drift_deg",
            "duration_s",
            "end_time_s",
            "ended_by",
            "forces",
            "overshoot_pct",
            "radius_m",
            "radius_u_over_r_m",
            "rise_time_s",
            "rudder_deg",
            "settle_time_s",
            "speed_m_s",
            "surge_m_s",
            "tactical_diameter_m",
            "time_to_90_deg_s",
            "transfer_m",
            "vehicle",
            "yaw_rate_deg_s",
        ],
    ),
    (
        "zigzag",
        &[
            "end_time_s",
            "ended_by",
            "initial_turning_time_s",
            "max_yaw_rate_deg_s",
            "nomoto_fit",
            "nomoto_linear",
            "overshoot_deg",
            "period_s",
            "switch_times_s",
            "time_to_check_s",
        ],
    ),
    (
        "pullout",
        &[
            "decay_time_constant_s",
            "end_time_s",
            "ended_by",
            "linear_time_constant_s",
            "port",
            "residual_yaw_rate_deg_s",
            "stable",
            "yaw_rate_after_10s_deg_s",
            "yaw_rate_steady_deg_s",
        ],
    ),
    (
        "spiral",
        &["end_time_s", "ended_by", "loop_width_deg", "points", "stable"],
    ),
    (
        "depth-change",
        &[
            "depth_overshoot_m",
            "depth_overshoot_pct",
            "end_time_s",
            "ended_by",
            "final_depth_m",
            "from_m",
            "max_pitch_deg",
            "pitch_overshoot_deg",
            "rise_time_s",
            "settle_band_m",
            "settling_time_s",
            "stern_plane_history",
            "to_m",
        ],
    ),
    (
        "survey",
        &[
            "completed",
            "cross_track_rms_m",
            "distance_m",
            "end_time_s",
            "ended_by",
            "energy_j",
            "fin_drag_energy_share",
            "lane_overshoot_m",
            "legs",
            "max_lane_overshoot_m",
            "survey_time_s",
        ],
    ),
];

/// Short forms of each standard maneuver's subcommand (a small spiral, so the test stays quick).
fn subcommand(key: &str) -> Vec<&'static str> {
    match key {
        "turn" => vec!["turn", "--rudder", "15"],
        "zigzag" => vec!["zigzag", "--rudder", "15", "--switch", "5"],
        "pullout" => vec!["pullout", "--rudder", "10", "--turn-duration", "30", "--after", "40"],
        "spiral" => vec!["spiral", "--rudder", "10:-10:10", "--hold", "30", "--reverse"],
        "depth-change" => vec!["depth-change", "--to", "15", "--duration", "60"],
        "survey" => vec![
            "survey",
            "--lanes",
            "2",
            "--length",
            "40",
            "--spacing",
            "15",
            "--sample-rate",
            "2",
        ],
        other => panic!("no subcommand for {other}"),
    }
}

fn keys(v: &serde_json::Value) -> Vec<String> {
    v.as_object().expect("an object").keys().cloned().collect()
}

/// Numbers equal to 1e-12 (relative), everything else exactly.
fn assert_close(a: &serde_json::Value, b: &serde_json::Value, path: &str) {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!((x - y).abs() <= 1e-12 * x.abs().max(1.0), "{path}: {x} vs {y}");
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}: lengths");
            for (i, (x, y)) in x.iter().zip(y).enumerate() {
                assert_close(x, y, &format!("{path}[{i}]"));
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(keys(a), keys(b), "{path}: keys");
            for (k, v) in x {
                assert_close(v, &y[k], &format!("{path}.{k}"));
            }
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

#[test]
fn every_standard_maneuvers_file_reports_the_subcommands_metrics() {
    assert_eq!(Standard::KEYS, KEYS.iter().map(|(k, _)| *k).collect::<Vec<_>>());
    let dir = tempfile::tempdir().unwrap();
    for (key, expected) in KEYS {
        let args = subcommand(key);
        let direct = json(&dorsal(&[args.as_slice(), &["--json"]].concat()));
        assert_eq!(keys(&direct), *expected, "{key}: the --json keys");
        let printed = dorsal(&[args.as_slice(), &["--print-maneuver"]].concat());
        assert!(printed.status.success(), "{}", stderr(&printed));
        let text = String::from_utf8(printed.stdout).unwrap();
        assert!(text.contains(&format!("maneuver = \"{key}\"")), "{key}: {text}");
        let file = dir.path().join(format!("{key}.toml"));
        std::fs::write(&file, &text).unwrap();
        let run = json(&dorsal(&["run", file.to_str().unwrap(), "--json"]));
        assert_eq!(run["standard"], *key);
        assert_close(&run["metrics"], &direct, key);
    }
}

#[test]
fn an_edited_zigzag_file_still_reports_its_metrics_and_they_see_the_edit() {
    let printed = dorsal(&["zigzag", "--dorsal-x", "0.15", "--print-maneuver"]);
    assert!(printed.status.success(), "{}", stderr(&printed));
    let text = String::from_utf8(printed.stdout).unwrap();
    // The fin's geometry is the file's, retracted at the start.
    let text = text.replace("[vehicle]\n", "[vehicle]\ndorsal_deployed = false\n");
    let mut maneuver: toml::Table = text.parse().unwrap();
    // The fin is erected at the second switch.
    let steps = maneuver["step"].as_array_mut().unwrap();
    steps[2]
        .as_table_mut()
        .unwrap()
        .insert("dorsal".into(), "deploy".into());
    let dir = tempfile::tempdir().unwrap();
    let (plain, edited) = (dir.path().join("plain.toml"), dir.path().join("edited.toml"));
    std::fs::write(&plain, &text).unwrap();
    std::fs::write(&edited, toml::to_string(&maneuver).unwrap()).unwrap();
    let plain = json(&dorsal(&["run", plain.to_str().unwrap(), "--json"]));
    let edited = json(&dorsal(&["run", edited.to_str().unwrap(), "--json"]));
    let overshoots = |v: &serde_json::Value| -> Vec<f64> {
        v["metrics"]["overshoot_deg"]
            .as_array()
            .unwrap()
            .iter()
            .map(|o| o.as_f64().unwrap())
            .collect()
    };
    let (a, b) = (overshoots(&plain), overshoots(&edited));
    assert_eq!((a.len(), b.len()), (4, 4));
    // Up to the second switch nothing changed; after it the erected fin changes every overshoot.
    assert_eq!(a[0], b[0]);
    assert!(
        a[2..].iter().zip(&b[2..]).all(|(x, y)| (x - y).abs() > 1e-3),
        "{a:?} vs {b:?}"
    );
}

#[test]
fn a_file_may_ask_for_any_standard_maneuvers_metrics_and_a_bad_one_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("m.toml");
    let base =
        "name = \"rudder step\"\ndof = 3\nduration_s = 65.0\n[[step]]\nwhen = { time_s = 0.0 }\nrudder_deg = 10.0\n";
    std::fs::write(
        &file,
        format!("{base}[standard]\nmaneuver = \"turn\"\nrudder_deg = 10.0\n"),
    )
    .unwrap();
    let run = json(&dorsal(&["run", file.to_str().unwrap(), "--json"]));
    let turn = json(&dorsal(&["turn", "--rudder", "10", "--json"]));
    assert_close(&run["metrics"]["radius_m"], &turn["radius_m"], "radius_m");
    for (table, named) in [
        (
            "maneuver = \"barrel-roll\"\n",
            "`maneuver` = \"barrel-roll\": not a standard maneuver",
        ),
        ("rudder_deg = 10.0\n", "names no `maneuver`"),
        ("maneuver = \"turn\"\nrudder = 10.0\n", "unknown field `rudder`"),
        (
            "maneuver = \"zigzag\"\nswitch_deg = 200.0\n",
            "`standard.switch_deg` 200",
        ),
    ] {
        std::fs::write(&file, format!("{base}[standard]\n{table}")).unwrap();
        let o = dorsal(&["run", file.to_str().unwrap(), "--json"]);
        assert_eq!(o.status.code(), Some(2), "{table}");
        assert!(stderr(&o).contains(named), "{table}: {}", stderr(&o));
        assert!(stderr(&o).contains("standard"), "{}", stderr(&o));
    }
}

#[test]
fn a_simulator_refuses_a_bad_vehicle_by_its_field() {
    let mut vehicle = Vehicle::default_remus();
    vehicle.hull.diameter_m = f64::NAN;
    let e = Simulator::new(vehicle).unwrap_err().to_string();
    assert!(e.contains("hull.diameter_m"), "{e}");
    let mut vehicle = Vehicle::default_remus();
    vehicle.dorsal_fin.span_m = 1e-6;
    let e = Simulator::new(vehicle).unwrap_err().to_string();
    assert!(e.contains("dorsal_fin.span_m"), "{e}");
}

#[test]
fn a_run_answers_the_state_and_forces_at_any_time_as_its_samples_do() {
    let simulator = Simulator::new(common::counter_rotated_fin_vehicle()).unwrap();
    let turn = TurnSpec::default();
    let run = simulator.run(&turn.maneuver(VehicleChoice::default())).unwrap();
    let samples = run.samples();
    assert_eq!(samples.len(), 3251);
    for i in [0, 100, 1777, 3250] {
        let s = &samples[i];
        let dense = run.state_at(s.time_s);
        let gap = (dense.to_array6()[0] - s.state.to_array6()[0]).abs();
        assert!(gap < 1e-9, "sample {i}: {gap}");
        let (a, b) = (run.forces_at(s.time_s).total(), run.forces_at_sample(i).total());
        assert!(
            (0..6).all(|k| (a[k] - b[k]).abs() < 1e-6 * (1.0 + b[k].abs())),
            "{a:?} vs {b:?}"
        );
    }
    // Between samples the dense output moves on smoothly (not held at the last sample).
    let (a, b) = (run.state_at(10.0).position_m, run.state_at(10.01).position_m);
    let moved = (b - a).norm();
    assert!(moved > 0.005 && moved < 0.02, "{a:?} → {b:?}");
    // The CSV has a header and one row per sample.
    assert_eq!(run.csv().lines().count(), 1 + samples.len());
    // The typed metrics are the CLI's report.
    let runs = [LabelledRun {
        label: "turn".into(),
        run: run.clone(),
    }];
    let report = report_json(&run.metrics(&turn), &runs);
    let cli = json(&dorsal(&[
        "turn",
        "--rudder",
        "10",
        "--dorsal-x",
        "0.15",
        "--dorsal-angle",
        "-10",
        "--json",
    ]));
    assert_close(&report["yaw_rate_deg_s"], &cli["yaw_rate_deg_s"], "yaw_rate_deg_s");
    assert_close(&report["forces"], &cli["forces"], "forces");
}

#[test]
fn no_module_but_the_command_lines_imports_it() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut offenders = Vec::new();
    let mut stack = vec![root.clone()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let relative = path.strip_prefix(&root).unwrap().to_string_lossy().into_owned();
            if path.is_dir() {
                if relative != "cli" {
                    stack.push(path);
                }
            } else if relative != "main.rs" && relative.ends_with(".rs") {
                let text = std::fs::read_to_string(&path).unwrap();
                if text.contains("crate::cli") || text.contains("dorsal::cli") {
                    offenders.push(relative);
                }
            }
        }
    }
    assert!(offenders.is_empty(), "these import the CLI: {offenders:?}");
}

/// A swept maneuver, its flags, and (sweep column, path in the subcommand's JSON) pairs.
type SweepCase = (
    &'static str,
    &'static [&'static str],
    &'static [(&'static str, &'static str)],
);

#[test]
fn the_sweep_and_the_studies_dispatch_through_the_catalogue_and_agree_with_the_subcommands() {
    assert_eq!(Standard::swept_keys(), ["turn", "zigzag", "pullout", "survey"]);
    assert_eq!(Standard::studied_keys(), ["turn", "zigzag"]);
    // One sweep row of each swept maneuver: its metric columns equal the subcommand's metrics (to the CSV's 6
    // decimals), and its parameter columns are the catalogue's swept fields.
    let cases: [SweepCase; 3] = [
        (
            "turn",
            &["--rudder", "15", "--duration", "65"],
            &[
                ("yaw_rate_deg_s", "yaw_rate_deg_s"),
                ("tactical_diameter_m", "tactical_diameter_m"),
            ],
        ),
        (
            "zigzag",
            &["--rudder", "15", "--switch", "5", "--switches", "4"],
            &[("overshoot_1_deg", "overshoot_deg.0"), ("period_s", "period_s")],
        ),
        (
            "pullout",
            &["--rudder", "10", "--turn-duration", "30", "--after", "40"],
            &[
                ("residual_yaw_rate_deg_s", "residual_yaw_rate_deg_s"),
                ("stable", "stable"),
            ],
        ),
    ];
    for (key, flags, pairs) in cases {
        let mut args = vec!["sweep", "--maneuver", key];
        args.extend(flags);
        let o = dorsal(&args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let text = String::from_utf8_lossy(&o.stdout).to_string();
        let lines: Vec<Vec<&str>> = text.lines().map(|l| l.split(',').collect()).collect();
        assert_eq!(lines.len(), 2, "{key}: one row");
        let swept = Standard::default_of(key).unwrap().swept();
        assert_eq!(
            &lines[0][lines[0].len() - swept.len()..],
            swept,
            "{key}: parameter columns"
        );
        let mut subcommand = vec![key];
        subcommand.extend(flags);
        subcommand.push("--json");
        let metrics = json(&dorsal(&subcommand));
        for (column, path) in pairs {
            let i = lines[0].iter().position(|c| c == column).unwrap();
            let mut value = &metrics;
            for part in path.split('.') {
                value = match part.parse::<usize>() {
                    Ok(n) => &value[n],
                    Err(_) => &value[part],
                };
            }
            let cell = lines[1][i];
            match value {
                serde_json::Value::Bool(b) => assert_eq!(cell, b.to_string(), "{key} {column}"),
                v => {
                    let expected = v.as_f64().unwrap_or_else(|| panic!("{key} {path}: {v}"));
                    let got: f64 = cell.parse().unwrap();
                    assert!(
                        (got - expected).abs() <= 5e-7,
                        "{key} {column}: sweep {got}, subcommand {expected}"
                    );
                }
            }
        }
    }
}

/// A run driven step by step equals the program of all its commands run in one go, and refuses a command the
/// vehicle cannot follow without losing its place.
#[test]
fn a_controlled_run_equals_its_commands_run_in_one_go() {
    use dorsal::engine::program::RudderCommand;
    let simulator = Simulator::preset("remus100-trakht2019").unwrap();
    let mut m = Maneuver::new("driven".into(), VehicleChoice::default(), Dof::Three, 1.0, 10.0, vec![]);
    m.current = Some(Current::uniform(0.2, 45.0));
    let mut driven = ControlledRun::new(&simulator, &m).unwrap();
    let mut steps = Vec::new();
    for k in 0..100 {
        let rudder = if (k / 20) % 2 == 0 { 10.0 } else { -5.0 + 0.1 * k as f64 };
        let command = Step {
            rudder: Some(RudderCommand::AngleDeg(rudder)),
            ..Default::default()
        };
        steps.push(Step {
            when: Trigger::TimeS(driven.time_s()),
            ..command.clone()
        });
        driven.step(command, 0.1).unwrap();
    }
    assert!((driven.time_s() - 10.0).abs() < 1e-9);
    let mut whole = m.clone();
    whole.steps = steps;
    whole.duration_s = 10.0;
    let run = simulator.run(&whole).unwrap();
    let (a, b) = (driven.sample().state, run.samples().last().unwrap().state);
    assert!(
        (a.position_m - b.position_m).norm() < 1e-9,
        "{:?} vs {:?}",
        a.position_m,
        b.position_m
    );
    assert!((a.attitude_rad.z - b.attitude_rad.z).abs() < 1e-12);
    // Its velocity over ground: through the water turned to the world plus the current (0.2 m/s toward NE), the
    // course the run in one go reports.
    let last = driven.sample();
    let track = driven.track_ned_m_s(&last);
    let (psi, v) = (last.state.attitude_rad.z, last.state.velocity_m_s);
    let c = 0.2 * std::f64::consts::FRAC_1_SQRT_2;
    let north = v.x * psi.cos() - v.y * psi.sin() + c;
    let east = v.x * psi.sin() + v.y * psi.cos() + c;
    assert!(
        (track.x - north).abs() < 1e-12 && (track.y - east).abs() < 1e-12,
        "{track:?}"
    );
    let course = run.result().course_rad(run.samples().last().unwrap());
    assert!((track.y.atan2(track.x) - course).abs() < 1e-9, "{course}");
    // A rudder over the limit is refused, the run where it was.
    let before = driven.sample();
    let over = Step {
        rudder: Some(RudderCommand::AngleDeg(45.0)),
        ..Default::default()
    };
    assert!(driven.step(over, 0.1).is_err());
    assert_eq!(driven.sample(), before);
    // An empty step just goes on.
    driven.step(Step::default(), 0.5).unwrap();
    assert!((driven.time_s() - 10.5).abs() < 1e-9);
}

/// The keywords of each short subcommand of [`subcommand`]: its flags without `--` and hyphens.
fn keywords_of(args: &[&str]) -> dorsal::maneuvers::keywords::Keywords {
    use dorsal::maneuvers::keywords::{KeywordValue, Keywords};
    let mut kw = Keywords::new();
    let mut rest = args[1..].iter().peekable();
    while let Some(flag) = rest.next() {
        let name = flag.trim_start_matches("--").replace('-', "_");
        let given = rest.next_if(|v| !v.starts_with("--"));
        let value = match given.map(|v| (v, v.parse::<i64>(), v.parse::<f64>())) {
            None => KeywordValue::Flag(true),
            Some((_, Ok(i), _)) => KeywordValue::Integer(i),
            Some((_, _, Ok(v))) => KeywordValue::Number(v),
            Some((v, _, _)) => KeywordValue::Text(v.to_string()),
        };
        kw.insert(if name == "from" { "from_".to_string() } else { name }, value);
    }
    kw
}

#[test]
fn every_standard_maneuver_from_keywords_reports_the_subcommands_metrics() {
    // The route of the Python package: keywords → the catalogue's parameters and run settings → the front door.
    let simulator = Simulator::preset("remus100-trakht2019").unwrap();
    for (key, _) in KEYS {
        let args = subcommand(key);
        let direct = json(&dorsal(&[args.as_slice(), &["--json"]].concat()));
        let (standard, options) = Standard::with_keywords(key, keywords_of(&args)).unwrap();
        let outcome = standard.run_with(&simulator, &options).unwrap();
        // To serde_json's parsing of the printed numbers (the Python tests compare them exactly).
        assert_close(&outcome.json, &direct, key);
    }
}

#[test]
fn a_keyword_that_is_wrong_is_named_as_given() {
    use dorsal::maneuvers::keywords::{KeywordError, KeywordValue, Keywords};
    let simulator = Simulator::preset("remus100-trakht2019").unwrap();
    let mut kw = Keywords::new();
    kw.insert("rudder", KeywordValue::Integer(99));
    let (turn, options) = Standard::with_keywords("turn", kw).unwrap();
    let Err(StandardError::Parameter(e)) = turn.run_with(&simulator, &options) else {
        panic!("a 99° rudder runs")
    };
    assert_eq!(turn.keyword_of(e.field), Some("rudder"), "{e}");
    let mut kw = Keywords::new();
    kw.insert("rudder", KeywordValue::Integer(10));
    kw.insert("fin_x", KeywordValue::Number(0.1));
    let e = Standard::with_keywords("turn", kw).unwrap_err();
    assert_eq!(
        e,
        KeywordError::Unexpected {
            keyword: "fin_x".into(),
            of: "turn"
        }
    );
    let mut kw = Keywords::new();
    kw.insert("dof", KeywordValue::Integer(3));
    kw.insert("depth", KeywordValue::Number(5.0));
    kw.insert("rudder", KeywordValue::Integer(10));
    let (turn, options) = Standard::with_keywords("turn", kw).unwrap();
    let Err(StandardError::Parameter(e)) = turn.run_with(&simulator, &options) else {
        panic!("a 3-DOF run at a depth runs")
    };
    assert_eq!(e.field, "depth", "{e}");
}

#[test]
fn a_runs_table_holds_its_samples_exactly_and_the_csv_rounds_them() {
    let simulator = Simulator::preset("remus100-trakht2019").unwrap();
    let run = simulator
        .run(&TurnSpec::default().maneuver(VehicleChoice::default()))
        .unwrap();
    let table = run.table();
    let x = table.column("x_m").unwrap();
    let heading = table.column("heading_deg").unwrap();
    assert_eq!(x.len(), run.samples().len());
    for (i, s) in run.samples().iter().enumerate() {
        assert_eq!(x[i], s.state.position_m.x);
        assert_eq!(heading[i], s.state.attitude_rad.z.to_degrees());
    }
    // The CSV has the same columns, each cell the table's number rounded to the column's decimals.
    let csv = run.csv();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap().split(',').collect::<Vec<_>>(), table.names());
    let last: Vec<&str> = lines.last().unwrap().split(',').collect();
    let k = table.names().iter().position(|n| n == "x_m").unwrap();
    assert_eq!(last[k], format!("{:.6}", x[x.len() - 1]));
    assert!(table.column("leg").is_none(), "a turn has no mission columns");
}

#[test]
fn a_resumable_run_changed_as_it_plays_equals_each_changed_program_run_in_one_go() {
    use dorsal::engine::program::RudderCommand;
    let simulator = Simulator::preset("remus100-trakht2019").unwrap();
    let first = TurnSpec::default().maneuver(VehicleChoice::default());
    let mut live = ResumableRun::new(&simulator, &first).unwrap();
    let same = |live: &ResumableRun, program: &Maneuver| {
        let direct = simulator.run(program).unwrap();
        let resumed = live.result();
        assert_eq!(resumed.samples, direct.samples(), "{}", program.name);
        assert_eq!(resumed.events, direct.events(), "{}", program.name);
        assert_eq!(resumed.end_time_s, direct.end_time_s());
    };
    same(&live, &first);
    // A command at 30 s and a longer run: resumed from the checkpoint before 30 s.
    let mut commanded = first.clone();
    commanded.duration_s = 90.0;
    commanded.steps.push(Step {
        when: Trigger::TimeS(30.0),
        rudder: Some(RudderCommand::AngleDeg(-5.0)),
        ..Default::default()
    });
    live.update(&commanded, 30.0).unwrap();
    same(&live, &commanded);
    assert!(live.result().samples.iter().any(|s| s.actual.rudder_rad < 0.0));
    // Only the duration grows: the run goes on from its end.
    let longer = Maneuver {
        duration_s: 120.0,
        ..commanded.clone()
    };
    live.update(&longer, 90.0).unwrap();
    same(&live, &longer);
    // A setting changes (the sample rate): run again from t = 0.
    let resampled = Maneuver {
        sample_rate_hz: 5.0,
        ..longer
    };
    live.update(&resampled, 60.0).unwrap();
    same(&live, &resampled);
    assert_eq!(live.maneuver(), &resampled);
    // A command the vehicle cannot follow is refused, naming it.
    let mut over = resampled.clone();
    over.steps.push(Step {
        when: Trigger::TimeS(100.0),
        rudder: Some(RudderCommand::AngleDeg(60.0)),
        ..Default::default()
    });
    let err = live.update(&over, 100.0).unwrap_err().to_string();
    assert!(err.contains("rudder"), "{err}");
    same(&live, &resampled);
    // A program that starts erecting the fin (whose angle the engine then holds from t = 0) runs again from t = 0.
    let mut vehicle = common::counter_rotated_fin_vehicle();
    vehicle.dorsal_fin.deployed = false;
    let finned = Simulator::new(vehicle).unwrap();
    let mut live = ResumableRun::new(&finned, &first).unwrap();
    let mut erecting = first.clone();
    erecting.steps.push(Step {
        when: Trigger::TimeS(20.0),
        dorsal: Some(dorsal::engine::program::FinCommand::Deploy),
        ..Default::default()
    });
    live.update(&erecting, 20.0).unwrap();
    let direct = finned.run(&erecting).unwrap();
    assert_eq!(live.result().samples, direct.samples());
    assert!(direct.samples().last().unwrap().fin_fraction == 1.0);
}
