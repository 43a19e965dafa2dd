//! Equations of motion: the nonlinear 6-DOF model (12 states) and the thesis's 3-DOF horizontal reduction as a
//! constraint on the same forces (thesis eq. 86–98, §4.2; equations note §12–13).

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::coefficients::Coefficients;
use super::conventions::AttitudeTrig;
use super::forces::{Controls, ForceBreakdown, Kinematics};
use super::vehicle::{Vehicle, VehicleError};

/// Degrees of freedom of a simulation; in files and JSON the number 3 or 6.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "u8", into = "u8")]
pub enum Dof {
    /// Horizontal plane: surge, sway, yaw (w = p = q = 0, φ = θ = 0), as the thesis's §4.2.
    Three,
    /// The full nonlinear model.
    Six,
}

impl TryFrom<u8> for Dof {
    type Error = String;
    fn try_from(count: u8) -> Result<Self, String> {
        match count {
            3 => Ok(Dof::Three),
            6 => Ok(Dof::Six),
            other => Err(format!("{other}: expected 3 or 6")),
        }
    }
}

impl From<Dof> for u8 {
    fn from(dof: Dof) -> u8 {
        dof.count()
    }
}

impl std::fmt::Display for Dof {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.count())
    }
}

impl Dof {
    /// 3 or 6.
    pub fn count(self) -> u8 {
        match self {
            Dof::Three => 3,
            Dof::Six => 6,
        }
    }
}

/// The full state: earth position and Euler angles η, body velocities ν (thesis eq. T97).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Earth-frame position (x, y, z) (m).
    pub position_m: Vector3<f64>,
    /// Euler angles (φ, θ, ψ) (rad).
    pub attitude_rad: Vector3<f64>,
    /// Body linear velocity (u, v, w) (m/s).
    pub velocity_m_s: Vector3<f64>,
    /// Body angular rate (p, q, r) (rad/s).
    pub rate_rad_s: Vector3<f64>,
}

impl State {
    /// Straight, level motion at surge speed u along +x.
    pub fn straight(surge_m_s: f64) -> Self {
        Self {
            position_m: Vector3::zeros(),
            attitude_rad: Vector3::zeros(),
            velocity_m_s: Vector3::new(surge_m_s, 0.0, 0.0),
            rate_rad_s: Vector3::zeros(),
        }
    }

    /// Packs the 12 states [x, y, z, φ, θ, ψ, u, v, w, p, q, r].
    pub fn to_array6(&self) -> [f64; 12] {
        let mut y = [0.0; 12];
        y[0..3].copy_from_slice(self.position_m.as_slice());
        y[3..6].copy_from_slice(self.attitude_rad.as_slice());
        y[6..9].copy_from_slice(self.velocity_m_s.as_slice());
        y[9..12].copy_from_slice(self.rate_rad_s.as_slice());
        y
    }

    /// Unpacks the 12 states.
    pub fn from_array6(y: &[f64; 12]) -> Self {
        Self {
            position_m: Vector3::new(y[0], y[1], y[2]),
            attitude_rad: Vector3::new(y[3], y[4], y[5]),
            velocity_m_s: Vector3::new(y[6], y[7], y[8]),
            rate_rad_s: Vector3::new(y[9], y[10], y[11]),
        }
    }

    /// Packs the 6 horizontal states [x, y, ψ, u, v, r].
    pub fn to_array3(&self) -> [f64; 6] {
        [
            self.position_m.x,
            self.position_m.y,
            self.attitude_rad.z,
            self.velocity_m_s.x,
            self.velocity_m_s.y,
            self.rate_rad_s.z,
        ]
    }

    /// Unpacks the 6 horizontal states; the others are zero.
    pub fn from_array3(y: &[f64; 6]) -> Self {
        Self {
            position_m: Vector3::new(y[0], y[1], 0.0),
            attitude_rad: Vector3::new(0.0, 0.0, y[2]),
            velocity_m_s: Vector3::new(y[3], y[4], 0.0),
            rate_rad_s: Vector3::new(0.0, 0.0, y[5]),
        }
    }

