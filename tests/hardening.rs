//! The contract where it once broke (issue 20): a failed write to standard output is an error (exit 2), an output
//! never replaces an input, a table field takes only a table, a FIFO is no input, every shipped maneuver and
//! scenario file runs, a printed maneuver file runs from any folder, 6-DOF runs hold their heading and their
//! files carry all six loads.

use std::process::{Command, Output, Stdio};

mod common;

use common::{dorsal, json, stderr};

const PRESET: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/vehicles/remus100-trakht2019.toml");

/// Runs `dorsal` with its standard output on `/dev/full`.
fn to_full_disk(args: &[&str]) -> Output {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    Command::new(env!("CARGO_BIN_EXE_dorsal"))
        .args(args)
        .stdout(Stdio::from(full))
        .output()
        .unwrap()
}

fn fails_naming(o: &Output, args: &[&str], names: &[&str]) {
    let message = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {message}");
    assert!(!message.contains("panicked"), "{args:?}: {message}");
    for name in names {
        assert!(message.contains(name), "{args:?} should name {name}: {message}");
    }
}

#[test]
fn a_full_standard_output_is_an_error_naming_it_for_every_subcommand() {
    let dir = tempfile::tempdir().unwrap();
    let maneuver = dir.path().join("z.toml");
    std::fs::write(&maneuver, dorsal(&["zigzag", "--print-maneuver"]).stdout).unwrap();
    let m = maneuver.to_str().unwrap();
    for args in [
        &["coeffs"][..],
        &["coeffs", "--json"],
        &["turn", "--rudder", "10", "--json"],
        &["turn", "--rudder", "10", "--duration", "5"],
        &["zigzag"],
        &["zigzag", "--print-maneuver"],
        &["pullout", "--json"],
        &["spiral", "--rudder", "10,-10", "--hold", "20"],
        &["depth-change", "--to", "15", "--duration", "20"],
        &["run", m],
        &["run", m, "--json"],
        &["stability"],
        &["stability", "--json"],
        &["stability", "--dorsal-x", "0:0.2:0.1", "--csv", "-"],
        &["uncertainty", "--samples", "4"],
        &["sweep", "--rudder", "5,10", "--csv", "-"],
        &["--help"],
        &["turn", "--help"],
    ] {
        fails_naming(&to_full_disk(args), args, &["standard output"]);
    }
}

#[test]
fn an_output_aimed_at_an_input_is_refused_before_any_work_naming_both() {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = dir.path().join("v.toml");
    std::fs::copy(PRESET, &vehicle).unwrap();
    let hard = dir.path().join("hard.toml");
    std::fs::hard_link(&vehicle, &hard).unwrap();
    let original = std::fs::read(&vehicle).unwrap();
    let v = vehicle.to_str().unwrap();
    let spelled = format!("{}/./v.toml", dir.path().display());
    let h = hard.to_str().unwrap();
    let maneuver = dir.path().join("m.toml");
    let printed = dorsal(&["zigzag", "--vehicle", v, "--print-maneuver"]);
    std::fs::write(&maneuver, &printed.stdout).unwrap();
    let m = maneuver.to_str().unwrap();
    let maneuver_text = std::fs::read(&maneuver).unwrap();
    let png = dir.path().join("v.png");
    std::fs::copy(PRESET, &png).unwrap();
    for (args, names) in [
        (
            vec!["turn", "--rudder", "5", "--vehicle", v, "--csv", v],
            &["--csv", "--vehicle"][..],
        ),
        (
            vec!["turn", "--rudder", "5", "--vehicle", v, "--rrd", &spelled],
            &["--rrd", "--vehicle"],
        ),
        (
            vec!["zigzag", "--vehicle", v, "--csv", h, "--compare"],
            &["--csv", "--vehicle"],
        ),
        (
            vec!["sweep", "--rudder", "5", "--vehicle", v, "--csv", h],
            &["--csv", "--vehicle"],
        ),
        (vec!["stability", "--vehicle", v, "--csv", v], &["--csv", "--vehicle"]),
        (vec!["sensitivity", "--vehicle", v, "--csv", h], &["--csv", "--vehicle"]),
        (
            vec!["uncertainty", "--samples", "4", "--vehicle", v, "--csv", v],
            &["--csv", "--vehicle"],
        ),
        (vec!["run", m, "--csv", m], &["--csv", "the maneuver file"]),
        (vec!["run", m, "--rrd", h], &["--rrd", "vehicle.preset"]),
    ] {
        let o = dorsal(&args);
        fails_naming(&o, &args, names);
        assert!(stderr(&o).contains("the same file"), "{args:?}: {}", stderr(&o));
    }
    assert_eq!(
        std::fs::read(&vehicle).unwrap(),
        original,
        "the vehicle file is untouched"
    );
    assert_eq!(
        std::fs::read(&maneuver).unwrap(),
        maneuver_text,
        "the maneuver file is untouched"
    );
}

