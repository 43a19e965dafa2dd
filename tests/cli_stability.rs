//! `dorsal stability`, `sensitivity`, `uncertainty` and `coeffs` overrides from the command line: contract keys, rows
//! per point, and bad input (exit 2 naming it).

mod common;

use common::{dorsal, json, stderr};

#[test]
fn stability_prints_the_contract_keys() {
    let o = dorsal(&["stability", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert!(v["speed_m_s"].as_f64().unwrap() > 1.0);
    let h = &v["horizontal"];
    for key in [
        "eigenvalues",
        "time_constants_s",
        "criterion",
        "stable",
        "neutral_point_x_m",
        "nomoto_K_per_s",
        "nomoto_T_s",
        "nomoto_T1_s",
        "nomoto_T2_s",
        "nomoto_T3_s",
    ] {
        assert!(!h[key].is_null(), "horizontal.{key}");
    }
    assert_eq!(
        h["eigenvalues"].as_array().unwrap()[0].as_array().unwrap().len(),
        2,
        "[re, im]"
    );
    for key in ["eigenvalues", "criterion", "stable"] {
        assert!(!v["vertical"][key].is_null(), "vertical.{key}");
    }
    assert_eq!(v["six_dof"]["eigenvalues"].as_array().unwrap().len(), 8);
    assert_eq!(v["six_dof"]["modes"].as_array().unwrap().len(), 8);
    for key in [
        "Y_v",
        "Y_r",
        "N_v",
        "N_r",
        "Y_delta_r",
        "N_delta_r",
        "Z_w",
        "Z_q",
        "M_w",
        "M_q",
        "Y_v_prime",
    ] {
        assert!(v["derivatives"][key].is_f64(), "derivatives.{key}");
    }
}

#[test]
fn stability_axes_give_one_csv_row_per_point() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("locus.csv");
    let o = dorsal(&[
        "stability",
        "--dorsal-x",
        "-0.2:0.2:0.1",
        "--dorsal-area",
        "0.005,0.01",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1 + 5 * 2);
    assert!(text.starts_with("dorsal_deployed,dorsal_x_m,"));
}

#[test]
fn bad_stability_study_input_exits_2_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, extra: &str| {
        let path = dir.path().join(name);
        let base = dorsal_preset_text();
        std::fs::write(&path, format!("{base}\n{extra}")).unwrap();
        path.to_str().unwrap().to_string()
    };
    let unknown_override = write("o.toml", "[coefficients]\nYfoo = 1.0\n");
    let reduction_override = write("r.toml", "[coefficients]\nNvv = 1.0\n");
    let spread_file = dir.path().join("u.toml");
    std::fs::write(
        &spread_file,
        "[uncertainty]\n\"drag.axial_cd\" = { distribution = \"normal\", spread_pct = -5.0, source = \"assumed\" }\n",
    )
    .unwrap();
    let unknown_input = dir.path().join("v.toml");
    std::fs::write(
        &unknown_input,
        "[uncertainty]\n\"drag.foo\" = { distribution = \"normal\", spread_pct = 5.0, source = \"assumed\" }\n",
    )
    .unwrap();
    let spread = spread_file.to_str().unwrap();
    let input = unknown_input.to_str().unwrap();
    for (args, needle) in [
        (vec!["coeffs", "--vehicle", &unknown_override], "coefficients.Yfoo"),
        (vec!["coeffs", "--vehicle", &reduction_override], "coefficients.Nvv"),
        (
            vec!["uncertainty", "--samples", "10", "--uncertainty", spread],
            "drag.axial_cd.spread_pct",
        ),
        (
            vec!["uncertainty", "--samples", "10", "--uncertainty", input],
            "uncertainty.drag.foo",
        ),
        (vec!["uncertainty", "--samples", "0"], "--samples"),
        (vec!["stability", "--speed", "0.01"], "--speed"),
        (vec!["stability", "--speed", "-1"], "--speed"),
        (vec!["sensitivity", "--step", "50"], "--step"),
        (vec!["sensitivity", "--rudder", "0"], "--rudder"),
    ] {
        let o = dorsal(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
    }
}

fn dorsal_preset_text() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/vehicles/remus100-trakht2019.toml"
    ))
    .unwrap()
    .replace("[uncertainty]", "[ignored_uncertainty]")
    .split("[ignored_uncertainty]")
    .next()
    .unwrap()
    .to_string()
}

#[test]
fn overrides_are_marked_and_sensitivity_and_uncertainty_print_their_keys() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cfd.toml");
    std::fs::write(
        &path,
        format!("{}\n[coefficients]\nYvdot = -40.0\n", dorsal_preset_text()),
    )
    .unwrap();
    let o = dorsal(&["coeffs", "--vehicle", path.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["Yvdot"].as_f64(), Some(-40.0));
    assert_eq!(v["overridden"], serde_json::json!(["Yvdot"]));

    let o = dorsal(&["sensitivity", "--maneuver", "stability", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["outputs"], serde_json::json!(["slow_eigenvalue_per_s", "criterion"]));
    let first = &v["inputs"][0];
    assert!(first["name"].is_string() && first["kind"].is_string() && first["value"].is_f64());
    assert!(first["elasticity"]["criterion"].is_f64());
    assert!(v["inputs"]
        .as_array()
        .unwrap()
        .iter()
        .any(|i| i["name"] == "drag.hull_crossflow_cd"));
    assert!(v["inputs"]
        .as_array()
        .unwrap()
        .iter()
        .any(|i| i["kind"] == "coefficient"));

    let o = dorsal(&["uncertainty", "--samples", "40", "--seed", "3", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["samples"], 40);
    for key in ["p05", "median", "p95"] {
        assert!(v["fin_gain_pct"]["yaw_rate_deg_s"][key].is_f64(), "{key}");
    }
    assert_eq!(
        json(&dorsal(&["uncertainty", "--samples", "40", "--seed", "3", "--json"])),
        v
    );
}
