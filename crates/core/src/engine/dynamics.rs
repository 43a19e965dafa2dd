//! The engine's dynamics: the vehicle's fixed numbers for a run, the controls and autopilots evaluated at an
//! instant, the integrated state's derivative (the vehicle's and the servo and integrator states'), and a program
//! step fired on the state.

use crate::model::conventions::rad_from_deg;
use crate::model::forces::Controls;
use crate::model::motion::{Dof, FinnedModel, State};
use crate::model::vehicle::Vehicle;

use super::autopilot::{heading_error_rad, pid, Gains};
use super::current::RunCurrent;
use super::guidance::{leg_errors, vertical_errors, Guidance, Law, LegErrors, Waypoint};
use super::program::{FinCommand, Maneuver, PlaneCommand, RudderCommand, Step, Trigger};
use super::result::FiredEvent;
use super::sample::{RunSample, Setpoints};
use super::waves::RunWaves;
use nalgebra::Vector3;
use std::sync::Arc;

/// Servo and integrator states appended to the vehicle's.
pub const EXTRA_STATES: usize = 9;
pub(super) const SERVO_RUDDER: usize = 0;
pub(super) const SERVO_PLANE: usize = 1;
pub(super) const SERVO_DORSAL: usize = 2;
pub(super) const INT_HEADING: usize = 3;
pub(super) const INT_DEPTH: usize = 4;
pub(super) const INT_PITCH: usize = 5;
pub(super) const INT_YAW_RATE: usize = 6;
/// The guidance law's integrator (ILOS's y_int, ALOS's crab-angle estimate).
pub(super) const INT_GUIDANCE: usize = 7;
/// 3-D ALOS's pitch offset α̂.
pub(super) const INT_GUIDANCE_PITCH: usize = 8;

/// Largest plausible speed of the vehicle (m/s); faster means the model left its domain.
pub(super) const MAX_PLAUSIBLE_SPEED_M_S: f64 = 20.0;

/// What the rudder follows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum RudderMode {
    Fixed(f64),
    Heading(f64),
    YawRate(f64),
    /// The heading autopilot follows the mission's line-of-sight setpoint.
    Guidance,
}

/// What the stern planes follow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum PlaneMode {
    Fixed(f64),
    Depth(f64),
    Pitch(f64),
    /// The pitch loop follows 3-D ALOS's setpoint.
    Guidance,
}

/// The program's state between discontinuities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Mode {
    /// The mission's leg (from waypoint `leg` to `leg + 1`).
    pub(super) leg: usize,
    pub(super) rudder: RudderMode,
    pub(super) plane: PlaneMode,
    pub(super) dorsal_rad: f64,
    pub(super) deploy_from: f64,
    pub(super) deploy_target: f64,
    pub(super) deploy_start_s: f64,
    /// The propeller's thrust fraction a step set (none: the mission leg's, else 1).
    pub(super) thrust_fraction: Option<f64>,
}

/// The vehicle's fixed numbers the engine needs, in SI.
pub(super) struct Engine<'a> {
    pub(super) models: &'a FinnedModel,
    /// The current, where the water moves.
    pub(super) current: Option<Arc<RunCurrent>>,
    /// The waves, where the sea is not calm.
    pub(super) waves: Option<Arc<RunWaves>>,
    /// A mission's waypoints and guidance.
    pub(super) mission: Option<(Vec<Waypoint>, Guidance)>,
    /// The propeller's thrust fraction on each of the mission's legs ([`super::guidance::leg_thrust_fractions`]).
    pub(super) leg_thrust: Vec<f64>,
    pub(super) dof: Dof,
    pub(super) gains: Gains,
    pub(super) max_rudder_rad: f64,
    pub(super) max_dorsal_rad: f64,
    pub(super) rates_rad_s: [f64; 3],
    pub(super) servo_time_constant_s: f64,
    pub(super) deploy_time_s: f64,
    pub(super) heading0_rad: f64,
    pub(super) hull_radius_m: f64,
    pub(super) hull_reach_m: f64,
}

