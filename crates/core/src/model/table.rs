//! The derived coefficients as a table with units and Prestero's published values, for `dorsal coeffs`, the
//! report, the recordings and the viewer.

use super::motion::Model;

/// One row of the coefficient table.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Stable key (also the JSON key of `dorsal coeffs --json`).
    pub key: &'static str,
    /// What it is.
    pub description: &'static str,
    /// The derived value (SI; angles in rad).
    pub value: f64,
    /// Its unit.
    pub unit: &'static str,
    /// Prestero's (2001) published value, where one exists (known typos corrected, see the parameters note).
    pub prestero: Option<f64>,
}

/// Every derived coefficient of a model, in a fixed order.
pub fn coefficient_table(model: &Model) -> Vec<Entry> {
    [
        added_mass_entries(model),
        body_entries(model),
        cross_flow_entries(model),
        propulsion_and_fins_entries(model),
        geometry_entries(model),
    ]
    .concat()
}

/// The cross-flow drag coefficients a model reports: a published-table model its table's instead of the strip
/// reductions.
fn cross_flow(model: &Model) -> super::coefficients::DragReductions {
    let c = &model.coefficients;
    let mut d = c.drag_reductions;
    if let Some(t) = &c.published_table {
        (d.yvv, d.yrr, d.nvv, d.nrr) = (t.Yvv, t.Yrr, t.Nvv, t.Nrr);
        (d.zww, d.zqq, d.mww, d.mqq) = (t.Zww, t.Zqq, t.Mww, t.Mqq);
    }
    d
}

/// One row.
fn entry(key: &'static str, description: &'static str, value: f64, unit: &'static str, prestero: Option<f64>) -> Entry {
    Entry {
        key,
        description,
        value,
        unit,
        prestero,
    }
}

/// The added masses and inertias (strip theory and the fitted spheroid, eq. 22–28).
fn added_mass_entries(model: &Model) -> Vec<Entry> {
    let c = &model.coefficients;
    let a = &c.added_mass;
    vec![
        entry(
            "Xudot",
            "axial added mass Xu̇ (spheroid, eq. 25–28)",
            a.x_udot,
            "kg",
            Some(-0.93),
        ),
        entry(
            "Yvdot",
            "sway added mass Yv̇ (strip theory, eq. 22)",
            a.y_vdot,
            "kg",
            Some(-35.5),
        ),
        entry("Zwdot", "heave added mass Zẇ", a.z_wdot, "kg", Some(-35.5)),
        entry(
            "Yrdot",
            "Yṙ = −∫x·m_a dx (sign per model option)",
            a.y_rdot,
            "kg·m/rad",
            Some(1.93),
        ),
        entry("Nvdot", "Nv̇ = Yṙ", a.n_vdot, "kg·m", Some(1.93)),
        entry(
            "Zqdot",
            "Zq̇ = +∫x·m_a dx (sign per model option)",
            a.z_qdot,
            "kg·m/rad",
            Some(-1.93),
        ),
        entry("Mwdot", "Mẇ = Zq̇", a.m_wdot, "kg·m", Some(-1.93)),
        entry("Mqdot", "Mq̇ = −∫x²·m_a dx", a.m_qdot, "kg·m²/rad", Some(-4.88)),
        entry("Nrdot", "Nṙ = −∫x²·m_a dx", a.n_rdot, "kg·m²/rad", Some(-4.88)),
        entry(
            "Kpdot",
            "roll added inertia Kṗ (eq. 24)",
            a.k_pdot,
            "kg·m²/rad",
            Some(-0.0141),
        ),
        entry(
            "Yvdot_hull",
            "Yv̇ of the hull alone (Munk terms)",
            a.y_vdot_hull,
            "kg",
            None,
        ),
    ]
}

