//! The viewer's whole UI state as one serde struct, and what it means for the lab: sliders → vehicle, ghost and
//! commands; the steady-turn prediction. Pure logic, tested without a window.

use serde::{Deserialize, Serialize};

use dorsal_core::model::forces::Family;
use dorsal_core::model::vehicle::{Vehicle, VehicleError};
use dorsal_core::tank::TankTest;
use dorsal_lab::lab::choice::ManeuverChoice;
use dorsal_lab::lab::prediction::{predict, Prediction, PredictionError};
use dorsal_lab::lab::session::GhostSpec;
use dorsal_outputs::style::FORCE_ARROW_N_PER_M;

/// The tank window's first test: pure sway.
fn default_tank_test() -> TankTest {
    TankTest::PureSway
}

/// What the ghost vehicle is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GhostSetting {
    /// No ghost.
    Off,
    /// The same vehicle without its dorsal fin.
    WithoutFin,
    /// The same vehicle with a second fin configuration (`ghost_fin_*`).
    OtherFin,
}

/// Everything the panel controls. `#[serde(default)]` so that saved state survives new fields.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ViewerSettings {
    /// The picked maneuver and its parameters.
    pub choice: ManeuverChoice,
    /// Rudder angle commanded in a free run (deg).
    pub rudder_deg: f64,
    /// 6-DOF heading setpoint of a free run (deg).
    pub heading_setpoint_deg: f64,
    /// 6-DOF depth setpoint of a free run (m).
    pub depth_setpoint_m: f64,
    /// Dorsal fin erected (a command: it rises or folds over the deploy time).
    pub dorsal_deployed: bool,
    /// Dorsal-fin angle (deg; a command).
    pub dorsal_angle_deg: f64,
    /// Dorsal-fin centre x (m, forward of the CG; the vehicle's geometry).
    pub dorsal_x_m: f64,
    /// Dorsal-fin area (m²; the vehicle's geometry).
    pub dorsal_area_m2: f64,
    /// Dorsal-fin span (m; the vehicle's geometry, `docs/fins.md`).
    #[serde(default = "default_span_m")]
    pub dorsal_span_m: f64,
    /// Dorsal-fin taper, tip chord / root chord (the vehicle's geometry).
    #[serde(default = "default_taper")]
    pub dorsal_taper: f64,
    /// Dorsal-fin quarter-chord sweep (deg; the vehicle's geometry).
    #[serde(default)]
    pub dorsal_sweep_deg: f64,
    /// A ventral (anal) fin below the hull, a linked copy of the dorsal fin (the tuna's pair).
    #[serde(default)]
    pub ventral_pair: bool,
    /// Cruise speed whose drag the thrust balances (m/s).
    pub cruise_speed_m_s: f64,
    /// The ghost.
    pub ghost: GhostSetting,
    /// The ghost's fin centre x (m), area (m²) and angle (deg) for [`GhostSetting::OtherFin`].
    pub ghost_fin: [f64; 3],
    /// Simulated seconds per real second.
    pub time_scale: f64,
    /// Paused.
    pub paused: bool,
    /// Visible force families, in the order of [`Family::ALL`].
    pub visible_forces: [bool; Family::COUNT],
    /// Arrow scale (N per m).
    pub newtons_per_m: f64,
    /// Camera follows the vehicle.
    pub follow_camera: bool,
    /// Show the free-body diagram.
    pub show_free_body: bool,
    /// Write the numbers beside the free-body diagram's arrows (off: a quiz).
    pub free_body_numbers: bool,
    /// Show the stability panel.
    pub show_stability: bool,
    /// Show the towing tank's window.
    #[serde(default)]
    pub show_tank: bool,
    /// The PMM test the tank's window plays.
    #[serde(default = "default_tank_test")]
    pub tank_test: TankTest,
    /// Show the list of keyboard shortcuts.
    pub show_help: bool,
    /// Show the fin designer's window (the Pareto front of turning against drag).
    #[serde(default)]
    pub show_design: bool,
    /// Show the fin editor's window (the hull's side view with the fin's handles).
    #[serde(default)]
    pub show_fin_editor: bool,
    /// The sea the picker's maneuvers run in (a regular wave; height 0: calm).
    #[serde(default)]
    pub sea: SeaSetting,
}

