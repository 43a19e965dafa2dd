//! `dorsal depth-change`: a step of the depth autopilot's setpoint, 6-DOF.

use anyhow::{bail, Result};
use clap::Args;

use super::args::{finite, positive};
use super::maneuver::{execute, FlagNames, ManeuverFlags};
use crate::maneuvers::depth_change::DepthChangeSpec;
use crate::maneuvers::StandardManeuver;
use crate::model::motion::Dof;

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

/// The flags of the depth change's parameters.
const NAMES: FlagNames = FlagNames {
    default_dof: Dof::Six,
    duration: "--duration",
    keywords: <DepthChangeSpec as StandardManeuver>::KEYWORDS,
};

/// Runs `dorsal depth-change`.
pub fn run(args: &DepthChangeArgs) -> Result<()> {
    if args.flags.dof == Some(Dof::Three) {
        bail!("--dof 3: a depth change is a 6-DOF maneuver");
    }
    if args.flags.no_autopilot {
        bail!("--no-autopilot: a depth change is made by the depth autopilot");
    }
    let spec = args.spec();
    // The start is `--from`, else `--depth`, else the vehicle file's.
    let settle = |m| {
        let mut m = args.flags.apply(m);
        m.initial.depth_m = spec.from_m;
        m
    };
    execute(&spec, &args.flags, &NAMES, &settle)
}
