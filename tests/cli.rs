//! The command line as outside scripts see it: flags, JSON keys, exit codes and clean failures.

use std::path::Path;
use std::process::Command;

mod common;

use common::{dorsal, json, stderr};

#[test]
fn coeffs_json_has_every_contract_key() {
    let v = json(&dorsal(&["coeffs", "--json"]));
    for key in [
        "Xudot",
        "Yvdot",
        "Zwdot",
        "Yrdot",
        "Nvdot",
        "Zqdot",
        "Mwdot",
        "Mqdot",
        "Nrdot",
        "Kpdot",
        "Xuu",
        "Yuv_body",
        "Zuw_body",
        "x_cp",
        "Nuv_munk",
        "Muw_munk",
        "Yvv",
        "Yrr",
        "Nvv",
        "Nrr",
        "Kpp",
        "X_prop",
        "K_prop",
        "fin_aspect_ratio",
        "fin_lift_slope",
        "plan_area",
        "volume",
        "ellipsoid_a",
        "ellipsoid_b",
        "ellipsoid_e",
        "steady_speed",
    ] {
        assert!(v[key].is_f64(), "missing key {key}");
    }
    assert!((v["steady_speed"].as_f64().unwrap() - 1.439).abs() < 5e-4);
}

#[test]
fn coeffs_dorsal_flags_change_the_model_and_presets_load_by_name() {
    let bare = json(&dorsal(&["coeffs", "--json"]));
    let fin = json(&dorsal(&["coeffs", "--json", "--dorsal-x", "0.15"]));
    assert!(fin["Yvdot"].as_f64() < bare["Yvdot"].as_f64());
    let published = json(&dorsal(&[
        "coeffs",
        "--json",
        "--vehicle",
        "remus100-trakht2019-published",
    ]));
    assert_eq!(published["Yrdot"].as_f64().unwrap(), -bare["Yrdot"].as_f64().unwrap());
    let retracted = json(&dorsal(&["coeffs", "--json", "--no-dorsal"]));
    assert_eq!(retracted, bare);
    let text = dorsal(&["coeffs"]);
    assert!(text.status.success() && String::from_utf8_lossy(&text.stdout).contains("Prestero"));
}

#[test]
fn turn_json_has_every_contract_key() {
    let v = json(&dorsal(&["turn", "--rudder", "10", "--json"]));
    for key in [
        "radius_m",
        "radius_u_over_r_m",
        "yaw_rate_deg_s",
        "drift_deg",
        "surge_m_s",
        "speed_m_s",
        "advance_m",
        "transfer_m",
        "tactical_diameter_m",
        "settle_time_s",
        "rise_time_s",
        "overshoot_pct",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    for family in [
        "rudder",
        "dorsal_fin",
        "drag",
        "hydrodynamic",
        "gyroscopic",
        "propulsion",
    ] {
        for axis in ["X", "Y", "N"] {
            assert!(v["forces"][family][axis].is_f64(), "missing forces.{family}.{axis}");
        }
    }
    assert!(v["yaw_rate_deg_s"].as_f64().unwrap() > 0.0);
    let mirrored = json(&dorsal(&["turn", "--rudder", "-10", "--json"]));
    assert!((mirrored["yaw_rate_deg_s"].as_f64().unwrap() + v["yaw_rate_deg_s"].as_f64().unwrap()).abs() < 1e-9);
}

fn assert_fails_naming(args: &[&str], needle: &str) {
    let o = dorsal(args);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{args:?} should exit 2; stderr: {}",
        stderr(&o)
    );
    assert!(
        stderr(&o).contains(needle),
        "{args:?}: stderr should name `{needle}`: {}",
        stderr(&o)
    );
    assert!(!stderr(&o).contains("panicked"), "{args:?} panicked");
}