    /// The motion the forces depend on.
    pub fn kinematics(&self) -> Kinematics {
        Kinematics {
            velocity_m_s: self.velocity_m_s,
            rate_rad_s: self.rate_rad_s,
            attitude: AttitudeTrig::new(self.attitude_rad.x, self.attitude_rad.y, self.attitude_rad.z),
        }
    }

    /// Total speed through the water (m/s).
    pub fn speed_m_s(&self) -> f64 {
        self.velocity_m_s.norm()
    }

    /// Drift angle β_d = −atan2(v, u) (rad): from the velocity to the heading, positive in a starboard turn.
    pub fn drift_rad(&self) -> f64 {
        -self.velocity_m_s.y.atan2(self.velocity_m_s.x)
    }
}

/// Why a vehicle cannot be made into a [`Model`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// The mass matrix M_RB + M_A (the full 6×6 one, or its horizontal (u, v, r) block for 3 DOF) has no inverse.
    #[error(
        "the {dof}-DOF mass matrix M_RB + M_A of the vehicle is not invertible: its mass, inertias and added mass \
         are inconsistent"
    )]
    SingularMassMatrix {
        /// Which matrix: the 6-DOF one or the 3-DOF horizontal block.
        dof: Dof,
    },
}

impl From<ModelError> for VehicleError {
    fn from(e: ModelError) -> Self {
        VehicleError::Model(e.to_string())
    }
}

/// A vehicle ready to simulate: its derived coefficients and its mass matrix, factorised once.
#[derive(Debug, Clone)]
pub struct Model {
    /// The derived coefficients.
    pub coefficients: Coefficients,
    /// The vehicle it was derived from.
    pub vehicle: Vehicle,
    mass_matrix: Matrix6<f64>,
    inverse_mass_6dof: Matrix6<f64>,
    inverse_mass_3dof: Matrix3<f64>,
}

/// Index of (u, v, r) in the 6-DOF velocity vector.
const HORIZONTAL: [usize; 3] = [0, 1, 5];

impl Model {
    /// Derives the coefficients and factorises the mass matrix (thesis eq. 86–91); fails when the mass matrix or
    /// its horizontal block is singular.
    pub fn new(vehicle: &Vehicle) -> Result<Self, ModelError> {
        let coefficients = Coefficients::derive(vehicle);
        let mass_matrix = mass_matrix(&coefficients);
        let inverse_mass_6dof = mass_matrix
            .lu()
            .try_inverse()
            .ok_or(ModelError::SingularMassMatrix { dof: Dof::Six })?;
        let horizontal = Matrix3::from_fn(|i, j| mass_matrix[(HORIZONTAL[i], HORIZONTAL[j])]);
        let inverse_mass_3dof = horizontal
            .lu()
            .try_inverse()
            .ok_or(ModelError::SingularMassMatrix { dof: Dof::Three })?;
        Ok(Self {
            coefficients,
            vehicle: vehicle.clone(),
            mass_matrix,
            inverse_mass_6dof,
            inverse_mass_3dof,
        })
    }

    /// The 6×6 mass matrix M_RB + M_A (kg, kg·m, kg·m²), equations note §12.
    pub fn mass_matrix(&self) -> &Matrix6<f64> {
        &self.mass_matrix
    }

    /// Controls with the dorsal angle taken from the vehicle file.
    pub fn controls(&self, rudder_rad: f64) -> Controls {
        Controls {
            rudder_rad,
            stern_plane_rad: 0.0,
            dorsal_rad: self.coefficients.dorsal.map_or(0.0, |d| d.angle_rad),
            ..Default::default()
        }
    }

    /// Every force family at a state.
    pub fn forces(&self, state: &State, controls: &Controls) -> ForceBreakdown {
        ForceBreakdown::evaluate(&self.coefficients, &state.kinematics(), controls)
    }