/// Controls, setpoints and the extra states' rates at one instant.
#[derive(Clone, Copy)]
pub(super) struct Evaluation {
    pub(super) commanded: Controls,
    pub(super) actual: Controls,
    pub(super) fraction: f64,
    pub(super) setpoints: Setpoints,
    pub(super) extra_rates: [f64; EXTRA_STATES],
}

impl Engine<'_> {
    pub(super) fn vehicle_states(&self) -> usize {
        match self.dof {
            Dof::Three => 6,
            Dof::Six => 12,
        }
    }

    pub(super) fn state_of(&self, y: &[f64]) -> State {
        match self.dof {
            Dof::Three => State::from_array3(y[..6].try_into().expect("6 states")),
            Dof::Six => State::from_array6(y[..12].try_into().expect("12 states")),
        }
    }

    /// The erected fraction of the fin at time t: a ramp at 1/deploy_time from where it was.
    pub(super) fn fraction(&self, mode: &Mode, t: f64) -> f64 {
        if self.deploy_time_s <= 0.0 || mode.deploy_from == mode.deploy_target {
            return mode.deploy_target;
        }
        let moved = (t - mode.deploy_start_s) / self.deploy_time_s;
        if mode.deploy_target > mode.deploy_from {
            (mode.deploy_from + moved).min(mode.deploy_target)
        } else {
            (mode.deploy_from - moved).max(mode.deploy_target)
        }
    }

    /// Whether the controls of a segment in this mode are the same at every instant and state: no extra states
    /// (no servo, no autopilot) and the fin's fraction not ramping.
    pub(super) fn holds_controls<const N: usize>(&self, mode: &Mode) -> bool {
        N == self.vehicle_states() && (self.deploy_time_s <= 0.0 || mode.deploy_from == mode.deploy_target)
    }

    /// The vehicle's ẏ with the controls already evaluated (a segment whose controls are held).
    pub(super) fn vehicle_derivative<const N: usize>(&self, t: f64, y: &[f64; N], e: &Evaluation) -> [f64; N] {
        let mut out = [0.0; N];
        match self.dof {
            Dof::Three => {
                let d = self
                    .models
                    .derivative_3dof(y[..6].try_into().expect("6 states"), &e.actual, e.fraction);
                out[..6].copy_from_slice(&d);
            }
            Dof::Six => {
                let d = self
                    .models
                    .derivative_6dof(y[..12].try_into().expect("12 states"), &e.actual, e.fraction);
                out[..12].copy_from_slice(&d);
            }
        }
        if let Some(current) = &self.current {
            self.add_current(current, t, y, e.fraction, &mut out);
        }
        if let Some(waves) = &self.waves {
            self.add_waves(waves, t, y, e, &mut out);
        }
        out
    }

    /// The waves' part of ẏ (`waves` module): the position moves with the orbital velocity too, and the relative
    /// velocity's rates gain M⁻¹·(FK + D − M·[a_w; 0]). `out` holds ṗ so far (R·ν_r and the current's).
    pub(super) fn add_waves(&self, waves: &RunWaves, t: f64, y: &[f64], e: &Evaluation, out: &mut [f64]) {
        let state = self.state_of(y);
        let path = Vector3::new(out[0], out[1], if self.dof == Dof::Six { out[2] } else { 0.0 });
        let world_from_body = state.kinematics().attitude.world_from_body();
        let action = waves.action(t, &state.position_m, &world_from_body, &path);
        out[0] += action.water_velocity_ned_m_s.x;
        out[1] += action.water_velocity_ned_m_s.y;
        if self.dof == Dof::Six {
            out[2] += action.water_velocity_ned_m_s.z;
        }
        let rates = action.relative_rates(self.models, &state, &e.actual, e.fraction, self.dof);
        for &(slot, k) in self.relative_slots() {
            out[slot] += rates[k];
        }
    }

    /// Where the relative velocity's rates sit in ẏ: (slot, index in (u, v, w, p, q, r)), (u, v, r) at 3..6 of a
    /// 3-DOF state, (u, v, w, p, q, r) at 6..12 in 6-DOF.
    fn relative_slots(&self) -> &'static [(usize, usize)] {
        match self.dof {
            Dof::Three => &[(3, 0), (4, 1), (5, 5)],
            Dof::Six => &[(6, 0), (7, 1), (8, 2), (9, 3), (10, 4), (11, 5)],
        }
    }

    /// The current's part of ẏ (`current` module): the position moves with the water, ṗ = R·ν_r + v_c, and a
    /// current that changes along the path adds −M⁻¹·M_RB·Rᵀ·a_c to the relative velocity's rates.
    pub(super) fn add_current(&self, current: &RunCurrent, t: f64, y: &[f64], fraction: f64, out: &mut [f64]) {
        let state = self.state_of(y);
        let depth = current.depth_m(&state);
        let water = current.field().velocity_ned(t, depth);
        out[0] += water.x;
        out[1] += water.y;
        if self.dof == Dof::Six {
            out[2] += water.z;
        }
        let depth_rate = if self.dof == Dof::Six { out[2] } else { 0.0 };
        let a = current.field().acceleration_ned(t, depth, depth_rate);
        if a == Vector3::zeros() {
            return;
        }
        let body = state.kinematics().attitude.world_from_body().transpose() * a;
        let rates = self.models.water_acceleration_rates(&body, fraction, self.dof);
        for &(slot, k) in self.relative_slots() {
            out[slot] += rates[k];
        }
    }

    /// The output sample at t with held controls (as [`Engine::sample_at`] gives it in such a segment).
    pub(super) fn held_sample(&self, t: f64, y: &[f64], e: &Evaluation) -> RunSample {
        let state = self.state_of(y);
        RunSample {
            time_s: t,
            state,
            commanded: e.commanded,
            actual: e.actual,
            fin_fraction: e.fraction,
            setpoints: e.setpoints,
        }
    }

    /// When the fin's ramp ends (s), if one is under way after t.
    pub(super) fn deploy_arrival_s(&self, mode: &Mode, t: f64) -> Option<f64> {
        if self.deploy_time_s <= 0.0 {
            return None;
        }
        let arrival = mode.deploy_start_s + (mode.deploy_target - mode.deploy_from).abs() * self.deploy_time_s;
        (arrival > t + 1e-12).then_some(arrival)
    }

    pub(super) fn evaluate(&self, mode: &Mode, t: f64, y: &[f64], state: &State) -> Evaluation {
        // Without extra states (no autopilot, no rate limit) nothing below reads them.
        let extras: &[f64] = if y.len() > self.vehicle_states() {
            &y[self.vehicle_states()..]
        } else {
            &[0.0; EXTRA_STATES]
        };
        let mut rates = [0.0; EXTRA_STATES];
        let mut setpoints = Setpoints::default();
        let rudder = self.rudder_command(mode, state, extras, &mut rates, &mut setpoints);
        let plane = self.plane_command(mode, state, extras, &mut rates, &mut setpoints);
        let commanded = Controls {
            rudder_rad: rudder,
            stern_plane_rad: plane,
            dorsal_rad: mode.dorsal_rad.clamp(-self.max_dorsal_rad, self.max_dorsal_rad),
            thrust_fraction: mode
                .thrust_fraction
                .unwrap_or_else(|| self.leg_thrust.get(mode.leg).copied().unwrap_or(1.0)),
        };
        let command = [commanded.rudder_rad, commanded.stern_plane_rad, commanded.dorsal_rad];
        let mut actual = command;
        for i in [SERVO_RUDDER, SERVO_PLANE, SERVO_DORSAL] {
            let rate = self.rates_rad_s[i];
            if rate > 0.0 {
                actual[i] = extras[i];
                rates[i] = ((command[i] - extras[i]) / self.servo_time_constant_s).clamp(-rate, rate);
            }
        }
        Evaluation {
            commanded,
            actual: Controls {
                rudder_rad: actual[0],
                stern_plane_rad: actual[1],
                dorsal_rad: actual[2],
                thrust_fraction: commanded.thrust_fraction,
            },
            fraction: self.fraction(mode, t),
            setpoints,
            extra_rates: rates,
        }
    }

    /// The rudder commanded (rad): held, or by the heading (a setpoint or the mission's line of sight) or the
    /// yaw-rate autopilot, whose setpoints and integrator rates it writes.
    fn rudder_command(
        &self,
        mode: &Mode,
        state: &State,
        extras: &[f64],
        rates: &mut [f64; EXTRA_STATES],
        setpoints: &mut Setpoints,
    ) -> f64 {
        let g = &self.gains;
        let (heading, r) = (state.attitude_rad.z, state.rate_rad_s.z);
        match mode.rudder {
            RudderMode::Fixed(d) => d.clamp(-self.max_rudder_rad, self.max_rudder_rad),
            RudderMode::Heading(_) | RudderMode::Guidance => {
                let sp = match mode.rudder {
                    RudderMode::Heading(sp) => sp,
                    _ => {
                        // The mission's line-of-sight setpoint on its leg.
                        let (waypoints, guidance) = self.mission.as_ref().expect("guidance steers a mission");
                        let errors = self.leg_errors(waypoints, mode.leg, state);
                        let (sp, integral_rate) = guidance.heading_setpoint(&errors, extras[INT_GUIDANCE]);
                        rates[INT_GUIDANCE] = integral_rate;
                        sp
                    }
                };
                setpoints.heading_rad = Some(sp);
                let e = heading_error_rad(heading, sp);
                let out = pid(
                    e,
                    r,
                    extras[INT_HEADING],
                    g.heading_kp,
                    g.heading_kd,
                    g.heading_ki,
                    self.max_rudder_rad,
                );
                rates[INT_HEADING] = out.integrator_rate;
                out.output
            }
            RudderMode::YawRate(sp) => {
                setpoints.yaw_rate_rad_s = Some(sp);
                let out = pid(
                    r - sp,
                    0.0,
                    extras[INT_YAW_RATE],
                    g.yaw_rate_kp,
                    0.0,
                    g.yaw_rate_ki,
                    self.max_rudder_rad,
                );
                rates[INT_YAW_RATE] = out.integrator_rate;
                out.output
            }
        }
    }

    /// The stern planes commanded (rad): held, or by the pitch autopilot with its setpoint from a pitch, a depth
    /// (its outer loop) or the mission's vertical guidance, whose setpoints and integrator rates it writes.
    fn plane_command(
        &self,
        mode: &Mode,
        state: &State,
        extras: &[f64],
        rates: &mut [f64; EXTRA_STATES],
        setpoints: &mut Setpoints,
    ) -> f64 {
        let g = &self.gains;
        let (z, pitch, q) = (state.position_m.z, state.attitude_rad.y, state.rate_rad_s.y);
        let pitch_setpoint = match mode.plane {
            PlaneMode::Fixed(_) => None,
            PlaneMode::Pitch(sp) => Some(sp),
            PlaneMode::Guidance => {
                let (waypoints, guidance) = self.mission.as_ref().expect("guidance steers a mission");
                let k = mode.leg.min(waypoints.len() - 2);
                let p = state.position_m;
                vertical_errors(&waypoints[k], &waypoints[k + 1], p.x, p.y, p.z).map(|e| {
                    setpoints.depth_m = Some(e.path_depth_m);
                    let (sp, offset_rate) = guidance.pitch_setpoint(&e, extras[INT_GUIDANCE_PITCH]);
                    rates[INT_GUIDANCE_PITCH] = offset_rate;
                    let limit = rad_from_deg(g.max_pitch_command_deg);
                    sp.clamp(-limit, limit)
                })
            }
            PlaneMode::Depth(sp) => {
                setpoints.depth_m = Some(sp);
                // θd = kp·(z − zd) + ki·∫(z − zd): deeper than wanted → nose up.
                let limit = rad_from_deg(g.max_pitch_command_deg);
                let out = pid(sp - z, 0.0, extras[INT_DEPTH], g.depth_kp, 0.0, g.depth_ki, limit);
                rates[INT_DEPTH] = out.integrator_rate;
                Some(out.output)
            }
        };
        match (mode.plane, pitch_setpoint) {
            (PlaneMode::Fixed(d), _) => d.clamp(-self.max_rudder_rad, self.max_rudder_rad),
            (_, Some(sp)) => {
                setpoints.pitch_rad = Some(sp);
                // δs = kp·(θ − θd) + kd·q + ki·∫(θ − θd): nose below the setpoint → planes up (δs < 0).
                let out = pid(
                    sp - pitch,
                    -q,
                    extras[INT_PITCH],
                    g.pitch_kp,
                    g.pitch_kd,
                    g.pitch_ki,
                    self.max_rudder_rad,
                );
                rates[INT_PITCH] = out.integrator_rate;
                out.output
            }
            (_, None) => 0.0,
        }
    }

    pub(super) fn derivative<const N: usize>(&self, mode: &Mode, t: f64, y: &[f64; N]) -> [f64; N] {
        let state = self.state_of(y);
        let e = self.evaluate(mode, t, y, &state);
        let mut out = self.vehicle_derivative(t, y, &e);
        let v = self.vehicle_states();
        out[v..].copy_from_slice(&e.extra_rates[..N - v]);
        out
    }

    /// Which components steer the step size: the vehicle's, the servos of rate-limited surfaces, the integrators
    /// of the autopilots in use.
    pub(super) fn error_weights<const N: usize>(&self, mode: &Mode) -> [bool; N] {
        let v = self.vehicle_states();
        let mut w = [false; N];
        w[..v].iter_mut().for_each(|x| *x = true);
        if N == v {
            return w;
        }
        for i in [SERVO_RUDDER, SERVO_PLANE, SERVO_DORSAL] {
            w[v + i] = self.rates_rad_s[i] > 0.0;
        }
        w[v + INT_HEADING] = matches!(mode.rudder, RudderMode::Heading(_) | RudderMode::Guidance);
        w[v + INT_GUIDANCE_PITCH] = mode.plane == PlaneMode::Guidance;
        w[v + INT_GUIDANCE] =
            mode.rudder == RudderMode::Guidance && self.mission.as_ref().is_some_and(|(_, g)| g.law != Law::Los);
        w[v + INT_YAW_RATE] = matches!(mode.rudder, RudderMode::YawRate(_));
        w[v + INT_DEPTH] = matches!(mode.plane, PlaneMode::Depth(_));
        w[v + INT_PITCH] = !matches!(mode.plane, PlaneMode::Fixed(_));
        w
    }

    /// The state trigger's function g (a crossing of 0 fires it), for state triggers.
    pub(super) fn trigger_value<const N: usize>(
        &self,
        trigger: &Trigger,
        mode: &Mode,
        t: f64,
        y: &[f64; N],
    ) -> Option<f64> {
        let s = self.state_of(y);
        Some(match *trigger {
            Trigger::TimeS(_) | Trigger::AfterS(_) => return None,
            Trigger::HeadingChangeDeg(v) => s.attitude_rad.z - self.heading0_rad - rad_from_deg(v),
            Trigger::PitchDeg(v) => s.attitude_rad.y - rad_from_deg(v),
            Trigger::DepthM(v) => s.position_m.z - v,
            Trigger::YawRateDegS(v) => s.rate_rad_s.z - rad_from_deg(v),
            Trigger::PitchRateDegS(v) => s.rate_rad_s.y - rad_from_deg(v),
            Trigger::YawRateSteady { tolerance_deg_s2, .. } => {
                let index = if self.dof == Dof::Three { 5 } else { 11 };
                self.derivative(mode, t, y)[index].abs().to_degrees() - tolerance_deg_s2
            }
            Trigger::LegStarted(_) => return None,
            Trigger::OnPath {
                cross_track_m,
                heading_deg,
            } => {
                let (waypoints, _) = self.mission.as_ref()?;
                let e = self.leg_errors(waypoints, mode.leg, &s);
                let off_heading = heading_error_rad(s.attitude_rad.z, e.path_rad).abs();
                (e.cross_m.abs() - cross_track_m).max(off_heading.to_degrees() - heading_deg)
            }
        })
    }

    /// Clearance of the hull's top below the surface (m): > 0 submerged (6-DOF).
    /// The errors of the vehicle in `state` on the mission's leg `leg`.
    pub(super) fn leg_errors(&self, waypoints: &[Waypoint], leg: usize, state: &State) -> LegErrors {
        let last = waypoints.len() - 2;
        let k = leg.min(last);
        leg_errors(&waypoints[k], &waypoints[k + 1], state.position_m.x, state.position_m.y)
    }

    /// How far the vehicle is from ending its leg: the along-track distance left less the acceptance radius (m).
    pub(super) fn leg_gap(&self, mode: &Mode, state: &State) -> f64 {
        let Some((waypoints, guidance)) = &self.mission else {
            return f64::INFINITY;
        };
        self.leg_errors(waypoints, mode.leg, state).remaining_m - guidance.acceptance_radius_m
    }

    /// Whether 3-D ALOS steers the depth (a 6-DOF mission by `alos` whose waypoints all have depths).
    pub(super) fn steers_depth(&self) -> bool {
        self.dof == Dof::Six && self.mission.as_ref().is_some_and(|(w, g)| g.steers_depth(w))
    }

    /// The depth of the waypoint leg `leg` goes to, if it names one (m).
    pub(super) fn leg_depth_m(&self, leg: usize) -> Option<f64> {
        self.mission.as_ref().and_then(|(w, _)| w.get(leg + 1)?.depth_m)
    }

    /// The hull's clearance below the surface at `t` (m; > 0 submerged): its top's depth below the mean surface
    /// plus the waves' elevation over it.
    pub(super) fn surface_clearance(&self, s: &State, t: f64) -> f64 {
        let elevation = self.waves.as_ref().map_or(0.0, |w| w.elevation_m(&s.position_m, t));
        s.position_m.z - self.hull_radius_m - self.hull_reach_m * s.attitude_rad.y.sin().abs() + elevation
    }
}

