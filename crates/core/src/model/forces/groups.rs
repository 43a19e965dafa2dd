//! The force families grouped as the thesis's free-body diagrams (Figs. 16–21): the groups of the steady force
//! balance, the CSV's load columns, the report and the lab. Every family names one group (tested), so none
//! vanishes from them.

use super::{Family, ForceBreakdown, Wrench};

/// The thesis's force groups, in display order: rudder, dorsal fin, drag (axial + cross-flow), hydrodynamic
/// (body lift + added mass / Munk), gyroscopic, propulsion; then the stern planes and hydrostatics, which close the
/// balance (in 3-DOF the stern planes add only their skin drag to X, and hydrostatics nothing). Each family names
/// its own ([`Family::group`]).
pub const GROUP_NAMES: [&str; 8] = [
    "rudder",
    "dorsal_fin",
    "drag",
    "hydrodynamic",
    "gyroscopic",
    "propulsion",
    "stern_planes",
    "hydrostatics",
];

/// Each group's wrench: the sum of its families'.
pub fn grouped(breakdown: &ForceBreakdown) -> Vec<(&'static str, Wrench)> {
    GROUP_NAMES
        .iter()
        .map(|name| {
            let families = Family::ALL.into_iter().filter(|f| f.group() == *name);
            (*name, families.map(|f| breakdown.get(f)).sum())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_family_is_in_a_group_and_every_group_has_a_family() {
        for family in Family::ALL {
            assert!(
                GROUP_NAMES.contains(&family.group()),
                "{family:?}'s group {}",
                family.group()
            );
        }
        for name in GROUP_NAMES {
            assert!(
                Family::ALL.iter().any(|f| f.group() == name),
                "group {name} has no family"
            );
        }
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
