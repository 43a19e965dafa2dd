//! The vehicle file: every input of the model (geometry, mass, fins, the dorsal fin and the readings of the thesis's
//! ambiguities), parsed from TOML with unknown fields rejected and every number range-checked by name.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::fin::{Planform, TailFin};
use super::hull::MyringHull;
use super::published::PublishedTable;

/// A complete vehicle description, as stored in `assets/vehicles/*.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// Human-readable name of the vehicle and model variant.
    pub name: String,
    /// Water and gravity.
    pub environment: Environment,
    /// The Myring hull.
    pub hull: MyringHull,
    /// The stations that bound the strip-theory integrals.
    pub stations: Stations,
    /// Weight, buoyancy and inertia.
    pub mass: MassProperties,
    /// One fin of the rudder pair (upper and lower vertical fins).
    pub rudder: TailFin,
    /// One fin of the stern-plane pair (port and starboard horizontal fins).
    pub stern_plane: TailFin,
    /// Axial and cross-flow drag coefficients.
    pub drag: Drag,
    /// Hoerner body lift.
    pub body_lift: BodyLift,
    /// Thrust and propeller torque.
    pub propulsion: Propulsion,
    /// The retractable, rotatable dorsal fin.
    pub dorsal_fin: ErectableFin,
    /// A ventral (anal) fin below the hull, the dorsal fin's partner (the tuna's pair); absent by default.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ventral_fin: Option<ErectableFin>,
    /// Readings of the thesis's ambiguities (equations note §14–15).
    pub model: ModelOptions,
    /// Actuator limits.
    pub limits: Limits,
    /// Actuator dynamics: rate limits and the dorsal fin's deploy time (optional table; defaults as the thesis).
    #[serde(default)]
    pub actuators: Actuators,
    /// Overrides of derived coefficients by their `coeffs --json` name (e.g. from CFD or a tow tank); optional.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub coefficients: BTreeMap<String, f64>,
    /// Prestero's published coefficient table, replacing the geometry-derived force families it covers; optional.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub published_table: Option<PublishedTable>,
    /// Input distributions for `dorsal uncertainty`, by vehicle-file path or coefficient name; optional.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub uncertainty: BTreeMap<String, InputDistribution>,
}

/// Water and gravity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Environment {
    /// Water density ρ (kg/m³).
    pub water_density_kg_m3: f64,
    /// Gravitational acceleration g (m/s²); mass m = W/g.
    pub gravity_m_s2: f64,
    /// Depth at which 6-DOF maneuvers start and the depth autopilot holds (m, z down; default 10 m, assumed).
    #[serde(default = "default_depth_m")]
    pub default_depth_m: f64,
}

fn default_depth_m() -> f64 {
    10.0
}

/// Body-x stations of the strip integrals (Trakht Table 3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stations {
    /// x_b2: forward end of the integrals, the nose tip (m).
    pub nose_tip_x_m: f64,
    /// x_t: aft end of the integrals, the tail end (m).
    pub tail_end_x_m: f64,
    /// x_f2: forward end of the tail-fin section (m).
    pub fin_section_fwd_x_m: f64,
    /// x_f: aft end of the tail-fin section (m).
    pub fin_section_aft_x_m: f64,
}

/// Mass properties about the body origin (the centre of buoyancy).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassProperties {
    /// Weight W (N).
    pub weight_n: f64,
    /// Buoyancy B (N).
    pub buoyancy_n: f64,
    /// Roll inertia Ixx (kg·m²).
    pub ixx_kg_m2: f64,
    /// Pitch inertia Iyy (kg·m²).
    pub iyy_kg_m2: f64,
    /// Yaw inertia Izz (kg·m²).
    pub izz_kg_m2: f64,
    /// Centre of gravity r_G = (x_G, y_G, z_G) in the body frame (m).
    #[serde(deserialize_with = "exactly_three")]
    pub center_of_gravity_m: [f64; 3],
    /// Centre of buoyancy r_B in the body frame (m); (0, 0, 0) when the origin is the CB.
    #[serde(deserialize_with = "exactly_three")]
    pub center_of_buoyancy_m: [f64; 3],
}

/// A point (x, y, z): exactly three numbers, a longer or shorter array rejected with its length.
fn exactly_three<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<[f64; 3], D::Error> {
    let values = Vec::<f64>::deserialize(deserializer)?;
    <[f64; 3]>::try_from(values.as_slice())
        .map_err(|_| serde::de::Error::invalid_length(values.len(), &"exactly 3 numbers (x, y, z)"))
}

/// Axial and cross-flow drag coefficients.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drag {
    /// Axial drag coefficient Cd on the frontal area πR_max² (eq. 33–34; Trakht 0.2).
    pub axial_cd: f64,
    /// Hull cross-flow drag coefficient Cdc (eq. 35; Hoerner 1.1).
    pub hull_crossflow_cd: f64,
}

/// Hoerner body lift (eq. 41–52).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyLift {
    /// Cyβ, body-lift slope per degree of drift (eq. 47; 0.003 /deg).
    pub cy_beta_per_deg: f64,
    /// Centre of pressure as a fraction of the length aft of the nose (eq. 51; 0.65).
    pub center_of_pressure_fraction: f64,
}

