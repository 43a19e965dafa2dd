//! Linear stability of the straight run (reference `maneuvering-tests.md` §4): the model's own forces and
//! right-hand side differentiated by central differences about the trim (never a hand copy of the formulas), and
//! from them the sway–yaw pair, the heave–pitch(–θ) system and the full 6-DOF system: eigenvalues, the
//! controls-fixed criteria C and C_v in the prime system, the neutral point and the Nomoto model
//! r/δ(s) = K(1 + T3·s)/((1 + T1·s)(1 + T2·s)).
//!
//! The horizontal plane is linearised about the 3-DOF trim (the thesis's model), the vertical plane and the full
//! system about the 6-DOF trim (pitch, roll and stern planes that hold depth). Every term linear in the motion is
//! in the derivatives, the rigid-body −m·u0·r and +m·u0·q and the Munk moments among them, so
//! N_h = ∂(Y, N)/∂(v, r) and N_v = ∂(Z, M)/∂(w, q) directly.

use nalgebra::{Complex, Matrix2, Matrix3, SMatrix, Vector2};
use serde::Serialize;

use crate::analysis::trim::{straight_run, Trim, TrimError};
use crate::model::forces::Controls;
use crate::model::motion::{Dof, Model, State};

/// Central-difference step, relative to max(1, |x|) (m/s, rad/s, rad). The cross-flow terms v|v| have a kink in
/// their second derivative at 0, where a central difference is off by (their coefficient)·h instead of O(h²):
/// 1e-7 keeps that bias near 1e-7 of Y_v while the rounding error stays as small.
const STEP: f64 = 1e-7;

/// Index of each variable in the force Jacobian's columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Var {
    U = 0,
    V,
    W,
    P,
    Q,
    R,
    Roll,
    Pitch,
    Rudder,
    SternPlane,
}

/// ∂τ/∂(u, v, w, p, q, r, φ, θ, δr, δs) at an operating point: the 6 loads (rows X, Y, Z, K, M, N) against 10
/// variables (SI, per rad).
pub type ForceJacobian = SMatrix<f64, 6, 10>;

/// The force Jacobian of the model at a state and controls, by central differences of the model's own forces.
pub fn force_jacobian(model: &Model, state: &State, controls: &Controls) -> ForceJacobian {
    let mut jacobian = ForceJacobian::zeros();
    for (j, var) in [
        Var::U,
        Var::V,
        Var::W,
        Var::P,
        Var::Q,
        Var::R,
        Var::Roll,
        Var::Pitch,
        Var::Rudder,
        Var::SternPlane,
    ]
    .into_iter()
    .enumerate()
    {
        let load = |delta: f64| {
            let (mut s, mut c) = (*state, *controls);
            match var {
                Var::U => s.velocity_m_s.x += delta,
                Var::V => s.velocity_m_s.y += delta,
                Var::W => s.velocity_m_s.z += delta,
                Var::P => s.rate_rad_s.x += delta,
                Var::Q => s.rate_rad_s.y += delta,
                Var::R => s.rate_rad_s.z += delta,
                Var::Roll => s.attitude_rad.x += delta,
                Var::Pitch => s.attitude_rad.y += delta,
                Var::Rudder => c.rudder_rad += delta,
                Var::SternPlane => c.stern_plane_rad += delta,
            }
            model.forces(&s, &c).total()
        };
        let h = STEP * value_of(state, controls, var).abs().max(1.0);
        jacobian.set_column(j, &((load(h) - load(-h)) / (2.0 * h)));
    }
    jacobian
}

/// The value of a variable at an operating point.
fn value_of(state: &State, controls: &Controls, var: Var) -> f64 {
    match var {
        Var::U => state.velocity_m_s.x,
        Var::V => state.velocity_m_s.y,
        Var::W => state.velocity_m_s.z,
        Var::P => state.rate_rad_s.x,
        Var::Q => state.rate_rad_s.y,
        Var::R => state.rate_rad_s.z,
        Var::Roll => state.attitude_rad.x,
        Var::Pitch => state.attitude_rad.y,
        Var::Rudder => controls.rudder_rad,
        Var::SternPlane => controls.stern_plane_rad,
    }
}

