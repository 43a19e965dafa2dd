//! Prestero's (2001) published table of combined coefficients, as a vehicle file holds it (input data only; the
//! forces that use it are [`crate::model::forces::table`]'s).

use serde::{Deserialize, Serialize};

/// Prestero's combined coefficients, with his names and signs (SI; per rad for angles).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct PublishedTable {
    /// Xwq (kg/rad), added mass.
    pub Xwq: f64,
    /// Xqq (kg·m/rad), added mass.
    pub Xqq: f64,
    /// Xvr (kg/rad), added mass.
    pub Xvr: f64,
    /// Xrr (kg·m/rad), added mass.
    pub Xrr: f64,
    /// Yvv (kg/m), cross-flow drag.
    pub Yvv: f64,
    /// Yrr (kg·m/rad²), cross-flow drag.
    pub Yrr: f64,
    /// Yuv (kg/m), body and fin lift.
    pub Yuv: f64,
    /// Yur (kg/rad), added mass and fin lift.
    pub Yur: f64,
    /// Ywp (kg/rad), added mass.
    pub Ywp: f64,
    /// Ypq (kg·m/rad), added mass.
    pub Ypq: f64,
    /// Yuudr (kg/(m·rad)), rudder lift (his δr sense).
    pub Yuudr: f64,
    /// Zww (kg/m), cross-flow drag.
    pub Zww: f64,
    /// Zqq (kg·m/rad²), cross-flow drag.
    pub Zqq: f64,
    /// Zuw (kg/m), body and fin lift.
    pub Zuw: f64,
    /// Zuq (kg/rad), added mass and fin lift.
    pub Zuq: f64,
    /// Zvp (kg/rad), added mass.
    pub Zvp: f64,
    /// Zrp (kg/rad), added mass.
    pub Zrp: f64,
    /// Zuuds (kg/(m·rad)), stern-plane lift.
    pub Zuuds: f64,
    /// Mww (kg), cross-flow drag.
    pub Mww: f64,
    /// Mqq (kg·m²/rad²), cross-flow drag.
    pub Mqq: f64,
    /// Muw (kg), Munk, body and fin lift.
    pub Muw: f64,
    /// Muq (kg·m/rad), added mass and fin lift.
    pub Muq: f64,
    /// Mvp (kg·m/rad), added mass.
    pub Mvp: f64,
    /// Mrp (kg·m²/rad²), added mass.
    pub Mrp: f64,
    /// Muuds (kg/rad), stern-plane lift moment.
    pub Muuds: f64,
    /// Nvv (kg), cross-flow drag.
    pub Nvv: f64,
    /// Nrr (kg·m²/rad²), cross-flow drag.
    pub Nrr: f64,
    /// Nuv (kg), Munk, body and fin lift.
    pub Nuv: f64,
    /// Nur (kg·m/rad), added mass and fin lift.
    pub Nur: f64,
    /// Nwp (kg·m/rad), added mass.
    pub Nwp: f64,
    /// Npq (kg·m²/rad²), added mass.
    pub Npq: f64,
    /// Nuudr (kg/rad), rudder lift moment (his δr sense).
    pub Nuudr: f64,
}
