//! Ocean currents (reference `currents-guidance.md` §1; Fossen 2021 §10.3): the water's velocity in the earth frame
//! (NED: x north, y east, z down), given by its speed V_c, the direction β_c it flows **toward** (degrees clockwise
//! from north = x) and an optional vertical speed w_c; uniform, as a piecewise-linear depth profile, and slowly
//! varying (a first-order Gauss–Markov process on speed and direction, seeded and saturated).
//!
//! How the engine uses it: the integrated body velocity is the velocity relative to the water, ν_r = ν − ν_c, so
//! every hydrodynamic load (added-mass inertia and Coriolis, damping and cross-flow, body lift, fin lift and drag,
//! the propeller) sees the relative flow. For a current constant in NED the rigid body's M_RB·ν̇ + C_RB(ν)·ν equals
//! M_RB·ν̇_r + C_RB(ν_r)·ν_r (Fossen 2021 §10.3), so the relative motion is the still-water motion exactly (Galilean
//! invariance) and the position moves by R·ν_r + v_c. A current that changes along the vehicle's path (in time or
//! with depth) adds the rigid body's share of the water's acceleration, −M_RB·Rᵀ·a_c (Fossen's model: no
//! Froude–Krylov force).

use crate::model::vehicle::exact_number;
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use super::limits::MAX_DURATION_S;
use super::program::ProgramError;
use crate::model::motion::{Dof, State};

/// The largest current speed a run accepts (m/s): twice the vehicle's own speed, well beyond any survey area's.
pub const MAX_CURRENT_M_S: f64 = 3.0;
/// The largest vertical current a run accepts (m/s).
pub const MAX_VERTICAL_CURRENT_M_S: f64 = 0.5;
/// The step of the Gauss–Markov process (s): its noise is drawn once per step, whatever the integrator's steps,
/// and interpolated smoothly between (so a run is reproducible and the integrator sees a smooth input).
pub const GAUSS_MARKOV_STEP_S: f64 = 1.0;
/// The deepest depth a profile may name (m).
const MAX_PROFILE_DEPTH_M: f64 = 11_000.0;

/// A current as a maneuver file's `[current]` table gives it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Current {
    /// Speed V_c (m/s); with a profile, leave it out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_m_s: Option<f64>,
    /// Direction β_c the water flows toward (deg, clockwise from north = x); with a profile, leave it out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction_deg: Option<f64>,
    /// Vertical speed w_c (m/s, positive down).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub vertical_m_s: f64,
    /// A depth profile: rows `[depth_m, speed_m_s, direction_deg]`, by increasing depth, interpolated linearly and
    /// constant beyond its ends.
    #[serde(default, skip_serializing_if = "Vec::is_empty", deserialize_with = "profile_rows")]
    pub profile: Vec<[f64; 3]>,
    /// A slowly varying current: Gauss–Markov deviations of speed and direction about the uniform or profile values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gauss_markov: Option<GaussMarkov>,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// A profile's rows, each exactly three numbers `[depth_m, speed_m_s, direction_deg]` (a longer or shorter row is
/// refused, not cut or padded).
fn profile_rows<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<Vec<[f64; 3]>, D::Error> {
    let rows = Vec::<Vec<f64>>::deserialize(deserializer)?;
    rows.into_iter()
        .enumerate()
        .map(|(i, row)| {
            <[f64; 3]>::try_from(row.as_slice()).map_err(|_| {
                serde::de::Error::custom(format!(
                    "row {i} has {} numbers: a row is [depth_m, speed_m_s, direction_deg]",
                    row.len()
                ))
            })
        })
        .collect()
}

