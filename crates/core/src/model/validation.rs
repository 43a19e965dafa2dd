//! A vehicle file's whole validation, which needs what is derived from it: its field ranges
//! (`Vehicle::check_ranges`, in the input data's own module), its `[coefficients]` overrides against the
//! coefficients the model derives, its `[uncertainty]` entries against the model's inputs, and (on loading) the
//! physical consistency checks that derive the model. The input data (`vehicle.rs`) imports none of these.

use super::coefficients::{not_overridable_reason, OVERRIDABLE};
use super::vehicle::{
    exact_number, preset_toml, short_number, DorsalOverride, ErectableFin, PlanformChange, Range, Vehicle,
    VehicleError, DEFAULT_PRESET,
};

impl Vehicle {
    /// Parses and validates a vehicle from TOML text. Its erectable fins are `[dorsal_fin]` and `[ventral_fin]`
    /// tables or a `[[fin]]` list ([`super::fin_list`]), whose errors name its entries.
    pub fn from_toml_str(text: &str) -> Result<Self, VehicleError> {
        // A `[[fin]]` section or a `fin = […]` key (the other files are read as they always were).
        let has_list = text.lines().any(|l| {
            let l = l.trim_start();
            l.starts_with("[[fin]]")
                || l.strip_prefix("fin")
                    .is_some_and(|rest| rest.trim_start().starts_with('='))
        });
        let (parsed, names) = if has_list {
            let table: toml::Table = toml::from_str(text).map_err(|e| VehicleError::Parse(e.to_string()))?;
            let (table, names) = super::fin_list::into_tables(table)?;
            (crate::toml_strict::from_table::<Vehicle>(table), names)
        } else {
            (crate::toml_strict::from_str::<Vehicle>(text), Default::default())
        };
        // One validation for both forms; a list's errors name its entries (`fin[1].x_m`).
        let checked = || -> Result<Vehicle, VehicleError> {
            let vehicle = parsed.map_err(VehicleError::Parse)?;
            vehicle.validate()?;
            super::consistency::check(&vehicle)?;
            Ok(vehicle)
        };
        checked().map_err(|e| names.rename(e))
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
    let tree = (!vehicle.uncertainty.is_empty()).then(|| serde_json::to_value(vehicle).expect("a vehicle serialises"));
    for (key, distribution) in &vehicle.uncertainty {
        let field = format!("uncertainty.{key}");
        if !super::inputs::is_known(tree.as_ref().expect("made for a non-empty table"), key) {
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
        if *self == DorsalOverride::default() {
            // Nothing to change: the vehicle as it is (checked when it was made).
            return Ok(vehicle.clone());
        }
        let mut out = vehicle.clone();
        let fin = &mut out.dorsal_fin;
        change_fin(
            fin,
            "dorsal_fin",
            self.x_m,
            self.area_m2,
            self.angle_deg,
            &self.planform,
        )?;
        if self.x_m.is_some() || self.area_m2.is_some() || self.angle_deg.is_some() || !self.planform.is_empty() {
            fin.deployed = true;
        }
        if self.retract {
            fin.deployed = false;
        }
        let v = &self.ventral;
        if v.remove {
            out.ventral_fin = None;
        } else if !v.is_empty() {
            // A vehicle without a ventral fin gets the dorsal's mirror image, erected (the tuna's equal pair).
            let mut ventral = out.ventral_fin.take().unwrap_or_else(|| ErectableFin {
                deployed: true,
                ..out.dorsal_fin.clone()
            });
            change_fin(&mut ventral, "ventral_fin", v.x_m, v.area_m2, v.angle_deg, &v.planform)?;
            if v.gives_fin() {
                ventral.deployed = true;
            }
            ventral.linked |= v.linked;
            out.ventral_fin = Some(ventral);
        }
        out.validate()?;
        super::consistency::check(&out)?;
        Ok(out)
    }
}

/// Applies one fin's changes (`table`: its vehicle-file table, for the messages): x, angle, sweep as given; the
/// area with at most one chord (the other follows from S = b·(c_r + c_t)/2), or chords and span alone (the area
/// follows).
fn change_fin(
    fin: &mut ErectableFin,
    table: &str,
    x_m: Option<f64>,
    area_m2: Option<f64>,
    angle_deg: Option<f64>,
    planform: &PlanformChange,
) -> Result<(), VehicleError> {
    if let Some(x) = x_m {
        fin.x_m = x;
    }
    if let Some(angle) = angle_deg {
        fin.angle_deg = angle;
    }
    if let Some(sweep) = planform.sweep_deg {
        fin.sweep_deg = sweep;
    }
    let now = fin.planform();
    let span = planform.span_m.unwrap_or(fin.span_m);
    match (area_m2, planform.root_chord_m, planform.tip_chord_m) {
        (Some(_), Some(_), Some(_)) => {
            return Err(VehicleError::Inconsistent {
                fields: format!("{table}.area_m2, {table}.root_chord, {table}.tip_chord"),
                reason: "the area, the root chord and the tip chord given together: with the span, two of them fix \
                         the third (S = b·(c_r + c_t)/2)"
                    .into(),
            })
        }
        (Some(area), None, None) => fin.area_m2 = area,
        (Some(area), Some(root), None) => {
            fin.area_m2 = area;
            fin.taper_ratio = (2.0 * area / span - root) / root;
        }
        (Some(area), None, Some(tip)) => {
            fin.area_m2 = area;
            fin.taper_ratio = tip / (2.0 * area / span - tip);
        }
        (None, root, tip) => {
            if root.is_some() || tip.is_some() || planform.span_m.is_some() {
                let (root, tip) = (root.unwrap_or(now.root_chord_m), tip.unwrap_or(now.tip_chord_m));
                fin.area_m2 = 0.5 * span * (root + tip);
                fin.taper_ratio = tip / root;
            }
        }
    }
    fin.span_m = span;
    Ok(())
}

/// Why a dorsal-fin override does not fit its vehicle, blaming what was given: the override's keywords are
/// `dorsal_x`, `dorsal_area` and `dorsal_angle` (the command line's `--dorsal-x`, …).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OverrideError {
    /// One given value is out of range or does not fit: `{keyword} {value}: {reason}`.
    #[error("{keyword} {value}: {reason}")]
    Given {
        /// The keyword of the value to blame.
        keyword: &'static str,
        /// The value as given.
        value: String,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// The fin's x given with its area: the range of x depends on the area's chord.
    #[error("dorsal_x {x} with dorsal_area {area}: out of range, allowed x {allowed} for this area")]
    XForArea {
        /// The x given (m).
        x: String,
        /// The area given (m²).
        area: String,
        /// The range of x for this area.
        allowed: String,
    },
    /// The vehicle file's own fin area has a chord that does not fit at the x given.
    #[error("the vehicle file's dorsal_fin.area_m2 {0}")]
    FileArea(String),
    /// The vehicle is out of range elsewhere.
    #[error(transparent)]
    Vehicle(VehicleError),
}

impl OverrideError {
    /// The message with each keyword written by `name` (the command line's flags: `dorsal_x` is `--dorsal-x`).
    pub fn message(&self, name: impl Fn(&str) -> String) -> String {
        match self {
            Self::Given { keyword, value, reason } => format!("{} {value}: {reason}", name(keyword)),
            Self::XForArea { x, area, allowed } => format!(
                "{} {x} with {} {area}: out of range, allowed x {allowed} for this area",
                name("dorsal_x"),
                name("dorsal_area")
            ),
            Self::FileArea(rest) => format!("the vehicle file's dorsal_fin.area_m2 {rest}"),
            Self::Vehicle(e) => e.to_string(),
        }
    }

    /// The keyword to blame, where a given value is.
    pub fn keyword(&self) -> Option<&'static str> {
        match self {
            Self::Given { keyword, .. } => Some(keyword),
            Self::XForArea { .. } => Some("dorsal_x"),
            Self::FileArea(_) | Self::Vehicle(_) => None,
        }
    }
}

impl DorsalOverride {
    /// [`DorsalOverride::apply`], a range error blamed on the value given ([`OverrideError`]).
    pub fn apply_given(&self, base: &Vehicle) -> Result<Vehicle, OverrideError> {
        self.apply(base).map_err(|e| self.blame(e, base))
    }

