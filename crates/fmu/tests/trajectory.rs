//! The FMU's instance against dorsal's own runs of the same inputs: at every communication point its trajectory
//! equals the run's within the integrator's tolerance (a 65 s 10° turn: heading within 0.01°, position within
//! 1 mm), for communication steps from 0.01 to 1 s, 3-DOF and 6-DOF, with the fin erected during the run.

use dorsal_core::engine::program::{FinCommand, Maneuver, RudderCommand, Step, Trigger, VehicleChoice};
use dorsal_core::maneuvers::turn::TurnSpec;
use dorsal_core::model::vehicle::DEFAULT_PRESET;
use dorsal_core::{Dof, Run, Simulator, Vehicle};
use dorsal_fmu::instance::{Exported, Instance};
use dorsal_fmu::variables::Kind;

fn instance(dof: Dof) -> Instance {
    Instance::new(Exported::new(Vehicle::preset(DEFAULT_PRESET).unwrap(), dof).unwrap())
}

fn vr(fmu: &Instance, name: &str) -> u32 {
    fmu.variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

/// The largest heading (deg) and position (m) differences between the FMU's outputs and `run`'s state over the
/// communication points `k·step_s` up to `end_s`, the inputs set by `inputs(fmu, t)` before each step.
fn compare(dof: Dof, run: &Run, step_s: f64, end_s: f64, inputs: &dyn Fn(&mut Instance, f64)) -> (f64, f64) {
    let mut fmu = instance(dof);
    inputs(&mut fmu, 0.0);
    fmu.enter_initialization(None, 0.0, Some(end_s)).unwrap();
    fmu.exit_initialization().unwrap();
    let [x, y, z, heading] = ["x_m", "y_m", "z_m", "heading_deg"].map(|n| vr(&fmu, n));
    let (mut worst_heading, mut worst_position) = (0.0_f64, 0.0_f64);
    let steps = (end_s / step_s).round() as usize;
    for k in 0..steps {
        let t = k as f64 * step_s;
        inputs(&mut fmu, t);
        assert!(!fmu.do_step(t, step_s).unwrap(), "ended at {t} s");
        let reached = (k + 1) as f64 * step_s;
        let state = run.state_at(reached);
        let get = |fmu: &mut Instance, r| fmu.get(r, Kind::Float64).unwrap();
        let dh = get(&mut fmu, heading) - state.attitude_rad.z.to_degrees();
        let dp = (get(&mut fmu, x) - state.position_m.x)
            .hypot(get(&mut fmu, y) - state.position_m.y)
            .hypot(get(&mut fmu, z) - state.position_m.z);
        worst_heading = worst_heading.max(dh.abs());
        worst_position = worst_position.max(dp);
    }
    (worst_heading, worst_position)
}

#[test]
fn a_65_s_ten_degree_turn_equals_dorsal_turn_at_every_communication_point() {
    for dof in [Dof::Three, Dof::Six] {
        let spec = TurnSpec {
            rudder_deg: 10.0,
            dof,
            ..TurnSpec::default()
        };
        let sim = Simulator::preset(DEFAULT_PRESET).unwrap();
        let run = sim.run(&spec.maneuver(VehicleChoice::default())).unwrap();
        for step_s in [0.01, 0.1, 0.65, 1.0] {
            let (heading, position) = compare(dof, &run, step_s, 65.0, &|fmu, t| {
                if t == 0.0 {
                    let r = vr(fmu, "rudder_deg");
                    fmu.set(r, Kind::Float64, 10.0).unwrap();
                }
            });
            assert!(
                heading < 0.01 && position < 1e-3,
                "{dof:?} step {step_s} s: {heading}°, {position} m"
            );
        }
    }
}

#[test]
fn a_scripted_rudder_sequence_with_the_fin_erected_mid_run_equals_dorsal_run() {
    for dof in [Dof::Three, Dof::Six] {
        let step = |t: f64, rudder: Option<f64>, fin: Option<FinCommand>| Step {
            when: Trigger::TimeS(t),
            rudder: rudder.map(RudderCommand::AngleDeg),
            dorsal: fin,
            ..Default::default()
        };
        let mut maneuver = Maneuver::new(
            "sequence".into(),
            VehicleChoice::default(),
            dof,
            60.0,
            10.0,
            vec![
                step(0.0, Some(10.0), None),
                step(15.0, Some(-15.0), None),
                step(25.0, None, Some(FinCommand::Deploy)),
                step(40.0, Some(5.0), None),
            ],
        );
        maneuver.autopilot.heading_hold = Some(false);
        let run = Simulator::preset(DEFAULT_PRESET).unwrap().run(&maneuver).unwrap();
        let inputs = |fmu: &mut Instance, t: f64| {
            let rudder = if t < 15.0 - 1e-9 {
                10.0
            } else if t < 40.0 - 1e-9 {
                -15.0
            } else {
                5.0
            };
            let r = vr(fmu, "rudder_deg");
            fmu.set(r, Kind::Float64, rudder).unwrap();
            let f = vr(fmu, "dorsal_erected");
            fmu.set(f, Kind::Boolean, if t >= 25.0 - 1e-9 { 1.0 } else { 0.0 })
                .unwrap();
        };
        for step_s in [0.05, 0.5, 1.0] {
            let (heading, position) = compare(dof, &run, step_s, 60.0, &inputs);
            assert!(
                heading < 0.01 && position < 1e-3,
                "{dof:?} step {step_s} s: {heading}°, {position} m"
            );
        }
    }
}

#[test]
fn a_fin_erected_from_the_start_is_dorsal_turn_with_the_fin_and_differs_from_the_bare_turn() {
    let spec = TurnSpec::default();
    let sim = Simulator::preset(DEFAULT_PRESET).unwrap();
    let bare = sim.run(&spec.maneuver(VehicleChoice::default())).unwrap();
    let finned = sim
        .with_fin_deployed(true)
        .unwrap()
        .run(&spec.maneuver(VehicleChoice::default()))
        .unwrap();
    let erected = |fmu: &mut Instance, t: f64| {
        if t == 0.0 {
            let (r, f) = (vr(fmu, "rudder_deg"), vr(fmu, "dorsal_erected"));
            fmu.set(r, Kind::Float64, 10.0).unwrap();
            fmu.set(f, Kind::Boolean, 1.0).unwrap();
        }
    };
    let (heading, position) = compare(Dof::Three, &finned, 0.5, 65.0, &erected);
    assert!(heading < 0.01 && position < 1e-3, "{heading}°, {position} m");
    let (heading, _) = compare(Dof::Three, &bare, 0.5, 65.0, &erected);
    assert!(heading > 1.0, "the fin changes the heading by {heading}° only");
}
