//! A lab session: the maneuver being run (its command program, extended by the user's commands), its engine
//! result for the vehicle and for an optional ghost, and the playhead that the scene, plots and timeline show.
//!
//! Everything is the engine's: a session never integrates by itself. A command the user gives at the playhead
//! (rudder, heading or depth setpoint, fin) becomes a program step at that time; the program keeps the steps that
//! had fired by then, so the run up to the playhead is unchanged, and the engine resumes both vehicles' runs from
//! their last checkpoint before the playhead (the result equals running the new program in one go).
//! A free run is simulated [`FREE_RUN_HORIZON_S`] ahead of the playhead and extended as the playhead gets there.

use dorsal_core::analysis::stability::Stability;
use dorsal_core::analysis::trim::TrimError;
use dorsal_core::engine::guidance::Guidance;
use dorsal_core::engine::limits::MAX_DURATION_S;
use dorsal_core::engine::program::{Maneuver, Step, Trigger};
use dorsal_core::engine::{self, track_of, RunError, RunResult, RunSample, TrackPoint};
use dorsal_core::model::forces::ForceBreakdown;
use dorsal_core::model::motion::{FinnedModel, Model, State};
use dorsal_core::model::vehicle::{Vehicle, VehicleError};
use dorsal_core::{ResumableRun, Simulator};

use super::choice::FREE_RUN_HORIZON_S;
use super::tank::TankPair;

/// Label of the program steps the user's commands add.
pub const USER_STEP_LABEL: &str = "user";

/// Commands closer together than this (s) and setting the same fields are merged into one step, so that a slider
/// dragged while the run goes does not add a step per frame.
pub const MERGE_WINDOW_S: f64 = 0.25;

/// Why a session could not start or take a change: its vehicle (or the ghost's) is refused, or the run failed.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    /// A vehicle failed its checks (a field's range, the physical consistency).
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    /// The program cannot run on the vehicle, or the run diverged.
    #[error(transparent)]
    Run(#[from] RunError),
}

/// What the ghost vehicle is.
#[derive(Debug, Clone, PartialEq)]
pub enum GhostSpec {
    /// The same vehicle with its dorsal fin retracted throughout (the program's fin commands left out).
    WithoutFin,
    /// Another vehicle (a second fin configuration, another preset) running the same program.
    Vehicle(Box<Vehicle>),
    /// The same vehicle flying the mission with another guidance (law and gains).
    Guidance(Guidance),
    /// The same vehicle and program in a calm sea.
    CalmSea,
}

/// One vehicle's run in a session: resumable, so that a command or a longer horizon costs the time from the
/// playhead on, never the whole program again.
#[derive(Debug, Clone)]
pub struct LabRun {
    run: ResumableRun,
}

impl LabRun {
    fn new(vehicle: Vehicle, maneuver: Maneuver) -> Result<Self, SessionError> {
        Self::on(&Simulator::new(vehicle)?, maneuver)
    }

    fn on(simulator: &Simulator, maneuver: Maneuver) -> Result<Self, SessionError> {
        Ok(Self {
            run: ResumableRun::new(simulator, &maneuver)?,
        })
    }

    /// The vehicle.
    pub fn vehicle(&self) -> &Vehicle {
        self.run.simulator().vehicle()
    }

    /// Its models (the fin retracted and erected).
    pub fn models(&self) -> &FinnedModel {
        self.run.simulator().models()
    }

    /// The program it ran (the ghost's may leave out the fin commands).
    pub fn maneuver(&self) -> &Maneuver {
        self.run.maneuver()
    }

    /// The engine's result of the program as it stands.
    pub fn run(&self) -> &RunResult {
        self.run.result()
    }

    /// The sample shown at `t_s`: the state interpolated on the dense output, the controls, setpoints and fin of
    /// the last output sample at or before it.
    pub fn sample_at(&self, t_s: f64) -> RunSample {
        self.run().sample_at(t_s)
    }

    /// The force breakdown at `t_s`.
    pub fn forces_at(&self, t_s: f64) -> ForceBreakdown {
        self.run().forces_of(self.models(), &self.sample_at(t_s))
    }

    /// The output samples up to `t_s` (for plots and the trail).
    pub fn samples_until(&self, t_s: f64) -> &[RunSample] {
        let samples = &self.run().samples;
        let n = samples.partition_point(|s| s.time_s <= t_s + 1e-12);
        &samples[..n.max(1)]
    }

    /// Where the vehicle is on its mission's path at `t_s`: the leg (the engine's switching rule replayed up to
    /// then) and the errors on it; `None` without a mission.
    pub fn track_at(&self, t_s: f64) -> Option<TrackPoint> {
        let (waypoints, guidance) = self.maneuver().mission()?;
        let now = self.sample_at(t_s).state.position_m;
        let points = self
            .samples_until(t_s)
            .iter()
            .map(|s| (s.state.position_m.x, s.state.position_m.y))
            .chain(std::iter::once((now.x, now.y)));
        track_of(waypoints, &guidance, points).last().copied()
    }