#[test]
fn a_fifo_is_no_input_and_does_not_block() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe.toml");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let f = fifo.to_str().unwrap();
    for args in [
        vec!["turn", "--rudder", "5", "--vehicle", f],
        vec!["run", f],
        vec!["coeffs", "--vehicle", f],
    ] {
        fails_naming(&dorsal(&args), &args, &["not a regular file"]);
    }
}

#[test]
fn arrays_for_tables_are_refused_in_vehicle_maneuver_and_scenario_files() {
    let dir = tempfile::tempdir().unwrap();
    let preset = std::fs::read_to_string(PRESET).unwrap();
    // A vehicle file whose [limits] table is written as an array.
    let limits_start = preset.find("[limits]").expect("the preset has [limits]");
    let rest = &preset[limits_start + "[limits]".len()..];
    let limits_end = rest.find("\n[").unwrap_or(rest.len());
    let numbers: Vec<&str> = rest[..limits_end]
        .lines()
        .filter_map(|l| l.split_once('=').map(|(_, v)| v.split('#').next().unwrap().trim()))
        .collect();
    let arrayed = format!(
        "limits = [{}]\n{}{}",
        numbers.join(", "),
        &preset[..limits_start],
        &rest[limits_end..]
    );
    let vehicle = dir.path().join("v.toml");
    std::fs::write(&vehicle, arrayed).unwrap();
    let args = ["coeffs", "--vehicle", vehicle.to_str().unwrap()];
    fails_naming(&dorsal(&args), &args, &["`limits`", "takes a table"]);
    // A maneuver file that starts at 50 m when read by position.
    let maneuver = dir.path().join("m.toml");
    std::fs::write(
        &maneuver,
        "name = \"m\"\ndof = 6\nduration_s = 5.0\ninitial = [0.3, 50.0, 45.0]\n",
    )
    .unwrap();
    let args = ["run", maneuver.to_str().unwrap()];
    fails_naming(&dorsal(&args), &args, &["`initial`", "takes a table"]);
    // A scenario whose maneuver's trigger is an array.
    let scenario = std::fs::read_to_string("assets/scenarios/fin-deployed-mid-turn.toml").unwrap();
    let steady = scenario.replace(
        "sample_rate_hz = 20.0",
        "sample_rate_hz = 20.0\nautopilot = [true, true]",
    );
    let file = dir.path().join("s.toml");
    std::fs::write(&file, steady).unwrap();
    let args = ["run", file.to_str().unwrap()];
    fails_naming(&dorsal(&args), &args, &["`maneuver.autopilot`", "takes a table"]);
    // A trigger's table as an array, in a maneuver file.
    let m = "name = \"m\"\ndof = 3\nduration_s = 9.0\n[[step]]\nwhen = { yaw_rate_steady = [0.01, 5.0] }\nrudder_deg = 5.0\n";
    std::fs::write(&maneuver, m).unwrap();
    let args = ["run", maneuver.to_str().unwrap()];
    fails_naming(
        &dorsal(&args),
        &args,
        &["`step[0].when.yaw_rate_steady`", "takes a table"],
    );
}

#[test]
fn every_shipped_maneuver_and_scenario_file_runs_and_a_vehicle_file_says_what_it_is() {
    for folder in ["assets/maneuvers", "assets/scenarios"] {
        for entry in std::fs::read_dir(folder).unwrap() {
            let path = entry.unwrap().path();
            let v = json(&dorsal(&["run", path.to_str().unwrap(), "--json"]));
            assert!(v["end_time_s"].as_f64().unwrap() > 0.0, "{}: {v}", path.display());
        }
    }
    for entry in std::fs::read_dir("assets/vehicles").unwrap() {
        let path = entry.unwrap().path();
        let args = ["run", path.to_str().unwrap()];
        fails_naming(&dorsal(&args), &args, &["a vehicle file", "--vehicle"]);
    }
}

