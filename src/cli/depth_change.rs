//! `dorsal depth-change`: a step of the depth autopilot's setpoint, 6-DOF.

use anyhow::{bail, Result};
use clap::Args;
use serde_json::Value;

use super::args::{finite, positive};
use super::maneuver::{run_one, LabelledRun, ManeuverFlags, Study};
use crate::maneuver::depth_change::{DepthChangeMetrics, DepthChangeSpec};
use crate::maneuver::program::{Maneuver, VehicleChoice, MAX_DURATION_S};
use crate::model::motion::Dof;
use crate::model::vehicle::Vehicle;

/// Flags of `dorsal depth-change`.
#[derive(Debug, Clone, Args)]
pub struct DepthChangeArgs {
    /// Target depth (m, 0 to 11000; the hull must stay below the surface).
    #[arg(long, value_name = "M", value_parser = finite, allow_negative_numbers = true)]
    pub to: f64,
    /// Start depth (m; default the vehicle file's `environment.default_depth_m`).
    #[arg(long, value_name = "M", value_parser = finite, allow_negative_numbers = true)]
    pub from: Option<f64>,
    /// Simulated time (s, at most 7200).
    #[arg(long, value_name = "S", default_value_t = 120.0, value_parser = positive, allow_negative_numbers = true)]
    pub duration: f64,
    #[command(flatten)]
    pub flags: ManeuverFlags,
}

impl DepthChangeArgs {
    fn spec(&self) -> DepthChangeSpec {
        DepthChangeSpec {
            from_m: self.from.or(self.flags.depth),
            to_m: self.to,
            duration_s: self.duration,
            sample_rate_hz: self.flags.sample_rate,
        }
    }
}

impl Study for DepthChangeArgs {
    fn default_dof(&self) -> Dof {
        Dof::Six
    }

    fn primary(&self, vehicle: VehicleChoice) -> Maneuver {
        self.spec().maneuver(vehicle)
    }

    fn run(&self, vehicle: &Vehicle, flags: &ManeuverFlags) -> Result<Vec<LabelledRun>> {
        let mut maneuver = flags.apply(self.primary(flags.choice()));
        maneuver.initial.depth_m = self.spec().from_m;
        Ok(vec![run_one(vehicle, &maneuver, "depth_change")?])
    }

    fn metrics(&self, runs: &[LabelledRun]) -> Value {
        serde_json::to_value(DepthChangeMetrics::from_run(&runs[0].run, &self.spec())).expect("metrics serialise")
    }
}

/// Runs `dorsal depth-change`.
pub fn run(args: &DepthChangeArgs) -> Result<()> {
    let vehicle = args.flags.vehicle.vehicle()?;
    if args.flags.dof == Some(Dof::Three) {
        bail!("--dof 3: a depth change is a 6-DOF maneuver");
    }
    if args.flags.no_autopilot {
        bail!("--no-autopilot: a depth change is made by the depth autopilot");
    }
    let radius = 0.5 * vehicle.hull.diameter_m;
    for (flag, value) in [("--to", Some(args.to)), ("--from", args.from)] {
        if let Some(v) = value {
            if !(v > radius && v <= 11_000.0) {
                bail!("{flag} {v}: allowed ({radius}, 11000] m (the hull must stay below the surface)");
            }
        }
    }
    if args.duration > MAX_DURATION_S {
        bail!("--duration {}: at most {MAX_DURATION_S} s", args.duration);
    }
    super::maneuver::execute(args, &args.flags)
}
