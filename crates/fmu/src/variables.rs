//! The FMU's variables, in one list that both the model description and the shared library read: the time, the
//! parameters (set before the run: the dorsal fin's place and size, the current, the start depth, the integrator's
//! tolerance), the inputs (the control surfaces, the propeller and the fin, held between communication points) and
//! the outputs (the CSV's columns of [`dorsal_core::engine::history::Layout`], by the same names).

use dorsal_core::engine::program::THRUST_FRACTION_RANGE;
use dorsal_core::model::forces::Family;
use dorsal_core::{Dof, Vehicle};

/// An FMI 3.0 variable's type: dorsal's are all 64-bit floats but the fin's erected flag.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `<Float64>`.
    Float64,
    /// `<Boolean>`.
    Boolean,
}

/// An FMI 3.0 variable's causality (and with it its variability: the time and the outputs continuous, the inputs
/// continuous or discrete, the parameters fixed).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// The simulated time (s).
    Independent,
    /// Set before the run (in instantiated or initialization mode).
    Parameter,
    /// Set at any communication point, held until the next.
    Input,
    /// Read at any communication point.
    Output,
}

/// What an input or a parameter sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The time, or an output (its column in the row of [`dorsal_core::ControlledRun::latest_row`]).
    Read(usize),
    /// An output: one axis (0–5: X, Y, Z, K, M, N) of a force family's wrench about the body origin.
    Force(Family, usize),
    /// The rudder's angle (deg, + turns to starboard).
    Rudder,
    /// The stern planes' angle (deg, + pitches the bow down); held by the depth autopilot where `depth_hold`.
    SternPlanes,
    /// The propeller's thrust fraction (1: the vehicle file's cruise thrust).
    Thrust,
    /// The dorsal fin's angle (deg).
    DorsalAngle,
    /// Whether the dorsal fin is erected (a change ramps it over the vehicle's deploy time).
    DorsalErected,
    /// The dorsal fin's centre x (m).
    DorsalX,
    /// The dorsal fin's planform area (m²).
    DorsalArea,
    /// The dorsal fin's span (m).
    DorsalSpan,
    /// The dorsal fin's leading-edge sweep (deg).
    DorsalSweep,
    /// The current's speed (m/s).
    CurrentSpeed,
    /// The direction the current flows toward (deg, clockwise from north).
    CurrentDirection,
    /// The depth at the start (m, 6-DOF).
    StartDepth,
    /// Whether the depth autopilot holds the start depth (6-DOF), as `dorsal turn` does.
    DepthHold,
    /// The integrator's relative and absolute tolerance.
    Tolerance,
}

/// One variable of the FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Its name (the CSV column's, for an output).
    pub name: String,
    /// Its value reference (unique across types).
    pub value_reference: u32,
    /// Its type.
    pub kind: Kind,
    /// Its causality.
    pub causality: Causality,
    /// What it sets or reads.
    pub role: Role,
    /// Its unit, where it has one (defined in the description's `<UnitDefinitions>`).
    pub unit: Option<&'static str>,
    /// Its start value (inputs and parameters; a Boolean's as 0 or 1).
    pub start: Option<f64>,
    /// The smallest value it takes, where one is known before the run.
    pub min: Option<f64>,
    /// The largest value it takes, where one is known before the run.
    pub max: Option<f64>,
    /// Whether `min` and `max` themselves are left out (an open bound: a span above 0, a sweep below 90°).
    pub open: (bool, bool),
    /// A line of description.
    pub description: String,
}

impl Variable {
    /// Whether `value` is allowed: finite, and within `min`/`max` where they are given.
    pub fn allows(&self, value: f64) -> bool {
        let above = |m: f64| if self.open.0 { value > m } else { value >= m };
        let below = |m: f64| if self.open.1 { value < m } else { value <= m };
        value.is_finite() && self.min.is_none_or(above) && self.max.is_none_or(below)
    }

