//! `dorsal spiral`: Dieudonné's direct spiral (both branches) and, with `--reverse`, Bech's reverse spiral.

use anyhow::{bail, Result};
use clap::Args;

use super::args::{positive, range_number};
use super::maneuver::{execute, FlagNames, ManeuverFlags};
use crate::maneuvers::spiral::{SpiralSpec, MAX_SPIRAL_ANGLES};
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

/// Parses a spiral's rudder sequence: `START:STOP:STEP` in either direction, or a comma list; at least 2 angles.
pub fn parse_sequence(text: &str) -> Result<Vec<f64>> {
    let flag = "--rudder";
    let number = |s: &str| range_number(flag, text, s);
    let values: Vec<f64> = if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            bail!("{flag} {text}: a range is START:STOP:STEP");
        }
        let (start, stop, step) = (number(parts[0])?, number(parts[1])?, number(parts[2])?);
        if step.is_nan() || step <= 0.0 {
            bail!("{flag} {text}: STEP must be greater than 0");
        }
        let count = ((stop - start).abs() / step + 1e-9).floor();
        if count + 1.0 > MAX_SPIRAL_ANGLES as f64 {
            bail!("{flag} {text}: {} angles, at most {MAX_SPIRAL_ANGLES}", count + 1.0);
        }
        let direction = (stop - start).signum();
        (0..=count as usize)
            .map(|i| ((start + direction * i as f64 * step) * 1e12).round() / 1e12)
            .collect()
    } else {
        text.split(',').map(number).collect::<Result<_>>()?
    };
    if values.len() < 2 {
        bail!("{flag} {text}: a spiral needs at least two rudder angles (the range is empty or a single angle)");
    }
    Ok(values)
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
    parameters: &[("rudder_deg", "--rudder"), ("hold_s", "--hold")],
};

/// Runs `dorsal spiral`.
pub fn run(args: &SpiralArgs) -> Result<()> {
    execute(&args.spec()?, &args.flags, &NAMES, &|m| args.flags.apply(m))
}
