//! The front door of the library: a [`Simulator`] is a validated vehicle with its models derived once; it runs any
//! [`Maneuver`] (a file, a program built in code, a standard maneuver of [`crate::maneuvers`]) into a [`Run`], which
//! owns everything the run produced and the models it ran with, and answers the state and the forces at any time,
//! its CSV table and its metrics.
//!
//! No precondition is left to the caller: the vehicle is checked when the simulator is made (field ranges and
//! physical consistency), the maneuver when it is run (fields, limits, memory), and the models always match both.

use std::sync::Arc;

use crate::engine::history::{run_csv, Layout, RunTable};
use crate::engine::program::{Maneuver, Step, Trigger};
use crate::engine::{self, EndedBy, FiredEvent, RunError, RunResult, RunSample, RunState};
use crate::model::forces::ForceBreakdown;
use crate::model::motion::{FinnedModel, Model, State};
use crate::model::vehicle::{Vehicle, VehicleError};

/// A vehicle ready to run maneuvers: validated, its models (the dorsal fin retracted and erected) derived once.
#[derive(Debug, Clone)]
pub struct Simulator {
    vehicle: Arc<Vehicle>,
    models: Arc<FinnedModel>,
}

impl Simulator {
    /// Validates `vehicle` (every field's range, then the physical consistency checks) and derives its models.
    pub fn new(vehicle: Vehicle) -> Result<Self, VehicleError> {
        use crate::model::consistency;
        vehicle.validate()?;
        consistency::check_fins(&vehicle)?;
        // The consistency checks on the model derived here, not on one of their own.
        let models = FinnedModel::new(&vehicle, true).map_err(consistency::model_error)?;
        if !consistency::checked_last(&vehicle) {
            let deployed = vehicle.dorsal_fin.deployed;
            consistency::check_model(models.of_fin(deployed))?;
            consistency::remember_checked(&vehicle);
        }
        Ok(Self {
            models: Arc::new(models),
            vehicle: Arc::new(vehicle),
        })
    }

    /// The simulator of a model derived (and its vehicle checked) by the caller, the fin fixed as the model has it:
    /// the studies' points, each a vehicle checked once when the study was planned.
    pub(crate) fn of_model(model: Model) -> Self {
        Self {
            vehicle: Arc::new(model.vehicle.clone()),
            models: Arc::new(FinnedModel::fixed(model)),
        }
    }

    /// The simulator of a preset vehicle (`remus100-trakht2019`, …: [`crate::model::vehicle::PRESET_NAMES`]).
    pub fn preset(name: &str) -> Result<Self, VehicleError> {
        Self::new(Vehicle::preset(name)?)
    }

    /// The simulator of the same vehicle with its dorsal fin erected or retracted at the start, the models shared
    /// (both fin states are derived already); the vehicle checked again where the fin is erected.
    pub fn with_fin_deployed(&self, deployed: bool) -> Result<Self, VehicleError> {
        if self.vehicle.dorsal_fin.deployed == deployed {
            return Ok(self.clone());
        }
        let mut vehicle = (*self.vehicle).clone();
        vehicle.dorsal_fin.deployed = deployed;
        vehicle.validate()?;
        // The checks on the model of that fin state, derived already.
        crate::model::consistency::check_model(self.models.of_fin(deployed))?;
        Ok(Self {
            vehicle: Arc::new(vehicle),
            models: Arc::clone(&self.models),
        })
    }

    /// The vehicle as given (its dorsal fin erected or not, as its file says).
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    /// The model of the vehicle with its dorsal fin as the file has it (coefficients, mass matrix, forces).
    pub fn model(&self) -> &Model {
        let deployed = self.vehicle().dorsal_fin.deployed;
        self.models.of_fin(deployed)
    }

    /// Both models (retracted and erected), for the engine and the force breakdowns.
    pub fn models(&self) -> &FinnedModel {
        &self.models
    }

    /// Runs a maneuver (validated first: a bad field is an error naming it, never a panic).
    pub fn run(&self, maneuver: &Maneuver) -> Result<Run, RunError> {
        let result = engine::run(self.vehicle(), &self.models, maneuver)?;
        Ok(Run {
            result: Arc::new(result),
            models: Arc::clone(&self.models),
        })
    }
}

