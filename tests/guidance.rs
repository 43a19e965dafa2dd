//! Waypoint guidance (reference `currents-guidance.md` §2–3, §5): the LOS law's offset in a cross current, ILOS and
//! ALOS converging, the switch at the acceptance radius, reversed legs turning the short way, the end at the last
//! waypoint, the mission's metrics and CSV columns, and bad missions refused by their field.

mod common;

use common::{dorsal, json, stderr};
use dorsal::engine::guidance::{leg_errors, Guidance, Law, Waypoint};
use dorsal::maneuvers::mission::MissionReport;
use dorsal::prelude::*;
use dorsal::{EndedBy, RunSample};

fn wp(x_m: f64, y_m: f64) -> Waypoint {
    Waypoint {
        x_m,
        y_m,
        depth_m: None,
        speed_m_s: None,
    }
}

/// A 3-DOF mission along `waypoints` with `law`, in `current`, for at most `duration_s`.
fn mission(waypoints: Vec<Waypoint>, law: Law, current: Option<Current>, duration_s: f64) -> Run {
    let mut m = Maneuver::new(
        "mission".into(),
        VehicleChoice::default(),
        Dof::Three,
        duration_s,
        2.0,
        vec![],
    );
    m.waypoints = waypoints;
    m.guidance = Some(Guidance {
        law,
        ..Default::default()
    });
    m.current = current;
    Simulator::new(Vehicle::default_remus()).unwrap().run(&m).unwrap()
}

/// The cross-track error of each sample on the single leg of `run`.
fn cross_track(run: &Run) -> Vec<(f64, f64)> {
    let (waypoints, _) = run.maneuver().mission().unwrap();
    run.samples()
        .iter()
        .map(|s| {
            let p = s.state.position_m;
            (s.time_s, leg_errors(&waypoints[0], &waypoints[1], p.x, p.y).cross_m)
        })
        .collect()
}

#[test]
fn los_settles_off_the_path_in_a_cross_current_by_the_lookahead_times_the_tangent_of_the_crab() {
    // North along x in a 0.3 m/s current toward the east (to starboard).
    let run = mission(
        vec![wp(0.0, 0.0), wp(3000.0, 0.0)],
        Law::Los,
        Some(Current::uniform(0.3, 90.0)),
        400.0,
    );
    let speed = run.samples().last().unwrap().state.speed_m_s();
    let expected = Guidance::default().lookahead_m * (0.3f64 / speed).asin().tan();
    let late: Vec<f64> = cross_track(&run)
        .into_iter()
        .filter(|(t, _)| *t > 300.0)
        .map(|(_, y)| y)
        .collect();
    let mean = late.iter().sum::<f64>() / late.len() as f64;
    assert!(
        (mean - expected).abs() < 0.1 * expected,
        "settles at {mean:.3} m, expected {expected:.3} m"
    );
}

#[test]
fn ilos_and_alos_bring_the_cross_current_offset_under_30_cm_within_300_s() {
    for law in [Law::Ilos, Law::Alos] {
        let run = mission(
            vec![wp(0.0, 0.0), wp(3000.0, 0.0)],
            law,
            Some(Current::uniform(0.3, 90.0)),
            420.0,
        );
        let track = cross_track(&run);
        let worst_late = track
            .iter()
            .filter(|(t, _)| *t >= 300.0)
            .fold(0.0, |m: f64, (_, y)| m.max(y.abs()));
        let worst = track.iter().fold(0.0, |m: f64, (_, y)| m.max(y.abs()));
        assert!(worst_late < 0.3, "{law:?}: |y_e| up to {worst_late:.3} m after 300 s");
        assert!(worst > 0.5, "{law:?}: the current did push it off first ({worst:.3} m)");
    }
}

