//! The viewer's lab logic without a window: the picker builds the engine's maneuvers, the session runs them (and
//! the user's commands) through the engine for the vehicle and the ghost, scrubbing shows the recorded state, the
//! stability panel agrees with `dorsal stability`, the scenarios load and run.

mod common;

use common::{dorsal, json, stderr};
use dorsal::engine::program::RudderCommand;
use dorsal::engine::program::{Step, VehicleChoice};
use dorsal::lab::choice::{ManeuverChoice, ManeuverKind, FREE_RUN_HORIZON_S};
use dorsal::lab::metrics::live_metrics;
use dorsal::lab::session::{GhostSpec, Session};
use dorsal::maneuvers::scenario::{Scenario, ScenarioGhost};
use dorsal::maneuvers::zigzag::ZigzagSpec;
use dorsal::model::vehicle::Vehicle;
use dorsal::Simulator;

fn finned() -> Vehicle {
    common::finned_vehicle()
}

fn session(kind: ManeuverKind, vehicle: Vehicle, ghost: Option<GhostSpec>) -> Session {
    let choice = ManeuverChoice {
        kind,
        rudder_deg: if kind == ManeuverKind::FreeRun { 0.0 } else { 10.0 },
        ..Default::default()
    };
    Session::start(
        vehicle,
        choice.maneuver(VehicleChoice::default()),
        kind == ManeuverKind::FreeRun,
        ghost,
    )
    .unwrap()
}

#[test]
fn picking_the_zigzag_builds_and_runs_the_engines_zigzag() {
    let choice = ManeuverChoice {
        kind: ManeuverKind::Standard("zigzag"),
        ..Default::default()
    };
    let m = choice.maneuver(VehicleChoice::default());
    let expected = ZigzagSpec {
        sample_rate_hz: 20.0,
        ..Default::default()
    }
    .maneuver(VehicleChoice::default());
    assert_eq!(m, expected);
    let vehicle = Vehicle::default_remus();
    let s = Session::start(vehicle.clone(), m.clone(), false, None).unwrap();
    let direct = Simulator::new(vehicle.clone()).unwrap().run(&m).unwrap().into_result();
    assert_eq!(s.main.run().end_time_s, direct.end_time_s);
    assert_eq!(s.main.run().last().state, direct.last().state);
    // The rudder switches sign where the heading has changed by +10°.
    let switch = &s.main.run().events[1];
    assert!((switch.state.attitude_rad.z.to_degrees() - 10.0).abs() < 1e-6);
    let before = s.main.sample_at(switch.time_s - 0.1).commanded.rudder_rad;
    let after = s.main.sample_at(switch.time_s + 0.1).commanded.rudder_rad;
    assert!(before > 0.0 && after < 0.0, "{before} → {after}");
}

#[test]
fn every_kind_runs_and_its_metrics_appear_as_they_become_known() {
    for kind in ManeuverKind::all() {
        let s = session(kind, Vehicle::default_remus(), None);
        let choice = ManeuverChoice {
            kind,
            ..Default::default()
        };
        assert!(live_metrics(Some(&choice), s.main.run(), 0.1).is_empty(), "{kind:?}");
        let end = s.main.run().end_time_s;
        let early = live_metrics(Some(&choice), s.main.run(), 0.2 * end);
        let late = live_metrics(Some(&choice), s.main.run(), end);
        let known = |rows: &[(String, Option<String>)]| rows.iter().filter(|r| r.1.is_some()).count();
        assert!(
            known(&late) >= known(&early) && known(&late) >= 1,
            "{kind:?}: {early:?} / {late:?}"
        );
    }
    let s = session(ManeuverKind::Standard("zigzag"), Vehicle::default_remus(), None);
    let choice = ManeuverChoice {
        kind: ManeuverKind::Standard("zigzag"),
        ..Default::default()
    };
    let overshoots = |t: f64| {
        live_metrics(Some(&choice), s.main.run(), t)
            .into_iter()
            .find(|r| r.0 == "overshoots")
            .and_then(|r| r.1)
    };
    let first_check = s.main.run().events[1].time_s;
    assert_eq!(
        overshoots(first_check - 0.5),
        None,
        "no overshoot before the first check"
    );
    assert!(overshoots(s.main.run().end_time_s).unwrap().matches(',').count() >= 2);
}

#[test]
fn scrubbing_shows_the_state_recorded_then_and_a_command_keeps_the_past() {
    let mut s = session(ManeuverKind::FreeRun, Vehicle::default_remus(), None);
    s.advance(12.0).unwrap();
    let recorded = s.main.run().trajectory.state_at(5.0);
    s.seek(5.0);
    assert_eq!(s.state(), recorded);
    assert_eq!(s.main.sample_at(5.0).time_s, 5.0);
    // A rudder command at t = 5 s: the past is kept, the future changes.
    let at_4 = s.main.sample_at(4.0).state;
    s.command(Step {
        rudder: Some(RudderCommand::AngleDeg(-20.0)),
        ..Default::default()
    })
    .unwrap();
    let d = (s.main.sample_at(4.0).state.position_m - at_4.position_m).norm();
    assert!(d < 1e-6, "the past moved by {d} m");
    s.advance(10.0).unwrap();
    assert!(
        s.state().rate_rad_s.z < -0.05,
        "turning to port: {}",
        s.state().rate_rad_s.z
    );
    assert!(s.main.run().end_time_s >= s.time_s);
}

