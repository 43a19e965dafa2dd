//! A run's waves (reference `waves.md`; docs/waves.md): the sea's undisturbed flow at the vehicle and the
//! first-order loads it brings, as the engine adds them to the equations of motion.
//!
//! * The orbital velocity at the body's origin enters the relative velocity of every velocity-dependent term
//!   exactly as a current does (`current` module): ṗ = R·ν_r + v_c + u_w. Its variation along the hull, to first
//!   order the gradient g = ∂u_w/∂x (body axes), enters the strips and the fins ([`STRIP_FAMILIES`]): the strip at
//!   x meets v + x·r − x·g_y sideways and w − x·q − x·g_z vertically, so those families see the body rates shifted
//!   to (p, q + g_z, r − g_y). The Munk, lift and rigid-body terms keep the body's own rates.
//! * The water's acceleration a_w along the vehicle's path (∂u/∂t + (ṗ·∇)u, linear in the wave) and its gradient
//!   along the body's axis give the long-wave diffraction force D = M_A·[a_w; α_w], α_w = (0, −∂a_z/∂x, ∂a_y/∂x)
//!   in body axes: each strip's and each fin's added mass times the water's acceleration there, to first order in
//!   k·x (a pitch acceleration q̇ moves the strip at x by −x·q̇ in z, a yaw acceleration ṙ by x·ṙ in y).
//! * The Froude–Krylov wrench is the undisturbed pressure integrated over the hull, section by section
//!   ([`FroudeKrylovSeries`], exact in each section and along the axis).
//! * In the relative velocity ν_r = ν − Rᵀ·u_w the equations of motion M·ν̇ = τ(ν_r) + FK + D become
//!   M·ν̇_r = τ(ν_r) + FK + D − M·[a_w; 0]: a neutrally buoyant body in long waves moves with the water.

use nalgebra::{Matrix3, Vector3, Vector6};

use crate::model::forces::{Controls, Family, ForceBreakdown, Wrench};
use crate::model::motion::{Dof, FinnedModel, State};
use crate::model::vehicle::Vehicle;
use crate::waves::loads::{FroudeKrylovSeries, Revolution};
use crate::waves::{Cx, PressureTerm, Sea, WaveError};

use super::sample::RunSample;

/// The families whose loads come from the local cross-flow of each strip or fin, and so from the orbital flow's
/// variation along the hull (module docs).
pub const STRIP_FAMILIES: [Family; 5] = [
    Family::CrossflowDrag,
    Family::Rudder,
    Family::SternPlanes,
    Family::DorsalFin,
    Family::VentralFin,
];

/// A run's sea and what the vehicle's hull needs to feel it.
#[derive(Debug, Clone, PartialEq)]
pub struct RunWaves {
    sea: Sea,
    terms: Vec<PressureTerm>,
    /// Each term's order of the Froude–Krylov series (for any attitude).
    orders: Vec<usize>,
    series: FroudeKrylovSeries,
    density_kg_m3: f64,
    /// The depth where a 3-DOF run (which has no depth state) meets the waves (m).
    plane_depth_m: Option<f64>,
}

/// What the waves do at one instant: the water's motion at the vehicle and the Froude–Krylov wrench.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveAction {
    /// The orbital velocity at the body's origin, NED (m/s).
    pub water_velocity_ned_m_s: Vector3<f64>,
    /// The water's acceleration at the origin along the vehicle's path, body axes (m/s²).
    pub water_acceleration_body_m_s2: Vector3<f64>,
    /// The gradient of that acceleration along the body's axis as an angular acceleration, (0, −∂a_z/∂x, ∂a_y/∂x)
    /// (rad/s², module docs).
    pub water_angular_acceleration_body_rad_s2: Vector3<f64>,
    /// The shift of the body rates that the strips and fins see, (0, g_z, −g_y) with g = ∂u_w/∂x in body axes
    /// (rad/s, module docs).
    pub strip_rate_shift_rad_s: Vector3<f64>,
    /// The Froude–Krylov wrench on the hull, body axes (N, N·m).
    pub froude_krylov: Wrench,
}

