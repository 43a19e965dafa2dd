//! `dorsal pullout`: Bech's pull-out from a starboard turn and from the mirrored port turn.

use anyhow::{bail, Result};
use clap::Args;

use super::args::{finite, positive};
use super::maneuver::{execute, FlagNames, ManeuverFlags};
use crate::maneuvers::pullout::PulloutSpec;
use crate::maneuvers::StandardManeuver;
use crate::model::motion::Dof;

/// Flags of `dorsal pullout`.
#[derive(Debug, Clone, Args)]
pub struct PulloutArgs {
    /// Rudder angle of the turn (deg, within the vehicle's limit, not 0).
    #[arg(long, value_name = "DEG", default_value_t = 10.0, value_parser = finite, allow_negative_numbers = true)]
    pub rudder: f64,
    /// Length of the turn before the rudder returns to 0 (s).
    #[arg(long, value_name = "S", default_value_t = 60.0, value_parser = positive, allow_negative_numbers = true)]
    pub turn_duration: f64,
    /// Time simulated after the release (s, at least 10; turn + after at most 7200).
    #[arg(long, value_name = "S", default_value_t = 60.0, value_parser = positive, allow_negative_numbers = true)]
    pub after: f64,
    #[command(flatten)]
    pub flags: ManeuverFlags,
}

impl PulloutArgs {
    fn spec(&self) -> PulloutSpec {
        PulloutSpec {
            rudder_deg: self.rudder.abs(),
            turn_duration_s: self.turn_duration,
            after_s: self.after,
            dof: self.flags.dof.unwrap_or(Dof::Three),
            sample_rate_hz: self.flags.sample_rate,
        }
    }
}

/// The flags of the pull-out's parameters.
const NAMES: FlagNames = FlagNames {
    default_dof: Dof::Three,
    duration: "--turn-duration + --after",
    keywords: <PulloutSpec as StandardManeuver>::KEYWORDS,
};

/// Runs `dorsal pullout`.
pub fn run(args: &PulloutArgs) -> Result<()> {
    if args.rudder == 0.0 {
        bail!("--rudder 0: a pull-out needs a turn");
    }
    execute(&args.spec(), &args.flags, &NAMES, &|m| args.flags.apply(m))
}
