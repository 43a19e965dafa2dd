//! Identification from free-running trials (issue 30, item 3): a small 3-2-1-1 rudder trial of `dorsal trial`
//! recovers `dorsal stability`'s sway–yaw eigenvalues and B within 5 %; the estimate drifts with the trial's amplitude
//! as the model's nonlinearity says; a mirrored trial gives the same model; the bootstrap's 95 % intervals of a
//! record with 1 % noise cover the noise-free estimate in at least 90 % of 40 seeds; bad input exits 2 naming the
//! column, the flag or the reason, and prints nothing.

mod common;

use common::{dorsal, json, stderr};
use dorsal::analysis::stability::Stability;
use dorsal::engine::program::VehicleChoice;
use dorsal::ident::record::{Channel, ColumnMap, Record};
use dorsal::ident::structure::ModelKind;
use dorsal::ident::trial::{TrialInput, TrialSpec};
use dorsal::ident::{identify, IdentSpec, Identification};
use dorsal::maneuvers::zigzag::Plane;
use dorsal::simulator::Simulator;
use nalgebra::Matrix2;

/// The record of a trial of the default vehicle, read back from `dorsal run --csv`'s text.
fn trial_record(spec: &TrialSpec) -> Record {
    let simulator = Simulator::preset("remus100-trakht2019").unwrap();
    let maneuver = spec
        .maneuver(simulator.model(), VehicleChoice::default(), 30.0)
        .unwrap();
    let csv = simulator.run(&maneuver).unwrap().csv();
    let s = IdentSpec::new(ModelKind::Linear, spec.plane);
    Record::from_csv(
        &csv,
        &ColumnMap::default(),
        &s.needed_channels(),
        &s.optional_channels(),
    )
    .unwrap()
}

/// A 3-2-1-1 rudder trial of the default settings (Δt 1 s from 5 s, 300 s at 20 Hz) at `amplitude_deg`.
fn multistep(amplitude_deg: f64) -> Record {
    trial_record(&TrialSpec::new(
        TrialInput::ThreeTwoOneOne,
        Plane::Horizontal,
        amplitude_deg,
    ))
}

/// The linear model identified without a bootstrap.
fn linear(record: &Record) -> Identification {
    let spec = IdentSpec {
        replicates: 0,
        ..IdentSpec::new(ModelKind::Linear, Plane::Horizontal)
    };
    identify(record, &spec).unwrap()
}

/// The default vehicle's sway–yaw eigenvalues (slow first) and B = M⁻¹·b from its linearisation.
fn stability_eigenvalues_and_b() -> ([f64; 2], [f64; 2]) {
    let simulator = Simulator::preset("remus100-trakht2019").unwrap();
    let h = Stability::analyse(simulator.model(), None).unwrap().horizontal;
    let m = simulator.model().mass_matrix();
    let m_h = Matrix2::new(m[(1, 1)], m[(1, 5)], m[(5, 1)], m[(5, 5)]);
    let b = m_h.try_inverse().unwrap() * h.b_h;
    ([h.eigenvalues[0].re, h.eigenvalues[1].re], [b.x, b.y])
}

fn pct(value: f64, reference: f64) -> f64 {
    100.0 * (value - reference).abs() / reference.abs()
}

#[test]
fn a_small_3211_trial_recovers_the_sway_yaw_eigenvalues_and_b_within_5_percent() {
    let (eigenvalues, b) = stability_eigenvalues_and_b();
    let id = linear(&multistep(0.05));
    for k in 0..2 {
        assert_eq!(id.derived.eigenvalues[k][1], 0.0, "real eigenvalues");
        let e = pct(id.derived.eigenvalues[k][0], eigenvalues[k]);
        assert!(
            e < 5.0,
            "eigenvalue {k}: {:?} vs {}: {e:.2}%",
            id.derived.eigenvalues[k],
            eigenvalues[k]
        );
        let e = pct(id.derived.b[k][0], b[k]);
        assert!(e < 5.0, "B[{k}] {} vs {}: {e:.2}%", id.derived.b[k][0], b[k]);
    }
    assert!(id.fit.converged);
    assert!(id.fit.score.nrmse["r"] < 1e-3, "{:?}", id.fit.score.nrmse);
    // Nomoto 2 is the same transfer function r/δ as the linear model: its K, T1 and T2 agree within 5 %.
    let spec = IdentSpec {
        replicates: 0,
        ..IdentSpec::new(ModelKind::Nomoto2, Plane::Horizontal)
    };
    let n2 = identify(&multistep(0.05), &spec).unwrap();
    for (a, b) in [
        (n2.derived.nomoto_k_per_s, id.derived.nomoto_k_per_s),
        (n2.derived.nomoto_t1_s, id.derived.nomoto_t1_s),
        (n2.derived.nomoto_t2_s, id.derived.nomoto_t2_s),
    ] {
        assert!(pct(a.unwrap(), b.unwrap()) < 5.0, "{a:?} vs {b:?}");
    }
}