/// First-order Gauss–Markov deviations δ of the current's speed and direction (Fossen 2021 §10.3.1):
/// δ̇ + μ·δ = w, w white noise of intensity σ, sampled every [`GAUSS_MARKOV_STEP_S`]; the speed V̄ + δ_V is
/// saturated to [`GaussMarkov::min_speed_m_s`, `GaussMarkov::max_speed_m_s`], the direction's deviation to
/// ±[`GaussMarkov::max_direction_change_deg`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaussMarkov {
    /// μ (1/s): the inverse of the deviations' correlation time.
    #[serde(default = "default_mu")]
    pub mu_per_s: f64,
    /// σ of the speed's noise (m/s per √s): the deviation's standard deviation settles at σ/√(2μ).
    #[serde(default = "default_sigma_speed")]
    pub speed_sigma: f64,
    /// σ of the direction's noise (deg per √s).
    #[serde(default = "default_sigma_direction")]
    pub direction_sigma_deg: f64,
    /// The slowest speed (m/s).
    #[serde(default)]
    pub min_speed_m_s: f64,
    /// The fastest speed (m/s).
    #[serde(default = "default_max_speed")]
    pub max_speed_m_s: f64,
    /// The largest change of direction from its mean (deg).
    #[serde(default = "default_max_direction_change")]
    pub max_direction_change_deg: f64,
    /// The seed of the noise: one seed, one current.
    pub seed: u64,
}

fn default_mu() -> f64 {
    0.01
}
fn default_sigma_speed() -> f64 {
    0.005
}
fn default_sigma_direction() -> f64 {
    0.5
}
fn default_max_speed() -> f64 {
    MAX_CURRENT_M_S
}
fn default_max_direction_change() -> f64 {
    30.0
}

impl Current {
    /// A uniform current of `speed_m_s` toward `direction_deg`.
    pub fn uniform(speed_m_s: f64, direction_deg: f64) -> Self {
        Self {
            speed_m_s: Some(speed_m_s),
            direction_deg: Some(direction_deg),
            ..Default::default()
        }
    }

    /// Checks every field, naming it (`current.profile[1]`).
    pub fn validate(&self) -> Result<(), ProgramError> {
        if !self.profile.is_empty() && (self.speed_m_s.is_some() || self.direction_deg.is_some()) {
            return Err(bad_current(
                "profile",
                "gives the speed and direction at each depth: leave out speed_m_s and direction_deg".into(),
            ));
        }
        if let Some(v) = self.speed_m_s {
            check_speed("speed_m_s", v)?;
        }
        if let Some(d) = self.direction_deg {
            check_direction("direction_deg", d)?;
        }
        let w = self.vertical_m_s;
        if !(w.is_finite() && w.abs() <= MAX_VERTICAL_CURRENT_M_S) {
            return Err(bad_current(
                "vertical_m_s",
                format!("{w}: allowed [-{MAX_VERTICAL_CURRENT_M_S}, {MAX_VERTICAL_CURRENT_M_S}] m/s"),
            ));
        }
        // Without a profile the current is uniform: both its speed and its direction, none taken for granted.
        if self.profile.is_empty() {
            for (field, given) in [("speed_m_s", self.speed_m_s), ("direction_deg", self.direction_deg)] {
                if given.is_none() {
                    return Err(bad_current(
                        field,
                        "missing: a current gives speed_m_s and direction_deg (a uniform current), or a non-empty \
                         profile of [depth_m, speed_m_s, direction_deg] rows"
                            .into(),
                    ));
                }
            }
        }
        self.validate_profile()?;
        if let Some(g) = &self.gauss_markov {
            validate_gauss_markov(g)?;
        }
        Ok(())
    }

    /// The profile's rows: depths increasing within range, speeds and directions in range.
    fn validate_profile(&self) -> Result<(), ProgramError> {
        for (i, &[depth, v, d]) in self.profile.iter().enumerate() {
            let row = format!("profile[{i}]");
            if !(depth.is_finite() && (0.0..=MAX_PROFILE_DEPTH_M).contains(&depth)) {
                return Err(bad_current(
                    &row,
                    format!("depth {depth}: allowed [0, {MAX_PROFILE_DEPTH_M}] m"),
                ));
            }
            if i > 0 && depth <= self.profile[i - 1][0] {
                return Err(bad_current(
                    &row,
                    format!(
                        "depth {depth}: the rows go by increasing depth (the row before is at {} m)",
                        self.profile[i - 1][0]
                    ),
                ));
            }
            check_speed(&row, v)?;
            check_direction(&row, d)?;
        }
        Ok(())
    }