/// Constant thrust and propeller torque (eq. 84–85).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Propulsion {
    /// Cruise speed u_c whose hull drag the thrust balances, X_prop = −Xuu·u_c² (m/s).
    pub cruise_speed_m_s: f64,
    /// Observed steady roll φ_ss that the propeller torque balances, K_prop = z_G·W·sin φ_ss (deg).
    pub steady_roll_deg: f64,
}

/// An erectable fin on the hull's centre plane: the dorsal fin above it (thesis ch. 5) or the ventral (anal) fin below
/// it, rudder-like, a trapezoid of area S, span b, taper λ and quarter-chord sweep Λ ([`Planform`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ErectableFin {
    /// Whether the fin is erected; a retracted fin changes nothing.
    pub deployed: bool,
    /// Planform area S (m²).
    pub area_m2: f64,
    /// Body x of the fin's station (m), positive forward of the origin (the CG in x): the centre of its root chord,
    /// where the thesis applies the lift of an unswept fin.
    pub x_m: f64,
    /// Fin angle δ (deg); positive turns the trailing edge as a positive rudder does.
    pub angle_deg: f64,
    /// Span b from the hull to the tip (m).
    pub span_m: f64,
    /// Taper λ = c_t/c_r, in [0, 1] (1, a rectangle of chord S/b, when absent).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub taper_ratio: f64,
    /// Quarter-chord sweep Λ (deg, the tip aft when positive; 0 when absent).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub sweep_deg: f64,
    /// Section lift-slope factor a0 (dimensionless).
    pub lift_slope_a0: f64,
    /// Cross-flow drag coefficient Cdf (dimensionless).
    pub crossflow_cd: f64,
    /// Zero-lift drag coefficient CD0 (dimensionless).
    pub cd0: f64,
    /// The ventral fin only: its angle and its erection follow the dorsal fin's (false when absent).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub linked: bool,
}

/// Serde's default of a taper: 1.
fn one() -> f64 {
    1.0
}

/// Whether a taper is the default 1 (left out of a written file).
fn is_one(value: &f64) -> bool {
    *value == 1.0
}

/// Whether a sweep is the default 0 (left out of a written file).
fn is_zero(value: &f64) -> bool {
    *value == 0.0
}

impl ErectableFin {
    /// The fin's planform (area, span, chords, sweep).
    pub fn planform(&self) -> Planform {
        Planform::from_area(self.area_m2, self.span_m, self.taper_ratio, self.sweep_deg)
    }

    /// The root chord c_r = 2S/(b·(1 + λ)) (m): area/span for a rectangle.
    pub fn chord_m(&self) -> f64 {
        self.planform().root_chord_m
    }

    /// One line for summaries and recordings: where the fin is, or that it is retracted (its span, taper and
    /// sweep where it is not a rectangle).
    pub fn describe(&self) -> String {
        if self.deployed {
            let mut line = format!(
                "erected at x = {:+.3} m, area {:.5} m², angle {:+.1}°, chord {:.4} m",
                self.x_m,
                self.area_m2,
                self.angle_deg,
                self.chord_m()
            );
            if self.taper_ratio != 1.0 || self.sweep_deg != 0.0 {
                line += &format!(
                    ", span {:.4} m, taper {:.2}, sweep {:.1}°",
                    self.span_m, self.taper_ratio, self.sweep_deg
                );
            }
            line
        } else {
            "retracted".to_string()
        }
    }
}

/// Sign of the first-moment strip integrals Yṙ = Nv̇, Zq̇ = Mẇ (flag 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FirstMomentSign {
    /// Yṙ = −∫x·m_a dx, Zq̇ = +∫x·m_a dx: strip theory and Prestero (the default).
    StripTheory,
    /// Yṙ = +∫x·m_a dx, Zq̇ = −∫x·m_a dx: as the thesis's eq. 22 prints it; its figures need it.
    ThesisPublished,
}

/// Which sway added mass the Munk moments Nuv_a, Muw_a use (flag 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MunkAddedMass {
    /// Hull alone, fins excluded, as the thesis says (default).
    HullOnly,
    /// Hull with the fin sections, as Prestero.
    WithFins,
}

/// Which added mass the convective (Coriolis) added-mass terms other than the Munk moments use: Xvr = −Yv̇,
/// Xrr = −Yṙ, Nur_a = Yṙ and their heave/pitch twins (flag 5, second half).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConvectiveAddedMass {
    /// With the fin sections, as the mass matrix (thesis Table 4, eq. 74; the default).
    WithFins,
    /// The hull alone, as the thesis's Munk rule.
    HullOnly,
}

/// How the axial added mass Xu̇ is obtained (eq. 25–28, flag 3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case", deny_unknown_fields)]
pub enum AxialAddedMass {
    /// Lamb's prolate spheroid on the least-squares ellipsoid fit, e from the fitted a and b (default). (An empty
    /// struct variant, so that an unknown key beside `method` is rejected.)
    SpheroidFit {},
    /// The fitted spheroid, but with the eccentricity given (the thesis prints 0.98).
    SpheroidEccentricity {
        /// Eccentricity e used in α0 (dimensionless).
        eccentricity: f64,
    },
    /// Blevins' ellipsoid, Xu̇ = −4β·ρ·π/3·(d/2)³ (Prestero).
    Blevins {
        /// Blevins' table coefficient β for the hull's fineness ratio (Prestero 0.2519).
        beta: f64,
    },
}

