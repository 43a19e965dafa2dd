//! The candidate models of identification as linear state-space systems ẋ = A·x + B·δ + c about the trial's
//! straight run: Nomoto's first- and second-order yaw models, the linear sway–yaw model and the linear heave–pitch
//! model. Each names its free parameters (the entries of A, B and the constant c that estimation fits) and its
//! fixed ones (kinematics), and simulates itself with the input held between samples (zero-order hold, the exact
//! discretisation of the linear system).

use nalgebra::{DMatrix, DVector};

use super::record::Channel;

/// Which model is identified.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelKind {
    /// Nomoto's first order: T·ṙ + r = K·δ.
    Nomoto1,
    /// Nomoto's second order: T1·T2·r̈ + (T1 + T2)·ṙ + r = K·(δ + T3·δ̇).
    Nomoto2,
    /// The linear model: sway–yaw (v, r; rudder) or heave–pitch (w, q, θ; stern planes).
    Linear,
}

impl ModelKind {
    /// Every model.
    pub const ALL: [ModelKind; 3] = [ModelKind::Nomoto1, ModelKind::Nomoto2, ModelKind::Linear];

    /// Its key (`--model`, JSON).
    pub fn key(self) -> &'static str {
        match self {
            ModelKind::Nomoto1 => "nomoto1",
            ModelKind::Nomoto2 => "nomoto2",
            ModelKind::Linear => "linear",
        }
    }

    /// The model for a key.
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.key() == key)
    }

    /// What it is, in words.
    pub fn description(self) -> &'static str {
        match self {
            ModelKind::Nomoto1 => "Nomoto's first-order yaw model T·ṙ + r = K·δ (horizontal plane)",
            ModelKind::Nomoto2 => "Nomoto's second-order yaw model T1·T2·r̈ + (T1+T2)·ṙ + r = K·(δ + T3·δ̇)",
            ModelKind::Linear => {
                "the linear sway–yaw model (horizontal) or heave–pitch model (vertical): ẋ = A·x + B·δ"
            }
        }
    }
}

/// A parameter's place in (A, B, c).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Slot {
    /// A[row, column].
    A(usize, usize),
    /// B[row].
    B(usize),
    /// c[row].
    C(usize),
}

/// A model's structure: its states (the first `measured` of them are channels of the record), its input, its
/// free parameters and its fixed entries of A.
#[derive(Debug, Clone, PartialEq)]
pub struct Structure {
    /// The model.
    pub kind: ModelKind,
    /// Its states' channels; None for a state no channel measures (Nomoto 2's second state).
    pub states: Vec<Option<Channel>>,
    /// The input: the rudder or the stern planes.
    pub input: Channel,
    slots: Vec<(&'static str, Slot)>,
    fixed: Vec<(usize, usize, f64)>,
}

impl Structure {
    /// The structure of `kind` in the horizontal (`vertical` false) or vertical plane.
    pub fn new(kind: ModelKind, vertical: bool) -> Self {
        use Channel::*;
        use Slot::{A, B, C};
        let (states, input, slots, fixed) = match (kind, vertical) {
            (ModelKind::Nomoto1, _) => (
                vec![Some(YawRate)],
                Rudder,
                vec![("A_rr", A(0, 0)), ("B_r", B(0)), ("c_r", C(0))],
                vec![],
            ),
            // The observable canonical form: x1 = r, ẋ1 = −a1·x1 + x2 + b1·δ, ẋ2 = −a0·x1 + b0·δ + c.
            (ModelKind::Nomoto2, _) => (
                vec![Some(YawRate), None],
                Rudder,
                vec![
                    ("minus_a1", A(0, 0)),
                    ("minus_a0", A(1, 0)),
                    ("b1", B(0)),
                    ("b0", B(1)),
                    ("c", C(1)),
                ],
                vec![(0, 1, 1.0)],
            ),
            (ModelKind::Linear, false) => (
                vec![Some(Sway), Some(YawRate)],
                Rudder,
                vec![
                    ("A_vv", A(0, 0)),
                    ("A_vr", A(0, 1)),
                    ("A_rv", A(1, 0)),
                    ("A_rr", A(1, 1)),
                    ("B_v", B(0)),
                    ("B_r", B(1)),
                    ("c_v", C(0)),
                    ("c_r", C(1)),
                ],
                vec![],
            ),
            // θ̇ = q: the kinematic row is fixed (roll neglected).
            (ModelKind::Linear, true) => (
                vec![Some(Heave), Some(PitchRate), Some(Pitch)],
                SternPlane,
                vec![
                    ("A_ww", A(0, 0)),
                    ("A_wq", A(0, 1)),
                    ("A_wtheta", A(0, 2)),
                    ("A_qw", A(1, 0)),
                    ("A_qq", A(1, 1)),
                    ("A_qtheta", A(1, 2)),
                    ("B_w", B(0)),
                    ("B_q", B(1)),
                    ("c_w", C(0)),
                    ("c_q", C(1)),
                ],
                vec![(2, 1, 1.0)],
            ),
        };
        Self {
            kind,
            states,
            input,
            slots,
            fixed,
        }
    }

    /// The number of states.
    pub fn order(&self) -> usize {
        self.states.len()
    }

    /// The measured states' channels, in state order.
    pub fn measured(&self) -> Vec<Channel> {
        self.states.iter().flatten().copied().collect()
    }

    /// The free parameters' names.
    pub fn names(&self) -> Vec<&'static str> {
        self.slots.iter().map(|(n, _)| *n).collect()
    }

    /// The number of free parameters.
    pub fn parameter_count(&self) -> usize {
        self.slots.len()
    }