    /// Every force family at a motion given as its kinematics (the waves' local flow shifts the rates the strips
    /// and fins see, `crate::engine::waves`).
    pub fn forces_with(&self, kinematics: &Kinematics, controls: &Controls) -> ForceBreakdown {
        ForceBreakdown::evaluate(&self.coefficients, kinematics, controls)
    }

    /// Right-hand side of the 6-DOF model, ẏ for y = [η; ν] (eq. T98): η̇ = J(η)·ν, ν̇ = M⁻¹·τ.
    pub fn derivative_6dof(&self, y: &[f64; 12], controls: &Controls) -> [f64; 12] {
        rates_6dof(y, |kinematics| {
            self.inverse_mass_6dof * ForceBreakdown::evaluate(&self.coefficients, kinematics, controls).total()
        })
    }

    /// Right-hand side of the 3-DOF reduction, ẏ for y = [x, y, ψ, u, v, r] (thesis §4.2): the same forces at
    /// w = p = q = 0, φ = θ = 0, their X, Y, N rows, and the (u, v, r) block of the mass matrix. The propeller
    /// torque and every K, Z, M load act only on the constrained states, so they drop out.
    pub fn derivative_3dof(&self, y: &[f64; 6], controls: &Controls) -> [f64; 6] {
        rates_3dof(y, |state| {
            let tau = self.forces(state, controls).total();
            self.inverse_mass_3dof * Vector3::new(tau[0], tau[1], tau[5])
        })
    }

