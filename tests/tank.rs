//! The virtual towing tank (issue 30, item 1): static tests and the rotating arm recover the model's linear
//! derivatives (`dorsal stability`'s) within 0.5 %, bare and with the fin at three positions; the PMM inside the
//! accurate envelope recovers the damping derivatives within 1 % and the added masses (`dorsal coeffs`'s) within
//! 2 %; the two conventions differ by the rigid body's terms; bad settings are refused, naming the flag.

mod common;

use common::{dorsal, json, stderr};
use dorsal::analysis::stability::Stability;
use dorsal::model::motion::Model;
use dorsal::model::vehicle::Vehicle;
use dorsal::tank::dynamometer::Convention;
use dorsal::tank::{run_tank, TankSpec, TankTest};

fn vehicles() -> Vec<(String, Vehicle)> {
    let mut all = vec![("bare".to_string(), Vehicle::default_remus())];
    for x in [-0.4, 0.0, 0.3] {
        all.push((format!("fin at x = {x} m"), common::fin_at(x, None)));
    }
    all
}

#[test]
fn static_tests_and_the_arm_recover_the_stability_derivatives_within_half_a_percent() {
    for (label, vehicle) in vehicles() {
        let model = Model::new(&vehicle).unwrap();
        let d = Stability::analyse(&model, None).unwrap().derivatives;
        let expected = [
            (TankTest::StaticDrift, [("Y_v", d.Y_v), ("N_v", d.N_v)]),
            (TankTest::RotatingArm, [("Y_r", d.Y_r), ("N_r", d.N_r)]),
            (
                TankTest::StaticRudder,
                [("Y_delta_r", d.Y_delta_r), ("N_delta_r", d.N_delta_r)],
            ),
            (TankTest::StaticPitch, [("Z_w", d.Z_w), ("M_w", d.M_w)]),
            (
                TankTest::StaticSternPlanes,
                [("Z_delta_s", d.Z_delta_s), ("M_delta_s", d.M_delta_s)],
            ),
        ];
        for (test, pairs) in expected {
            let spec = TankSpec {
                convention: Convention::Stability,
                ..TankSpec::new(test)
            };
            let report = run_tank(&model, &spec).unwrap();
            for (name, stability) in pairs {
                let measured = report.derivatives[name];
                let error = (measured.value - stability).abs() / stability.abs();
                // The acceptance is 0.5 %; the fit reaches about 1e-8 relative, so a bias (such as a surge speed that
                // moves with the swept angle) shows.
                assert!(
                    error < 1e-4,
                    "{label} {}: {name} {} against {stability}",
                    test.key(),
                    measured.value
                );
                assert_eq!(
                    measured.model, stability,
                    "{label} {name}: the model column is stability's"
                );
            }
        }
    }
}

#[test]
fn the_hydrodynamic_reading_leaves_out_the_rigid_bodys_centripetal_terms() {
    // Y_r of the tank (hydrodynamic) = stability's Y_r + m·u0 (reference: the rigid body's −m·u·r).
    let vehicle = Vehicle::default_remus();
    let model = Model::new(&vehicle).unwrap();
    let arm = |convention| {
        let spec = TankSpec {
            convention,
            ..TankSpec::new(TankTest::RotatingArm)
        };
        run_tank(&model, &spec).unwrap()
    };
    let (hydro, stab) = (arm(Convention::Hydrodynamic), arm(Convention::Stability));
    let m_u0 = vehicle.mass.weight_n / vehicle.environment.gravity_m_s2 * hydro.speed_m_s;
    let gap = hydro.derivatives["Y_r"].value - stab.derivatives["Y_r"].value;
    assert!((gap - m_u0).abs() < 1e-3 * m_u0, "Y_r gap {gap} against m·u0 {m_u0}");
    assert!(hydro.derivatives["Y_r"].error_pct.abs() < 0.5);
    // The drift's Y_v has no rigid-body term: the two conventions agree.
    let drift = |convention| {
        let spec = TankSpec {
            convention,
            ..TankSpec::new(TankTest::StaticDrift)
        };
        run_tank(&model, &spec).unwrap().derivatives["Y_v"].value
    };
    let (h, s) = (drift(Convention::Hydrodynamic), drift(Convention::Stability));
    assert!((h - s).abs() < 1e-9 * s.abs(), "{h} {s}");
}