    /// The mean speed (m/s) and direction (rad) at `depth_m` (the profile's, else the uniform values).
    fn mean_at(&self, depth_m: f64) -> (f64, f64) {
        let Some(first) = self.profile.first() else {
            return (
                self.speed_m_s.unwrap_or(0.0),
                self.direction_deg.unwrap_or(0.0).to_radians(),
            );
        };
        let last = self.profile[self.profile.len() - 1];
        let row = if depth_m <= first[0] {
            [first[1], first[2]]
        } else if depth_m >= last[0] {
            [last[1], last[2]]
        } else {
            let j = self.profile.partition_point(|r| r[0] <= depth_m);
            let (a, b) = (self.profile[j - 1], self.profile[j]);
            let s = (depth_m - a[0]) / (b[0] - a[0]);
            // The direction goes the short way round between the rows.
            let turn = (b[2] - a[2] + 540.0).rem_euclid(360.0) - 180.0;
            [a[1] + s * (b[1] - a[1]), a[2] + s * turn]
        };
        (row[0], row[1].to_radians())
    }
}

/// A current ready to be evaluated along a run: its Gauss–Markov deviations drawn once, for the longest run.
#[derive(Debug, Clone, PartialEq)]
pub struct CurrentField {
    current: Current,
    /// The speed's deviation at each step (m/s).
    speed_deviation: Vec<f64>,
    /// The direction's deviation at each step (rad).
    direction_deviation: Vec<f64>,
    /// The velocity of a current that is the same everywhere and always (m/s, NED).
    uniform: Option<Vector3<f64>>,
}

impl CurrentField {
    /// The field of `current` (validated).
    pub fn new(current: &Current) -> Self {
        let (speed_deviation, direction_deviation) = match &current.gauss_markov {
            Some(g) => draw(g),
            None => (Vec::new(), Vec::new()),
        };
        let mut field = Self {
            current: current.clone(),
            speed_deviation,
            direction_deviation,
            uniform: None,
        };
        if current.profile.is_empty() && current.gauss_markov.is_none() {
            field.uniform = Some(field.velocity_ned(0.0, 0.0));
        }
        field
    }

    /// The water's velocity in NED at time `t_s` and depth `depth_m` (m/s).
    pub fn velocity_ned(&self, t_s: f64, depth_m: f64) -> Vector3<f64> {
        if let Some(v) = self.uniform {
            return v;
        }
        let (mut speed, mut direction) = self.current.mean_at(depth_m);
        if let Some(g) = &self.current.gauss_markov {
            speed = (speed + smooth(&self.speed_deviation, t_s)).clamp(g.min_speed_m_s, g.max_speed_m_s);
            let limit = g.max_direction_change_deg.to_radians();
            direction += smooth(&self.direction_deviation, t_s).clamp(-limit, limit);
        }
        let (s, c) = direction.sin_cos();
        Vector3::new(speed * c, speed * s, self.current.vertical_m_s)
    }

    /// The water's acceleration along the vehicle's path, d v_c(t, z(t))/dt in NED (m/s²), at depth `depth_m`
    /// moving down at `depth_rate_m_s`: zero for a current that is uniform and constant.
    pub fn acceleration_ned(&self, t_s: f64, depth_m: f64, depth_rate_m_s: f64) -> Vector3<f64> {
        if self.uniform.is_some() || (self.current.gauss_markov.is_none() && self.current.profile.len() < 2) {
            return Vector3::zeros();
        }
        // A central difference over a millisecond: the interpolants are smooth in time and piecewise linear in
        // depth, so it is exact to rounding away from the profile's rows.
        let h: f64 = 1e-3;
        let back = h.min(t_s.max(0.0));
        let ahead = self.velocity_ned(t_s + h, depth_m + depth_rate_m_s * h);
        let behind = self.velocity_ned(t_s - back, depth_m - depth_rate_m_s * back);
        (ahead - behind) / (h + back)
    }

