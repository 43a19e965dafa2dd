//! The maneuver engine: one general run of a [`Maneuver`] (command program + events + autopilots + actuators) on
//! the model, giving one [`RunResult`] that metrics, CSV, recordings, the report and the viewer all read.
//!
//! * The integrator (adaptive Dormand–Prince, [`crate::model::integrate`]) runs in segments between
//!   discontinuities: a program step, a time trigger, the end of a fin deployment. Each segment restarts the
//!   integrator (no first-same-as-last reuse across a discontinuity).
//! * State triggers (heading change, pitch, depth, yaw or pitch rate crossing a value, yaw rate steady) and the
//!   ends of the run (broaching: the hull's top above z = 0; the seabed) are located on the dense output by root
//!   finding to ~1e-12 s.
//! * The integrated state is the vehicle's (6 states in 3-DOF, 12 in 6-DOF) followed by [`EXTRA_STATES`]: the three
//!   servo angles of rate-limited surfaces and the four autopilot integrators. Only the components in use steer
//!   the step size, so a plain constant-rudder turn takes exactly the steps it took before the engine existed.

pub mod autopilot;
pub mod current;
pub mod error;
pub mod guidance;
pub mod history;
pub mod limits;
pub mod program;
pub mod sample;
pub mod trajectory;

use crate::model::conventions::rad_from_deg;
use crate::model::forces::{Controls, ForceBreakdown};
use crate::model::integrate::{
    DenseStep, DormandPrince, IntegrationError, SegmentEnd, Stats, StepVerdict, Stepper, Tolerances,
};
use crate::model::motion::{Dof, FinnedModel, ModelError, State};
use crate::model::vehicle::{short_number, Vehicle};

use autopilot::{heading_error_rad, pid, Gains};
use current::RunCurrent;
use guidance::{leg_errors, vertical_errors, Guidance, Law, LegErrors, Waypoint};
use limits::MAX_RUN_BYTES;
use nalgebra::Vector3;
use program::{FinCommand, Maneuver, PlaneCommand, ProgramError, RudderCommand, Step, Trigger};
use std::sync::Arc;
use trajectory::{illinois, Trajectory};

/// Servo and integrator states appended to the vehicle's.
pub const EXTRA_STATES: usize = 9;
const SERVO_RUDDER: usize = 0;
const SERVO_PLANE: usize = 1;
const SERVO_DORSAL: usize = 2;
const INT_HEADING: usize = 3;
const INT_DEPTH: usize = 4;
const INT_PITCH: usize = 5;
const INT_YAW_RATE: usize = 6;
/// The guidance law's integrator (ILOS's y_int, ALOS's crab-angle estimate).
const INT_GUIDANCE: usize = 7;
/// 3-D ALOS's pitch offset α̂.
const INT_GUIDANCE_PITCH: usize = 8;

/// Largest plausible speed of the vehicle (m/s); faster means the model left its domain.
const MAX_PLAUSIBLE_SPEED_M_S: f64 = 20.0;

/// What the rudder follows.
#[derive(Debug, Clone, Copy, PartialEq)]
enum RudderMode {
    Fixed(f64),
    Heading(f64),
    YawRate(f64),
    /// The heading autopilot follows the mission's line-of-sight setpoint.
    Guidance,
}

/// What the stern planes follow.
#[derive(Debug, Clone, Copy, PartialEq)]
enum PlaneMode {
    Fixed(f64),
    Depth(f64),
    Pitch(f64),
    /// The pitch loop follows 3-D ALOS's setpoint.
    Guidance,
}

/// The program's state between discontinuities.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Mode {
    /// The mission's leg (from waypoint `leg` to `leg + 1`).
    leg: usize,
    rudder: RudderMode,
    plane: PlaneMode,
    dorsal_rad: f64,
    deploy_from: f64,
    deploy_target: f64,
    deploy_start_s: f64,
}

pub use sample::{RunSample, Setpoints, SAMPLE_BYTES};

/// Where each point (x, y) of a track is on the mission's path: its leg, by the engine's switching rule
/// ([`guidance::leg_of_each`]), and the errors on that leg.
pub fn track_of(
    waypoints: &[Waypoint],
    guidance: &Guidance,
    points: impl Iterator<Item = (f64, f64)> + Clone,
) -> Vec<TrackPoint> {
    let legs = guidance::leg_of_each(waypoints, guidance, points.clone());
    points
        .zip(legs)
        .map(|((x, y), leg)| TrackPoint {
            leg,
            errors: leg_errors(&waypoints[leg], &waypoints[leg + 1], x, y),
        })
        .collect()
}

/// An output sample's place on its mission's path ([`RunResult::track`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackPoint {
    /// The leg it is on (0-based: from waypoint `leg` to `leg + 1`).
    pub leg: usize,
    /// Its errors on that leg (cross-track positive to starboard of the path, m).
    pub errors: LegErrors,
}

/// A program step that fired.
#[derive(Debug, Clone, PartialEq)]
pub struct FiredEvent {
    /// When (s).
    pub time_s: f64,
    /// Index of the step in the program.
    pub step: usize,
    /// The step's label, or its trigger in words.
    pub label: String,
    /// The state at that instant (on the dense output).
    pub state: State,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndedBy {
    /// It ran its whole duration.
    Duration,
    /// A `stop` step.
    Stop,
    /// The hull's top broke the surface (z = 0).
    Broached,
    /// The hull touched the seabed.
    Seabed,
    /// A mission reached its last waypoint (within the acceptance radius).
    LastWaypoint,
}

impl EndedBy {
    /// The JSON value of `ended_by`.
    pub fn key(self) -> &'static str {
        match self {
            EndedBy::Duration => "duration",
            EndedBy::Stop => "stop",
            EndedBy::Broached => "broached",
            EndedBy::Seabed => "seabed",
            EndedBy::LastWaypoint => "last_waypoint",
        }
    }
}

/// The common result of every maneuver.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The maneuver run.
    pub maneuver: Maneuver,
    /// Samples at the fixed output interval from t = 0, and one at the end.
    pub samples: Vec<RunSample>,
    /// The program steps that fired, in order.
    pub events: Vec<FiredEvent>,
    /// How the run ended.
    pub ended_by: EndedBy,
    /// When it ended (s).
    pub end_time_s: f64,
    /// The continuous solution, for metrics.
    pub trajectory: Trajectory,
    /// Heading at t = 0 (rad).
    pub initial_heading_rad: f64,
    /// Integrator work.
    pub stats: Stats,
    /// The current it ran in (none: still water). The samples' velocities are relative to the water.
    pub current: Option<Arc<RunCurrent>>,
}

impl RunResult {
    /// The water's velocity in NED at the vehicle at `sample` (m/s): zero in still water.
    pub fn current_at(&self, sample: &RunSample) -> Vector3<f64> {
        self.current
            .as_ref()
            .map_or_else(Vector3::zeros, |c| c.velocity_at(sample.time_s, &sample.state))
    }