/// A run driven from outside, step by step (a controller under test, a reinforcement-learning agent): each
/// [`ControlledRun::step`] gives the commands from now on (a program step at the time reached) and advances the
/// resumable engine by a time, from where it was; nothing before is run again but the last step's stretch (the
/// engine goes back to the start of the segment the new command cuts, as the lab's commands do). The result equals
/// running the program of all the commands in one go.
#[derive(Debug, Clone)]
pub struct ControlledRun {
    simulator: Simulator,
    maneuver: Maneuver,
    state: RunState,
}

impl ControlledRun {
    /// Starts `maneuver` (its DOF, initial state, current, autopilots and sample rate; its own steps are left out:
    /// the commands replace them) on the simulator's vehicle, at t = 0, nothing integrated yet.
    pub fn new(simulator: &Simulator, maneuver: &Maneuver) -> Result<Self, RunError> {
        let mut maneuver = maneuver.clone();
        maneuver.steps.clear();
        maneuver.duration_s = MIN_STEP_S;
        let state = RunState::start_resumable(simulator.vehicle(), simulator.models(), &maneuver)?;
        Ok(Self {
            simulator: simulator.clone(),
            maneuver,
            state,
        })
    }

    /// The time reached (s).
    pub fn time_s(&self) -> f64 {
        self.state.time_s()
    }

    /// The sample at the time reached: the state, the controls and setpoints.
    pub fn sample(&self) -> RunSample {
        self.state
            .final_sample(self.simulator.vehicle(), self.simulator.models(), &self.maneuver)
    }

    /// The velocity over ground in NED at `sample` of this run (m/s): through the water plus the run's current.
    pub fn track_ned_m_s(&self, sample: &RunSample) -> nalgebra::Vector3<f64> {
        sample.track_ned_m_s(self.state.current_at(sample))
    }

    /// The columns of this run's time history ([`Layout`]: the CSV's).
    pub fn layout(&mut self) -> Layout {
        self.with_result(Layout::of)
    }

    /// The numbers of the time reached in `layout`'s columns, exact (the CSV's last row before rounding), and the
    /// force breakdown there (every family's wrench about the body origin, N and N·m): what the FMU outputs.
    pub fn latest_row(&mut self, layout: &Layout) -> (Vec<f64>, ForceBreakdown) {
        self.with_result(|models, run| {
            let last = run.samples.len() - 1;
            let forces = run.forces_at(models, last);
            let mut row = Vec::with_capacity(layout.columns.len());
            layout.row_with_forces(run, None, last, &forces, &mut row);
            (row, forces)
        })
    }

    /// `f` of the run so far as a result (its samples lent, not copied; its program left out, not copied: what
    /// the columns and loads need is the run's settings).
    fn with_result<T>(&mut self, f: impl FnOnce(&FinnedModel, &RunResult) -> T) -> T {
        let (vehicle, models) = (self.simulator.vehicle(), self.simulator.models());
        let steps = std::mem::take(&mut self.maneuver.steps);
        let mut run = self.state.lent(vehicle, models, &self.maneuver);
        self.maneuver.steps = steps;
        let out = f(models, &run);
        self.state.reclaim(&mut run);
        out
    }

    /// Whether the run has ended by itself (a broach, the seabed, a mission's last waypoint).
    pub fn ended_by(&self) -> Option<EndedBy> {
        self.state.ended_by().filter(|e| *e != EndedBy::Duration)
    }