#[test]
fn a_printed_maneuver_file_names_its_vehicle_so_that_it_runs_from_any_folder() {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = dir.path().join("v.toml");
    std::fs::copy(PRESET, &vehicle).unwrap();
    let printed = Command::new(env!("CARGO_BIN_EXE_dorsal"))
        .args([
            "turn",
            "--rudder",
            "10",
            "--duration",
            "5",
            "--vehicle",
            "v.toml",
            "--print-maneuver",
        ])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(printed.status.success(), "{}", stderr(&printed));
    let elsewhere = tempfile::tempdir().unwrap();
    let file = elsewhere.path().join("m.toml");
    std::fs::write(&file, &printed.stdout).unwrap();
    let v = json(&dorsal(&["run", file.to_str().unwrap(), "--json"]));
    assert_eq!(v["end_time_s"].as_f64(), Some(5.0), "{v}");
}

#[test]
fn a_trigger_with_two_conditions_names_them_and_the_conditions_it_takes() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("m.toml");
    std::fs::write(
        &file,
        "name = \"m\"\ndof = 3\nduration_s = 5.0\n[[step]]\nrudder_deg = 5.0\n[step.when]\ntime_s = 1.0\nafter_s = 2.0\n",
    )
    .unwrap();
    let args = ["run", file.to_str().unwrap()];
    fails_naming(
        &dorsal(&args),
        &args,
        &["step[0].when", "time_s, after_s", "heading_change_deg"],
    );
}

/// The heading change at the end of a run (deg), from its JSON.
fn final_heading_change_deg(args: &[&str]) -> f64 {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("h.csv");
    let mut all = args.to_vec();
    all.extend(["--csv", csv.to_str().unwrap(), "--json"]);
    json(&dorsal(&all));
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let column = header.iter().position(|c| *c == "heading_deg").unwrap();
    let last: Vec<&str> = text.lines().last().unwrap().split(',').collect();
    last[column].parse().unwrap()
}

#[test]
fn six_dof_runs_hold_their_heading_unless_told_not_to() {
    let held = final_heading_change_deg(&["depth-change", "--to", "20", "--duration", "120"]);
    assert!(held.abs() < 2.0, "a depth change holds its heading: {held}°");
    let free = final_heading_change_deg(&["depth-change", "--to", "20", "--duration", "120", "--no-heading-hold"]);
    assert!(
        free.abs() > 90.0,
        "without the hold the propeller's roll torque turns it: {free}°"
    );
    let vertical = final_heading_change_deg(&["zigzag", "--plane", "vertical", "--rudder", "10", "--switch", "5"]);
    assert!(
        vertical.abs() < 2.0,
        "a vertical zig-zag holds its heading: {vertical}°"
    );
    let o = dorsal(&["turn", "--rudder", "10", "--no-heading-hold"]);
    fails_naming(&o, &["turn", "--no-heading-hold"], &["--no-heading-hold", "--dof 6"]);
}

#[test]
fn six_dof_files_carry_all_six_loads_and_three_dof_files_keep_their_columns() {
    let dir = tempfile::tempdir().unwrap();
    let header = |args: &[&str]| -> Vec<String> {
        let csv = dir.path().join("f.csv");
        let mut all = args.to_vec();
        all.extend(["--csv", csv.to_str().unwrap(), "--json"]);
        json(&dorsal(&all));
        let text = std::fs::read_to_string(&csv).unwrap();
        text.lines().next().unwrap().split(',').map(str::to_string).collect()
    };
    let three = header(&["turn", "--rudder", "10", "--duration", "5"]);
    assert!(three.iter().any(|c| c == "hull_Y_n") || three.iter().any(|c| c.ends_with("_Y_n")));
    assert!(
        !three.iter().any(|c| c.ends_with("_Z_n") || c.ends_with("_M_nm")),
        "{three:?}"
    );
    let six = header(&["depth-change", "--to", "15", "--duration", "10"]);
    assert_eq!(
        &six[..three.len()],
        &three[..],
        "6-DOF files start with the 3-DOF columns"
    );
    for suffix in ["_Z_n", "_K_nm", "_M_nm"] {
        let families = three.iter().filter(|c| c.ends_with("_Y_n")).count();
        let count = six.iter().filter(|c| c.ends_with(suffix)).count();
        assert_eq!(count, families, "one {suffix} per force family: {six:?}");
    }
}