    /// The velocity of a current that is the same everywhere and always (m/s, NED), if it is one.
    pub fn uniform_velocity_ned(&self) -> Option<Vector3<f64>> {
        self.uniform
    }

    /// Whether the water moves at all (a current of zero speed, no profile, no noise is still water).
    pub fn moves(&self) -> bool {
        let c = &self.current;
        c.speed_m_s.unwrap_or(0.0) != 0.0
            || c.vertical_m_s != 0.0
            || c.profile.iter().any(|r| r[1] != 0.0)
            || c.gauss_markov.is_some()
    }
}

/// A run's current: its field and the depth where a 3-DOF run (which has no depth state) meets it.
#[derive(Debug, Clone, PartialEq)]
pub struct RunCurrent {
    field: CurrentField,
    plane_depth_m: Option<f64>,
}

impl RunCurrent {
    /// The current of a run in `dof` starting at `depth0_m`; `None` where the water does not move (still water,
    /// computed exactly as without a current).
    pub fn new(current: &Current, dof: Dof, depth0_m: f64) -> Option<Self> {
        let field = CurrentField::new(current);
        field.moves().then(|| Self {
            field,
            plane_depth_m: (dof == Dof::Three).then_some(depth0_m),
        })
    }

    /// The field.
    pub fn field(&self) -> &CurrentField {
        &self.field
    }

    /// The depth at which the vehicle in `state` meets the water (m).
    pub fn depth_m(&self, state: &State) -> f64 {
        self.plane_depth_m.unwrap_or(state.position_m.z)
    }

    /// The water's velocity in NED at the vehicle at time `t_s` (m/s).
    pub fn velocity_at(&self, t_s: f64, state: &State) -> Vector3<f64> {
        self.field.velocity_ned(t_s, self.depth_m(state))
    }
}

/// The water's velocity in NED at the vehicle at `sample` in a run's `current` (m/s): zero in still water.
pub fn water_at(current: Option<&RunCurrent>, sample: &super::sample::RunSample) -> Vector3<f64> {
    current.map_or_else(Vector3::zeros, |c| c.velocity_at(sample.time_s, &sample.state))
}

/// The Gauss–Markov deviations of speed and direction at each step of [`GAUSS_MARKOV_STEP_S`] up to the longest
/// run: the exact discretisation δ_{k+1} = e^{−μh}·δ_k + σ·√((1 − e^{−2μh})/(2μ))·n_k, n_k standard normal,
/// from δ_0 = 0.
fn draw(g: &GaussMarkov) -> (Vec<f64>, Vec<f64>) {
    let h = GAUSS_MARKOV_STEP_S;
    let steps = (MAX_DURATION_S / h).ceil() as usize + 3;
    let decay = (-g.mu_per_s * h).exp();
    let spread = ((1.0 - decay * decay) / (2.0 * g.mu_per_s)).sqrt();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(g.seed);
    let (mut speed, mut direction) = (vec![0.0; steps], vec![0.0; steps]);
    for k in 1..steps {
        let (a, b): (f64, f64) = (StandardNormal.sample(&mut rng), StandardNormal.sample(&mut rng));
        speed[k] = decay * speed[k - 1] + g.speed_sigma * spread * a;
        direction[k] = decay * direction[k - 1] + g.direction_sigma_deg.to_radians() * spread * b;
    }
    (speed, direction)
}

/// The sequence `values` (one per [`GAUSS_MARKOV_STEP_S`]) at `t_s`: a cubic Hermite interpolant with
/// central-difference slopes (continuous with its derivative, so the integrator sees a smooth forcing).
fn smooth(values: &[f64], t_s: f64) -> f64 {
    let last = values.len() - 1;
    let x = (t_s / GAUSS_MARKOV_STEP_S).clamp(0.0, (last - 1) as f64);
    let k = (x.floor() as usize).min(last - 1);
    let s = x - k as f64;
    let at = |i: isize| values[i.clamp(0, last as isize) as usize];
    let k = k as isize;
    let (p0, p1) = (at(k), at(k + 1));
    let (m0, m1) = (0.5 * (at(k + 1) - at(k - 1)), 0.5 * (at(k + 2) - at(k)));
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * p0 + (s3 - 2.0 * s2 + s) * m0 + (-2.0 * s3 + 3.0 * s2) * p1 + (s3 - s2) * m1
}

