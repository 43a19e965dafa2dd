//! Vehicles whose fields are each in range but make no physical sense together are refused when loaded, naming the
//! fields: never a NaN coefficient, never a simulation that diverges at t = 0.

mod common;

use common::{dorsal, json, stderr};

fn preset_with(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/vehicles/remus100-trakht2019.toml"
    ))
    .unwrap();
    assert!(text.contains(from), "{from}");
    text.replacen(from, to, 1)
}

#[test]
fn inconsistent_vehicles_exit_2_naming_the_fields() {
    let dir = tempfile::tempdir().unwrap();
    for (from, to, needle) in [
        // A hull at the top of its diameter range is fatter than it is long: no prolate spheroid for Xu̇.
        ("diameter_m = 0.191", "diameter_m = 2.0", "hull.diameter_m"),
        // A fin of no span has no lift slope.
        ("span_m = 0.0943 ", "span_m = 1e-300 ", "rudder.span_m"),
        // No axial drag means no thrust (X_prop = −Xuu·u_c²) and no straight-run speed.
        ("axial_cd = 0.2 ", "axial_cd = 0.0 ", "drag.axial_cd"),
    ] {
        let path = dir.path().join("v.toml");
        std::fs::write(&path, preset_with(from, to)).unwrap();
        let p = path.to_str().unwrap();
        for args in [
            vec!["coeffs", "--vehicle", p, "--json"],
            vec!["turn", "--rudder", "10", "--vehicle", p],
        ] {
            let o = dorsal(&args);
            assert_eq!(o.status.code(), Some(2), "{to}: {args:?}: {}", stderr(&o));
            assert!(stderr(&o).contains(needle), "{to}: {}", stderr(&o));
            assert!(o.stdout.is_empty(), "{to}: nothing is printed before the error");
        }
    }
}

#[test]
fn every_preset_is_consistent_and_coeffs_prints_only_finite_numbers() {
    for preset in dorsal::model::vehicle::PRESET_NAMES {
        let o = dorsal(&["coeffs", "--vehicle", preset, "--json"]);
        assert!(o.status.success(), "{preset}: {}", stderr(&o));
        let v = json(&o);
        for (key, value) in v.as_object().unwrap() {
            assert!(
                value.is_f64() || key == "overridden" || key == "fins",
                "{preset}: {key} = {value}"
            );
        }
        for fin in v["fins"].as_array().unwrap() {
            for (key, value) in fin.as_object().unwrap() {
                assert!(
                    value.is_f64() || matches!(key.as_str(), "name" | "erected"),
                    "{preset}: fins.{key} = {value}"
                );
            }
        }
    }
}