/// Tip height of the tail fins above the centreline in the circle-plus-fin section (eq. 23).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case", deny_unknown_fields)]
pub enum FinTipHeight {
    /// Local hull radius R(x) plus the fin span (default).
    HullRadiusPlusSpan {},
    /// A fixed height above the centreline (Prestero 0.131 m).
    Fixed {
        /// Tip height a_f (m).
        height_m: f64,
    },
}

/// Speed a fin sees (flag 8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FinInflowSpeed {
    /// V_e² = u² + V_f² (default).
    Total,
    /// V_e = u.
    Surge,
}

/// Mean radius of the tail fins in roll drag (flag 7: not given in the thesis).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case", deny_unknown_fields)]
pub enum RollDragRadius {
    /// The local hull radius at the rudder station plus half the fin span (default).
    FinMidSpan {},
    /// A fixed radius (m).
    Fixed {
        /// r_mean (m).
        radius_m: f64,
    },
}

/// Readings of the thesis's ambiguities; defaults are those of §15 of the equations note.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelOptions {
    /// Sign of Yṙ = Nv̇ and Zq̇ = Mẇ (flag 2).
    pub first_moment_sign: FirstMomentSign,
    /// Added mass of the Munk moments (flag 5).
    pub munk_added_mass: MunkAddedMass,
    /// Added mass of the other convective terms (flag 5).
    pub convective_added_mass: ConvectiveAddedMass,
    /// Axial added mass model (flag 3).
    pub axial_added_mass: AxialAddedMass,
    /// Tail-fin tip height in the circle-plus-fin section.
    pub fin_tip_height: FinTipHeight,
    /// Effective fin inflow speed (flag 8).
    pub fin_inflow_speed: FinInflowSpeed,
    /// Mean radius r_mean of the fins for roll drag Kpp = −2ρ·Cdf·S·r_mean³ (flag 7).
    pub roll_drag_radius: RollDragRadius,
}

/// Actuator limits, checked on every command.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Largest rudder (and stern-plane) deflection magnitude (deg).
    pub max_rudder_deg: f64,
    /// Largest dorsal-fin angle magnitude (deg).
    pub max_dorsal_angle_deg: f64,
}

/// Actuator dynamics. The presets keep the thesis's instantaneous steps (no rate limits); the deploy time of the
/// dorsal fin is an assumption (the thesis moves the fin only between runs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Actuators {
    /// Largest rudder rate (deg/s); 0 = instantaneous.
    pub rudder_rate_deg_s: f64,
    /// Largest stern-plane rate (deg/s); 0 = instantaneous.
    pub stern_plane_rate_deg_s: f64,
    /// Largest dorsal-fin rotation rate (deg/s); 0 = instantaneous.
    pub dorsal_rate_deg_s: f64,
    /// Time constant of a rate-limited servo near its target (s): δ̇ = clamp((δc − δ)/τ, ±rate).
    pub servo_time_constant_s: f64,
    /// Time to erect (or retract) the dorsal fin fully (s; assumed 2 s); 0 = instantaneous.
    pub dorsal_deploy_time_s: f64,
}

impl Default for Actuators {
    fn default() -> Self {
        Self {
            rudder_rate_deg_s: 0.0,
            stern_plane_rate_deg_s: 0.0,
            dorsal_rate_deg_s: 0.0,
            servo_time_constant_s: 0.05,
            dorsal_deploy_time_s: 2.0,
        }
    }
}