/// A current's field that fails, named under `current.`.
fn bad_current(field: &str, reason: String) -> ProgramError {
    ProgramError {
        field: format!("current.{field}"),
        reason,
    }
}

/// A current speed in [0, [`MAX_CURRENT_M_S`]] m/s.
fn check_speed(field: &str, v: f64) -> Result<(), ProgramError> {
    if !(v.is_finite() && (0.0..=MAX_CURRENT_M_S).contains(&v)) {
        return Err(bad_current(
            field,
            format!("{}: allowed [0, {MAX_CURRENT_M_S}] m/s", exact_number(v)),
        ));
    }
    Ok(())
}

/// A direction in [-360, 360] deg.
fn check_direction(field: &str, v: f64) -> Result<(), ProgramError> {
    if !(v.is_finite() && v.abs() <= 360.0) {
        return Err(bad_current(
            field,
            format!("{}: allowed [-360, 360] deg", exact_number(v)),
        ));
    }
    Ok(())
}

/// The Gauss–Markov variation's rates, spreads and bounds.
fn validate_gauss_markov(g: &GaussMarkov) -> Result<(), ProgramError> {
    let field = |name: &str| format!("gauss_markov.{name}");
    if !(g.mu_per_s.is_finite() && g.mu_per_s > 0.0 && g.mu_per_s <= 10.0) {
        return Err(bad_current(
            &field("mu_per_s"),
            format!("{}: allowed (0, 10] 1/s", exact_number(g.mu_per_s)),
        ));
    }
    for (name, v, unit) in [
        ("speed_sigma", g.speed_sigma, "m/s per √s"),
        ("direction_sigma_deg", g.direction_sigma_deg, "deg per √s"),
    ] {
        if !(v.is_finite() && (0.0..=10.0).contains(&v)) {
            return Err(bad_current(
                &field(name),
                format!("{}: allowed [0, 10] {unit}", exact_number(v)),
            ));
        }
    }
    check_speed(&field("min_speed_m_s"), g.min_speed_m_s)?;
    check_speed(&field("max_speed_m_s"), g.max_speed_m_s)?;
    if g.min_speed_m_s > g.max_speed_m_s {
        return Err(bad_current(
            &field("min_speed_m_s"),
            format!("{}: above max_speed_m_s ({})", g.min_speed_m_s, g.max_speed_m_s),
        ));
    }
    let change = g.max_direction_change_deg;
    if !(change.is_finite() && (0.0..=180.0).contains(&change)) {
        return Err(bad_current(
            &field("max_direction_change_deg"),
            format!("{change}: allowed [0, 180] deg"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_uniform_current_flows_toward_its_direction_and_does_not_accelerate() {
        let field = CurrentField::new(&Current::uniform(0.3, 90.0));
        let v = field.velocity_ned(12.0, 10.0);
        assert!(v.x.abs() < 1e-15 && (v.y - 0.3).abs() < 1e-15 && v.z == 0.0, "{v}");
        assert_eq!(field.acceleration_ned(12.0, 10.0, 0.5), Vector3::zeros());
    }

    #[test]
    fn a_profile_interpolates_linearly_the_short_way_round_and_is_constant_beyond_its_ends() {
        let current = Current {
            profile: vec![[0.0, 0.4, 350.0], [20.0, 0.2, 10.0]],
            ..Default::default()
        };
        current.validate().unwrap();
        let field = CurrentField::new(&current);
        let speed_direction = |z: f64| {
            let v = field.velocity_ned(0.0, z);
            (v.xy().norm(), v.y.atan2(v.x).to_degrees())
        };
        let (s, d) = speed_direction(10.0);
        assert!((s - 0.3).abs() < 1e-12 && d.abs() < 1e-9, "midway: {s} m/s toward {d}°");
        let (s, d) = speed_direction(15.0);
        assert!((s - 0.25).abs() < 1e-12 && (d - 5.0).abs() < 1e-9, "{s} {d}");
        assert_eq!(speed_direction(-5.0), speed_direction(0.0));
        assert_eq!(speed_direction(500.0), speed_direction(20.0));
        // Going down at 2 m/s through the profile, the water the vehicle meets changes at 2 m/s times its gradient
        // with depth (which slows it by 0.01 m/s per metre and turns it by 1° per metre).
        let a = field.acceleration_ned(0.0, 5.0, 2.0);
        let gradient = (field.velocity_ned(0.0, 5.0 + 1e-5) - field.velocity_ned(0.0, 5.0 - 1e-5)) / 2e-5;
        assert!((a - 2.0 * gradient).norm() < 1e-6, "{a} against {}", 2.0 * gradient);
        let (speed_rate, turn_rate) = (
            a.dot(&field.velocity_ned(0.0, 5.0).normalize()),
            1f64.to_radians() * 2.0,
        );
        assert!((speed_rate + 0.02).abs() < 1e-6, "{speed_rate}");
        assert!((a.norm().powi(2) - speed_rate.powi(2) - (0.35 * turn_rate).powi(2)).abs() < 1e-6);
    }

    #[test]
    fn a_gauss_markov_current_is_reproducible_per_seed_and_stays_within_its_bounds() {
        let noisy = |seed: u64| Current {
            gauss_markov: Some(GaussMarkov {
                mu_per_s: 0.05,
                speed_sigma: 0.05,
                direction_sigma_deg: 5.0,
                min_speed_m_s: 0.1,
                max_speed_m_s: 0.4,
                max_direction_change_deg: 20.0,
                seed,
            }),
            ..Current::uniform(0.3, 45.0)
        };
        noisy(1).validate().unwrap();
        let (a, b, c) = (
            CurrentField::new(&noisy(1)),
            CurrentField::new(&noisy(1)),
            CurrentField::new(&noisy(2)),
        );
        let times: Vec<f64> = (0..3000).map(|i| 0.7 * f64::from(i)).collect();
        let history = |f: &CurrentField| times.iter().map(|&t| f.velocity_ned(t, 10.0)).collect::<Vec<_>>();
        assert_eq!(history(&a), history(&b), "one seed, one current");
        assert_ne!(history(&a), history(&c));
        let mut moved = false;
        for v in history(&a) {
            let (speed, direction) = (v.xy().norm(), v.y.atan2(v.x).to_degrees());
            assert!((0.1 - 1e-12..=0.4 + 1e-12).contains(&speed), "{speed}");
            assert!((direction - 45.0).abs() <= 20.0 + 1e-9, "{direction}");
            moved |= (speed - 0.3).abs() > 0.02;
        }
        assert!(moved, "the deviations move the current");
        // The forcing is smooth: the interpolant is continuous across a step of the noise.
        let jump = (a.velocity_ned(5.0 + 1e-9, 10.0) - a.velocity_ned(5.0 - 1e-9, 10.0)).norm();
        assert!(jump < 1e-9, "{jump}");
    }

    #[test]
    fn bad_currents_are_named_by_their_field() {
        let cases = [
            (Current::uniform(3.5, 0.0), "current.speed_m_s"),
            (Current::uniform(f64::NAN, 0.0), "current.speed_m_s"),
            (
                Current {
                    profile: vec![[10.0, 0.2, 0.0], [5.0, 0.1, 0.0]],
                    ..Default::default()
                },
                "current.profile[1]",
            ),
            (
                Current {
                    profile: vec![[0.0, 0.2, 0.0]],
                    ..Current::uniform(0.2, 0.0)
                },
                "current.profile",
            ),
            (
                Current {
                    vertical_m_s: 0.8,
                    ..Default::default()
                },
                "current.vertical_m_s",
            ),
        ];
        for (current, field) in cases {
            assert_eq!(current.validate().unwrap_err().field, field, "{current:?}");
        }
    }
}