    /// The allowed range in words (`[-30, 30] deg`, `(0, 1] m`).
    pub fn range_text(&self) -> String {
        let bound = |b: Option<f64>, inf: &str| b.map_or(inf.to_string(), dorsal_core::model::vehicle::short_number);
        let unit = self.unit.map_or(String::new(), |u| format!(" {u}"));
        let (open, close) = (if self.open.0 { "(" } else { "[" }, if self.open.1 { ")" } else { "]" });
        format!(
            "{open}{}, {}{close}{unit}",
            bound(self.min, "-inf"),
            bound(self.max, "inf")
        )
    }
}

/// The unit of a CSV column, from its name's suffix (`_m_s` m/s, `_deg` deg, `_n` N, `_nm` N.m, …).
pub fn column_unit(name: &str) -> Option<&'static str> {
    [
        ("_deg_s", "deg/s"),
        ("_m_s", "m/s"),
        ("_deg", "deg"),
        ("_nm", "N.m"),
        ("_n", "N"),
        ("_m", "m"),
        ("_s", "s"),
    ]
    .into_iter()
    .find(|(suffix, _)| name.ends_with(suffix))
    .map(|(_, unit)| unit)
}

/// Every unit the variables use, for the description's `<UnitDefinitions>`: name, SI base-unit exponents
/// (kg, m, s, rad) and the factor to SI.
pub const UNITS: [(&str, [i32; 4], f64); 9] = [
    ("s", [0, 0, 1, 0], 1.0),
    ("m", [0, 1, 0, 0], 1.0),
    ("m2", [0, 2, 0, 0], 1.0),
    ("m/s", [0, 1, -1, 0], 1.0),
    ("deg", [0, 0, 0, 1], std::f64::consts::PI / 180.0),
    ("deg/s", [0, 0, -1, 1], std::f64::consts::PI / 180.0),
    ("N", [1, 1, -2, 0], 1.0),
    ("N.m", [1, 2, -2, 0], 1.0),
    ("1", [0, 0, 0, 0], 1.0),
];

/// The wrench axes an output has in `dof`: the CSV's load columns' (X, Y, N in 3-DOF; all six in 6-DOF), each with
/// its index in a wrench and its name's suffix.
fn wrench_axes(dof: Dof) -> &'static [(usize, &'static str)] {
    const THREE: [(usize, &str); 3] = [(0, "X_n"), (1, "Y_n"), (5, "N_nm")];
    const SIX: [(usize, &str); 6] = [
        (0, "X_n"),
        (1, "Y_n"),
        (2, "Z_n"),
        (3, "K_nm"),
        (4, "M_nm"),
        (5, "N_nm"),
    ];
    match dof {
        Dof::Three => &THREE,
        Dof::Six => &SIX,
    }
}