/// A number for a message: at most 6 significant digits, in exponent form when very large or small (1e300, not
/// 301 digits).
pub fn short_number(value: f64) -> String {
    if value == 0.0 || !value.is_finite() {
        return format!("{value}");
    }
    let magnitude = value.abs().log10().floor();
    if !(-4.0..6.0).contains(&magnitude) {
        let text = format!("{value:.5e}");
        let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        return format!("{mantissa}e{exponent}");
    }
    let decimals = (5.0 - magnitude).max(0.0) as usize;
    let text = format!("{value:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// A value as given, for a message about it: [`short_number`] where that is the same number, else every digit
/// it has (7200.0001 stays 7200.0001, so that a bound's violation does not round away).
pub fn exact_number(value: f64) -> String {
    let short = short_number(value);
    if short.parse::<f64>().ok() == Some(value) {
        short
    } else {
        format!("{value}")
    }
}

/// A vehicle file that cannot be used, naming the field and what it allows.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VehicleError {
    /// The TOML is malformed, or a field is missing, unknown or of the wrong type.
    #[error("vehicle file: {0}")]
    Parse(String),
    /// A number is NaN, infinite or outside its allowed range.
    #[error("vehicle file: field `{field}` = {} is out of range: allowed {allowed}", exact_number(*.value))]
    OutOfRange {
        /// Dotted path of the field, e.g. `hull.diameter_m`.
        field: String,
        /// The offending value.
        value: f64,
        /// The allowed range in words, with units.
        allowed: String,
    },
    /// A `[coefficients]` or `[uncertainty]` entry names nothing it can act on.
    #[error("vehicle file: `{field}`: {reason}")]
    BadEntry {
        /// The table and key, e.g. `coefficients.Yvv`.
        field: String,
        /// Why.
        reason: String,
    },
    /// Values each in range that make no physical sense together.
    #[error("vehicle file: {fields}: {reason}")]
    Inconsistent {
        /// The input fields the problem comes from.
        fields: String,
        /// What is wrong.
        reason: String,
    },
    /// The vehicle's model cannot be formed (a singular mass matrix): the model error's message, part of this
    /// message and not a source, so that a rendering with causes (`{:#}`) does not repeat it.
    #[error("vehicle file: {0}")]
    Model(String),
    /// No preset of this name, and no such file.
    #[error("unknown vehicle `{0}`: give a path to a TOML file or one of the presets {presets}", presets = PRESET_NAMES.join(", "))]
    UnknownPreset(String),
}

impl VehicleError {
    /// The vehicle-file field the problem is in, where one is (`hull.diameter_m`, `coefficients.Yvv`; the first of
    /// several inconsistent ones).
    pub fn field(&self) -> Option<&str> {
        match self {
            Self::OutOfRange { field, .. } | Self::BadEntry { field, .. } => Some(field),
            Self::Inconsistent { fields, .. } => fields.split([',', ' ']).next(),
            Self::Parse(_) | Self::Model(_) | Self::UnknownPreset(_) => None,
        }
    }
}

/// The preset vehicle names, selectable by `--vehicle NAME`.
pub const PRESET_NAMES: [&str; 4] = [
    "remus100-trakht2019",
    "remus100-trakht2019-published",
    "remus100-prestero2001",
    "remus100-prestero2001-table",
];

/// The default preset: the thesis's model with the physically consistent added-mass sign.
pub const DEFAULT_PRESET: &str = "remus100-trakht2019";

/// TOML text of a preset, embedded in the binary.
pub fn preset_toml(name: &str) -> Option<&'static str> {
    match name {
        "remus100-trakht2019" => Some(include_str!("../../../../assets/vehicles/remus100-trakht2019.toml")),
        "remus100-trakht2019-published" => Some(include_str!(
            "../../../../assets/vehicles/remus100-trakht2019-published.toml"
        )),
        "remus100-prestero2001" => Some(include_str!("../../../../assets/vehicles/remus100-prestero2001.toml")),
        "remus100-prestero2001-table" => Some(include_str!(
            "../../../../assets/vehicles/remus100-prestero2001-table.toml"
        )),
        _ => None,
    }
}

/// A range check on one named field.
pub(super) struct Range {
    min: f64,
    max: f64,
    min_inclusive: bool,
    max_inclusive: bool,
    unit: &'static str,
}

impl Range {
    fn open_closed(min: f64, max: f64, unit: &'static str) -> Self {
        Self {
            min,
            max,
            min_inclusive: false,
            max_inclusive: true,
            unit,
        }
    }
    /// Both ends excluded.
    pub(super) fn open(min: f64, max: f64, unit: &'static str) -> Self {
        Self {
            min,
            max,
            min_inclusive: false,
            max_inclusive: false,
            unit,
        }
    }
    pub(super) fn closed(min: f64, max: f64, unit: &'static str) -> Self {
        Self {
            min,
            max,
            min_inclusive: true,
            max_inclusive: true,
            unit,
        }
    }
    pub(super) fn check(&self, field: &str, value: f64) -> Result<(), VehicleError> {
        let above_min = if self.min_inclusive {
            value >= self.min
        } else {
            value > self.min
        };
        let below_max = if self.max_inclusive {
            value <= self.max
        } else {
            value < self.max
        };
        if value.is_finite() && above_min && below_max {
            return Ok(());
        }
        let open = if self.min_inclusive { "[" } else { "(" };
        let close = if self.max_inclusive { "]" } else { ")" };
        Err(VehicleError::OutOfRange {
            field: field.to_string(),
            value,
            allowed: format!(
                "{open}{}, {}{close} {}",
                short_number(self.min),
                short_number(self.max),
                self.unit
            )
            .trim_end()
            .to_string(),
        })
    }
}

impl Vehicle {
    /// The ventral fin where it is erected: its own `deployed`, or the dorsal fin's when it is linked.
    pub fn erected_ventral_fin(&self) -> Option<&ErectableFin> {
        self.ventral_fin.as_ref().filter(|fin| {
            if fin.linked {
                self.dorsal_fin.deployed
            } else {
                fin.deployed
            }
        })
    }

    /// The erected fins with their table names and whether each stands below the hull: the dorsal fin, then the
    /// ventral fin.
    pub fn erected_fins(&self) -> impl Iterator<Item = (&'static str, &ErectableFin, bool)> {
        let dorsal = self
            .dorsal_fin
            .deployed
            .then_some(("dorsal_fin", &self.dorsal_fin, false));
        let ventral = self.erected_ventral_fin().map(|fin| ("ventral_fin", fin, true));
        dorsal.into_iter().chain(ventral)
    }

    /// The vehicle without its erectable fins: the dorsal fin retracted, no ventral fin (the bare vehicle of
    /// `--compare`, the ghost and the studies).
    pub fn without_fins(&self) -> Vehicle {
        let mut bare = self.clone();
        bare.dorsal_fin.deployed = false;
        bare.ventral_fin = None;
        bare
    }