/// The 12-state Jacobian A = ∂ẏ/∂y and the control matrix B = ∂ẏ/∂(δr, δs) of the model's 6-DOF right-hand side
/// (y = [x, y, z, φ, θ, ψ, u, v, w, p, q, r]) at the trim, by central differences.
pub fn rhs_jacobian(model: &Model, trim: &Trim) -> (SMatrix<f64, 12, 12>, SMatrix<f64, 12, 2>) {
    let y0 = trim.state.to_array6();
    let rhs = |y: &[f64; 12], c: &Controls| SMatrix::<f64, 12, 1>::from_row_slice(&model.derivative_6dof(y, c));
    let mut a = SMatrix::<f64, 12, 12>::zeros();
    for j in 0..12 {
        let h = STEP * y0[j].abs().max(1.0);
        let (mut plus, mut minus) = (y0, y0);
        plus[j] += h;
        minus[j] -= h;
        a.set_column(
            j,
            &((rhs(&plus, &trim.controls) - rhs(&minus, &trim.controls)) / (2.0 * h)),
        );
    }
    let mut b = SMatrix::<f64, 12, 2>::zeros();
    for j in 0..2 {
        let shifted = |delta: f64| {
            let mut c = trim.controls;
            if j == 0 {
                c.rudder_rad += delta;
            } else {
                c.stern_plane_rad += delta;
            }
            rhs(&y0, &c)
        };
        b.set_column(j, &((shifted(STEP) - shifted(-STEP)) / (2.0 * STEP)));
    }
    (a, b)
}

/// The linear derivatives of both planes, dimensional (SI) and prime (reference §4: lengths by L, speed by U,
/// forces by ½ρL²U², moments by ½ρL³U²). JSON keys as printed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct Derivatives {
    /// ∂Y/∂v (N·s/m).
    pub Y_v: f64,
    /// ∂Y/∂r (N·s), with −m·u0.
    pub Y_r: f64,
    /// ∂N/∂v (N·s).
    pub N_v: f64,
    /// ∂N/∂r (N·m·s), with −m·x_G·u0.
    pub N_r: f64,
    /// ∂Y/∂δr (N/rad).
    pub Y_delta_r: f64,
    /// ∂N/∂δr (N·m/rad).
    pub N_delta_r: f64,
    /// ∂Z/∂w (N·s/m).
    pub Z_w: f64,
    /// ∂Z/∂q (N·s), with +m·u0.
    pub Z_q: f64,
    /// ∂M/∂w (N·s).
    pub M_w: f64,
    /// ∂M/∂q (N·m·s).
    pub M_q: f64,
    /// ∂M/∂θ (N·m/rad): the hydrostatic restoring moment −BG·W·cos θ (and the trim's other θ terms).
    pub M_theta: f64,
    /// ∂Z/∂δs (N/rad).
    pub Z_delta_s: f64,
    /// ∂M/∂δs (N·m/rad).
    pub M_delta_s: f64,
    /// Y′v = Y_v/(½ρL²U).
    pub Y_v_prime: f64,
    /// Y′r = Y_r/(½ρL³U).
    pub Y_r_prime: f64,
    /// N′v = N_v/(½ρL³U).
    pub N_v_prime: f64,
    /// N′r = N_r/(½ρL⁴U).
    pub N_r_prime: f64,
    /// Y′δr = Y_δr/(½ρL²U²).
    pub Y_delta_r_prime: f64,
    /// N′δr = N_δr/(½ρL³U²).
    pub N_delta_r_prime: f64,
    /// Z′w = Z_w/(½ρL²U).
    pub Z_w_prime: f64,
    /// Z′q = Z_q/(½ρL³U).
    pub Z_q_prime: f64,
    /// M′w = M_w/(½ρL³U).
    pub M_w_prime: f64,
    /// M′q = M_q/(½ρL⁴U).
    pub M_q_prime: f64,
    /// M′θ = M_θ/(½ρL³U²).
    pub M_theta_prime: f64,
    /// Z′δs = Z_δs/(½ρL²U²).
    pub Z_delta_s_prime: f64,
    /// M′δs = M_δs/(½ρL³U²).
    pub M_delta_s_prime: f64,
}

/// The prime-system scale ½ρ·L^power·U^speed_power.
fn prime_scale(model: &Model, speed_m_s: f64, length_power: i32, speed_power: i32) -> f64 {
    let length = model.vehicle.hull.length_m();
    0.5 * model.coefficients.density_kg_m3 * length.powi(length_power) * speed_m_s.powi(speed_power)
}

