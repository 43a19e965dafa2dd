//! `dorsal trial`: the input designer (`crate::ident::trial`): prints a maneuver file for a free-running trial
//! that excites the dynamics to identify (the 3-2-1-1 multistep, a PRBS, a zig-zag), for `dorsal run --csv` and
//! then `dorsal identify`.

use anyhow::{anyhow, Result};
use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::Args;

use super::args::{finite, parse_dof, positive, VehicleArgs};
use crate::ident::trial::{TrialError, TrialInput, TrialSpec};
use crate::maneuvers::zigzag::Plane;
use crate::model::motion::{Dof, Model};

/// The inputs as clap's possible values (the core's list).
fn input_parser() -> impl TypedValueParser<Value = TrialInput> {
    let values = TrialInput::ALL.map(|i| PossibleValue::new(i.key()).help(i.description()));
    PossibleValuesParser::new(values).map(|key| TrialInput::from_key(&key).expect("a listed input"))
}

/// Flags of `dorsal trial`.
#[derive(Debug, Clone, Args)]
pub struct TrialArgs {
    /// The input.
    #[arg(long, value_parser = input_parser())]
    pub input: TrialInput,
    /// The amplitude about trim (deg). The default vehicle is so near neutral that only about ±0.05° keeps it
    /// linear: larger trials show the model's nonlinearity in the identified eigenvalues.
    #[arg(long, value_name = "DEG", value_parser = positive)]
    pub amplitude: f64,
    /// The surface: the rudder (horizontal) or the stern planes (vertical, 6-DOF).
    #[arg(long, value_parser = super::identify::plane_parser(), default_value = "horizontal")]
    pub plane: Plane,
    /// The multistep's unit Δt, the PRBS's bit (s, in [0.05, 120]).
    #[arg(long, value_name = "S", default_value_t = 1.0, value_parser = positive)]
    pub step: f64,
    /// When the input starts (s).
    #[arg(long, value_name = "S", default_value_t = 5.0, value_parser = finite, allow_hyphen_values = true)]
    pub start: f64,
    /// The trial's duration (s, at most 3600).
    #[arg(long, value_name = "S", default_value_t = 300.0, value_parser = positive)]
    pub duration: f64,
    /// The record's sample rate (Hz, at most 1000).
    #[arg(long, value_name = "HZ", default_value_t = 20.0, value_parser = positive)]
    pub sample_rate: f64,
    /// Degrees of freedom (default 3 for the horizontal plane, 6 for the vertical).
    #[arg(long, value_name = "3|6", value_parser = parse_dof)]
    pub dof: Option<Dof>,
    /// The PRBS's register length (bits, 5–10: a period of 2ⁿ − 1 bits).
    #[arg(long, value_name = "N", default_value_t = 7)]
    pub bits: u32,
    /// The zig-zag's switching heading change (pitch) ψs (deg, default the amplitude).
    #[arg(long, value_name = "DEG", value_parser = positive)]
    pub switch: Option<f64>,
    /// The vehicle and its dorsal fin.
    #[command(flatten)]
    pub vehicle: VehicleArgs,
}

/// The flag that sets a field of [`TrialSpec`].
fn flag_of(field: &str) -> &'static str {
    match field {
        "amplitude_deg" => "--amplitude",
        "step_s" => "--step",
        "start_s" => "--start",
        "duration_s" => "--duration",
        "sample_rate_hz" => "--sample-rate",
        "prbs_bits" => "--bits",
        "switch_deg" => "--switch",
        _ => "--dof",
    }
}

/// Runs `dorsal trial`: prints the maneuver file.
pub fn run(args: &TrialArgs) -> Result<()> {
    let vehicle = args.vehicle.vehicle()?;
    let model = Model::new(&vehicle)?;
    let defaults = TrialSpec::new(args.input, args.plane, args.amplitude);
    let spec = TrialSpec {
        step_s: args.step,
        start_s: args.start,
        duration_s: args.duration,
        sample_rate_hz: args.sample_rate,
        dof: args.dof.unwrap_or(defaults.dof),
        prbs_bits: args.bits,
        switch_deg: args.switch,
        ..defaults
    };
    let maneuver = spec
        .maneuver(&model, args.vehicle.choice(), vehicle.limits.max_rudder_deg)
        .map_err(|e| match e {
            TrialError::Setting { field, value, reason } => anyhow!("{} {value}: {reason}", flag_of(field)),
            e @ TrialError::Trim(_) => anyhow!("the straight run: {e}"),
        })?;
    super::stdout::write(&maneuver.to_toml_string())
}