    /// Applies `command` (its trigger ignored: it fires now; an empty step changes nothing) and advances by
    /// `dt_s` (s, at least 1 ms); returns the sample reached. A command the vehicle cannot follow (a rudder over its
    /// limit) is an error naming it, the run left as it was.
    pub fn step(&mut self, command: Step, dt_s: f64) -> Result<RunSample, RunError> {
        let now = self.state.time_s();
        let commands = command.rudder.is_some()
            || command.plane.is_some()
            || command.dorsal_angle_deg.is_some()
            || command.dorsal.is_some()
            || command.thrust_fraction.is_some();
        let step = Step {
            when: Trigger::TimeS(now),
            stop: false,
            ..command
        };
        // The command checked alone, as the program's step would be (its fields, the vehicle's limits, the run's
        // length and memory), without copying the history of steps.
        let history = std::mem::take(&mut self.maneuver.steps);
        let probe = Maneuver {
            steps: if commands {
                vec![Step {
                    when: Trigger::TimeS(0.0),
                    ..step.clone()
                }]
            } else {
                Vec::new()
            },
            duration_s: now + dt_s.max(MIN_STEP_S),
            ..self.maneuver.clone()
        };
        self.maneuver.steps = history;
        let limits = &self.simulator.vehicle().limits;
        probe.validate()?;
        probe.check_limits(limits.max_rudder_deg, limits.max_dorsal_angle_deg)?;
        if commands && self.maneuver.steps.len() >= crate::engine::limits::MAX_STEPS {
            return Err(crate::engine::program::ProgramError {
                field: "step".into(),
                reason: format!("at most {} commands in one run", crate::engine::limits::MAX_STEPS),
            }
            .into());
        }
        if commands {
            if now > 0.0 {
                self.state.rewind(now, self.maneuver.steps.len());
            }
            self.maneuver.steps.push(step);
        }
        self.maneuver.duration_s = probe.duration_s;
        self.state.advance(
            self.simulator.vehicle(),
            self.simulator.models(),
            &self.maneuver,
            f64::INFINITY,
        )?;
        Ok(self.sample())
    }
}

/// The shortest step of a [`ControlledRun`] (s).
pub const MIN_STEP_S: f64 = 1e-3;

/// A whole run kept resumable, for a program that changes as it plays (the lab's: a command at the playhead, a
/// longer horizon): a changed program is run from the engine's last checkpoint before the change, never from the
/// start again unless its settings changed. The result always equals running the current program in one go.
#[derive(Debug, Clone)]
pub struct ResumableRun {
    simulator: Simulator,
    maneuver: Maneuver,
    /// The engine's result, lent by `state` after each change and taken back before the next.
    result: RunResult,
    state: RunState,
}

impl ResumableRun {
    /// Runs `maneuver` whole on the simulator's vehicle (validated first, as [`Simulator::run`]).
    pub fn new(simulator: &Simulator, maneuver: &Maneuver) -> Result<Self, RunError> {
        let (vehicle, models) = (simulator.vehicle(), simulator.models());
        let mut state = RunState::start_resumable(vehicle, models, maneuver)?;
        state.advance(vehicle, models, maneuver, f64::INFINITY)?;
        let result = state.lent(vehicle, models, maneuver);
        Ok(Self {
            simulator: simulator.clone(),
            maneuver: maneuver.clone(),
            result,
            state,
        })
    }

    /// The simulator it runs on.
    pub fn simulator(&self) -> &Simulator {
        &self.simulator
    }

    /// The program it ran.
    pub fn maneuver(&self) -> &Maneuver {
        &self.maneuver
    }

    /// The engine's result of the program as it stands (on an error of the last change: as far as it got).
    pub fn result(&self) -> &RunResult {
        &self.result
    }

    /// Runs a changed program (other steps after those that had fired by `at_s`, a longer duration): from the
    /// engine's last checkpoint before the change when only the program's later steps or its duration changed,
    /// from t = 0 when a setting did (the DOF, the sample rate, the tolerance, the start, the autopilots, the
    /// seabed, the current) or the program erects the fin where the old one never did.
    /// A changed program that is not valid (a field, the vehicle's limits) is refused, the run left as it was.
    pub fn update(&mut self, maneuver: &Maneuver, at_s: f64) -> Result<(), RunError> {
        let (a, b) = (&self.maneuver, maneuver);
        let settings_kept = a.vehicle == b.vehicle
            && a.dof == b.dof
            && a.sample_rate_hz == b.sample_rate_hz
            && a.tolerance == b.tolerance
            && a.initial == b.initial
            && a.autopilot == b.autopilot
            && a.seabed_depth_m == b.seabed_depth_m
            && a.current == b.current;
        // A program that starts erecting the fin where the old one never did holds the fin's angle from t = 0
        // (the engine's start sets it only for a program that erects the fin at some time).
        let erects = |m: &Maneuver| m.steps.iter().any(|s| s.dorsal.is_some());
        let fin_kept = erects(a) || !erects(b);
        // The steps kept were checked in the program before (the same settings, no longer a duration).
        let kept = a.steps.iter().zip(&b.steps).take_while(|(a, b)| a == b).count();
        let checked = if settings_kept && b.duration_s >= a.duration_s {
            kept
        } else {
            0
        };
        let limits = &self.simulator.vehicle().limits;
        b.validate_from(checked)?;
        b.check_limits_from(checked, limits.max_rudder_deg, limits.max_dorsal_angle_deg)?;
        if !(settings_kept && fin_kept) {
            *self = Self::new(&self.simulator, maneuver)?;
            return Ok(());
        }
        // The result lent comes back to the state, which goes on (or back) and lends it again, even when the run
        // fails part-way.
        self.state.reclaim(&mut self.result);
        // Only the duration changed: the run goes on from its end (its last step, as one run would).
        if kept != b.steps.len() || kept != a.steps.len() {
            self.state.rewind(at_s, kept);
        }
        self.maneuver.clone_from(maneuver);
        let (vehicle, models) = (self.simulator.vehicle(), self.simulator.models());
        let advanced = self.state.advance(vehicle, models, &self.maneuver, f64::INFINITY);
        self.state.lend(vehicle, models, &self.maneuver, &mut self.result);
        advanced
    }
}