/// Whether a maneuver uses a servo or an autopilot integrator at any time.
pub(super) fn needs_extra_states(vehicle: &Vehicle, maneuver: &Maneuver) -> bool {
    let a = &vehicle.actuators;
    let rate_limited = a.rudder_rate_deg_s > 0.0 || a.stern_plane_rate_deg_s > 0.0 || a.dorsal_rate_deg_s > 0.0;
    let autopilot = maneuver.heading_hold_at_start()
        || maneuver.mission().is_some()
        || maneuver.depth_hold_at_start()
        || maneuver.steps.iter().any(Step::engages_autopilot);
    rate_limited || autopilot
}

impl<'a> Engine<'a> {
    /// The engine's fixed numbers for a vehicle and a maneuver.
    pub(super) fn new(
        vehicle: &Vehicle,
        models: &'a FinnedModel,
        maneuver: &Maneuver,
        current: Option<Arc<RunCurrent>>,
        waves: Option<Arc<RunWaves>>,
    ) -> Self {
        let a = &vehicle.actuators;
        let hull = &vehicle.hull;
        Engine {
            models,
            current,
            waves,
            mission: maneuver.mission().map(|(w, g)| (w.to_vec(), g)),
            leg_thrust: maneuver.mission().map_or_else(Vec::new, |(w, _)| {
                super::guidance::leg_thrust_fractions(w, vehicle.propulsion.cruise_speed_m_s)
            }),
            dof: maneuver.dof(),
            gains: maneuver.autopilot.gains,
            max_rudder_rad: rad_from_deg(vehicle.limits.max_rudder_deg),
            max_dorsal_rad: rad_from_deg(vehicle.limits.max_dorsal_angle_deg),
            rates_rad_s: [a.rudder_rate_deg_s, a.stern_plane_rate_deg_s, a.dorsal_rate_deg_s].map(rad_from_deg),
            servo_time_constant_s: a.servo_time_constant_s,
            deploy_time_s: a.dorsal_deploy_time_s,
            heading0_rad: rad_from_deg(maneuver.initial.heading_deg),
            hull_radius_m: 0.5 * hull.diameter_m,
            hull_reach_m: hull.nose_x_m.abs().max(hull.tail_x_m().abs()),
        }
    }

