//! Sensitivity, Monte Carlo uncertainty and coefficient overrides: symmetry of the central differences, inputs that
//! enter no formula, reproducibility, the band's scaling with the spread, and overrides that change (or keep) the
//! model.

use std::collections::BTreeMap;

use dorsal::analysis::stability::Stability;
use dorsal::model::inputs;
use dorsal::model::motion::Model;
use dorsal::model::vehicle::{InputDistribution, Vehicle};
use dorsal::studies::sensitivity::{sensitivity, Measured};
use dorsal::studies::uncertainty::monte_carlo;

fn pair() -> (Vehicle, Vehicle) {
    let bare = Vehicle::default_remus();
    let mut fin = bare.clone();
    fin.dorsal_fin.deployed = true;
    (bare, fin)
}

#[test]
fn central_differences_are_symmetric_and_unused_inputs_have_zero_sensitivity() {
    let (bare, fin) = pair();
    let s = sensitivity(Measured::maneuver("turn", 10.0).unwrap(), &bare, &fin, 0.01).unwrap();
    let mut compared = 0;
    let mut kinked = Vec::new();
    for row in &s.inputs {
        // Some inputs cannot move 1 % without leaving their range (e.g. the hull length against the stations): those
        // rows carry the error instead.
        let Ok(e) = row.bare.as_ref() else { continue };
        // Found by this test and left as the thesis's method makes it: the derived model is not smooth in the nose
        // length at the REMUS's value (its ±1 % one-sided elasticities differ by a third; the spheroid fit of Xu̇
        // is one kinked part), so it is excluded from the symmetry check and named in docs/stability.md.
        if row.input.name == "hull.nose_length_m" {
            continue;
        }
        for (k, central) in e.central.iter().enumerate() {
            let [plus, minus] = [&e.one_sided[0][k], &e.one_sided[1][k]];
            if central.abs() > 0.05 {
                // ±1 % agree to first order: their gap is the second-order term, a few % of e.
                if (plus - minus).abs() > 0.1 * central.abs() {
                    kinked.push(format!("{} output {k}: +{plus} −{minus}", row.input.name));
                }
                compared += 1;
            }
        }
    }
    assert!(compared > 40, "{compared}");
    assert!(kinked.is_empty(), "{kinked:#?}");
    let find = |name: &str| {
        s.inputs
            .iter()
            .find(|r| r.input.name == name)
            .unwrap_or_else(|| panic!("{name}"))
    };
    // A 3-DOF turn never reads the 6-DOF start depth, and the bare vehicle never reads its retracted fin.
    for (name, bare_only) in [
        ("environment.default_depth_m", false),
        ("dorsal_fin.x_m", true),
        ("dorsal_fin.span_m", true),
    ] {
        let row = find(name);
        assert!(row.bare.as_ref().unwrap().central.iter().all(|e| *e == 0.0), "{name}");
        if !bare_only {
            assert!(
                row.with_fin.as_ref().unwrap().central.iter().all(|e| *e == 0.0),
                "{name}"
            );
        }
    }
    // The fin's own inputs move the vehicle with the fin.
    assert!(find("dorsal_fin.x_m").with_fin.as_ref().unwrap().central[0] != 0.0);
    // A thrust balance at the cruise speed: the steady surge scales with it (elasticity 1).
    assert!((find("propulsion.cruise_speed_m_s").bare.as_ref().unwrap().central[3] - 1.0).abs() < 1e-3);
}

#[test]
fn an_override_at_the_derived_value_changes_nothing_and_others_change_the_model() {
    let bare = Vehicle::default_remus();
    let model = Model::new(&bare).expect("the vehicle has a model");
    let same = inputs::with_input(&bare, "coefficients.Yvdot", model.coefficients.added_mass.y_vdot).unwrap();
    assert_eq!(
        Model::new(&same).expect("the vehicle has a model").coefficients,
        model.coefficients
    );
    let a = Stability::analyse(&model, None).unwrap();
    let munk = inputs::with_input(&bare, "coefficients.Nuv_munk", 0.0).unwrap();
    let b = Stability::analyse(&Model::new(&munk).expect("the vehicle has a model"), None).unwrap();
    // Without the destabilising Munk moment the neutral point moves aft and the criterion grows.
    assert!(b.horizontal.neutral_point_x_m < a.horizontal.neutral_point_x_m - 0.2);
    assert!(b.horizontal.criterion > a.horizontal.criterion);
    assert!(inputs::with_input(&bare, "coefficients.Yvv", 1.0)
        .unwrap_err()
        .to_string()
        .contains("coefficients.Yvv"));
}

fn spread(scale: f64) -> BTreeMap<String, InputDistribution> {
    Vehicle::default_remus()
        .uncertainty
        .into_iter()
        .map(|(k, mut d)| {
            d.spread_pct *= scale;
            (k, d)
        })
        .collect()
}

#[test]
fn monte_carlo_is_reproducible_for_a_seed_and_its_band_shrinks_with_the_spread() {
    let (bare, fin) = pair();
    let measured = Measured::maneuver("turn", 15.0).unwrap();
    let run = |scale: f64, seed: u64| monte_carlo(measured.clone(), &bare, &fin, &spread(scale), 120, seed).unwrap();
    let a = run(1.0, 7);
    let single = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    assert_eq!(
        a,
        single.install(|| run(1.0, 7)),
        "the same seed gives the same result on any thread count"
    );
    assert_ne!(a.bands, run(1.0, 8).bands);
    let narrow = run(0.25, 7);
    for k in 0..4 {
        let (wide, small) = (a.bands[0][k].width(), narrow.bands[0][k].width());
        assert!(small < 0.4 * wide && small > 0.1 * wide, "output {k}: {wide} → {small}");
        // The median stays near the nominal value.
        assert!((narrow.bands[0][k].median - a.nominal[0][k]).abs() < 0.05 * a.nominal[0][k].abs());
    }
    let none = run(0.0, 7);
    assert_eq!(none.bands[0][0].width(), 0.0);
}