    /// The water's velocity at the vehicle at `t_s` (earth frame, NED, m/s): zero in still water.
    pub fn current_at(&self, t_s: f64) -> nalgebra::Vector3<f64> {
        self.run().current_at(&self.sample_at(t_s))
    }

    /// The earth positions of the path up to `t_s`, ending at the state then (m).
    pub fn trail_until(&self, t_s: f64) -> Vec<[f64; 3]> {
        let mut trail: Vec<[f64; 3]> = self
            .samples_until(t_s)
            .iter()
            .map(|s| s.state.position_m.into())
            .collect();
        trail.push(self.sample_at(t_s).state.position_m.into());
        trail
    }
}

/// The straight-line stability of a vehicle, bare and with its dorsal fin erected.
#[derive(Debug, Clone)]
pub struct StabilityPair {
    /// The vehicle with the fin retracted.
    pub bare: Result<Stability, TrimError>,
    /// The vehicle with the fin erected (its geometry and angle as the vehicle file sets them).
    pub finned: Result<Stability, TrimError>,
}

impl StabilityPair {
    /// Analyses the vehicle bare and with its fin erected, as [`Stability::analyse`] at the file's steady speed
    /// (as `dorsal stability` does).
    pub fn of(vehicle: &Vehicle) -> Self {
        let analyse = |deployed: bool| {
            let mut v = vehicle.clone();
            v.dorsal_fin.deployed = deployed;
            Stability::analyse(&Model::new(&v)?, None)
        };
        Self {
            bare: analyse(false),
            finned: analyse(true),
        }
    }

    /// The analysis for the fin's erected fraction now (the nearer of the two).
    pub fn current(&self, fin_fraction: f64) -> &Result<Stability, TrimError> {
        if fin_fraction >= 0.5 {
            &self.finned
        } else {
            &self.bare
        }
    }
}

/// A running lab session.
#[derive(Debug, Clone)]
pub struct Session {
    /// The program so far (the picked maneuver, then the user's commands).
    pub maneuver: Maneuver,
    /// The vehicle's run.
    pub main: LabRun,
    /// The ghost, when on.
    pub ghost: Option<LabRun>,
    /// What the ghost is.
    pub ghost_spec: Option<GhostSpec>,
    /// The playhead (s): what the scene, plots and metrics show.
    pub time_s: f64,
    /// Whether the run is open-ended (a free run, or a maneuver the user took over): extended as it plays.
    pub open_ended: bool,
    /// The straight-line stability of the vehicle (bare and with its fin).
    pub stability: StabilityPair,
    /// The towing tank's PMM tests of the vehicle (bare and with its fin).
    pub tank: TankPair,
}

impl Session {
    /// Starts `maneuver` on `vehicle` at t = 0 (`open_ended` for a free run), with a ghost if asked.
    pub fn start(
        vehicle: Vehicle,
        maneuver: Maneuver,
        open_ended: bool,
        ghost: Option<GhostSpec>,
    ) -> Result<Self, SessionError> {
        let main = LabRun::new(vehicle, maneuver.clone())?;
        let stability = StabilityPair::of(main.vehicle());
        let tank = TankPair::of(main.vehicle());
        let mut session = Self {
            maneuver,
            main,
            ghost: None,
            ghost_spec: ghost,
            time_s: 0.0,
            open_ended,
            stability,
            tank,
        };
        session.ghost = session.run_ghost()?;
        Ok(session)
    }

    /// The ghost's program for the current program.
    fn ghost_program(&self) -> Option<Maneuver> {
        Some(match self.ghost_spec.as_ref()? {
            GhostSpec::WithoutFin => self.maneuver.without_fin_commands(),
            GhostSpec::Vehicle(_) => self.maneuver.clone(),
            GhostSpec::Guidance(g) => Maneuver {
                guidance: Some(*g),
                ..self.maneuver.clone()
            },
            GhostSpec::CalmSea => Maneuver {
                waves: None,
                ..self.maneuver.clone()
            },
        })
    }

    /// The ghost's simulator: the main one's (its fin retracted for [`GhostSpec::WithoutFin`], the models shared)
    /// or another vehicle's.
    fn ghost_simulator(&self) -> Option<Result<Simulator, VehicleError>> {
        let main = self.main.run.simulator();
        Some(match self.ghost_spec.as_ref()? {
            GhostSpec::WithoutFin => main.with_fin_deployed(false),
            GhostSpec::Vehicle(v) => Simulator::new((**v).clone()),
            GhostSpec::Guidance(_) | GhostSpec::CalmSea => Ok(main.clone()),
        })
    }

    fn run_ghost(&self) -> Result<Option<LabRun>, SessionError> {
        match (self.ghost_simulator(), self.ghost_program()) {
            (Some(simulator), Some(maneuver)) => Ok(Some(LabRun::on(&simulator?, maneuver)?)),
            _ => Ok(None),
        }
    }

    /// Runs the changed program (a command at `at_s`, a longer horizon) on both vehicles, each resumed from its
    /// last checkpoint before the change.
    fn resume(&mut self, at_s: f64) -> Result<(), RunError> {
        self.main.run.update(&self.maneuver, at_s)?;
        if let (Some(maneuver), Some(ghost)) = (self.ghost_program(), self.ghost.as_mut()) {
            ghost.run.update(&maneuver, at_s)?;
        }
        self.time_s = self.time_s.min(self.end_time_s());
        Ok(())
    }

