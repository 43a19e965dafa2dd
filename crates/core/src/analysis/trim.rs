//! The straight-run trim (reference `maneuvering-tests.md` §4): the state and control angles at which the vehicle
//! runs straight at a given speed, found by Newton's method on the model's own forces.
//!
//! * 3-DOF: unknowns (thrust, v, δr) with X = Y = N = 0 at r = 0. A deflected dorsal fin needs a rudder trim and
//!   a sway drift to run straight; with the fin at 0° the trim is v = δr = 0 by symmetry.
//! * 6-DOF: unknowns (thrust, v, w, φ, θ, δr, δs) with all six loads zero and a level path (ż = 0): the pitch and
//!   stern-plane trim that hold depth against the 7 N net buoyancy, and the roll φ that balances the propeller
//!   torque (the thesis's steady roll).
//!
//! The thrust is a trim unknown so that any speed can be trimmed (the propeller's rpm is set to suit); at the
//! vehicle file's steady speed it equals the file's thrust X_prop. The propulsion force is a constant, so the
//! linearisation about the trim does not depend on it.

use crate::model::vehicle::{exact_number, short_number};
use nalgebra::{DMatrix, DVector};

use crate::model::forces::{Controls, Wrench};
use crate::model::motion::{Dof, Model, ModelError, State};

/// Newton iterations before the trim is declared not found.
const MAX_ITERATIONS: usize = 50;
/// Convergence: the largest residual load (N, N·m) and path rate (m/s).
const RESIDUAL_TOLERANCE: f64 = 1e-9;

/// The straight run the linearisation is about.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trim {
    /// Degrees of freedom it balances.
    pub dof: Dof,
    /// Speed through the water (m/s).
    pub speed_m_s: f64,
    /// The thrust that holds it (N).
    pub thrust_n: f64,
    /// The state: body velocities (u, v, w), attitude (φ, θ, 0), zero rates.
    pub state: State,
    /// Rudder and stern-plane trim angles, and the dorsal fin at its file angle (rad).
    pub controls: Controls,
}

/// Why no trim exists.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrimError {
    /// Newton's method did not converge.
    #[error(
        "--speed {} m/s: no straight-run trim found ({why}){}",
        exact_number(*.speed_m_s),
        .nearest_m_s.map_or(String::new(), |v| format!("; the nearest speed that trims is about {} m/s", short_number(v)))
    )]
    NotFound {
        /// The speed asked for (m/s).
        speed_m_s: f64,
        /// What went wrong.
        why: String,
        /// The speed nearest to it at which the straight run trims, between it and the steady speed (found to 1 %,
        /// given to two significant digits on the side that trims): what to ask for instead.
        nearest_m_s: Option<f64>,
    },
    /// The trim needs more deflection than the surface has.
    #[error(
        "--speed {speed_m_s} m/s: no straight-run trim within the limits: the {surface} would need {angle_deg:.2}° \
         (limit ±{limit_deg}°)"
    )]
    OutOfLimits {
        /// The speed asked for (m/s).
        speed_m_s: f64,
        /// "rudder" or "stern planes".
        surface: &'static str,
        /// The trim angle needed (deg).
        angle_deg: f64,
        /// The limit (deg).
        limit_deg: f64,
    },
    /// The vehicle's model cannot be formed (a singular mass matrix).
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// Finds the straight-run trim at `speed_m_s` (the vehicle file's steady speed when `None`). Where none is found at
/// a speed asked for, the error names the nearest speed toward the steady one that trims (bisection to 1 %).
pub fn straight_run(model: &Model, speed_m_s: Option<f64>, dof: Dof) -> Result<Trim, TrimError> {
    match solve_straight_run(model, speed_m_s, dof) {
        Err(TrimError::NotFound {
            speed_m_s: asked, why, ..
        }) if speed_m_s.is_some() && asked.is_finite() && asked > 0.0 => {
            let steady = model.steady_speed_m_s();
            let trims = |u: f64| solve_straight_run(model, Some(u), dof).is_ok();
            let nearest = trims(steady).then(|| {
                let (mut fails, mut works) = (asked, steady);
                while (works - fails).abs() > 0.01 * works.abs() {
                    let mid = 0.5 * (fails + works);
                    if trims(mid) {
                        works = mid;
                    } else {
                        fails = mid;
                    }
                }
                // Two significant digits, rounded away from the speed that failed (still on the side that trims).
                let scale = 10f64.powf(works.abs().log10().floor() - 1.0);
                if works > asked {
                    (works / scale).ceil() * scale
                } else {
                    (works / scale).floor() * scale
                }
            });
            Err(TrimError::NotFound {
                speed_m_s: asked,
                why,
                nearest_m_s: nearest,
            })
        }
        other => other,
    }
}

