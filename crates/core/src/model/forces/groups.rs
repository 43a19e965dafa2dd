//! The force families grouped as the thesis's free-body diagrams (Figs. 16–21): the groups of the steady force
//! balance, the CSV's load columns, the report and the lab. Every family is in exactly one group (tested), so
//! none vanishes from them.

use super::{Family, ForceBreakdown, Wrench};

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_family_is_in_exactly_one_group() {
        for family in Family::ALL {
            let groups: Vec<&str> = GROUPS
                .iter()
                .filter(|(_, families)| families.contains(&family))
                .map(|(name, _)| *name)
                .collect();
            assert_eq!(groups.len(), 1, "{family:?} is in the groups {groups:?}");
        }
        let listed: usize = GROUPS.iter().map(|(_, families)| families.len()).sum();
        assert_eq!(listed, Family::COUNT, "a family is listed twice");
    }

    #[test]
    fn the_groups_sum_to_the_total() {
        let mut breakdown = ForceBreakdown {
            wrenches: [Wrench::zeros(); Family::COUNT],
        };
        for (i, w) in breakdown.wrenches.iter_mut().enumerate() {
            w[i % 6] = (i + 1) as f64;
        }
        let total: Wrench = grouped(&breakdown).iter().map(|(_, w)| *w).sum();
        let expected: Wrench = breakdown.wrenches.iter().sum();
        assert_eq!(total, expected);
    }
}
