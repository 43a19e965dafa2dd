//! External and inertial force families acting on the vehicle, one function per family (thesis eq. 86–96),
//! gathered into a named breakdown that later layers show.
//!
//! Every family returns a [`Wrench`] (X, Y, Z in N; K, M, N in N·m) in the body frame, as it appears on the
//! right-hand side M·ν̇ = Σ families; the acceleration terms of the rigid body and the added mass are in the
//! mass matrix (see `motion`).

pub mod added_mass;
pub mod body_lift;
pub mod drag;
pub mod fins;
pub mod groups;
pub mod hydrostatics;
pub mod kinematics;
pub mod propulsion;
pub mod rigid_body;
pub mod table;

use serde::Serialize;

use super::coefficients::Coefficients;

pub use kinematics::{wrench, Kinematics, Wrench};

/// Control-surface angles (rad), signs as in [`crate::model::conventions`], and the propeller's thrust.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Controls {
    /// Rudder angle δr (rad).
    pub rudder_rad: f64,
    /// Stern-plane angle δs (rad).
    pub stern_plane_rad: f64,
    /// Dorsal-fin angle δd (rad); ignored when the fin is retracted.
    pub dorsal_rad: f64,
    /// The propeller's thrust and torque as a fraction of the vehicle file's (1: the thrust that balances the hull's
    /// axial drag at its cruise speed, eq. 84–85; a mission leg's speed sets (u/u_c)²).
    pub thrust_fraction: f64,
}

impl Default for Controls {
    /// Every surface at zero, the propeller at the vehicle file's thrust.
    fn default() -> Self {
        Self {
            rudder_rad: 0.0,
            stern_plane_rad: 0.0,
            dorsal_rad: 0.0,
            thrust_fraction: 1.0,
        }
    }
}

/// The force families of the model, in a fixed order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Family {
    /// Rigid-body Coriolis / centripetal terms (gyroscopic), eq. 14–18.
    Gyroscopic,
    /// Added-mass Coriolis and Munk terms, eq. 32.
    AddedMass,
    /// Hoerner body lift, eq. 41–52.
    BodyLift,
    /// Axial hull drag Xuu·u|u|, eq. 33–34.
    AxialDrag,
    /// Hull and fin cross-flow drag and roll drag, eq. 35–40.
    CrossflowDrag,
    /// The rudder pair, eq. 53–68.
    Rudder,
    /// The stern-plane pair, eq. 69–73.
    SternPlanes,
    /// The dorsal fin (ch. 5).
    DorsalFin,
    /// Weight and buoyancy, eq. 75–83.
    Hydrostatics,
    /// Thrust and propeller torque, eq. 84–85.
    Propulsion,
    /// The ventral (anal) fin below the hull, the dorsal fin's partner; shown only where the vehicle has one.
    VentralFin,
    /// The waves' Froude–Krylov wrench: their undisturbed pressure over the hull (docs/waves.md); shown only in
    /// waves.
    FroudeKrylov,
    /// The waves' long-wave diffraction: the added mass times the water's acceleration (docs/waves.md); shown only
    /// in waves.
    Diffraction,
}

impl Family {
    /// How many families there are: the size of every per-family array.
    pub const COUNT: usize = 13;

    /// Every family, in display order.
    pub const ALL: [Family; Family::COUNT] = [
        Family::Gyroscopic,
        Family::AddedMass,
        Family::BodyLift,
        Family::AxialDrag,
        Family::CrossflowDrag,
        Family::Rudder,
        Family::SternPlanes,
        Family::DorsalFin,
        Family::Hydrostatics,
        Family::Propulsion,
        Family::VentralFin,
        Family::FroudeKrylov,
        Family::Diffraction,
    ];

