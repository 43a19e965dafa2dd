//! The viewer in a real window under Xvfb: it opens, draws, takes a rudder change through the UI state, bends the
//! trajectory, runs a zig-zag with the ghost, and exits cleanly. Skipped without `xvfb-run` unless `DORSAL_REQUIRE_RENDER=1`.
#![cfg(feature = "viewer")]

use std::process::Command;

/// Runs `dorsal view ARGS` under Xvfb at 1280×720 and returns its JSON summary; None (skipped) without `xvfb-run`.
fn scripted_view(args: &[&str]) -> Option<serde_json::Value> {
    if Command::new("xvfb-run").arg("--help").output().is_err() {
        assert_ne!(
            std::env::var("DORSAL_REQUIRE_RENDER").as_deref(),
            Ok("1"),
            "DORSAL_REQUIRE_RENDER=1 but no xvfb-run"
        );
        eprintln!("skipped: xvfb-run not found");
        return None;
    }
    let runtime = tempfile::tempdir().unwrap();
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x720x24", env!("CARGO_BIN_EXE_dorsal")])
        .args(["view", "--size", "1280x720"])
        .args(args)
        .env("XDG_RUNTIME_DIR", runtime.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "the viewer failed: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let json = String::from_utf8_lossy(&out.stdout);
    Some(serde_json::from_str(json.lines().last().expect("a JSON summary")).unwrap())
}

#[test]
fn scripted_rudder_change_bends_the_trajectory_and_the_window_closes_cleanly() {
    let Some(v) = scripted_view(&["--script-rudder", "15", "--script-at", "2", "--exit-after", "6"]) else {
        return;
    };
    assert_eq!(
        v["rudder_deg"].as_f64(),
        Some(15.0),
        "the scripted rudder reached the UI state"
    );
    assert!(v["heading_deg"].as_f64().unwrap() > 45.0, "the vehicle turned: {v}");
    assert!(v["y_m"].as_f64().unwrap() > 0.5, "to starboard: {v}");
}

#[test]
fn scripted_zigzag_switches_the_rudder_at_the_switching_heading_and_the_ghost_trail_parts() {
    let Some(v) = scripted_view(&[
        "--dorsal-x",
        "0.15",
        "--dorsal-angle",
        "-10",
        "--script-maneuver",
        "zigzag",
        "--script-ghost-at",
        "1",
        "--exit-after",
        "9",
    ]) else {
        return;
    };
    assert!(v["maneuver"].as_str().unwrap().contains("zig-zag"), "{v}");
    // The rudder switched sign each time the heading passed ±10° (seen frame by frame, 0.05 s apart).
    let switches = v["rudder_switches"].as_array().unwrap();
    assert!(switches.len() >= 3, "{v}");
    for (k, s) in switches.iter().enumerate() {
        let expected = if k % 2 == 0 { 10.0 } else { -10.0 };
        let heading = s["heading_deg"].as_f64().unwrap();
        assert!((heading - expected).abs() < 1.5, "switch {k} at {heading}°: {v}");
        assert_eq!(s["rudder_deg"].as_f64().unwrap().signum(), -expected.signum());
    }
    // The ghost (without the fin) came on and its trail parted from the vehicle's.
    let separation = v["ghost_separation_m"].as_array().unwrap();
    let first = separation.first().unwrap()[1].as_f64().unwrap();
    let last = separation.last().unwrap()[1].as_f64().unwrap();
    assert!(last > first + 0.05 && last > 0.1, "{separation:?}");
    assert!(v["trail_points"]["ghost"].as_u64().unwrap() > 100, "{v}");
    assert!(v["frames_presented"].as_u64().unwrap() > 100);
}