#[test]
fn the_pmm_inside_the_envelope_recovers_damping_and_added_mass() {
    for (label, vehicle) in vehicles() {
        let model = Model::new(&vehicle).unwrap();
        let a = model.coefficients.added_mass;
        let d = Stability::analyse(&model, None).unwrap().derivatives;
        let cases = [
            (
                TankTest::PureSway,
                [("Y_v", d.Y_v), ("N_v", d.N_v)],
                [("Yvdot", a.y_vdot), ("Nvdot", a.n_vdot)],
            ),
            (
                TankTest::PureYaw,
                [("Y_r", d.Y_r), ("N_r", d.N_r)],
                [("Yrdot", a.y_rdot), ("Nrdot", a.n_rdot)],
            ),
            (
                TankTest::PureHeave,
                [("Z_w", d.Z_w), ("M_w", d.M_w)],
                [("Zwdot", a.z_wdot), ("Mwdot", a.m_wdot)],
            ),
            (
                TankTest::PurePitch,
                [("Z_q", d.Z_q), ("M_q", d.M_q)],
                [("Zqdot", a.z_qdot), ("Mqdot", a.m_qdot)],
            ),
        ];
        for (test, damping, added) in cases {
            let spec = TankSpec {
                convention: Convention::Stability,
                ..TankSpec::new(test)
            };
            let report = run_tank(&model, &spec).unwrap();
            for (name, expected) in damping {
                let got = report.derivatives[name].value;
                assert!(
                    (got - expected).abs() < 0.01 * expected.abs(),
                    "{label} {}: {name} {got} against {expected}",
                    test.key()
                );
            }
            for (name, expected) in added {
                let got = report.derivatives[name].value;
                assert!(
                    (got - expected).abs() < 0.02 * expected.abs(),
                    "{label} {}: {name} {got} against {expected}",
                    test.key()
                );
            }
        }
    }
}

#[test]
fn a_drift_to_port_mirrors_a_drift_to_starboard_and_a_wide_sweep_bends_the_fit() {
    let model = Model::new(&Vehicle::default_remus()).unwrap();
    let report = run_tank(&model, &TankSpec::new(TankTest::StaticDrift)).unwrap();
    let r = &report.readings;
    let n = r.len();
    for k in 0..n / 2 {
        let (port, starboard) = (&r[k], &r[n - 1 - k]);
        assert_eq!(port.condition, -starboard.condition);
        assert!(
            (port.loads[1] + starboard.loads[1]).abs() < 1e-9,
            "Y at ±{}°",
            starboard.condition
        );
        assert!((port.loads[5] + starboard.loads[5]).abs() < 1e-9);
    }
    // ±15° of drift: the cross-flow drag's v|v| and the fins' curvature leave a larger residual.
    let wide = TankSpec {
        range: Some(15.0),
        ..TankSpec::new(TankTest::StaticDrift)
    };
    assert!(run_tank(&model, &wide).unwrap().residual_rms > 10.0 * report.residual_rms);
}

