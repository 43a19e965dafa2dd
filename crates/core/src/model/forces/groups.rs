//! The force families grouped as the thesis's free-body diagrams (Figs. 16–21): the groups of the steady force
//! balance, the CSV's load columns, the report and the lab. Every family names one group (tested), so none
//! vanishes from them.

use super::{Family, ForceBreakdown, Wrench};

/// The thesis's force groups, in display order: rudder, dorsal fin, drag (axial + cross-flow), hydrodynamic
/// (body lift + added mass / Munk), gyroscopic, propulsion; then the stern planes and hydrostatics, which close the
/// balance (in 3-DOF the stern planes add only their skin drag to X, and hydrostatics nothing); then the ventral
/// fin, where the vehicle has one, and the waves (Froude–Krylov + diffraction), where the sea is not calm. Each
/// family names its own ([`Family::group`]).
pub const GROUP_NAMES: [&str; 10] = [
    "rudder",
    "dorsal_fin",
    "drag",
    "hydrodynamic",
    "gyroscopic",
    "propulsion",
    "stern_planes",
    "hydrostatics",
    "ventral_fin",
    "waves",
];

/// The groups of one breakdown: each group's name and wrench, the ventral fin's only where the vehicle has one, the
/// waves' only in waves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Groups {
    sums: [(&'static str, Wrench); GROUP_NAMES.len()],
    len: usize,
}

impl std::ops::Deref for Groups {
    type Target = [(&'static str, Wrench)];

    fn deref(&self) -> &Self::Target {
        &self.sums[..self.len]
    }
}

impl<'a> IntoIterator for &'a Groups {
    type Item = &'a (&'static str, Wrench);
    type IntoIter = std::slice::Iter<'a, (&'static str, Wrench)>;

    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

impl IntoIterator for Groups {
    type Item = (&'static str, Wrench);
    type IntoIter = std::iter::Take<std::array::IntoIter<(&'static str, Wrench), { GROUP_NAMES.len() }>>;

    fn into_iter(self) -> Self::IntoIter {
        self.sums.into_iter().take(self.len)
    }
}

/// Each group's wrench: the sum of its families', added in [`Family::ALL`]'s order (the ventral fin's group only
/// where the vehicle has one, the waves' only in waves).
pub fn grouped(breakdown: &ForceBreakdown) -> Groups {
    let mut sums = GROUP_NAMES.map(|name| (name, Wrench::zeros()));
    for (f, wrench) in breakdown.wrenches.iter().enumerate() {
        sums[GROUP_OF[f]].1 += wrench;
    }
    // The two groups a breakdown may lack are the last two (tested): the kept groups are a prefix, but for the
    // waves' group shown without the ventral fin's, which moves down one place.
    let len = match (breakdown.has_ventral_fin, breakdown.has_waves) {
        (true, true) => GROUP_NAMES.len(),
        (true, false) => VENTRAL_FIN_GROUP + 1,
        (false, true) => {
            sums[VENTRAL_FIN_GROUP] = sums[WAVES_GROUP];
            VENTRAL_FIN_GROUP + 1
        }
        (false, false) => VENTRAL_FIN_GROUP,
    };
    Groups { sums, len }
}

/// The place of the ventral fin's group in [`GROUP_NAMES`]: the last but one.
const VENTRAL_FIN_GROUP: usize = group_index(Family::VentralFin);

/// The place of the waves' group in [`GROUP_NAMES`]: the last.
const WAVES_GROUP: usize = group_index(Family::FroudeKrylov);

const _: () = assert!(VENTRAL_FIN_GROUP == GROUP_NAMES.len() - 2 && WAVES_GROUP == GROUP_NAMES.len() - 1);

/// The place of each family's group in [`GROUP_NAMES`], in [`Family::ALL`]'s order.
const GROUP_OF: [usize; Family::COUNT] = {
    let mut table = [0; Family::COUNT];
    let mut f = 0;
    while f < Family::COUNT {
        table[f] = group_index(Family::ALL[f]);
        f += 1;
    }
    table
};

/// The place of `family`'s group in [`GROUP_NAMES`].
const fn group_index(family: Family) -> usize {
    let group = family.group().as_bytes();
    let mut g = 0;
    while g < GROUP_NAMES.len() {
        if same(GROUP_NAMES[g].as_bytes(), group) {
            return g;
        }
        g += 1;
    }
    panic!("a family's group is one of GROUP_NAMES")
}

/// Whether two byte strings are equal (in a `const fn`).
const fn same(a: &[u8], b: &[u8]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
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
            has_ventral_fin: true,
            has_waves: true,
        };
        for (i, w) in breakdown.wrenches.iter_mut().enumerate() {
            w[i % 6] = (i + 1) as f64;
        }
        let total: Wrench = grouped(&breakdown).iter().map(|(_, w)| *w).sum();
        let expected: Wrench = breakdown.wrenches.iter().sum();
        assert_eq!(total, expected);
        assert_eq!(breakdown.total(), expected);
        assert_eq!(grouped(&breakdown).last().unwrap().0, "waves");
        // Without waves or a ventral fin their groups are not shown, and the others keep their order.
        breakdown.has_waves = false;
        breakdown.has_ventral_fin = false;
        let names: Vec<&str> = grouped(&breakdown).iter().map(|g| g.0).collect();
        assert_eq!(names, GROUP_NAMES[..8]);
        // Waves without a ventral fin: the waves' group follows the hydrostatics, its sum kept.
        breakdown.has_waves = true;
        let groups = grouped(&breakdown);
        let names: Vec<&str> = groups.iter().map(|g| g.0).collect();
        assert_eq!(names, [&GROUP_NAMES[..8], &["waves"][..]].concat());
        let waves = breakdown.wrenches[Family::COUNT - 2] + breakdown.wrenches[Family::COUNT - 1];
        assert_eq!(groups.last().unwrap().1, Wrench::zeros() + waves);
        // A ventral fin in a calm sea: every group but the waves'.
        breakdown.has_waves = false;
        breakdown.has_ventral_fin = true;
        let names: Vec<&str> = grouped(&breakdown).iter().map(|g| g.0).collect();
        assert_eq!(names, GROUP_NAMES[..9]);
    }
}