impl Derivatives {
    /// The horizontal derivatives from the 3-DOF trim's force Jacobian, the vertical ones from the 6-DOF trim's.
    fn new(model: &Model, horizontal: &ForceJacobian, h_speed: f64, vertical: &ForceJacobian, v_speed: f64) -> Self {
        let (y, n, z, m) = (1, 5, 2, 4);
        let hp = |l, s| prime_scale(model, h_speed, l, s);
        let vp = |l, s| prime_scale(model, v_speed, l, s);
        let d = |j: &ForceJacobian, row: usize, var: Var| j[(row, var as usize)];
        let (hj, vj) = (horizontal, vertical);
        Self {
            Y_v: d(hj, y, Var::V),
            Y_r: d(hj, y, Var::R),
            N_v: d(hj, n, Var::V),
            N_r: d(hj, n, Var::R),
            Y_delta_r: d(hj, y, Var::Rudder),
            N_delta_r: d(hj, n, Var::Rudder),
            Z_w: d(vj, z, Var::W),
            Z_q: d(vj, z, Var::Q),
            M_w: d(vj, m, Var::W),
            M_q: d(vj, m, Var::Q),
            M_theta: d(vj, m, Var::Pitch),
            Z_delta_s: d(vj, z, Var::SternPlane),
            M_delta_s: d(vj, m, Var::SternPlane),
            Y_v_prime: d(hj, y, Var::V) / hp(2, 1),
            Y_r_prime: d(hj, y, Var::R) / hp(3, 1),
            N_v_prime: d(hj, n, Var::V) / hp(3, 1),
            N_r_prime: d(hj, n, Var::R) / hp(4, 1),
            Y_delta_r_prime: d(hj, y, Var::Rudder) / hp(2, 2),
            N_delta_r_prime: d(hj, n, Var::Rudder) / hp(3, 2),
            Z_w_prime: d(vj, z, Var::W) / vp(2, 1),
            Z_q_prime: d(vj, z, Var::Q) / vp(3, 1),
            M_w_prime: d(vj, m, Var::W) / vp(3, 1),
            M_q_prime: d(vj, m, Var::Q) / vp(4, 1),
            M_theta_prime: d(vj, m, Var::Pitch) / vp(3, 2),
            Z_delta_s_prime: d(vj, z, Var::SternPlane) / vp(2, 2),
            M_delta_s_prime: d(vj, m, Var::SternPlane) / vp(3, 2),
        }
    }
}

/// The horizontal plane's linear stability (sway–yaw pair) about the 3-DOF trim.
#[derive(Debug, Clone, PartialEq)]
pub struct HorizontalStability {
    /// The straight run linearised about.
    pub trim: Trim,
    /// Y_v, Y_r, N_v, N_r, Y_δr, N_δr (SI).
    pub n_h: Matrix2<f64>,
    /// (Y_δr, N_δr).
    pub b_h: Vector2<f64>,
    /// Eigenvalues of M_h⁻¹·N_h (1/s), slow first.
    pub eigenvalues: [Complex<f64>; 2],
    /// C = Y′v·N′r − N′v·Y′r = det N′_h; > 0 is straight-line stable.
    pub criterion: f64,
    /// Neutral point x_np = N_v/Y_v (m, body x).
    pub neutral_point_x_m: f64,
    /// Nomoto gain K (1/s): the steady yaw rate per rudder angle.
    pub nomoto_k_per_s: f64,
    /// Nomoto time constants T1, T2 (s) and the zero T3 (s).
    pub nomoto_t1_t2_t3_s: [f64; 3],
}

impl HorizontalStability {
    /// Linearises the model about its 3-DOF straight-run trim at the file's steady speed.
    pub fn of_straight_run(model: &Model) -> Result<Self, TrimError> {
        Ok(Self::at(model, &straight_run(model, None, Dof::Three)?))
    }

    /// Linearises the model about a trim.
    pub fn at(model: &Model, trim: &Trim) -> Self {
        Self::from_jacobian(model, trim, &force_jacobian(model, &trim.state, &trim.controls))
    }

