//! Helpers shared by the tests: run the built binary and read its output; the vehicles the tests set up again and
//! again (the finned vehicle of the thesis's figures: the fin at x = 0.15 m, and the same fin turned to −10°).
#![allow(dead_code)]

use std::process::{Command, Output};

/// Runs `dorsal` with these arguments.
pub fn dorsal(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dorsal"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// The standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// The standard output as JSON, after checking that the run succeeded.
pub fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "failed: {}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("stdout is JSON")
}

/// The default vehicle with its dorsal fin erected at x = 0.15 m (its file's area and angle).
pub fn finned_vehicle() -> dorsal::model::vehicle::Vehicle {
    fin_at(0.15, None)
}

/// The default vehicle with its dorsal fin erected at x = 0.15 m and turned to −10° (the counter-rotated fin).
pub fn counter_rotated_fin_vehicle() -> dorsal::model::vehicle::Vehicle {
    fin_at(0.15, Some(-10.0))
}

/// The default vehicle with its dorsal fin erected at `x_m`, at `angle_deg` (None: its file's angle).
pub fn fin_at(x_m: f64, angle_deg: Option<f64>) -> dorsal::model::vehicle::Vehicle {
    dorsal::model::vehicle::DorsalOverride {
        x_m: Some(x_m),
        angle_deg,
        ..Default::default()
    }
    .apply(&dorsal::model::vehicle::Vehicle::default_remus())
    .expect("the fin at this station is in range")
}

/// egui's input for a window of `width × height` points.
#[cfg(feature = "viewer")]
pub fn screen(width: u32, height: u32) -> egui::RawInput {
    egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(width as f32, height as f32),
        )),
        ..Default::default()
    }
}