#[test]
fn the_maneuver_subcommands_print_a_readable_summary_not_a_key_dump() {
    for (args, expected) in [
        (
            &["zigzag"][..],
            &[
                "zig-zag, rudder ±10° switching at ±10° of heading change",
                "overshoots",
                "deg",
                "t =    0.908 s  switch 1",
            ][..],
        ),
        (
            &["pullout"],
            &["pull-out after a 60 s turn", "residual yaw rate", "deg/s", "release"],
        ),
        (
            &["spiral", "--rudder", "10,-10", "--hold", "20"],
            &["direct spiral over 2 rudder angles", "loop width"],
        ),
        (
            &["depth-change", "--to", "15", "--duration", "60"],
            &["depth change 10 → 15 m", "settling time", "new depth setpoint"],
        ),
    ] {
        let o = dorsal(args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let text = String::from_utf8_lossy(&o.stdout);
        for e in expected {
            assert!(text.contains(e), "{args:?} should say {e}: {text}");
        }
        for raw in ["nomoto_fit:", "ended_by", "\"stop\"", " values]", "_deg ", "_s "] {
            assert!(!text.contains(raw), "{args:?} prints a raw key ({raw}): {text}");
        }
    }
}

#[test]
fn messages_name_the_flag_given_and_the_number_that_violates() {
    let dir = tempfile::tempdir().unwrap();
    for (args, expected) in [
        (vec!["uncertainty", "--samples", "4", "--seed", "-1"], "--seed"),
        (vec!["zigzag", "--switches", "-1"], "--switches"),
        (
            vec![
                "sweep",
                "--rudder",
                "5",
                "--dorsal-x",
                "0.15",
                "--dorsal-area",
                "0.001:0.2:0.05",
            ],
            "--dorsal-x 0.15 with --dorsal-area 0.101: out of range, allowed x",
        ),
        (
            vec!["turn", "--rudder", "5", "--duration", "7200.0001"],
            "--duration 7200.0001",
        ),
        (
            vec!["spiral", "--rudder", "10,-10", "--hold", "2401"],
            "--hold 2401 s × 3 held angles (2 down, 1 back up) = 7203 s",
        ),
        (vec!["spiral", "--rudder", "30:-30:0.05"], "1201 angles, at most 1000"),
        (
            vec!["zigzag", "--plane", "vertical", "--switch", "60.5"],
            "--switch 60.5: allowed (0, 60] deg",
        ),
    ] {
        let o = dorsal(&args);
        fails_naming(&o, &args, &[expected]);
    }
    let file = dir.path().join("m.toml");
    std::fs::write(&file, "name = \"m\"\ndof = 3\nduration_s = 7200.0001\n").unwrap();
    let args = ["run", file.to_str().unwrap()];
    fails_naming(
        &dorsal(&args),
        &args,
        &["duration_s", "7200.0001 is out of range, allowed [0.001, 7200]"],
    );
    // A control character a user typed is shown escaped, never sent to the terminal.
    let o = dorsal(&["turn", "--rudder", "5", "--vehicle", "bad\u{1b}[31mname\r"]);
    let message = stderr(&o);
    assert!(!message.contains('\u{1b}') && !message.contains('\r'), "{message:?}");
    assert!(message.contains("bad\\u{1b}[31mname\\r"), "{message:?}");
    // The vertical zig-zag takes the 60° its help states.
    json(&dorsal(&[
        "zigzag",
        "--plane",
        "vertical",
        "--rudder",
        "10",
        "--switch",
        "60",
        "--switches",
        "1",
        "--json",
    ]));
}

#[cfg(feature = "viewer")]
#[test]
fn a_screenshot_past_the_end_says_the_end_once() {
    let args = [
        "screenshot",
        "--maneuver",
        "zigzag",
        "--at",
        "60",
        "--out",
        "/nonexistent/x.png",
    ];
    let o = dorsal(&args);
    fails_naming(
        &o,
        &args,
        &["--at 60: after the maneuver's end (ended: stop step at t = 9.256 s)"],
    );
    assert_eq!(stderr(&o).matches("9.2").count(), 1, "{}", stderr(&o));
}

#[test]
fn compare_compares_metrics_not_time_series() {
    let v = json(&dorsal(&[
        "depth-change",
        "--to",
        "15",
        "--duration",
        "40",
        "--dorsal-x",
        "0.15",
        "--compare",
        "--json",
    ]));
    let difference = v["difference_pct"].as_object().unwrap();
    assert!(!difference.contains_key("stern_plane_history"), "{difference:?}");
    assert!(difference["rise_time_s"].is_f64(), "{difference:?}");
    fn no_null(v: &serde_json::Value) -> bool {
        match v {
            serde_json::Value::Null => false,
            serde_json::Value::Array(a) => a.iter().all(no_null),
            serde_json::Value::Object(o) => o.values().all(no_null),
            _ => true,
        }
    }
    assert!(no_null(&v["difference_pct"]), "{}", v["difference_pct"]);
}

#[test]
fn a_scenarios_ghost_vehicle_is_an_input_too() {
    let dir = tempfile::tempdir().unwrap();
    let ghost = dir.path().join("g.toml");
    std::fs::copy(PRESET, &ghost).unwrap();
    let scenario = dir.path().join("s.toml");
    std::fs::write(
        &scenario,
        "title = \"t\"\ncaption = \"c\"\nghost = { vehicle = { preset = \"g.toml\" } }\n[maneuver]\nname = \"m\"\ndof = 3\nduration_s = 5.0\n",
    )
    .unwrap();
    let s = scenario.to_str().unwrap();
    let target = ghost.to_str().unwrap();
    let args = ["run", s, "--csv", target];
    fails_naming(&dorsal(&args), &args, &["the same file", "ghost.vehicle.preset"]);
    assert_eq!(std::fs::read(&ghost).unwrap(), std::fs::read(PRESET).unwrap());
    std::fs::remove_file(&ghost).unwrap();
    let args = ["run", s];
    fails_naming(&dorsal(&args), &args, &["ghost.vehicle.preset"]);
}

#[test]
fn messages_keep_numbers_short_negative_exponents_parse_and_a_failed_trim_says_what_to_change() {
    // Issue 32, item 5. A huge value is printed as written (1e308), not as its 309 digits.
    let args = ["turn", "--rudder", "10", "--current", "0.3@1e308"];
    let o = dorsal(&args);
    fails_naming(&o, &args, &["--current", "1e308", "[-360, 360] deg"]);
    let longest_digits = stderr(&o)
        .split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0);
    assert!(longest_digits < 12, "{}", stderr(&o));
    // A negative number with a negative exponent is a value, not a cluster of short flags (clap alone says
    // "unexpected argument '-1'"); a flag left without its value is named.
    let tiny = json(&dorsal(&["turn", "--rudder", "-1e-5", "--duration", "5", "--json"]));
    assert!(tiny["yaw_rate_deg_s"].as_f64().unwrap().abs() < 1e-3);
    let args = ["turn", "--rudder", "--json"];
    fails_naming(&dorsal(&args), &args, &["--rudder", "--json"]);
    // A speed too slow to trim names the speed that trims.
    let args = ["stability", "--speed", "0.2"];
    let o = dorsal(&args);
    fails_naming(&o, &args, &["--speed 0.2 m/s", "the nearest speed that trims is about"]);
    let message = stderr(&o);
    let nearest: f64 = message
        .split("is about ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("{message}"));
    assert!(
        dorsal(&["stability", "--speed", &format!("{}", nearest * 1.01), "--json"])
            .status
            .success()
    );
}

#[test]
fn a_comparison_of_zero_against_zero_differs_by_zero_percent() {
    // Issue 32, item 2: a survey's first lane overshoots by 0 m with the fin and without; `--compare` said null.
    let v = json(&dorsal(&["survey", "--compare", "--json"]));
    let overshoots = (
        &v["with_fin"]["lane_overshoot_m"][0],
        &v["without_fin"]["lane_overshoot_m"][0],
    );
    assert_eq!(
        overshoots.0.as_f64(),
        Some(0.0),
        "{}",
        v["with_fin"]["lane_overshoot_m"]
    );
    assert_eq!(overshoots.1.as_f64(), Some(0.0));
    assert_eq!(v["difference_pct"]["lane_overshoot_m"][0].as_f64(), Some(0.0));
}
