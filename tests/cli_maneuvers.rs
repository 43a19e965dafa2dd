//! The maneuver subcommands as scripts see them: their JSON keys, `--compare`, `--print-maneuver` round trips
//! through `dorsal run`, the shipped maneuver files, and clean failures (exit 2, the field or flag named, nothing
//! written).

use std::path::Path;

mod common;

use common::{dorsal, json, stderr};

fn fails_naming(args: &[&str], name: &str) {
    let o = dorsal(args);
    assert_eq!(o.status.code(), Some(2), "{args:?} should fail with 2: {}", stderr(&o));
    assert!(
        stderr(&o).contains(name),
        "{args:?}: the message should name {name}: {}",
        stderr(&o)
    );
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
}

#[test]
fn zigzag_json_has_the_contract_keys() {
    let v = json(&dorsal(&["zigzag", "--rudder", "10", "--switch", "10", "--json"]));
    for key in [
        "overshoot_deg",
        "switch_times_s",
        "initial_turning_time_s",
        "time_to_check_s",
        "period_s",
        "max_yaw_rate_deg_s",
        "ended_by",
        "end_time_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    assert_eq!(v["overshoot_deg"].as_array().unwrap().len(), 4);
    let vertical = json(&dorsal(&[
        "zigzag", "--plane", "vertical", "--rudder", "10", "--switch", "5", "--json",
    ]));
    assert!(vertical.get("max_pitch_rate_deg_s").is_some() && vertical.get("depth_overshoot_m").is_some());
}

#[test]
fn pullout_json_has_both_sides() {
    let v = json(&dorsal(&["pullout", "--rudder", "10", "--json"]));
    for key in [
        "yaw_rate_steady_deg_s",
        "yaw_rate_after_10s_deg_s",
        "residual_yaw_rate_deg_s",
        "decay_time_constant_s",
        "stable",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
        assert!(v["port"].get(key).is_some(), "missing port.{key}");
    }
    let (starboard, port) = (
        v["yaw_rate_steady_deg_s"].as_f64().unwrap(),
        v["port"]["yaw_rate_steady_deg_s"].as_f64().unwrap(),
    );
    assert!((starboard + port).abs() < 1e-6 && starboard > 15.0);
    assert_eq!(v["stable"], serde_json::Value::Bool(true));
    // The fitted decay and the linear model's slow time constant agree within 10 %.
    let (fitted, linear) = (
        v["decay_time_constant_s"].as_f64().unwrap(),
        v["linear_time_constant_s"].as_f64().unwrap(),
    );
    assert!((fitted - linear).abs() < 0.1 * linear, "{fitted} vs {linear}");
}

#[test]
fn spiral_json_has_points_both_branches_and_the_reverse() {
    let v = json(&dorsal(&[
        "spiral",
        "--rudder",
        "10:-10:5",
        "--hold",
        "60",
        "--reverse",
        "--json",
    ]));
    let points = v["points"].as_array().unwrap();
    let count = |b: &str| points.iter().filter(|p| p["branch"] == b).count();
    assert_eq!((count("down"), count("up"), count("reverse")), (5, 4, 5));
    assert_eq!(v["loop_width_deg"].as_f64(), Some(0.0));
    assert_eq!(v["stable"], serde_json::Value::Bool(true));
    // The reverse spiral's mean rudder for the largest yaw rate is the direct spiral's +10°, within a degree.
    let reverse_first = points.iter().find(|p| p["branch"] == "reverse").unwrap();
    assert!(
        (reverse_first["rudder_deg"].as_f64().unwrap() - 10.0).abs() < 1.0,
        "{reverse_first}"
    );
}

#[test]
fn depth_change_and_the_6dof_turn_report_depth() {
    let v = json(&dorsal(&["depth-change", "--to", "15", "--json"]));
    for key in [
        "depth_overshoot_m",
        "max_pitch_deg",
        "rise_time_s",
        "settling_time_s",
        "stern_plane_history",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!((v["final_depth_m"].as_f64().unwrap() - 15.0).abs() < 0.1);
    let t = json(&dorsal(&[
        "turn",
        "--rudder",
        "20",
        "--dof",
        "6",
        "--duration",
        "60",
        "--json",
    ]));
    for key in [
        "radius_m",
        "yaw_rate_deg_s",
        "max_depth_deviation_m",
        "max_pitch_deg",
        "ended_by",
        "end_time_s",
    ] {
        assert!(t.get(key).is_some(), "missing {key}");
    }
    assert!(t["max_depth_deviation_m"].as_f64().unwrap() < 0.5);
    assert_eq!(t["ended_by"], "duration");
}

#[test]
fn compare_prints_both_and_the_difference() {
    let v = json(&dorsal(&[
        "zigzag",
        "--dorsal-x",
        "0.15",
        "--dorsal-angle",
        "-10",
        "--compare",
        "--json",
    ]));
    let (with, without) = (&v["with_fin"], &v["without_fin"]);
    let a = with["max_yaw_rate_deg_s"].as_f64().unwrap();
    let b = without["max_yaw_rate_deg_s"].as_f64().unwrap();
    let d = v["difference_pct"]["max_yaw_rate_deg_s"].as_f64().unwrap();
    assert!((d - 100.0 * (a - b) / b).abs() < 1e-9);
    assert!(a != b);
}

#[test]
fn print_maneuver_round_trips_through_run() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("zigzag.toml");
    let o = dorsal(&["zigzag", "--rudder", "15", "--switch", "5", "--print-maneuver"]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(&file, &o.stdout).unwrap();
    let run = json(&dorsal(&["run", file.to_str().unwrap(), "--json"]));
    let direct = json(&dorsal(&["zigzag", "--rudder", "15", "--switch", "5", "--json"]));
    let switch_times: Vec<f64> = run["events"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["label"].as_str().unwrap().starts_with("switch"))
        .map(|e| e["time_s"].as_f64().unwrap())
        .collect();
    let expected: Vec<f64> = direct["switch_times_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_f64().unwrap())
        .collect();
    assert_eq!(switch_times, expected);
    assert_eq!(run["ended_by"], "stop");
}

#[test]
fn the_shipped_maneuver_files_run() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/maneuvers");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let v = json(&dorsal(&["run", path.to_str().unwrap(), "--json"]));
        assert!(v["events"].as_array().unwrap().len() >= 2, "{}: {v}", path.display());
        count += 1;
    }
    assert!(count >= 3);
}

#[test]
fn bad_maneuver_files_fail_naming_the_field_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let good =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/maneuvers/zigzag-10-10.toml"))
            .unwrap();
    let csv = dir.path().join("out.csv");
    let cases = [
        (good.replace("rudder_deg = -10.0", "ruder_deg = -10.0"), "ruder_deg"),
        (good.replace("duration_s = 1200.0", ""), "duration_s"),
        (good.replace("heading_change_deg = 10.0 }", "heading_chnge_deg = 10.0 }"), "heading_chnge_deg"),
        (good.replace("when = { yaw_rate_deg_s = 0.0 }", "when = { time_s = -1.0 }"), "when.time_s"),
        (good.replace("dof = 3 ", "dof = 4 "), "dof"),
        (good.replace("rudder_deg = 10.0\n\n[[step]]\nlabel = \"switch 1\"", "rudder_deg = 45.0\n\n[[step]]\nlabel = \"switch 1\""), "step[0].rudder_deg"),
        (format!("{good}\n[[step]]\nwhen = {{ time_s = 5.0 }}\nrudder_deg = 0.0\n[[step]]\nwhen = {{ time_s = 2.0 }}\nstop = true\n"), "in the past"),
    ];
    for (i, (text, name)) in cases.iter().enumerate() {
        let file = dir.path().join(format!("bad{i}.toml"));
        std::fs::write(&file, text).unwrap();
        fails_naming(&["run", file.to_str().unwrap(), "--csv", csv.to_str().unwrap()], name);
        assert!(!csv.exists(), "case {i} left a CSV");
    }
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        cases.len(),
        "no temporary file left"
    );
}

