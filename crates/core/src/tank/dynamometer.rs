//! The carriage's dynamometer: the loads on the model at a prescribed motion, as a towing tank reports them.
//!
//! **Convention** (`docs/tank.md`). The readings never include the propeller's thrust and torque nor the weight
//! and buoyancy (a tank tares them at rest; the model's hydrostatics depend on the attitude alone, so they add
//! nothing to a derivative in the velocities). `hydrodynamic` (the default, as a tank subtracts the model's own mass):
//! every hydrodynamic force family (added mass and Munk terms, body lift, drag, the rudders, the stern planes, the
//! dorsal fin) and the added-mass inertia, without the rigid body's Coriolis and centripetal terms; `stability`:
//! the same with the rigid body's terms, as `dorsal stability` differentiates the model's total load (its Y_r
//! includes −m·u0, its Z_q +m·u0). The rigid body's inertia M_RB·ν̇ is in neither: the dynamometer measures what
//! the water does.

use crate::analysis::trim::Trim;
use crate::model::forces::{Controls, Family};
use crate::model::motion::{Model, State};

/// What the readings include.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Convention {
    /// The water's loads alone (added-mass inertia included, the rigid body's terms not).
    Hydrodynamic,
    /// With the rigid body's Coriolis and centripetal terms, as `dorsal stability`'s derivatives.
    Stability,
}

impl Convention {
    /// Both, the default first.
    pub const ALL: [Convention; 2] = [Convention::Hydrodynamic, Convention::Stability];

    /// What the readings include, in a line.
    pub fn description(self) -> &'static str {
        match self {
            Convention::Hydrodynamic => {
                "the water's loads alone, added-mass inertia included, the rigid body's terms subtracted (as a tank does)"
            }
            Convention::Stability => "with the rigid body's Coriolis and centripetal terms, as `dorsal stability`'s derivatives",
        }
    }

    /// Its name on the command line and in the JSON.
    pub fn key(self) -> &'static str {
        match self {
            Convention::Hydrodynamic => "hydrodynamic",
            Convention::Stability => "stability",
        }
    }
}

/// A prescribed motion: the state (position, attitude, body velocities), the controls, and the body
/// accelerations (u̇, v̇, ẇ, ṗ, q̇, ṙ) (SI, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Position, attitude, velocities and rates.
    pub state: State,
    /// Rudder, stern planes, dorsal fin, thrust.
    pub controls: Controls,
    /// Body accelerations (m/s², rad/s²).
    pub acceleration: [f64; 6],
}

impl Motion {
    /// Steady at the trim.
    pub fn at(trim: &Trim) -> Self {
        Self {
            state: trim.state,
            controls: trim.controls,
            acceleration: [0.0; 6],
        }
    }
}

/// The loads X, Y, Z, K, M, N (N, N·m, body axes) the dynamometer reads at `motion`.
pub fn read(model: &Model, convention: Convention, motion: &Motion) -> [f64; 6] {
    let breakdown = model.forces(&motion.state, &motion.controls);
    let mut loads = breakdown.total() - breakdown.get(Family::Hydrostatics) - breakdown.get(Family::Propulsion);
    if convention == Convention::Hydrodynamic {
        loads -= breakdown.get(Family::Gyroscopic);
    }
    // The added-mass inertia: the hydrodynamic derivatives times the accelerations (eq. 19–31: Y = Yvdot·v̇ +
    // Yrdot·ṙ, …), the terms the equations of motion carry in M_A on their left.
    let a = &model.coefficients.added_mass;
    let [du, dv, dw, dp, dq, dr] = motion.acceleration;
    let inertia = [
        a.x_udot * du,
        a.y_vdot * dv + a.y_rdot * dr,
        a.z_wdot * dw + a.z_qdot * dq,
        a.k_pdot * dp,
        a.m_wdot * dw + a.m_qdot * dq,
        a.n_vdot * dv + a.n_rdot * dr,
    ];
    std::array::from_fn(|i| loads[i] + inertia[i])
}

/// The slope of the rigid body's Coriolis and centripetal load `row` along `perturb` of the trim (central
/// differences, the step of the stability derivatives): what separates the two conventions.
pub fn rigid_body_slope(
    model: &Model,
    trim: &Trim,
    row: usize,
    perturb: impl Fn(&mut State, &mut Controls, f64),
) -> f64 {
    let h = 1e-7;
    let load = |delta: f64| {
        let (mut s, mut c) = (trim.state, trim.controls);
        perturb(&mut s, &mut c, delta);
        model.forces(&s, &c).get(Family::Gyroscopic)[row]
    };
    (load(h) - load(-h)) / (2.0 * h)
}