    /// The sway–yaw system from the force Jacobian at the trim.
    fn from_jacobian(model: &Model, trim: &Trim, j: &ForceJacobian) -> Self {
        let (y, n) = (1, 5);
        let (v, r, rudder) = (Var::V as usize, Var::R as usize, Var::Rudder as usize);
        let n_h = Matrix2::new(j[(y, v)], j[(y, r)], j[(n, v)], j[(n, r)]);
        let b_h = Vector2::new(j[(y, rudder)], j[(n, rudder)]);
        let m = model.mass_matrix();
        let m_h = Matrix2::new(m[(1, 1)], m[(1, 5)], m[(5, 1)], m[(5, 5)]);
        let m_inv = m_h
            .try_inverse()
            .expect("the sway–yaw mass matrix is positive definite");
        let a = m_inv * n_h;
        let b = m_inv * b_h;

        let speed = trim.speed_m_s;
        let criterion = n_h.determinant() / (prime_scale(model, speed, 2, 1) * prime_scale(model, speed, 4, 1));

        let (trace, det) = (a.trace(), a.determinant());
        let disc = Complex::new(trace * trace - 4.0 * det, 0.0).sqrt();
        let mut eigenvalues = [(Complex::from(trace) - disc) / 2.0, (Complex::from(trace) + disc) / 2.0];
        eigenvalues.sort_by(|p, q| p.re.abs().total_cmp(&q.re.abs()));
        let (nomoto_k_per_s, nomoto_t1_t2_t3_s) = nomoto_of_sway_yaw(&a, &b);
        Self {
            trim: *trim,
            n_h,
            b_h,
            eigenvalues,
            criterion,
            neutral_point_x_m: n_h[(1, 0)] / n_h[(0, 0)],
            nomoto_k_per_s,
            nomoto_t1_t2_t3_s,
        }
    }

    /// Both eigenvalues have negative real parts.
    pub fn stable(&self) -> bool {
        self.eigenvalues.iter().all(|e| e.re < 0.0)
    }

    /// The slow mode's time constant (s): −1/Re λ of the eigenvalue nearest zero (negative when it grows).
    pub fn slow_time_constant_s(&self) -> f64 {
        -1.0 / self.eigenvalues[0].re
    }

    /// The first-order Nomoto time constant T = T1 + T2 − T3 (s).
    pub fn nomoto_t_s(&self) -> f64 {
        let [t1, t2, t3] = self.nomoto_t1_t2_t3_s;
        t1 + t2 - t3
    }
}

/// Nomoto's gain K (1/s) and time constants [T1, T2, T3] (s) of a yaw-rate transfer function
/// r/δ(s) = (b1·s + b0) / (s² + a1·s + a0) = K(1 + T3·s) / ((1 + T1·s)(1 + T2·s)) (Nomoto 1957; Fossen 2021,
/// §7.2): K = b0/a0, T1·T2 = 1/a0, T1 + T2 = a1/a0, T3 = b1/b0. A complex pair of poles (an oscillatory yaw) has no
/// real T1, T2: both are then their real part, (T1 + T2)/2.
pub fn nomoto_of_transfer(a1: f64, a0: f64, b1: f64, b0: f64) -> (f64, [f64; 3]) {
    let sum = a1 / a0;
    let product = 1.0 / a0;
    let root = (sum * sum - 4.0 * product).max(0.0).sqrt();
    (b0 / a0, [0.5 * (sum + root), 0.5 * (sum - root), b1 / b0])
}

/// Nomoto's K (1/s) and [T1, T2, T3] (s) of the linear sway–yaw model ν̇ = A·ν + B·δ, ν = (v, r): its r/δ(s) is
/// (B_r·s + (A_rv·B_v − A_vv·B_r)) / (s² − tr A·s + det A) ([`nomoto_of_transfer`]).
pub fn nomoto_of_sway_yaw(a: &Matrix2<f64>, b: &Vector2<f64>) -> (f64, [f64; 3]) {
    let b0 = a[(1, 0)] * b.x - a[(0, 0)] * b.y;
    nomoto_of_transfer(-a.trace(), a.determinant(), b.y, b0)
}

/// The vertical plane's linear stability (heave–pitch with θ) about the 6-DOF trim.
#[derive(Debug, Clone, PartialEq)]
pub struct VerticalStability {
    /// The trim linearised about.
    pub trim: Trim,
    /// Eigenvalues of the (w, q, θ) system (1/s), slow first.
    pub eigenvalues: Vec<Complex<f64>>,
    /// C_v = Z′w·M′q − M′w·Z′q = det N′_v (the restoring moment neglected); > 0 is stable at high speed.
    pub criterion: f64,
}

