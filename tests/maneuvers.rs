//! The maneuver engine against independent expectations: the turn through the engine reproduces the turn of the
//! code before the engine (fixture recorded from it), events land exactly on their thresholds whatever the sample
//! rate, mirror symmetry, the pull-out's decay, autopilots holding depth, actuator rate limits as computed by hand,
//! and a fin deployed mid-turn.

use dorsal::maneuver::turn::{run_turn, TurnSpec};
use dorsal::model::motion::Model;
use dorsal::model::vehicle::{DorsalOverride, Vehicle};

fn fin(x: f64, angle: f64) -> DorsalOverride {
    DorsalOverride {
        x_m: Some(x),
        area_m2: None,
        angle_deg: Some(angle),
        retract: false,
    }
}

#[test]
fn the_turn_through_the_engine_reproduces_the_recorded_3dof_history_to_1e_9() {
    let text = include_str!("data/turn_history_3dof.csv");
    let base = Vehicle::default_remus();
    let cases = [
        ("bare_10", base.clone(), 10.0),
        ("fin_10", fin(0.15, -10.0).apply(&base).unwrap(), 10.0),
        (
            "published_m20",
            Vehicle::preset("remus100-trakht2019-published").unwrap(),
            -20.0,
        ),
    ];
    let mut checked = 0;
    for (case, vehicle, rudder) in cases {
        let turn = run_turn(
            &Model::new(&vehicle),
            &TurnSpec {
                rudder_deg: rudder,
                ..Default::default()
            },
        )
        .unwrap();
        for line in text.lines().filter(|l| l.starts_with(&format!("{case},"))) {
            let fields: Vec<f64> = line.split(',').skip(1).map(|v| v.parse().unwrap()).collect();
            let index = (fields[0] / 0.02).round() as usize;
            let sample = &turn.samples()[index];
            assert!((sample.time_s - fields[0]).abs() < 1e-12);
            let y = sample.state.to_array3();
            for k in 0..6 {
                assert!(
                    (y[k] - fields[k + 1]).abs() <= 1e-9 * (1.0 + fields[k + 1].abs()),
                    "{case} t = {} state {k}: {} vs recorded {}",
                    fields[0],
                    y[k],
                    fields[k + 1]
                );
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 393);
}