    /// A snake_case name for files, entity paths and keys.
    pub fn key(self) -> &'static str {
        match self {
            Family::Gyroscopic => "gyroscopic",
            Family::AddedMass => "added_mass",
            Family::BodyLift => "body_lift",
            Family::AxialDrag => "axial_drag",
            Family::CrossflowDrag => "crossflow_drag",
            Family::Rudder => "rudder",
            Family::SternPlanes => "stern_planes",
            Family::DorsalFin => "dorsal_fin",
            Family::Hydrostatics => "hydrostatics",
            Family::Propulsion => "propulsion",
            Family::VentralFin => "ventral_fin",
            Family::FroudeKrylov => "froude_krylov",
            Family::Diffraction => "diffraction",
        }
    }

    /// What the family is and where the thesis writes it (the lab shows it when an arrow is hovered).
    pub fn explanation(self) -> &'static str {
        match self {
            Family::Gyroscopic => {
                "Rigid-body Coriolis and centripetal terms: the vehicle's own mass carried round the turn (eq. 14–18)."
            }
            Family::AddedMass => {
                "Added-mass Coriolis and Munk moment: the water accelerated with the hull; the Munk moment turns the \
                 bow away from the flow (eq. 32; its Yṙ = Nv̇ sign is flag 2 of the equations note)."
            }
            Family::BodyLift => "Hoerner's hull lift at its centre of pressure, from the drift angle (eq. 41–52).",
            Family::AxialDrag => "Axial hull drag Xuu·u|u| against the surge (eq. 33–34).",
            Family::CrossflowDrag => {
                "Cross-flow drag of the hull and fins: each strip's sway speed v + x·r squared (eq. 35–40)."
            }
            Family::Rudder => "The rudder pair's lift: the control force that starts the turn (eq. 53–68).",
            Family::SternPlanes => "The stern planes' lift: pitch and depth control (eq. 69–73).",
            Family::DorsalFin => {
                "The dorsal fin's lift at its centre, from its angle and the local flow (thesis ch. 5)."
            }
            Family::Hydrostatics => "Weight and buoyancy: the restoring moments in roll and pitch (eq. 75–83).",
            Family::Propulsion => "Propeller thrust and torque at the tail (eq. 84–85).",
            Family::VentralFin => {
                "The ventral (anal) fin's lift below the hull: the dorsal fin's partner, whose roll moment it cancels \
                 (the tuna's pair; ch. 5)."
            }
            Family::FroudeKrylov => {
                "The waves' pressure over the hull: the undisturbed sea's pressure gradient, integrated section by \
                 section (Froude–Krylov; docs/waves.md)."
            }
            Family::Diffraction => {
                "The waves' diffraction: the added mass of each strip and fin times the water's acceleration there \
                 (long waves, ka ≪ 1; docs/waves.md)."
            }
        }
    }

    /// Its group of the thesis's free-body diagrams (one of [`groups::GROUP_NAMES`]): the CSV's load columns, the
    /// balance, the report.
    pub const fn group(self) -> &'static str {
        match self {
            Family::Gyroscopic => "gyroscopic",
            Family::AddedMass | Family::BodyLift => "hydrodynamic",
            Family::AxialDrag | Family::CrossflowDrag => "drag",
            Family::Rudder => "rudder",
            Family::SternPlanes => "stern_planes",
            Family::DorsalFin => "dorsal_fin",
            Family::Hydrostatics => "hydrostatics",
            Family::Propulsion => "propulsion",
            Family::VentralFin => "ventral_fin",
            Family::FroudeKrylov | Family::Diffraction => "waves",
        }
    }

    /// A human-readable label.
    pub fn label(self) -> &'static str {
        match self {
            Family::Gyroscopic => "gyroscopic",
            Family::AddedMass => "added mass / Munk",
            Family::BodyLift => "body lift",
            Family::AxialDrag => "axial drag",
            Family::CrossflowDrag => "cross-flow drag",
            Family::Rudder => "rudder",
            Family::SternPlanes => "stern planes",
            Family::DorsalFin => "dorsal fin",
            Family::Hydrostatics => "hydrostatics",
            Family::Propulsion => "propulsion",
            Family::VentralFin => "ventral fin",
            Family::FroudeKrylov => "Froude–Krylov",
            Family::Diffraction => "diffraction",
        }
    }
}