    /// The error of applying this override to `base`, blamed on what was given.
    fn blame(&self, e: VehicleError, base: &Vehicle) -> OverrideError {
        let chord_of = |area: f64| area / base.dorsal_fin.span_m;
        match &e {
            // A chord longer than the hull: the area given is to blame.
            VehicleError::Inconsistent { fields, reason }
                if fields.starts_with("dorsal_fin.area_m2") && self.area_m2.is_some() =>
            {
                OverrideError::Given {
                    keyword: "dorsal_area",
                    value: short_number(self.area_m2.unwrap_or_default()),
                    reason: reason.clone(),
                }
            }
            // The fin's x is checked against its chord (area/span): a larger area than the hull can carry makes
            // the x range empty, and the area is to blame when x was not given.
            VehicleError::OutOfRange { field, .. }
                if field == "dorsal_fin.x_m" && (self.x_m.is_none() || self.chord_exceeds_hull(base)) =>
            {
                let area = self.area_m2.unwrap_or(base.dorsal_fin.area_m2);
                let reason = format!(
                    "the fin's chord (area / span = {:.4} m) does not fit on the hull at x = {} m",
                    chord_of(area),
                    self.x_m.unwrap_or(base.dorsal_fin.x_m)
                );
                if self.area_m2.is_some() {
                    OverrideError::Given {
                        keyword: "dorsal_area",
                        value: area.to_string(),
                        reason,
                    }
                } else {
                    OverrideError::FileArea(format!("{area}: {reason}"))
                }
            }
            VehicleError::OutOfRange { field, value, allowed }
                if field == "dorsal_fin.x_m" && self.x_m.is_some() && self.area_m2.is_some() =>
            {
                OverrideError::XForArea {
                    x: exact_number(*value),
                    area: exact_number(self.area_m2.unwrap_or_default()),
                    allowed: allowed.clone(),
                }
            }
            VehicleError::OutOfRange { field, value, allowed } => {
                let Some(keyword) = self.keyword_of(field) else {
                    return OverrideError::Vehicle(e.clone());
                };
                // A taper is the chords' ratio: the chord given is blamed, with its own value.
                if field.ends_with(".taper_ratio") {
                    return OverrideError::Given {
                        keyword,
                        value: self.given(keyword).map_or_else(|| exact_number(*value), exact_number),
                        reason: format!(
                            "the tip chord must lie between 0 and the root chord: tip / root = {}, allowed [0, 1]",
                            short_number(*value)
                        ),
                    };
                }
                // An area a chord or the span set: that value is blamed, with the area it makes.
                if field.ends_with(".area_m2") && !keyword.ends_with("_area") {
                    return OverrideError::Given {
                        keyword,
                        value: self.given(keyword).map_or_else(|| exact_number(*value), exact_number),
                        reason: format!(
                            "makes the fin's area {} m², out of range, allowed {allowed}",
                            short_number(*value)
                        ),
                    };
                }
                OverrideError::Given {
                    keyword,
                    value: exact_number(*value),
                    reason: format!("out of range, allowed {allowed}"),
                }
            }
            VehicleError::Inconsistent { fields, reason } => {
                let blamed = fields.split(", ").find_map(|f| self.keyword_of(f));
                match blamed {
                    Some(keyword) => OverrideError::Given {
                        keyword,
                        value: self.given(keyword).map_or_else(String::new, exact_number),
                        reason: reason.clone(),
                    },
                    None => OverrideError::Vehicle(e),
                }
            }
            _ => OverrideError::Vehicle(e),
        }
    }