    /// (A, B, c) of a parameter vector.
    pub fn system(&self, p: &[f64]) -> System {
        let n = self.order();
        let mut a = DMatrix::zeros(n, n);
        let mut b = DVector::zeros(n);
        let mut c = DVector::zeros(n);
        for &(row, col, value) in &self.fixed {
            a[(row, col)] = value;
        }
        for ((_, slot), &value) in self.slots.iter().zip(p) {
            match *slot {
                Slot::A(row, col) => a[(row, col)] = value,
                Slot::B(row) => b[row] = value,
                Slot::C(row) => c[row] = value,
            }
        }
        System { a, b, c }
    }

    /// The rows of ẋ that equation error regresses, and for each its regressors: the states and the input and 1
    /// (the parameters of that row, in parameter order). Nomoto 2 regresses r̈ (its second state is not measured:
    /// `super::estimate` forms its equation).
    pub fn rows(&self) -> Vec<(usize, Vec<usize>)> {
        let mut rows: Vec<(usize, Vec<usize>)> = Vec::new();
        for (index, (_, slot)) in self.slots.iter().enumerate() {
            let row = match *slot {
                Slot::A(row, _) | Slot::B(row) | Slot::C(row) => row,
            };
            match rows.iter_mut().find(|(r, _)| *r == row) {
                Some((_, params)) => params.push(index),
                None => rows.push((row, vec![index])),
            }
        }
        rows
    }

    /// What the regressor of parameter `index` is: a state's column, the input, or the constant.
    pub fn regressor(&self, index: usize) -> Regressor {
        match self.slots[index].1 {
            Slot::A(_, col) => Regressor::State(col),
            Slot::B(_) => Regressor::Input,
            Slot::C(_) => Regressor::Constant,
        }
    }
}

/// What multiplies a parameter in its row of ẋ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Regressor {
    /// A state.
    State(usize),
    /// The input.
    Input,
    /// 1.
    Constant,
}

/// A continuous linear system ẋ = A·x + B·δ + c.
#[derive(Debug, Clone, PartialEq)]
pub struct System {
    /// The state matrix (1/s).
    pub a: DMatrix<f64>,
    /// The input vector (per s per rad of input).
    pub b: DVector<f64>,
    /// The constant (a trim offset).
    pub c: DVector<f64>,
}

/// Most states a model has.
pub const MAX_ORDER: usize = 3;

/// A state vector (the unused entries 0).
pub type StateVector = [f64; MAX_ORDER];

impl System {
    /// The states at every time from `x0`, the input of sample k held over (t_k−1, t_k] (zero-order hold, as
    /// `dorsal run` records a step: the sample at a step's time still shows the old angle), by the exact discretisation exp([[A, B, c], [0, 0, 0], [0, 0, 0]]·Δt). None if it diverges.
    pub fn simulate(&self, time_s: &[f64], u: &[f64], x0: StateVector) -> Option<Vec<StateVector>> {
        let n = self.a.nrows();
        let mut augmented = DMatrix::zeros(n + 2, n + 2);
        augmented.view_mut((0, 0), (n, n)).copy_from(&self.a);
        augmented.view_mut((0, n), (n, 1)).copy_from(&self.b);
        augmented.view_mut((0, n + 1), (n, 1)).copy_from(&self.c);
        let mut states = Vec::with_capacity(time_s.len());
        states.push(x0);
        let mut step: Option<(f64, Discrete)> = None;
        let mut x = x0;
        for k in 1..time_s.len() {
            let dt = time_s[k] - time_s[k - 1];
            if !matches!(step, Some((h, _)) if (h - dt).abs() <= 1e-9 * dt) {
                step = Some((dt, Discrete::of(&(&augmented * dt).exp(), n)));
            }
            let (_, d) = step.as_ref().expect("just set");
            let mut next = [0.0; MAX_ORDER];
            for (i, value) in next.iter_mut().enumerate().take(n) {
                *value = (0..n).map(|j| d.phi[i][j] * x[j]).sum::<f64>() + d.gamma_u[i] * u[k] + d.gamma_c[i];
            }
            if !next.iter().all(|v| v.is_finite() && v.abs() < 1e12) {
                return None;
            }
            x = next;
            states.push(x);
        }
        Some(states)
    }
}

/// One step of the discretised system: x⁺ = Φ·x + Γu·u + Γc.
#[derive(Debug, Clone, Copy)]
struct Discrete {
    phi: [[f64; MAX_ORDER]; MAX_ORDER],
    gamma_u: StateVector,
    gamma_c: StateVector,
}

impl Discrete {
    /// From the exponential of the augmented matrix.
    fn of(exp: &DMatrix<f64>, n: usize) -> Self {
        let mut d = Discrete {
            phi: [[0.0; MAX_ORDER]; MAX_ORDER],
            gamma_u: [0.0; MAX_ORDER],
            gamma_c: [0.0; MAX_ORDER],
        };
        for i in 0..n {
            for j in 0..n {
                d.phi[i][j] = exp[(i, j)];
            }
            d.gamma_u[i] = exp[(i, n)];
            d.gamma_c[i] = exp[(i, n + 1)];
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_first_order_lag_steps_as_its_exponential() {
        // ṙ = −r/T + (K/T)·δ with T = 2 s, K = 3: r(t) = K·(1 − e^(−t/T)) for a unit step.
        let s = Structure::new(ModelKind::Nomoto1, false);
        let system = s.system(&[-0.5, 1.5, 0.0]);
        let t: Vec<f64> = (0..101).map(|i| 0.1 * i as f64).collect();
        let x = system.simulate(&t, &[1.0; 101], [0.0; MAX_ORDER]).unwrap();
        for k in [10, 50, 100] {
            let exact = 3.0 * (1.0 - (-t[k] / 2.0).exp());
            assert!((x[k][0] - exact).abs() < 1e-12, "{} vs {exact}", x[k][0]);
        }
    }
}