#[test]
fn bad_flags_fail_with_exit_code_2_naming_the_flag() {
    assert_fails_naming(&["turn", "--rudder", "nan"], "--rudder");
    assert_fails_naming(&["turn", "--rudder", "45"], "--rudder");
    assert_fails_naming(&["turn", "--rudder", "5", "--dof", "4"], "--dof");
    assert_fails_naming(&["turn", "--rudder", "5", "--bogus"], "--bogus");
    assert_fails_naming(&["turn", "--rudder", "5", "--duration", "-1"], "--duration");
    assert_fails_naming(&["coeffs", "--dorsal-angle", "80"], "--dorsal-angle");
    assert_fails_naming(&["coeffs", "--dorsal-x", "2.0"], "--dorsal-x");
    assert_fails_naming(&["coeffs", "--dorsal-area", "0"], "--dorsal-area");
    assert_fails_naming(&["coeffs", "--no-dorsal", "--dorsal-angle", "5"], "--no-dorsal");
    assert_fails_naming(&["coeffs", "--vehicle", "no-such-vehicle"], "no-such-vehicle");
    assert_fails_naming(&["sweep", "--rudder", "1:10:0"], "--rudder");
    assert_fails_naming(&["sweep", "--rudder", "10:1:1"], "--rudder");
    assert_fails_naming(&["sweep", "--rudder", "1,x"], "--rudder");
    assert_fails_naming(
        &["sweep", "--rudder", "5", "--dorsal-angle", "-90:0:10"],
        "--dorsal-angle",
    );
}

fn vehicle_file_with(dir: &Path, from: &str, to: &str) -> String {
    let text = std::fs::read_to_string("assets/vehicles/remus100-trakht2019.toml").unwrap();
    assert!(text.contains(from), "fixture text `{from}` not in the default file");
    let path = dir.join(format!("v{}.toml", text.len() + to.len() + from.len()));
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    path.to_string_lossy().to_string()
}

#[test]
fn bad_vehicle_files_fail_naming_the_field_and_range() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("diameter_m = 0.191", "diameter_m = -0.191", "hull.diameter_m"),
        ("diameter_m = 0.191", "diameter_m = 0.0", "hull.diameter_m"),
        ("weight_n = 299.0", "weight_n = nan", "mass.weight_n"),
        ("gravity_m_s2 = 9.81", "gravity_m_s2 = 99.0", "environment.gravity_m_s2"),
        ("cd0 = 0.02", "cd0 = 7.0", "rudder.cd0"),
        ("[hull]", "[hull]\nfairing_m = 1.0", "fairing_m"),
        ("tail_offset_m = 0.0368", "", "tail_offset_m"),
        (
            "first_moment_sign = \"strip_theory\"",
            "first_moment_sign = \"sideways\"",
            "first_moment_sign",
        ),
    ];
    for (from, to, needle) in cases {
        let path = vehicle_file_with(dir.path(), from, to);
        assert_fails_naming(&["coeffs", "--vehicle", &path], needle);
    }
    let path = vehicle_file_with(dir.path(), "diameter_m = 0.191", "diameter_m = -0.191");
    let o = dorsal(&["coeffs", "--vehicle", &path]);
    assert!(stderr(&o).contains("allowed (0, 2] m"), "{}", stderr(&o));
}

