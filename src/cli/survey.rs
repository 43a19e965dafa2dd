//! `dorsal survey`: a lawnmower survey followed by waypoint guidance, in still water or a current, with the dorsal
//! fin never or always erected (`--compare`: both).

use anyhow::{bail, Result};
use clap::{Args, ValueEnum};

use super::args::finite;
use super::maneuver::{execute, FlagNames, ManeuverFlags};
use crate::engine::guidance::Law;
use crate::maneuvers::survey::SurveySpec;
use crate::model::motion::Dof;

/// The line-of-sight law of `--guidance`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum GuidanceFlag {
    /// Proportional LOS (no current compensation).
    Los,
    /// Integral LOS.
    Ilos,
    /// Adaptive LOS.
    Alos,
}

/// When the dorsal fin is erected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FinPolicy {
    /// Retracted throughout (as `--no-dorsal`).
    Never,
    /// Erected throughout (the vehicle file's fin, or the one the dorsal flags give).
    Always,
}

/// Flags of `dorsal survey`.
#[derive(Debug, Clone, Args)]
pub struct SurveyArgs {
    /// Number of lanes (2 to 50).
    #[arg(long, value_name = "N", default_value_t = 4)]
    pub lanes: usize,
    /// Distance between neighbouring lanes (m, beyond the acceptance radius of 5 m, at most 1000).
    #[arg(long, value_name = "M", default_value_t = 20.0, value_parser = finite, allow_negative_numbers = true)]
    pub spacing: f64,
    /// Length of each lane (m, beyond 5, at most 5000).
    #[arg(long, value_name = "M", default_value_t = 100.0, value_parser = finite, allow_negative_numbers = true)]
    pub length: f64,
    /// Heading of the first lane (deg, clockwise from north = x); the next lanes lie to its starboard.
    #[arg(long, value_name = "DEG", default_value_t = 0.0, value_parser = finite, allow_negative_numbers = true)]
    pub heading: f64,
    /// The line-of-sight law.
    #[arg(long, value_enum, default_value = "alos")]
    pub guidance: GuidanceFlag,
    /// When the dorsal fin is erected (`--compare` runs both: always, then never).
    #[arg(long, value_enum, default_value = "never")]
    pub fin: FinPolicy,
    #[command(flatten)]
    pub flags: ManeuverFlags,
}

/// The flags of the survey's parameters.
const NAMES: FlagNames = FlagNames {
    default_dof: Dof::Three,
    duration: "--length",
    parameters: &[
        ("lanes", "--lanes"),
        ("spacing_m", "--spacing"),
        ("length_m", "--length"),
        ("heading_deg", "--heading"),
    ],
};

/// Runs `dorsal survey`.
pub fn run(args: &SurveyArgs) -> Result<()> {
    let mut flags = args.flags.clone();
    let v = &flags.vehicle;
    let geometry = v.dorsal_x.is_some() || v.dorsal_area.is_some() || v.dorsal_angle.is_some();
    // `--compare` sets the fin erected against it retracted.
    let fin = if flags.compare { FinPolicy::Always } else { args.fin };
    match fin {
        FinPolicy::Never if geometry => bail!("--fin never: the dorsal flags erect the fin; give --fin always"),
        FinPolicy::Never => flags.vehicle.no_dorsal = true,
        FinPolicy::Always if v.no_dorsal => bail!("--fin always: conflicts with --no-dorsal"),
        FinPolicy::Always if !geometry => {
            // The vehicle file's own fin, erected.
            flags.vehicle.dorsal_x = Some(flags.vehicle.base_vehicle()?.dorsal_fin.x_m);
        }
        FinPolicy::Always => {}
    }
    let spec = SurveySpec {
        lanes: args.lanes,
        spacing_m: args.spacing,
        length_m: args.length,
        heading_deg: args.heading,
        law: match args.guidance {
            GuidanceFlag::Los => Law::Los,
            GuidanceFlag::Ilos => Law::Ilos,
            GuidanceFlag::Alos => Law::Alos,
        },
        dof: flags.dof.unwrap_or(Dof::Three),
        depth_m: flags.depth,
        sample_rate_hz: flags.sample_rate,
    };
    let settle = |m| flags.apply(m);
    execute(&spec, &flags, &NAMES, &settle)
}