    /// The output sample at t.
    pub(super) fn sample_at(&self, t: f64, y: &[f64], mode: &Mode) -> RunSample {
        let state = self.state_of(y);
        let e = self.evaluate(mode, t, y, &state);
        RunSample {
            time_s: t,
            state,
            commanded: e.commanded,
            actual: e.actual,
            fin_fraction: e.fraction,
            setpoints: e.setpoints,
        }
    }
}

/// Clearance of the hull's bottom above the seabed (m): > 0 clear.
pub(super) fn seabed_gap(engine: &Engine, s: &State, seabed_m: f64) -> f64 {
    seabed_m - s.position_m.z - engine.hull_radius_m - engine.hull_reach_m * s.attitude_rad.y.sin().abs()
}

pub(super) fn event(index: usize, step: &Step, t: f64, engine: &Engine, y: &[f64]) -> FiredEvent {
    FiredEvent {
        time_s: t,
        step: index,
        label: step.label.clone().unwrap_or_else(|| step.when.describe()),
        state: engine.state_of(y),
    }
}

/// Applies a step's commands to the mode (resetting an autopilot's integrators when it is engaged afresh);
/// returns whether the step stops the run.
pub(super) fn fire(engine: &Engine, mode: &mut Mode, y: &mut [f64], step: &Step, t: f64) -> bool {
    let v = engine.vehicle_states();
    match step.rudder {
        None => {}
        Some(RudderCommand::AngleDeg(d)) => mode.rudder = RudderMode::Fixed(rad_from_deg(d)),
        Some(RudderCommand::HeadingDeg(h)) => {
            if !matches!(mode.rudder, RudderMode::Heading(_)) {
                y[v + INT_HEADING] = 0.0;
            }
            mode.rudder = RudderMode::Heading(rad_from_deg(h));
        }
        Some(RudderCommand::YawRateDegS(r)) => {
            if !matches!(mode.rudder, RudderMode::YawRate(_)) {
                y[v + INT_YAW_RATE] = 0.0;
            }
            mode.rudder = RudderMode::YawRate(rad_from_deg(r));
        }
    }
    let engaged_plane = !matches!(mode.plane, PlaneMode::Fixed(_));
    match step.plane {
        None => {}
        Some(PlaneCommand::AngleDeg(d)) => mode.plane = PlaneMode::Fixed(rad_from_deg(d)),
        Some(PlaneCommand::DepthM(z)) => {
            if !matches!(mode.plane, PlaneMode::Depth(_)) {
                y[v + INT_DEPTH] = 0.0;
            }
            if !engaged_plane {
                y[v + INT_PITCH] = 0.0;
            }
            mode.plane = PlaneMode::Depth(z);
        }
        Some(PlaneCommand::PitchDeg(p)) => {
            if !engaged_plane {
                y[v + INT_PITCH] = 0.0;
            }
            mode.plane = PlaneMode::Pitch(rad_from_deg(p));
        }
    }
    if let Some(d) = step.dorsal_angle_deg {
        mode.dorsal_rad = rad_from_deg(d);
    }
    if let Some(f) = step.thrust_fraction {
        mode.thrust_fraction = Some(f);
    }
    if let Some(command) = step.dorsal {
        let now = engine.fraction(mode, t);
        mode.deploy_from = now;
        mode.deploy_target = match command {
            FinCommand::Deploy => 1.0,
            FinCommand::Retract => 0.0,
        };
        mode.deploy_start_s = t;
    }
    step.stop
}
