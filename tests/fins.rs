//! The fin designer's model (issue 31): a fin's planform (span, chords, sweep) sets its lift slope, its centre of
//! pressure and its added mass; a ventral (anal) fin below the hull pairs with the dorsal fin, cancelling its roll
//! moment and doubling its derivative increments; bad fins are refused naming the flag or field.

use dorsal::model::motion::Model;
use dorsal::model::table::FinEntry;
use dorsal::model::vehicle::{DorsalOverride, PlanformChange, Vehicle, VentralOverride};
use dorsal::model::Planform;

mod common;

use common::{dorsal, json, stderr};

/// Eq. 61 with the double-fin aspect ratio 2b²/S (eq. 62), written out here.
fn eq61(span_m: f64, area_m2: f64) -> f64 {
    let pi = std::f64::consts::PI;
    1.0 / (1.0 / (2.0 * pi * 0.9) + 1.0 / (pi * 2.0 * span_m * span_m / area_m2))
}

/// The default vehicle with its dorsal fin erected at 0.15 m and these planform changes.
fn shaped(area_m2: Option<f64>, planform: PlanformChange) -> Vehicle {
    DorsalOverride {
        x_m: Some(0.15),
        area_m2,
        planform,
        ..Default::default()
    }
    .apply(&Vehicle::default_remus())
    .expect("the fin is in range")
}

/// The default vehicle with the dorsal fin at 0.15 m and its linked copy below the hull (the equal pair).
fn pair() -> Vehicle {
    DorsalOverride {
        x_m: Some(0.15),
        ventral: VentralOverride {
            linked: true,
            ..Default::default()
        },
        ..Default::default()
    }
    .apply(&Vehicle::default_remus())
    .expect("the pair is in range")
}

#[test]
fn an_unswept_fin_has_the_lift_slope_of_eq_61_with_its_own_aspect_ratio() {
    for (span, area) in [
        (0.0943, 0.0062),
        (0.15, 0.0062),
        (0.05, 0.0062),
        (0.12, 0.009),
        (0.0943, 0.003),
    ] {
        let v = shaped(
            Some(area),
            PlanformChange {
                span_m: Some(span),
                ..Default::default()
            },
        );
        let fin = &FinEntry::of(&v)[0];
        assert!(
            (fin.lift_slope - eq61(span, area)).abs() < 1e-12,
            "b {span} S {area}: {}",
            fin.lift_slope
        );
        assert!((fin.aspect_ratio - 2.0 * span * span / area).abs() < 1e-12);
        // Taper moves nothing of eq. 61 when the quarter chord is unswept.
        let tapered = shaped(
            Some(area),
            PlanformChange {
                span_m: Some(span),
                tip_chord_m: Some(0.4 * area / span),
                ..Default::default()
            },
        );
        let t = &FinEntry::of(&tapered)[0];
        assert!((t.lift_slope - eq61(span, area)).abs() < 1e-12);
        assert!(
            (t.tip_chord_m / t.root_chord_m - 0.25).abs() < 1e-12,
            "c_t = 0.4·S/b with c_r = 1.6·S/b"
        );
    }
    // Through the command line as well: every fin under `fins`.
    let out = json(&dorsal(&[
        "coeffs",
        "--json",
        "--dorsal-span",
        "0.13",
        "--dorsal-area",
        "0.0071",
        "--ventral-area",
        "0.004",
    ]));
    let fins = out["fins"].as_array().unwrap();
    assert_eq!(fins.len(), 2);
    for (fin, name, span, area) in [
        (&fins[0], "dorsal_fin", 0.13, 0.0071),
        (&fins[1], "ventral_fin", 0.13, 0.004),
    ] {
        assert_eq!(fin["name"], name);
        for key in ["span_m", "area_m2", "aspect_ratio", "lift_slope", "x_cp_m", "z_cp_m"] {
            assert!(fin[key].is_number(), "{name}.{key}");
        }
        assert!(
            (fin["lift_slope"].as_f64().unwrap() - eq61(span, area)).abs() < 1e-12,
            "{name}"
        );
    }
    assert!(fins[0]["z_cp_m"].as_f64().unwrap() < 0.0 && fins[1]["z_cp_m"].as_f64().unwrap() > 0.0);
    // The thesis's own fin: AR 2.8685, CLα 3.4746 (validation-public §1).
    let thesis = json(&dorsal(&["coeffs", "--json"]));
    assert!((thesis["fins"][0]["lift_slope"].as_f64().unwrap() - 3.4746).abs() < 5e-5);
}

