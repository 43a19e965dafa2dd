//! A maneuver program built in code and run through the front door: a 15° starboard turn, the dorsal fin erected
//! when the heading has changed by 90°, a pull-out (the rudder back to 0) at 180°, and the end 30 s later. Prints
//! the events with the state at each: `cargo run --example custom_maneuver`.

use dorsal::engine::program::RudderCommand;
use dorsal::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The fin's geometry: at x = 0.15 m, its angle 0; retracted at the start (`dorsal_deployed = false`).
    let vehicle = VehicleChoice {
        dorsal_x_m: Some(0.15),
        dorsal_angle_deg: Some(0.0),
        dorsal_deployed: Some(false),
        ..VehicleChoice::default()
    };
    let simulator = Simulator::new(vehicle.apply_to(&Vehicle::default_remus())?)?;
    let steps = vec![
        Step {
            label: Some("turn".into()),
            when: Trigger::TimeS(0.0),
            rudder: Some(RudderCommand::AngleDeg(15.0)),
            ..Step::default()
        },
        Step {
            label: Some("erect the fin".into()),
            when: Trigger::HeadingChangeDeg(90.0),
            dorsal: Some(FinCommand::Deploy),
            ..Step::default()
        },
        Step {
            label: Some("pull out".into()),
            when: Trigger::HeadingChangeDeg(180.0),
            rudder: Some(RudderCommand::AngleDeg(0.0)),
            ..Step::default()
        },
        Step {
            label: Some("end".into()),
            when: Trigger::AfterS(30.0),
            stop: true,
            ..Step::default()
        },
    ];
    let maneuver = Maneuver::new("turn, fin, pull-out".into(), vehicle, Dof::Three, 600.0, 20.0, steps);
    let run = simulator.run(&maneuver)?;
    for event in run.events() {
        let s = &event.state;
        println!(
            "t = {:8.3} s  {:<14} heading change {:+8.2}°  yaw rate {:+6.3} deg/s  speed {:.3} m/s",
            event.time_s,
            event.label,
            s.attitude_rad.z.to_degrees(),
            s.rate_rad_s.z.to_degrees(),
            s.speed_m_s()
        );
    }
    println!("ended by {} at t = {:.3} s", run.ended_by().key(), run.end_time_s());
    Ok(())
}
