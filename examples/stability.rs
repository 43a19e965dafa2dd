//! The straight-line stability of the sway–yaw motion as the dorsal fin moves along the hull: the two eigenvalues of
//! the linearised sway–yaw system (1/s; both negative: stable) for the fin erected at x from −0.3 m to 0.5 m, and
//! the bare vehicle's: `cargo run --example stability`.

use dorsal::analysis::stability::HorizontalStability;
use dorsal::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let bare = Simulator::new(Vehicle::default_remus())?;
    let eigenvalues = |simulator: &Simulator| -> Result<String, Box<dyn std::error::Error>> {
        let s = HorizontalStability::of_straight_run(simulator.model())?;
        let [a, b] = s.eigenvalues;
        Ok(format!("{:+.4}{:+.4}i  {:+.4}{:+.4}i", a.re, a.im, b.re, b.im))
    };
    println!("fin x (m)   sway–yaw eigenvalues (1/s)");
    println!("bare        {}", eigenvalues(&bare)?);
    for i in 0..=8 {
        let x_m = -0.3 + 0.1 * f64::from(i);
        let fin = VehicleChoice {
            dorsal_x_m: Some(x_m),
            ..VehicleChoice::default()
        };
        let simulator = Simulator::new(fin.apply_to(bare.vehicle())?)?;
        println!("{x_m:+.2}       {}", eigenvalues(&simulator)?);
    }
    Ok(())
}