impl VerticalStability {
    /// Linearises the heave–pitch system about a 6-DOF trim.
    pub fn at(model: &Model, trim: &Trim) -> Self {
        Self::from_jacobian(model, trim, &force_jacobian(model, &trim.state, &trim.controls))
    }

    /// The heave–pitch system from the force Jacobian at the trim.
    fn from_jacobian(model: &Model, trim: &Trim, j: &ForceJacobian) -> Self {
        let (z, m_row) = (2, 4);
        let (w, q, theta) = (Var::W as usize, Var::Q as usize, Var::Pitch as usize);
        let n_v = Matrix2::new(j[(z, w)], j[(z, q)], j[(m_row, w)], j[(m_row, q)]);
        let mm = model.mass_matrix();
        let m_v = Matrix2::new(mm[(2, 2)], mm[(2, 4)], mm[(4, 2)], mm[(4, 4)]);
        let m_inv = m_v
            .try_inverse()
            .expect("the heave–pitch mass matrix is positive definite");
        let a_wq = m_inv * n_v;
        let a_theta = m_inv * Vector2::new(j[(z, theta)], j[(m_row, theta)]);
        // θ̇ = q·cos φ − r·sin φ at the trim's roll.
        let cos_roll = trim.state.attitude_rad.x.cos();
        let a = Matrix3::new(
            a_wq[(0, 0)],
            a_wq[(0, 1)],
            a_theta.x,
            a_wq[(1, 0)],
            a_wq[(1, 1)],
            a_theta.y,
            0.0,
            cos_roll,
            0.0,
        );
        let mut eigenvalues: Vec<Complex<f64>> = a.complex_eigenvalues().iter().copied().collect();
        sort_slow_first(&mut eigenvalues);
        let speed = trim.speed_m_s;
        let criterion = n_v.determinant() / (prime_scale(model, speed, 2, 1) * prime_scale(model, speed, 4, 1));
        Self {
            trim: *trim,
            eigenvalues,
            criterion,
        }
    }

    /// Every eigenvalue has a negative real part.
    pub fn stable(&self) -> bool {
        self.eigenvalues.iter().all(|e| e.re < 0.0)
    }
}

/// Which motion an eigenvalue of the full system belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModeKind {
    /// u.
    Surge,
    /// v, r.
    SwayYaw,
    /// w, q, θ.
    HeavePitch,
    /// p, φ.
    Roll,
}

impl ModeKind {
    /// The name printed and written to JSON.
    pub fn name(self) -> &'static str {
        match self {
            ModeKind::Surge => "surge",
            ModeKind::SwayYaw => "sway-yaw",
            ModeKind::HeavePitch => "heave-pitch",
            ModeKind::Roll => "roll",
        }
    }
}

/// One eigenvalue of the full system with the motion its eigenvector is mostly made of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// The eigenvalue (1/s).
    pub eigenvalue: Complex<f64>,
    /// The motion.
    pub kind: ModeKind,
}

/// The eight non-trivial eigenvalues of the 12-state Jacobian about the 6-DOF trim (the position and the heading
/// give four zero eigenvalues: nothing restores them), each with its mode.
pub fn six_dof_modes(model: &Model, trim: &Trim) -> Vec<Mode> {
    let (a, _) = rhs_jacobian(model, trim);
    // The states with dynamics: φ, θ, u, v, w, p, q, r (the x, y, z, ψ columns are zero in their rows).
    const STATES: [usize; 8] = [3, 4, 6, 7, 8, 9, 10, 11];
    let sub = SMatrix::<f64, 8, 8>::from_fn(|i, j| a[(STATES[i], STATES[j])]);
    let length = model.vehicle.hull.length_m();
    let speed = trim.speed_m_s;
    // Non-dimensional weights: velocities by U, rates by U/L, angles as they are.
    let scale = [
        1.0,
        1.0,
        1.0 / speed,
        1.0 / speed,
        1.0 / speed,
        length / speed,
        length / speed,
        length / speed,
    ];
    let group = |i: usize| match STATES[i] {
        6 => ModeKind::Surge,
        7 | 11 => ModeKind::SwayYaw,
        8 | 10 | 4 => ModeKind::HeavePitch,
        _ => ModeKind::Roll,
    };
    let mut modes: Vec<Mode> = sub
        .complex_eigenvalues()
        .iter()
        .map(|&lambda| {
            let vector = eigenvector(&sub, lambda);
            let kinds = [ModeKind::Surge, ModeKind::SwayYaw, ModeKind::HeavePitch, ModeKind::Roll];
            let energy = |kind: ModeKind| -> f64 {
                (0..8)
                    .filter(|&i| group(i) == kind)
                    .map(|i| (vector[i] * scale[i]).norm_sqr())
                    .sum()
            };
            let kind = kinds
                .into_iter()
                .max_by(|p, q| energy(*p).total_cmp(&energy(*q)))
                .expect("four kinds");
            Mode {
                eigenvalue: lambda,
                kind,
            }
        })
        .collect();
    modes.sort_by(|p, q| {
        (p.kind as u8)
            .cmp(&(q.kind as u8))
            .then(p.eigenvalue.re.abs().total_cmp(&q.eigenvalue.re.abs()))
            .then(p.eigenvalue.im.total_cmp(&q.eigenvalue.im))
    });
    modes
}