impl RunWaves {
    /// The waves of a run of `vehicle` in `dof` starting at `depth0_m`: `None` in a calm sea (computed exactly as
    /// without waves). Refused (naming `period_s` or `tp_s`): a component shorter than the hull's long-wave
    /// series converges for ([`FroudeKrylovSeries::shortest_wavelength_m`]).
    pub fn new(
        sea: Sea,
        vehicle: &Vehicle,
        density_kg_m3: f64,
        dof: Dof,
        depth0_m: f64,
        irregular: bool,
    ) -> Result<Option<Self>, WaveError> {
        if sea.is_calm() {
            return Ok(None);
        }
        let stations = &vehicle.stations;
        let body = Revolution::hull(&vehicle.hull, stations.tail_end_x_m, stations.nose_tip_x_m);
        let series = FroudeKrylovSeries::new(&body);
        let shortest = sea
            .components
            .iter()
            .map(|c| std::f64::consts::TAU / c.wavenumber_rad_m)
            .fold(f64::INFINITY, f64::min);
        if shortest < series.shortest_wavelength_m() {
            let (field, period) = if irregular {
                ("tp_s", "peak period")
            } else {
                ("period_s", "period")
            };
            return Err(WaveError {
                field,
                value: String::new(),
                reason: format!(
                    "too short for the vehicle: the sea's shortest wavelength is {} m, under the {} m its hull's \
                     long-wave loads hold for (give a longer {period})",
                    crate::model::vehicle::short_number(shortest),
                    crate::model::vehicle::short_number(series.shortest_wavelength_m())
                ),
            });
        }
        let terms = sea.terms();
        Ok(Some(Self {
            orders: terms.iter().map(|t| series.order_for(&t.wave_vector)).collect(),
            terms,
            sea,
            series,
            density_kg_m3,
            plane_depth_m: (dof == Dof::Three).then_some(depth0_m),
        }))
    }

    /// The sea.
    pub fn sea(&self) -> &Sea {
        &self.sea
    }

    /// Where the body's origin meets the waves: its position, at the plane's depth in 3-DOF (m).
    pub fn origin_m(&self, position_m: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(position_m.x, position_m.y, self.plane_depth_m.unwrap_or(position_m.z))
    }

    /// The surface elevation η (m, up) above the vehicle's north, east position at `t_s`.
    pub fn elevation_m(&self, position_m: &Vector3<f64>, t_s: f64) -> f64 {
        self.sea.elevation_m(position_m.x, position_m.y, t_s)
    }

    /// The orbital velocity at the vehicle's origin at `t_s`, NED (m/s).
    pub fn velocity_ned(&self, position_m: &Vector3<f64>, t_s: f64) -> Vector3<f64> {
        let r = self.origin_m(position_m);
        self.terms
            .iter()
            .map(|term| term.velocity(term.kinematic_pressure(&r, t_s)).map(|c| c.re))
            .sum()
    }

