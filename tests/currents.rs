//! Currents (reference `currents-guidance.md` §1, §5): Galilean invariance in 3-DOF and 6-DOF with the autopilots,
//! the head-current test of the propeller's advance speed, still water unchanged bit for bit, a depth profile's drift,
//! and bad currents refused by their flag or field.

mod common;

use common::{dorsal, stderr};
use dorsal::prelude::*;
use dorsal::RunSample;

/// The 10° turn (3-DOF, or 6-DOF at depth with the depth autopilot) in `current`.
fn turn(dof: Dof, current: Option<Current>) -> Run {
    let simulator = Simulator::new(Vehicle::default_remus()).unwrap();
    let spec = TurnSpec {
        rudder_deg: 10.0,
        dof,
        duration_s: 60.0,
        sample_interval_s: 0.5,
        ..Default::default()
    };
    let mut maneuver = spec.maneuver(VehicleChoice::default());
    maneuver.current = current;
    simulator.run(&maneuver).unwrap()
}

/// In a uniform, constant current the motion through the water is the still-water motion and the track is the
/// still-water track carried along by the current.
fn assert_galilean(dof: Dof) {
    let current = Current {
        vertical_m_s: 0.0,
        ..Current::uniform(0.4, 60.0)
    };
    let water =
        current.speed_m_s.unwrap() * nalgebra::Vector3::new(60f64.to_radians().cos(), 60f64.to_radians().sin(), 0.0);
    let (still, moving) = (turn(dof, None), turn(dof, Some(current)));
    assert_eq!(still.samples().len(), moving.samples().len());
    for (a, b) in still.samples().iter().zip(moving.samples()) {
        let t = a.time_s;
        let relative = (a.state.velocity_m_s - b.state.velocity_m_s).norm()
            + (a.state.rate_rad_s - b.state.rate_rad_s).norm()
            + (a.state.attitude_rad - b.state.attitude_rad).norm();
        // The step sizes differ a little (the positions, which the error control watches, do): equal to the
        // integrator's tolerance (1e-6 per step).
        assert!(
            relative < 2e-5,
            "{dof:?} t = {t}: the relative motion differs by {relative:e}"
        );
        let carried = (b.state.position_m - (a.state.position_m + water * t)).norm();
        assert!(carried < 1e-4, "{dof:?} t = {t}: the track is off by {carried:e} m");
        assert_eq!(a.setpoints.depth_m, b.setpoints.depth_m);
    }
    // Over ground the vehicle crabs: its course differs from its heading by the current's push.
    let end = moving.samples().last().unwrap();
    assert!((moving.result().ground_velocity_m_s(end) - end.state.velocity_m_s).norm() > 0.39);
}

#[test]
fn in_a_uniform_current_the_motion_through_the_water_is_the_still_water_motion_3dof() {
    assert_galilean(Dof::Three);
}

#[test]
fn in_a_uniform_current_the_motion_through_the_water_is_the_still_water_motion_6dof_with_the_autopilot() {
    assert_galilean(Dof::Six);
}

#[test]
fn one_metre_per_second_over_ground_into_a_half_metre_head_current_accelerates_as_one_and_a_half_in_still_water() {
    let simulator = Simulator::new(Vehicle::default_remus()).unwrap();
    let run = |speed_through_water: f64, current: Option<Current>| {
        let spec = TurnSpec {
            rudder_deg: 15.0,
            duration_s: 20.0,
            sample_interval_s: 0.1,
            ..Default::default()
        };
        let mut m = spec.maneuver(VehicleChoice::default());
        m.initial.speed_m_s = Some(speed_through_water);
        m.current = current;
        simulator.run(&m).unwrap()
    };
    let still = run(1.5, None);
    // Heading north into a current flowing south: 1.5 m/s through the water is 1.0 m/s over ground.
    let head = run(1.5, Some(Current::uniform(0.5, 180.0)));
    let start = &head.samples()[0];
    assert!(
        (head.result().ground_velocity_m_s(start).x - 1.0).abs() < 1e-12,
        "{}",
        head.result().ground_velocity_m_s(start)
    );
    for (a, b) in still.samples().windows(2).zip(head.samples().windows(2)) {
        let dt = a[1].time_s - a[0].time_s;
        let accel = |w: &[RunSample]| (w[1].state.velocity_m_s - w[0].state.velocity_m_s) / dt;
        assert!((accel(a) - accel(b)).norm() < 1e-4, "t = {}", a[0].time_s);
    }
}

