//! A constant-rudder turning circle from the straight-run steady state (thesis §4.2): one maneuver of the engine
//! (the rudder steps at t = 0 and is held), with the turn's metrics from the dense output.

use crate::model::forces::{Controls, ForceBreakdown};
use crate::model::integrate::Tolerances;
use crate::model::motion::{Dof, FinnedModel, Model};

use crate::engine::program::{Maneuver, Step, Trigger, VehicleChoice};
use crate::engine::{self, RunError, RunResult, RunSample};
use crate::maneuvers::turn_metrics::TurnMetrics;

/// What to simulate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnSpec {
    /// Rudder angle after the step at t = 0 (deg).
    pub rudder_deg: f64,
    /// 3-DOF (the thesis's default) or 6-DOF (at depth, the depth autopilot on unless `open_loop`).
    pub dof: Dof,
    /// Simulated time (s); the thesis runs 65 s.
    pub duration_s: f64,
    /// Output sample interval (s).
    pub sample_interval_s: f64,
    /// 6-DOF without the depth autopilot (stern planes at 0).
    pub open_loop: bool,
    /// 6-DOF start depth (m); None: the vehicle file's.
    pub depth_m: Option<f64>,
    /// Integrator tolerances (the thesis's ode45: 1e-6).
    pub tolerances: Tolerances,
}

impl Default for TurnSpec {
    fn default() -> Self {
        Self {
            rudder_deg: 10.0,
            dof: Dof::Three,
            duration_s: 65.0,
            sample_interval_s: 0.02,
            open_loop: false,
            depth_m: None,
            tolerances: Tolerances::default(),
        }
    }
}

impl TurnSpec {
    /// The turn as a maneuver: rudder to δ at t = 0, held for the duration.
    pub fn maneuver(&self, vehicle: VehicleChoice) -> Maneuver {
        let step = Step {
            label: Some("rudder step".into()),
            when: Trigger::TimeS(0.0),
            rudder_deg: Some(self.rudder_deg),
            ..Default::default()
        };
        let name = format!("turn, rudder {:+}°", self.rudder_deg);
        let mut m = Maneuver::new(
            name,
            vehicle,
            self.dof,
            self.duration_s,
            1.0 / self.sample_interval_s,
            vec![step],
        );
        m.tolerance = self.tolerances.relative;
        m.initial.depth_m = self.depth_m;
        if self.open_loop {
            m.autopilot.depth_hold = Some(false);
        }
        m
    }
}

/// A finished turning-circle run.
#[derive(Debug, Clone)]
pub struct Turn {
    /// What was simulated.
    pub spec: TurnSpec,
    /// The engine's result.
    pub run: RunResult,
    /// Steady and transient metrics.
    pub metrics: TurnMetrics,
}

impl Turn {
    /// The samples.
    pub fn samples(&self) -> &[RunSample] {
        &self.run.samples
    }

    /// The controls held during the turn (after the step).
    pub fn controls(&self) -> Controls {
        self.run.last().actual
    }

    /// The force breakdown at one sample.
    pub fn forces_at(&self, model: &Model, index: usize) -> ForceBreakdown {
        let s = &self.run.samples[index];
        model.forces(&s.state, &s.actual)
    }

    /// The final sample.
    pub fn last(&self) -> &RunSample {
        self.run.last()
    }
}

/// Runs a turning circle: the vehicle cruises straight at its steady speed, the rudder steps at t = 0.
pub fn run_turn(model: &Model, spec: &TurnSpec) -> Result<Turn, RunError> {
    let maneuver = spec.maneuver(VehicleChoice::default());
    let models = FinnedModel::fixed(model.clone());
    let run = engine::run(&model.vehicle, &models, &maneuver)?;
    let metrics = TurnMetrics::from_run(&run);
    Ok(Turn {
        spec: *spec,
        run,
        metrics,
    })
}