#[test]
fn sweep_follows_the_helmbold_ratio_moves_the_force_aft_and_tends_to_eq_61() {
    let (span, area) = (0.0943, 0.0062);
    let ar = 2.0 * span * span / area;
    // Helmbold (DATCOM) with the section slope 2π·0.9, untapered: tan Λ_c/2 = tan Λ_c/4.
    let helmbold =
        |tan: f64| 2.0 * std::f64::consts::PI * ar / (2.0 + (ar * ar * (1.0 + tan * tan) / 0.81 + 4.0).sqrt());
    let mut last = eq61(span, area);
    for sweep in [1e-7, 10.0, 30.0, 45.0, 60.0] {
        let v = shaped(
            None,
            PlanformChange {
                sweep_deg: Some(sweep),
                ..Default::default()
            },
        );
        let fin = &FinEntry::of(&v)[0];
        let expected = eq61(span, area) * helmbold(f64::to_radians(sweep).tan()) / helmbold(0.0);
        assert!(
            (fin.lift_slope - expected).abs() < 1e-12,
            "Λ {sweep}: {} vs {expected}",
            fin.lift_slope
        );
        assert!(fin.lift_slope < last || sweep < 1e-3, "sweep lowers the slope");
        last = fin.lift_slope;
        // The mean aerodynamic chord's quarter chord: ȳ = b/2 above the root, ȳ·tan Λ aft of the station.
        let aft = 0.15 - 0.5 * span * f64::to_radians(sweep).tan();
        assert!((fin.x_cp_m - aft).abs() < 1e-12, "Λ {sweep}: x_cp {}", fin.x_cp_m);
    }
    let nearly = shaped(
        None,
        PlanformChange {
            sweep_deg: Some(1e-7),
            ..Default::default()
        },
    );
    assert!((FinEntry::of(&nearly)[0].lift_slope - eq61(span, area)).abs() < 1e-12);
}

#[test]
fn span_moves_the_centre_of_pressure_up_and_the_rectangle_is_todays_fin() {
    let today = Vehicle::default_remus();
    let rect = shaped(
        None,
        PlanformChange {
            root_chord_m: Some(0.0062 / 0.0943),
            tip_chord_m: Some(0.0062 / 0.0943),
            ..Default::default()
        },
    );
    let by_area = shaped(Some(0.0062), PlanformChange::default());
    let (a, b) = (Model::new(&rect).unwrap(), Model::new(&by_area).unwrap());
    assert!((a.coefficients.added_mass.y_vdot - b.coefficients.added_mass.y_vdot).abs() < 1e-9);
    let low = FinEntry::of(&by_area)[0].z_cp_m;
    let tall = FinEntry::of(&shaped(
        Some(0.0062),
        PlanformChange {
            span_m: Some(0.15),
            ..Default::default()
        },
    ))[0]
        .z_cp_m;
    let r = today.hull.radius_m(0.15);
    assert!(
        (low + r + 0.5 * 0.0943).abs() < 1e-12 && (tall + r + 0.075).abs() < 1e-12,
        "{low} {tall}"
    );
    // A taller, narrower fin of the same area has more lift slope and more added mass (its section reaches higher).
    let (m_low, m_tall) = (
        Model::new(&by_area).unwrap(),
        Model::new(&shaped(
            Some(0.0062),
            PlanformChange {
                span_m: Some(0.15),
                ..Default::default()
            },
        ))
        .unwrap(),
    );
    assert!(
        m_tall.coefficients.dorsal.unwrap().surface.lift_slope_per_rad
            > m_low.coefficients.dorsal.unwrap().surface.lift_slope_per_rad
    );
    assert!(m_tall.coefficients.added_mass.y_vdot < m_low.coefficients.added_mass.y_vdot);
    // The planform's strip height: b over a rectangle's chord, 0 off it; a triangle with an unswept quarter chord
    // has its tip above the root's quarter-chord point, and two thirds of its span above the root's middle.
    let p = Planform::from_area(0.0062, 0.0943, 0.0, 0.0);
    let cr = p.root_chord_m;
    assert!((p.height_at_m(0.0, 0.25 * cr) - 0.0943).abs() < 1e-12);
    assert!((p.height_at_m(0.0, 0.0) - 0.0943 * 2.0 / 3.0).abs() < 1e-12);
    assert_eq!(p.height_at_m(0.0, cr), 0.0);
    let rectangle = Planform::from_area(0.0062, 0.0943, 1.0, 0.0);
    let c = rectangle.root_chord_m;
    assert_eq!(rectangle.height_at_m(0.0, -0.49 * c), 0.0943);
    assert_eq!(rectangle.height_at_m(0.0, 0.51 * c), 0.0);
}

