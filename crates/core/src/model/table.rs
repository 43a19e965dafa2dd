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
    let c = &model.coefficients;
    let a = &c.added_mass;
    // A published-table model reports its table's cross-flow coefficients instead of the strip reductions.
    let mut d = c.drag_reductions;
    if let Some(t) = &c.published_table {
        (d.yvv, d.yrr, d.nvv, d.nrr) = (t.Yvv, t.Yrr, t.Nvv, t.Nrr);
        (d.zww, d.zqq, d.mww, d.mqq) = (t.Zww, t.Zqq, t.Mww, t.Mqq);
    }
    let e = |key, description, value, unit, prestero| Entry {
        key,
        description,
        value,
        unit,
        prestero,
    };
    vec![
        e(
            "Xudot",
            "axial added mass Xu̇ (spheroid, eq. 25–28)",
            a.x_udot,
            "kg",
            Some(-0.93),
        ),
        e(
            "Yvdot",
            "sway added mass Yv̇ (strip theory, eq. 22)",
            a.y_vdot,
            "kg",
            Some(-35.5),
        ),
        e("Zwdot", "heave added mass Zẇ", a.z_wdot, "kg", Some(-35.5)),
        e(
            "Yrdot",
            "Yṙ = −∫x·m_a dx (sign per model option)",
            a.y_rdot,
            "kg·m/rad",
            Some(1.93),
        ),
        e("Nvdot", "Nv̇ = Yṙ", a.n_vdot, "kg·m", Some(1.93)),
        e(
            "Zqdot",
            "Zq̇ = +∫x·m_a dx (sign per model option)",
            a.z_qdot,
            "kg·m/rad",
            Some(-1.93),
        ),
        e("Mwdot", "Mẇ = Zq̇", a.m_wdot, "kg·m", Some(-1.93)),
        e("Mqdot", "Mq̇ = −∫x²·m_a dx", a.m_qdot, "kg·m²/rad", Some(-4.88)),
        e("Nrdot", "Nṙ = −∫x²·m_a dx", a.n_rdot, "kg·m²/rad", Some(-4.88)),
        e(
            "Kpdot",
            "roll added inertia Kṗ (eq. 24)",
            a.k_pdot,
            "kg·m²/rad",
            Some(-0.0141),
        ),
        e(
            "Yvdot_hull",
            "Yv̇ of the hull alone (Munk terms)",
            a.y_vdot_hull,
            "kg",
            None,
        ),
        e("Xuu", "axial drag Xuu = −½ρ·Cd·Af (eq. 34)", c.xuu, "kg/m", Some(-1.62)),
        e(
            "Yuv_body",
            "Hoerner body lift Yuv_b (eq. 48–50)",
            c.yuv_body,
            "kg/m",
            None,
        ),
        e("Zuw_body", "Hoerner body lift Zuw_b", c.zuw_body, "kg/m", None),
        e("x_cp", "body-lift centre of pressure (eq. 51)", c.x_cp_m, "m", None),
        e("Nuv_body", "body-lift moment x_cp·Yuv_b", c.nuv_body(), "kg", None),
        e("Muw_body", "body-lift moment −x_cp·Zuw_b", c.muw_body(), "kg", None),
        e(
            "Nuv_munk",
            "Munk moment −(Xu̇ − Yv̇) (eq. 32)",
            c.nuv_munk,
            "kg",
            Some(-34.6),
        ),
        e("Muw_munk", "Munk moment −(Zẇ − Xu̇)", c.muw_munk, "kg", Some(34.6)),
        e(
            "Yvv",
            "cross-flow drag, pure sway (eq. 35)",
            d.yvv,
            "kg/m",
            Some(-131.0),
        ),
        e("Yrr", "cross-flow drag, pure yaw", d.yrr, "kg·m/rad²", Some(0.632)),
        e("Nvv", "cross-flow yaw moment, pure sway", d.nvv, "kg", Some(-3.18)),
        e(
            "Nrr",
            "cross-flow yaw moment, pure yaw",
            d.nrr,
            "kg·m²/rad²",
            Some(-94.0),
        ),
        e("Zww", "cross-flow drag, pure heave", d.zww, "kg/m", Some(-131.0)),
        e("Zqq", "cross-flow drag, pure pitch", d.zqq, "kg·m/rad²", Some(-0.632)),
        e("Mww", "cross-flow pitch moment, pure heave", d.mww, "kg", Some(3.18)),
        e(
            "Mqq",
            "cross-flow pitch moment, pure pitch",
            d.mqq,
            "kg·m²/rad²",
            Some(-188.0),
        ),
        e(
            "Kpp",
            "roll drag −2ρ·Cdf·S·r_mean³ (eq. 38–40)",
            c.kpp,
            "kg·m²/rad²",
            Some(-0.130),
        ),
        e("X_prop", "thrust −Xuu·u_c² (eq. 84)", c.x_prop_n, "N", Some(3.86)),
        e(
            "K_prop",
            "propeller torque z_G·W·sin φ_ss (eq. 85)",
            c.k_prop_nm,
            "N·m",
            Some(-0.543),
        ),
        e(
            "fin_aspect_ratio",
            "rudder effective aspect ratio 2b²/S (eq. 62)",
            c.rudder.aspect_ratio,
            "",
            Some(2.21),
        ),
        e(
            "fin_lift_slope",
            "rudder lift slope CLα (eq. 61)",
            c.rudder.lift_slope_per_rad,
            "1/rad",
            Some(3.12),
        ),
        e("plan_area", "hull plan area ∫2R dx", c.plan_area_m2, "m²", Some(0.226)),
        e("volume", "hull volume ∫πR² dx", c.volume_m3, "m³", None),
        e(
            "frontal_area",
            "frontal area πR_max²",
            c.frontal_area_m2,
            "m²",
            Some(0.0285),
        ),
        e("mass", "mass W/g", c.mass_kg, "kg", Some(30.51)),
        e(
            "ellipsoid_a",
            "fitted spheroid semi-major axis (Fig. 7)",
            a.ellipsoid.semi_major_m,
            "m",
            None,
        ),
        e(
            "ellipsoid_b",
            "fitted spheroid semi-minor axis",
            a.ellipsoid.semi_minor_m,
            "m",
            None,
        ),
        e("ellipsoid_e", "eccentricity used for Xu̇", a.eccentricity, "", None),
        e(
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
}

impl CoefficientValues {
    /// The coefficients of `model`, built from `vehicle`.
    pub fn of(model: &Model, vehicle: &crate::model::vehicle::Vehicle) -> Self {
        Self {
            values: coefficient_table(model).iter().map(|e| (e.key, e.value)).collect(),
            overridden: vehicle.coefficients.keys().cloned().collect(),
        }
    }
}
