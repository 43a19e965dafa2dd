//! A constant-rudder turning circle from the straight-run steady state (thesis §4.2).

use crate::model::conventions::rad_from_deg;
use crate::model::forces::{Controls, ForceBreakdown};
use crate::model::integrate::{DormandPrince, IntegrationError, Stats, Tolerances};
use crate::model::motion::{Dof, Model, State};

use super::metrics::TurnMetrics;

/// What to simulate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnSpec {
    /// Rudder angle after the step at t = 0 (deg).
    pub rudder_deg: f64,
    /// 3-DOF (the thesis's default) or 6-DOF.
    pub dof: Dof,
    /// Simulated time (s); the thesis runs 65 s.
    pub duration_s: f64,
    /// Output sample interval (s).
    pub sample_interval_s: f64,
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
            tolerances: Tolerances::default(),
        }
    }
}

/// One output sample of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Simulation time (s).
    pub time_s: f64,
    /// The full state (3-DOF runs have the out-of-plane states at zero).
    pub state: State,
}

/// A finished turning-circle run.
#[derive(Debug, Clone)]
pub struct Turn {
    /// What was simulated.
    pub spec: TurnSpec,
    /// The controls held during the run.
    pub controls: Controls,
    /// Samples at the fixed output interval, from t = 0 to the end.
    pub samples: Vec<Sample>,
    /// Integrator work.
    pub stats: Stats,
    /// Steady and transient metrics.
    pub metrics: TurnMetrics,
}

impl Turn {
    /// The force breakdown at one sample.
    pub fn forces_at(&self, model: &Model, index: usize) -> ForceBreakdown {
        model.forces(&self.samples[index].state, &self.controls)
    }

    /// The final sample.
    pub fn last(&self) -> &Sample {
        self.samples.last().expect("a run has at least its initial sample")
    }
}

/// Runs a turning circle: the vehicle cruises straight at its steady speed, the rudder steps at t = 0.
pub fn run_turn(model: &Model, spec: &TurnSpec) -> Result<Turn, IntegrationError> {
    let controls = model.controls(rad_from_deg(spec.rudder_deg));
    let initial = State::straight(model.steady_speed_m_s());
    let integrator = DormandPrince {
        tolerances: spec.tolerances,
        state_limit: 1e7,
        ..Default::default()
    };
    let capacity = (spec.duration_s / spec.sample_interval_s).ceil() as usize + 2;
    let mut samples = Vec::with_capacity(capacity);
    let stats = match spec.dof {
        Dof::Three => integrate(
            &integrator,
            spec,
            initial.to_array3(),
            &mut samples,
            State::from_array3,
            |y| model.derivative_3dof(y, &controls),
        )?,
        Dof::Six => integrate(
            &integrator,
            spec,
            initial.to_array6(),
            &mut samples,
            State::from_array6,
            |y| model.derivative_6dof(y, &controls),
        )?,
    };
    check_physical(&samples)?;
    let metrics = TurnMetrics::from_samples(&samples);
    Ok(Turn {
        spec: *spec,
        controls,
        samples,
        stats,
        metrics,
    })
}

/// Integrates one state layout from t = 0 to the spec's duration, pushing a sample at every output time.
fn integrate<const N: usize>(
    integrator: &DormandPrince,
    spec: &TurnSpec,
    initial: [f64; N],
    samples: &mut Vec<Sample>,
    unpack: fn(&[f64; N]) -> State,
    derivative: impl Fn(&[f64; N]) -> [f64; N],
) -> Result<Stats, IntegrationError> {
    let push = |t: f64, y: &[f64; N]| {
        samples.push(Sample {
            time_s: t,
            state: unpack(y),
        })
    };
    let (_, stats) = integrator.integrate(
        |_, y| derivative(y),
        0.0,
        initial,
        spec.duration_s,
        spec.sample_interval_s,
        push,
    )?;
    Ok(stats)
}

/// Largest plausible speed of the vehicle (m/s); faster means the model left its domain.
const MAX_PLAUSIBLE_SPEED_M_S: f64 = 20.0;

/// Declares a run diverged when the vehicle goes implausibly fast or backwards.
fn check_physical(samples: &[Sample]) -> Result<(), IntegrationError> {
    for pair in samples.windows(2) {
        let s = &pair[1].state;
        if s.speed_m_s() > MAX_PLAUSIBLE_SPEED_M_S || s.velocity_m_s.x < 0.0 {
            let reason = if s.velocity_m_s.x < 0.0 {
                "surge reversed"
            } else {
                "speed above 20 m/s"
            };
            return Err(IntegrationError::Diverged {
                time_s: pair[0].time_s,
                state: pair[0].state.to_array6().to_vec(),
                reason: reason.to_string(),
            });
        }
    }
    Ok(())
}