    /// Serialises the vehicle back to TOML.
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a vehicle always serialises")
    }

    /// Checks every number of the file against its allowed range, naming the first field that fails (the entries
    /// that name coefficients or inputs are checked by [`Vehicle::validate`], which knows them).
    pub(super) fn check_ranges(&self) -> Result<(), VehicleError> {
        self.check_environment_and_hull()?;
        self.check_stations()?;
        self.check_mass()?;
        let h = &self.hull;
        for (name, fin) in [("rudder", &self.rudder), ("stern_plane", &self.stern_plane)] {
            check_fin(name, fin, h.tail_x_m(), h.nose_x_m)?;
        }
        self.check_forces_and_propulsion()?;
        self.check_limits_and_actuators()?;
        self.check_dorsal_fin()?;
        self.check_model_options()
    }

    /// The water, gravity and the hull profile.
    fn check_environment_and_hull(&self) -> Result<(), VehicleError> {
        let env = &self.environment;
        Range::open_closed(500.0, 2000.0, "kg/m³").check("environment.water_density_kg_m3", env.water_density_kg_m3)?;
        Range::open_closed(0.0, 30.0, "m/s²").check("environment.gravity_m_s2", env.gravity_m_s2)?;

        let h = &self.hull;
        Range::open_closed(0.0, 5.0, "m").check("hull.nose_length_m", h.nose_length_m)?;
        Range::closed(0.0, h.nose_length_m * 0.999, "m (below hull.nose_length_m)")
            .check("hull.nose_offset_m", h.nose_offset_m)?;
        Range::closed(0.0, 20.0, "m").check("hull.midbody_length_m", h.midbody_length_m)?;
        Range::open_closed(0.0, 5.0, "m").check("hull.tail_length_m", h.tail_length_m)?;
        Range::closed(0.0, h.tail_length_m * 0.999, "m (below hull.tail_length_m)")
            .check("hull.tail_offset_m", h.tail_offset_m)?;
        Range::closed(0.5, 10.0, "").check("hull.nose_exponent", h.nose_exponent)?;
        Range::closed(0.0, 1.2, "rad").check("hull.tail_half_angle_rad", h.tail_half_angle_rad)?;
        Range::open_closed(0.0, 2.0, "m").check("hull.diameter_m", h.diameter_m)?;
        Range::closed(-20.0, 20.0, "m").check("hull.nose_x_m", h.nose_x_m)?;
        Ok(())
    }

    /// The strip stations: within the hull, in order.
    fn check_stations(&self) -> Result<(), VehicleError> {
        let h = &self.hull;
        let (hull_aft, hull_fwd) = (h.tail_x_m(), h.nose_x_m);
        let s = &self.stations;
        Range::closed(hull_fwd - h.length_m() * 0.5, hull_fwd, "m (forward half of the hull)")
            .check("stations.nose_tip_x_m", s.nose_tip_x_m)?;
        Range::closed(hull_aft - 1e-3, s.nose_tip_x_m, "m (within the hull)")
            .check("stations.tail_end_x_m", s.tail_end_x_m)?;
        Range::closed(
            s.tail_end_x_m,
            s.nose_tip_x_m,
            "m (between the tail end and the nose tip)",
        )
        .check("stations.fin_section_aft_x_m", s.fin_section_aft_x_m)?;
        Range::open_closed(
            s.fin_section_aft_x_m,
            s.nose_tip_x_m,
            "m (forward of stations.fin_section_aft_x_m)",
        )
        .check("stations.fin_section_fwd_x_m", s.fin_section_fwd_x_m)?;
        Ok(())
    }

    /// Weight, buoyancy, inertias and the centres of gravity and buoyancy.
    fn check_mass(&self) -> Result<(), VehicleError> {
        let m = &self.mass;
        Range::open_closed(0.0, 1e6, "N").check("mass.weight_n", m.weight_n)?;
        Range::open_closed(0.0, 1e6, "N").check("mass.buoyancy_n", m.buoyancy_n)?;
        Range::open_closed(0.0, 1e5, "kg·m²").check("mass.ixx_kg_m2", m.ixx_kg_m2)?;
        Range::open_closed(0.0, 1e5, "kg·m²").check("mass.iyy_kg_m2", m.iyy_kg_m2)?;
        Range::open_closed(0.0, 1e5, "kg·m²").check("mass.izz_kg_m2", m.izz_kg_m2)?;
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            Range::closed(-1.0, 1.0, "m").check(
                &format!("mass.center_of_gravity_m[{i}] ({axis})"),
                m.center_of_gravity_m[i],
            )?;
            Range::closed(-1.0, 1.0, "m").check(
                &format!("mass.center_of_buoyancy_m[{i}] ({axis})"),
                m.center_of_buoyancy_m[i],
            )?;
        }
        Ok(())
    }

    /// The drag and body-lift coefficients and the propulsion.
    fn check_forces_and_propulsion(&self) -> Result<(), VehicleError> {
        Range::closed(0.0, 5.0, "").check("drag.axial_cd", self.drag.axial_cd)?;
        Range::closed(0.0, 5.0, "").check("drag.hull_crossflow_cd", self.drag.hull_crossflow_cd)?;
        Range::closed(0.0, 0.1, "per deg").check("body_lift.cy_beta_per_deg", self.body_lift.cy_beta_per_deg)?;
        Range::closed(0.0, 1.0, "of the length").check(
            "body_lift.center_of_pressure_fraction",
            self.body_lift.center_of_pressure_fraction,
        )?;
        Range::open_closed(0.0, 10.0, "m/s").check("propulsion.cruise_speed_m_s", self.propulsion.cruise_speed_m_s)?;
        Range::closed(-45.0, 45.0, "deg").check("propulsion.steady_roll_deg", self.propulsion.steady_roll_deg)?;
        Ok(())
    }

    /// The control limits, the default depth and the actuators.
    fn check_limits_and_actuators(&self) -> Result<(), VehicleError> {
        let env = &self.environment;
        Range::open_closed(0.0, 60.0, "deg").check("limits.max_rudder_deg", self.limits.max_rudder_deg)?;
        Range::open_closed(0.0, 90.0, "deg").check("limits.max_dorsal_angle_deg", self.limits.max_dorsal_angle_deg)?;
        Range::closed(0.0, 11_000.0, "m").check("environment.default_depth_m", env.default_depth_m)?;
        let a = &self.actuators;
        Range::closed(0.0, 1000.0, "deg/s (0 = instantaneous)")
            .check("actuators.rudder_rate_deg_s", a.rudder_rate_deg_s)?;
        Range::closed(0.0, 1000.0, "deg/s (0 = instantaneous)")
            .check("actuators.stern_plane_rate_deg_s", a.stern_plane_rate_deg_s)?;
        Range::closed(0.0, 1000.0, "deg/s (0 = instantaneous)")
            .check("actuators.dorsal_rate_deg_s", a.dorsal_rate_deg_s)?;
        Range::closed(0.001, 10.0, "s").check("actuators.servo_time_constant_s", a.servo_time_constant_s)?;
        Range::closed(0.0, 600.0, "s (0 = instantaneous)")
            .check("actuators.dorsal_deploy_time_s", a.dorsal_deploy_time_s)?;
        Ok(())
    }

    /// The erectable fins: each one's numbers, its planform on the hull, its angle within the limit; only the
    /// ventral fin may follow another (the dorsal's).
    fn check_dorsal_fin(&self) -> Result<(), VehicleError> {
        self.check_erectable_fin("dorsal_fin", &self.dorsal_fin)?;
        if self.dorsal_fin.linked {
            return Err(VehicleError::Inconsistent {
                fields: "dorsal_fin.linked".into(),
                reason: "the dorsal fin drives itself: only the ventral fin follows another (the dorsal's); a \
                         dorsal fin linked would follow itself"
                    .into(),
            });
        }
        if let Some(ventral) = &self.ventral_fin {
            self.check_erectable_fin("ventral_fin", ventral)?;
            // Below the hull it shares the centre plane with the lower rudder fin: not in the same place.
            let c = ventral.planform().corners_x_m(ventral.x_m);
            let (aft, fwd) = (c[0].min(c[2]), c[1].max(c[3]));
            let r = &self.rudder;
            let half = 0.5 * r.area_m2 / r.span_m;
            if aft < r.x_m + half && fwd > r.x_m - half {
                return Err(VehicleError::Inconsistent {
                    fields: "ventral_fin.x_m".into(),
                    reason: format!(
                        "the ventral fin (x {} … {} m) and the lower rudder fin (x {} … {} m) occupy the same place \
                         below the hull",
                        short_number(aft),
                        short_number(fwd),
                        short_number(r.x_m - half),
                        short_number(r.x_m + half)
                    ),
                });
            }
        }
        Ok(())
    }

    /// One erectable fin (`name`: its table).
    fn check_erectable_fin(&self, name: &str, d: &ErectableFin) -> Result<(), VehicleError> {
        let s = &self.stations;
        let field = |f: &str| format!("{name}.{f}");
        Range::open_closed(0.0, 1.0, "m²").check(&field("area_m2"), d.area_m2)?;
        Range::open_closed(0.0, 1.0, "m").check(&field("span_m"), d.span_m)?;
        Range::closed(0.0, 1.0, "(tip chord / root chord: the tip no longer than the root)")
            .check(&field("taper_ratio"), d.taper_ratio)?;
        Range::open(-90.0, 90.0, "deg").check(&field("sweep_deg"), d.sweep_deg)?;
        Range::open_closed(0.0, 2.0, "").check(&field("lift_slope_a0"), d.lift_slope_a0)?;
        Range::closed(0.0, 5.0, "").check(&field("crossflow_cd"), d.crossflow_cd)?;
        Range::closed(0.0, 1.0, "").check(&field("cd0"), d.cd0)?;
        let half_chord = 0.5 * d.chord_m();
        let hull_length = s.nose_tip_x_m - s.tail_end_x_m;
        if 2.0 * half_chord >= hull_length {
            return Err(VehicleError::Inconsistent {
                fields: format!("{name}.area_m2, {name}.span_m"),
                reason: format!(
                    "the fin's chord area/span = {} m is longer than the hull between the stations ({} m)",
                    short_number(2.0 * half_chord),
                    short_number(hull_length)
                ),
            });
        }
        Range::closed(
            s.tail_end_x_m + half_chord,
            s.nose_tip_x_m - half_chord,
            "m (the fin's chord must lie on the hull)",
        )
        .check(&field("x_m"), d.x_m)?;
        let corners = d.planform().corners_x_m(d.x_m);
        if corners.iter().any(|&x| x < s.tail_end_x_m || x > s.nose_tip_x_m) {
            return Err(VehicleError::Inconsistent {
                fields: format!("{name}.sweep_deg, {name}.span_m"),
                reason: format!(
                    "the swept tip reaches x = {} … {} m, beyond the hull between the stations ({} … {} m)",
                    short_number(corners[2]),
                    short_number(corners[3]),
                    short_number(s.tail_end_x_m),
                    short_number(s.nose_tip_x_m)
                ),
            });
        }
        let limit = self.limits.max_dorsal_angle_deg;
        Range::closed(-limit, limit, "deg (limits.max_dorsal_angle_deg)").check(&field("angle_deg"), d.angle_deg)?;
        Ok(())
    }

    /// The model options' own numbers.
    fn check_model_options(&self) -> Result<(), VehicleError> {
        let h = &self.hull;
        let o = &self.model;
        match o.axial_added_mass {
            AxialAddedMass::SpheroidFit {} => {}
            AxialAddedMass::SpheroidEccentricity { eccentricity } => {
                Range::open_closed(0.0, 0.999_999, "").check("model.axial_added_mass.eccentricity", eccentricity)?
            }
            AxialAddedMass::Blevins { beta } => {
                Range::open_closed(0.0, 1.0, "").check("model.axial_added_mass.beta", beta)?
            }
        }
        if let FinTipHeight::Fixed { height_m } = o.fin_tip_height {
            Range::open_closed(h.max_radius_m() * 0.5, 2.0, "m (above the hull)")
                .check("model.fin_tip_height.height_m", height_m)?;
        }
        if let RollDragRadius::Fixed { radius_m } = o.roll_drag_radius {
            Range::open_closed(0.0, 2.0, "m").check("model.roll_drag_radius.radius_m", radius_m)?;
        }
        Ok(())
    }
}