#[test]
fn the_dorsal_and_ventral_pair_cancels_its_roll_moments_in_a_6dof_turn() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("pair.csv");
    let roll = |extra: &[&str], csv: Option<&std::path::Path>| -> f64 {
        let mut args = vec!["turn", "--rudder", "15", "--dof", "6", "--json"];
        args.extend_from_slice(extra);
        let path;
        if let Some(p) = csv {
            path = p.to_str().unwrap().to_string();
            args.extend(["--csv", &path]);
        }
        json(&dorsal(&args))["roll_deg"].as_f64().unwrap()
    };
    let bare = roll(&[], None);
    let dorsal_only = roll(&["--dorsal-x", "0.15"], None);
    let both = roll(&["--dorsal-x", "0.15", "--ventral-linked"], Some(&csv));
    // The note's numbers: −3.27° bare, −2.11° with the dorsal fin (its side force, above the axis, rights the
    // vehicle), −3.07° with the pair, whose fins' roll moments cancel.
    assert!(
        (bare + 3.27).abs() < 0.01 && (dorsal_only + 2.11).abs() < 0.01,
        "{bare} {dorsal_only}"
    );
    assert!((both - bare).abs() < 0.5 * (dorsal_only - bare).abs(), "{both}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("{name}"))
    };
    let (kd, kv, fraction) = (col("dorsal_fin_K_nm"), col("ventral_fin_K_nm"), col("fin_fraction"));
    let mut checked = 0;
    for line in lines {
        let cells: Vec<f64> = line.split(',').map(|c| c.parse().unwrap_or(f64::NAN)).collect();
        if cells[fraction] < 1.0 || cells[kd].abs() < 1e-6 {
            continue;
        }
        assert!((cells[kd] + cells[kv]).abs() < 0.01 * cells[kd].abs(), "{line}");
        checked += 1;
    }
    assert!(checked > 1000, "{checked} samples");
    // A vehicle without a ventral fin has no such columns.
    let bare_csv = dir.path().join("bare.csv");
    roll(&["--dorsal-x", "0.15"], Some(&bare_csv));
    assert!(!std::fs::read_to_string(bare_csv).unwrap().contains("ventral"));
}

#[test]
fn the_pairs_linear_derivative_increments_are_twice_the_single_fins() {
    let stability = |extra: &[&str]| {
        let mut args = vec!["stability", "--json"];
        args.extend_from_slice(extra);
        json(&dorsal(&args))["derivatives"].clone()
    };
    let (bare, single, both) = (
        stability(&[]),
        stability(&["--dorsal-x", "0.15"]),
        stability(&["--dorsal-x", "0.15", "--ventral-linked"]),
    );
    for key in ["Y_v", "N_v", "Y_r", "N_r"] {
        let d = |s: &serde_json::Value, k: &str| s[k].as_f64().unwrap();
        // Non-dimensional: the same inflow at the same x, so exactly twice.
        let prime = format!("{key}_prime");
        let ratio = (d(&both, &prime) - d(&bare, &prime)) / (d(&single, &prime) - d(&bare, &prime));
        assert!((ratio - 2.0).abs() < 1e-6, "{prime}: {ratio}");
        // Dimensional, each at its own trimmed speed (the pair's drag slows the straight run 1 %): within 1 %.
        let ratio = (d(&both, key) - d(&bare, key)) / (d(&single, key) - d(&bare, key));
        assert!((ratio - 2.0).abs() < 0.02, "{key}: {ratio}");
    }
}

