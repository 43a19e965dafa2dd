//! Invariants any faithful implementation must hold: mirror symmetry, the straight run, the retracted fin, the
//! 3-DOF reduction, and what deploying the dorsal fin changes.

mod common;

use dorsal::maneuvers::turn::{run_turn, TurnSpec};
use dorsal::model::forces::{Controls, Family};
use dorsal::model::motion::{Dof, Model, State};
use dorsal::model::vehicle::{DorsalOverride, Vehicle};
use dorsal::model::Tolerances;
use dorsal::Simulator;

fn default_model() -> Model {
    Model::new(&Vehicle::default_remus()).expect("the vehicle has a model")
}

#[test]
fn rudder_minus_delta_mirrors_plus_delta() {
    // The propeller torque rolls the vehicle one way only, so the 6-DOF mirror check removes it; the 3-DOF
    // reduction drops it anyway (thesis §4.2).
    let mut vehicle = Vehicle::default_remus();
    vehicle.propulsion.steady_roll_deg = 0.0;
    let model = Model::new(&vehicle).expect("the vehicle has a model");
    for dof in [Dof::Three, Dof::Six] {
        let plus = run_turn(
            &Simulator::new(model.vehicle.clone()).expect("the vehicle is valid"),
            &TurnSpec {
                rudder_deg: 7.0,
                dof,
                ..Default::default()
            },
        )
        .unwrap();
        let minus = run_turn(
            &Simulator::new(model.vehicle.clone()).expect("the vehicle is valid"),
            &TurnSpec {
                rudder_deg: -7.0,
                dof,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(plus.samples().len(), minus.samples().len());
        for (a, b) in plus.samples().iter().zip(minus.samples()) {
            let (sa, sb) = (&a.state, &b.state);
            for (name, x, y) in [
                ("y", sa.position_m.y, sb.position_m.y),
                ("v", sa.velocity_m_s.y, sb.velocity_m_s.y),
                ("r", sa.rate_rad_s.z, sb.rate_rad_s.z),
                ("psi", sa.attitude_rad.z, sb.attitude_rad.z),
            ] {
                assert!((x + y).abs() < 1e-9, "{dof:?} {name} at t = {}: {x} vs {y}", a.time_s);
            }
            for (name, x, y) in [
                ("x", sa.position_m.x, sb.position_m.x),
                ("u", sa.velocity_m_s.x, sb.velocity_m_s.x),
            ] {
                assert!((x - y).abs() < 1e-9, "{dof:?} {name} at t = {}: {x} vs {y}", a.time_s);
            }
        }
        assert!(
            plus.last().state.rate_rad_s.z > 0.0,
            "positive rudder turns to starboard"
        );
        assert!((plus.metrics.yaw_rate_deg_s + minus.metrics.yaw_rate_deg_s).abs() < 1e-9);
    }
}

#[test]
fn zero_rudder_goes_straight_at_the_steady_speed() {
    let model = default_model();
    let u0 = model.steady_speed_m_s();
    let turn = run_turn(
        &Simulator::new(model.vehicle.clone()).expect("the vehicle is valid"),
        &TurnSpec {
            rudder_deg: 0.0,
            ..Default::default()
        },
    )
    .unwrap();
    for s in turn.samples() {
        assert_eq!(s.state.position_m.y, 0.0);
        assert_eq!(s.state.rate_rad_s.z, 0.0);
        assert!(
            (s.state.velocity_m_s.x - u0).abs() < 1e-9,
            "u drifted to {}",
            s.state.velocity_m_s.x
        );
    }
    let end = turn.last();
    assert!((end.state.position_m.x - u0 * 65.0).abs() < 1e-6);
    assert!(turn.metrics.radius_m.is_none());
}

#[test]
fn retracted_dorsal_fin_equals_a_vehicle_without_one() {
    let bare = Vehicle::default_remus();
    let mut changed = bare.clone();
    // A retracted fin of any size, place and angle changes nothing.
    changed.dorsal_fin.area_m2 = 0.02;
    changed.dorsal_fin.x_m = 0.3;
    changed.dorsal_fin.angle_deg = -20.0;
    let retracted = DorsalOverride {
        retract: true,
        ..Default::default()
    }
    .apply(&changed)
    .unwrap();
    let (a, b) = (
        Model::new(&bare).expect("the vehicle has a model"),
        Model::new(&retracted).expect("the vehicle has a model"),
    );
    assert_eq!(a.coefficients, b.coefficients);
    assert_eq!(a.mass_matrix(), b.mass_matrix());
    let spec = TurnSpec {
        rudder_deg: 10.0,
        ..Default::default()
    };
    let (ta, tb) = (
        run_turn(&Simulator::new(a.vehicle.clone()).expect("the vehicle is valid"), &spec).unwrap(),
        run_turn(&Simulator::new(b.vehicle.clone()).expect("the vehicle is valid"), &spec).unwrap(),
    );
    assert_eq!(ta.samples(), tb.samples());
}

#[test]
fn three_dof_agrees_with_six_dof_held_in_the_plane() {
    // With the CG on the CB, W = B and no propeller torque, the horizontal plane is invariant for the 6-DOF
    // model, so it must reproduce the 3-DOF reduction.
    let mut vehicle = Vehicle::default_remus();
    vehicle.mass.center_of_gravity_m = [0.0, 0.0, 0.0];
    vehicle.mass.buoyancy_n = vehicle.mass.weight_n;
    vehicle.propulsion.steady_roll_deg = 0.0;
    let model = Model::new(&vehicle).expect("the vehicle has a model");
    let tolerances = Tolerances {
        absolute: 1e-10,
        relative: 1e-10,
    };
    let spec3 = TurnSpec {
        rudder_deg: 10.0,
        dof: Dof::Three,
        tolerances,
        ..Default::default()
    };
    // At 10 m, with the depth autopilot on: it has nothing to correct, so the planes stay at zero.
    let spec6 = TurnSpec {
        dof: Dof::Six,
        depth_m: Some(10.0),
        ..spec3
    };
    let (t3, t6) = (
        run_turn(
            &Simulator::new(model.vehicle.clone()).expect("the vehicle is valid"),
            &spec3,
        )
        .unwrap(),
        run_turn(
            &Simulator::new(model.vehicle.clone()).expect("the vehicle is valid"),
            &spec6,
        )
        .unwrap(),
    );
    for (a, b) in t3.samples().iter().zip(t6.samples()) {
        assert!(b.state.position_m.z == 10.0 && b.actual.stern_plane_rad.abs() < 1e-12);
        let mut b_position = b.state.position_m;
        b_position.z = 0.0;
        let d = (a.state.position_m - b_position).norm()
            + (a.state.velocity_m_s - b.state.velocity_m_s).norm()
            + (a.state.rate_rad_s - b.state.rate_rad_s).norm()
            + (a.state.attitude_rad - b.state.attitude_rad).norm();
        assert!(d < 1e-6, "t = {}: 3-DOF and 6-DOF differ by {d}", a.time_s);
        assert!(b.state.attitude_rad.x.abs() < 1e-12);
    }
    // And the derivatives agree exactly at a turning state.
    let mut state = State::straight(1.3);
    state.velocity_m_s.y = -0.05;
    state.rate_rad_s.z = 0.1;
    let controls = model.controls(0.1);
    let d3 = model.derivative_3dof(&state.to_array3(), &controls);
    let d6 = model.derivative_6dof(&state.to_array6(), &controls);
    for (i3, i6) in [(0, 0), (1, 1), (2, 5), (3, 6), (4, 7), (5, 11)] {
        assert!(
            (d3[i3] - d6[i6]).abs() < 1e-12,
            "component {i3}: {} vs {}",
            d3[i3],
            d6[i6]
        );
    }
}

#[test]
fn deploying_the_dorsal_fin_changes_added_mass_drag_and_adds_lift_at_its_station() {
    let bare = default_model();
    let vehicle = common::finned_vehicle();
    let finned = Model::new(&vehicle).expect("the vehicle has a model");
    let (a0, a1) = (bare.coefficients.added_mass, finned.coefficients.added_mass);
    assert!(
        a1.y_vdot < a0.y_vdot,
        "Yv̇ grows in magnitude: {} vs {}",
        a1.y_vdot,
        a0.y_vdot
    );
    assert!(a1.n_vdot != a0.n_vdot && a1.n_rdot < a0.n_rdot);
    assert_eq!(a1.z_wdot, a0.z_wdot, "a vertical fin adds no heave added mass");
    assert_eq!(
        bare.coefficients.nuv_munk, finned.coefficients.nuv_munk,
        "Munk term unchanged (thesis ch. 5)"
    );
    // The fin adds cross-flow drag.
    assert!(finned.coefficients.drag_reductions.yvv < bare.coefficients.drag_reductions.yvv);
    let mut state = State::straight(1.4);
    state.velocity_m_s.y = 0.1;
    let controls = Controls::default();
    let (f0, f1) = (bare.forces(&state, &controls), finned.forces(&state, &controls));
    assert!(f1.get(Family::CrossflowDrag)[1] < f0.get(Family::CrossflowDrag)[1]);
    // Lift at its station: N = x_d·Y, opposing the sideslip.
    let lift = f1.get(Family::DorsalFin);
    assert_eq!(f0.get(Family::DorsalFin), nalgebra::Vector6::zeros());
    assert!(lift[1] < 0.0, "the fin resists v > 0");
    assert!((lift[5] - 0.15 * lift[1]).abs() < 1e-12);
    // A positive fin angle at zero sideslip pushes its station to port, as a positive rudder does.
    let deflected = finned.forces(
        &State::straight(1.4),
        &Controls {
            dorsal_rad: 0.1,
            ..Default::default()
        },
    );
    assert!(deflected.get(Family::DorsalFin)[1] < 0.0);
    let rudder = bare.forces(
        &State::straight(1.4),
        &Controls {
            rudder_rad: 0.1,
            ..Default::default()
        },
    );
    assert!(rudder.get(Family::Rudder)[1] < 0.0 && rudder.get(Family::Rudder)[5] > 0.0);
}

#[test]
fn published_preset_flips_only_the_first_moment_sign() {
    let physical = Model::new(&Vehicle::preset("remus100-trakht2019").unwrap())
        .expect("the vehicle has a model")
        .coefficients
        .added_mass;
    let published = Model::new(&Vehicle::preset("remus100-trakht2019-published").unwrap())
        .expect("the vehicle has a model")
        .coefficients
        .added_mass;
    assert!(physical.y_rdot > 0.0 && published.y_rdot < 0.0);
    assert_eq!(physical.y_rdot, -published.y_rdot);
    assert_eq!(physical.z_qdot, -published.z_qdot);
    assert_eq!(physical.y_vdot, published.y_vdot);
    assert_eq!(physical.n_rdot, published.n_rdot);
    // Trakht's stations: Yṙ ≈ 2.75 in magnitude (equations note §5.2).
    assert!((physical.y_rdot - 2.75).abs() < 0.1, "{}", physical.y_rdot);
}

#[test]
fn physical_default_turns_harder_than_the_published_preset() {
    let spec = TurnSpec {
        rudder_deg: 10.0,
        ..Default::default()
    };
    let physical = run_turn(
        &Simulator::new(default_model().vehicle.clone()).expect("the vehicle is valid"),
        &spec,
    )
    .unwrap();
    let published = run_turn(
        &Simulator::new(
            Model::new(&Vehicle::preset("remus100-trakht2019-published").unwrap())
                .expect("the vehicle has a model")
                .vehicle
                .clone(),
        )
        .expect("the vehicle is valid"),
        &spec,
    )
    .unwrap();
    assert!(physical.metrics.yaw_rate_deg_s > 1.1 * published.metrics.yaw_rate_deg_s);
}

#[test]
fn steady_turn_forces_balance() {
    let model = default_model();
    let turn = run_turn(
        &Simulator::new(model.vehicle.clone()).expect("the vehicle is valid"),
        &TurnSpec {
            rudder_deg: 10.0,
            ..Default::default()
        },
    )
    .unwrap();
    let total = turn.forces_at(&model, turn.samples().len() - 1).total();
    for i in [0, 1, 5] {
        assert!(total[i].abs() < 1e-3, "residual {i}: {}", total[i]);
    }
}

#[test]
fn convective_added_mass_reading_is_an_option_that_matters() {
    // Equations note §15: hull-only values in the convective terms change the 10° yaw rate by 15–37 %.
    use dorsal::model::vehicle::ConvectiveAddedMass;
    let base = Vehicle::preset("remus100-trakht2019-published").unwrap();
    let mut hull_only = base.clone();
    hull_only.model.convective_added_mass = ConvectiveAddedMass::HullOnly;
    let spec = TurnSpec {
        rudder_deg: 10.0,
        ..Default::default()
    };
    let a = run_turn(&Simulator::new(base.clone()).expect("the vehicle is valid"), &spec)
        .unwrap()
        .metrics
        .yaw_rate_deg_s;
    let b = run_turn(&Simulator::new(hull_only.clone()).expect("the vehicle is valid"), &spec)
        .unwrap()
        .metrics
        .yaw_rate_deg_s;
    let change = (b / a - 1.0).abs();
    assert!(
        change > 0.05,
        "hull-only convective terms change the yaw rate by {change}"
    );
    let (ma, mb) = (
        Model::new(&base).expect("the vehicle has a model"),
        Model::new(&hull_only).expect("the vehicle has a model"),
    );
    assert_eq!(
        ma.mass_matrix(),
        mb.mass_matrix(),
        "the mass matrix keeps the fin sections"
    );
}