    /// The body velocity over ground (u, v, w) at `sample` (m/s): the velocity through the water plus the current,
    /// in body axes.
    pub fn ground_velocity_m_s(&self, sample: &RunSample) -> Vector3<f64> {
        let Some(current) = &self.current else {
            return sample.state.velocity_m_s;
        };
        let water = current.velocity_at(sample.time_s, &sample.state);
        sample.state.velocity_m_s + sample.state.kinematics().attitude.world_from_body().transpose() * water
    }

    /// The course over ground χ = atan2(ẏ, ẋ) at `sample` (rad).
    pub fn course_rad(&self, sample: &RunSample) -> f64 {
        let world_from_body = sample.state.kinematics().attitude.world_from_body();
        let track = world_from_body * sample.state.velocity_m_s + self.current_at(sample);
        track.y.atan2(track.x)
    }

    /// The crab angle χ − ψ at `sample`, wrapped to (−π, π] (rad): how far the track over ground turns from the
    /// heading.
    pub fn crab_rad(&self, sample: &RunSample) -> f64 {
        let d = (self.course_rad(sample) - sample.state.attitude_rad.z).rem_euclid(std::f64::consts::TAU);
        if d > std::f64::consts::PI {
            d - std::f64::consts::TAU
        } else {
            d
        }
    }

    /// Where each output sample is on its mission's path: its leg (by the engine's switching rule) and the errors
    /// on that leg; `None` for a run without waypoints.
    pub fn track(&self) -> Option<Vec<TrackPoint>> {
        let (waypoints, guidance) = self.maneuver.mission()?;
        let points = self
            .samples
            .iter()
            .map(|s| (s.state.position_m.x, s.state.position_m.y));
        Some(track_of(waypoints, &guidance, points))
    }

    /// The mission's waypoints in the earth frame (m), each at its depth or at the run's starting depth; empty
    /// without a mission.
    pub fn waypoints_m(&self) -> Vec<[f64; 3]> {
        let Some((waypoints, _)) = self.maneuver.mission() else {
            return Vec::new();
        };
        let start_depth_m = self.samples.first().map_or(0.0, |s| s.state.position_m.z);
        waypoints
            .iter()
            .map(|w| [w.x_m, w.y_m, w.depth_m.unwrap_or(start_depth_m)])
            .collect()
    }

    /// The force breakdown at one sample (with the fin at its erected fraction).
    pub fn forces_at(&self, models: &FinnedModel, index: usize) -> ForceBreakdown {
        let s = &self.samples[index];
        models.forces(&s.state, &s.actual, s.fin_fraction)
    }

    /// The run as it stood at `t_s` (samples, events and solution up to then; ended by its duration when cut
    /// short): the metrics of a run in progress.
    pub fn until(&self, t_s: f64) -> Self {
        if t_s >= self.end_time_s {
            return self.clone();
        }
        let t_s = t_s.max(0.0);
        let kept = self.samples.partition_point(|s| s.time_s <= t_s).max(1);
        let mut samples = self.samples[..kept].to_vec();
        let trajectory = self.trajectory.until(t_s);
        if samples.last().is_some_and(|s| s.time_s < t_s) {
            let last = *samples.last().expect("non-empty");
            samples.push(RunSample {
                time_s: t_s,
                state: trajectory.state_at(t_s),
                ..last
            });
        }
        Self {
            maneuver: self.maneuver.clone(),
            samples,
            events: self.events.iter().filter(|e| e.time_s <= t_s).cloned().collect(),
            ended_by: EndedBy::Duration,
            end_time_s: t_s,
            trajectory,
            initial_heading_rad: self.initial_heading_rad,
            stats: self.stats,
            current: self.current.clone(),
        }
    }

    /// The sample shown at `t_s`: the state interpolated on the dense output, the controls, setpoints and fin of
    /// the last output sample at or before it.
    pub fn sample_at(&self, t_s: f64) -> RunSample {
        let t = t_s.clamp(0.0, self.end_time_s);
        let i = self
            .samples
            .partition_point(|s| s.time_s <= t + 1e-12)
            .saturating_sub(1);
        RunSample {
            time_s: t,
            state: self.trajectory.state_at(t),
            ..self.samples[i]
        }
    }

    /// The final sample.
    pub fn last(&self) -> &RunSample {
        self.samples.last().expect("a run has at least its initial sample")
    }

    /// The event times of the steps whose index is in `steps`.
    pub fn event_times(&self, steps: std::ops::Range<usize>) -> Vec<f64> {
        self.events
            .iter()
            .filter(|e| steps.contains(&e.step))
            .map(|e| e.time_s)
            .collect()
    }

    /// One line: how and when the run ended.
    pub fn ending_line(&self) -> String {
        match self.ended_by {
            EndedBy::Duration => format!("ended: ran its {:.1} s", self.end_time_s),
            EndedBy::Stop => format!("ended: stop step at t = {:.3} s", self.end_time_s),
            EndedBy::Broached => format!(
                "ended: BROACHED (hull above the surface) at t = {:.3} s",
                self.end_time_s
            ),
            EndedBy::Seabed => format!("ended: HIT THE SEABED at t = {:.3} s", self.end_time_s),
            EndedBy::LastWaypoint => format!("ended: reached the last waypoint at t = {:.3} s", self.end_time_s),
        }
    }
}