#[test]
fn the_command_line_reports_derivatives_beside_dorsal_stability() {
    let out = dorsal(&["tank", "static-drift", "--convention", "stability", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let tank = json(&out);
    let stability = json(&dorsal(&["stability", "--json"]));
    for name in ["Y_v", "N_v"] {
        let d = &tank["derivatives"][name];
        let model = stability["derivatives"][name].as_f64().unwrap();
        assert_eq!(d["model"].as_f64().unwrap(), model, "{name}");
        let value = d["value"].as_f64().unwrap();
        assert!(
            (value - model).abs() < 0.005 * model.abs(),
            "{name}: {value} against {model}"
        );
        for key in ["std_error", "error_pct"] {
            assert!(d[key].is_number(), "{name}.{key}");
        }
    }
    assert_eq!(tank["test"], "static-drift");
    assert_eq!(tank["convention"], "stability");
    // The PMM's added masses beside `dorsal coeffs`.
    let pmm = json(&dorsal(&["tank", "pure-sway", "--json"]));
    let coeffs = json(&dorsal(&["coeffs", "--json"]));
    let yvdot = pmm["derivatives"]["Yvdot"]["value"].as_f64().unwrap();
    let text = coeffs.to_string();
    assert!(text.contains("Yvdot"), "coeffs names Yvdot");
    assert!(yvdot < 0.0 && pmm["frequency_hz"].as_f64().unwrap() == 0.025);
    // The readings as CSV: one row per condition.
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("drift.csv");
    let out = dorsal(&["tank", "static-drift", "--csv", csv.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 22);
    assert!(text.starts_with("t_s,condition,X_n,Y_n,"));
    // And as a recording.
    let rrd = dir.path().join("yaw.rrd");
    let out = dorsal(&["tank", "pure-yaw", "--rrd", rrd.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(std::fs::metadata(&rrd).unwrap().len() > 1000);
}

#[test]
fn bad_settings_are_refused_naming_the_flag_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, rrd) = (dir.path().join("out.csv"), dir.path().join("out.rrd"));
    let (csv, rrd) = (csv.to_str().unwrap(), rrd.to_str().unwrap());
    for (args, flag) in [
        (vec!["tank", "pure-sway", "--frequency", "0"], "--frequency"),
        (vec!["tank", "static-drift", "--drift", "2"], "--drift"),
        (vec!["tank", "rotating-arm", "--drift", "30"], "--drift"),
        (vec!["tank", "rotating-arm", "--drift", "0"], "--drift"),
        (vec!["tank", "pure-sway", "--frequency", "1e300"], "--frequency"),
        (vec!["tank", "pure-sway", "--amplitude", "NaN"], "--amplitude"),
        (vec!["tank", "pure-heave", "--amplitude", "2"], "--amplitude"),
        (vec!["tank", "pure-yaw", "--cycles", "0"], "--cycles"),
        (vec!["tank", "static-drift", "--range", "25"], "--range"),
        (vec!["tank", "rotating-arm", "--range", "3"], "--range"),
        (vec!["tank", "static-drift", "--points", "3"], "--points"),
        (vec!["tank", "static-fin", "--no-dorsal"], "dorsal fin"),
        (vec!["tank", "static-drift", "--speed", "20"], "--speed"),
        (vec!["tank", "towing"], "towing"),
    ] {
        let mut all = args.clone();
        all.extend(["--csv", csv, "--rrd", rrd]);
        let out = dorsal(&all);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let message = stderr(&out);
        assert!(message.contains(flag), "{args:?}: {message}");
        assert!(!message.contains("panicked"), "{message}");
        assert!(!std::path::Path::new(csv).exists(), "{args:?} wrote its CSV");
        assert!(!std::path::Path::new(rrd).exists(), "{args:?} wrote its recording");
    }
}

#[test]
fn a_pmm_derivatives_error_depends_on_the_velocity_amplitude_alone_and_grows_with_it() {
    // The model is quasi-steady: pure sway at (a, f) and (a/2, 2f) has one velocity amplitude aω and one error; the
    // error of Y_v grows with aω (the cross-flow drag's v|v|), passes 5 % near v′ = aω/U ≈ 0.02, and the fin's
    // linear lift makes it a smaller share of the force (the report's amplitude study).
    let bare = Model::new(&Vehicle::default_remus()).unwrap();
    let finned = Model::new(&common::fin_at(0.15, None)).unwrap();
    let error = |model: &Model, a: f64, f: f64| {
        let spec = TankSpec {
            amplitude_m: Some(a),
            frequency_hz: Some(f),
            ..TankSpec::new(TankTest::PureSway)
        };
        run_tank(model, &spec).unwrap().derivatives["Y_v"].error_pct
    };
    let (one, other) = (error(&bare, 0.1, 0.0125), error(&bare, 0.05, 0.025));
    assert!((one - other).abs() < 1e-6, "{one} vs {other}");
    let growing: Vec<f64> = [0.01, 0.05, 0.1, 0.2]
        .iter()
        .map(|&a| error(&bare, a, 0.025).abs())
        .collect();
    assert!(growing.windows(2).all(|w| w[1] > w[0]), "{growing:?}");
    assert!(
        growing[2] < 5.0 && growing[3] > 5.0,
        "5 % between v′ 0.011 and 0.022: {growing:?}"
    );
    assert!(error(&finned, 0.2, 0.025).abs() < growing[3]);
}

#[test]
fn the_rotating_arm_at_a_drift_measures_the_models_slopes_there_and_its_cross_terms_are_even_in_beta() {
    let model = Model::new(&common::fin_at(0.15, None)).unwrap();
    let at = |drift: f64| {
        let spec = TankSpec {
            drift_deg: Some(drift),
            ..TankSpec::new(TankTest::RotatingArm)
        };
        run_tank(&model, &spec).unwrap().derivatives
    };
    let (port, starboard) = (at(-3.0), at(3.0));
    for name in ["Y_r", "N_r", "Y_r_abs_v", "N_r_abs_v"] {
        let (p, s) = (&port[name], &starboard[name]);
        assert!(s.error_pct.abs() < 0.01, "{name}: {s:?}");
        assert!(
            (p.value - s.value).abs() < 1e-6 * s.value.abs(),
            "{name}: {} vs {}",
            p.value,
            s.value
        );
    }
    // The drift steepens the yaw moment's slope: the cross-flow drag along the hull grows with |v|.
    let straight = run_tank(&model, &TankSpec::new(TankTest::RotatingArm))
        .unwrap()
        .derivatives;
    assert!(starboard["N_r"].value < straight["N_r"].value);
    let refused = TankSpec {
        drift_deg: Some(2.0),
        ..TankSpec::new(TankTest::StaticDrift)
    };
    assert!(run_tank(&model, &refused).is_err());
}

/// `dorsal tank waves` (issue 33): the REMUS held in beam seas heaves by ρ·g·k·V·A·e^(−kz), V the volume
/// `dorsal coeffs --json` reports, within 1 %, and its 2 m / 4 m ratio is e^(−2k); the CSV holds whole periods.
#[test]
fn the_wave_test_heaves_the_held_remus_by_the_closed_form_and_refuses_a_wave_that_cannot_be() {
    let coeffs = json(&dorsal(&["coeffs", "--json"]));
    let volume = coeffs["volume"]
        .as_f64()
        .or_else(|| coeffs["volume"]["value"].as_f64())
        .expect("volume");
    let at = |depth: &str| {
        json(&dorsal(&[
            "tank",
            "waves",
            "--height",
            "1",
            "--period",
            "6",
            "--direction",
            "90",
            "--depth",
            depth,
            "--json",
        ]))
    };
    let (two, four) = (at("2"), at("4"));
    let k = two["wavenumber_rad_m"].as_f64().unwrap();
    assert!(
        (k - std::f64::consts::TAU.powi(2) / (36.0 * 9.81)).abs() < 1e-12,
        "deep water: k = ω²/g"
    );
    let expected = 1025.0 * 9.81 * k * volume * 0.5 * (-2.0 * k).exp();
    let fk = two["froude_krylov_heave_n"].as_f64().unwrap();
    assert!((fk / expected - 1.0).abs() < 0.01, "{fk} vs {expected}");
    let ratio = four["froude_krylov_heave_n"].as_f64().unwrap() / fk;
    assert!((ratio / (-2.0 * k).exp() - 1.0).abs() < 0.01, "{ratio}");
    for key in [
        "heave_force_amplitude_n",
        "pitch_moment_amplitude_nm",
        "surge_force_amplitude_n",
        "sway_force_amplitude_n",
    ] {
        assert!(two[key].as_f64().is_some(), "{key}: {two}");
    }
    // Beam seas: the wave pushes sideways, the long-wave diffraction adds the added mass (near ρV again).
    assert!(two["surge_force_amplitude_n"].as_f64().unwrap() < 1e-6 * fk);
    let both = two["heave_force_amplitude_n"].as_f64().unwrap();
    assert!(both > 1.8 * fk && both < 2.1 * fk, "{both} vs {fk}");
    // The reference's exact spheroid (Lamb's added mass on its strips): 28.0 N/m Froude–Krylov and 54.5 N/m with
    // diffraction at 2 m in a 6 s head sea.
    let spheroid = json(&dorsal(&[
        "tank",
        "waves",
        "--height",
        "2",
        "--spheroid",
        "0.8077,0.0959",
        "--json",
    ]));
    let heave = |key: &str| spheroid[key].as_f64().unwrap();
    assert!((heave("froude_krylov_heave_n") - 28.0).abs() < 0.06, "{spheroid}");
    assert!((heave("heave_force_amplitude_n") - 54.5).abs() < 0.1, "{spheroid}");
    // The text through the one formatter: a tiny height in significant digits, not 300 of them.
    let text = dorsal(&["tank", "waves", "--height", "1e-300"]);
    assert!(
        String::from_utf8_lossy(&text.stdout).starts_with("waves: H = 1e-300 m, T = 6 s"),
        "{}",
        stderr(&text)
    );
    // The CSV: the channels and 3 periods at 40 readings a period.
    let csv = dorsal(&["tank", "waves", "--csv", "-"]);
    let text = String::from_utf8_lossy(&csv.stdout);
    assert!(text.starts_with("time_s,elevation_m,froude_krylov_X_n"), "{text}");
    assert_eq!(text.lines().count(), 1 + 121);
    for (args, flag) in [
        (vec!["tank", "waves", "--height", "-1"], "--height -1"),
        (vec!["tank", "waves", "--period", "0"], "--period 0"),
        (vec!["tank", "waves", "--height", "1", "--period", "2"], "too steep"),
        (vec!["tank", "waves", "--direction", "nan"], "--direction"),
        (vec!["tank", "waves", "--depth", "0.05"], "--depth 0.05"),
        (vec!["tank", "waves", "--water-depth", "2"], "--water-depth 2"),
        (vec!["tank", "waves", "--speed", "1"], "--speed"),
        (vec!["tank", "static-drift", "--height", "1"], "--height"),
        (vec!["tank", "waves", "--spheroid", "0.1,0.2"], "--spheroid 0.1,0.2"),
        (vec!["tank", "waves", "--spheroid", "0.8"], "--spheroid"),
        (vec!["tank", "static-drift", "--spheroid", "0.8,0.1"], "--spheroid"),
    ] {
        let o = dorsal(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(flag), "{args:?}: {}", stderr(&o));
    }
}
