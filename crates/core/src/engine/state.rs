//! The resumable run ([`RunState`]): the integration state, its checkpoints at segment starts, and the
//! segment-by-segment advance that locates each trigger and the run's end on the dense output.

use crate::model::conventions::rad_from_deg;
use crate::model::integrate::{
    DenseStep, DormandPrince, IntegrationError, SegmentEnd, Stats, StepVerdict, Stepper, Tolerances,
};
use crate::model::motion::{Dof, FinnedModel, State};
use crate::model::vehicle::{short_number, Vehicle};

use super::current::{water_at, RunCurrent};
use super::dynamics::{
    event, fire, needs_extra_states, seabed_gap, Engine, Mode, PlaneMode, RudderMode, EXTRA_STATES, INT_GUIDANCE,
    INT_GUIDANCE_PITCH, MAX_PLAUSIBLE_SPEED_M_S, SERVO_DORSAL,
};
use super::error::RunError;
use super::limits::MAX_RUN_BYTES;
use super::program::wave_error;
use super::program::{Maneuver, ProgramError, Trigger};
use super::result::{EndedBy, FiredEvent, RunResult};
use super::sample::{RunSample, SAMPLE_BYTES};
use super::trajectory::{illinois, Trajectory};
use super::waves::RunWaves;
use nalgebra::Vector3;
use std::sync::Arc;

/// What one segment watches for on the dense output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Watch {
    Step,
    Broach,
    Seabed(f64),
    /// The mission's leg ends (the along-track distance left reaches the acceptance radius).
    Waypoint,
}

/// Where a run stood at the start of one of its segments (after the steps due then had fired): what a resumed run
/// goes back to.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Checkpoint {
    pub(super) t: f64,
    pub(super) y: Vec<f64>,
    pub(super) mode: Mode,
    pub(super) cursor: usize,
    pub(super) last_fire_s: f64,
    pub(super) samples: usize,
    pub(super) next_sample: usize,
    pub(super) pieces: usize,
    pub(super) events: usize,
    pub(super) stats: Stats,
}

/// Where a run that ended at its duration can go on from: the start of its last step, which was cut short to land
/// on the end (a longer duration continues from there exactly as one run to it would).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Tail {
    pub(super) t: f64,
    pub(super) y: Vec<f64>,
    pub(super) h: f64,
    pub(super) previous_err: f64,
    pub(super) rejected_last: bool,
    pub(super) samples: usize,
    pub(super) pieces: usize,
}

/// The most states a run integrates (6-DOF and the extra states).
pub(super) const MAX_STATES: usize = 12 + EXTRA_STATES;

/// An accepted step's start, with the integrator's state there: a command inside the step goes back to it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct StepStart {
    pub(super) y: [f64; MAX_STATES],
    pub(super) h: f64,
    pub(super) previous_err: f64,
    pub(super) rejected_last: bool,
}