fn check_fin(name: &str, fin: &TailFin, hull_aft: f64, hull_fwd: f64) -> Result<(), VehicleError> {
    Range::open_closed(0.0, 1.0, "m²").check(&format!("{name}.area_m2"), fin.area_m2)?;
    Range::open_closed(0.0, 1.0, "m").check(&format!("{name}.span_m"), fin.span_m)?;
    Range::closed(hull_aft, hull_fwd, "m (on the hull)").check(&format!("{name}.x_m"), fin.x_m)?;
    Range::open_closed(0.0, 2.0, "").check(&format!("{name}.lift_slope_a0"), fin.lift_slope_a0)?;
    Range::closed(0.0, 5.0, "").check(&format!("{name}.crossflow_cd"), fin.crossflow_cd)?;
    Range::closed(0.0, 1.0, "").check(&format!("{name}.cd0"), fin.cd0)
}

/// Command-line changes to the dorsal fin; giving any of its x, area, angle or planform deploys it. The ventral
/// fin's changes ride along ([`VentralOverride`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DorsalOverride {
    /// New centre x (m).
    pub x_m: Option<f64>,
    /// New planform area (m²).
    pub area_m2: Option<f64>,
    /// New angle (deg).
    pub angle_deg: Option<f64>,
    /// Retract the fin.
    pub retract: bool,
    /// New span or chords or sweep.
    pub planform: PlanformChange,
    /// Changes to the ventral fin.
    pub ventral: VentralOverride,
}