#[test]
fn the_slow_eigenvalue_drifts_with_the_amplitude_as_the_cross_flow_drag_grows() {
    // The slow sway–yaw mode is nearly neutral (C′ ≈ 3.6e-5): the cross-flow drag's v|v| acts as extra damping
    // that grows with the motion, so a larger trial identifies a faster slow mode; a tiny one converges on the
    // linearisation, and the fast mode barely moves.
    let (eigenvalues, _) = stability_eigenvalues_and_b();
    let slow: Vec<f64> = [0.005, 0.05, 0.5, 2.0]
        .iter()
        .map(|&a| linear(&multistep(a)).derived.eigenvalues[0][0])
        .collect();
    assert!(
        pct(slow[0], eigenvalues[0]) < 1.0,
        "±0.005°: {} vs {}",
        slow[0],
        eigenvalues[0]
    );
    assert!(slow.windows(2).all(|w| w[1] < w[0]), "faster with amplitude: {slow:?}");
    assert!(slow[3] / eigenvalues[0] > 1.5, "±2°: {} vs {}", slow[3], eigenvalues[0]);
    let fast = linear(&multistep(2.0)).derived.eigenvalues[1][0];
    assert!(
        pct(fast, eigenvalues[1]) < 5.0,
        "fast at ±2°: {fast} vs {}",
        eigenvalues[1]
    );
}

#[test]
fn a_mirrored_record_identifies_the_same_model() {
    // A record mirrored port–starboard (−δ, −v, −r, −ψ: the symmetric vehicle's response to the mirrored trial)
    // identifies the same A and B: the estimator is odd in its signals, the constants c flip with them.
    let record = multistep(0.5);
    let plus = linear(&record);
    let flipped = Record::new(
        record.time_s().to_vec(),
        [Channel::Sway, Channel::YawRate, Channel::Rudder, Channel::Heading]
            .iter()
            .map(|&c| (c, record.channel(c).unwrap().iter().map(|v| -v).collect()))
            .collect(),
    )
    .unwrap();
    let minus = linear(&flipped);
    for (row_p, row_m) in plus.derived.a.iter().zip(&minus.derived.a) {
        for (p, m) in row_p.iter().zip(row_m) {
            assert!((p - m).abs() < 1e-6 * p.abs().max(1e-3), "A {p} vs {m}");
        }
    }
    for (p, m) in plus.derived.b.iter().zip(&minus.derived.b) {
        assert!((p[0] - m[0]).abs() < 1e-6 * p[0].abs(), "B {p:?} vs {m:?}");
    }
}

#[test]
fn with_1_percent_noise_the_95_percent_intervals_cover_the_noise_free_estimate_in_90_percent_of_40_seeds() {
    let clean = multistep(0.05);
    let truth = linear(&clean).derived;
    let spec = IdentSpec::new(ModelKind::Linear, Plane::Horizontal);
    let names = ["slow eigenvalue", "fast eigenvalue", "B_v", "B_r", "K", "T"];
    let mut covered = [0usize; 6];
    let mut widths = [0.0; 6];
    for seed in 0..40 {
        let id = identify(&clean.with_noise(0.01, seed), &spec).unwrap();
        let i = id.intervals.as_ref().unwrap();
        let checks = [
            (truth.eigenvalues[0][0], i.eigenvalues_interval[0][0]),
            (truth.eigenvalues[1][0], i.eigenvalues_interval[1][0]),
            (truth.b[0][0], i.b_interval[0][0]),
            (truth.b[1][0], i.b_interval[1][0]),
            (truth.nomoto_k_per_s.unwrap(), i.nomoto_k_per_s_interval.unwrap()),
            (truth.nomoto_t_s.unwrap(), i.nomoto_t_s_interval.unwrap()),
        ];
        for (k, (value, [lo, hi])) in checks.into_iter().enumerate() {
            covered[k] += usize::from(lo <= value && value <= hi);
            widths[k] += (hi - lo) / value.abs() / 40.0;
        }
    }
    eprintln!("covered {covered:?} of 40; mean relative widths {widths:?}");
    for k in 0..6 {
        assert!(
            covered[k] >= 36,
            "{}: covered in {}/40 seeds (mean relative width {:.2e})",
            names[k],
            covered[k],
            widths[k]
        );
    }
}