#[test]
fn a_free_run_at_zero_rudder_goes_straight_and_is_extended_as_it_plays() {
    let mut s = session(ManeuverKind::FreeRun, Vehicle::default_remus(), None);
    let u0 = s.state().velocity_m_s.x;
    for _ in 0..100 {
        s.advance(1.0).unwrap();
    }
    assert!((s.time_s - 100.0).abs() < 1e-9, "{}", s.time_s);
    assert!(s.main.run().end_time_s > 100.0 && s.main.run().end_time_s <= 100.0 + FREE_RUN_HORIZON_S + 1e-9);
    let st = s.state();
    assert!(st.position_m.y.abs() < 1e-6 && (st.velocity_m_s.x - u0).abs() < 1e-6);
    assert!((st.position_m.x - 100.0 * u0).abs() < 1e-3);
}

#[test]
fn dragging_a_slider_while_running_merges_its_commands() {
    let mut s = session(ManeuverKind::FreeRun, Vehicle::default_remus(), None);
    for i in 0..60 {
        s.advance(1.0 / 60.0).unwrap();
        s.command(Step {
            rudder: Some(RudderCommand::AngleDeg(i as f64 / 4.0)),
            ..Default::default()
        })
        .unwrap();
    }
    let user = s
        .maneuver
        .steps
        .iter()
        .filter(|st| st.label.as_deref() == Some("user"))
        .count();
    assert!((3..=6).contains(&user), "{user} steps for one second of dragging");
    assert_eq!(s.maneuver.steps.last().unwrap().rudder_angle_deg(), Some(59.0 / 4.0));
}

#[test]
fn the_ghost_without_the_fin_is_the_bare_vehicle_and_parts_from_a_finned_one() {
    // A vehicle with no fin: the ghost runs the very same vehicle.
    let mut s = session(
        ManeuverKind::Standard("turn"),
        Vehicle::default_remus(),
        Some(GhostSpec::WithoutFin),
    );
    s.advance(30.0).unwrap();
    let g = s.ghost.as_ref().unwrap();
    assert_eq!(g.sample_at(30.0).state, s.main.sample_at(30.0).state);
    // A counter-rotated fin: the two trails part.
    let vehicle = common::counter_rotated_fin_vehicle();
    let mut s = session(ManeuverKind::Standard("turn"), vehicle, Some(GhostSpec::WithoutFin));
    s.advance(30.0).unwrap();
    let g = s.ghost.as_ref().unwrap();
    let apart = (g.sample_at(30.0).state.position_m - s.main.sample_at(30.0).state.position_m).norm();
    assert!(apart > 1.0, "{apart} m apart");
    assert!(!g.vehicle().dorsal_fin.deployed && g.run().samples.iter().all(|s| s.fin_fraction == 0.0));
    assert_eq!(g.trail_until(30.0).len(), s.main.trail_until(30.0).len());
}

