//! The 10°/10° zig-zag of the default vehicle through the library's front door, its metrics printed as the JSON
//! object of `dorsal zigzag --json` (the same keys and values): `cargo run --example zigzag`.

use dorsal::maneuvers::catalogue::report_json;
use dorsal::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let simulator = Simulator::new(Vehicle::default_remus())?;
    let zigzag = ZigzagSpec::default();
    let runs = zigzag.run_on(&simulator, &|maneuver| maneuver)?;
    let metrics = zigzag.metrics(&runs);
    println!("{}", serde_json::to_string_pretty(&report_json(&metrics, &runs))?);
    Ok(())
}
