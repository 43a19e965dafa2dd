//! Command-line arguments shared by the subcommands: the vehicle and the dorsal-fin flags.

use anyhow::{bail, Result};
use clap::Args;

use crate::model::vehicle::{exact_number, short_number, DorsalOverride, Vehicle, VehicleError, DEFAULT_PRESET};

/// Parses a finite number (NaN and infinities are rejected with the flag's name by clap).
pub fn finite(text: &str) -> Result<f64, String> {
    let value: f64 = text.trim().parse().map_err(|_| format!("`{text}` is not a number"))?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(format!("`{text}` is not a finite number"))
    }
}

/// Parses a positive finite number.
pub fn positive(text: &str) -> Result<f64, String> {
    let value = finite(text)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(format!("`{text}` must be greater than 0"))
    }
}

/// One number of a range or list flag (`--rudder 25:-25:2.5`), naming the flag and its whole value when the part
/// is not a finite number.
pub fn range_number(flag: &str, text: &str, part: &str) -> Result<f64> {
    let v: f64 = part
        .trim()
        .parse()
        .map_err(|_| anyhow::anyhow!("{flag} {text}: `{part}` is not a number"))?;
    if !v.is_finite() {
        bail!("{flag} {text}: `{part}` is not a finite number");
    }
    Ok(v)
}

/// The vehicle and its dorsal fin.
#[derive(Debug, Clone, Args)]
pub struct VehicleArgs {
    /// Vehicle file (TOML) or preset name: remus100-trakht2019 (default), remus100-trakht2019-published,
    /// remus100-prestero2001, remus100-prestero2001-table.
    #[arg(long, value_name = "FILE|PRESET", default_value = DEFAULT_PRESET)]
    pub vehicle: String,
    /// x of the dorsal fin's centre in the body frame (m, positive forward of the CG; the fin's chord must lie
    /// between the hull's stations, about −0.69 … +0.58 m for the default vehicle); deploys the fin.
    #[arg(long, value_name = "M", value_parser = finite, allow_negative_numbers = true)]
    pub dorsal_x: Option<f64>,
    /// Dorsal-fin planform area (m², in (0, 1]; its chord area/span must fit on the hull); deploys the fin.
    #[arg(long, value_name = "M2", value_parser = positive)]
    pub dorsal_area: Option<f64>,
    /// Dorsal-fin angle (deg, positive as a positive rudder; within the vehicle's limit, ±45° for the presets);
    /// deploys the fin.
    #[arg(long, value_name = "DEG", value_parser = finite, allow_negative_numbers = true)]
    pub dorsal_angle: Option<f64>,
    /// Retract the dorsal fin.
    #[arg(long, conflicts_with_all = ["dorsal_x", "dorsal_area", "dorsal_angle"])]
    pub no_dorsal: bool,
}

impl VehicleArgs {
    /// The dorsal-fin override these flags ask for.
    pub fn dorsal_override(&self) -> DorsalOverride {
        DorsalOverride {
            x_m: self.dorsal_x,
            area_m2: self.dorsal_area,
            angle_deg: self.dorsal_angle,
            retract: self.no_dorsal,
        }
    }

    /// Loads the base vehicle (preset or file), without the dorsal flags.
    pub fn base_vehicle(&self) -> Result<Vehicle> {
        Ok(load_vehicle("--vehicle", &self.vehicle)?)
    }

    /// Loads the vehicle and applies the dorsal flags, naming the flag whose value is out of range.
    pub fn vehicle(&self) -> Result<Vehicle> {
        let base = self.base_vehicle()?;
        apply_dorsal(&self.dorsal_override(), &base)
    }
}

