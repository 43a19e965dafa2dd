//! `dorsal zigzag`: the zig-zag Z δ/ψs, horizontal (3-DOF by default) or vertical (6-DOF).

use anyhow::{bail, Result};
use clap::{Args, ValueEnum};

use super::args::{finite, positive};
use super::maneuver::{execute, FlagNames, ManeuverFlags};
use crate::maneuvers::zigzag::{Plane, ZigzagSpec};
use crate::maneuvers::StandardManeuver;
use crate::model::motion::Dof;

/// The plane of a zig-zag, as a flag value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PlaneArg {
    /// Rudder, switching on the heading change.
    Horizontal,
    /// Stern planes, switching on the pitch (6-DOF).
    Vertical,
}

/// Flags of `dorsal zigzag`.
#[derive(Debug, Clone, Args)]
pub struct ZigzagArgs {
    /// Rudder (or stern-plane) angle δ (deg, within the vehicle's limit, not 0); its sign picks the first side.
    #[arg(long, value_name = "DEG", default_value_t = 10.0, value_parser = finite, allow_negative_numbers = true)]
    pub rudder: f64,
    /// Switching heading change (or pitch) ψs (deg, in (0, 180); in (0, 60] for the vertical plane).
    #[arg(long, value_name = "DEG", default_value_t = 10.0, value_parser = finite, allow_negative_numbers = true)]
    pub switch: f64,
    /// Plane of the zig-zag.
    #[arg(long, value_enum, default_value = "horizontal")]
    pub plane: PlaneArg,
    /// Number of switches (1 to 100).
    #[arg(long, value_name = "N", default_value_t = 4, allow_negative_numbers = true)]
    pub switches: usize,
    /// Run this long (s, at most 7200) instead of stopping at the check of yaw after the last switch.
    #[arg(long, value_name = "S", value_parser = positive, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    #[command(flatten)]
    pub flags: ManeuverFlags,
}

impl ZigzagArgs {
    fn spec(&self) -> ZigzagSpec {
        let plane = match self.plane {
            PlaneArg::Horizontal => Plane::Horizontal,
            PlaneArg::Vertical => Plane::Vertical,
        };
        ZigzagSpec {
            rudder_deg: self.rudder,
            switch_deg: self.switch,
            plane,
            switches: self.switches,
            dof: self
                .flags
                .dof
                .unwrap_or(if plane == Plane::Vertical { Dof::Six } else { Dof::Three }),
            duration_s: self.duration,
            sample_rate_hz: self.flags.sample_rate,
        }
    }
}

/// Runs `dorsal zigzag`.
pub fn run(args: &ZigzagArgs) -> Result<()> {
    if args.plane == PlaneArg::Vertical && args.flags.dof == Some(Dof::Three) {
        bail!("--plane vertical needs --dof 6");
    }
    let spec = args.spec();
    let names = FlagNames {
        default_dof: spec.dof,
        duration: "--duration",
        keywords: <ZigzagSpec as StandardManeuver>::KEYWORDS,
    };
    execute(&spec, &args.flags, &names, &|m| args.flags.apply(m))
}