/// Changes to a fin's planform (`--dorsal-span`, `--dorsal-root-chord`, `--dorsal-tip-chord`, `--dorsal-sweep`):
/// with the area, at most two of area, root chord and tip chord; a chord not given keeps its value, and a span
/// alone keeps both chords (the area grows with it).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanformChange {
    /// New span (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub span_m: Option<f64>,
    /// New root chord (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub root_chord_m: Option<f64>,
    /// New tip chord (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip_chord_m: Option<f64>,
    /// New quarter-chord sweep (deg).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep_deg: Option<f64>,
}

impl PlanformChange {
    /// Whether anything is changed.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }
}

/// Changes to the ventral (anal) fin (`--ventral-x`, `--ventral-area`, `--ventral-angle`, its planform flags,
/// `--ventral-linked`, `--no-ventral`). A vehicle without one gets a copy of its dorsal fin below the hull, erected,
/// before the changes apply.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VentralOverride {
    /// New station x (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x_m: Option<f64>,
    /// New area (m²).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub area_m2: Option<f64>,
    /// New angle (deg), for a fin that is not linked.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_deg: Option<f64>,
    /// New span, chords or sweep.
    #[serde(default, skip_serializing_if = "PlanformChange::is_empty")]
    pub planform: PlanformChange,
    /// Its angle and erection follow the dorsal fin's.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub linked: bool,
    /// No ventral fin.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub remove: bool,
}

impl VentralOverride {
    /// Whether anything is changed.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }

