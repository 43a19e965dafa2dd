//! The fin designer's optimiser (issue 31): at least as good as a dense grid of the report's space with a fifth of
//! its runs, better than a random search of the same budget, within its budget and its constraints; its front
//! non-dominated; its CLI's JSON, vehicle file and refusals.

use std::collections::BTreeMap;

use dorsal::engine::program::VehicleChoice;
use dorsal::maneuvers::standard::ScalarValue;
use dorsal::model::vehicle::Vehicle;
use dorsal::studies::design::{design, design_vehicle, Constraint, DesignSpec, Goal, Objective, Variable};
use dorsal::Simulator;
use rand::{Rng, SeedableRng};

mod common;

use common::{dorsal, json, stderr};

/// The radius of a 15° turn of the default vehicle with these fin variables (None: refused or unreached).
fn radius(values: &[(&str, f64)]) -> Option<f64> {
    let named: BTreeMap<String, f64> = values.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    let vehicle = design_vehicle(&Vehicle::default_remus(), &named, false).ok()?;
    let standard = DesignSpec::tightest_turn(15.0, Vec::new(), 1).unwrap().standard;
    let run = Simulator::new(vehicle)
        .ok()?
        .run(&standard.maneuver(VehicleChoice::default()))
        .ok()?;
    standard
        .scalars(run.result())
        .into_iter()
        .find(|s| s.name == "radius_m")
        .and_then(|s| match s.value {
            ScalarValue::Number { value, .. } => value,
            ScalarValue::Flag(_) => None,
        })
}

fn spec(variables: Vec<Variable>, budget: usize, seed: u64) -> DesignSpec {
    let mut spec = DesignSpec::tightest_turn(15.0, variables, budget).unwrap();
    spec.seed = seed;
    spec
}

#[test]
fn the_optimiser_matches_a_1000_point_grid_with_200_runs() {
    let mut grid_best = f64::INFINITY;
    for i in 0..25 {
        for j in 0..40 {
            let x = 0.4 * f64::from(i) / 24.0;
            let angle = -20.0 + 40.0 * f64::from(j) / 39.0;
            if let Some(r) = radius(&[("dorsal_x", x), ("dorsal_angle", angle)]) {
                grid_best = grid_best.min(r);
            }
        }
    }
    let space = vec![
        Variable::new("dorsal_x", 0.0, 0.4),
        Variable::new("dorsal_angle", -20.0, 20.0),
    ];
    let found = design(&Vehicle::default_remus(), &spec(space, 200, 1)).unwrap();
    assert!(found.runs <= 200, "{} runs", found.runs);
    let best = found.best.metrics["radius_m"].unwrap();
    assert!(best <= grid_best, "design {best} against the grid's {grid_best}");
    // The best is a run made, not an extrapolation: run again, it gives its radius.
    let values: Vec<(&str, f64)> = found.best.variables.iter().map(|(k, v)| (k.as_str(), *v)).collect();
    assert_eq!(radius(&values), Some(best));
}

#[test]
fn over_four_variables_the_optimiser_beats_a_random_search_of_its_budget() {
    let space = vec![
        Variable::new("dorsal_x", -0.3, 0.4),
        Variable::new("dorsal_angle", -20.0, 20.0),
        Variable::new("dorsal_span", 0.05, 0.19),
        Variable::new("dorsal_sweep", 0.0, 45.0),
    ];
    for seed in 1..=5 {
        let found = design(&Vehicle::default_remus(), &spec(space.clone(), 200, seed)).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed + 100);
        let mut random_best = f64::INFINITY;
        let mut runs = 0;
        while runs < found.runs {
            let point: Vec<(&str, f64)> = space
                .iter()
                .map(|v| (v.name.as_str(), v.min + rng.random::<f64>() * (v.max - v.min)))
                .collect();
            if let Some(r) = radius(&point) {
                random_best = random_best.min(r);
                runs += 1;
            }
        }
        let best = found.best.metrics["radius_m"].unwrap();
        assert!(
            best < random_best,
            "seed {seed}: design {best} against random {random_best}"
        );
    }
}