    /// The waves' action at `t_s` on the vehicle at `position_m` with attitude `world_from_body`, moving over
    /// ground at `path_velocity_ned_m_s` less the waves' own orbital velocity (the convective term of a linear wave
    /// is linear in the vehicle's speed only) (module docs).
    pub fn action(
        &self,
        t_s: f64,
        position_m: &Vector3<f64>,
        world_from_body: &Matrix3<f64>,
        path_velocity_ned_m_s: &Vector3<f64>,
    ) -> WaveAction {
        let r = self.origin_m(position_m);
        let body_from_world = world_from_body.transpose();
        // A complex vector turned by a real matrix: its real and imaginary parts each.
        let turn = |v: &Vector3<Cx>| {
            let re = body_from_world * v.map(|c| c.re);
            let im = body_from_world * v.map(|c| c.im);
            re.zip_map(&im, Cx::new)
        };
        let mut velocity = Vector3::zeros();
        let mut acceleration = Vector3::zeros();
        let mut angular = Vector3::zeros();
        let mut gradient = Vector3::<Cx>::zeros();
        let mut fk = Wrench::zeros();
        for (term, &order) in self.terms.iter().zip(&self.orders) {
            let p = term.kinematic_pressure(&r, t_s);
            let u = term.velocity(p);
            velocity += u.map(|c| c.re);
            // d/dt along the path of a field ∝ e^(a·r + iωt): (iω + a·ṗ)·û.
            let a = &term.wave_vector;
            let rate = Cx::new(0.0, term.angular_frequency_rad_s)
                + a.x * path_velocity_ned_m_s.x
                + a.y * path_velocity_ned_m_s.y
                + a.z * path_velocity_ned_m_s.z;
            let a_body = turn(&(u * rate));
            acceleration += a_body.map(|c| c.re);
            let b = turn(a);
            angular += Vector3::new(0.0, -(b.x * a_body.z).re, (b.x * a_body.y).re);
            gradient += u * b.x;
            let wrench = self.series.wrench_to_order(p * self.density_kg_m3, &b, order);
            fk += Wrench::from_fn(|i, _| wrench[i].re);
        }
        WaveAction {
            water_velocity_ned_m_s: velocity,
            water_acceleration_body_m_s2: acceleration,
            water_angular_acceleration_body_rad_s2: angular,
            strip_rate_shift_rad_s: {
                let g = body_from_world * gradient.map(|c| c.re);
                Vector3::new(0.0, g.z, -g.y)
            },
            froude_krylov: fk,
        }
    }
}

impl RunWaves {
    /// `forces` (the model's families at `sample`) with the waves' two: their action on the vehicle as the sample
    /// has it, moving through the water at its velocity and with the water's current `current_ned_m_s`.
    pub fn with_loads(
        &self,
        forces: ForceBreakdown,
        models: &FinnedModel,
        sample: &RunSample,
        current_ned_m_s: Vector3<f64>,
    ) -> ForceBreakdown {
        let world_from_body = sample.state.kinematics().attitude.world_from_body();
        let path = world_from_body * sample.state.velocity_m_s + current_ned_m_s;
        let action = self.action(sample.time_s, &sample.state.position_m, &world_from_body, &path);
        let local = action.strip_forces(models, &sample.state, &sample.actual, sample.fin_fraction);
        let mut forces = forces;
        for family in STRIP_FAMILIES {
            forces.set(family, local.get(family));
        }
        forces.with_waves(action.froude_krylov, action.diffraction(models, sample.fin_fraction))
    }
}

impl WaveAction {
    /// The long-wave diffraction wrench D = M_A·[a_w; α_w] (module docs) of the vehicle `models` with the fin
    /// erected to `fraction` (N, N·m).
    pub fn diffraction(&self, models: &FinnedModel, fraction: f64) -> Wrench {
        let mut accel = Vector6::zeros();
        accel
            .fixed_rows_mut::<3>(0)
            .copy_from(&self.water_acceleration_body_m_s2);
        accel
            .fixed_rows_mut::<3>(3)
            .copy_from(&self.water_angular_acceleration_body_rad_s2);
        models.added_mass(fraction) * accel
    }

    /// Every force family of `models` at `state` and `controls` with the body rates shifted as the strips and fins
    /// see them in the orbital flow (module docs); only [`STRIP_FAMILIES`] of it are the waves' local flow.
    pub fn strip_forces(
        &self,
        models: &FinnedModel,
        state: &State,
        controls: &Controls,
        fraction: f64,
    ) -> ForceBreakdown {
        let mut kinematics = state.kinematics();
        kinematics.rate_rad_s += self.strip_rate_shift_rad_s;
        models.forces_with(&kinematics, controls, fraction)
    }