#[test]
fn unwritable_output_fails_before_work_and_leaves_no_file() {
    let o = dorsal(&["turn", "--rudder", "5", "--csv", "/nonexistent-dir/out.csv"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--csv"), "{}", stderr(&o));
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("turn.csv");
    let o = dorsal(&[
        "turn",
        "--rudder",
        "5",
        "--duration",
        "10",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1 + 501, "header + 10 s at 50 Hz");
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers.len(), 1, "only the CSV remains: {leftovers:?}");
}

#[test]
fn sweep_writes_one_row_per_run() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("sweep.csv");
    let o = dorsal(&[
        "sweep",
        "--rudder",
        "5,10",
        "--dorsal-angle",
        "-10:10:10",
        "--dorsal-x",
        "0.15",
        "--duration",
        "30",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + 6);
    assert!(lines[0].starts_with("rudder_deg,dorsal_deployed,dorsal_angle_deg"));
}

#[test]
fn a_sweep_counts_its_points_and_its_shards_are_its_rows() {
    let base = [
        "sweep",
        "--rudder",
        "5,10,15",
        "--dorsal-x",
        "0,0.15",
        "--duration",
        "20",
        "--sample-rate",
        "2",
    ];
    let o = dorsal(&[&base[..], &["--count"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(String::from_utf8_lossy(&o.stdout).trim(), "6");
    let whole = String::from_utf8(dorsal(&base).stdout).unwrap();
    let lines: Vec<&str> = whole.lines().collect();
    assert_eq!(lines.len(), 7);
    let (a, b) = (
        dorsal(&[&base[..], &["--points", "0:4"]].concat()),
        dorsal(&[&base[..], &["--points", "4:6"]].concat()),
    );
    let (a, b) = (
        String::from_utf8(a.stdout).unwrap(),
        String::from_utf8(b.stdout).unwrap(),
    );
    // Each shard has the header and its rows, exactly the whole sweep's.
    assert_eq!(a.lines().collect::<Vec<_>>(), lines[..5]);
    assert_eq!(b.lines().next(), Some(lines[0]));
    assert_eq!(b.lines().skip(1).collect::<Vec<_>>(), lines[5..]);
    for bad in ["4:2", "0:7", "3:3", "a:b", "2"] {
        assert_fails_naming(&[&base[..], &["--points", bad]].concat(), "--points");
    }
}

#[test]
fn streaming_to_a_missing_or_malformed_viewer_fails_naming_the_flag() {
    assert_fails_naming(&["turn", "--rudder", "5", "--connect", "bogus://x"], "--connect");
    let o = Command::new(env!("CARGO_BIN_EXE_dorsal"))
        .args(["turn", "--rudder", "5", "--spawn"])
        .env("PATH", "/nonexistent")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--spawn"), "{}", stderr(&o));
}

#[test]
fn messages_name_the_flag_the_user_gave() {
    // A fin area whose chord cannot fit on the hull names the area, not the x that was never given.
    let o = dorsal(&["turn", "--rudder", "5", "--dorsal-area", "1.0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--dorsal-area 1") && !stderr(&o).contains("--dorsal-x"),
        "{}",
        stderr(&o)
    );
    let o = dorsal(&["sweep", "--rudder", "5", "--dorsal-area-ratio", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--dorsal-area-ratio 0"), "{}", stderr(&o));
    // Huge numbers are printed short, not as 301 digits; ranges with at most 6 significant digits.
    let o = dorsal(&["turn", "--rudder", "5", "--dorsal-x", "1e300"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--dorsal-x 1e300") && stderr(&o).contains("[-0.688126, 0.577126]"),
        "{}",
        stderr(&o)
    );
    assert!(stderr(&o).len() < 200, "{}", stderr(&o));
    // A step so small that the count overflows says so, and does not panic.
    let o = dorsal(&["sweep", "--rudder", "0:1:1e-320"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("too small") && !stderr(&o).contains("panicked"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn sweep_work_is_bounded_before_it_starts() {
    for (args, needle) in [
        (
            vec!["sweep", "--rudder", "10", "--duration", "3600", "--sample-rate", "1000"],
            "--duration × --sample-rate: 3600 s × 1000 Hz = 3.600e6 samples",
        ),
        (
            // Work large in time, not in samples: 29,001 hour-long runs at 0.01 Hz.
            vec![
                "sweep",
                "--rudder",
                "1:30:0.001",
                "--duration",
                "3600",
                "--sample-rate",
                "0.01",
            ],
            "29001 runs × 3600 s = 1.044e8 s of simulated time, at most 1e8 s (projected",
        ),
        (
            vec!["sweep", "--rudder", "10", "--duration", "7200.0001"],
            "--duration 7200.0001: allowed (0, 7200] s",
        ),
        (
            vec!["sweep", "--rudder", "10", "--switch", "5:20:5"],
            "--switch 5:20:5: not a parameter of --maneuver turn",
        ),
        // A single value of another maneuver's parameter is refused as a range is (it used to be ignored).
        (
            vec!["sweep", "--maneuver", "survey", "--rudder", "0", "--duration", "100"],
            "--duration 100: not a parameter of --maneuver survey",
        ),
        (
            vec!["sweep", "--rudder", "10", "--spacing", "30"],
            "--spacing 30: not a parameter of --maneuver turn",
        ),
        (
            vec![
                "sweep",
                "--rudder",
                "1:10:0.0001",
                "--duration",
                "3600",
                "--sample-rate",
                "10",
            ],
            "of simulated time, at most 1e8 s",
        ),
        (vec!["sweep", "--rudder", "10", "--duration", "1e9"], "--duration"),
    ] {
        let o = dorsal(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        assert!(o.stdout.is_empty(), "{args:?}: nothing written before the check");
    }
}

#[test]
fn a_pullout_sweep_checks_its_turn_and_after_sum_with_the_after_given() {
    // `dorsal pullout --turn-duration 7190 --after 10` runs (7200 s): so does its sweep, not checked at the default
    // 60 s after.
    let args = [
        "--rudder",
        "10",
        "--turn-duration",
        "7190",
        "--after",
        "10",
        "--sample-rate",
        "0.1",
    ];
    let o = dorsal(&[&["sweep", "--maneuver", "pullout", "--count"], &args[..]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(String::from_utf8_lossy(&o.stdout).trim(), "1");
    // A point beyond 7200 s is still refused, naming the sum.
    let mut longer = args.to_vec();
    longer[5] = "10:20:10";
    let o = dorsal(&[&["sweep", "--maneuver", "pullout", "--count"], &longer[..]].concat());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--turn-duration + --after 7210"), "{}", stderr(&o));
}

#[test]
fn every_maneuver_parameter_is_a_sweep_axis_and_a_zigzag_is_estimated_by_its_own_length() {
    let rows = |args: &[&str]| -> Vec<Vec<String>> {
        let o = dorsal(args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        String::from_utf8_lossy(&o.stdout)
            .lines()
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect()
    };
    let z = rows(&[
        "sweep",
        "--maneuver",
        "zigzag",
        "--rudder",
        "10",
        "--switch",
        "5:20:5",
        "--sample-rate",
        "5",
    ]);
    let column = |rows: &[Vec<String>], name: &str| rows[0].iter().position(|c| c == name).unwrap();
    let (switch, overshoot) = (column(&z, "switch_deg"), column(&z, "overshoot_1_deg"));
    let switches: Vec<&str> = z[1..].iter().map(|r| r[switch].as_str()).collect();
    assert_eq!(switches, ["5", "10", "15", "20"]);
    let overshoots: Vec<f64> = z[1..].iter().map(|r| r[overshoot].parse().unwrap()).collect();
    assert!(
        overshoots.windows(2).all(|w| w[0] != w[1]),
        "each switch its own zig-zag: {overshoots:?}"
    );
    let p = rows(&[
        "sweep",
        "--maneuver",
        "pullout",
        "--rudder",
        "10",
        "--turn-duration",
        "30,60",
        "--sample-rate",
        "1",
    ]);
    let turn = column(&p, "turn_duration_s");
    assert_eq!(
        p[1..].iter().map(|r| r[turn].as_str()).collect::<Vec<_>>(),
        ["30", "60"]
    );
    // A zig-zag lasts its own ten-odd seconds, not --duration's: at 1 kHz it is well within a run's memory.
    let fast = rows(&[
        "sweep",
        "--maneuver",
        "zigzag",
        "--rudder",
        "10,20",
        "--sample-rate",
        "1000",
    ]);
    assert_eq!(fast.len(), 3);
    // Another maneuver's single value is refused, as its range is (issue 32: it used to be ignored).
    let other = dorsal(&["sweep", "--rudder", "10", "--switch", "20", "--sample-rate", "1"]);
    assert_eq!(other.status.code(), Some(2));
    assert!(stderr(&other).contains("--switch 20: not a parameter of --maneuver turn"));
    let o = dorsal(&["sweep", "--maneuver", "zigzag", "--rudder", "10", "--switches", "2.5"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--switches 2.5: allowed whole numbers 1 to 100"),
        "{}",
        stderr(&o)
    );
}