    /// The keyword of a vehicle-file field that this override gave a value for (`dorsal_fin.span_m` is
    /// `dorsal_span` where a span was given; a taper is blamed on the chord given).
    fn keyword_of(&self, field: &str) -> Option<&'static str> {
        let (table, name) = field.split_once('.')?;
        let keyword = match (table, name) {
            ("dorsal_fin", "x_m") => "dorsal_x",
            ("dorsal_fin", "area_m2") if self.area_m2.is_some() => "dorsal_area",
            // An area the chords or the span set: the chord, else the span, is blamed.
            ("dorsal_fin", "area_m2") if self.planform.root_chord_m.is_some() => "dorsal_root_chord",
            ("dorsal_fin", "area_m2") if self.planform.tip_chord_m.is_some() => "dorsal_tip_chord",
            ("dorsal_fin", "area_m2") if self.planform.span_m.is_some() => "dorsal_span",
            ("dorsal_fin", "area_m2") => "dorsal_area",
            ("dorsal_fin", "angle_deg") => "dorsal_angle",
            ("dorsal_fin", "span_m") => "dorsal_span",
            ("dorsal_fin", "sweep_deg") => "dorsal_sweep",
            ("dorsal_fin", "root_chord") => "dorsal_root_chord",
            ("dorsal_fin", "taper_ratio" | "tip_chord") if self.planform.tip_chord_m.is_some() => "dorsal_tip_chord",
            ("dorsal_fin", "taper_ratio") if self.planform.root_chord_m.is_some() => "dorsal_root_chord",
            ("dorsal_fin", "taper_ratio") => "dorsal_area",
            ("ventral_fin", "x_m") => "ventral_x",
            ("ventral_fin", "area_m2") if self.ventral.area_m2.is_some() => "ventral_area",
            ("ventral_fin", "area_m2") if self.ventral.planform.root_chord_m.is_some() => "ventral_root_chord",
            ("ventral_fin", "area_m2") if self.ventral.planform.tip_chord_m.is_some() => "ventral_tip_chord",
            ("ventral_fin", "area_m2") if self.ventral.planform.span_m.is_some() => "ventral_span",
            ("ventral_fin", "area_m2") => "ventral_area",
            ("ventral_fin", "angle_deg") => "ventral_angle",
            ("ventral_fin", "span_m") => "ventral_span",
            ("ventral_fin", "sweep_deg") => "ventral_sweep",
            ("ventral_fin", "root_chord") => "ventral_root_chord",
            ("ventral_fin", "taper_ratio" | "tip_chord") if self.ventral.planform.tip_chord_m.is_some() => {
                "ventral_tip_chord"
            }
            ("ventral_fin", "taper_ratio") if self.ventral.planform.root_chord_m.is_some() => "ventral_root_chord",
            ("ventral_fin", "taper_ratio") => "ventral_area",
            _ => return None,
        };
        self.given(keyword).is_some().then_some(keyword)
    }

