//! Command-line arguments shared by the subcommands: the vehicle and the dorsal-fin flags.

use anyhow::Result;
use clap::Args;

use crate::model::validation::OverrideError;
use crate::model::vehicle::{DorsalOverride, PlanformChange, Vehicle, VentralOverride, DEFAULT_PRESET};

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

/// Parses a finite number at least 0.
pub fn nonnegative(text: &str) -> Result<f64, String> {
    let value = finite(text)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(format!("`{text}` must be 0 or more"))
    }
}

/// The fins' planforms and the ventral (anal) fin (`docs/fins.md`).
#[derive(Debug, Clone, Default, Args)]
pub struct FinShapeArgs {
    /// Dorsal-fin span from the hull to the tip (m, in (0, 1]; the thesis's 0.0943): with --dorsal-area it sets the
    /// chords, alone it keeps them (the area grows); deploys the fin.
    #[arg(long, value_name = "M", value_parser = positive, allow_hyphen_values = true)]
    pub dorsal_span: Option<f64>,
    /// Dorsal-fin root chord on the hull (m; with --dorsal-area the tip chord follows, else the tip keeps its
    /// chord); deploys the fin.
    #[arg(long, value_name = "M", value_parser = positive, allow_hyphen_values = true)]
    pub dorsal_root_chord: Option<f64>,
    /// Dorsal-fin tip chord (m, from 0, a pointed tip, up to the root chord); deploys the fin.
    #[arg(long, value_name = "M", value_parser = nonnegative, allow_hyphen_values = true)]
    pub dorsal_tip_chord: Option<f64>,
    /// Dorsal-fin quarter-chord sweep (deg, in (−90, 90), the tip aft when positive); deploys the fin.
    #[arg(long, value_name = "DEG", value_parser = finite, allow_hyphen_values = true)]
    pub dorsal_sweep: Option<f64>,
    /// Ventral (anal) fin station x (m, as --dorsal-x; a vehicle without one gets a copy of its dorsal fin below
    /// the hull, erected).
    #[arg(long, value_name = "M", value_parser = finite, allow_hyphen_values = true)]
    pub ventral_x: Option<f64>,
    /// Ventral-fin planform area (m², as --dorsal-area).
    #[arg(long, value_name = "M2", value_parser = positive, allow_hyphen_values = true)]
    pub ventral_area: Option<f64>,
    /// Ventral-fin angle (deg, positive as a positive rudder; a linked fin takes the dorsal's).
    #[arg(long, value_name = "DEG", value_parser = finite, allow_hyphen_values = true)]
    pub ventral_angle: Option<f64>,
    /// Ventral-fin span from the hull down to the tip (m, as --dorsal-span).
    #[arg(long, value_name = "M", value_parser = positive, allow_hyphen_values = true)]
    pub ventral_span: Option<f64>,
    /// Ventral-fin root chord (m, as --dorsal-root-chord).
    #[arg(long, value_name = "M", value_parser = positive, allow_hyphen_values = true)]
    pub ventral_root_chord: Option<f64>,
    /// Ventral-fin tip chord (m, as --dorsal-tip-chord).
    #[arg(long, value_name = "M", value_parser = nonnegative, allow_hyphen_values = true)]
    pub ventral_tip_chord: Option<f64>,
    /// Ventral-fin quarter-chord sweep (deg, as --dorsal-sweep).
    #[arg(long, value_name = "DEG", value_parser = finite, allow_hyphen_values = true)]
    pub ventral_sweep: Option<f64>,
    /// The ventral fin's angle and erection follow the dorsal fin's (the tuna's pair; a vehicle without one gets a
    /// copy of its dorsal fin below the hull).
    #[arg(long, conflicts_with = "ventral_angle")]
    pub ventral_linked: bool,
    /// No ventral fin.
    #[arg(long, conflicts_with_all = [
        "ventral_x", "ventral_area", "ventral_angle", "ventral_span", "ventral_root_chord", "ventral_tip_chord",
        "ventral_sweep", "ventral_linked",
    ])]
    pub no_ventral: bool,
}

impl FinShapeArgs {
    /// The dorsal fin's planform changes.
    pub fn dorsal_planform(&self) -> PlanformChange {
        PlanformChange {
            span_m: self.dorsal_span,
            root_chord_m: self.dorsal_root_chord,
            tip_chord_m: self.dorsal_tip_chord,
            sweep_deg: self.dorsal_sweep,
        }
    }