/// A regular wave for the picker's maneuvers (docs/waves.md): height 0 is a calm sea.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SeaSetting {
    /// Wave height, crest to trough (m; 0: calm).
    pub height_m: f64,
    /// Period (s).
    pub period_s: f64,
    /// The direction the waves travel toward (deg, clockwise from north; 180: from ahead of a vehicle heading
    /// north).
    pub direction_deg: f64,
}

impl Default for SeaSetting {
    fn default() -> Self {
        Self {
            height_m: 0.0,
            period_s: 8.0,
            direction_deg: 180.0,
        }
    }
}

impl SeaSetting {
    /// The sea state of a maneuver: none when calm.
    pub fn state(&self) -> Option<dorsal_core::waves::SeaState> {
        (self.height_m > 0.0).then_some(dorsal_core::waves::SeaState {
            height_m: Some(self.height_m),
            period_s: Some(self.period_s),
            direction_deg: self.direction_deg,
            spectrum: None,
            hs_m: None,
            tp_s: None,
            gamma: None,
            spreading: None,
            seed: None,
            components: None,
        })
    }
}

/// Serde's default of a saved setting without the fin's span: the thesis's.
fn default_span_m() -> f64 {
    Vehicle::default_remus().dorsal_fin.span_m
}

/// Serde's default of a saved setting without the fin's taper: a rectangle.
fn default_taper() -> f64 {
    1.0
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
        let mut visible_forces = [true; Family::COUNT];
        // Hydrostatics and axial drag clutter the horizontal picture; on demand.
        for (i, f) in Family::ALL.iter().enumerate() {
            if matches!(f, Family::Hydrostatics | Family::AxialDrag) {
                visible_forces[i] = false;
            }
        }
        Self {
            choice: ManeuverChoice::default(),
            rudder_deg,
            heading_setpoint_deg: 0.0,
            depth_setpoint_m: vehicle.environment.default_depth_m,
            dorsal_deployed: d.deployed,
            dorsal_angle_deg: d.angle_deg,
            dorsal_x_m: d.x_m,
            dorsal_area_m2: d.area_m2,
            dorsal_span_m: d.span_m,
            dorsal_taper: d.taper_ratio,
            dorsal_sweep_deg: d.sweep_deg,
            ventral_pair: vehicle.ventral_fin.as_ref().is_some_and(|v| v.linked),
            cruise_speed_m_s: vehicle.propulsion.cruise_speed_m_s,
            ghost: GhostSetting::Off,
            ghost_fin: [d.x_m, d.area_m2, -d.angle_deg],
            time_scale: 1.0,
            paused: false,
            visible_forces,
            newtons_per_m: FORCE_ARROW_N_PER_M,
            follow_camera: true,
            show_free_body: true,
            free_body_numbers: true,
            show_stability: true,
            show_tank: false,
            tank_test: default_tank_test(),
            show_help: false,
            show_design: false,
            show_fin_editor: false,
            sea: SeaSetting::default(),
        }
    }

    /// The vehicle these settings describe, from a base vehicle file (validated: a bad value names its field); its
    /// fin starts erected when the fin is erected now.
    pub fn vehicle(&self, base: &Vehicle) -> Result<Vehicle, VehicleError> {
        let mut v = base.clone();
        v.dorsal_fin.deployed = self.dorsal_deployed;
        v.dorsal_fin.angle_deg = self.dorsal_angle_deg;
        v.dorsal_fin.x_m = self.dorsal_x_m;
        v.dorsal_fin.area_m2 = self.dorsal_area_m2;
        v.dorsal_fin.span_m = self.dorsal_span_m;
        v.dorsal_fin.taper_ratio = self.dorsal_taper;
        v.dorsal_fin.sweep_deg = self.dorsal_sweep_deg;
        if self.ventral_pair {
            v.ventral_fin = Some(dorsal_core::model::vehicle::ErectableFin {
                linked: true,
                ..v.dorsal_fin.clone()
            });
        } else if v.ventral_fin.as_ref().is_some_and(|f| f.linked) {
            v.ventral_fin = None;
        }
        v.propulsion.cruise_speed_m_s = self.cruise_speed_m_s;
        v.validate()?;
        Ok(v)
    }

    /// The ghost these settings ask for, beside `vehicle`.
    pub fn ghost_spec(&self, vehicle: &Vehicle) -> Result<Option<GhostSpec>, VehicleError> {
        Ok(match self.ghost {
            GhostSetting::Off => None,
            GhostSetting::WithoutFin => Some(GhostSpec::WithoutFin),
            GhostSetting::OtherFin => {
                let mut v = vehicle.clone();
                let [x, area, angle] = self.ghost_fin;
                v.dorsal_fin.deployed = true;
                v.dorsal_fin.x_m = x;
                v.dorsal_fin.area_m2 = area;
                v.dorsal_fin.angle_deg = angle;
                v.validate()?;
                Some(GhostSpec::Vehicle(Box::new(v)))
            }
        })
    }

    /// The steady turn at the free run's rudder, with the fin and without.
    pub fn predict(&self, base: &Vehicle) -> Result<Prediction, PredictionError> {
        let mut v = self.vehicle(base)?;
        v.dorsal_fin.deployed = true;
        predict(&v, self.rudder_deg, self.choice.dof())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dorsal_core::model::motion::Model;

    #[test]
    fn the_planform_and_the_anal_fin_reach_the_vehicle_and_come_back() {
        let base = Vehicle::default_remus();
        let mut settings = ViewerSettings::from_vehicle(&base, 10.0);
        settings.dorsal_deployed = true;
        settings.dorsal_span_m = 0.15;
        settings.dorsal_taper = 0.5;
        settings.dorsal_sweep_deg = 20.0;
        settings.ventral_pair = true;
        let v = settings.vehicle(&base).unwrap();
        let ventral = v.ventral_fin.as_ref().expect("the pair's anal fin");
        assert!(ventral.linked && ventral.span_m == 0.15 && ventral.sweep_deg == 20.0);
        assert_eq!((v.dorsal_fin.span_m, v.dorsal_fin.taper_ratio), (0.15, 0.5));
        let model = Model::new(&v).unwrap();
        assert!(model.coefficients.ventral.is_some());
        let back = ViewerSettings::from_vehicle(&v, 10.0);
        assert_eq!(
            (
                back.dorsal_span_m,
                back.dorsal_taper,
                back.dorsal_sweep_deg,
                back.ventral_pair
            ),
            (0.15, 0.5, 20.0, true)
        );
        settings.ventral_pair = false;
        assert!(settings.vehicle(&base).unwrap().ventral_fin.is_none());
    }

    #[test]
    fn sliders_change_the_model_and_the_prediction() {
        let base = Vehicle::default_remus();
        let mut settings = ViewerSettings::from_vehicle(&base, 10.0);
        assert_eq!(
            settings.vehicle(&base).unwrap(),
            base,
            "untouched settings are the vehicle file"
        );
        settings.dorsal_x_m = 0.3;
        settings.dorsal_angle_deg = -10.0;
        settings.dorsal_deployed = true;
        let finned = Model::new(&settings.vehicle(&base).unwrap()).expect("the vehicle has a model");
        assert!(finned.coefficients.dorsal.is_some());
        assert!(
            finned.coefficients.added_mass.y_vdot
                < Model::new(&base)
                    .expect("the vehicle has a model")
                    .coefficients
                    .added_mass
                    .y_vdot
        );
        let p = settings.predict(&base).unwrap();
        let gain = p.change_pct(|m| Some(m.yaw_rate_deg_s), 0.0).unwrap();
        assert!(gain > 2.0, "a counter-rotated forward fin speeds the turn: {gain} %");
        settings.rudder_deg = 5.0;
        let p5 = settings.predict(&base).unwrap();
        assert!(p5.without_fin.yaw_rate_deg_s < p.without_fin.yaw_rate_deg_s);
    }

    #[test]
    fn the_ghost_is_off_the_bare_vehicle_or_a_second_fin() {
        let base = Vehicle::default_remus();
        let mut settings = ViewerSettings::from_vehicle(&base, 0.0);
        assert_eq!(settings.ghost_spec(&base).unwrap(), None);
        settings.ghost = GhostSetting::WithoutFin;
        assert_eq!(settings.ghost_spec(&base).unwrap(), Some(GhostSpec::WithoutFin));
        settings.ghost = GhostSetting::OtherFin;
        settings.ghost_fin = [0.2, 0.01, -15.0];
        let Some(GhostSpec::Vehicle(v)) = settings.ghost_spec(&base).unwrap() else {
            panic!("a second fin")
        };
        assert!(v.dorsal_fin.deployed && v.dorsal_fin.x_m == 0.2 && v.dorsal_fin.angle_deg == -15.0);
        settings.ghost_fin[0] = 9.0;
        let err = settings.ghost_spec(&base).unwrap_err().to_string();
        assert!(err.contains("dorsal_fin.x_m"), "{err}");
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