/// The hull's axial drag, body lift and Munk moments (eq. 29–38).
fn body_entries(model: &Model) -> Vec<Entry> {
    let c = &model.coefficients;
    vec![
        entry("Xuu", "axial drag Xuu = −½ρ·Cd·Af (eq. 34)", c.xuu, "kg/m", Some(-1.62)),
        entry(
            "Yuv_body",
            "Hoerner body lift Yuv_b (eq. 48–50)",
            c.yuv_body,
            "kg/m",
            None,
        ),
        entry("Zuw_body", "Hoerner body lift Zuw_b", c.zuw_body, "kg/m", None),
        entry("x_cp", "body-lift centre of pressure (eq. 51)", c.x_cp_m, "m", None),
        entry("Nuv_body", "body-lift moment x_cp·Yuv_b", c.nuv_body(), "kg", None),
        entry("Muw_body", "body-lift moment −x_cp·Zuw_b", c.muw_body(), "kg", None),
        entry(
            "Nuv_munk",
            "Munk moment −(Xu̇ − Yv̇) (eq. 32)",
            c.nuv_munk,
            "kg",
            Some(-34.6),
        ),
        entry("Muw_munk", "Munk moment −(Zẇ − Xu̇)", c.muw_munk, "kg", Some(34.6)),
    ]
}

/// The cross-flow drag coefficients (strip reductions, or a published table's).
fn cross_flow_entries(model: &Model) -> Vec<Entry> {
    let c = &model.coefficients;
    let d = cross_flow(model);
    vec![
        entry(
            "Yvv",
            "cross-flow drag, pure sway (eq. 35)",
            d.yvv,
            "kg/m",
            Some(-131.0),
        ),
        entry("Yrr", "cross-flow drag, pure yaw", d.yrr, "kg·m/rad²", Some(0.632)),
        entry("Nvv", "cross-flow yaw moment, pure sway", d.nvv, "kg", Some(-3.18)),
        entry(
            "Nrr",
            "cross-flow yaw moment, pure yaw",
            d.nrr,
            "kg·m²/rad²",
            Some(-94.0),
        ),
        entry("Zww", "cross-flow drag, pure heave", d.zww, "kg/m", Some(-131.0)),
        entry("Zqq", "cross-flow drag, pure pitch", d.zqq, "kg·m/rad²", Some(-0.632)),
        entry("Mww", "cross-flow pitch moment, pure heave", d.mww, "kg", Some(3.18)),
        entry(
            "Mqq",
            "cross-flow pitch moment, pure pitch",
            d.mqq,
            "kg·m²/rad²",
            Some(-188.0),
        ),
        entry(
            "Kpp",
            "roll drag −2ρ·Cdf·S·r_mean³ (eq. 38–40)",
            c.kpp,
            "kg·m²/rad²",
            Some(-0.130),
        ),
    ]
}

/// The propeller and the fins' lift.
fn propulsion_and_fins_entries(model: &Model) -> Vec<Entry> {
    let c = &model.coefficients;
    vec![
        entry("X_prop", "thrust −Xuu·u_c² (eq. 84)", c.x_prop_n, "N", Some(3.86)),
        entry(
            "K_prop",
            "propeller torque z_G·W·sin φ_ss (eq. 85)",
            c.k_prop_nm,
            "N·m",
            Some(-0.543),
        ),
        entry(
            "fin_aspect_ratio",
            "rudder effective aspect ratio 2b²/S (eq. 62)",
            c.rudder.aspect_ratio,
            "",
            Some(2.21),
        ),
        entry(
            "fin_lift_slope",
            "rudder lift slope CLα (eq. 61)",
            c.rudder.lift_slope_per_rad,
            "1/rad",
            Some(3.12),
        ),
    ]
}

/// The geometry, mass and the straight run.
fn geometry_entries(model: &Model) -> Vec<Entry> {
    let c = &model.coefficients;
    let a = &c.added_mass;
    vec![
        entry("plan_area", "hull plan area ∫2R dx", c.plan_area_m2, "m²", Some(0.226)),
        entry("volume", "hull volume ∫πR² dx", c.volume_m3, "m³", None),
        entry(
            "frontal_area",
            "frontal area πR_max²",
            c.frontal_area_m2,
            "m²",
            Some(0.0285),
        ),
        entry("mass", "mass W/g", c.mass_kg, "kg", Some(30.51)),
        entry(
            "ellipsoid_a",
            "fitted spheroid semi-major axis (Fig. 7)",
            a.ellipsoid.semi_major_m,
            "m",
            None,
        ),
        entry(
            "ellipsoid_b",
            "fitted spheroid semi-minor axis",
            a.ellipsoid.semi_minor_m,
            "m",
            None,
        ),
        entry("ellipsoid_e", "eccentricity used for Xu̇", a.eccentricity, "", None),
        entry(
            "steady_speed",
            "zero-rudder straight-run speed",
            model.steady_speed_m_s(),
            "m/s",
            None,
        ),
    ]
}