impl StepStart {
    /// The start of accepted step `step`.
    fn of<const N: usize>(step: &DenseStep<N>) -> Self {
        let mut y = [0.0; MAX_STATES];
        y[..N].copy_from_slice(&step.start);
        Self {
            y,
            h: step.stepper.h,
            previous_err: step.stepper.previous_err,
            rejected_last: step.stepper.rejected_last,
        }
    }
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
    /// The waves (none: a calm sea).
    waves: Option<Arc<RunWaves>>,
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
        let waves = match &maneuver.waves {
            None => None,
            Some(spec) => {
                let sea = spec.sea(maneuver.seabed_depth_m).map_err(|e| wave_error(&e))?;
                let density = models.nearest(0.0).coefficients.density_kg_m3;
                RunWaves::new(sea, vehicle, density, maneuver.dof(), depth0, spec.is_irregular())
                    .map_err(|e| wave_error(&e))?
                    .map(Arc::new)
            }
        };
        let engine = Engine::new(vehicle, models, maneuver, current.clone(), waves.clone());
        let fin0 = if vehicle.dorsal_fin.deployed { 1.0 } else { 0.0 };
        let initial = initial_state(&engine, models, maneuver, fin0, depth0)?;
        let mode = initial_mode(&engine, vehicle, maneuver, fin0, depth0);
        let mut y = match engine.dof {
            Dof::Three => initial.to_array3().to_vec(),
            Dof::Six => initial.to_array6().to_vec(),
        };
        let sample_count = SampleGrid::of(maneuver).count;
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
            waves,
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
    pub(super) fn fit_states(&mut self, vehicle: &Vehicle, maneuver: &Maneuver) {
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
        let engine = Engine::new(vehicle, models, maneuver, self.current.clone(), self.waves.clone());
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
    pub(super) fn extend(&mut self) {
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
            waves: self.waves.clone(),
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
        result.waves.clone_from(&self.waves);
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
    pub(super) fn into_result(mut self, vehicle: &Vehicle, models: &FinnedModel, maneuver: &Maneuver) -> RunResult {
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
            waves: self.waves,
        }
    }

    /// The water's velocity in NED at the vehicle in `sample` (m/s): zero in still water.
    pub fn current_at(&self, sample: &RunSample) -> Vector3<f64> {
        water_at(self.current.as_deref(), sample)
    }

    /// The sample at the time the run has reached, as the engine takes it at the end of a run.
    pub fn final_sample(&self, vehicle: &Vehicle, models: &FinnedModel, maneuver: &Maneuver) -> RunSample {
        Engine::new(vehicle, models, maneuver, self.current.clone(), self.waves.clone())
            .sample_at(self.t, &self.y, &self.mode)
    }

    /// One pass of the run: fires the steps due now, then integrates one segment (to the next discontinuity, or an
    /// event inside it), or ends the run.
    pub(super) fn segment<const N: usize>(&mut self, engine: &Engine, maneuver: &Maneuver) -> Result<(), RunError> {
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
    pub(super) fn integrate_segment_from<const N: usize>(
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
            watches.push((Watch::Broach, engine.surface_clearance(&s, self.t)));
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
    pub(super) fn next_leg(&mut self, engine: &Engine, y: &mut [f64]) -> bool {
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
    pub(super) fn legs_due(&mut self, engine: &Engine, y: &mut [f64]) -> bool {
        while engine.mission.is_some() && engine.leg_gap(&self.mode, &engine.state_of(y)) <= 0.0 {
            if self.next_leg(engine, y) {
                return true;
            }
        }
        false
    }

    /// Fires every step that is due at the current time; returns whether one stopped the run.
    pub(super) fn fire_due(&mut self, engine: &Engine, maneuver: &Maneuver, y: &mut [f64]) -> bool {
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
    pub(super) fn fire_next(&mut self, engine: &Engine, maneuver: &Maneuver, y: &mut [f64]) -> bool {
        let step = &maneuver.steps[self.cursor];
        let stop = fire(engine, &mut self.mode, y, step, self.t);
        self.events.push(event(self.cursor, step, self.t, engine, y));
        self.cursor += 1;
        self.last_fire_s = self.t;
        stop
    }

    /// The segment's end in time (the duration, the pending step's time, the fin's arrival) and whether the pending
    /// step's state trigger is armed in it.
    pub(super) fn segment_end(&self, engine: &Engine, maneuver: &Maneuver) -> (f64, bool) {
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

    /// The error of a run that, by `time_s`, holds more than one run may ([`MAX_RUN_BYTES`]).
    fn memory_error(&self, maneuver: &Maneuver, time_s: f64) -> RunError {
        ProgramError {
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
        .into()
    }

    /// Integrates one segment from the current time to `segment_end`, keeping its pieces and samples, stopping at
    /// the earliest watched crossing; returns where it ended and what fired.
    pub(super) fn integrate<const N: usize>(
        &mut self,
        engine: &Engine,
        maneuver: &Maneuver,
        y: [f64; N],
        resume: Option<Stepper<N>>,
        segment_end: f64,
        mut watches: Vec<(Watch, f64)>,
    ) -> Result<(SegmentEnd<N>, Option<Watch>), RunError> {
        let v = engine.vehicle_states();
        let grid = SampleGrid::of(maneuver);
        let integrator = integrator_for(maneuver);
        let mode = self.mode;
        let trigger = maneuver.steps.get(self.cursor).map(|s| &s.when);
        let watch_value = |watch: Watch, time: f64, y: &[f64; N]| watched(engine, &mode, trigger, watch, time, y);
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
                let stop_at = earliest_crossing(&mut watches, step, &watch_value);
                let until = stop_at.map_or(step.end_s(), |(_, te)| te);
                if let Some(error) = implausible(engine, step) {
                    diverged = Some(error);
                    return StepVerdict::StopAt(step.start_s);
                }
                trajectory.push(step, v, until);
                if let Some(starts) = step_starts.as_mut() {
                    starts.push(StepStart::of(step));
                }
                grid.each_due(next_sample, until, stop_at.is_some(), step.size_s, |ts| {
                    samples.push(sample(ts, &step.state_at(ts)));
                });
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
            return Err(self.memory_error(maneuver, time_s));
        }
        Ok((end, fired))
    }
}

/// The output sample times of a maneuver: every 1/rate from 0, the last at its duration.
struct SampleGrid {
    /// Between two samples (s).
    interval_s: f64,
    /// The maneuver's duration (s).
    duration_s: f64,
    /// How many samples a run of the whole duration has.
    count: usize,
}

impl SampleGrid {
    fn of(maneuver: &Maneuver) -> Self {
        let interval_s = 1.0 / maneuver.sample_rate_hz;
        Self {
            interval_s,
            duration_s: maneuver.duration_s,
            count: (maneuver.duration_s / interval_s - 1e-9).ceil().max(0.0) as usize + 1,
        }
    }

    /// Sample `i`'s time (s).
    fn time(&self, i: usize) -> f64 {
        (i as f64 * self.interval_s).min(self.duration_s)
    }

    /// Hands `take` every sample time from `next` up to `until` (within rounding of a step `step_s` long; not past
    /// `until` where the step stops there), advancing `next`.
    fn each_due(&self, next: &mut usize, until: f64, stops: bool, step_s: f64, mut take: impl FnMut(f64)) {
        let slack = 1e-12 * step_s;
        while *next < self.count && self.time(*next) <= until + slack {
            let ts = self.time(*next);
            if stops && ts > until {
                break;
            }
            take(ts);
            *next += 1;
        }
    }
}

/// The state a run starts from: straight ahead at the maneuver's speed (the steady speed of the fin's starting
/// state where none is given), on its heading and, in 6-DOF, at its depth, which must leave the hull under the
/// surface and above the seabed.
fn initial_state(
    engine: &Engine,
    models: &FinnedModel,
    maneuver: &Maneuver,
    fin0: f64,
    depth0: f64,
) -> Result<State, RunError> {
    let speed = maneuver
        .initial
        .speed_m_s
        .unwrap_or_else(|| models.nearest(fin0).steady_speed_m_s());
    let mut initial = State::straight(speed);
    initial.attitude_rad.z = engine.heading0_rad;
    if engine.dof == Dof::Six {
        initial.position_m.z = depth0;
        if engine.surface_clearance(&initial, 0.0) <= 0.0 {
            return Err(ProgramError {
                field: "initial.depth_m".into(),
                reason: format!(
                    "{} m: the hull (radius {:.3} m) breaks the surface; start deeper",
                    short_number(depth0),
                    engine.hull_radius_m
                ),
            }
            .into());
        }
        // An erected fin's tip (the dorsal's above, the ventral's below): the fin's span stays in the water.
        let erected = models.of_fin(true);
        let v = &erected.vehicle;
        let tip = |fin: &crate::model::vehicle::ErectableFin| v.hull.radius_m(fin.x_m) + fin.span_m;
        if erected.coefficients.dorsal.is_some() && depth0 - tip(&v.dorsal_fin) <= 0.0 {
            return Err(ProgramError {
                field: "initial.depth_m".into(),
                reason: format!(
                    "{} m: the dorsal fin's tip ({:.4} m above the axis: the hull's radius and \
                     dorsal_fin.span_m {}) breaks the surface; start deeper or give the fin a shorter span",
                    short_number(depth0),
                    tip(&v.dorsal_fin),
                    v.dorsal_fin.span_m
                ),
            }
            .into());
        }
        if let (Some(seabed), Some(ventral)) = (maneuver.seabed_depth_m, v.erected_ventral_fin()) {
            if seabed - depth0 <= tip(ventral) {
                return Err(ProgramError {
                    field: "seabed_depth_m".into(),
                    reason: format!(
                        "{seabed} m: the ventral fin's tip ({:.4} m below the axis, ventral_fin.span_m {}) at \
                         {depth0} m reaches the seabed",
                        tip(ventral),
                        ventral.span_m
                    ),
                }
                .into());
            }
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
    Ok(initial)
}

/// The controls' modes a run starts in: the mission's guidance, or the heading and depth autopilots where they are
/// on at the start, else the surfaces at zero; the fin at its starting state and angle.
fn initial_mode(engine: &Engine, vehicle: &Vehicle, maneuver: &Maneuver, fin0: f64, depth0: f64) -> Mode {
    Mode {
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
        thrust_fraction: None,
    }
}

/// The integrator of a maneuver: Dormand–Prince at its tolerance (absolute and relative).
fn integrator_for(maneuver: &Maneuver) -> DormandPrince {
    DormandPrince {
        tolerances: Tolerances {
            absolute: maneuver.tolerance,
            relative: maneuver.tolerance,
        },
        state_limit: 1e7,
        ..Default::default()
    }
}

/// The value of a watched function at `time` with state `y`, zero at its crossing: the next step's state trigger
/// (`trigger`), the hull's clearance of the surface or of the seabed, the distance left on the mission's leg.
fn watched<const N: usize>(
    engine: &Engine,
    mode: &Mode,
    trigger: Option<&Trigger>,
    watch: Watch,
    time: f64,
    y: &[f64; N],
) -> f64 {
    match watch {
        Watch::Step => engine
            .trigger_value(trigger.expect("a step is next"), mode, time, y)
            .expect("a state trigger"),
        Watch::Broach => engine.surface_clearance(&engine.state_of(y), time),
        Watch::Seabed(depth) => seabed_gap(engine, &engine.state_of(y), depth),
        Watch::Waypoint => engine.leg_gap(mode, &engine.state_of(y)),
    }
}

/// The earliest of the watched crossings within `step` (each watch's value at the step's start in `watches`,
/// advanced to its end), located by the Illinois root finder on the dense output; `None` where none crosses.
fn earliest_crossing<const N: usize, F: Fn(Watch, f64, &[f64; N]) -> f64>(
    watches: &mut [(Watch, f64)],
    step: &DenseStep<N>,
    value: &F,
) -> Option<(Watch, f64)> {
    let mut stop_at: Option<(Watch, f64)> = None;
    for (watch, g_start) in watches.iter_mut() {
        let g_end = value(*watch, step.end_s(), &step.end);
        let crossed = match watch {
            Watch::Step => (*g_start != 0.0 && g_start.signum() != g_end.signum()) || g_end == 0.0,
            _ => g_end <= 0.0,
        };
        if crossed {
            let te = if g_end == 0.0 {
                step.end_s()
            } else {
                illinois(
                    |time| value(*watch, time, &step.state_at(time)),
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
    stop_at
}

/// The divergence of a step that ends beyond a plausible speed ([`MAX_PLAUSIBLE_SPEED_M_S`]) or with the surge
/// reversed; `None` for a plausible one.
fn implausible<const N: usize>(engine: &Engine, step: &DenseStep<N>) -> Option<IntegrationError> {
    let s = engine.state_of(&step.end);
    (s.speed_m_s() > MAX_PLAUSIBLE_SPEED_M_S || s.velocity_m_s.x < 0.0).then(|| IntegrationError::Diverged {
        time_s: step.start_s,
        state: engine.state_of(&step.start).to_array6().to_vec(),
        reason: if s.velocity_m_s.x < 0.0 {
            "surge reversed".into()
        } else {
            "speed above 20 m/s".into()
        },
    })
}

/// An integrator that ran out of steps blames the maneuver's `tolerance` (a tight one, in range, can need more
/// steps than the integrator may take); other errors pass unchanged.
pub(super) fn blame_tolerance(error: RunError, maneuver: &Maneuver) -> RunError {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::integrate::IntegrationError;
    use crate::model::motion::Dof;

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