#[test]
fn a_retracted_pair_is_the_bare_vehicle_and_the_pair_mirrors_in_the_rudder() {
    let mut folded = pair();
    folded.dorsal_fin.deployed = false;
    let (a, b) = (
        Model::new(&folded).unwrap(),
        Model::new(&Vehicle::default_remus()).unwrap(),
    );
    assert!(a.coefficients.ventral.is_none() && a.coefficients.dorsal.is_none());
    assert_eq!(a.coefficients.added_mass, b.coefficients.added_mass);
    assert_eq!(a.coefficients.drag_reductions, b.coefficients.drag_reductions);
    // In 3-DOF (no propeller torque to break it) the pair's turn to port mirrors its turn to starboard.
    let turn = |rudder: &str| {
        json(&dorsal(&[
            "turn",
            "--rudder",
            rudder,
            "--dorsal-x",
            "0.15",
            "--ventral-linked",
            "--json",
        ]))
    };
    let (port, starboard) = (turn("-15"), turn("15"));
    for key in ["yaw_rate_deg_s", "drift_deg"] {
        let (p, s) = (port[key].as_f64().unwrap(), starboard[key].as_f64().unwrap());
        assert!((p + s).abs() < 1e-9 * s.abs(), "{key}: {p} vs {s}");
    }
    assert_eq!(port["radius_m"], starboard["radius_m"]);
}

#[test]
fn bad_fins_are_refused_naming_the_flag_or_the_field() {
    for (args, names) in [
        (
            &["coeffs", "--dorsal-tip-chord", "0.09"][..],
            &["--dorsal-tip-chord", "0.09"][..],
        ),
        (&["coeffs", "--dorsal-tip-chord", "-0.01"], &["--dorsal-tip-chord"]),
        (&["coeffs", "--dorsal-sweep", "90"], &["--dorsal-sweep", "90"]),
        (&["coeffs", "--dorsal-sweep", "-95"], &["--dorsal-sweep"]),
        (&["coeffs", "--dorsal-span", "1.5"], &["--dorsal-span", "1.5"]),
        (&["coeffs", "--ventral-span", "1.5"], &["--ventral-span"]),
        (&["coeffs", "--ventral-x", "5"], &["--ventral-x", "5"]),
        (
            &[
                "coeffs",
                "--dorsal-area",
                "0.006",
                "--dorsal-root-chord",
                "0.05",
                "--dorsal-tip-chord",
                "0.04",
            ],
            &["--dorsal-area"],
        ),
        (
            &["coeffs", "--dorsal-x", "-0.6", "--dorsal-sweep", "80"],
            &["--dorsal-sweep"],
        ),
        (
            &["coeffs", "--no-ventral", "--ventral-x", "0.1"],
            &["--no-ventral", "--ventral-x"],
        ),
        (&["coeffs", "--dorsal-span", "NaN"], &["--dorsal-span"]),
        (
            &["coeffs", "--ventral-x", "-0.6"],
            &["--ventral-x", "lower rudder", "same place"],
        ),
        (
            &["coeffs", "--dorsal-root-chord", "5"],
            &["--dorsal-root-chord", "longer than the hull"],
        ),
        (
            &[
                "turn",
                "--rudder",
                "10",
                "--dof",
                "6",
                "--depth",
                "0.5",
                "--dorsal-span",
                "0.6",
            ],
            &["--depth", "dorsal fin's tip", "surface"],
        ),
    ] {
        let o = dorsal(args);
        let message = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {message}");
        assert!(!message.contains("panicked"), "{message}");
        for name in names {
            assert!(message.contains(name), "{args:?} should name {name}: {message}");
        }
    }
    let text = dorsal::model::vehicle::preset_toml("remus100-trakht2019").unwrap();
    let linked = text.replace("[dorsal_fin]", "[dorsal_fin]\nlinked = true");
    let e = Vehicle::from_toml_str(&linked).unwrap_err().to_string();
    assert!(e.contains("dorsal_fin.linked"), "{e}");
    let taper = text.replace("[dorsal_fin]", "[dorsal_fin]\ntaper_ratio = 1.2");
    let e = Vehicle::from_toml_str(&taper).unwrap_err().to_string();
    assert!(e.contains("dorsal_fin.taper_ratio"), "{e}");
}

