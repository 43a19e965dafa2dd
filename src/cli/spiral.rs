//! `dorsal spiral`: Dieudonné's direct spiral (both branches) and, with `--reverse`, Bech's reverse spiral.

use anyhow::{anyhow, Result};
use clap::Args;

use super::args::positive;
use super::maneuver::{execute, FlagNames, ManeuverFlags};
use crate::maneuvers::spiral::{parse_angles, SpiralSpec};
use crate::maneuvers::StandardManeuver;
use crate::model::motion::Dof;

/// Flags of `dorsal spiral`.
#[derive(Debug, Clone, Args)]
pub struct SpiralArgs {
    /// The first branch's rudder angles, START:STOP:STEP (deg; STEP > 0 walks from START towards STOP) or a list.
    #[arg(
        long,
        value_name = "START:STOP:STEP",
        default_value = "25:-25:2.5",
        allow_hyphen_values = true
    )]
    pub rudder: String,
    /// How long each angle is held (s; the direct spiral holds 2 × angles − 1 of them, down and back up, at most
    /// 7200 s in all).
    #[arg(long, value_name = "S", default_value_t = 60.0, value_parser = positive, allow_negative_numbers = true)]
    pub hold: f64,
    /// Also run Bech's reverse spiral over the yaw rates the direct spiral reached.
    #[arg(long)]
    pub reverse: bool,
    #[command(flatten)]
    pub flags: ManeuverFlags,
}

/// Parses `--rudder` ([`parse_angles`]), naming the flag and its value in an error.
pub fn parse_sequence(text: &str) -> Result<Vec<f64>> {
    parse_angles(text).map_err(|reason| anyhow!("--rudder {text}: {reason}"))
}

impl SpiralArgs {
    fn spec(&self) -> Result<SpiralSpec> {
        Ok(SpiralSpec {
            rudder_deg: parse_sequence(&self.rudder)?,
            hold_s: self.hold,
            reverse: self.reverse,
            dof: self.flags.dof.unwrap_or(Dof::Three),
            sample_rate_hz: self.flags.sample_rate,
        })
    }
}

/// The flags of the spiral's parameters.
const NAMES: FlagNames = FlagNames {
    default_dof: Dof::Three,
    duration: "--hold × the held angles",
    keywords: <SpiralSpec as StandardManeuver>::KEYWORDS,
};

/// Runs `dorsal spiral`.
pub fn run(args: &SpiralArgs) -> Result<()> {
    execute(&args.spec()?, &args.flags, &NAMES, &|m| args.flags.apply(m))
}