/// What `dorsal coeffs --json` prints: every derived coefficient by its key (SI, angles in rad), and the names a
/// vehicle file's `[coefficients]` table overrode (their values above are the overridden ones).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CoefficientValues {
    /// Each coefficient's value by its [`Entry::key`].
    #[serde(flatten)]
    pub values: std::collections::BTreeMap<&'static str, f64>,
    /// The keys the vehicle file overrode.
    pub overridden: Vec<String>,
    /// The erectable fins (the dorsal, then the ventral where the vehicle has one), erected or not.
    pub fins: Vec<FinEntry>,
}

/// One erectable fin's planform and lift as `dorsal coeffs --json` lists it under `fins`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FinEntry {
    /// The fin's table and force family: `dorsal_fin` or `ventral_fin`.
    pub name: &'static str,
    /// Whether it is erected.
    pub erected: bool,
    /// Span b from the hull to the tip (m).
    pub span_m: f64,
    /// Planform area S (m²).
    pub area_m2: f64,
    /// Root chord c_r (m).
    pub root_chord_m: f64,
    /// Tip chord c_t (m).
    pub tip_chord_m: f64,
    /// Quarter-chord sweep Λ (deg).
    pub sweep_deg: f64,
    /// Mean aerodynamic chord c̄ (m).
    pub mean_chord_m: f64,
    /// Effective aspect ratio 2b²/S (eq. 62).
    pub aspect_ratio: f64,
    /// Lift slope CLα (1/rad; eq. 61 with the sweep factor, `model::fin::Planform::lift_slope_per_rad`).
    pub lift_slope: f64,
    /// Body x of the centre of pressure, the mean aerodynamic chord's quarter-chord point (m).
    pub x_cp_m: f64,
    /// Body z of the centre of pressure (m; negative above the axis, z down).
    pub z_cp_m: f64,
}

impl FinEntry {
    /// The entries of `vehicle`'s erectable fins.
    pub fn of(vehicle: &crate::model::vehicle::Vehicle) -> Vec<Self> {
        let dorsal = Some(("dorsal_fin", &vehicle.dorsal_fin, false));
        let ventral = vehicle.ventral_fin.as_ref().map(|fin| ("ventral_fin", fin, true));
        dorsal
            .into_iter()
            .chain(ventral)
            .map(|(name, fin, below)| {
                let planform = fin.planform();
                let surface = crate::model::coefficients::fin_surface(vehicle, fin, below);
                let erected = match name {
                    "dorsal_fin" => fin.deployed,
                    _ => vehicle.erected_ventral_fin().is_some(),
                };
                Self {
                    name,
                    erected,
                    span_m: planform.span_m,
                    area_m2: planform.area_m2,
                    root_chord_m: planform.root_chord_m,
                    tip_chord_m: planform.tip_chord_m,
                    sweep_deg: fin.sweep_deg,
                    mean_chord_m: planform.mean_aerodynamic_chord_m(),
                    aspect_ratio: surface.surface.aspect_ratio,
                    lift_slope: surface.surface.lift_slope_per_rad,
                    x_cp_m: surface.surface.x_m,
                    z_cp_m: surface.z_m,
                }
            })
            .collect()
    }
}

impl CoefficientValues {
    /// The coefficients of `model`, built from `vehicle`.
    pub fn of(model: &Model, vehicle: &crate::model::vehicle::Vehicle) -> Self {
        Self {
            values: coefficient_table(model).iter().map(|e| (e.key, e.value)).collect(),
            overridden: vehicle.coefficients.keys().cloned().collect(),
            fins: FinEntry::of(vehicle),
        }
    }
}