/// The variables of an FMU of `vehicle` in `dof`, its outputs named by `columns` (the CSV's, `time_s` first) and
/// then each of `families`' wrench (`force_<family>_<axis>`): value reference 0 is the time, then the parameters,
/// the inputs and the outputs, in that order.
pub fn variables(
    vehicle: &Vehicle,
    dof: Dof,
    default_tolerance: f64,
    columns: &[String],
    families: &[Family],
) -> Vec<Variable> {
    let fin = &vehicle.dorsal_fin;
    let limits = &vehicle.limits;
    let mut list = Vec::new();
    #[allow(clippy::too_many_arguments)]
    fn add(
        list: &mut Vec<Variable>,
        name: &str,
        kind: Kind,
        causality: Causality,
        role: Role,
        unit: Option<&'static str>,
        start: Option<f64>,
        range: (Option<f64>, Option<f64>),
        description: &str,
    ) {
        list.push(Variable {
            name: name.to_string(),
            value_reference: list.len() as u32,
            kind,
            causality,
            role,
            unit,
            start,
            min: range.0,
            max: range.1,
            open: (false, false),
            description: description.to_string(),
        })
    }
    use Causality::{Independent, Input, Parameter};
    use Kind::{Boolean, Float64};
    let any = (None, None);
    add(
        &mut list,
        "time",
        Float64,
        Independent,
        Role::Read(0),
        Some("s"),
        None,
        any,
        "simulated time",
    );
    add(
        &mut list,
        "tolerance",
        Float64,
        Parameter,
        Role::Tolerance,
        None,
        Some(default_tolerance),
        (Some(1e-12), Some(1e-2)),
        "the integrator's (Dormand-Prince 5(4)) relative and absolute tolerance",
    );
    add(
        &mut list,
        "dorsal_x_m",
        Float64,
        Parameter,
        Role::DorsalX,
        Some("m"),
        Some(fin.x_m),
        any,
        "the dorsal fin's centre, x forward of the hull's origin (checked against the hull at initialization)",
    );
    add(
        &mut list,
        "dorsal_area_m2",
        Float64,
        Parameter,
        Role::DorsalArea,
        Some("m2"),
        Some(fin.area_m2),
        (Some(0.0), Some(1.0)),
        "the dorsal fin's planform area (its span kept: the chords scale)",
    );
    add(
        &mut list,
        "dorsal_span_m",
        Float64,
        Parameter,
        Role::DorsalSpan,
        Some("m"),
        Some(fin.span_m),
        (Some(0.0), Some(1.0)),
        "the dorsal fin's span (alone: the chords kept, the area grows with it; with the area: the chords scale)",
    );
    add(
        &mut list,
        "dorsal_sweep_deg",
        Float64,
        Parameter,
        Role::DorsalSweep,
        Some("deg"),
        Some(fin.sweep_deg),
        (Some(-90.0), Some(90.0)),
        "the dorsal fin's leading-edge sweep",
    );
    add(
        &mut list,
        "current_speed_m_s",
        Float64,
        Parameter,
        Role::CurrentSpeed,
        Some("m/s"),
        Some(0.0),
        (Some(0.0), Some(3.0)),
        "a uniform current's speed",
    );
    add(
        &mut list,
        "current_direction_deg",
        Float64,
        Parameter,
        Role::CurrentDirection,
        Some("deg"),
        Some(0.0),
        (Some(-360.0), Some(360.0)),
        "the direction the current flows toward, clockwise from north (x)",
    );
    if dof == Dof::Six {
        add(
            &mut list,
            "start_depth_m",
            Float64,
            Parameter,
            Role::StartDepth,
            Some("m"),
            Some(vehicle.environment.default_depth_m),
            (Some(0.0), Some(11_000.0)),
            "the depth of the straight run the FMU starts from",
        );
        add(
            &mut list,
            "depth_hold",
            Boolean,
            Parameter,
            Role::DepthHold,
            None,
            Some(1.0),
            any,
            "the depth autopilot holds the start depth with the stern planes (as `dorsal turn` does); false: the planes follow stern_planes_deg",
        );
    }
    let rudder = (Some(-limits.max_rudder_deg), Some(limits.max_rudder_deg));
    add(
        &mut list,
        "rudder_deg",
        Float64,
        Input,
        Role::Rudder,
        Some("deg"),
        Some(0.0),
        rudder,
        "the rudder's command (+ turns to starboard)",
    );
    if dof == Dof::Six {
        add(
            &mut list,
            "stern_planes_deg",
            Float64,
            Input,
            Role::SternPlanes,
            Some("deg"),
            Some(0.0),
            rudder,
            "the stern planes' command (+ pitches the bow down; ignored while depth_hold)",
        );
    }
    add(
        &mut list,
        "thrust_fraction",
        Float64,
        Input,
        Role::Thrust,
        Some("1"),
        Some(1.0),
        (Some(THRUST_FRACTION_RANGE.0), Some(THRUST_FRACTION_RANGE.1)),
        "the propeller's thrust and torque as a fraction of the cruise thrust",
    );
    let angle = (Some(-limits.max_dorsal_angle_deg), Some(limits.max_dorsal_angle_deg));
    add(
        &mut list,
        "dorsal_angle_deg",
        Float64,
        Input,
        Role::DorsalAngle,
        Some("deg"),
        Some(fin.angle_deg),
        angle,
        "the dorsal fin's angle",
    );
    add(
        &mut list,
        "dorsal_erected",
        Boolean,
        Input,
        Role::DorsalErected,
        None,
        Some(if fin.deployed { 1.0 } else { 0.0 }),
        any,
        "the dorsal fin erected (at the start: from the start; later: over the vehicle's deploy time)",
    );
    // The vehicle file's open bounds (`Vehicle::check_ranges`): an area and a span above 0, a sweep inside ±90°.
    for v in &mut list {
        v.open = match v.role {
            Role::DorsalArea | Role::DorsalSpan => (true, false),
            Role::DorsalSweep => (true, true),
            _ => (false, false),
        };
    }
    for (i, column) in columns.iter().enumerate().skip(1) {
        // The CSV's actual rudder angle shares its name with the rudder's input: as an output it is the actual one.
        let taken = list.iter().any(|v| v.name == *column);
        let (name, description) = match (taken, column.strip_suffix("_deg")) {
            (true, Some(stem)) => (
                format!("{stem}_actual_deg"),
                format!("the CSV's column {column}: the actual angle (after the servo's rate limit)"),
            ),
            _ => (column.clone(), "the CSV's column of the same name".to_string()),
        };
        add(
            &mut list,
            &name,
            Float64,
            Causality::Output,
            Role::Read(i),
            column_unit(column),
            None,
            any,
            &description,
        );
    }
    for &family in families {
        for &(axis, suffix) in wrench_axes(dof) {
            let name = format!("force_{}_{suffix}", family.key());
            let what = ["X", "Y", "Z", "K", "M", "N"][axis];
            add(
                &mut list,
                &name,
                Float64,
                Causality::Output,
                Role::Force(family, axis),
                column_unit(&name),
                None,
                any,
                &format!("the {} family's {what} about the body origin (body axes)", family.key()),
            );
        }
    }
    list
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_come_from_the_columns_suffixes() {
        assert_eq!(column_unit("x_m"), Some("m"));
        assert_eq!(column_unit("u_m_s"), Some("m/s"));
        assert_eq!(column_unit("r_deg_s"), Some("deg/s"));
        assert_eq!(column_unit("hull_X_n"), Some("N"));
        assert_eq!(column_unit("hull_N_nm"), Some("N.m"));
        assert_eq!(column_unit("fin_fraction"), None);
        for (name, unit) in [("x_m", "m"), ("r_deg_s", "deg/s"), ("rudder_Y_n", "N")] {
            assert!(UNITS.iter().any(|(u, _, _)| *u == unit), "{name}");
        }
    }

    #[test]
    fn value_references_are_the_list_order_and_names_unique() {
        let vehicle = Vehicle::preset("remus100-trakht2019").unwrap();
        let columns: Vec<String> = ["time_s", "x_m", "y_m"].map(String::from).to_vec();
        for dof in [Dof::Three, Dof::Six] {
            let vars = variables(&vehicle, dof, 1e-6, &columns, &Family::ALL);
            for (i, v) in vars.iter().enumerate() {
                assert_eq!(v.value_reference as usize, i);
            }
            let mut names: Vec<&str> = vars.iter().map(|v| v.name.as_str()).collect();
            names.sort_unstable();
            names.dedup();
            assert_eq!(names.len(), vars.len());
            assert_eq!(vars.iter().any(|v| v.name == "stern_planes_deg"), dof == Dof::Six);
        }
    }

    #[test]
    fn a_rudder_beyond_its_limit_or_nan_is_not_allowed() {
        let vehicle = Vehicle::preset("remus100-trakht2019").unwrap();
        let vars = variables(&vehicle, Dof::Three, 1e-6, &["time_s".to_string()], &[]);
        let rudder = vars.iter().find(|v| v.name == "rudder_deg").unwrap();
        let max = vehicle.limits.max_rudder_deg;
        assert!(rudder.allows(max) && rudder.allows(-max));
        assert!(!rudder.allows(max + 1e-9) && !rudder.allows(f64::NAN) && !rudder.allows(f64::INFINITY));
    }
}