/// A finished run: its samples, events, ending, dense trajectory and the models it ran with (shared: a clone is
/// cheap).
#[derive(Debug, Clone)]
pub struct Run {
    result: Arc<RunResult>,
    models: Arc<FinnedModel>,
}

impl Run {
    /// The engine's result (samples, events, ending, trajectory, integrator statistics).
    pub fn result(&self) -> &RunResult {
        &self.result
    }

    /// The models it ran with.
    pub fn models(&self) -> &FinnedModel {
        &self.models
    }

    /// The maneuver it ran.
    pub fn maneuver(&self) -> &Maneuver {
        &self.result.maneuver
    }

    /// The output samples (at the maneuver's sample rate from t = 0, and one at the end).
    pub fn samples(&self) -> &[RunSample] {
        &self.result.samples
    }

    /// The program steps that fired, in order.
    pub fn events(&self) -> &[FiredEvent] {
        &self.result.events
    }

    /// How it ended.
    pub fn ended_by(&self) -> EndedBy {
        self.result.ended_by
    }

    /// When it ended (s).
    pub fn end_time_s(&self) -> f64 {
        self.result.end_time_s
    }

    /// The state at `t_s` on the dense output (clamped to the run), between samples as exactly as the integrator.
    pub fn state_at(&self, t_s: f64) -> State {
        self.result.trajectory.state_at(t_s.clamp(0.0, self.result.end_time_s))
    }

    /// The sample shown at `t_s`: the state on the dense output, the controls, setpoints and fin of the last
    /// output sample at or before it.
    pub fn sample_at(&self, t_s: f64) -> RunSample {
        self.result.sample_at(t_s)
    }

    /// The force breakdown at `t_s` (N, N·m, body axes): each force family, with the fin at its erected fraction.
    pub fn forces_at(&self, t_s: f64) -> ForceBreakdown {
        self.result.forces_of(&self.models, &self.sample_at(t_s))
    }

    /// The force breakdown at output sample `index` (its state, controls and fin fraction exactly).
    pub fn forces_at_sample(&self, index: usize) -> ForceBreakdown {
        self.result.forces_at(&self.models, index)
    }

    /// The run's result, owned (the run's own, not a copy, where nothing else holds it).
    pub fn into_result(self) -> RunResult {
        Arc::try_unwrap(self.result).unwrap_or_else(|shared| (*shared).clone())
    }

    /// The time history as CSV (the columns of `--csv`, `docs/maneuvers.md`).
    pub fn csv(&self) -> String {
        run_csv(&self.models, &self.result)
    }

    /// The time history as columns of numbers: the CSV's columns at full precision.
    pub fn table(&self) -> RunTable {
        RunTable::of(&self.models, &self.result)
    }

    /// The run as it stood at `t_s` (for the metrics of a run in progress).
    pub fn until(&self, t_s: f64) -> Self {
        Self {
            result: Arc::new(self.result.until(t_s)),
            models: Arc::clone(&self.models),
        }
    }
}