#[test]
fn the_next_leg_starts_at_the_acceptance_radius_and_the_run_ends_at_the_last_waypoint() {
    let waypoints = vec![wp(0.0, 0.0), wp(150.0, 0.0), wp(150.0, 150.0)];
    let run = mission(waypoints.clone(), Law::Los, None, 600.0);
    assert_eq!(run.ended_by(), EndedBy::LastWaypoint);
    let radius = Guidance::default().acceptance_radius_m;
    let remaining = |s: &RunSample, k: usize| {
        let p = s.state.position_m;
        leg_errors(&waypoints[k], &waypoints[k + 1], p.x, p.y)
    };
    // The heading setpoint follows the second leg's path from the first sample past the acceptance radius on.
    let samples = run.samples();
    let i = samples
        .iter()
        .position(|s| remaining(s, 0).remaining_m < radius)
        .unwrap();
    assert!(remaining(&samples[i - 1], 0).remaining_m > radius);
    let on_second = |s: &RunSample| {
        let e = remaining(s, 1);
        e.path_rad - (e.cross_m / Guidance::default().lookahead_m).atan()
    };
    let setpoint = |s: &RunSample| s.setpoints.heading_rad.unwrap();
    assert!((setpoint(&samples[i]) - on_second(&samples[i])).abs() < 1e-9);
    assert!((setpoint(&samples[i - 1]) - on_second(&samples[i - 1])).abs() > 0.1);
    // It ends where the last leg's distance left reaches the radius.
    let last = samples.last().unwrap();
    assert!(
        (remaining(last, 1).remaining_m - radius).abs() < 1e-6,
        "{}",
        remaining(last, 1).remaining_m
    );
    let report = MissionReport::of(&run).unwrap();
    assert!(report.completed);
    assert_eq!(
        report.legs.iter().map(|l| (l.from, l.to)).collect::<Vec<_>>(),
        [(0, 1), (1, 2)]
    );
    assert!((report.survey_time_s - run.end_time_s()).abs() < 1e-12);
    let legs_time: f64 = report.legs.iter().map(|l| l.time_s).sum();
    assert!((legs_time - report.survey_time_s).abs() < 1.0, "{legs_time}");
    assert!(report.energy_j > 0.0 && report.fin_drag_energy_share == 0.0);
}

#[test]
fn a_reversed_leg_turns_the_short_way() {
    // The second leg comes back nearly on the first: 169° to starboard or to port, never the long way round.
    for (side, sign) in [(20.0, 1.0), (-20.0, -1.0)] {
        let run = mission(vec![wp(0.0, 0.0), wp(100.0, 0.0), wp(0.0, side)], Law::Los, None, 200.0);
        let (waypoints, guidance) = run.maneuver().mission().unwrap();
        let switch = run
            .samples()
            .iter()
            .position(|s| {
                let p = s.state.position_m;
                leg_errors(&waypoints[0], &waypoints[1], p.x, p.y).remaining_m < guidance.acceptance_radius_m
            })
            .unwrap();
        let turn: Vec<f64> = run.samples()[switch..switch + 20]
            .iter()
            .map(|s| s.state.rate_rad_s.z)
            .collect();
        assert!(
            turn.iter().skip(2).all(|r| r * sign > 0.0),
            "side {side}: yaw rates {turn:?}"
        );
        let heading = run.samples().last().unwrap().state.attitude_rad.z.to_degrees();
        assert!(
            heading * sign > 90.0 && heading.abs() < 200.0,
            "side {side}: heading {heading}°"
        );
    }
}