/// The eigenvector of `a` for the eigenvalue λ, by two steps of inverse iteration on a slightly shifted λ.
fn eigenvector(a: &SMatrix<f64, 8, 8>, lambda: Complex<f64>) -> SMatrix<Complex<f64>, 8, 1> {
    let shift = lambda + Complex::new(1e-9 * (1.0 + lambda.norm()), 0.0);
    let shifted = a.map(Complex::from) - SMatrix::<Complex<f64>, 8, 8>::identity() * shift;
    let lu = shifted.lu();
    let mut x = SMatrix::<Complex<f64>, 8, 1>::from_element(Complex::new(1.0, 0.0));
    for _ in 0..2 {
        if let Some(next) = lu.solve(&x) {
            let norm = next.norm();
            if norm.is_finite() && norm > 0.0 {
                x = next / Complex::from(norm);
            }
        }
    }
    x
}

/// Sorts eigenvalues by |Re λ| (the slowest first), then by Im λ.
pub fn sort_slow_first(values: &mut [Complex<f64>]) {
    values.sort_by(|p, q| p.re.abs().total_cmp(&q.re.abs()).then(p.im.total_cmp(&q.im)));
}

/// The time constant −1/Re λ (s) of a real eigenvalue; negative when the mode grows.
pub fn time_constant_s(lambda: Complex<f64>) -> f64 {
    -1.0 / lambda.re
}

/// The period 2π/|Im λ| (s) of an oscillatory eigenvalue, `None` for a real one.
pub fn period_s(lambda: Complex<f64>) -> Option<f64> {
    (lambda.im.abs() > 1e-12).then(|| std::f64::consts::TAU / lambda.im.abs())
}

/// The damping ratio ζ = −Re λ/|λ|.
pub fn damping_ratio(lambda: Complex<f64>) -> f64 {
    -lambda.re / lambda.norm()
}

/// Everything `dorsal stability` reports for one configuration at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Stability {
    /// The speed (m/s).
    pub speed_m_s: f64,
    /// The 6-DOF trim (the 3-DOF one is in `horizontal`).
    pub trim_6dof: Trim,
    /// The linear derivatives of both planes.
    pub derivatives: Derivatives,
    /// The sway–yaw pair.
    pub horizontal: HorizontalStability,
    /// The heave–pitch system.
    pub vertical: VerticalStability,
    /// The full system's modes.
    pub six_dof: Vec<Mode>,
}

impl Stability {
    /// Trims the model at `speed_m_s` (the file's steady speed when `None`) and linearises it.
    pub fn analyse(model: &Model, speed_m_s: Option<f64>) -> Result<Self, TrimError> {
        let trim3 = straight_run(model, speed_m_s, Dof::Three)?;
        let trim6 = straight_run(model, Some(trim3.speed_m_s), Dof::Six)?;
        // One force Jacobian per trim serves its plane's system and the derivatives.
        let j3 = force_jacobian(model, &trim3.state, &trim3.controls);
        let j6 = force_jacobian(model, &trim6.state, &trim6.controls);
        let horizontal = HorizontalStability::from_jacobian(model, &trim3, &j3);
        let vertical = VerticalStability::from_jacobian(model, &trim6, &j6);
        let derivatives = Derivatives::new(model, &j3, trim3.speed_m_s, &j6, trim6.speed_m_s);
        Ok(Self {
            speed_m_s: trim3.speed_m_s,
            trim_6dof: trim6,
            derivatives,
            horizontal,
            vertical,
            six_dof: six_dof_modes(model, &trim6),
        })
    }
}