#[test]
fn a_sweep_takes_the_planform_and_the_pair_at_every_point() {
    let csv = String::from_utf8(
        dorsal(&[
            "sweep",
            "--rudder",
            "15",
            "--dorsal-x",
            "0.15",
            "--ventral-linked",
            "--dorsal-span",
            "0.12",
        ])
        .stdout,
    )
    .unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let row: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    let yaw = row[header.iter().position(|h| *h == "yaw_rate_deg_s").unwrap()]
        .parse::<f64>()
        .unwrap();
    let turn = json(&dorsal(&[
        "turn",
        "--rudder",
        "15",
        "--dorsal-x",
        "0.15",
        "--ventral-linked",
        "--dorsal-span",
        "0.12",
        "--json",
    ]));
    assert!(
        (yaw - turn["yaw_rate_deg_s"].as_f64().unwrap()).abs() < 1e-5,
        "{yaw} against {turn}"
    );
}

#[test]
fn a_sweep_varies_each_fins_planform_and_each_row_is_its_own_turn() {
    let out = dorsal(&[
        "sweep",
        "--rudder",
        "15",
        "--dorsal-x",
        "0.15",
        "--dorsal-span",
        "0.06,0.14",
        "--dorsal-sweep",
        "0:40:40",
        "--ventral-area",
        "0.004",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let csv = String::from_utf8(out.stdout).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    // The fin axes' columns, after the maneuver's parameters, in the order of the flags' table.
    let at = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (span, sweep, ventral) = (at("dorsal_span_m"), at("dorsal_sweep_deg"), at("ventral_area_m2"));
    assert!(at("duration_s") < span && span < sweep && sweep < ventral && ventral == header.len() - 1);
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4, "2 spans × 2 sweeps");
    let mut radii = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        // The first axis varies fastest.
        let (b, s) = (["0.06", "0.14"][i % 2], ["0", "40"][i / 2]);
        assert_eq!((row[span], row[sweep], row[ventral]), (b, s, "0.004"), "{row:?}");
        let turn = json(&dorsal(&[
            "turn",
            "--rudder",
            "15",
            "--dorsal-x",
            "0.15",
            "--dorsal-span",
            b,
            "--dorsal-sweep",
            s,
            "--ventral-area",
            "0.004",
            "--json",
        ]));
        let radius: f64 = row[at("radius_m")].parse().unwrap();
        assert!(
            (radius - turn["radius_m"].as_f64().unwrap()).abs() < 1e-6,
            "{row:?} vs {turn}"
        );
        radii.push(radius);
    }
    // Every point is its own vehicle.
    assert!(radii.windows(2).all(|w| w[0] != w[1]), "{radii:?}");
    // A value out of range is refused naming its flag, before anything runs.
    let bad = dorsal(&["sweep", "--rudder", "15", "--ventral-sweep", "0,90"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("--ventral-sweep 90"), "{}", stderr(&bad));
    assert!(bad.stdout.is_empty());
    let zero = dorsal(&["sweep", "--rudder", "15", "--dorsal-span", "0,0.1"]);
    assert_eq!(zero.status.code(), Some(2));
    assert!(
        stderr(&zero).contains("--dorsal-span 0: must be greater than 0"),
        "{}",
        stderr(&zero)
    );
    // A chord that makes the area too large names the chord as given and the area it makes.
    let long = dorsal(&["sweep", "--rudder", "15", "--dorsal-tip-chord", "0.01,1e300"]);
    assert!(
        stderr(&long).contains("--dorsal-tip-chord 1e300: makes the fin's area"),
        "{}",
        stderr(&long)
    );
}

/// The default vehicle file with its erectable fins as a `[[fin]]` list: `entries` in place of `[dorsal_fin]`.
fn listed(entries: &str) -> String {
    let preset = dorsal::model::vehicle::preset_toml("remus100-trakht2019").unwrap();
    let start = preset.find("[dorsal_fin]").unwrap();
    let end = start + preset[start..].find("\n[model]").unwrap();
    format!("{}{entries}\n{}", &preset[..start], &preset[end..])
}

/// One `[[fin]]` entry: the thesis's fin at 0.15 m, erected, with `extra` lines.
fn entry(name: &str, mount: &str, extra: &str) -> String {
    format!(
        "[[fin]]\nname = \"{name}\"\nmount = \"{mount}\"\n{extra}\ndeployed = true\narea_m2 = 0.0062\nx_m = 0.15\n\
         angle_deg = 0.0\nspan_m = 0.0943\nlift_slope_a0 = 0.9\ncrossflow_cd = 0.56\ncd0 = 0.02\n"
    )
}

#[test]
fn a_fin_list_names_the_tunas_pair_and_its_links_and_is_the_tables_vehicle() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("pair.toml");
    let text = listed(&format!(
        "{}\n{}",
        entry("dorsal", "above", ""),
        entry("anal", "below", "linked_to = \"dorsal\"")
    ));
    std::fs::write(&path, &text).unwrap();
    let file = path.to_str().unwrap();
    // The list's vehicle is the tables' (the dorsal fin at 0.15 m, its linked copy below): the same model.
    let from_list = Vehicle::from_toml_str(&text).unwrap();
    assert_eq!(from_list, pair());
    let listed_coeffs = json(&dorsal(&["coeffs", "--vehicle", file, "--json"]));
    let flagged = json(&dorsal(&["coeffs", "--dorsal-x", "0.15", "--ventral-linked", "--json"]));
    assert_eq!(listed_coeffs["fins"], flagged["fins"]);
    // Refusals name the entry and its key.
    let dorsal_entry = entry("dorsal", "above", "");
    for (entries, field, why) in [
        (
            format!("{dorsal_entry}\n{}", entry("anal", "below", "linked_to = \"caudal\"")),
            "fin[1].linked_to",
            "no fin is named `caudal`",
        ),
        (
            format!(
                "{}\n{}",
                entry("dorsal", "above", "linked_to = \"anal\""),
                entry("anal", "below", "linked_to = \"dorsal\"")
            ),
            "fin[0].linked_to",
            "circular link",
        ),
        (
            format!("{dorsal_entry}\n{}", entry("second", "above", "")),
            "fin[1].mount",
            "occupy the same place",
        ),
        (
            format!("{dorsal_entry}\n{}", entry("dorsal", "below", "")),
            "fin[1].name",
            "names two fins",
        ),
        (entry("side", "45", ""), "fin[0].mount", "not modelled"),
        (entry("anal", "below", ""), "fin", "no fin above"),
        (
            format!("{dorsal_entry}\n{}", entry("anal", "below", "x_m_typo = 1.0")),
            "fin[1]",
            "x_m_typo",
        ),
    ] {
        std::fs::write(&path, listed(&entries)).unwrap();
        let out = dorsal(&["coeffs", "--vehicle", file]);
        assert_eq!(out.status.code(), Some(2), "{entries}");
        let err = stderr(&out);
        assert!(err.contains(field) && err.contains(why), "{field} / {why}: {err}");
        assert!(!err.contains("ventral_fin") && !err.contains("dorsal_fin."), "{err}");
    }
    // A number out of range in an entry is named by the entry, not by the table it becomes.
    let far = format!(
        "{dorsal_entry}\n{}",
        entry("anal", "below", "").replace("x_m = 0.15", "x_m = 5.0")
    );
    std::fs::write(&path, listed(&far)).unwrap();
    let err = stderr(&dorsal(&["coeffs", "--vehicle", file]));
    assert!(err.contains("fin[1].x_m"), "{err}");
    // Both forms at once are refused.
    let both = listed(&dorsal_entry).replace("[[fin]]", "[dorsal_fin]\ndeployed = false\n\n[[fin]]");
    assert!(Vehicle::from_toml_str(&both)
        .unwrap_err()
        .to_string()
        .contains("not both"));
}