#[test]
fn constraints_hold_at_the_best_and_the_front_is_non_dominated() {
    let mut s = spec(
        vec![
            Variable::new("dorsal_x", 0.0, 0.4),
            Variable::new("dorsal_angle", -20.0, 20.0),
        ],
        150,
        3,
    );
    s.constraints.push(Constraint::parse("drag_increase_pct<=3").unwrap());
    let constrained = design(&Vehicle::default_remus(), &s).unwrap();
    let drag = constrained.best.metrics["drag_increase_pct"].unwrap();
    assert!(constrained.best.feasible && drag <= 3.0, "{drag}");
    let free = design(&Vehicle::default_remus(), &spec(s.variables.clone(), 150, 3)).unwrap();
    assert!(free.best.metrics["drag_increase_pct"].unwrap() > 3.0, "the bound binds");
    s.constraints.clear();
    s.second = Some(Objective {
        metric: "drag_increase_pct".into(),
        goal: Goal::Minimize,
    });
    let front = design(&Vehicle::default_remus(), &s).unwrap();
    assert!(front.front.len() >= 5, "{} points", front.front.len());
    for pair in front.front.windows(2) {
        let (a, b) = (&pair[0].metrics, &pair[1].metrics);
        assert!(a["radius_m"].unwrap() <= b["radius_m"].unwrap());
        // Non-dominated to ε, a thousandth of the drag's spread on the front (under 0.02 % here).
        assert!(
            a["drag_increase_pct"].unwrap() + 0.02 > b["drag_increase_pct"].unwrap(),
            "non-dominated"
        );
    }
    assert!(front.runs <= 150);
}

#[test]
fn the_cli_prints_the_best_writes_its_vehicle_and_refuses_bad_designs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("best.toml");
    let front = dir.path().join("front.csv");
    let plot = dir.path().join("front.png");
    let rrd = dir.path().join("best.rrd");
    let result = json(&dorsal(&[
        "design",
        "--maneuver",
        "turn",
        "--rudder",
        "15",
        "--minimize",
        "radius_m",
        "--vary",
        "dorsal-x=0:0.4,dorsal-angle=-20:20",
        "--budget",
        "120",
        "--pareto",
        "min:drag_increase_pct",
        "--json",
        "--out",
        out.to_str().unwrap(),
        "--front",
        front.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
        "--rrd",
        rrd.to_str().unwrap(),
    ]));
    assert!(
        std::fs::metadata(&rrd).unwrap().len() > 10_000,
        "the best design beside the bare vehicle"
    );
    assert!(
        std::fs::read(&plot).unwrap().starts_with(b"\x89PNG"),
        "the front's figure"
    );
    assert!(result["runs"].as_u64().unwrap() <= 120);
    let best = &result["best"];
    let (x, angle) = (
        best["variables"]["dorsal_x"].as_f64().unwrap(),
        best["variables"]["dorsal_angle"].as_f64().unwrap(),
    );
    let radius = best["metrics"]["radius_m"].as_f64().unwrap();
    // The vehicle file is the best design: its turn has the best's radius.
    let again = json(&dorsal(&[
        "turn",
        "--rudder",
        "15",
        "--vehicle",
        out.to_str().unwrap(),
        "--sample-rate",
        "10",
        "--json",
    ]));
    assert!(
        (again["radius_m"].as_f64().unwrap() - radius).abs() < 1e-9,
        "{again} against {radius}"
    );
    assert!((0.0..=0.4).contains(&x) && (-20.0..=20.0).contains(&angle));
    let csv = std::fs::read_to_string(&front).unwrap();
    assert!(
        csv.starts_with("dorsal_x,dorsal_angle,") && csv.lines().count() > 3,
        "{csv}"
    );
    for (args, names) in [
        (
            &["design", "--minimize", "radius", "--vary", "dorsal-x=0:0.4"][..],
            &["radius", "radius_m"][..],
        ),
        (
            &["design", "--minimize", "radius_m", "--vary", "dorsal-height=0:0.4"],
            &["--vary dorsal-height"],
        ),
        (
            &["design", "--minimize", "radius_m", "--vary", "dorsal-x=0.4:0"],
            &["--vary dorsal-x"],
        ),
        (
            &[
                "design",
                "--minimize",
                "radius_m",
                "--vary",
                "dorsal-x=0:0.4",
                "--budget",
                "3",
            ],
            &["--budget 3"],
        ),
        (
            &["design", "--minimize", "radius_m", "--vary", "dorsal-x=0:x"],
            &["--vary dorsal-x=0:x"],
        ),
        (
            &[
                "design",
                "--minimize",
                "radius_m",
                "--vary",
                "dorsal-x=0:0.4",
                "--constraint",
                "drag<3",
            ],
            &["--constraint"],
        ),
        (
            &[
                "design",
                "--maneuver",
                "survey",
                "--minimize",
                "energy_j",
                "--vary",
                "dorsal-x=0:0.4",
                "--rudder",
                "10",
            ],
            &["--rudder"],
        ),
    ] {
        let o = dorsal(args);
        let message = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {message}");
        for name in names {
            assert!(message.contains(name), "{args:?} should name {name}: {message}");
        }
    }
}
