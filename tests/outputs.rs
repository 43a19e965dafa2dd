//! Output targets (issue 11, item 3): only a new path or a regular file is written; a device, a FIFO, a directory
//! or a symbolic link is refused with exit 2 naming the flag and left as it was; two outputs naming one file are
//! refused; `sweep --csv -` is standard output; a regular file is replaced whole.

use std::os::unix::fs::FileTypeExt;
use std::path::Path;

mod common;

use common::{dorsal, json, stderr};

fn refused(args: &[&str], flag: &str, what: &str) {
    let o = dorsal(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    let message = stderr(&o);
    assert!(message.contains(flag) && message.contains(what), "{args:?}: {message}");
}

#[test]
fn special_files_are_refused_and_left_alone() {
    let dir = tempfile::tempdir().unwrap();
    // A device.
    refused(
        &["turn", "--rudder", "5", "--duration", "2", "--csv", "/dev/null"],
        "--csv",
        "a device",
    );
    assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device());
    // A FIFO.
    let fifo = dir.path().join("pipe");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    refused(&["zigzag", "--csv", fifo.to_str().unwrap()], "--csv", "a FIFO");
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
    // A symbolic link, to a file that must not change.
    let target = dir.path().join("precious.txt");
    std::fs::write(&target, "keep me").unwrap();
    let link = dir.path().join("link.rrd");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    refused(
        &[
            "turn",
            "--rudder",
            "5",
            "--duration",
            "2",
            "--rrd",
            link.to_str().unwrap(),
        ],
        "--rrd",
        "a symbolic link",
    );
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep me");
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    // A directory.
    refused(
        &["pullout", "--csv", dir.path().to_str().unwrap()],
        "--csv",
        "a directory",
    );
    // Nothing else appeared.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 3);
}

#[test]
fn two_outputs_naming_one_file_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let same = dir.path().join("out.dat");
    let other_spelling = dir.path().join(".").join("out.dat");
    refused(
        &[
            "turn",
            "--rudder",
            "5",
            "--csv",
            same.to_str().unwrap(),
            "--rrd",
            other_spelling.to_str().unwrap(),
        ],
        "--csv",
        "the same file",
    );
    refused(
        &[
            "sweep",
            "--rudder",
            "5",
            "--csv",
            same.to_str().unwrap(),
            "--rrd",
            same.to_str().unwrap(),
        ],
        "--rrd",
        "the same file",
    );
    assert!(!same.exists());
}

#[test]
fn standard_output_is_a_csv_target_only_where_it_carries_nothing_else() {
    let o = dorsal(&["sweep", "--rudder", "5,10", "--csv", "-"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.starts_with("rudder_deg,") && text.lines().count() == 3, "{text}");
    assert!(!Path::new("-").exists());
    refused(&["zigzag", "--csv", "-"], "--csv -", "standard output");
    assert!(!Path::new("-").exists());
    // The studies' CSV too goes to standard output, alone there.
    for args in [
        &["stability", "--dorsal-x", "0:0.2:0.1", "--csv", "-"][..],
        &["stability", "--csv", "-"],
        &["uncertainty", "--samples", "4", "--csv", "-"],
    ] {
        let o = dorsal(args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let text = String::from_utf8_lossy(&o.stdout);
        let width = text.lines().next().unwrap().split(',').count();
        assert!(
            width > 3 && text.lines().all(|l| l.split(',').count() == width),
            "{args:?}: {text}"
        );
        assert!(!Path::new("-").exists(), "{args:?} wrote a file named -");
    }
    refused(
        &["stability", "--csv", "-", "--json"],
        "--csv - and --json",
        "standard output",
    );
}

#[test]
fn a_regular_file_is_replaced_whole() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("old.csv");
    std::fs::write(&csv, "stale").unwrap();
    let v = json(&dorsal(&[
        "turn",
        "--rudder",
        "5",
        "--duration",
        "2",
        "--csv",
        csv.to_str().unwrap(),
        "--json",
    ]));
    assert!(v["yaw_rate_deg_s"].as_f64().unwrap() > 0.0);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("time_s,") && text.lines().count() == 1 + 101);
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no temporary file left"
    );
}