    /// The ventral fin's changes.
    pub fn ventral(&self) -> VentralOverride {
        VentralOverride {
            x_m: self.ventral_x,
            area_m2: self.ventral_area,
            angle_deg: self.ventral_angle,
            planform: PlanformChange {
                span_m: self.ventral_span,
                root_chord_m: self.ventral_root_chord,
                tip_chord_m: self.ventral_tip_chord,
                sweep_deg: self.ventral_sweep,
            },
            linked: self.ventral_linked,
            remove: self.no_ventral,
        }
    }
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
    #[arg(long, value_name = "M", value_parser = finite, allow_hyphen_values = true)]
    pub dorsal_x: Option<f64>,
    /// Dorsal-fin planform area (m², in (0, 1]; its chord area/span must fit on the hull); deploys the fin.
    #[arg(long, value_name = "M2", value_parser = positive)]
    pub dorsal_area: Option<f64>,
    /// Dorsal-fin angle (deg, positive as a positive rudder; within the vehicle's limit, ±45° for the presets);
    /// deploys the fin.
    #[arg(long, value_name = "DEG", value_parser = finite, allow_hyphen_values = true)]
    pub dorsal_angle: Option<f64>,
    /// Retract the dorsal fin.
    #[arg(long, conflicts_with_all = [
        "dorsal_x", "dorsal_area", "dorsal_angle", "dorsal_span", "dorsal_root_chord", "dorsal_tip_chord",
        "dorsal_sweep",
    ])]
    pub no_dorsal: bool,
    /// The fins' planforms and the ventral fin.
    #[command(flatten)]
    pub fins: FinShapeArgs,
}

impl VehicleArgs {
    /// The dorsal-fin override these flags ask for.
    pub fn dorsal_override(&self) -> DorsalOverride {
        DorsalOverride {
            x_m: self.dorsal_x,
            area_m2: self.dorsal_area,
            angle_deg: self.dorsal_angle,
            retract: self.no_dorsal,
            planform: self.fins.dorsal_planform(),
            ventral: self.fins.ventral(),
        }
    }

    /// The vehicle choice of a maneuver file these flags make: a preset by its name, a file by its absolute path
    /// (so that the file runs from any folder), and the dorsal flags.
    pub fn choice(&self) -> crate::engine::program::VehicleChoice {
        let preset = if crate::model::vehicle::PRESET_NAMES.contains(&self.vehicle.as_str()) {
            self.vehicle.clone()
        } else {
            std::path::Path::new(&self.vehicle)
                .canonicalize()
                .map_or_else(|_| self.vehicle.clone(), |p| p.to_string_lossy().into_owned())
        };
        crate::engine::program::VehicleChoice {
            preset,
            dorsal_x_m: self.dorsal_x,
            dorsal_area_m2: self.dorsal_area,
            dorsal_angle_deg: self.dorsal_angle,
            dorsal_deployed: self.no_dorsal.then_some(false),
            dorsal_planform: self.fins.dorsal_planform(),
            ventral: self.fins.ventral(),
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

/// The flag of keyword `keyword` (`turn_duration` is `--turn-duration`, `from_` is `--from`).
pub fn flag_of_keyword(keyword: &str) -> String {
    format!("--{}", keyword.trim_end_matches('_').replace('_', "-"))
}

/// Applies dorsal-fin flags, reporting a range error under the flag's name.
pub fn apply_dorsal(dorsal: &DorsalOverride, base: &Vehicle) -> Result<Vehicle> {
    dorsal.apply_given(base).map_err(|e| match e {
        OverrideError::Vehicle(e) => anyhow::Error::new(e),
        e => anyhow::anyhow!(e.message(flag_of_keyword)),
    })
}

pub use crate::input::load_vehicle;

/// Checks a rudder angle against the vehicle's limit ([`crate::maneuvers::turn::check_rudder`]), naming the flag.
pub fn check_rudder(flag: &str, rudder_deg: f64, vehicle: &Vehicle) -> Result<()> {
    crate::maneuvers::turn::check_rudder("rudder_deg", rudder_deg, vehicle)
        .map_err(|e| anyhow::anyhow!("{flag} {}: {}", e.value, e.reason))
}

/// Parses `--current SPEED@DIR` (the library's reading of the text).
pub use crate::maneuvers::keywords::parse_current;

/// Parses `--waves KEY=VALUE,…` ([`crate::waves::SeaState::parse`]).
pub fn parse_waves(text: &str) -> std::result::Result<crate::waves::SeaState, String> {
    crate::waves::SeaState::parse(text)
}

/// Parses `--dof`.
pub fn parse_dof(text: &str) -> std::result::Result<crate::model::motion::Dof, String> {
    match text {
        "3" => Ok(crate::model::motion::Dof::Three),
        "6" => Ok(crate::model::motion::Dof::Six),
        _ => Err(format!("`{text}`: expected 3 or 6")),
    }
}