/// Every family's wrench at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceBreakdown {
    /// Wrenches in the order of [`Family::ALL`].
    pub wrenches: [Wrench; Family::COUNT],
    /// Whether the vehicle has a ventral fin (erected or not): its family is one of [`ForceBreakdown::families`].
    pub has_ventral_fin: bool,
    /// Whether the vehicle is in waves: their two families are among [`ForceBreakdown::families`] (zero and hidden
    /// in a calm sea).
    pub has_waves: bool,
}

impl ForceBreakdown {
    /// Evaluates every force family at the given motion and controls.
    pub fn evaluate(coefficients: &Coefficients, kinematics: &Kinematics, controls: &Controls) -> Self {
        let c = coefficients;
        let k = kinematics;
        if let Some(t) = &c.published_table {
            // Prestero's published model: his table's families, dorsal's rigid body, hydrostatics, thrust and fin.
            return Self {
                wrenches: [
                    rigid_body::gyroscopic(c, k),
                    table::added_mass(t, k),
                    table::lift(t, k),
                    drag::axial(c, k),
                    table::crossflow(t, c.kpp, k),
                    table::rudder(t, k, controls.rudder_rad),
                    table::stern_planes(t, k, controls.stern_plane_rad),
                    fins::dorsal(c, k, controls.dorsal_rad),
                    hydrostatics::restoring(c, k),
                    propulsion::thrust_and_torque(c, controls.thrust_fraction),
                    fins::ventral(c, k, controls.dorsal_rad),
                    Wrench::zeros(),
                    Wrench::zeros(),
                ],
                has_ventral_fin: c.has_ventral_fin,
                has_waves: false,
            };
        }
        Self {
            wrenches: [
                rigid_body::gyroscopic(c, k),
                added_mass::coriolis_and_munk(c, k),
                body_lift::hoerner(c, k),
                drag::axial(c, k),
                drag::crossflow(c, k),
                fins::rudder_pair(c, k, controls.rudder_rad),
                fins::stern_plane_pair(c, k, controls.stern_plane_rad),
                fins::dorsal(c, k, controls.dorsal_rad),
                hydrostatics::restoring(c, k),
                propulsion::thrust_and_torque(c, controls.thrust_fraction),
                fins::ventral(c, k, controls.dorsal_rad),
                Wrench::zeros(),
                Wrench::zeros(),
            ],
            has_ventral_fin: c.has_ventral_fin,
            has_waves: false,
        }
    }

    /// The families the vehicle has, with their wrenches, in [`Family::ALL`]'s order (the ventral fin only where
    /// the vehicle has one).
    pub fn families(&self) -> impl Iterator<Item = (Family, Wrench)> + '_ {
        Family::ALL
            .iter()
            .zip(&self.wrenches)
            .filter(|(f, _)| self.has(**f))
            .map(|(f, w)| (*f, *w))
    }

    /// Whether the vehicle has `family` (every family but the ventral fin's and the waves' always).
    pub fn has(&self, family: Family) -> bool {
        match family {
            Family::VentralFin => self.has_ventral_fin,
            Family::FroudeKrylov | Family::Diffraction => self.has_waves,
            _ => true,
        }
    }

    /// Sets one family's wrench.
    pub fn set(&mut self, family: Family, wrench: Wrench) {
        let i = Family::ALL
            .iter()
            .position(|&f| f == family)
            .expect("every family is listed");
        self.wrenches[i] = wrench;
    }

    /// The breakdown with the waves' two families set (body axes, N and N·m).
    pub fn with_waves(mut self, froude_krylov: Wrench, diffraction: Wrench) -> Self {
        self.wrenches[Family::COUNT - 2] = froude_krylov;
        self.wrenches[Family::COUNT - 1] = diffraction;
        self.has_waves = true;
        self
    }

    /// The wrench of one family.
    pub fn get(&self, family: Family) -> Wrench {
        self.wrenches[Family::ALL
            .iter()
            .position(|&f| f == family)
            .expect("every family is listed")]
    }

    /// The sum of all families: the right-hand side of M·ν̇ = τ.
    pub fn total(&self) -> Wrench {
        // In a calm sea the waves' (zero) families are not added: the sum is bit for bit the model's.
        let families = if self.has_waves {
            Family::COUNT
        } else {
            Family::COUNT - 2
        };
        self.wrenches[..families].iter().sum()
    }
}
