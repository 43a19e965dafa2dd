//! `dorsal turn`: one constant-rudder turning circle, its metrics and its steady force balance.

use anyhow::Result;
use clap::Args;

use super::args::{finite, positive};
use super::maneuver::{execute, FlagNames, ManeuverFlags};
use crate::engine::program::VehicleChoice;
use crate::maneuvers::turn::{summary, TurnSpec};
use crate::maneuvers::StandardManeuver;
use crate::model::motion::Dof;
use crate::model::vehicle::Vehicle;
use crate::simulator::Simulator;

/// Flags of `dorsal turn`.
#[derive(Debug, Clone, Args)]
pub struct TurnArgs {
    /// Rudder angle after the step at t = 0 (deg; positive turns to starboard).
    #[arg(long, value_name = "DEG", value_parser = finite, allow_negative_numbers = true)]
    pub rudder: f64,
    /// Simulated time (s, at most 7200).
    #[arg(long, value_name = "S", default_value_t = 65.0, value_parser = positive, allow_negative_numbers = true)]
    pub duration: f64,
    #[command(flatten)]
    pub flags: ManeuverFlags,
}

impl TurnArgs {
    fn spec(&self) -> TurnSpec {
        TurnSpec {
            rudder_deg: self.rudder,
            dof: self.flags.dof.unwrap_or(Dof::Three),
            duration_s: self.duration,
            sample_interval_s: 1.0 / self.flags.sample_rate,
            ..Default::default()
        }
    }
}

/// The flags of the turn's parameters.
const NAMES: FlagNames = FlagNames {
    default_dof: Dof::Three,
    duration: "--duration",
    keywords: <TurnSpec as StandardManeuver>::KEYWORDS,
};

/// Runs `dorsal turn`.
pub fn run(args: &TurnArgs) -> Result<()> {
    execute(&args.spec(), &args.flags, &NAMES, &|m| args.flags.apply(m))
}

/// The main job without a window: a 10° turning circle of the default vehicle, summarised.
pub fn run_default() -> Result<()> {
    let simulator = Simulator::new(Vehicle::default_remus())?;
    let spec = TurnSpec::default();
    let run = simulator.run(&spec.maneuver(VehicleChoice::default()))?;
    crate::out!("{}", summary(simulator.vehicle(), &run, spec.rudder_deg));
    crate::outln!(
        "\n(no display or no viewer in this build: `dorsal --help` lists the maneuvers, coeffs, sweep, report and screenshot)"
    );
    Ok(())
}