/// Writes a trial's CSV (with a few columns rewritten by `edit`) to a temporary file.
fn csv_file(dir: &tempfile::TempDir, name: &str, edit: impl Fn(&str) -> String) -> String {
    let simulator = Simulator::preset("remus100-trakht2019").unwrap();
    let spec = TrialSpec::new(TrialInput::ThreeTwoOneOne, Plane::Horizontal, 0.05);
    let maneuver = spec
        .maneuver(simulator.model(), VehicleChoice::default(), 30.0)
        .unwrap();
    let csv = simulator.run(&maneuver).unwrap().csv();
    let path = dir.path().join(name);
    std::fs::write(&path, edit(&csv)).unwrap();
    path.to_string_lossy().into_owned()
}

#[test]
fn the_command_line_designs_a_trial_identifies_it_and_keeps_the_stability_keys() {
    let dir = tempfile::tempdir().unwrap();
    let out = dorsal(&["trial", "--input", "3211", "--amplitude", "0.05"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let maneuver = dir.path().join("trial.toml");
    std::fs::write(&maneuver, &out.stdout).unwrap();
    let csv = dir.path().join("trial.csv");
    let run = dorsal(&["run", maneuver.to_str().unwrap(), "--csv", csv.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
    let id = json(&dorsal(&[
        "identify",
        csv.to_str().unwrap(),
        "--model",
        "linear",
        "--bootstrap",
        "20",
        "--json",
    ]));
    let stability = json(&dorsal(&["stability", "--json"]));
    for k in 0..2 {
        let value = id["eigenvalues"][k][0].as_f64().unwrap();
        let reference = stability["horizontal"]["eigenvalues"][k][0].as_f64().unwrap();
        assert!(pct(value, reference) < 5.0, "{value} vs {reference}");
        let [lo, hi] = [0, 1].map(|j| id["eigenvalues_interval"][k][0][j].as_f64().unwrap());
        assert!(lo <= value && value <= hi);
    }
    for key in [
        "nomoto_K_per_s",
        "nomoto_T_s",
        "nomoto_T1_s",
        "nomoto_T2_s",
        "nomoto_T3_s",
    ] {
        assert!(id[key].is_f64(), "{key}");
        assert!(id[format!("{key}_interval")][1].is_f64(), "{key}_interval");
    }
    assert_eq!(id["A"].as_array().unwrap().len(), 2);
    assert_eq!(id["B"][1].as_array().unwrap().len(), 1);
    assert_eq!(id["correlation"].as_array().unwrap().len(), 8);
    assert!(id["condition_number"].as_f64().unwrap() > 1.0);
    // A second trial scores the model; a PRBS trial is designed too.
    let prbs = dorsal(&[
        "trial",
        "--input",
        "prbs",
        "--amplitude",
        "0.05",
        "--step",
        "2",
        "--duration",
        "120",
    ]);
    assert!(prbs.status.success(), "{}", stderr(&prbs));
    std::fs::write(&maneuver, &prbs.stdout).unwrap();
    let prbs_csv = dir.path().join("prbs.csv");
    assert!(
        dorsal(&["run", maneuver.to_str().unwrap(), "--csv", prbs_csv.to_str().unwrap()])
            .status
            .success()
    );
    let validated = json(&dorsal(&[
        "identify",
        csv.to_str().unwrap(),
        "--model",
        "nomoto1",
        "--bootstrap",
        "0",
        "--validate",
        prbs_csv.to_str().unwrap(),
        "--json",
    ]));
    let nrmse = &validated["validation"]["nrmse"];
    assert!(
        nrmse["r"].as_f64().unwrap() < 0.2 && nrmse["psi"].as_f64().unwrap() < 0.5,
        "{nrmse}"
    );
    assert!(validated.get("eigenvalues_interval").is_none());
}

#[test]
fn bad_input_to_identify_and_trial_exits_2_naming_the_column_the_flag_or_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let good = csv_file(&dir, "good.csv", str::to_string);
    // Replaces one cell of a data row (row 1 = the first after the header) in the column `name`.
    let set_cell = |text: &str, row: usize, name: &str, value: &str| -> String {
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        let index = lines[0].split(',').position(|h| h == name).unwrap();
        let mut cells: Vec<String> = lines[row].split(',').map(str::to_string).collect();
        cells[index] = value.to_string();
        lines[row] = cells.join(",");
        lines.join("\n")
    };
    let no_r = csv_file(&dir, "no_r.csv", |t| t.replacen("r_deg_s", "yaw", 1));
    let nan = csv_file(&dir, "nan.csv", |t| set_cell(t, 40, "v_m_s", "NaN"));
    let text = csv_file(&dir, "text.csv", |t| set_cell(t, 41, "rudder_deg", "abc"));
    let back = csv_file(&dir, "back.csv", |t| set_cell(t, 50, "time_s", "1.0"));
    let short = csv_file(&dir, "short.csv", |t| t.lines().take(20).collect::<Vec<_>>().join("\n"));
    let flat = csv_file(&dir, "flat.csv", |t| {
        let mut out = t.to_string();
        for row in 1..=t.lines().count() - 1 {
            out = set_cell(&out, row, "rudder_deg", "0");
        }
        out
    });
    let missing = dir.path().join("absent.csv").to_string_lossy().into_owned();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["identify", &no_r, "--model", "linear"],
            "column 'r_deg_s' (r, the yaw rate)",
        ),
        (
            vec!["identify", &good, "--model", "linear", "--column", "r=yaw_deg_s"],
            "column 'yaw_deg_s'",
        ),
        (
            vec!["identify", &good, "--model", "linear", "--column", "r=r_deg_s:grad"],
            "unknown unit 'grad'",
        ),
        (
            vec!["identify", &good, "--model", "linear", "--column", "rate=r_deg_s"],
            "unknown channel 'rate'",
        ),
        (
            vec!["identify", &no_r, "--model", "linear", "--column", "r=yaw"],
            "its unit is not in its name",
        ),
        (
            vec!["identify", &nan, "--model", "linear"],
            "row 40, column 'v_m_s': not a finite number",
        ),
        (
            vec!["identify", &text, "--model", "linear"],
            "row 41, column 'rudder_deg': 'abc' is not a number",
        ),
        (vec!["identify", &back, "--model", "linear"], "time does not increase"),
        (vec!["identify", &short, "--model", "linear"], "19 samples: at least 30"),
        (
            vec!["identify", &flat, "--model", "nomoto1"],
            "the rudder does not excite the yaw dynamics",
        ),
        (vec!["identify", &missing, "--model", "linear"], "absent.csv"),
        (
            vec!["identify", &good, "--model", "nomoto1", "--plane", "vertical"],
            "--plane vertical",
        ),
        (
            vec!["identify", &good, "--model", "linear", "--bootstrap", "20000"],
            "--bootstrap 20000",
        ),
        (
            vec!["identify", &good, "--model", "linear", "--confidence", "1.5"],
            "--confidence 1.5",
        ),
        (
            vec!["identify", &good, "--model", "linear", "--noise", "2"],
            "--noise 2",
        ),
        (vec!["identify", &good, "--model", "arx"], "--model"),
        (
            vec!["identify", &good, "--model", "linear", "--validate", &flat],
            "--validate",
        ),
        (vec!["trial", "--input", "3211", "--amplitude", "40"], "--amplitude 40"),
        (
            vec!["trial", "--input", "3211", "--amplitude", "1", "--duration", "10"],
            "--duration 10",
        ),
        (
            vec!["trial", "--input", "prbs", "--amplitude", "1", "--bits", "11"],
            "--bits 11",
        ),
        (
            vec!["trial", "--input", "3211", "--amplitude", "1", "--step", "0.01"],
            "--step 0.01",
        ),
        (
            vec![
                "trial",
                "--input",
                "3211",
                "--amplitude",
                "1",
                "--plane",
                "vertical",
                "--dof",
                "3",
            ],
            "--dof",
        ),
        (vec!["trial", "--input", "steps", "--amplitude", "1"], "--input"),
    ];
    for (args, expected) in cases {
        let out = dorsal(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(expected), "{args:?}: {}", stderr(&out));
        assert!(out.stdout.is_empty(), "{args:?} printed something");
        assert!(!stderr(&out).contains("panicked"), "{args:?}");
    }
}
