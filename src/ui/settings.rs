//! The viewer's whole UI state as one serde struct, and what it means for the model: sliders → vehicle and
//! controls → prediction. Pure logic, tested without a window.

use serde::{Deserialize, Serialize};

use crate::maneuver::prediction::{predict, Prediction, PredictionError};
use crate::model::conventions::rad_from_deg;
use crate::model::forces::{Controls, Family};
use crate::model::motion::Dof;
use crate::model::vehicle::{Vehicle, VehicleError};
use crate::style::FORCE_ARROW_N_PER_M;

/// Everything the panel controls. `#[serde(default)]` so that saved state survives new fields.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ViewerSettings {
    /// Rudder angle (deg).
    pub rudder_deg: f64,
    /// Dorsal fin erected.
    pub dorsal_deployed: bool,
    /// Dorsal-fin angle (deg).
    pub dorsal_angle_deg: f64,
    /// Dorsal-fin centre x (m, forward of the CG).
    pub dorsal_x_m: f64,
    /// Dorsal-fin area (m²).
    pub dorsal_area_m2: f64,
    /// Cruise speed whose drag the thrust balances (m/s).
    pub cruise_speed_m_s: f64,
    /// Simulated seconds per real second.
    pub time_scale: f64,
    /// Paused.
    pub paused: bool,
    /// 6-DOF (true) or the 3-DOF reduction.
    pub six_dof: bool,
    /// Visible force families, in the order of [`Family::ALL`].
    pub visible_forces: [bool; 10],
    /// Arrow scale (N per m).
    pub newtons_per_m: f64,
    /// Camera follows the vehicle.
    pub follow_camera: bool,
}

impl Default for ViewerSettings {
    fn default() -> Self {
        Self::from_vehicle(&Vehicle::default_remus(), 0.0)
    }
}

impl ViewerSettings {
    /// The settings that reproduce a vehicle file, with a rudder angle.
    pub fn from_vehicle(vehicle: &Vehicle, rudder_deg: f64) -> Self {
        let d = &vehicle.dorsal_fin;
        let mut visible_forces = [true; 10];
        // Hydrostatics and axial drag clutter the horizontal picture; on demand.
        for (i, f) in Family::ALL.iter().enumerate() {
            if matches!(f, Family::Hydrostatics | Family::AxialDrag) {
                visible_forces[i] = false;
            }
        }
        Self {
            rudder_deg,
            dorsal_deployed: d.deployed,
            dorsal_angle_deg: d.angle_deg,
            dorsal_x_m: d.x_m,
            dorsal_area_m2: d.area_m2,
            cruise_speed_m_s: vehicle.propulsion.cruise_speed_m_s,
            time_scale: 1.0,
            paused: false,
            six_dof: false,
            visible_forces,
            newtons_per_m: FORCE_ARROW_N_PER_M,
            follow_camera: true,
        }
    }

    /// The vehicle these settings describe, from a base vehicle file (validated: a bad value names its field).
    pub fn vehicle(&self, base: &Vehicle) -> Result<Vehicle, VehicleError> {
        let mut v = base.clone();
        v.dorsal_fin.deployed = self.dorsal_deployed;
        v.dorsal_fin.angle_deg = self.dorsal_angle_deg;
        v.dorsal_fin.x_m = self.dorsal_x_m;
        v.dorsal_fin.area_m2 = self.dorsal_area_m2;
        v.propulsion.cruise_speed_m_s = self.cruise_speed_m_s;
        v.validate()?;
        Ok(v)
    }

    /// The control angles.
    pub fn controls(&self) -> Controls {
        Controls {
            rudder_rad: rad_from_deg(self.rudder_deg),
            stern_plane_rad: 0.0,
            dorsal_rad: if self.dorsal_deployed {
                rad_from_deg(self.dorsal_angle_deg)
            } else {
                0.0
            },
        }
    }

    /// Degrees of freedom.
    pub fn dof(&self) -> Dof {
        if self.six_dof {
            Dof::Six
        } else {
            Dof::Three
        }
    }

    /// The steady turn these settings lead to, with the fin and without.
    pub fn predict(&self, base: &Vehicle) -> Result<Prediction, PredictionError> {
        predict(&self.vehicle(base)?, self.rudder_deg, self.dof())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::motion::Model;

    #[test]
    fn sliders_change_the_model_and_the_prediction() {
        let base = Vehicle::default_remus();
        let mut settings = ViewerSettings::from_vehicle(&base, 10.0);
        assert_eq!(
            settings.vehicle(&base).unwrap(),
            base,
            "untouched settings are the vehicle file"
        );
        let bare = settings.predict(&base).unwrap();
        assert_eq!(bare.with_fin, bare.without_fin);

        settings.dorsal_deployed = true;
        settings.dorsal_x_m = 0.3;
        settings.dorsal_angle_deg = -10.0;
        let finned = Model::new(&settings.vehicle(&base).unwrap());
        assert!(finned.coefficients.dorsal.is_some());
        assert!(finned.coefficients.added_mass.y_vdot < Model::new(&base).coefficients.added_mass.y_vdot);
        let p = settings.predict(&base).unwrap();
        assert_eq!(p.without_fin, bare.without_fin);
        let gain = p.change_pct(|m| Some(m.yaw_rate_deg_s)).unwrap();
        assert!(gain > 2.0, "a counter-rotated forward fin speeds the turn: {gain} %");
        assert!((settings.controls().dorsal_rad + 10f64.to_radians()).abs() < 1e-12);

        settings.rudder_deg = 5.0;
        let p5 = settings.predict(&base).unwrap();
        assert!(p5.without_fin.yaw_rate_deg_s < bare.without_fin.yaw_rate_deg_s);
    }

    #[test]
    fn out_of_range_slider_values_are_refused_by_name() {
        let base = Vehicle::default_remus();
        let settings = ViewerSettings {
            dorsal_x_m: 5.0,
            dorsal_deployed: true,
            ..ViewerSettings::from_vehicle(&base, 0.0)
        };
        let err = settings.vehicle(&base).unwrap_err().to_string();
        assert!(err.contains("dorsal_fin.x_m"), "{err}");
    }

    #[test]
    fn settings_survive_a_serde_round_trip_with_missing_fields() {
        let s: ViewerSettings = serde_json::from_str(r#"{"rudder_deg": 7.5}"#).unwrap();
        assert_eq!(s.rudder_deg, 7.5);
        assert_eq!(s.newtons_per_m, FORCE_ARROW_N_PER_M);
    }
}