    /// The zero-rudder straight-run speed: the u at which thrust balances axial, skin and induced drag (m/s),
    /// found by bisection on the model's own surge force (validation-public §1: 1.4390 m/s).
    pub fn steady_speed_m_s(&self) -> f64 {
        let controls = self.controls(0.0);
        let surge_force = |u: f64| self.forces(&State::straight(u), &controls).total()[0];
        let (mut lo, mut hi) = (1e-6, 1.0);
        while surge_force(hi) > 0.0 && hi < 100.0 {
            hi *= 2.0;
        }
        // Bisection to the last bit: about 52 halvings of the bracket.
        while hi - lo > f64::EPSILON * hi {
            let mid = 0.5 * (lo + hi);
            if surge_force(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
}

/// ẏ of the 12 states from ν̇ = `acceleration(kinematics)`: η̇ = J(η)·ν (eq. T98).
fn rates_6dof(y: &[f64; 12], acceleration: impl FnOnce(&Kinematics) -> nalgebra::Vector6<f64>) -> [f64; 12] {
    let state = State::from_array6(y);
    let kinematics = state.kinematics();
    let position_rate = kinematics.attitude.world_from_body() * state.velocity_m_s;
    let attitude_rate = kinematics.attitude.euler_rates_from_body_rates(state.rate_rad_s);
    let accel = acceleration(&kinematics);
    let mut out = [0.0; 12];
    out[0..3].copy_from_slice(position_rate.as_slice());
    out[3..6].copy_from_slice(attitude_rate.as_slice());
    out[6..12].copy_from_slice(accel.as_slice());
    out
}

/// ẏ of the 6 horizontal states from (u̇, v̇, ṙ) = `acceleration(state)`: ẋ = u cos ψ − v sin ψ, ẏ = u sin ψ + v cos ψ.
fn rates_3dof(y: &[f64; 6], acceleration: impl FnOnce(&State) -> Vector3<f64>) -> [f64; 6] {
    let state = State::from_array3(y);
    let accel = acceleration(&state);
    let (s, c) = y[2].sin_cos();
    let (u, v, r) = (y[3], y[4], y[5]);
    [u * c - v * s, u * s + v * c, r, accel.x, accel.y, accel.z]
}

/// A vehicle whose dorsal fin may be part-way erected: the model with the fin retracted and the model with it
/// erected, mixed by the erected span fraction f ∈ [0, 1]. Every force family and the mass matrix are
/// (1 − f)·retracted + f·erected: the fin's lift, drag and added mass scale with its span (an assumption of
/// dorsal's, exact at f = 0 and f = 1, where the pure models are used).
#[derive(Debug, Clone)]
pub struct FinnedModel {
    retracted: Option<Model>,
    erected: Option<Model>,
}

impl FinnedModel {
    /// The models a vehicle needs: only the one of its file's fin state, or both when the fin will `move`; fails
    /// when either needed model's mass matrix is singular.
    pub fn new(vehicle: &Vehicle, moves: bool) -> Result<Self, ModelError> {
        let with_fin = |deployed: bool| {
            let mut v = vehicle.clone();
            v.dorsal_fin.deployed = deployed;
            Model::new(&v)
        };
        let deployed = vehicle.dorsal_fin.deployed;
        Ok(Self {
            retracted: (moves || !deployed).then(|| with_fin(false)).transpose()?,
            erected: (moves || deployed).then(|| with_fin(true)).transpose()?,
        })
    }

    /// A vehicle whose fin stays as its model has it.
    pub fn fixed(model: Model) -> Self {
        let erected = model.coefficients.dorsal.is_some();
        Self {
            retracted: (!erected).then(|| model.clone()),
            erected: erected.then_some(model),
        }
    }

    /// The pure model at f = 0 or 1, or `None` part-way.
    fn pure(&self, fraction: f64) -> Option<&Model> {
        match (&self.retracted, &self.erected) {
            (Some(m), None) | (None, Some(m)) => Some(m),
            (Some(r), Some(e)) => {
                if fraction <= 0.0 {
                    Some(r)
                } else if fraction >= 1.0 {
                    Some(e)
                } else {
                    None
                }
            }
            (None, None) => unreachable!("a finned model has at least one model"),
        }
    }

    /// Both models, when the fin moves.
    fn pair(&self) -> (&Model, &Model) {
        match (&self.retracted, &self.erected) {
            (Some(r), Some(e)) => (r, e),
            _ => unreachable!("a part-way fin has both models"),
        }
    }

    /// The model that describes the vehicle at this fraction, for tables, speeds and pictures (erected from ½ up).
    pub fn nearest(&self, fraction: f64) -> &Model {
        match (&self.retracted, &self.erected) {
            (_, Some(e)) if fraction >= 0.5 => e,
            (Some(r), _) => r,
            (None, Some(e)) => e,
            (None, None) => unreachable!("a finned model has at least one model"),
        }
    }

    /// The model of the fin erected (`deployed`) or retracted: [`FinnedModel::nearest`] at 1 or 0.
    pub fn of_fin(&self, deployed: bool) -> &Model {
        self.nearest(if deployed { 1.0 } else { 0.0 })
    }

    /// Every force family at a state with the fin erected to `fraction`.
    pub fn forces(&self, state: &State, controls: &Controls, fraction: f64) -> ForceBreakdown {
        self.forces_with(&state.kinematics(), controls, fraction)
    }

    /// Every force family at a motion given as its kinematics, with the fin erected to `fraction`.
    pub fn forces_with(&self, kinematics: &Kinematics, controls: &Controls, fraction: f64) -> ForceBreakdown {
        if let Some(model) = self.pure(fraction) {
            return model.forces_with(kinematics, controls);
        }
        let (retracted, erected) = self.pair();
        let (a, b) = (
            retracted.forces_with(kinematics, controls),
            erected.forces_with(kinematics, controls),
        );
        ForceBreakdown {
            wrenches: std::array::from_fn(|i| a.wrenches[i] * (1.0 - fraction) + b.wrenches[i] * fraction),
            has_ventral_fin: b.has_ventral_fin,
            has_waves: false,
        }
    }

    fn mixed_mass(&self, fraction: f64) -> Matrix6<f64> {
        let (retracted, erected) = self.pair();
        retracted.mass_matrix * (1.0 - fraction) + erected.mass_matrix * fraction
    }

    /// The 6-DOF right-hand side with the fin erected to `fraction`.
    pub fn derivative_6dof(&self, y: &[f64; 12], controls: &Controls, fraction: f64) -> [f64; 12] {
        if let Some(model) = self.pure(fraction) {
            return model.derivative_6dof(y, controls);
        }
        let mass = self.mixed_mass(fraction);
        rates_6dof(y, |_| {
            let tau = self.forces(&State::from_array6(y), controls, fraction).total();
            mass.lu()
                .solve(&tau)
                .expect("the mixed mass matrix is positive definite")
        })
    }

    /// The rates of the relative velocity (u̇, v̇, ẇ, ṗ, q̇, ṙ) that an acceleration of the water `a_body_m_s2`
    /// (body axes) adds: −M⁻¹·M_RB·[a; 0], the rigid body's share of the water's acceleration (Fossen 2021 §10.3,
    /// `crate::engine::current`); in 3-DOF only the (u, v, r) rows, the others zero.
    pub fn water_acceleration_rates(&self, a_body_m_s2: &Vector3<f64>, fraction: f64, dof: Dof) -> Vector6<f64> {
        // The rigid body's mass and centre of gravity do not depend on the fin.
        let c = &self.nearest(fraction).coefficients;
        let m = c.mass_kg;
        let mut load = Vector6::zeros();
        load.fixed_rows_mut::<3>(0).copy_from(&(-m * a_body_m_s2));
        load.fixed_rows_mut::<3>(3)
            .copy_from(&(-m * c.center_of_gravity_m.cross(a_body_m_s2)));
        self.load_rates(&load, fraction, dof)
    }

    /// The mass matrix M = M_RB + M_A with the fin erected to `fraction` (equations note §12).
    pub fn total_mass(&self, fraction: f64) -> Matrix6<f64> {
        match self.pure(fraction) {
            Some(model) => model.mass_matrix,
            None => self.mixed_mass(fraction),
        }
    }

    /// The added-mass matrix M_A = M − M_RB with the fin erected to `fraction` (kg, kg·m, kg·m²).
    pub fn added_mass(&self, fraction: f64) -> Matrix6<f64> {
        self.total_mass(fraction) - rigid_body_mass(&self.nearest(fraction).coefficients)
    }

    /// The rates M⁻¹·τ that a body-axes wrench `load` adds to (u̇, v̇, ẇ, ṗ, q̇, ṙ) with the fin erected to
    /// `fraction`; in 3-DOF only the (u, v, r) rows, solved with the horizontal block of M, the others zero.
    pub fn load_rates(&self, load: &Vector6<f64>, fraction: f64, dof: Dof) -> Vector6<f64> {
        let mass = self.total_mass(fraction);
        match dof {
            Dof::Six => mass.lu().solve(load).unwrap_or_else(Vector6::zeros),
            Dof::Three => {
                let horizontal = Matrix3::from_fn(|i, j| mass[(HORIZONTAL[i], HORIZONTAL[j])]);
                let rates = horizontal
                    .lu()
                    .solve(&Vector3::new(load[0], load[1], load[5]))
                    .unwrap_or_else(Vector3::zeros);
                Vector6::new(rates[0], rates[1], 0.0, 0.0, 0.0, rates[2])
            }
        }
    }

    /// The 3-DOF right-hand side with the fin erected to `fraction`.
    pub fn derivative_3dof(&self, y: &[f64; 6], controls: &Controls, fraction: f64) -> [f64; 6] {
        if let Some(model) = self.pure(fraction) {
            return model.derivative_3dof(y, controls);
        }
        let mass = self.mixed_mass(fraction);
        let horizontal = Matrix3::from_fn(|i, j| mass[(HORIZONTAL[i], HORIZONTAL[j])]);
        rates_3dof(y, |state| {
            let tau = self.forces(state, controls, fraction).total();
            horizontal
                .lu()
                .solve(&Vector3::new(tau[0], tau[1], tau[5]))
                .expect("the mixed mass matrix is positive definite")
        })
    }
}

/// M_RB = [m·I, −m·S(r_G); m·S(r_G), I_o] (equations note §12; thesis eq. 14–18).
fn rigid_body_mass(c: &Coefficients) -> Matrix6<f64> {
    let m = c.mass_kg;
    let skew = c.center_of_gravity_m.cross_matrix();
    let mut mm = Matrix6::zeros();
    mm.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * m));
    mm.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-m * skew));
    mm.fixed_view_mut::<3, 3>(3, 0).copy_from(&(m * skew));
    mm.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&Matrix3::from_diagonal(&c.inertia_kg_m2));
    mm
}