    /// When the shown run ends (s): the earlier of the two vehicles' ends.
    pub fn end_time_s(&self) -> f64 {
        let main = self.main.run().end_time_s;
        self.ghost.as_ref().map_or(main, |g| main.min(g.run().end_time_s))
    }

    /// Whether the playhead has reached the end of a maneuver that does not go on.
    pub fn finished(&self) -> bool {
        !self.open_ended && self.time_s >= self.end_time_s() - 1e-9
    }

    /// Moves the playhead on by `dt_s` of simulated time, extending an open-ended run ahead of it.
    pub fn advance(&mut self, dt_s: f64) -> Result<(), RunError> {
        let target = self.time_s + dt_s.max(0.0);
        let ran_out = self.main.run().ended_by == engine::EndedBy::Duration
            && self
                .ghost
                .as_ref()
                .is_none_or(|g| g.run().ended_by == engine::EndedBy::Duration);
        if self.open_ended && ran_out && target > self.maneuver.duration_s - 0.2 * FREE_RUN_HORIZON_S {
            let extended = (target + FREE_RUN_HORIZON_S).min(MAX_DURATION_S);
            if extended > self.maneuver.duration_s {
                self.maneuver.duration_s = extended;
                self.time_s = target;
                self.resume(target)?;
            }
        }
        self.time_s = target.min(self.end_time_s());
        Ok(())
    }

    /// Puts the playhead at `t_s` (clamped to what has been simulated).
    pub fn seek(&mut self, t_s: f64) {
        self.time_s = t_s.clamp(0.0, self.end_time_s());
    }

    /// The user's command at the playhead: `step`'s commands from now on. The program keeps the steps fired by now
    /// (their `stop` removed: the maneuver goes on under the user's command) and the run becomes open-ended.
    pub fn command(&mut self, step: Step) -> Result<(), RunError> {
        let now = self.time_s;
        let fired = self
            .main
            .run()
            .events
            .iter()
            .filter(|e| e.time_s <= now + 1e-9)
            .map(|e| e.step + 1)
            .max()
            .unwrap_or(0);
        let mut steps = std::mem::take(&mut self.maneuver.steps);
        steps.truncate(fired);
        steps.iter_mut().for_each(|s| s.stop = false);
        let new = Step {
            label: Some(USER_STEP_LABEL.into()),
            when: Trigger::TimeS(now),
            ..step
        };
        match steps.last_mut() {
            Some(last) if mergeable(last, &new, now) => {
                let when = last.when;
                *last = Step { when, ..new };
            }
            _ => steps.push(new),
        }
        self.maneuver.steps = steps;
        if !self.open_ended {
            self.maneuver.name = format!("{}, then free run", self.maneuver.name);
            self.open_ended = true;
        }
        self.maneuver.duration_s = (now + FREE_RUN_HORIZON_S).min(MAX_DURATION_S);
        self.resume(now)
    }

    /// Replaces the vehicle (a new fin geometry, another preset): the program so far runs again on it, as if the
    /// vehicle had always been so.
    pub fn set_vehicle(&mut self, vehicle: Vehicle) -> Result<(), SessionError> {
        let main = LabRun::new(vehicle, self.maneuver.clone())?;
        let previous = std::mem::replace(&mut self.main, main);
        match self.run_ghost() {
            Ok(ghost) => self.ghost = ghost,
            Err(e) => {
                self.main = previous;
                return Err(e);
            }
        }
        self.time_s = self.time_s.min(self.end_time_s());
        self.stability = StabilityPair::of(self.main.vehicle());
        self.tank = TankPair::of(self.main.vehicle());
        Ok(())
    }

    /// Turns the ghost on (or changes it) or off.
    pub fn set_ghost(&mut self, ghost: Option<GhostSpec>) -> Result<(), SessionError> {
        self.ghost_spec = ghost;
        self.ghost = self.run_ghost()?;
        self.time_s = self.time_s.min(self.end_time_s());
        Ok(())
    }

    /// The vehicle's state at the playhead.
    pub fn state(&self) -> State {
        self.main.sample_at(self.time_s).state
    }
}

/// Whether `new` may replace `last` instead of following it: both the user's, close in time, same fields set.
fn mergeable(last: &Step, new: &Step, now: f64) -> bool {
    let Trigger::TimeS(at) = last.when else { return false };
    // The same commands: the same kind of rudder and plane command (their values may differ), the same fin fields.
    let fields = |s: &Step| {
        (
            s.rudder.map(|c| c.field().0),
            s.plane.map(|c| c.field().0),
            s.dorsal_angle_deg.is_some(),
            s.dorsal.is_some(),
        )
    };
    last.label.as_deref() == Some(USER_STEP_LABEL)
        && now - at <= MERGE_WINDOW_S
        && fields(last) == fields(new)
        && last.dorsal.is_none()
}