#[test]
fn a_full_disk_names_the_flag_and_the_path_and_leaves_no_file() {
    // A 256 kB tmpfs stands in for a full disk; mounting it needs root (as CI runs), elsewhere the test says so.
    let dir = tempfile::tempdir().unwrap();
    let mounted = std::process::Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=256k", "tmpfs"])
        .arg(dir.path())
        .output()
        .is_ok_and(|o| o.status.success());
    if !mounted {
        eprintln!("skipped: cannot mount a tmpfs here (needs root)");
        return;
    }
    let full = |flag: &str, name: &str| {
        let path = dir.path().join(name);
        let o = dorsal(&["turn", "--rudder", "10", flag, path.to_str().unwrap()]);
        (o, path)
    };
    for (flag, name) in [("--rrd", "t.rrd"), ("--csv", "t.csv")] {
        let (o, path) = full(flag, name);
        assert_eq!(o.status.code(), Some(2), "{flag}: {}", stderr(&o));
        let message = stderr(&o);
        assert!(
            message.contains(flag) && message.contains(path.to_str().unwrap()),
            "{message}"
        );
        assert!(!message.contains("panicked"));
    }
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    let _ = std::process::Command::new("umount").arg(dir.path()).status();
    assert!(left.is_empty(), "left behind: {left:?}");
}

/// The keys `docs/metrics.md` documents as possibly `null` (its "Undefined values" table's first column).
fn documented_nullable_keys() -> Vec<String> {
    let doc = std::fs::read_to_string("docs/metrics.md").unwrap();
    let table = doc
        .split("<!-- nullable keys")
        .nth(1)
        .expect("the table of nullable keys");
    table
        .lines()
        .skip(1)
        .take_while(|l| l.starts_with('|'))
        .filter_map(|l| l.split('|').nth(1))
        .map(|cell| cell.trim().trim_matches('`').to_string())
        .filter(|k| !k.is_empty() && k != "key" && !k.starts_with("---"))
        .collect()
}

/// Every path of `value` that holds `null` (`legs[].depth_error_rms_m`).
fn null_paths(value: &serde_json::Value, path: String, out: &mut Vec<String>) {
    match value {
        serde_json::Value::Null => out.push(path),
        serde_json::Value::Object(map) => {
            for (k, v) in map {
                let sub = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                null_paths(v, sub, out);
            }
        }
        serde_json::Value::Array(items) => items.iter().for_each(|v| null_paths(v, format!("{path}[]"), out)),
        _ => {}
    }
}

#[test]
fn every_null_in_every_subcommands_json_is_a_documented_one() {
    // Issue 32: nulls no document mentioned (a 3-DOF run's depth metrics, a leg's depth error, a short zig-zag's
    // period, a design's missing second objective, a failed sensitivity's fin gain).
    let documented = documented_nullable_keys();
    assert!(documented.len() >= 10, "{documented:?}");
    let scenario = "assets/scenarios/los-vs-alos-in-a-cross-current.toml";
    let zigzag_file = "assets/maneuvers/zigzag-10-10.toml";
    let grid: Vec<Vec<&str>> = vec![
        vec!["coeffs"],
        vec!["turn", "--rudder", "0"],
        vec!["turn", "--rudder", "10", "--dof", "6"],
        vec!["turn", "--rudder", "1", "--duration", "3", "--compare"],
        vec!["zigzag", "--switches", "1"],
        vec!["zigzag", "--switches", "2", "--compare"],
        vec!["pullout", "--after", "10", "--compare"],
        vec!["spiral", "--compare"],
        vec!["depth-change", "--to", "20", "--compare"],
        vec!["survey", "--compare", "--fin", "always"],
        vec!["survey", "--dof", "6", "--depth", "10", "--lanes", "2"],
        vec!["run", scenario],
        vec!["run", zigzag_file],
        vec!["stability", "--dorsal-x", "0.15"],
        vec!["sensitivity", "--maneuver", "stability"],
        vec!["uncertainty", "--samples", "20"],
        vec!["tank", "pure-yaw"],
        vec![
            "design",
            "--minimize",
            "radius_m",
            "--vary",
            "dorsal-x=0:0.4",
            "--budget",
            "12",
            "--duration",
            "10",
        ],
    ];
    for args in grid {
        let o = dorsal(&[&args[..], &["--json"]].concat());
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let mut nulls = Vec::new();
        null_paths(&json(&o), String::new(), &mut nulls);
        for path in nulls {
            let key = if path.contains("difference_pct") {
                "difference_pct".to_string()
            } else {
                path.rsplit('.').next().unwrap().trim_end_matches("[]").to_string()
            };
            assert!(
                documented.contains(&key),
                "{args:?}: `{path}` is null and not in docs/metrics.md"
            );
        }
    }
    // A 3-DOF run has no depth metric at all.
    let run = json(&dorsal(&["run", zigzag_file, "--json"]));
    assert!(
        run.get("max_depth_deviation_m").is_none() && run.get("max_pitch_deg").is_none(),
        "{run}"
    );
}
