//! What a run leaves: its samples, the events fired, how it ended, and the queries every output asks of it
//! (the state and forces at a time, the ground track, the mission's legs).

use crate::model::forces::ForceBreakdown;
use crate::model::integrate::Stats;
use crate::model::motion::{FinnedModel, State};

use super::current::RunCurrent;
use super::guidance::{leg_errors, Guidance, LegErrors, Waypoint};
use super::program::Maneuver;
use super::sample::RunSample;
use super::trajectory::Trajectory;
use super::waves::RunWaves;
use nalgebra::Vector3;
use std::sync::Arc;

/// Where each point (x, y) of a track is on the mission's path: its leg, by the engine's switching rule
/// ([`super::guidance::leg_of_each`]), and the errors on that leg.
pub fn track_of(
    waypoints: &[Waypoint],
    guidance: &Guidance,
    points: impl Iterator<Item = (f64, f64)> + Clone,
) -> Vec<TrackPoint> {
    let legs = super::guidance::leg_of_each(waypoints, guidance, points.clone());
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

/// One leg of a mission as flown ([`RunResult::leg_spans`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegSpan {
    /// The leg (0-based: from waypoint `leg` to `leg + 1`).
    pub leg: usize,
    /// When it started (s).
    pub start_s: f64,
    /// When it ended: the next leg's start, or the run's end (s).
    pub end_s: f64,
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
    /// The waves it ran in (none: a calm sea).
    pub waves: Option<Arc<RunWaves>>,
}

impl RunResult {
    /// The water's velocity in NED at the vehicle at `sample` (m/s): zero in still water.
    pub fn current_at(&self, sample: &RunSample) -> Vector3<f64> {
        super::current::water_at(self.current.as_deref(), sample)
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
        let track = sample.track_ned_m_s(self.current_at(sample));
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

    /// The legs of its mission flown, in order, each with the times it started and ended, located on the dense
    /// output by the engine's switching rule (a leg ends when the along-track distance left falls to the acceptance
    /// radius; a leg accepted the instant it starts is flown for no time); `None` for a run without waypoints.
    pub fn leg_spans(&self) -> Option<Vec<LegSpan>> {
        let (waypoints, guidance) = self.maneuver.mission()?;
        let last = waypoints.len().saturating_sub(2);
        let end = self.end_time_s;
        let mut spans = Vec::new();
        let mut start = 0.0;
        for leg in 0..=last {
            let gap = |s: &State| {
                let (from, to) = (&waypoints[leg], &waypoints[leg + 1]);
                super::guidance::leg_errors(from, to, s.position_m.x, s.position_m.y).remaining_m
                    - guidance.acceptance_radius_m
            };
            let switch = if leg == last {
                None
            } else if gap(&self.trajectory.state_at(start)) <= 0.0 {
                Some(start)
            } else {
                self.trajectory.first_crossing(start, end, gap)
            };
            let end_s = switch.unwrap_or(end);
            spans.push(LegSpan {
                leg,
                start_s: start,
                end_s,
            });
            match switch {
                Some(t) => start = t,
                None => break,
            }
        }
        Some(spans)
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
        self.forces_of(models, &self.samples[index])
    }

    /// The force breakdown at `sample` of this run: the model's families, and in waves theirs (at the sample's
    /// time and place, the vehicle moving as the sample has it).
    pub fn forces_of(&self, models: &FinnedModel, sample: &RunSample) -> ForceBreakdown {
        let forces = models.forces(&sample.state, &sample.actual, sample.fin_fraction);
        match &self.waves {
            None => forces,
            Some(waves) => waves.with_loads(forces, models, sample, self.current_at(sample)),
        }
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
            waves: self.waves.clone(),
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
