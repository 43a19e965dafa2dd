//! Waves in a run (docs/waves.md): a calm sea is still water bit for bit, a very long wave is a slowly varying
//! current, depth keeping near the surface suffers as e^(−kz), a port sea mirrors a starboard one, a vehicle too
//! shallow in a big sea broaches, and bad seas are refused naming the flag or field.

mod common;

use common::{dorsal, stderr};
use dorsal::engine::program::Maneuver;
use dorsal::prelude::*;
use dorsal::studies::sea_keeping::depth_keeping_in_waves;
use dorsal::waves::SeaState;

/// A regular wave of `height_m`, `period_s` toward `direction_deg`.
fn regular(height_m: f64, period_s: f64, direction_deg: f64) -> SeaState {
    SeaState::parse(&format!(
        "height={height_m},period={period_s},direction={direction_deg}"
    ))
    .unwrap()
}

/// Depth keeping: the straight run at `depth_m` holding depth and heading north (6-DOF) for `duration_s`, in
/// `waves`.
fn depth_keeping(depth_m: f64, duration_s: f64, waves: Option<SeaState>) -> Run {
    let simulator = Simulator::new(Vehicle::default_remus()).unwrap();
    let mut maneuver = Maneuver::new(
        "depth keeping".into(),
        VehicleChoice::default(),
        Dof::Six,
        duration_s,
        10.0,
        Vec::new(),
    );
    maneuver.initial.depth_m = Some(depth_m);
    maneuver.waves = waves;
    simulator.run(&maneuver).unwrap()
}

/// A straight run at 4 m with the planes at zero (no depth autopilot to answer the water's heave) for 20 s, in
/// `waves` or a `current`.
fn passive(waves: Option<SeaState>, current: Option<Current>) -> Run {
    let simulator = Simulator::new(Vehicle::default_remus()).unwrap();
    let mut maneuver = Maneuver::new(
        "passive".into(),
        VehicleChoice::default(),
        Dof::Six,
        20.0,
        10.0,
        Vec::new(),
    );
    maneuver.initial.depth_m = Some(4.0);
    maneuver.autopilot.depth_hold = Some(false);
    maneuver.waves = waves;
    maneuver.current = current;
    simulator.run(&maneuver).unwrap()
}

#[test]
fn a_calm_sea_is_still_water_bit_for_bit() {
    let still = depth_keeping(3.0, 30.0, None);
    let calm = depth_keeping(3.0, 30.0, Some(regular(0.0, 6.0, 90.0)));
    assert_eq!(still.samples(), calm.samples());
    assert!(still.result().waves.is_none() && calm.result().waves.is_none());
    // Nor do the breakdowns show the waves' families.
    assert!(!still.forces_at(10.0).has_waves);
    let wavy = depth_keeping(3.0, 30.0, Some(regular(0.5, 6.0, 90.0)));
    assert!(wavy.forces_at(10.0).has_waves && wavy.samples() != still.samples());
}

#[test]
fn a_very_long_wave_is_a_slowly_varying_current() {
    // T = 20000 s, A = 600 m (steepness 1e-6): at the crest the orbital velocity is ωA = 0.188 m/s toward the
    // wave's direction and level; for 20 s (a thousandth of a period) it is a current of that speed.
    let (period, amplitude, direction) = (20000.0, 600.0, 60.0);
    let w = std::f64::consts::TAU / period;
    let speed = w * amplitude;
    let waves = passive(Some(regular(2.0 * amplitude, period, direction)), None);
    let current = Current {
        vertical_m_s: 0.0,
        ..Current::uniform(speed, direction)
    };
    let current = passive(None, Some(current));
    for (a, b) in waves.samples().iter().zip(current.samples()).skip(1) {
        let (pa, pb) = (a.state.position_m, b.state.position_m);
        let travelled = pb.norm();
        assert!(
            (pa - pb).norm() < 0.01 * travelled,
            "t = {}: {pa:?} vs {pb:?}",
            a.time_s
        );
        let (va, vb) = (a.state.velocity_m_s, b.state.velocity_m_s);
        assert!(
            (va - vb).norm() < 0.01 * vb.norm(),
            "t = {}: {va:?} vs {vb:?}",
            a.time_s
        );
        // The loads the vehicle feels, family by family, but for the waves' own (tiny here: ω²A = 6e-5 m/s²).
        let (fa, fb) = (waves.forces_at(a.time_s), current.forces_at(b.time_s));
        for ((family, x), (_, y)) in fa.families().zip(fb.families()) {
            assert!(
                (x - y).norm() < 0.01 * y.norm() + 1e-3,
                "t = {}: {family:?} {x:?} vs {y:?}",
                a.time_s
            );
        }
    }
}