/// M_tot = M_RB + M_A (equations note §12): M_RB = [m·I, −m·S(r_G); m·S(r_G), I_o] and
/// M_A = −diag-blocks of (Xu̇; Yv̇, Yṙ; Zẇ, Zq̇; Kṗ; Mẇ, Mq̇; Nv̇, Nṙ).
fn mass_matrix(c: &Coefficients) -> Matrix6<f64> {
    let mut mm = rigid_body_mass(c);
    let a = &c.added_mass;
    mm[(0, 0)] -= a.x_udot;
    mm[(1, 1)] -= a.y_vdot;
    mm[(1, 5)] -= a.y_rdot;
    mm[(2, 2)] -= a.z_wdot;
    mm[(2, 4)] -= a.z_qdot;
    mm[(3, 3)] -= a.k_pdot;
    mm[(4, 2)] -= a.m_wdot;
    mm[(4, 4)] -= a.m_qdot;
    mm[(5, 1)] -= a.n_vdot;
    mm[(5, 5)] -= a.n_rdot;
    mm
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default vehicle with Xu̇ = m, so that the surge entry m − Xu̇ of the mass matrix is zero, and its
    /// centre of gravity at `cg`.
    fn surge_massless(cg: [f64; 3]) -> Vehicle {
        let mut vehicle = Vehicle::default_remus();
        vehicle.mass.center_of_gravity_m = cg;
        let mass_kg = Coefficients::derive(&vehicle).mass_kg;
        vehicle.coefficients.insert("Xudot".into(), mass_kg);
        vehicle
    }

    #[test]
    fn a_singular_mass_matrix_is_an_error() {
        // r_G = 0: the surge row and column of M are zero.
        let six = surge_massless([0.0; 3]);
        assert_eq!(
            Model::new(&six).unwrap_err(),
            ModelError::SingularMassMatrix { dof: Dof::Six }
        );
        assert_eq!(
            FinnedModel::new(&six, true).unwrap_err(),
            ModelError::SingularMassMatrix { dof: Dof::Six }
        );
        // z_G ≠ 0 couples surge to pitch in 6 DOF, but the (u, v, r) block keeps its zero row.
        let three = surge_massless([0.0, 0.0, 0.0196]);
        assert_eq!(
            Model::new(&three).unwrap_err(),
            ModelError::SingularMassMatrix { dof: Dof::Three }
        );
        let message = ModelError::SingularMassMatrix { dof: Dof::Six }.to_string();
        assert!(message.contains("6-DOF mass matrix M_RB + M_A") && message.contains("not invertible"));
        // As a vehicle error the message is said once, with no source to repeat it.
        let vehicle_error = super::super::vehicle::VehicleError::from(ModelError::SingularMassMatrix { dof: Dof::Six });
        assert_eq!(vehicle_error.to_string(), format!("vehicle file: {message}"));
        assert!(std::error::Error::source(&vehicle_error).is_none());
        // The loading checks report it as an inconsistent vehicle, not a panic.
        let err = super::super::consistency::check(&six).unwrap_err();
        assert!(err.to_string().contains("not invertible"), "{err}");
    }

    #[test]
    fn the_default_vehicle_has_a_model() {
        let vehicle = Vehicle::default_remus();
        assert!(Model::new(&vehicle).is_ok());
        assert!(FinnedModel::new(&vehicle, true).is_ok());
    }
}
