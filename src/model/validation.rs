//! A vehicle file's whole validation, which needs what is derived from it: its field ranges
//! ([`Vehicle::check_ranges`], in the input data's own module), its `[coefficients]` overrides against the
//! coefficients the model derives, its `[uncertainty]` entries against the model's inputs, and (on loading) the
//! physical consistency checks that derive the model. The input data (`vehicle.rs`) imports none of these.

use super::coefficients::{not_overridable_reason, OVERRIDABLE};
use super::vehicle::{preset_toml, DorsalOverride, Range, Vehicle, VehicleError, DEFAULT_PRESET};

impl Vehicle {
    /// Parses and validates a vehicle from TOML text.
    pub fn from_toml_str(text: &str) -> Result<Self, VehicleError> {
        let vehicle: Vehicle = crate::toml_strict::from_str(text).map_err(VehicleError::Parse)?;
        vehicle.validate()?;
        super::consistency::check(&vehicle)?;
        Ok(vehicle)
    }

    /// A preset vehicle by name.
    pub fn preset(name: &str) -> Result<Self, VehicleError> {
        let text = preset_toml(name).ok_or_else(|| VehicleError::UnknownPreset(name.to_string()))?;
        Self::from_toml_str(text)
    }

    /// The default vehicle (the bare REMUS 100 of the thesis, physically consistent signs).
    pub fn default_remus() -> Self {
        Self::preset(DEFAULT_PRESET).expect("the embedded default vehicle file is valid")
    }

    /// Checks every number against its allowed range and every coefficient override and uncertainty entry against
    /// what the model has, naming the first field that fails.
    pub fn validate(&self) -> Result<(), VehicleError> {
        self.check_ranges()?;
        check_entries(self)
    }
}

/// The `[coefficients]` and `[uncertainty]` entries name what the model has.
fn check_entries(vehicle: &Vehicle) -> Result<(), VehicleError> {
    for (key, &value) in &vehicle.coefficients {
        let field = format!("coefficients.{key}");
        if !OVERRIDABLE.contains(&key.as_str()) {
            let reason = not_overridable_reason(key).map_or_else(
                || format!("unknown coefficient; overridable: {}", OVERRIDABLE.join(", ")),
                |why| format!("cannot be overridden: {why}"),
            );
            return Err(VehicleError::BadEntry { field, reason });
        }
        Range::closed(-1e6, 1e6, "(SI)").check(&field, value)?;
    }
    for (key, distribution) in &vehicle.uncertainty {
        let field = format!("uncertainty.{key}");
        if !super::inputs::is_known(vehicle, key) {
            return Err(VehicleError::BadEntry {
                field,
                reason: "unknown input: name a number of the vehicle file by its path (e.g. \
                             drag.hull_crossflow_cd, mass.center_of_gravity_m[2]) or an overridable coefficient \
                             (e.g. coefficients.Yvdot)"
                    .into(),
            });
        }
        distribution.check(&field)?;
    }
    Ok(())
}

impl DorsalOverride {
    /// Applies the override and re-validates, so an out-of-range value is reported by its field name.
    pub fn apply(&self, vehicle: &Vehicle) -> Result<Vehicle, VehicleError> {
        let mut out = vehicle.clone();
        let fin = &mut out.dorsal_fin;
        if let Some(x) = self.x_m {
            fin.x_m = x;
        }
        if let Some(a) = self.area_m2 {
            fin.area_m2 = a;
        }
        if let Some(angle) = self.angle_deg {
            fin.angle_deg = angle;
        }
        if self.x_m.is_some() || self.area_m2.is_some() || self.angle_deg.is_some() {
            fin.deployed = true;
        }
        if self.retract {
            fin.deployed = false;
        }
        out.validate()?;
        super::consistency::check(&out)?;
        Ok(out)
    }
}