    /// What the waves add to the relative velocity's rates (u̇, v̇, ẇ, ṗ, q̇, ṙ): M⁻¹·(FK + D − M·[a_w; 0] + ΔS),
    /// ΔS the strips' and fins' change in the local flow (module docs); in 3-DOF the (u, v, r) rows.
    pub fn relative_rates(
        &self,
        models: &FinnedModel,
        state: &State,
        controls: &Controls,
        fraction: f64,
        dof: Dof,
    ) -> Vector6<f64> {
        let mut linear = Vector6::zeros();
        linear
            .fixed_rows_mut::<3>(0)
            .copy_from(&self.water_acceleration_body_m_s2);
        let (local, plain) = (
            self.strip_forces(models, state, controls, fraction),
            models.forces(state, controls, fraction),
        );
        let strips: Wrench = STRIP_FAMILIES
            .iter()
            .filter(|&&f| plain.has(f))
            .map(|&f| local.get(f) - plain.get(f))
            .sum();
        let load =
            self.froude_krylov + self.diffraction(models, fraction) - models.total_mass(fraction) * linear + strips;
        models.load_rates(&load, fraction, dof)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::motion::Model;
    use crate::waves::loads::{component_loads, BodyWater, Held};

    fn remus() -> (Vehicle, FinnedModel) {
        let vehicle = Vehicle::default_remus();
        let models = FinnedModel::fixed(Model::new(&vehicle).unwrap());
        (vehicle, models)
    }

    #[test]
    fn held_still_the_runs_froude_krylov_is_the_wave_tanks() {
        // The vehicle held level at 3 m heading 30° in a 1 m, 5 s wave toward 100° in 20 m of water: at every
        // instant the run's wrench is the real part of the tank's amplitudes turned by e^(iωt).
        let (vehicle, models) = remus();
        let density = models.nearest(0.0).coefficients.density_kg_m3;
        let sea = Sea::regular(1.0, 5.0, 100.0, Some(20.0)).unwrap();
        let waves = RunWaves::new(sea.clone(), &vehicle, density, Dof::Six, 3.0, false)
            .unwrap()
            .unwrap();
        let stations = &vehicle.stations;
        let body = Revolution::hull(&vehicle.hull, stations.tail_end_x_m, stations.nose_tip_x_m);
        let position = Vector3::new(4.0, -2.0, 3.0);
        let held = Held {
            position_m: position,
            heading_rad: 30f64.to_radians(),
        };
        let water = BodyWater {
            density_kg_m3: density,
            axial_added_mass_kg: 0.0,
            cross_flow_factor: 1.0,
        };
        let tank = component_loads(&sea.components[0], sea.water_depth_m, &body, held, water);
        let attitude = crate::model::conventions::AttitudeTrig::new(0.0, 0.0, held.heading_rad);
        let w = sea.components[0].angular_frequency_rad_s;
        for t in [0.0, 0.9, 2.2, 3.7] {
            let action = waves.action(t, &position, &attitude.world_from_body(), &Vector3::zeros());
            for i in 0..6 {
                let expected = (tank.froude_krylov[i] * Cx::from_polar(1.0, w * t)).re;
                assert!(
                    (action.froude_krylov[i] - expected).abs() < 1e-9 * (1.0 + expected.abs()),
                    "t {t} row {i}: {} vs {expected}",
                    action.froude_krylov[i]
                );
            }
            // Its flow is the sea's at the origin.
            let (velocity, acceleration) = sea.flow_at(&position, t);
            assert!((action.water_velocity_ned_m_s - velocity).norm() < 1e-12);
            let body_acceleration = attitude.world_from_body().transpose() * acceleration;
            assert!((action.water_acceleration_body_m_s2 - body_acceleration).norm() < 1e-12);
        }
    }

    #[test]
    fn moving_through_the_wave_the_vehicle_meets_it_at_the_encounter_frequency() {
        // Heading into a head sea at U, the water's acceleration along the path is (iω + ik·U)·û: the convective
        // term multiplies the local one by 1 + k·U/ω (1.21 at 6 s and 2 m/s).
        let (vehicle, models) = remus();
        let density = models.nearest(0.0).coefficients.density_kg_m3;
        let sea = Sea::regular(1.0, 6.0, 180.0, None).unwrap();
        let c = sea.components[0];
        let waves = RunWaves::new(sea.clone(), &vehicle, density, Dof::Six, 3.0, false)
            .unwrap()
            .unwrap();
        let level = crate::model::conventions::AttitudeTrig::new(0.0, 0.0, 0.0).world_from_body();
        let position = Vector3::new(0.0, 0.0, 3.0);
        let speed = 2.0;
        let still = waves.action(0.7, &position, &level, &Vector3::zeros());
        let moving = waves.action(0.7, &position, &level, &Vector3::new(speed, 0.0, 0.0));
        let ratio = 1.0 + c.wavenumber_rad_m * speed / c.angular_frequency_rad_s;
        let (u, _) = sea.flow_at(&position, 0.7);
        let local = still.water_acceleration_body_m_s2;
        assert!((moving.water_acceleration_body_m_s2 - local * ratio).norm() < 1e-12 * (1.0 + local.norm()));
        assert!((moving.water_velocity_ned_m_s - u).norm() < 1e-15);
        // The Froude–Krylov wrench is the undisturbed pressure's: the vehicle's speed does not change it.
        assert_eq!(moving.froude_krylov, still.froude_krylov);
    }

    #[test]
    fn the_strips_see_the_orbital_flows_gradient_along_the_hull() {
        // Pitched 10° and heading 40° in a 4 s wave toward 120°: the shift (0, g_z, −g_y) is the body-axes gradient
        // of the orbital velocity along the hull, by central differences over ±1 cm.
        let (vehicle, models) = remus();
        let density = models.nearest(0.0).coefficients.density_kg_m3;
        let sea = Sea::regular(0.8, 4.0, 120.0, None).unwrap();
        let waves = RunWaves::new(sea, &vehicle, density, Dof::Six, 3.0, false)
            .unwrap()
            .unwrap();
        let attitude = crate::model::conventions::AttitudeTrig::new(0.1, 10f64.to_radians(), 40f64.to_radians());
        let world_from_body = attitude.world_from_body();
        let position = Vector3::new(1.0, 2.0, 3.0);
        let t = 1.3;
        let action = waves.action(t, &position, &world_from_body, &Vector3::zeros());
        let axis = world_from_body * Vector3::x();
        let h = 0.01;
        let g_ned =
            (waves.velocity_ned(&(position + axis * h), t) - waves.velocity_ned(&(position - axis * h), t)) / (2.0 * h);
        let g = world_from_body.transpose() * g_ned;
        let shift = action.strip_rate_shift_rad_s;
        assert!(
            shift.x == 0.0 && (shift.y - g.z).abs() < 1e-6 && (shift.z + g.y).abs() < 1e-6,
            "{shift:?} vs {g:?}"
        );
        assert!(g.norm() > 0.01, "{g:?}");
        // With the shift, the strip families' loads change (only they are taken from it: the gyroscopic and Munk
        // terms keep the body's own rates); the body lift, of the velocity alone, does not.
        let state = State {
            position_m: position,
            attitude_rad: Vector3::new(0.1, 10f64.to_radians(), 40f64.to_radians()),
            ..State::straight(1.4)
        };
        let controls = Controls::default();
        let (local, plain) = (
            action.strip_forces(&models, &state, &controls, 0.0),
            models.forces(&state, &controls, 0.0),
        );
        assert_ne!(local.get(Family::CrossflowDrag), plain.get(Family::CrossflowDrag));
        assert_ne!(local.get(Family::Rudder), plain.get(Family::Rudder));
        assert_eq!(local.get(Family::BodyLift), plain.get(Family::BodyLift));
    }

    #[test]
    fn a_wave_shorter_than_the_series_holds_is_refused_naming_its_period() {
        let (vehicle, models) = remus();
        let density = models.nearest(0.0).coefficients.density_kg_m3;
        let sea = Sea::regular(0.01, 0.5, 0.0, None).unwrap();
        let err = RunWaves::new(sea, &vehicle, density, Dof::Six, 3.0, false).unwrap_err();
        assert!(err.field == "period_s" && err.reason.contains("too short"), "{err}");
        let calm = Sea::regular(0.0, 6.0, 0.0, None).unwrap();
        assert!(RunWaves::new(calm, &vehicle, density, Dof::Six, 3.0, false)
            .unwrap()
            .is_none());
    }
}