#[test]
fn the_stability_panel_agrees_with_dorsal_stability() {
    let s = session(ManeuverKind::FreeRun, finned(), None);
    let o = dorsal(&["stability", "--json", "--dorsal-x", "0.15"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    let panel = s.stability.current(1.0).as_ref().unwrap();
    let cli = v["horizontal"]["eigenvalues"].as_array().unwrap();
    for (l, c) in panel.horizontal.eigenvalues.iter().zip(cli) {
        assert!((l.re - c[0].as_f64().unwrap()).abs() < 1e-9 * l.re.abs().max(1.0));
        assert!((l.im - c[1].as_f64().unwrap()).abs() < 1e-9);
    }
    let c = v["horizontal"]["criterion"].as_f64().unwrap();
    assert!((panel.horizontal.criterion - c).abs() < 1e-12 * c.abs().max(1e-9));
    // The bare analysis is the retracted vehicle's.
    let o = dorsal(&["stability", "--json"]);
    let bare = json(&o)["horizontal"]["eigenvalues"][0][0].as_f64().unwrap();
    let panel_bare = s.stability.bare.as_ref().unwrap().horizontal.eigenvalues[0].re;
    assert!((panel_bare - bare).abs() < 1e-9, "{panel_bare} vs {bare}");
}

#[test]
fn the_shipped_scenarios_load_and_run_with_their_ghosts() {
    let scenarios = Scenario::shipped();
    assert_eq!(scenarios.len(), 8);
    for sc in scenarios {
        let words = sc.caption.split_whitespace().count();
        assert!((25..=90).contains(&words), "{}: {words} words", sc.title);
        let file = std::path::Path::new("assets/scenarios/x.toml");
        let vehicle = dorsal::input::maneuver_vehicle(&sc.maneuver, file).unwrap();
        let ghost = match &sc.ghost {
            Some(ScenarioGhost::WithoutFin) => Some(GhostSpec::WithoutFin),
            Some(ScenarioGhost::Vehicle(choice)) => {
                let m = dorsal::engine::program::Maneuver {
                    vehicle: choice.clone(),
                    ..sc.maneuver.clone()
                };
                let ghost = dorsal::input::maneuver_vehicle(&m, file).unwrap();
                Some(GhostSpec::Vehicle(Box::new(ghost)))
            }
            Some(ScenarioGhost::Guidance(g)) => Some(GhostSpec::Guidance(*g)),
            Some(ScenarioGhost::CalmSea) => Some(GhostSpec::CalmSea),
            None => None,
        };
        assert!(ghost.is_some(), "{}: every lesson compares", sc.title);
        let mut s = Session::start(vehicle, sc.maneuver.clone(), false, ghost).unwrap();
        s.advance(1e9).unwrap();
        assert!(s.finished(), "{}", sc.title);
        let (a, b) = (
            s.main.sample_at(s.time_s),
            s.ghost.as_ref().unwrap().sample_at(s.time_s),
        );
        assert!(
            (a.state.position_m - b.state.position_m).norm() > 0.1,
            "{}: the ghost shows a difference",
            sc.title
        );
    }
}

/// The cross-current lesson's numbers: the LOS ghost settles at Δ·tan(asin(V_c/U)) east of the path (reference
/// `currents-guidance.md` §3, within 10 %), the ALOS vehicle within 0.3 m of it.
#[test]
fn the_cross_current_lesson_shows_the_los_offset_and_alos_removing_it() {
    let sc = Scenario::shipped()
        .into_iter()
        .find(|s| s.title == "LOS vs ALOS in a cross current")
        .expect("the lesson is shipped");
    let Some(ScenarioGhost::Guidance(los)) = sc.ghost else {
        panic!("its ghost flies another law")
    };
    let file = std::path::Path::new("assets/scenarios/x.toml");
    let vehicle = dorsal::input::maneuver_vehicle(&sc.maneuver, file).unwrap();
    let mut s = Session::start(vehicle, sc.maneuver.clone(), false, Some(GhostSpec::Guidance(los))).unwrap();
    s.advance(1e9).unwrap();
    let (alos, los) = (&s.main, s.ghost.as_ref().unwrap());
    let t = s.time_s;
    let (alos_y, los_y) = (
        alos.track_at(t).unwrap().errors.cross_m,
        los.track_at(t).unwrap().errors.cross_m,
    );
    // East of a leg heading north is to starboard: positive.
    let current = sc.maneuver.current.as_ref().unwrap().speed_m_s.unwrap();
    let u = los.sample_at(t).state.velocity_m_s.norm();
    let expected = los.maneuver().mission().unwrap().1.lookahead_m * (current / u).asin().tan();
    assert!(
        (los_y - expected).abs() < 0.1 * expected,
        "LOS {los_y} m vs {expected} m"
    );
    assert!(alos_y.abs() < 0.3, "ALOS {alos_y} m");
    // The lab's ocean readings: the current at the vehicle flows east.
    let c = alos.current_at(t);
    assert!((c.y - current).abs() < 1e-12 && c.x.abs() < 1e-12, "{c:?}");
    assert_eq!(alos.run().waypoints_m(), vec![[0.0, 0.0, 0.0], [400.0, 0.0, 0.0]]);
}

#[cfg(feature = "viewer")]
#[test]
fn the_stability_window_follows_the_fin_angle_slider() {
    use dorsal::ui::settings::ViewerSettings;
    use dorsal::ui::Actions;
    use dorsal::viewer::lab::Lab;
    let vehicle = finned();
    let settings = ViewerSettings::from_vehicle(&vehicle, 0.0);
    let mut lab = Lab::new(vehicle, "remus100-trakht2019".into(), settings).unwrap();
    lab.tick(0.5);
    // The slider moves the fin to −10° (a command at the playhead) …
    lab.settings.dorsal_angle_deg = -10.0;
    lab.apply(Actions {
        commands: vec![Step {
            dorsal_angle_deg: Some(-10.0),
            ..Default::default()
        }],
        ..Default::default()
    });
    assert!(lab.status.is_empty(), "{}", lab.status);
    // … and the window shows what `dorsal stability` says of that fin.
    let o = dorsal(&["stability", "--json", "--dorsal-x", "0.15", "--dorsal-angle", "-10"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let cli = json(&o)["horizontal"]["eigenvalues"][0][0].as_f64().unwrap();
    let shown = lab.session.stability.finned.as_ref().unwrap().horizontal.eigenvalues[0].re;
    assert!((shown - cli).abs() < 1e-9, "{shown} vs {cli}");
    let at_zero = json(&dorsal(&["stability", "--json", "--dorsal-x", "0.15"]))["horizontal"]["eigenvalues"][0][0]
        .as_f64()
        .unwrap();
    assert!((cli - at_zero).abs() > 1e-4, "the angle matters: {cli} vs {at_zero}");
}

#[cfg(feature = "viewer")]
#[test]
fn opening_a_file_reads_what_it_is_from_its_contents() {
    use dorsal::ui::settings::ViewerSettings;
    use dorsal::viewer::lab::{Lab, Source};
    let vehicle = Vehicle::default_remus();
    let settings = ViewerSettings::from_vehicle(&vehicle, 0.0);
    let mut lab = Lab::new(vehicle, "remus100-trakht2019".into(), settings).unwrap();
    // A scenario: its maneuver, its caption, its ghost (the published preset).
    lab.open(std::path::Path::new("assets/scenarios/sign-of-yrdot.toml"))
        .unwrap();
    assert!(matches!(lab.source, Source::Scenario(_)));
    let ghost = lab.session.ghost.as_ref().expect("the scenario's ghost");
    assert!(
        ghost.vehicle().name.to_lowercase().contains("published"),
        "{}",
        ghost.vehicle().name
    );
    assert_eq!(lab.session.main.maneuver().steps[0].rudder_angle_deg(), Some(10.0));
    // A maneuver file.
    lab.open(std::path::Path::new("assets/maneuvers/zigzag-10-10.toml"))
        .unwrap();
    assert!(matches!(lab.source, Source::File(..)));
    // A vehicle file: the base changes, the maneuver stays.
    lab.open(std::path::Path::new("assets/vehicles/remus100-prestero2001.toml"))
        .unwrap();
    assert!(lab.base.name.contains("Prestero"), "{}", lab.base.name);
    // Neither: an error naming the file, the session untouched.
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("notes.toml");
    std::fs::write(&bad, "title = 3\n").unwrap();
    let err = lab.open(&bad).unwrap_err().to_string();
    assert!(err.contains("notes.toml") && err.contains("neither"), "{err}");
}

#[cfg(feature = "viewer")]
#[test]
fn a_file_handed_over_as_text_opens_as_from_its_path_and_the_session_saves_as_csv_and_maneuver() {
    // The web page hands the lab a picked or dropped file's name and text; the desktop reads the path.
    use dorsal::viewer::lab::Source;
    let mut lab = default_lab();
    let path = std::path::Path::new("assets/maneuvers/zigzag-10-10.toml");
    let text = std::fs::read_to_string(path).unwrap();
    lab.open_text(std::path::Path::new("zigzag-10-10.toml"), &text).unwrap();
    assert!(matches!(lab.source, Source::File(..)));
    let mut from_path = default_lab();
    from_path.open(path).unwrap();
    assert_eq!(lab.session.maneuver, from_path.session.maneuver);
    lab.session.advance(8.0).unwrap();
    // The CSV is the time history up to the playhead, with `dorsal run --csv`'s header.
    let csv = lab.history_csv();
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().starts_with("time_s,x_m,y_m,z_m,"));
    let rows: Vec<f64> = lines.map(|l| l.split(',').next().unwrap().parse().unwrap()).collect();
    assert_eq!(rows[0], 0.0);
    let last = *rows.last().unwrap();
    assert!((last - 8.0).abs() < 1e-9, "the last row at the playhead: {last}");
    // The maneuver file runs again to the same program.
    let saved = dorsal::engine::program::Maneuver::from_toml_str(&lab.maneuver_file()).unwrap();
    assert_eq!(saved.steps, lab.session.maneuver.steps);
    assert_eq!(saved.vehicle.preset, "remus100-trakht2019");
}

#[cfg(feature = "viewer")]
#[test]
fn the_timeline_leaves_a_playhead_half_a_hundredth_from_its_two_decimals_running() {
    // The timeline shows the playhead to two decimals; a playhead halfway between two of them (0.445 s: 0.45 is
    // 0.0050000000000000044 away in binary) is no move of the user's. The web page's 0.1 ms clock put its playhead
    // on one every hundred frames or so, and the lab paused there.
    use dorsal::viewer::paint::layout;
    let mut lab = default_lab();
    let ctx = egui::Context::default();
    dorsal::ui::configure(&ctx);
    for t in [0.065, 0.125, 0.445, 8.045] {
        lab.session.seek(t);
        let laid = layout(&ctx, common::screen(1280, 720), &mut lab, (1280, 720));
        assert!(!lab.settings.paused, "the timeline paused the lab at t = {t} s");
        let seek = laid.painted.actions.seek_s;
        assert_eq!(seek, None, "the timeline moved the playhead from t = {t} s");
        assert_eq!(lab.session.time_s, t);
    }
}

#[cfg(feature = "viewer")]
#[test]
fn at_1280_by_720_and_1600_by_900_no_text_overlaps_and_the_vehicle_stays_in_view() {
    // A projector in class: the free-body and stability windows beside the vehicle, not over it; no label over
    // another (free-body numbers, legends, plots, panel), whatever the maneuver.
    use dorsal::lab::choice::ManeuverKind;
    use dorsal::ui::settings::{GhostSetting, ViewerSettings};
    use dorsal::viewer::lab::Lab;
    let vehicle = common::counter_rotated_fin_vehicle();
    for (kind, t, (width, height)) in [
        (ManeuverKind::Standard("zigzag"), 8.0, (1280, 720)),
        (ManeuverKind::Standard("turn"), 20.0, (1280, 720)),
        (ManeuverKind::FreeRun, 3.0, (1280, 720)),
        (ManeuverKind::Standard("depth-change"), 15.0, (1280, 720)),
        (ManeuverKind::Standard("zigzag"), 8.0, (1600, 900)),
        (ManeuverKind::Standard("depth-change"), 15.0, (1600, 900)),
    ] {
        let mut settings = ViewerSettings::from_vehicle(&vehicle, 10.0);
        settings.choice.kind = kind;
        settings.ghost = GhostSetting::WithoutFin;
        let mut lab = Lab::new(vehicle.clone(), "remus100-trakht2019".into(), settings).unwrap();
        lab.session.advance(t).unwrap();
        lab.refresh_metrics();
        let ctx = egui::Context::default();
        let laid = settled_layout(&ctx, &mut lab, (width, height));
        let texts = &laid.text_rects;
        assert!(
            texts.len() > 50,
            "{kind:?}: the lab's text is seen ({} pieces)",
            texts.len()
        );
        for (i, (a, ta)) in texts.iter().enumerate() {
            for (b, tb) in &texts[i + 1..] {
                let overlap = a.intersect(*b);
                assert!(
                    !(overlap.width() > 1.0 && overlap.height() > 1.0),
                    "{kind:?} at t = {t} s, {width}×{height}: {ta:?} {a:?} overlaps {tb:?} {b:?}"
                );
            }
        }
        // The vehicle sits at the scene's centre: no window covers it.
        let [x, y, w, h] = laid.painted.viewport_px;
        let centre = [x + 0.5 * w, y + 0.5 * h];
        for r in &laid.rects_px {
            let inside = |v: f32, lo: u32, len: u32| v >= lo as f32 && v <= (lo + len) as f32;
            assert!(
                !(inside(centre[0], r[0], r[2]) && inside(centre[1], r[1], r[3])),
                "{kind:?}: a window {r:?} covers the vehicle at {centre:?}"
            );
        }
    }
}

/// The lab's UI laid out at `size` (px) in `ctx` (configured), after four frames so that the windows settle.
#[cfg(feature = "viewer")]
fn settled_layout(
    ctx: &egui::Context,
    lab: &mut dorsal::viewer::lab::Lab,
    (width, height): (u32, u32),
) -> dorsal::viewer::paint::Laid {
    dorsal::ui::configure(ctx);
    let mut laid = dorsal::viewer::paint::layout(ctx, common::screen(width, height), lab, (width, height));
    for _ in 0..3 {
        laid = dorsal::viewer::paint::layout(ctx, common::screen(width, height), lab, (width, height));
    }
    laid
}

/// The lab on the default vehicle, its free run at 0° rudder.
#[cfg(feature = "viewer")]
fn default_lab() -> dorsal::viewer::lab::Lab {
    let vehicle = Vehicle::default_remus();
    let settings = dorsal::ui::settings::ViewerSettings::from_vehicle(&vehicle, 0.0);
    dorsal::viewer::lab::Lab::new(vehicle, "remus100-trakht2019".into(), settings).unwrap()
}

/// A session resumed at every command equals the final program run in one go from t = 0 (1e-9 on every sample),
/// for the vehicle and its ghost, in 3-DOF and 6-DOF, with merged commands, a fin deployed and horizons extended.
#[test]
fn a_resumed_session_equals_its_program_run_in_one_go() {
    use dorsal::engine::program::FinCommand;
    for (kind_six, ghost) in [(false, Some(GhostSpec::WithoutFin)), (true, None)] {
        let choice = ManeuverChoice {
            kind: ManeuverKind::FreeRun,
            six_dof: kind_six,
            ..Default::default()
        };
        let vehicle = common::counter_rotated_fin_vehicle();
        let mut vehicle_retracted = vehicle.clone();
        vehicle_retracted.dorsal_fin.deployed = false;
        let mut s = Session::start(
            vehicle_retracted.clone(),
            choice.maneuver(VehicleChoice::default()),
            true,
            ghost,
        )
        .unwrap();
        let commands: Vec<(f64, Step)> = vec![
            (
                3.0,
                Step {
                    rudder: Some(RudderCommand::AngleDeg(12.0)),
                    ..Default::default()
                },
            ),
            // Within the merge window: replaces the previous command.
            (
                0.1,
                Step {
                    rudder: Some(RudderCommand::AngleDeg(15.0)),
                    ..Default::default()
                },
            ),
            (
                7.5,
                Step {
                    dorsal: Some(FinCommand::Deploy),
                    ..Default::default()
                },
            ),
            (
                20.0,
                Step {
                    rudder: Some(RudderCommand::HeadingDeg(200.0)),
                    ..Default::default()
                },
            ),
            (
                40.0,
                Step {
                    rudder: Some(RudderCommand::AngleDeg(-8.0)),
                    ..Default::default()
                },
            ),
        ];
        for (dt, step) in commands {
            s.advance(dt).unwrap();
            s.command(step).unwrap();
        }
        // Past the horizon: the run is extended (resumed) twice.
        s.advance(50.0).unwrap();
        let one_go = |v: &Vehicle, m: &dorsal::engine::program::Maneuver| {
            Simulator::new(v.clone()).unwrap().run(m).unwrap().into_result()
        };
        let mut runs = vec![(&s.main, one_go(&vehicle_retracted, s.main.maneuver()))];
        if let Some(g) = &s.ghost {
            runs.push((g, one_go(g.vehicle(), g.maneuver())));
        }
        for (resumed, direct) in runs {
            let r = resumed.run();
            assert_eq!(r.samples.len(), direct.samples.len());
            assert_eq!(r.events.len(), direct.events.len());
            assert_eq!(r.end_time_s, direct.end_time_s);
            for (a, b) in r.samples.iter().zip(&direct.samples) {
                assert_eq!(a.time_s, b.time_s);
                let (a, b) = (a.state.to_array6(), b.state.to_array6());
                let gap = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
                assert!(gap <= 1e-9, "{gap}");
            }
            for t in [1.0, 33.3, 70.0, r.end_time_s] {
                assert_eq!(r.trajectory.state_at(t), direct.trajectory.state_at(t));
            }
        }
    }
}

/// Rudder presses one frame apart, as the lab takes them (the press's command applied at the next frame, then the
/// tick): each one counts, at 60, 30 and 24 frames a second. The slider follows the output sample at the playhead,
/// and one recorded before the last command would pull it back, so that the next press counts from the old value.
#[cfg(feature = "viewer")]
#[test]
fn rudder_presses_a_frame_apart_all_count() {
    for fps in [60.0, 30.0, 24.0] {
        let mut lab = default_lab();
        let mut pending = dorsal::ui::Actions::default();
        for press in 1..=10 {
            lab.apply(std::mem::take(&mut pending));
            lab.tick(1.0 / fps);
            lab.settings.rudder_deg += 1.0;
            pending.commands.push(Step {
                rudder: Some(RudderCommand::AngleDeg(lab.settings.rudder_deg)),
                ..Default::default()
            });
            assert_eq!(lab.settings.rudder_deg, press as f64, "press {press} at {fps} frames/s");
        }
    }
}

#[cfg(feature = "viewer")]
#[test]
fn the_tank_window_plays_the_pmm_beside_the_model_and_identifies_the_sessions_run() {
    use dorsal::lab::choice::ManeuverKind;
    use dorsal::ui::settings::ViewerSettings;
    use dorsal::ui::Actions;
    use dorsal::viewer::lab::Lab;
    let vehicle = finned();
    let mut settings = ViewerSettings::from_vehicle(&vehicle, 10.0);
    settings.choice.kind = ManeuverKind::Standard("zigzag");
    settings.show_tank = true;
    let mut lab = Lab::new(vehicle, "remus100-trakht2019".into(), settings).unwrap();
    lab.session.advance(60.0).unwrap();
    // The window's test is the tank's own, for the vehicle as it is now (its fin erected).
    let report = lab.session.tank.current(lab.settings.tank_test, 1.0).as_ref().unwrap();
    let cli = json(&dorsal(&["tank", "pure-sway", "--dorsal-x", "0.15", "--json"]));
    let shown = report.derivatives["Y_v"].value;
    assert!((shown - cli["derivatives"]["Y_v"]["value"].as_f64().unwrap()).abs() < 1e-9);
    let ctx = egui::Context::default();
    let laid = settled_layout(&ctx, &mut lab, (1600, 900));
    let texts: Vec<&str> = laid.text_rects.iter().map(|(_, t)| t.as_str()).collect();
    for expected in ["Towing tank (PMM)", "whole test", "Identify this run", "Yvdot"] {
        assert!(
            texts.iter().any(|t| t.contains(expected)),
            "{expected} not drawn: {texts:?}"
        );
    }
    // The run identified: a 10/10 zig-zag's Nomoto K is the nonlinear vehicle's, far below the linear model's.
    lab.apply(Actions {
        identify_run: true,
        ..Default::default()
    });
    assert!(lab.status.is_empty(), "{}", lab.status);
    let id = lab.identification.as_ref().unwrap();
    assert_eq!(id.until_s, lab.session.time_s);
    let k = id.nomoto.as_ref().unwrap().derived.nomoto_k_per_s.unwrap();
    let linear = lab.session.stability.finned.as_ref().unwrap().horizontal.nomoto_k_per_s;
    assert!(k > 1.0 && k < linear / 3.0, "K {k} against the linear model's {linear}");
}

#[cfg(feature = "viewer")]
#[test]
fn the_fin_designer_window_draws_its_front_and_a_design_loads_its_fin() {
    use dorsal::lab::design::nearest;
    use dorsal::ui::settings::ViewerSettings;
    use dorsal::ui::Actions;
    use dorsal::viewer::lab::Lab;
    let vehicle = dorsal::model::vehicle::Vehicle::default_remus();
    let mut settings = ViewerSettings::from_vehicle(&vehicle, 15.0);
    settings.show_design = true;
    let mut lab = Lab::new(vehicle, "remus100-trakht2019".into(), settings).unwrap();
    lab.apply(Actions {
        design_rudder_deg: Some(15.0),
        ..Default::default()
    });
    assert!(lab.status.is_empty(), "{}", lab.status);
    let front = lab.design.clone().unwrap().unwrap();
    assert!(front.points.len() >= 5 && front.rudder_deg == 15.0);
    let ctx = egui::Context::default();
    let laid = settled_layout(&ctx, &mut lab, (1600, 900));
    let texts: Vec<&str> = laid.text_rects.iter().map(|(_, t)| t.as_str()).collect();
    for expected in ["Fin designer", "click one to load its fin"] {
        assert!(
            texts.iter().any(|t| t.contains(expected)),
            "{expected} not drawn: {texts:?}"
        );
    }
    // What a click on the front's tightest design does: the fin's x and angle into the settings, the vehicle
    // rebuilt, its turn the design's.
    let tightest = nearest(&front, 100.0, 0.0).unwrap();
    lab.settings.dorsal_x_m = tightest.x_m;
    lab.settings.dorsal_angle_deg = tightest.angle_deg;
    lab.settings.dorsal_deployed = true;
    lab.apply(Actions {
        vehicle_changed: true,
        ..Default::default()
    });
    assert!(lab.status.is_empty(), "{}", lab.status);
    let fin = &lab.session.main.vehicle().dorsal_fin;
    assert_eq!(
        (fin.x_m, fin.angle_deg, fin.deployed),
        (tightest.x_m, tightest.angle_deg, true)
    );
}

#[cfg(feature = "viewer")]
#[test]
fn dragging_the_fins_tip_in_the_side_view_makes_it_taller_and_the_vehicle_follows() {
    use dorsal::lab::fin_editor::Handle;
    use dorsal::ui::settings::ViewerSettings;
    use dorsal::viewer::lab::Lab;
    use dorsal::viewer::paint::layout;
    let vehicle = finned();
    let mut settings = ViewerSettings::from_vehicle(&vehicle, 10.0);
    settings.show_fin_editor = true;
    settings.ventral_pair = true;
    let mut lab = Lab::new(vehicle.clone(), "remus100-trakht2019".into(), settings).unwrap();
    let ctx = egui::Context::default();
    dorsal::ui::configure(&ctx);
    let frame = |lab: &mut Lab, events: Vec<egui::Event>| {
        let mut input = common::screen(1600, 900);
        input.events = events;
        let laid = layout(&ctx, input, lab, (1600, 900));
        lab.apply(laid.painted.actions.clone());
        laid
    };
    let mut laid = frame(&mut lab, Vec::new());
    for _ in 0..3 {
        laid = frame(&mut lab, Vec::new());
    }
    let texts: Vec<&str> = laid.text_rects.iter().map(|(_, t)| t.as_str()).collect();
    assert!(texts.iter().any(|t| t.contains("Fin on the hull")), "{texts:?}");
    let handles = dorsal::ui::handle_positions(&ctx);
    let at = |handle: Handle, sign: f64| {
        handles
            .iter()
            .find(|(h, s, _)| *h == handle && *s == sign)
            .map(|(_, _, p)| *p)
            .unwrap()
    };
    // The dorsal fin's tip is above its root, the anal fin's below; both at the fin's x.
    let (tip, anal_tip, body) = (at(Handle::Tip, 1.0), at(Handle::Tip, -1.0), at(Handle::Body, 1.0));
    assert!(tip.y < body.y && anal_tip.y > body.y && (tip.x - anal_tip.x).abs() < 0.5);
    // Drag the tip 24 points up: the span grows by 24 points of the view's scale, the chord and x stay.
    let button = |pos: egui::Pos2, pressed: bool| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    let span_before = lab.settings.dorsal_span_m;
    frame(&mut lab, vec![egui::Event::PointerMoved(tip)]);
    frame(&mut lab, vec![button(tip, true)]);
    for k in 1..=4 {
        frame(
            &mut lab,
            vec![egui::Event::PointerMoved(tip - egui::vec2(0.0, 6.0 * k as f32))],
        );
    }
    frame(&mut lab, vec![button(tip - egui::vec2(0.0, 24.0), false)]);
    assert!(lab.status.is_empty(), "{}", lab.status);
    let fin = &lab.session.main.vehicle().dorsal_fin;
    assert!(
        fin.span_m > span_before + 0.03,
        "span {} from {span_before}",
        fin.span_m
    );
    assert_eq!(fin.span_m, lab.settings.dorsal_span_m);
    let chord = |f: &dorsal::model::vehicle::ErectableFin| f.area_m2 / f.span_m;
    assert!((chord(fin) - chord(&vehicle.dorsal_fin)).abs() < 1e-9 && fin.x_m == vehicle.dorsal_fin.x_m);
    // The anal fin is the dorsal's linked copy: taller with it.
    let anal = lab.session.main.vehicle().ventral_fin.as_ref().unwrap();
    assert!(anal.linked && anal.span_m == fin.span_m);
}

#[cfg(feature = "viewer")]
#[test]
fn every_scenario_at_1280_by_720_and_1600_by_900_has_no_text_covered_and_free_body_labels_clear_of_the_arcs() {
    // Issue 32: the caption covered the stability window's table ("The sign of Yṙ" at 20 s); free-body labels
    // overlapped each other and the moment arcs.
    use dorsal::ui::settings::ViewerSettings;
    use dorsal::viewer::lab::Lab;
    for scenario in Scenario::shipped() {
        for (width, height) in [(1280, 720), (1600, 900)] {
            let vehicle = Vehicle::default_remus();
            let settings = ViewerSettings::from_vehicle(&vehicle, 10.0);
            let mut lab = Lab::new(vehicle, "remus100-trakht2019".into(), settings).unwrap();
            lab.load_scenario(scenario.clone(), std::path::Path::new("assets/scenarios/x.toml"))
                .unwrap();
            lab.session.advance(20.0).unwrap();
            lab.refresh_metrics();
            let ctx = egui::Context::default();
            let laid = settled_layout(&ctx, &mut lab, (width, height));
            let what = format!("{} at {width}×{height}", scenario.title);
            let texts = &laid.text_rects;
            // The picker names what runs: a mission, not the picker's last maneuver.
            let picked = if scenario.maneuver.mission().is_some() {
                "mission"
            } else {
                "scenario"
            };
            assert!(
                texts.iter().any(|(_, t)| t == picked),
                "{what}: the picker says {picked}"
            );
            assert!(
                texts.iter().any(|(_, t)| t.contains(&scenario.title)),
                "{what}: its caption is shown"
            );
            for (i, (a, ta)) in texts.iter().enumerate() {
                for (b, tb) in &texts[i + 1..] {
                    let o = a.intersect(*b);
                    assert!(
                        !(o.width() > 1.0 && o.height() > 1.0),
                        "{what}: {ta:?} {a:?} overlaps {tb:?} {b:?}"
                    );
                }
            }
            let (labels, arcs) = dorsal::ui::label_rects(&ctx);
            assert!(!labels.is_empty(), "{what}: the free-body numbers are drawn");
            for (i, a) in labels.iter().enumerate() {
                for b in labels[i + 1..].iter().chain(&arcs) {
                    assert!(!a.intersects(*b), "{what}: a free-body label {a:?} covers {b:?}");
                }
            }
        }
    }
}

/// The sea control: the picker's maneuver runs in the regular wave it sets (the free-body diagram then shows the
/// waves' families and the scene its surface at −η), and a height of 0 is a calm sea again.
#[cfg(feature = "viewer")]
#[test]
fn the_sea_control_puts_the_picked_maneuver_in_waves() {
    use dorsal::render::camera::OrbitCamera;
    use dorsal::ui::Actions;
    let mut lab = default_lab();
    lab.settings.choice.six_dof = true;
    lab.settings.sea.height_m = 1.0;
    lab.apply(Actions {
        pick: true,
        ..Default::default()
    });
    assert!(lab.status.is_empty(), "{}", lab.status);
    lab.tick(2.0);
    let run = lab.session.main.run();
    let sea = run.waves.as_ref().expect("in waves").sea().clone();
    assert_eq!(sea.components.len(), 1);
    assert!(lab.session.main.forces_at(lab.session.time_s).has_waves);
    let frame = lab.frame(&OrbitCamera::default(), 1.5);
    let t = lab.session.time_s;
    let surface: Vec<[f32; 3]> = frame.lines.iter().map(|l| l.position).filter(|p| p[2] < 1.0).collect();
    assert!(surface.iter().any(|p| p[2].abs() > 0.3), "the surface moves");
    for p in surface.iter().step_by(101) {
        let eta = sea.elevation_m(f64::from(p[0]), f64::from(p[1]), t);
        assert!((f64::from(p[2]) + eta).abs() < 1e-4, "{p:?} vs η {eta}");
    }
    // Too steep a wave is refused on the status line, the session going on.
    lab.settings.sea = dorsal::ui::settings::SeaSetting {
        height_m: 3.0,
        period_s: 2.0,
        direction_deg: 180.0,
    };
    lab.apply(Actions {
        pick: true,
        ..Default::default()
    });
    assert!(lab.status.contains("too steep"), "{}", lab.status);
    lab.settings.sea.height_m = 0.0;
    lab.apply(Actions {
        pick: true,
        ..Default::default()
    });
    assert!(lab.session.main.run().waves.is_none(), "calm again");
}