    /// The value given for `keyword`.
    fn given(&self, keyword: &str) -> Option<f64> {
        let (d, v) = (&self.planform, &self.ventral);
        match keyword {
            "dorsal_x" => self.x_m,
            "dorsal_area" => self.area_m2,
            "dorsal_angle" => self.angle_deg,
            "dorsal_span" => d.span_m,
            "dorsal_root_chord" => d.root_chord_m,
            "dorsal_tip_chord" => d.tip_chord_m,
            "dorsal_sweep" => d.sweep_deg,
            "ventral_x" => v.x_m,
            "ventral_area" => v.area_m2,
            "ventral_angle" => v.angle_deg,
            "ventral_span" => v.planform.span_m,
            "ventral_root_chord" => v.planform.root_chord_m,
            "ventral_tip_chord" => v.planform.tip_chord_m,
            "ventral_sweep" => v.planform.sweep_deg,
            _ => None,
        }
    }

    /// Whether the fin's chord (area / span) is longer than the stretch of hull the strip integrals cover.
    fn chord_exceeds_hull(&self, base: &Vehicle) -> bool {
        let area = self.area_m2.unwrap_or(base.dorsal_fin.area_m2);
        area / base.dorsal_fin.span_m >= base.stations.nose_tip_x_m - base.stations.tail_end_x_m
    }
}