/// The straight-run trim at a speed by Newton's method, without the search for a speed that trims.
fn solve_straight_run(model: &Model, speed_m_s: Option<f64>, dof: Dof) -> Result<Trim, TrimError> {
    let speed = speed_m_s.unwrap_or_else(|| model.steady_speed_m_s());
    let not_found = |why: String| TrimError::NotFound {
        speed_m_s: speed,
        why,
        nearest_m_s: None,
    };
    if !(speed.is_finite() && speed > 0.0) {
        return Err(not_found("the speed must be positive".into()));
    }
    let fin_rad = model.controls(0.0).dorsal_rad;
    let nominal_thrust = model.coefficients.x_prop_n;
    // Unknowns: 3-DOF [T, v, δr]; 6-DOF [T, v, w, φ, θ, δr, δs]. The speed fixes u² + v² + w² = U².
    let n = match dof {
        Dof::Three => 3,
        Dof::Six => 7,
    };
    let problem = TrimProblem {
        model,
        dof,
        speed,
        fin_rad,
        nominal_thrust,
    };
    let mut x = DVector::zeros(n);
    x[0] = nominal_thrust;
    let mut r = problem.residual(&x);
    for _ in 0..MAX_ITERATIONS {
        if r.amax() < RESIDUAL_TOLERANCE {
            return check_limits(model, problem.trim(&x));
        }
        let mut jacobian = DMatrix::zeros(n, n);
        for j in 0..n {
            let h = 1e-7 * x[j].abs().max(1.0);
            let (mut plus, mut minus) = (x.clone(), x.clone());
            plus[j] += h;
            minus[j] -= h;
            jacobian.set_column(j, &((problem.residual(&plus) - problem.residual(&minus)) / (2.0 * h)));
        }
        let Some(step) = jacobian.lu().solve(&(-&r)) else {
            return Err(not_found("the trim equations are singular".into()));
        };
        // Damped Newton: halve the step until the residual falls.
        let mut scale = 1.0;
        loop {
            let candidate = &x + &step * scale;
            let rc = problem.residual(&candidate);
            if rc.iter().all(|v| v.is_finite()) && rc.norm() < r.norm() {
                x = candidate;
                r = rc;
                break;
            }
            scale *= 0.5;
            if scale < 1e-6 {
                return Err(not_found(format!(
                    "Newton's method stalled at a residual of {:.3e}",
                    r.amax()
                )));
            }
        }
        if x[1].hypot(if dof == Dof::Six { x[2] } else { 0.0 }) >= speed {
            return Err(not_found("the drift would exceed the speed".into()));
        }
    }
    Err(not_found(format!("no convergence in {MAX_ITERATIONS} iterations")))
}

/// The straight-run trim's equations at one speed: the unknowns' trim and the residual loads.
struct TrimProblem<'m> {
    model: &'m Model,
    dof: Dof,
    /// The speed through the water (m/s).
    speed: f64,
    /// The dorsal fin's angle, as the vehicle holds it (rad).
    fin_rad: f64,
    /// The propeller's thrust at the file's steady speed (N).
    nominal_thrust: f64,
}