#[test]
fn a_very_long_wave_and_a_current_add() {
    // The same 20000 s wave's crest (0.188 m/s toward 60°) with a 0.3 m/s current toward 150° (at right angles): the
    // vehicle is carried as by one current of their sum, 0.354 m/s toward 60° + atan(0.3/0.188).
    let (period, amplitude) = (20000.0, 600.0);
    let crest = std::f64::consts::TAU / period * amplitude;
    let current = |speed: f64, direction: f64| Current {
        vertical_m_s: 0.0,
        ..Current::uniform(speed, direction)
    };
    let both = passive(Some(regular(2.0 * amplitude, period, 60.0)), Some(current(0.3, 150.0)));
    let sum = passive(
        None,
        Some(current(crest.hypot(0.3), 60.0 + (0.3 / crest).atan().to_degrees())),
    );
    for (a, b) in both.samples().iter().zip(sum.samples()).skip(1) {
        let (pa, pb) = (a.state.position_m, b.state.position_m);
        assert!(
            (pa - pb).norm() < 0.01 * pb.norm(),
            "t = {}: {pa:?} vs {pb:?}",
            a.time_s
        );
    }
}

#[test]
fn depth_keeping_near_the_surface_suffers_as_e_to_the_minus_kz() {
    // A 1 m, 8 s head sea (k = 0.0629 1/m): the depth and pitch errors at 2, 5 and 10 m, after the start.
    let simulator = Simulator::new(Vehicle::default_remus()).unwrap();
    let errors = depth_keeping_in_waves(&simulator, &regular(1.0, 8.0, 180.0), &[2.0, 5.0, 10.0]).unwrap();
    let k = dorsal::waves::wavenumber(std::f64::consts::TAU / 8.0, None);
    // Linear in the wave, the errors scale with its flow at depth: between 2 and 5 m and between 5 and 10 m they
    // fall by e^(−k·Δz) (0.828 and 0.730) within 2 % (docs/waves.md has the numbers).
    for (a, b) in [(errors[0], errors[1]), (errors[1], errors[2])] {
        let decay = (-k * (b.depth_m - a.depth_m)).exp();
        let (depth, pitch) = (b.depth_rms_m / a.depth_rms_m, b.pitch_rms_deg / a.pitch_rms_deg);
        assert!(
            (depth / decay - 1.0).abs() < 0.02,
            "depth: {depth} vs {decay} ({errors:?})"
        );
        assert!(
            (pitch / decay - 1.0).abs() < 0.03,
            "pitch: {pitch} vs {decay} ({errors:?})"
        );
    }
    // And they are real: at 2 m the vehicle heaves by more than the water's orbit there (A·e^(−2k)/√2 = 0.31 m RMS)
    // and pitches to follow the orbital flow's angle (ωA·e^(−2k)/U ≈ 14°).
    assert!(
        errors[0].depth_rms_m > 0.3 && errors[0].pitch_rms_deg > 10.0,
        "{errors:?}"
    );
    // In a calm sea it holds its depth.
    let calm = depth_keeping_in_waves(&simulator, &regular(0.0, 8.0, 180.0), &[2.0]).unwrap();
    assert!(calm[0].depth_rms_m < 1e-3, "{calm:?}");
}