    /// Whether a fin's geometry or angle is given (which erects it, or adds one).
    pub fn gives_fin(&self) -> bool {
        self.x_m.is_some() || self.area_m2.is_some() || self.angle_deg.is_some() || !self.planform.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_numbers_have_at_most_six_significant_digits() {
        assert_eq!(short_number(1e300), "1e300");
        assert_eq!(short_number(-1.5e-300), "-1.5e-300");
        assert_eq!(short_number(0.5771261930010604), "0.577126");
        assert_eq!(short_number(30.0), "30");
        assert_eq!(short_number(123456.7), "123457");
        assert_eq!(short_number(1234567.8), "1.23457e6");
        assert_eq!(short_number(0.0), "0");
        assert_eq!(exact_number(7200.0001), "7200.0001");
        assert_eq!(exact_number(30.0), "30");
        assert_eq!(exact_number(1e300), "1e300");
    }

    #[test]
    fn inline_tables_and_points_reject_unknown_keys_and_wrong_lengths() {
        let text = preset_toml(DEFAULT_PRESET).unwrap();
        let unknown = text.replace(
            r#"axial_added_mass = { method = "spheroid_fit" }"#,
            r#"axial_added_mass = { method = "spheroid_fit", foo = 1 }"#,
        );
        assert_ne!(unknown, text);
        let e = Vehicle::from_toml_str(&unknown).unwrap_err().to_string();
        assert!(e.contains("foo"), "{e}");
        let long = text.replace(
            "center_of_gravity_m = [0.0, 0.0, 0.0196]",
            "center_of_gravity_m = [0.0, 0.0, 0.0196, 0.5]",
        );
        assert_ne!(long, text);
        let e = Vehicle::from_toml_str(&long).unwrap_err().to_string();
        assert!(e.contains("center_of_gravity_m") && e.contains("length 4"), "{e}");
        // The defaults still round-trip.
        let v = Vehicle::default_remus();
        assert_eq!(Vehicle::from_toml_str(&v.to_toml_string()).unwrap(), v);
    }

    #[test]
    fn every_preset_parses_and_validates() {
        for name in PRESET_NAMES {
            let v = Vehicle::preset(name).unwrap();
            assert_eq!(
                Vehicle::from_toml_str(&v.to_toml_string()).unwrap(),
                v,
                "{name} round trip"
            );
        }
    }

    #[test]
    fn presets_differ_only_where_documented() {
        let physical = Vehicle::preset("remus100-trakht2019").unwrap();
        let mut published = Vehicle::preset("remus100-trakht2019-published").unwrap();
        assert_eq!(physical.model.first_moment_sign, FirstMomentSign::StripTheory);
        assert_eq!(published.model.first_moment_sign, FirstMomentSign::ThesisPublished);
        published.model.first_moment_sign = FirstMomentSign::StripTheory;
        published.name = physical.name.clone();
        assert_eq!(published, physical);
    }

    #[test]
    fn unknown_field_is_named() {
        let text = preset_toml(DEFAULT_PRESET)
            .unwrap()
            .replace("[hull]", "[hull]\nwingspan_m = 1.0");
        let err = Vehicle::from_toml_str(&text).unwrap_err().to_string();
        assert!(err.contains("wingspan_m"), "{err}");
    }

    #[test]
    fn nan_and_negative_fields_are_named_with_their_range() {
        let base = preset_toml(DEFAULT_PRESET).unwrap();
        let nan = base.replace("diameter_m = 0.191", "diameter_m = nan");
        let err = Vehicle::from_toml_str(&nan).unwrap_err().to_string();
        assert!(err.contains("hull.diameter_m") && err.contains("(0, 2] m"), "{err}");
        let negative = base.replace("ixx_kg_m2 = 0.177", "ixx_kg_m2 = -0.177");
        let err = Vehicle::from_toml_str(&negative).unwrap_err().to_string();
        assert!(err.contains("mass.ixx_kg_m2"), "{err}");
    }

    #[test]
    fn dorsal_override_deploys_retracts_and_checks() {
        let v = Vehicle::default_remus();
        assert!(!v.dorsal_fin.deployed);
        let deployed = DorsalOverride {
            x_m: Some(0.15),
            ..Default::default()
        }
        .apply(&v)
        .unwrap();
        assert!(deployed.dorsal_fin.deployed && deployed.dorsal_fin.x_m == 0.15);
        let retracted = DorsalOverride {
            retract: true,
            ..Default::default()
        }
        .apply(&deployed)
        .unwrap();
        assert!(!retracted.dorsal_fin.deployed);
        let err = DorsalOverride {
            angle_deg: Some(120.0),
            ..Default::default()
        }
        .apply(&v)
        .unwrap_err();
        assert!(err.to_string().contains("dorsal_fin.angle_deg"), "{err}");
        let err = DorsalOverride {
            x_m: Some(3.0),
            ..Default::default()
        }
        .apply(&v)
        .unwrap_err();
        assert!(err.to_string().contains("dorsal_fin.x_m"), "{err}");
    }
}

/// How one input of the model is uncertain: a distribution about its nominal value, with its source.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputDistribution {
    /// `normal` (spread = one standard deviation, truncated at ±3) or `uniform` (spread = half-width).
    pub distribution: Distribution,
    /// The spread relative to the nominal value (%, ≥ 0).
    pub spread_pct: f64,
    /// Where the spread comes from, or "assumed".
    pub source: String,
}

/// The shape of an input's distribution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Distribution {
    /// Normal about the nominal value, truncated at ±3 standard deviations.
    Normal,
    /// Uniform on nominal·(1 ± spread).
    Uniform,
}

impl InputDistribution {
    /// Checks the spread and the source, naming the entry.
    pub(super) fn check(&self, field: &str) -> Result<(), VehicleError> {
        Range::closed(0.0, 100.0, "%").check(&format!("{field}.spread_pct"), self.spread_pct)?;
        if self.source.trim().is_empty() {
            return Err(VehicleError::BadEntry {
                field: format!("{field}.source"),
                reason: "give where the spread comes from, or \"assumed\"".into(),
            });
        }
        Ok(())
    }
}