#[test]
fn still_water_is_unchanged_bit_for_bit_and_a_zero_current_is_still_water() {
    for dof in [Dof::Three, Dof::Six] {
        let still = turn(dof, None);
        let zero = turn(dof, Some(Current::uniform(0.0, 45.0)));
        assert_eq!(still.samples(), zero.samples(), "{dof:?}");
        assert!(still
            .samples()
            .iter()
            .all(|s| still.result().current_at(s) == nalgebra::Vector3::zeros()));
    }
    // The still-water CSV has no current columns; a run in a current adds them last, its velocities over ground.
    let dir = tempfile::tempdir().unwrap();
    let csv = |current: &[&str]| {
        let path = dir.path().join("turn.csv");
        let mut args = vec![
            "turn",
            "--rudder",
            "10",
            "--duration",
            "5",
            "--csv",
            path.to_str().unwrap(),
        ];
        args.extend(current);
        let o = dorsal(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        std::fs::read_to_string(path).unwrap()
    };
    let header = csv(&[]).lines().next().unwrap().to_string();
    assert!(!header.contains("u_r_m_s"), "{header}");
    let text = csv(&["--current", "0.3@90"]);
    let rows: Vec<Vec<&str>> = text.lines().map(|l| l.split(',').collect()).collect();
    let col = |name: &str| {
        rows[0]
            .iter()
            .position(|c| *c == name)
            .unwrap_or_else(|| panic!("no {name}"))
    };
    assert!(rows[0].ends_with(&[
        "u_r_m_s",
        "v_r_m_s",
        "w_r_m_s",
        "current_north_m_s",
        "current_east_m_s",
        "current_down_m_s",
        "course_deg",
        "crab_deg"
    ]));
    let first = &rows[1];
    let value = |name: &str| first[col(name)].parse::<f64>().unwrap();
    // At t = 0 heading north with 0.3 m/s flowing east: sway over ground 0.3 m/s, through the water 0.
    assert!((value("v_m_s") - 0.3).abs() < 1e-6 && value("v_r_m_s").abs() < 1e-6);
    assert!((value("current_east_m_s") - 0.3).abs() < 1e-6);
    let crab = value("course_deg") - value("heading_deg");
    assert!(
        (crab - value("crab_deg")).abs() < 1e-4 && (crab - (0.3f64).atan2(value("u_r_m_s")).to_degrees()).abs() < 1e-3
    );
}

#[test]
fn a_depth_profile_carries_the_vehicle_with_the_water_at_its_depth() {
    let simulator = Simulator::new(Vehicle::default_remus()).unwrap();
    let spec = TurnSpec {
        rudder_deg: 0.0,
        dof: Dof::Six,
        duration_s: 60.0,
        ..Default::default()
    };
    let mut m = spec.maneuver(VehicleChoice::default());
    m.initial.depth_m = Some(10.0);
    m.current = Some(Current {
        profile: vec![[0.0, 0.5, 90.0], [20.0, 0.1, 90.0]],
        ..Default::default()
    });
    let run = simulator.run(&m).unwrap();
    m.current = None;
    let still = simulator.run(&m).unwrap();
    let (end, still_end) = (run.samples().last().unwrap(), still.samples().last().unwrap());
    // The depth autopilot holds 10 m, where the profile flows 0.3 m/s east: 18 m in 60 s beyond the still-water
    // track.
    let carried = end.state.position_m - still_end.state.position_m;
    assert!((carried.y - 18.0).abs() < 0.1 && carried.x.abs() < 0.1, "{carried}");
    let water = run.result().current_at(end);
    assert!((water.y - 0.3).abs() < 0.005, "{water}");
}

#[test]
fn bad_currents_exit_2_naming_the_flag_or_the_field_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("out.csv");
    let csv = csv.to_str().unwrap();
    for (args, needle) in [
        (vec!["turn", "--current", "3.5@0", "--csv", csv], "--current"),
        (vec!["turn", "--current", "0.3", "--csv", csv], "--current"),
        (vec!["zigzag", "--current", "x@10", "--csv", csv], "--current"),
        (
            vec!["sweep", "--rudder", "10", "--current", "nan@0", "--csv", csv],
            "--current",
        ),
    ] {
        let o = dorsal(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        assert!(!std::path::Path::new(csv).exists(), "{args:?}");
    }
    for (table, field) in [
        ("[current]\nspeed_m_s = 4.0\ndirection_deg = 0.0\n", "current.speed_m_s"),
        (
            "[current]\nprofile = [[10.0, 0.2, 0.0], [5.0, 0.1, 0.0]]\n",
            "current.profile[1]",
        ),
        ("[current]\nspeed_m_s = 0.2\nwhirl = 1\n", "whirl"),
        // Nothing taken for granted: a uniform current's speed and direction, a profile's rows of three.
        ("[current]\nspeed_m_s = 0.2\n", "current.direction_deg`: missing"),
        ("[current]\ndirection_deg = 90.0\n", "current.speed_m_s`: missing"),
        ("[current]\n", "current.speed_m_s`: missing"),
        ("[current]\nprofile = []\n", "current.speed_m_s`: missing"),
        ("[current]\nvertical_m_s = 0.1\n", "current.speed_m_s`: missing"),
        ("[current]\nprofile = [[0.0, 0.2, 0.0, \"x\"]]\n", "expected f64"),
        ("[current]\nprofile = [[0.0, 0.2, 0.0, 5.0]]\n", "row 0 has 4 numbers"),
        ("[current]\nprofile = [[0.0, 0.2]]\n", "row 0 has 2 numbers"),
        (
            "[current]\nspeed_m_s = 0.2\ndirection_deg = 0.0\ngauss_markov = { mu_per_s = -1.0, seed = 3 }\n",
            "current.gauss_markov.mu_per_s",
        ),
    ] {
        let file = dir.path().join("m.toml");
        std::fs::write(&file, format!("name = \"c\"\ndof = 3\nduration_s = 10.0\n{table}")).unwrap();
        let o = dorsal(&["run", file.to_str().unwrap(), "--csv", csv]);
        assert_eq!(o.status.code(), Some(2), "{table}");
        assert!(stderr(&o).contains(field), "{table}: {}", stderr(&o));
        assert!(!std::path::Path::new(csv).exists());
    }
}

#[test]
fn a_turn_in_a_current_reports_its_circles_drift_and_its_radius_relative_to_the_water() {
    use dorsal::maneuvers::turn_metrics::TurnMetrics;
    let (still, moving) = (
        turn(Dof::Three, None),
        turn(Dof::Three, Some(Current::uniform(0.3, 45.0))),
    );
    let (a, b) = (
        TurnMetrics::from_run(still.result()),
        TurnMetrics::from_run(moving.result()),
    );
    let (ra, rb) = (a.radius_m.unwrap(), b.radius_m.unwrap());
    assert!((ra - rb).abs() < 1e-3 * ra, "still {ra} m, in the current {rb} m");
    assert_eq!(a.circle_drift_m_s, None);
    let drift = b.circle_drift_m_s.unwrap();
    let expected = 0.3 * std::f64::consts::FRAC_1_SQRT_2;
    assert!(
        (drift[0] - expected).abs() < 1e-9 && (drift[1] - expected).abs() < 1e-9,
        "{drift:?}"
    );
    // Over ground the track is no circle: fitted as one it is far off.
    let ground = dorsal::maneuvers::turn_metrics::fit_circle_radius(
        &moving
            .samples()
            .iter()
            .filter(|s| s.time_s > 40.0)
            .map(|s| (s.state.position_m.x, s.state.position_m.y))
            .collect::<Vec<_>>(),
    );
    assert!(
        ground.is_none_or(|g| (g - ra).abs() > 0.05 * ra),
        "{ground:?} against {ra}"
    );
    let json = common::json(&dorsal(&["turn", "--rudder", "10", "--current", "0.3@45", "--json"]));
    let cli = json["circle_drift_m_s"].as_array().unwrap();
    assert!((cli[0].as_f64().unwrap() - expected).abs() < 1e-9, "{json}");
}
