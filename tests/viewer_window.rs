//! The viewer in a real window under Xvfb: it opens, draws, takes a rudder change through the UI state, bends the
//! trajectory and exits cleanly. Skipped without `xvfb-run` unless `DORSAL_REQUIRE_RENDER=1`.
#![cfg(feature = "viewer")]

use std::process::Command;

#[test]
fn scripted_rudder_change_bends_the_trajectory_and_the_window_closes_cleanly() {
    if Command::new("xvfb-run").arg("--help").output().is_err() {
        assert_ne!(
            std::env::var("DORSAL_REQUIRE_RENDER").as_deref(),
            Ok("1"),
            "DORSAL_REQUIRE_RENDER=1 but no xvfb-run"
        );
        eprintln!("skipped: xvfb-run not found");
        return;
    }
    let runtime = tempfile::tempdir().unwrap();
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x720x24", env!("CARGO_BIN_EXE_dorsal")])
        .args([
            "view",
            "--size",
            "1280x720",
            "--script-rudder",
            "15",
            "--script-at",
            "2",
            "--exit-after",
            "6",
        ])
        .env("XDG_RUNTIME_DIR", runtime.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "the viewer failed: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let json = String::from_utf8_lossy(&out.stdout);
    let line = json.lines().last().expect("a JSON summary");
    let v: serde_json::Value = serde_json::from_str(line).unwrap();
    assert_eq!(
        v["rudder_deg"].as_f64(),
        Some(15.0),
        "the scripted rudder reached the UI state"
    );
    assert!(v["heading_deg"].as_f64().unwrap() > 45.0, "the vehicle turned: {v}");
    assert!(v["y_m"].as_f64().unwrap() > 0.5, "to starboard: {v}");
}
