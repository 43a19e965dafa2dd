//! `dorsal survey`: a lawnmower survey followed by waypoint guidance, in still water or a current, with the dorsal
//! fin never or always erected (`--compare`: both).

use anyhow::{bail, Result};
use clap::{Args, ValueEnum};

use super::args::finite;
use super::maneuver::{execute, FlagNames, ManeuverFlags};
use crate::engine::guidance::Law;
use crate::maneuvers::survey::{FinPolicy, SurveySpec};
use crate::maneuvers::StandardManeuver;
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
pub enum FinFlag {
    /// Retracted throughout (as `--no-dorsal`).
    Never,
    /// Erected throughout (the vehicle file's fin, or the one the dorsal flags give).
    Always,
    /// Erected as each turn starts, folded once on the new lane (|y_e| < 1 m, heading within 10°).
    Turns,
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
    /// When the dorsal fin is erected (`--compare`: `always`, or `turns`, against `never`).
    #[arg(long, value_enum, default_value = "never")]
    pub fin: FinFlag,
    #[command(flatten)]
    pub flags: ManeuverFlags,
}

/// The flags of the survey's parameters.
const NAMES: FlagNames = FlagNames {
    default_dof: Dof::Three,
    duration: "--length",
    keywords: <SurveySpec as StandardManeuver>::KEYWORDS,
};

/// Runs `dorsal survey`.
pub fn run(args: &SurveyArgs) -> Result<()> {
    let mut flags = args.flags.clone();
    let v = &flags.vehicle;
    let geometry = v.dorsal_x.is_some() || v.dorsal_area.is_some() || v.dorsal_angle.is_some();
    // `--compare` sets the fin erected (always, or in the turns) against it retracted.
    let fin = match args.fin {
        FinFlag::Never if flags.compare => FinFlag::Always,
        other => other,
    };
    if fin != FinFlag::Never && v.no_dorsal {
        bail!(
            "--fin {}: conflicts with --no-dorsal",
            if fin == FinFlag::Always { "always" } else { "turns" }
        );
    }
    match fin {
        FinFlag::Never if geometry => bail!("--fin never: the dorsal flags erect the fin; give --fin always"),
        FinFlag::Never => flags.vehicle.no_dorsal = true,
        _ if !geometry => {
            // The vehicle file's own fin, erected.
            flags.vehicle.dorsal_x = Some(flags.vehicle.base_vehicle()?.dorsal_fin.x_m);
        }
        _ => {}
    }
    if fin == FinFlag::Turns {
        // The fin's geometry kept, retracted at the start: the program erects it in the turns.
        flags.vehicle.no_dorsal = true;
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
        fin: if fin == FinFlag::Turns {
            FinPolicy::Turns
        } else if fin == FinFlag::Always {
            FinPolicy::Always
        } else {
            FinPolicy::Never
        },
        dof: flags.dof.unwrap_or(Dof::Three),
        depth_m: flags.depth,
        sample_rate_hz: flags.sample_rate,
    };
    let settle = |m| flags.apply(m);
    execute(&spec, &flags, &NAMES, &settle)
}