#[test]
fn a_mission_file_reports_its_legs_and_csv_columns_and_bad_missions_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("mission.toml");
    let base = "name = \"two legs\"\ndof = 3\nduration_s = 600.0\nsample_rate_hz = 2.0\n";
    let legs = "[[waypoint]]\nx_m = 0.0\ny_m = 0.0\n[[waypoint]]\nx_m = 120.0\ny_m = 0.0\n[[waypoint]]\nx_m = 120.0\ny_m = -120.0\n";
    std::fs::write(&file, format!("{base}{legs}[guidance]\nlaw = \"ilos\"\n")).unwrap();
    let path = file.to_str().unwrap();
    let v = json(&dorsal(&["run", path, "--json"]));
    assert_eq!(v["ended_by"], "last_waypoint", "{v}");
    let mission = &v["mission"];
    assert_eq!(mission["completed"], true);
    assert_eq!(mission["legs"].as_array().unwrap().len(), 2);
    for key in ["cross_track_rms_m", "survey_time_s", "distance_m", "energy_j"] {
        assert!(mission[key].as_f64().unwrap() > 0.0, "{key}: {mission}");
    }
    let leg = &mission["legs"][0];
    for key in [
        "from",
        "to",
        "time_s",
        "distance_m",
        "cross_track_rms_m",
        "cross_track_max_m",
        "cross_track_final_m",
    ] {
        assert!(!leg[key].is_null(), "{key}: {leg}");
    }
    let csv = dir.path().join("m.csv");
    let o = dorsal(&["run", path, "--csv", csv.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text
        .lines()
        .next()
        .unwrap()
        .ends_with(",leg,cross_track_m,along_track_m"));
    assert!(text.lines().last().unwrap().split(',').rev().nth(2) == Some("1"));
    for (guidance, field) in [
        ("[guidance]\nlaw = \"pursuit\"\n", "law"),
        ("[guidance]\nlookahead_m = 0.0\n", "guidance.lookahead_m"),
        // A look-ahead far below the vehicle's length circles about the path (issue 32: 1e-9 was accepted).
        (
            "[guidance]\nlookahead_m = 1e-9\n",
            "`guidance.lookahead_m`: 1e-9: allowed [1, 1000] m",
        ),
        (
            "[guidance]\nvertical_lookahead_m = 0.5\n",
            "guidance.vertical_lookahead_m",
        ),
        (
            "[guidance]\nacceptance_radius_m = -2.0\n",
            "guidance.acceptance_radius_m",
        ),
        ("[guidance]\nacceptance_radius_m = 500.0\n", "waypoint[1]"),
    ] {
        std::fs::write(&file, format!("{base}{legs}{guidance}")).unwrap();
        let o = dorsal(&["run", path, "--csv", csv.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{guidance}");
        assert!(stderr(&o).contains(field), "{guidance}: {}", stderr(&o));
    }
    std::fs::write(&file, format!("{base}[[waypoint]]\nx_m = 0.0\ny_m = 0.0\n")).unwrap();
    let o = dorsal(&["run", path]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("waypoint"), "{}", stderr(&o));
    std::fs::write(
        &file,
        format!("{base}{legs}[[waypoint]]\nx_m = 0.0\ny_m = 0.0\ndepth_m = -3.0\n"),
    )
    .unwrap();
    let o = dorsal(&["run", path]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("waypoint[3].depth_m"), "{}", stderr(&o));
    // A waypoint below the seabed, a speed out of range: named, nothing written.
    let fresh = dir.path().join("never.csv");
    for (extra, field) in [
        (
            "seabed_depth_m = 30.0
[[waypoint]]
x_m = 0.0
y_m = 0.0
depth_m = 35.0
",
            "waypoint[3].depth_m",
        ),
        (
            "[[waypoint]]
x_m = 0.0
y_m = 0.0
speed_m_s = 4.0
",
            "waypoint[3].speed_m_s",
        ),
    ] {
        let (head, tail) = extra.split_once("[[waypoint]]").unwrap();
        std::fs::write(&file, format!("{base}{head}{legs}[[waypoint]]{tail}")).unwrap();
        let o = dorsal(&["run", path, "--csv", fresh.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{extra}");
        assert!(stderr(&o).contains(field), "{extra}: {}", stderr(&o));
        assert!(!fresh.exists(), "{extra}");
    }
}

#[test]
fn three_d_alos_follows_a_descending_leg_and_holds_the_level_one() {
    let at = |x_m: f64, depth_m: f64| Waypoint {
        x_m,
        y_m: 0.0,
        depth_m: Some(depth_m),
        speed_m_s: None,
    };
    let mut m = Maneuver::new("dive".into(), VehicleChoice::default(), Dof::Six, 600.0, 5.0, vec![]);
    m.waypoints = vec![at(0.0, 10.0), at(200.0, 20.0), at(400.0, 20.0)];
    m.guidance = Some(Guidance::default());
    m.initial.depth_m = Some(10.0);
    let run = Simulator::new(Vehicle::default_remus()).unwrap().run(&m).unwrap();
    assert_eq!(run.ended_by(), EndedBy::LastWaypoint);
    let path = (-10.0f64).atan2(200.0);
    let (waypoints, _) = run.maneuver().mission().unwrap();
    let mid_descent: Vec<&RunSample> = run
        .samples()
        .iter()
        .filter(|s| (60.0..140.0).contains(&s.state.position_m.x))
        .collect();
    for s in &mid_descent {
        let depth = 10.0 + 10.0 * s.state.position_m.x / 200.0;
        assert!(
            (s.state.position_m.z - depth).abs() < 0.5,
            "x {}: depth {}",
            s.state.position_m.x,
            s.state.position_m.z
        );
        assert_eq!(s.setpoints.depth_m.map(|d| (d - depth).abs() < 0.05), Some(true));
    }
    // The track descends at the path's angle (the pitch setpoint differs from it by the angle of attack, which the
    // adaptive offset α̂ learns).
    let (a, b) = (
        mid_descent[0].state.position_m,
        mid_descent[mid_descent.len() - 1].state.position_m,
    );
    let track = (-(b.z - a.z)).atan2(b.x - a.x);
    assert!(
        (track - path).abs() < 0.1 * path.abs(),
        "track {track} against the path's {path}"
    );
    let level: Vec<f64> = run
        .samples()
        .iter()
        .filter(|s| s.state.position_m.x > 300.0)
        .map(|s| s.state.position_m.z - waypoints[2].depth_m.unwrap())
        .collect();
    let rms = (level.iter().map(|e| e * e).sum::<f64>() / level.len() as f64).sqrt();
    assert!(rms < 0.2, "the level leg's depth error RMS {rms}");
}

#[test]
fn the_mission_triggers_are_checked_against_the_mission() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("m.toml");
    let base = "name = \"t\"\ndof = 3\nduration_s = 100.0\n";
    let legs = "[[waypoint]]\nx_m = 0.0\ny_m = 0.0\n[[waypoint]]\nx_m = 100.0\ny_m = 0.0\n";
    for (extra, field) in [
        (
            "[[step]]\nwhen = { leg_started = 1 }\nrudder_deg = 5.0\n",
            "step[0].when.leg_started",
        ),
        (
            "[[step]]\nwhen = { on_path = { cross_track_m = 0.0, heading_deg = 5.0 } }\nrudder_deg = 5.0\n",
            "step[0].when.on_path.cross_track_m",
        ),
    ] {
        std::fs::write(&file, format!("{base}{legs}{extra}")).unwrap();
        let o = dorsal(&["run", file.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{extra}");
        assert!(stderr(&o).contains(field), "{extra}: {}", stderr(&o));
    }
    std::fs::write(
        &file,
        format!(
            "{base}[[step]]\nwhen = {{ on_path = {{ cross_track_m = 1.0, heading_deg = 5.0 }} }}\nrudder_deg = 5.0\n"
        ),
    )
    .unwrap();
    let o = dorsal(&["run", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("needs a mission"), "{}", stderr(&o));
}

/// A leg's speed sets the propeller as the vehicle file's cruise speed does: on a leg at 1.0 m/s the vehicle settles
/// at the steady speed of the same vehicle whose file cruises at 1.0 m/s.
#[test]
fn a_waypoints_speed_sets_the_legs_cruise_speed_as_a_vehicle_file_does() {
    let mut m = Maneuver::new(
        "slow leg".into(),
        VehicleChoice::default(),
        Dof::Three,
        400.0,
        5.0,
        vec![],
    );
    m.waypoints = vec![
        wp(0.0, 0.0),
        wp(100.0, 0.0),
        Waypoint {
            speed_m_s: Some(1.0),
            ..wp(400.0, 0.0)
        },
    ];
    let run = Simulator::preset("remus100-trakht2019").unwrap().run(&m).unwrap();
    let last = run.samples().last().unwrap();
    assert_eq!(last.actual.thrust_fraction, (1.0_f64 / 1.5).powi(2));
    let first_leg = run.samples().iter().find(|s| s.time_s > 60.0).unwrap();
    assert_eq!(
        first_leg.actual.thrust_fraction, 1.0,
        "the file's thrust until the slow leg"
    );
    let mut slow = Vehicle::preset("remus100-trakht2019").unwrap();
    slow.propulsion.cruise_speed_m_s = 1.0;
    let expected = Simulator::new(slow).unwrap().model().steady_speed_m_s();
    let u = last.state.velocity_m_s.x;
    assert!((u - expected).abs() < 2e-3, "{u} m/s vs {expected} m/s");
    assert!(u < 1.0 && u > 0.9, "{u}");
}

#[test]
fn a_waypoint_is_reached_in_three_dimensions_within_the_acceptance_cylinder() {
    // A 6-DOF leg to a waypoint 11 km down ends on the horizontal rule (it "completed" at 75 m before, issue 32):
    // the leg reports the depth missed and the mission is not completed; a reachable depth completes.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("deep.toml");
    let mission = |depth: f64| {
        format!(
            "name = \"deep\"\ndof = 6\nduration_s = 400.0\n[initial]\ndepth_m = 20.0\n[[waypoint]]\nx_m = 0.0\n\
             y_m = 0.0\ndepth_m = 20.0\n[[waypoint]]\nx_m = 150.0\ny_m = 0.0\ndepth_m = {depth}\n"
        )
    };
    for (depth, completed) in [(11_000.0, false), (24.0, true)] {
        std::fs::write(&file, mission(depth)).unwrap();
        let out = json(&dorsal(&["run", file.to_str().unwrap(), "--json"]));
        let m = &out["mission"];
        assert_eq!(out["ended_by"], "last_waypoint", "{out}");
        assert_eq!(m["completed"], completed, "{m}");
        let miss = m["legs"][0]["depth_miss_m"].as_f64().unwrap();
        assert_eq!(miss.abs() <= 5.0, completed, "{miss}");
        let text = String::from_utf8(dorsal(&["run", file.to_str().unwrap()]).stdout).unwrap();
        assert_eq!(
            text.contains("depth missed by more than the acceptance radius"),
            !completed,
            "{text}"
        );
    }
}
