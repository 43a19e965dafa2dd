//! The steady turn a configuration settles into, with the dorsal fin and without it: what the viewer's prediction
//! panel shows on every slider change.

use dorsal_core::engine::RunError;
use dorsal_core::model::motion::Dof;
use dorsal_core::model::vehicle::{Vehicle, VehicleError};
use dorsal_core::simulator::Simulator;

use dorsal_core::maneuvers::turn::{run_turn, TurnSpec};
use dorsal_core::maneuvers::turn_metrics::TurnMetrics;

/// Steady-turn metrics with the fin as configured and with it retracted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prediction {
    /// With the dorsal fin as configured (equal to `without_fin` when it is retracted).
    pub with_fin: TurnMetrics,
    /// The bare vehicle.
    pub without_fin: TurnMetrics,
}

/// Why a prediction failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PredictionError {
    /// The configuration is invalid.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    /// The run diverged.
    #[error(transparent)]
    Diverged(#[from] RunError),
}

impl Prediction {
    /// Relative change with the fin, in %, of a metric (positive: larger with the fin); None where it is undefined,
    /// the value without the fin reading as zero at `resolution` ([`dorsal_core::format::change_pct`]).
    pub fn change_pct(&self, metric: impl Fn(&TurnMetrics) -> Option<f64>, resolution: f64) -> Option<f64> {
        dorsal_core::format::change_pct(metric(&self.with_fin)?, metric(&self.without_fin)?, resolution)
    }
}

/// Predicts the steady turn at `rudder_deg` (3-DOF or 6-DOF, 65 s from the straight run, sampled at 10 Hz, which
/// is enough for the steady metrics), with the vehicle's fin and without it.
pub fn predict(vehicle: &Vehicle, rudder_deg: f64, dof: Dof) -> Result<Prediction, PredictionError> {
    let spec = TurnSpec {
        rudder_deg,
        dof,
        sample_interval_s: 0.1,
        ..Default::default()
    };
    let simulator = Simulator::new(vehicle.clone())?;
    let with_fin = run_turn(&simulator, &spec)?.metrics;
    let without_fin = if vehicle.dorsal_fin.deployed {
        // The same models, the fin retracted at the start.
        run_turn(&simulator.with_fin_deployed(false)?, &spec)?.metrics
    } else {
        with_fin
    };
    Ok(Prediction { with_fin, without_fin })
}