/// Why a maneuver could not be run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    /// The maneuver asks for something the vehicle cannot do.
    #[error(transparent)]
    Program(#[from] ProgramError),
    /// The simulation diverged.
    #[error(transparent)]
    Integration(#[from] IntegrationError),
    /// The vehicle's model cannot be formed (a singular mass matrix).
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// Which models a maneuver needs: the erected one when the fin starts erected or any step deploys it; fails when
/// a needed model's mass matrix is singular.
pub fn models_for(vehicle: &Vehicle, maneuver: &Maneuver) -> Result<FinnedModel, ModelError> {
    let deploys = maneuver.steps.iter().any(|s| s.dorsal.is_some());
    FinnedModel::new(vehicle, deploys)
}

/// The vehicle's fixed numbers the engine needs, in SI.
struct Engine<'a> {
    models: &'a FinnedModel,
    /// The current, where the water moves.
    current: Option<Arc<RunCurrent>>,
    /// A mission's waypoints and guidance.
    mission: Option<(Vec<Waypoint>, Guidance)>,
    /// The propeller's thrust fraction on each of the mission's legs ([`guidance::leg_thrust_fractions`]).
    leg_thrust: Vec<f64>,
    dof: Dof,
    gains: Gains,
    max_rudder_rad: f64,
    max_dorsal_rad: f64,
    rates_rad_s: [f64; 3],
    servo_time_constant_s: f64,
    deploy_time_s: f64,
    heading0_rad: f64,
    hull_radius_m: f64,
    hull_reach_m: f64,
}

/// Controls, setpoints and the extra states' rates at one instant.
#[derive(Clone, Copy)]
struct Evaluation {
    commanded: Controls,
    actual: Controls,
    fraction: f64,
    setpoints: Setpoints,
    extra_rates: [f64; EXTRA_STATES],
}

impl Engine<'_> {
    fn vehicle_states(&self) -> usize {
        match self.dof {
            Dof::Three => 6,
            Dof::Six => 12,
        }
    }

    fn state_of(&self, y: &[f64]) -> State {
        match self.dof {
            Dof::Three => State::from_array3(y[..6].try_into().expect("6 states")),
            Dof::Six => State::from_array6(y[..12].try_into().expect("12 states")),
        }
    }

    /// The erected fraction of the fin at time t: a ramp at 1/deploy_time from where it was.
    fn fraction(&self, mode: &Mode, t: f64) -> f64 {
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
    fn holds_controls<const N: usize>(&self, mode: &Mode) -> bool {
        N == self.vehicle_states() && (self.deploy_time_s <= 0.0 || mode.deploy_from == mode.deploy_target)
    }

    /// The vehicle's ẏ with the controls already evaluated (a segment whose controls are held).
    fn vehicle_derivative<const N: usize>(&self, t: f64, y: &[f64; N], e: &Evaluation) -> [f64; N] {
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
        out
    }

    /// The current's part of ẏ (`current` module): the position moves with the water, ṗ = R·ν_r + v_c, and a
    /// current that changes along the path adds −M⁻¹·M_RB·Rᵀ·a_c to the relative velocity's rates.
    fn add_current(&self, current: &RunCurrent, t: f64, y: &[f64], fraction: f64, out: &mut [f64]) {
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
        // The relative velocity's rates: (u, v, r) at 3..6 of a 3-DOF state, (u, v, w, p, q, r) at 6..12 in 6-DOF.
        let slots: &[(usize, usize)] = match self.dof {
            Dof::Three => &[(3, 0), (4, 1), (5, 5)],
            Dof::Six => &[(6, 0), (7, 1), (8, 2), (9, 3), (10, 4), (11, 5)],
        };
        for &(slot, k) in slots {
            out[slot] += rates[k];
        }
    }

    /// The output sample at t with held controls (as [`Engine::sample_at`] gives it in such a segment).
    fn held_sample(&self, t: f64, y: &[f64], e: &Evaluation) -> RunSample {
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
    fn deploy_arrival_s(&self, mode: &Mode, t: f64) -> Option<f64> {
        if self.deploy_time_s <= 0.0 {
            return None;
        }
        let arrival = mode.deploy_start_s + (mode.deploy_target - mode.deploy_from).abs() * self.deploy_time_s;
        (arrival > t + 1e-12).then_some(arrival)
    }

    fn evaluate(&self, mode: &Mode, t: f64, y: &[f64], state: &State) -> Evaluation {
        // Without extra states (no autopilot, no rate limit) nothing below reads them.
        let extras: &[f64] = if y.len() > self.vehicle_states() {
            &y[self.vehicle_states()..]
        } else {
            &[0.0; EXTRA_STATES]
        };
        let g = &self.gains;
        let mut rates = [0.0; EXTRA_STATES];
        let mut setpoints = Setpoints::default();
        let (heading, r) = (state.attitude_rad.z, state.rate_rad_s.z);
        let rudder = match mode.rudder {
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
        };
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
        let plane = match (mode.plane, pitch_setpoint) {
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
        };
        let commanded = Controls {
            rudder_rad: rudder,
            stern_plane_rad: plane,
            dorsal_rad: mode.dorsal_rad.clamp(-self.max_dorsal_rad, self.max_dorsal_rad),
            thrust_fraction: self.leg_thrust.get(mode.leg).copied().unwrap_or(1.0),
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

    fn derivative<const N: usize>(&self, mode: &Mode, t: f64, y: &[f64; N]) -> [f64; N] {
        let state = self.state_of(y);
        let e = self.evaluate(mode, t, y, &state);
        let mut out = self.vehicle_derivative(t, y, &e);
        let v = self.vehicle_states();
        out[v..].copy_from_slice(&e.extra_rates[..N - v]);
        out
    }

    /// Which components steer the step size: the vehicle's, the servos of rate-limited surfaces, the integrators
    /// of the autopilots in use.
    fn error_weights<const N: usize>(&self, mode: &Mode) -> [bool; N] {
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
    fn trigger_value<const N: usize>(&self, trigger: &Trigger, mode: &Mode, t: f64, y: &[f64; N]) -> Option<f64> {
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
    fn leg_errors(&self, waypoints: &[Waypoint], leg: usize, state: &State) -> LegErrors {
        let last = waypoints.len() - 2;
        let k = leg.min(last);
        leg_errors(&waypoints[k], &waypoints[k + 1], state.position_m.x, state.position_m.y)
    }

    /// How far the vehicle is from ending its leg: the along-track distance left less the acceptance radius (m).
    fn leg_gap(&self, mode: &Mode, state: &State) -> f64 {
        let Some((waypoints, guidance)) = &self.mission else {
            return f64::INFINITY;
        };
        self.leg_errors(waypoints, mode.leg, state).remaining_m - guidance.acceptance_radius_m
    }

    /// Whether 3-D ALOS steers the depth (a 6-DOF mission by `alos` whose waypoints all have depths).
    fn steers_depth(&self) -> bool {
        self.dof == Dof::Six && self.mission.as_ref().is_some_and(|(w, g)| g.steers_depth(w))
    }

    /// The depth of the waypoint leg `leg` goes to, if it names one (m).
    fn leg_depth_m(&self, leg: usize) -> Option<f64> {
        self.mission.as_ref().and_then(|(w, _)| w.get(leg + 1)?.depth_m)
    }

    fn surface_clearance(&self, s: &State) -> f64 {
        s.position_m.z - self.hull_radius_m - self.hull_reach_m * s.attitude_rad.y.sin().abs()
    }
}

/// What one segment watches for on the dense output.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Watch {
    Step,
    Broach,
    Seabed(f64),
    /// The mission's leg ends (the along-track distance left reaches the acceptance radius).
    Waypoint,
}

/// Runs a maneuver on a vehicle, whole. `models` must describe `vehicle` (both fin states where the maneuver moves the
/// fin: [`models_for`]); the front door ([`crate::simulator::Simulator`]) guarantees it.
pub fn run(vehicle: &Vehicle, models: &FinnedModel, maneuver: &Maneuver) -> Result<RunResult, RunError> {
    let mut state = RunState::start(vehicle, models, maneuver)?;
    state.advance(vehicle, models, maneuver, f64::INFINITY)?;
    Ok(state.into_result(vehicle, models, maneuver))
}

/// An integrator that ran out of steps blames the maneuver's `tolerance` (a tight one, in range, can need more
/// steps than the integrator may take); other errors pass unchanged.
fn blame_tolerance(error: RunError, maneuver: &Maneuver) -> RunError {
    match &error {
        RunError::Integration(IntegrationError::Diverged { time_s, reason, .. }) if reason == "too many steps" => {
            ProgramError {
                field: "tolerance".into(),
                reason: format!(
                    "{:e}: the integrator needed more steps than it may take by t = {time_s:.3} s; loosen it (the \
                     default is 1e-6)",
                    maneuver.tolerance
                ),
            }
            .into()
        }
        _ => error,
    }
}

/// Whether a maneuver uses a servo or an autopilot integrator at any time.
fn needs_extra_states(vehicle: &Vehicle, maneuver: &Maneuver) -> bool {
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
    fn new(vehicle: &Vehicle, models: &'a FinnedModel, maneuver: &Maneuver, current: Option<Arc<RunCurrent>>) -> Self {
        let a = &vehicle.actuators;
        let hull = &vehicle.hull;
        Engine {
            models,
            current,
            mission: maneuver.mission().map(|(w, g)| (w.to_vec(), g)),
            leg_thrust: maneuver.mission().map_or_else(Vec::new, |(w, _)| {
                guidance::leg_thrust_fractions(w, vehicle.propulsion.cruise_speed_m_s)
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
    fn sample_at(&self, t: f64, y: &[f64], mode: &Mode) -> RunSample {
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

/// Where a run stood at the start of one of its segments (after the steps due then had fired): what a resumed run
/// goes back to.
#[derive(Debug, Clone, PartialEq)]
struct Checkpoint {
    t: f64,
    y: Vec<f64>,
    mode: Mode,
    cursor: usize,
    last_fire_s: f64,
    samples: usize,
    next_sample: usize,
    pieces: usize,
    events: usize,
    stats: Stats,
}

/// Where a run that ended at its duration can go on from: the start of its last step, which was cut short to land
/// on the end (a longer duration continues from there exactly as one run to it would).
#[derive(Debug, Clone, PartialEq)]
struct Tail {
    t: f64,
    y: Vec<f64>,
    h: f64,
    previous_err: f64,
    rejected_last: bool,
    samples: usize,
    pieces: usize,
}

/// The most states a run integrates (6-DOF and the extra states).
const MAX_STATES: usize = 12 + EXTRA_STATES;

/// An accepted step's start, with the integrator's state there: a command inside the step goes back to it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct StepStart {
    y: [f64; MAX_STATES],
    h: f64,
    previous_err: f64,
    rejected_last: bool,
}

/// A run in progress, resumable: advanced segment by segment to any time, and taken back to a checkpoint where the
/// program changes (a command at the playhead), so that the result equals running the changed program in one go.
/// The engine's integration state; the vehicle, models and maneuver are handed to each call.
#[derive(Debug, Clone)]
pub struct RunState {
    t: f64,
    y: Vec<f64>,
    mode: Mode,
    cursor: usize,
    last_fire_s: f64,
    samples: Vec<RunSample>,
    next_sample: usize,
    trajectory: Trajectory,
    events: Vec<FiredEvent>,
    stats: Stats,
    ended_by: Option<EndedBy>,
    checkpoints: Vec<Checkpoint>,
    initial_heading_rad: f64,
    /// Whether the samples lent by [`RunState::lend`] end in a sample it added (at the time reached).
    lent_final_sample: bool,
    /// Where a run ended by its duration goes on from when the duration grows.
    tail: Option<Tail>,
    /// The tail the next segment continues from.
    resuming: Option<Tail>,
    /// Each accepted step's start (one per piece of the trajectory), kept for a run that takes commands.
    step_starts: Option<Vec<StepStart>>,
    /// The current (none: still water).
    current: Option<Arc<RunCurrent>>,
}

impl RunState {
    /// Checks the maneuver against the vehicle and sets up the state at t = 0 (nothing integrated yet).
    pub fn start(vehicle: &Vehicle, models: &FinnedModel, maneuver: &Maneuver) -> Result<Self, RunError> {
        maneuver.validate()?;
        maneuver.check_limits(vehicle.limits.max_rudder_deg, vehicle.limits.max_dorsal_angle_deg)?;
        let depth0 = maneuver.initial.depth_m.unwrap_or(vehicle.environment.default_depth_m);
        let current = maneuver
            .current
            .as_ref()
            .and_then(|c| RunCurrent::new(c, maneuver.dof(), depth0))
            .map(Arc::new);
        let engine = Engine::new(vehicle, models, maneuver, current.clone());
        let fin0 = if vehicle.dorsal_fin.deployed { 1.0 } else { 0.0 };
        let speed = maneuver
            .initial
            .speed_m_s
            .unwrap_or_else(|| models.nearest(fin0).steady_speed_m_s());
        let mut initial = State::straight(speed);
        initial.attitude_rad.z = engine.heading0_rad;
        if engine.dof == Dof::Six {
            initial.position_m.z = depth0;
            if engine.surface_clearance(&initial) <= 0.0 {
                return Err(ProgramError {
                    field: "initial.depth_m".into(),
                    reason: format!(
                        "{depth0} m: the hull (radius {:.3} m) breaks the surface; start deeper",
                        engine.hull_radius_m
                    ),
                }
                .into());
            }
            if let Some(seabed) = maneuver.seabed_depth_m {
                if seabed - depth0 <= engine.hull_radius_m {
                    return Err(ProgramError {
                        field: "seabed_depth_m".into(),
                        reason: format!("{seabed} m: the vehicle starts at {depth0} m, on or below it"),
                    }
                    .into());
                }
            }
        }
        let mode = Mode {
            leg: 0,
            rudder: if maneuver.mission().is_some() {
                RudderMode::Guidance
            } else if maneuver.heading_hold_at_start() {
                RudderMode::Heading(engine.heading0_rad)
            } else {
                RudderMode::Fixed(0.0)
            },
            plane: if maneuver.depth_hold_at_start() && engine.steers_depth() {
                PlaneMode::Guidance
            } else if maneuver.depth_hold_at_start() {
                PlaneMode::Depth(engine.leg_depth_m(0).unwrap_or(depth0))
            } else {
                PlaneMode::Fixed(0.0)
            },
            // A fin that is never erected has no angle to show.
            dorsal_rad: if fin0 > 0.0 || maneuver.steps.iter().any(|s| s.dorsal.is_some()) {
                rad_from_deg(vehicle.dorsal_fin.angle_deg)
            } else {
                0.0
            },
            deploy_from: fin0,
            deploy_target: fin0,
            deploy_start_s: 0.0,
        };
        let mut y = match engine.dof {
            Dof::Three => initial.to_array3().to_vec(),
            Dof::Six => initial.to_array6().to_vec(),
        };
        let interval = 1.0 / maneuver.sample_rate_hz;
        let sample_count = (maneuver.duration_s / interval - 1e-9).ceil().max(0.0) as usize + 1;
        let mut state = Self {
            t: 0.0,
            y: Vec::new(),
            mode,
            cursor: 0,
            last_fire_s: 0.0,
            // Room for the samples a run of its whole duration takes, up to a run's memory bound (an event may end
            // it early).
            samples: Vec::with_capacity((sample_count + 1).min(MAX_RUN_BYTES as usize / SAMPLE_BYTES / 4)),
            next_sample: 1,
            trajectory: Trajectory::default(),
            events: Vec::new(),
            stats: Stats::default(),
            ended_by: None,
            checkpoints: Vec::new(),
            initial_heading_rad: engine.heading0_rad,
            lent_final_sample: false,
            tail: None,
            resuming: None,
            step_starts: None,
            current,
        };
        std::mem::swap(&mut state.y, &mut y);
        state.fit_states(vehicle, maneuver);
        Ok(state)
    }

    /// A run that keeps each step's start, so that a command inside a segment goes back only to the start of the
    /// step it falls in ([`RunState::rewind`]): what the lab's sessions use.
    pub fn start_resumable(vehicle: &Vehicle, models: &FinnedModel, maneuver: &Maneuver) -> Result<Self, RunError> {
        let mut state = Self::start(vehicle, models, maneuver)?;
        state.step_starts = Some(Vec::new());
        Ok(state)
    }

    /// Widens the integrated state to the vehicle's and the extra states when the program (now) needs them: the
    /// servos at their commanded angles, the autopilots' integrators at 0 (as at t = 0 of a program that had them).
    fn fit_states(&mut self, vehicle: &Vehicle, maneuver: &Maneuver) {
        let v = match maneuver.dof() {
            Dof::Three => 6,
            Dof::Six => 12,
        };
        if needs_extra_states(vehicle, maneuver) && self.y.len() == v {
            self.y.extend([0.0; EXTRA_STATES]);
            self.y[v + SERVO_DORSAL] = self.mode.dorsal_rad;
        }
    }

    /// Simulated up to (s).
    pub fn time_s(&self) -> f64 {
        self.t
    }

    /// How the run ended, once it has.
    pub fn ended_by(&self) -> Option<EndedBy> {
        self.ended_by
    }

    /// The output samples so far (without the final one a finished run adds at its end).
    pub fn samples(&self) -> &[RunSample] {
        &self.samples
    }

    /// The continuous solution so far.
    pub fn trajectory(&self) -> &Trajectory {
        &self.trajectory
    }

    /// The steps fired so far.
    pub fn events(&self) -> &[FiredEvent] {
        &self.events
    }

    /// Runs whole segments until the run has reached `until_s` (s) or ended (its duration, a stop step, a broach,
    /// the seabed). A segment is never cut at `until_s` (that would restart the integrator where the program has
    /// no discontinuity): the run may go past it, to the end of the segment under way.
    pub fn advance(
        &mut self,
        vehicle: &Vehicle,
        models: &FinnedModel,
        maneuver: &Maneuver,
        until_s: f64,
    ) -> Result<(), RunError> {
        self.fit_states(vehicle, maneuver);
        if self.ended_by == Some(EndedBy::Duration) && maneuver.duration_s > self.t + 1e-12 {
            self.extend();
        }
        let engine = Engine::new(vehicle, models, maneuver, self.current.clone());
        let extra = self.y.len() > engine.vehicle_states();
        while self.ended_by.is_none() && self.t < until_s {
            let segment = match (engine.dof, extra) {
                (Dof::Three, false) => self.segment::<6>(&engine, maneuver),
                (Dof::Three, true) => self.segment::<{ 6 + EXTRA_STATES }>(&engine, maneuver),
                (Dof::Six, false) => self.segment::<12>(&engine, maneuver),
                (Dof::Six, true) => self.segment::<{ 12 + EXTRA_STATES }>(&engine, maneuver),
            };
            segment.map_err(|e| blame_tolerance(e, maneuver))?;
        }
        Ok(())
    }

    /// Takes the run back to where the program's first `kept_steps` steps (and only they) had fired, at or before
    /// `t_s`: the last checkpoint there. The caller then changes the program after those steps (the engine runs
    /// the new one from the checkpoint on, exactly as it would from t = 0) and advances.
    pub fn rewind(&mut self, t_s: f64, kept_steps: usize) {
        let Some(i) = self
            .checkpoints
            .iter()
            .rposition(|c| c.t <= t_s + 1e-12 && c.cursor <= kept_steps)
        else {
            return;
        };
        // With the steps' starts kept, go back only to the start of the checkpoint's segment's last step that
        // begins before t_s: one run of the changed program takes the same steps to there.
        let segment_end = self.checkpoints.get(i + 1).map_or(self.trajectory.len(), |c| c.pieces);
        let inside = self.step_starts.as_ref().and_then(|_| {
            (self.checkpoints[i].pieces..segment_end)
                .rev()
                .find(|&j| self.trajectory.piece_start_s(j) < t_s - 1e-12)
        });
        self.checkpoints.truncate(i + 1);
        let c = match inside {
            Some(_) => self.checkpoints[i].clone(),
            None => self.checkpoints.pop().expect("kept"),
        };
        let (t, samples, pieces) = match inside {
            Some(j) => {
                let t = self.trajectory.piece_start_s(j);
                (t, self.samples.partition_point(|s| s.time_s <= t), j)
            }
            None => (c.t, c.samples, c.pieces),
        };
        self.t = t;
        self.mode = c.mode;
        self.cursor = c.cursor;
        self.last_fire_s = c.last_fire_s;
        self.samples.truncate(samples);
        self.next_sample = if inside.is_some() { samples } else { c.next_sample };
        self.trajectory.truncate(pieces);
        self.events.truncate(c.events);
        self.stats = c.stats;
        self.ended_by = None;
        self.tail = None;
        self.resuming = None;
        self.y = c.y;
        if let Some(starts) = self.step_starts.as_mut() {
            if let Some(j) = inside {
                let start = starts[j];
                let n = self.y.len();
                self.y.copy_from_slice(&start.y[..n]);
                self.resuming = Some(Tail {
                    t,
                    y: self.y.clone(),
                    h: start.h,
                    previous_err: start.previous_err,
                    rejected_last: start.rejected_last,
                    samples,
                    pieces,
                });
            }
            starts.truncate(pieces);
        }
    }

    /// Reopens a run that ended at its duration, for a longer one: back to the start of its last step (cut short
    /// to land on the old end), from where the next segment goes on as one run to the new end would.
    fn extend(&mut self) {
        self.ended_by = None;
        let Some(tail) = self.tail.take() else { return };
        self.t = tail.t;
        self.y.clone_from(&tail.y);
        self.samples.truncate(tail.samples);
        self.next_sample = tail.samples;
        self.trajectory.truncate(tail.pieces);
        if let Some(starts) = self.step_starts.as_mut() {
            starts.truncate(tail.pieces);
        }
        self.resuming = Some(tail);
    }

    /// The run so far as a result that borrows the state's samples, solution and events (moved, not copied; the
    /// sample at the time reached appended): what the lab shows between commands. [`RunState::reclaim`] takes them
    /// back before the run goes on, and [`RunState::lend`] lends them again.
    pub fn lent(&mut self, vehicle: &Vehicle, models: &FinnedModel, maneuver: &Maneuver) -> RunResult {
        let mut result = RunResult {
            maneuver: maneuver.clone(),
            samples: Vec::new(),
            events: Vec::new(),
            ended_by: EndedBy::Duration,
            end_time_s: 0.0,
            trajectory: Trajectory::default(),
            initial_heading_rad: self.initial_heading_rad,
            stats: Stats::default(),
            current: self.current.clone(),
        };
        self.lend(vehicle, models, maneuver, &mut result);
        result
    }

    /// Lends the run so far to `result` (taken back by [`RunState::reclaim`] before), as [`RunState::lent`].
    pub fn lend(&mut self, vehicle: &Vehicle, models: &FinnedModel, maneuver: &Maneuver, result: &mut RunResult) {
        let last = (self.samples.last().is_none_or(|s| s.time_s < self.t - 1e-12))
            .then(|| self.final_sample(vehicle, models, maneuver));
        self.lent_final_sample = last.is_some();
        result.samples = std::mem::take(&mut self.samples);
        result.samples.extend(last);
        result.trajectory = std::mem::take(&mut self.trajectory);
        result.events = std::mem::take(&mut self.events);
        if result.maneuver != *maneuver {
            result.maneuver.clone_from(maneuver);
        }
        result.ended_by = self.ended_by.unwrap_or(EndedBy::Duration);
        result.end_time_s = self.t;
        result.initial_heading_rad = self.initial_heading_rad;
        result.stats = self.stats;
        result.current.clone_from(&self.current);
    }

    /// Takes back what [`RunState::lend`] lent to `result` (left without samples, solution and events), so that
    /// the run can go on.
    pub fn reclaim(&mut self, result: &mut RunResult) {
        self.samples = std::mem::take(&mut result.samples);
        if std::mem::take(&mut self.lent_final_sample) {
            self.samples.pop();
        }
        self.trajectory = std::mem::take(&mut result.trajectory);
        self.events = std::mem::take(&mut result.events);
    }

    /// The finished run as its result, without copying its samples and solution.
    fn into_result(mut self, vehicle: &Vehicle, models: &FinnedModel, maneuver: &Maneuver) -> RunResult {
        if self.samples.last().is_none_or(|s| s.time_s < self.t - 1e-12) {
            let last = self.final_sample(vehicle, models, maneuver);
            self.samples.push(last);
        }
        RunResult {
            maneuver: maneuver.clone(),
            samples: self.samples,
            events: self.events,
            ended_by: self.ended_by.unwrap_or(EndedBy::Duration),
            end_time_s: self.t,
            trajectory: self.trajectory,
            initial_heading_rad: self.initial_heading_rad,
            stats: self.stats,
            current: self.current,
        }
    }

    /// The sample at the time the run has reached, as the engine takes it at the end of a run.
    pub fn final_sample(&self, vehicle: &Vehicle, models: &FinnedModel, maneuver: &Maneuver) -> RunSample {
        Engine::new(vehicle, models, maneuver, self.current.clone()).sample_at(self.t, &self.y, &self.mode)
    }

    /// One pass of the run: fires the steps due now, then integrates one segment (to the next discontinuity, or an
    /// event inside it), or ends the run.
    fn segment<const N: usize>(&mut self, engine: &Engine, maneuver: &Maneuver) -> Result<(), RunError> {
        let mut y: [f64; N] = self.y[..].try_into().expect("the state has the segment's size");
        if let Some(tail) = self.resuming.take() {
            // The segment under way at the old end goes on (no step is due inside it, no new checkpoint).
            let resume = Stepper {
                t: tail.t,
                y,
                h: tail.h,
                previous_err: tail.previous_err,
                rejected_last: tail.rejected_last,
            };
            return self.integrate_segment_from::<N>(engine, maneuver, y, Some(resume));
        }
        let fired_stop = self.fire_due(engine, maneuver, &mut y);
        let completed = self.legs_due(engine, &mut y);
        self.y.copy_from_slice(&y);
        if fired_stop {
            self.ended_by = Some(EndedBy::Stop);
            return Ok(());
        }
        if completed {
            self.ended_by = Some(EndedBy::LastWaypoint);
            return Ok(());
        }
        let duration = maneuver.duration_s;
        if self.t >= duration - 1e-12 {
            // No checkpoint at the end: a longer duration resumes from the last segment's start, as one run would.
            if self.samples.is_empty() {
                self.samples.push(engine.sample_at(self.t, &y, &self.mode));
            }
            self.ended_by = Some(EndedBy::Duration);
            return Ok(());
        }
        self.checkpoints.push(Checkpoint {
            t: self.t,
            y: self.y.clone(),
            mode: self.mode,
            cursor: self.cursor,
            last_fire_s: self.last_fire_s,
            samples: self.samples.len(),
            next_sample: self.next_sample,
            pieces: self.trajectory.len(),
            events: self.events.len(),
            stats: self.stats,
        });
        if self.samples.is_empty() {
            // The first sample shows the commands of the steps at t = 0 (a rudder step acts from t = 0 on).
            self.samples.push(engine.sample_at(self.t, &y, &self.mode));
        }
        self.integrate_segment_from::<N>(engine, maneuver, y, None)
    }

    /// Integrates the segment from the current time (or from `resume`, the start of a step of the same segment)
    /// to its end, and fires the step or ends the run at what it found.
    fn integrate_segment_from<const N: usize>(
        &mut self,
        engine: &Engine,
        maneuver: &Maneuver,
        mut y: [f64; N],
        resume: Option<Stepper<N>>,
    ) -> Result<(), RunError> {
        let (segment_end, armed) = self.segment_end(engine, maneuver);
        let mut watches: Vec<(Watch, f64)> = Vec::new();
        if armed {
            let trigger = maneuver.steps[self.cursor].when;
            let g0 = engine
                .trigger_value(&trigger, &self.mode, self.t, &y)
                .expect("a state trigger");
            if matches!(trigger, Trigger::YawRateSteady { .. } | Trigger::OnPath { .. })
                && g0 <= 0.0
                && resume.is_none()
            {
                // Already steady when it became armed: fire now (the segment it would have started is none).
                let stop = self.fire_next(engine, maneuver, &mut y);
                self.y.copy_from_slice(&y);
                self.checkpoints.pop();
                if stop {
                    self.ended_by = Some(EndedBy::Stop);
                }
                return Ok(());
            }
            watches.push((Watch::Step, g0));
        }
        if engine.mission.is_some() {
            watches.push((Watch::Waypoint, engine.leg_gap(&self.mode, &engine.state_of(&y))));
        }
        if engine.dof == Dof::Six {
            let s = engine.state_of(&y);
            watches.push((Watch::Broach, engine.surface_clearance(&s)));
            if let Some(seabed) = maneuver.seabed_depth_m {
                watches.push((Watch::Seabed(seabed), seabed_gap(engine, &s, seabed)));
            }
        }
        let (end, fired) = self.integrate::<N>(engine, maneuver, y, resume, segment_end, watches)?;
        self.tail = match (fired, end.last_step) {
            (None, Some(last)) if segment_end == maneuver.duration_s => Some(Tail {
                t: last.t,
                y: last.y.to_vec(),
                h: last.h,
                previous_err: last.previous_err,
                rejected_last: last.rejected_last,
                samples: self.samples.partition_point(|s| s.time_s <= last.t),
                pieces: self.trajectory.len() - 1,
            }),
            _ => None,
        };
        self.t = end.time_s;
        let mut y = end.state;
        self.ended_by = match fired {
            Some(Watch::Step) => self.fire_next(engine, maneuver, &mut y).then_some(EndedBy::Stop),
            Some(Watch::Broach) => Some(EndedBy::Broached),
            Some(Watch::Seabed(_)) => Some(EndedBy::Seabed),
            Some(Watch::Waypoint) => self.next_leg(engine, &mut y).then_some(EndedBy::LastWaypoint),
            None => None,
        };
        self.y.copy_from_slice(&y);
        Ok(())
    }

    /// Starts the mission's next leg (its guidance integrator from zero, the depth autopilot on its waypoint's
    /// depth); returns whether the leg that ended was the last.
    fn next_leg(&mut self, engine: &Engine, y: &mut [f64]) -> bool {
        let Some((waypoints, _)) = &engine.mission else {
            return false;
        };
        if self.mode.leg + 2 >= waypoints.len() {
            return true;
        }
        self.mode.leg += 1;
        let v = engine.vehicle_states();
        if y.len() > v {
            y[v + INT_GUIDANCE] = 0.0;
            y[v + INT_GUIDANCE_PITCH] = 0.0;
        }
        if let (PlaneMode::Depth(_), Some(depth)) = (self.mode.plane, engine.leg_depth_m(self.mode.leg)) {
            self.mode.plane = PlaneMode::Depth(depth);
        }
        false
    }

    /// Starts every leg already ended at the current time (the vehicle within the acceptance radius of its end);
    /// returns whether the mission is complete.
    fn legs_due(&mut self, engine: &Engine, y: &mut [f64]) -> bool {
        while engine.mission.is_some() && engine.leg_gap(&self.mode, &engine.state_of(y)) <= 0.0 {
            if self.next_leg(engine, y) {
                return true;
            }
        }
        false
    }

    /// Fires every step that is due at the current time; returns whether one stopped the run.
    fn fire_due(&mut self, engine: &Engine, maneuver: &Maneuver, y: &mut [f64]) -> bool {
        while let Some(step) = maneuver.steps.get(self.cursor) {
            let due = match step.when {
                Trigger::TimeS(at) => at <= self.t + 1e-9,
                Trigger::AfterS(after) => self.last_fire_s + after <= self.t + 1e-9,
                Trigger::LegStarted(k) => self.mode.leg >= k,
                _ => false,
            };
            if !due {
                return false;
            }
            if self.fire_next(engine, maneuver, y) {
                return true;
            }
        }
        false
    }

    /// Fires the program's next step now: applies its commands, logs the event, advances the cursor; returns
    /// whether the step stops the run.
    fn fire_next(&mut self, engine: &Engine, maneuver: &Maneuver, y: &mut [f64]) -> bool {
        let step = &maneuver.steps[self.cursor];
        let stop = fire(engine, &mut self.mode, y, step, self.t);
        self.events.push(event(self.cursor, step, self.t, engine, y));
        self.cursor += 1;
        self.last_fire_s = self.t;
        stop
    }

    /// The segment's end in time (the duration, the pending step's time, the fin's arrival) and whether the pending
    /// step's state trigger is armed in it.
    fn segment_end(&self, engine: &Engine, maneuver: &Maneuver) -> (f64, bool) {
        let mut segment_end = maneuver.duration_s;
        let pending = maneuver.steps.get(self.cursor);
        let mut armed = pending.is_some();
        match pending.map(|s| s.when) {
            Some(Trigger::TimeS(at)) => {
                segment_end = segment_end.min(at);
                armed = false;
            }
            Some(Trigger::AfterS(after)) => {
                segment_end = segment_end.min(self.last_fire_s + after);
                armed = false;
            }
            // A leg starts at a segment's start (a switch ends the segment before it): not watched within one.
            Some(Trigger::LegStarted(_)) => armed = false,
            Some(Trigger::YawRateSteady { min_s, .. }) if self.last_fire_s + min_s > self.t + 1e-9 => {
                segment_end = segment_end.min(self.last_fire_s + min_s);
                armed = false;
            }
            _ => {}
        }
        if let Some(arrival) = engine.deploy_arrival_s(&self.mode, self.t) {
            segment_end = segment_end.min(arrival);
        }
        (segment_end, armed)
    }

    /// Integrates one segment from the current time to `segment_end`, keeping its pieces and samples, stopping at
    /// the earliest watched crossing; returns where it ended and what fired.
    fn integrate<const N: usize>(
        &mut self,
        engine: &Engine,
        maneuver: &Maneuver,
        y: [f64; N],
        resume: Option<Stepper<N>>,
        segment_end: f64,
        mut watches: Vec<(Watch, f64)>,
    ) -> Result<(SegmentEnd<N>, Option<Watch>), RunError> {
        let v = engine.vehicle_states();
        let interval = 1.0 / maneuver.sample_rate_hz;
        let duration = maneuver.duration_s;
        let sample_count = (duration / interval - 1e-9).ceil().max(0.0) as usize + 1;
        let sample_time = |i: usize| (i as f64 * interval).min(duration);
        let integrator = DormandPrince {
            tolerances: Tolerances {
                absolute: maneuver.tolerance,
                relative: maneuver.tolerance,
            },
            state_limit: 1e7,
            ..Default::default()
        };
        let mode = self.mode;
        let cursor = self.cursor;
        let watch_value = |watch: Watch, time: f64, y: &[f64; N]| -> f64 {
            match watch {
                Watch::Step => engine
                    .trigger_value(&maneuver.steps[cursor].when, &mode, time, y)
                    .expect("a state trigger"),
                Watch::Broach => engine.surface_clearance(&engine.state_of(y)),
                Watch::Seabed(depth) => seabed_gap(engine, &engine.state_of(y), depth),
                Watch::Waypoint => engine.leg_gap(&mode, &engine.state_of(y)),
            }
        };
        // Controls that cannot change within the segment are evaluated once (the same numbers `evaluate` gives).
        let held = engine
            .holds_controls::<N>(&mode)
            .then(|| engine.evaluate(&mode, self.t, &y, &engine.state_of(&y)));
        let sample = |ts: f64, y: &[f64; N]| match &held {
            Some(e) => engine.held_sample(ts, y, e),
            None => engine.sample_at(ts, y, &mode),
        };
        let (samples, trajectory, next_sample) = (&mut self.samples, &mut self.trajectory, &mut self.next_sample);
        let step_starts = &mut self.step_starts;
        let mut fired: Option<Watch> = None;
        let mut diverged: Option<IntegrationError> = None;
        let mut over_memory: Option<f64> = None;
        let end = integrator.integrate_segment(
            |time, y| match &held {
                Some(e) => engine.vehicle_derivative(time, y, e),
                None => engine.derivative(&mode, time, y),
            },
            self.t,
            y,
            resume,
            segment_end,
            &engine.error_weights::<N>(&mode),
            &mut self.stats,
            |step: &DenseStep<N>| {
                // Events in this step: the earliest crossing wins.
                let mut stop_at: Option<(Watch, f64)> = None;
                for (watch, g_start) in watches.iter_mut() {
                    let g_end = watch_value(*watch, step.end_s(), &step.end);
                    let crossed = match watch {
                        Watch::Step => (*g_start != 0.0 && g_start.signum() != g_end.signum()) || g_end == 0.0,
                        _ => g_end <= 0.0,
                    };
                    if crossed {
                        let te = if g_end == 0.0 {
                            step.end_s()
                        } else {
                            illinois(
                                |time| watch_value(*watch, time, &step.state_at(time)),
                                step.start_s,
                                step.end_s(),
                                *g_start,
                                g_end,
                            )
                        };
                        if stop_at.is_none_or(|(_, t0)| te < t0) {
                            stop_at = Some((*watch, te));
                        }
                    }
                    *g_start = g_end;
                }
                let until = stop_at.map_or(step.end_s(), |(_, te)| te);
                let s = engine.state_of(&step.end);
                if s.speed_m_s() > MAX_PLAUSIBLE_SPEED_M_S || s.velocity_m_s.x < 0.0 {
                    diverged = Some(IntegrationError::Diverged {
                        time_s: step.start_s,
                        state: engine.state_of(&step.start).to_array6().to_vec(),
                        reason: if s.velocity_m_s.x < 0.0 {
                            "surge reversed".into()
                        } else {
                            "speed above 20 m/s".into()
                        },
                    });
                    return StepVerdict::StopAt(step.start_s);
                }
                trajectory.push(step, v, until);
                if let Some(starts) = step_starts.as_mut() {
                    let mut y = [0.0; MAX_STATES];
                    y[..N].copy_from_slice(&step.start);
                    starts.push(StepStart {
                        y,
                        h: step.stepper.h,
                        previous_err: step.stepper.previous_err,
                        rejected_last: step.stepper.rejected_last,
                    });
                }
                let slack = 1e-12 * step.size_s;
                while *next_sample < sample_count && sample_time(*next_sample) <= until + slack {
                    let ts = sample_time(*next_sample);
                    if stop_at.is_some() && ts > until {
                        break;
                    }
                    samples.push(sample(ts, &step.state_at(ts)));
                    *next_sample += 1;
                }
                let held = samples.len() * SAMPLE_BYTES + trajectory.len() * Trajectory::PIECE_BYTES;
                if held as f64 > MAX_RUN_BYTES {
                    over_memory = Some(until);
                    return StepVerdict::StopAt(until);
                }
                match stop_at {
                    Some(found) => {
                        fired = Some(found.0);
                        StepVerdict::StopAt(found.1)
                    }
                    None => StepVerdict::Continue,
                }
            },
        )?;
        if let Some(error) = diverged {
            return Err(error.into());
        }
        if let Some(time_s) = over_memory {
            return Err(ProgramError {
                field: "sample_rate_hz".into(),
                reason: format!(
                    "{} Hz: by t = {time_s:.1} s the run holds more than one run may ({:.0} MB: {} samples, {} \
                     integrator steps); lower the sample rate, or loosen `tolerance` ({:e})",
                    short_number(maneuver.sample_rate_hz),
                    MAX_RUN_BYTES / 1e6,
                    self.samples.len(),
                    self.trajectory.len(),
                    maneuver.tolerance
                ),
            }
            .into());
        }
        Ok((end, fired))
    }
}

/// Clearance of the hull's bottom above the seabed (m): > 0 clear.
fn seabed_gap(engine: &Engine, s: &State, seabed_m: f64) -> f64 {
    seabed_m - s.position_m.z - engine.hull_radius_m - engine.hull_reach_m * s.attitude_rad.y.sin().abs()
}

fn event(index: usize, step: &Step, t: f64, engine: &Engine, y: &[f64]) -> FiredEvent {
    FiredEvent {
        time_s: t,
        step: index,
        label: step.label.clone().unwrap_or_else(|| step.when.describe()),
        state: engine.state_of(y),
    }
}

/// Applies a step's commands to the mode (resetting an autopilot's integrators when it is engaged afresh);
/// returns whether the step stops the run.
fn fire(engine: &Engine, mode: &mut Mode, y: &mut [f64], step: &Step, t: f64) -> bool {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_integrator_out_of_steps_blames_the_tolerance_and_other_errors_pass() {
        let mut maneuver = Maneuver::new("m".into(), Default::default(), Dof::Six, 10.0, 10.0, Vec::new());
        maneuver.tolerance = 1e-12;
        let out_of_steps = |reason: &str| {
            RunError::Integration(IntegrationError::Diverged {
                time_s: 3.5,
                state: vec![0.0; 12],
                reason: reason.into(),
            })
        };
        match blame_tolerance(out_of_steps("too many steps"), &maneuver) {
            RunError::Program(e) => {
                assert_eq!(e.field, "tolerance");
                assert!(
                    e.reason.starts_with("1e-12: ") && e.reason.contains("t = 3.500 s"),
                    "{e}"
                );
            }
            other => panic!("not blamed on the tolerance: {other}"),
        }
        let blown_up = out_of_steps("state beyond the admissible range");
        assert_eq!(blame_tolerance(blown_up.clone(), &maneuver), blown_up);
    }
}