#[test]
fn bad_maneuver_flags_fail_naming_the_flag() {
    fails_naming(&["zigzag", "--switch", "0"], "--switch");
    fails_naming(&["zigzag", "--switch", "180"], "--switch");
    fails_naming(&["zigzag", "--switch", "-5"], "--switch");
    fails_naming(&["zigzag", "--rudder", "40"], "--rudder");
    fails_naming(&["zigzag", "--rudder", "NaN"], "--rudder");
    fails_naming(&["zigzag", "--switches", "0"], "--switches");
    fails_naming(&["zigzag", "--plane", "vertical", "--dof", "3"], "--plane");
    fails_naming(&["spiral", "--rudder", "10:10:1"], "--rudder");
    fails_naming(&["spiral", "--rudder", "10:-10:0"], "--rudder");
    fails_naming(&["spiral", "--rudder", "10:-10:abc"], "--rudder");
    fails_naming(&["spiral", "--hold", "5000"], "--hold");
    // A hold too short to settle (issue 32's Python campaign: 1e-300 s was blamed on the maneuver file's field).
    fails_naming(&["spiral", "--hold", "1e-300"], "--hold 1e-300: at least 1 s");
    // A rudder too small to turn has no metrics to study (1e-300° said "the run ended before its radius_m" twice).
    fails_naming(
        &["sensitivity", "--rudder", "1e-300"],
        "--rudder 1e-300: a turn study needs a rudder of at least",
    );
    fails_naming(
        &["uncertainty", "--samples", "4", "--rudder", "-0.05"],
        "--rudder -0.05",
    );
    fails_naming(&["pullout", "--after", "5"], "--after");
    fails_naming(&["pullout", "--rudder", "0"], "--rudder");
    fails_naming(&["depth-change", "--to", "0"], "--to");
    fails_naming(&["depth-change", "--to", "20", "--dof", "3"], "--dof");
    fails_naming(&["turn", "--rudder", "10", "--depth", "20"], "--depth");
    fails_naming(
        &["turn", "--rudder", "10", "--dof", "6", "--depth", "0"],
        "--depth 0: the hull",
    );
    fails_naming(
        &["sweep", "--rudder", "5,10", "--maneuver", "zigzag", "--switch", "200"],
        "--switch",
    );
    fails_naming(&["run", "/nonexistent/file.toml"], "/nonexistent/file.toml");
}

#[test]
fn a_zigzag_sweep_streams_one_row_per_point() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("zz.csv");
    let o = dorsal(&[
        "sweep",
        "--maneuver",
        "zigzag",
        "--rudder",
        "10,20",
        "--dorsal-x",
        "0,0.3",
        "--dorsal-angle",
        "-10,0",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("rudder_deg,dorsal_deployed") && lines[0].contains("overshoot_1_deg"));
    assert_eq!(lines.len(), 1 + 8);
    assert!(lines[1..]
        .iter()
        .all(|l| l.split(',').count() == lines[0].split(',').count()));
}