#[test]
fn a_sea_from_port_mirrors_a_sea_from_starboard_in_the_horizontal_plane() {
    let simulator = Simulator::new(Vehicle::default_remus()).unwrap();
    let run = |direction: f64| {
        let spec = TurnSpec {
            rudder_deg: 0.0,
            dof: Dof::Three,
            duration_s: 40.0,
            sample_interval_s: 0.5,
            ..Default::default()
        };
        let mut maneuver = spec.maneuver(VehicleChoice::default());
        maneuver.waves = Some(regular(0.6, 5.0, direction));
        simulator.run(&maneuver).unwrap()
    };
    let (starboard, port) = (run(60.0), run(-60.0));
    let mut moved = 0.0_f64;
    for (s, p) in starboard.samples().iter().zip(port.samples()) {
        let (a, b) = (s.state, p.state);
        moved = moved.max(a.position_m.y.abs());
        assert!((a.position_m.x - b.position_m.x).abs() < 1e-6, "{a:?} {b:?}");
        assert!((a.position_m.y + b.position_m.y).abs() < 1e-6);
        assert!((a.attitude_rad.z + b.attitude_rad.z).abs() < 1e-8);
        assert!((a.velocity_m_s.y + b.velocity_m_s.y).abs() < 1e-8);
    }
    assert!(moved > 0.05, "the sea moved the vehicle sideways {moved} m");
}

#[test]
fn a_run_that_broaches_in_waves_ends_broached() {
    // From 2 m the stern planes at −10° pitch the nose up: the REMUS climbs through the surface, in a calm sea and
    // in a 1 m, 6 s head sea, whose troughs and orbital heave change when.
    let run = |waves: Option<SeaState>| {
        let simulator = Simulator::new(Vehicle::default_remus()).unwrap();
        let climb = Step {
            plane: Some(PlaneCommand::AngleDeg(-10.0)),
            when: Trigger::TimeS(0.0),
            ..Step::default()
        };
        let mut maneuver = Maneuver::new(
            "climb".into(),
            VehicleChoice::default(),
            Dof::Six,
            60.0,
            10.0,
            vec![climb],
        );
        maneuver.initial.depth_m = Some(2.0);
        maneuver.waves = waves;
        simulator.run(&maneuver).unwrap()
    };
    let (calm, wavy) = (run(None), run(Some(regular(1.0, 6.0, 180.0))));
    assert_eq!(calm.result().ended_by, EndedBy::Broached);
    assert_eq!(wavy.result().ended_by, EndedBy::Broached);
    let (a, b) = (calm.result().end_time_s, wavy.result().end_time_s);
    assert!((a - b).abs() > 0.05, "calm {a} s, waves {b} s");
}

#[test]
fn bad_seas_are_refused_naming_the_flag_or_the_field() {
    for (waves, named) in [
        ("height=-1,period=6", "--waves"),
        ("height=1,period=0", "period 0"),
        ("height=1,period=2", "too steep"),
        ("spectrum=pm,hs=0,tp=8", "hs 0"),
        ("height=1,period=6,direction=north", "direction `north`"),
        ("spectrum=jonswap,hs=1,tp=8,gamma=9", "gamma 9"),
        ("height=1", "period: missing"),
        ("swell=1", "`swell` is not a key"),
        ("spectrum=pm,hs=0.1,tp=0.5", "--waves tp"),
    ] {
        let out = dorsal(&["turn", "--rudder", "10", "--dof", "6", "--waves", waves]);
        assert_eq!(out.status.code(), Some(2), "{waves}");
        let err = stderr(&out);
        assert!(err.contains(named) && !err.contains("panicked"), "{waves}: {err}");
    }
    // In a maneuver file the field is named.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("w.toml");
    std::fs::write(
        &file,
        "name = \"w\"\ndof = 6\nduration_s = 10.0\n[vehicle]\npreset = \"remus100\"\n[waves]\nheight_m = 1.0\n",
    )
    .unwrap();
    let out = dorsal(&["run", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("waves.period_s"), "{}", stderr(&out));
}