/// Applies dorsal-fin flags, reporting a range error under the flag's name.
pub fn apply_dorsal(dorsal: &DorsalOverride, base: &Vehicle) -> Result<Vehicle> {
    dorsal.apply(base).map_err(|e| match &e {
        // A chord longer than the hull: the area given on the command line is to blame.
        VehicleError::Inconsistent { fields, reason }
            if fields.starts_with("dorsal_fin.area_m2") && dorsal.area_m2.is_some() =>
        {
            anyhow::anyhow!(
                "--dorsal-area {}: {reason}",
                short_number(dorsal.area_m2.unwrap_or_default())
            )
        }
        // The fin's x is checked against its chord (area/span): a larger area than the hull can carry makes the
        // x range empty, and the flag to blame is the area's when x was not given.
        VehicleError::OutOfRange { field, .. }
            if field == "dorsal_fin.x_m" && (dorsal.x_m.is_none() || chord_exceeds_hull(dorsal, base)) =>
        {
            let area = dorsal.area_m2.unwrap_or(base.dorsal_fin.area_m2);
            let chord = area / base.dorsal_fin.span_m;
            let flag = if dorsal.area_m2.is_some() {
                "--dorsal-area"
            } else {
                "the vehicle file's dorsal_fin.area_m2"
            };
            anyhow::anyhow!(
                "{flag} {area}: the fin's chord (area / span = {chord:.4} m) does not fit on the hull at x = {} m",
                dorsal.x_m.unwrap_or(base.dorsal_fin.x_m)
            )
        }
        // Both x and area given: the range of x depends on the area's chord, so both are named.
        VehicleError::OutOfRange { field, value, allowed }
            if field == "dorsal_fin.x_m" && dorsal.x_m.is_some() && dorsal.area_m2.is_some() =>
        {
            anyhow::anyhow!(
                "--dorsal-x {} with --dorsal-area {}: out of range, allowed x {allowed} for this area",
                exact_number(*value),
                exact_number(dorsal.area_m2.unwrap_or_default())
            )
        }
        VehicleError::OutOfRange { field, value, allowed } => {
            let flag = match field.as_str() {
                "dorsal_fin.x_m" => "--dorsal-x",
                "dorsal_fin.area_m2" => "--dorsal-area",
                "dorsal_fin.angle_deg" => "--dorsal-angle",
                _ => return anyhow::Error::new(e.clone()),
            };
            anyhow::anyhow!("{flag} {}: out of range, allowed {allowed}", exact_number(*value))
        }
        _ => anyhow::Error::new(e.clone()),
    })
}

/// Whether the fin's chord (area / span) is longer than the stretch of hull the strip integrals cover.
fn chord_exceeds_hull(dorsal: &DorsalOverride, base: &Vehicle) -> bool {
    let area = dorsal.area_m2.unwrap_or(base.dorsal_fin.area_m2);
    area / base.dorsal_fin.span_m >= base.stations.nose_tip_x_m - base.stations.tail_end_x_m
}

pub use crate::input::load_vehicle;

/// Checks a rudder angle against the vehicle's limit ([`crate::maneuvers::turn::check_rudder`]), naming the flag.
pub fn check_rudder(flag: &str, rudder_deg: f64, vehicle: &Vehicle) -> Result<()> {
    crate::maneuvers::turn::check_rudder("rudder_deg", rudder_deg, vehicle)
        .map_err(|e| anyhow::anyhow!("{flag} {}: {}", e.value, e.reason))
}

/// Parses `--current SPEED@DIR`: a uniform current of SPEED m/s flowing toward DIR degrees clockwise from north
/// (x), checked against its bounds.
pub fn parse_current(text: &str) -> std::result::Result<crate::engine::current::Current, String> {
    let (speed, direction) = text.split_once('@').ok_or_else(|| {
        format!("`{text}`: expected SPEED@DIR (m/s @ degrees toward, clockwise from north), e.g. 0.3@90")
    })?;
    let number = |s: &str, what: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|_| format!("`{text}`: the {what} `{s}` is not a number"))
    };
    let current = crate::engine::current::Current::uniform(number(speed, "speed")?, number(direction, "direction")?);
    current.validate().map_err(|e| format!("`{text}`: {}", e.reason))?;
    Ok(current)
}

/// Parses `--dof`.
pub fn parse_dof(text: &str) -> std::result::Result<crate::model::motion::Dof, String> {
    match text {
        "3" => Ok(crate::model::motion::Dof::Three),
        "6" => Ok(crate::model::motion::Dof::Six),
        _ => Err(format!("`{text}`: expected 3 or 6")),
    }
}