impl TrimProblem<'_> {
    /// The trim of the unknowns `x` (3-DOF [T, v, δr]; 6-DOF [T, v, w, φ, θ, δr, δs]; N, m/s, rad).
    fn trim(&self, x: &DVector<f64>) -> Trim {
        let (v, w, roll, pitch, rudder, plane) = match self.dof {
            Dof::Three => (x[1], 0.0, 0.0, 0.0, x[2], 0.0),
            Dof::Six => (x[1], x[2], x[3], x[4], x[5], x[6]),
        };
        let mut state = State::straight((self.speed * self.speed - v * v - w * w).max(0.0).sqrt());
        state.velocity_m_s.y = v;
        state.velocity_m_s.z = w;
        state.attitude_rad.x = roll;
        state.attitude_rad.y = pitch;
        Trim {
            dof: self.dof,
            speed_m_s: self.speed,
            thrust_n: x[0],
            state,
            controls: Controls {
                rudder_rad: rudder,
                stern_plane_rad: plane,
                dorsal_rad: self.fin_rad,
                ..Default::default()
            },
        }
    }

    /// The residual at `x`: the net loads with thrust T (and in 6-DOF the climb rate, scaled), zero at the trim.
    fn residual(&self, x: &DVector<f64>) -> DVector<f64> {
        let trim = self.trim(x);
        let tau: Wrench = self.model.forces(&trim.state, &trim.controls).total();
        let x_load = tau[0] + x[0] - self.nominal_thrust;
        match self.dof {
            Dof::Three => DVector::from_vec(vec![x_load, tau[1], tau[5]]),
            Dof::Six => {
                // ż of the earth frame = −u·sinθ + v·cosθ·sinφ + w·cosθ·cosφ.
                let s = &trim.state;
                let (u, v, w) = (s.velocity_m_s.x, s.velocity_m_s.y, s.velocity_m_s.z);
                let ((sp, cp), (st, ct)) = (s.attitude_rad.x.sin_cos(), s.attitude_rad.y.sin_cos());
                let climb = -u * st + v * ct * sp + w * ct * cp;
                DVector::from_vec(vec![x_load, tau[1], tau[2], tau[3], tau[4], tau[5], climb * 100.0])
            }
        }
    }
}

/// The trim, if its control angles are within the vehicle's limits.
fn check_limits(model: &Model, trim: Trim) -> Result<Trim, TrimError> {
    let limit_deg = model.vehicle.limits.max_rudder_deg;
    for (surface, angle) in [
        ("rudder", trim.controls.rudder_rad),
        ("stern planes", trim.controls.stern_plane_rad),
    ] {
        if angle.to_degrees().abs() > limit_deg {
            return Err(TrimError::OutOfLimits {
                speed_m_s: trim.speed_m_s,
                surface,
                angle_deg: angle.to_degrees(),
                limit_deg,
            });
        }
    }
    Ok(trim)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::vehicle::Vehicle;

    #[test]
    fn the_bare_vehicle_trims_level_with_its_own_thrust_at_its_steady_speed() {
        let model = Model::new(&Vehicle::default_remus()).expect("the vehicle has a model");
        let trim = straight_run(&model, None, Dof::Three).unwrap();
        assert!((trim.thrust_n - model.coefficients.x_prop_n).abs() < 1e-9);
        assert!(trim.state.velocity_m_s.y.abs() < 1e-12 && trim.controls.rudder_rad.abs() < 1e-12);
    }

    #[test]
    fn the_6dof_trim_balances_buoyancy_and_propeller_torque() {
        let model = Model::new(&Vehicle::default_remus()).expect("the vehicle has a model");
        let trim = straight_run(&model, None, Dof::Six).unwrap();
        let tau = model.forces(&trim.state, &trim.controls).total();
        assert!(tau.iter().skip(1).all(|l| l.abs() < 1e-8), "{tau:?}");
        // Positively buoyant: the planes hold the nose down against the lift of buoyancy, and the propeller
        // torque leaves a steady roll (the thesis's φ_ss).
        assert!(trim.state.attitude_rad.x.abs() > 0.01, "{:?}", trim.state.attitude_rad);
        assert!(trim.controls.stern_plane_rad != 0.0);
    }
}
