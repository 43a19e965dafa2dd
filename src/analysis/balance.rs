//! The steady force balance grouped as the thesis's free-body diagrams (Figs. 16–21).

use crate::model::forces::{Family, ForceBreakdown, Wrench};

/// The thesis's force groups, in display order: rudder, dorsal fin, drag (axial + cross-flow), hydrodynamic
/// (body lift + added mass / Munk), gyroscopic, propulsion; then the stern planes and hydrostatics, which close the
/// balance (in 3-DOF the stern planes add only their skin drag to X, and hydrostatics nothing).
pub const GROUPS: [(&str, &[Family]); 8] = [
    ("rudder", &[Family::Rudder]),
    ("dorsal_fin", &[Family::DorsalFin]),
    ("drag", &[Family::AxialDrag, Family::CrossflowDrag]),
    ("hydrodynamic", &[Family::BodyLift, Family::AddedMass]),
    ("gyroscopic", &[Family::Gyroscopic]),
    ("propulsion", &[Family::Propulsion]),
    ("stern_planes", &[Family::SternPlanes]),
    ("hydrostatics", &[Family::Hydrostatics]),
];

/// Each group's wrench.
pub fn grouped(breakdown: &ForceBreakdown) -> Vec<(&'static str, Wrench)> {
    GROUPS
        .iter()
        .map(|(name, families)| (*name, families.iter().map(|&f| breakdown.get(f)).sum()))
        .collect()
}
