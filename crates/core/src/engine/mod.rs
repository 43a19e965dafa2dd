//! The maneuver engine: one general run of a [`Maneuver`] (command program + events + autopilots + actuators) on
//! the model, giving one [`RunResult`] that metrics, CSV, recordings, the report and the viewer all read.
//!
//! * The integrator (adaptive Dormand–Prince, `model::integrate`) runs in segments between
//!   discontinuities: a program step, a time trigger, the end of a fin deployment. Each segment restarts the
//!   integrator (no first-same-as-last reuse across a discontinuity).
//! * State triggers (heading change, pitch, depth, yaw or pitch rate crossing a value, yaw rate steady) and the
//!   ends of the run (broaching: the hull's top above z = 0; the seabed) are located on the dense output by root
//!   finding to ~1e-12 s.
//! * The integrated state is the vehicle's (6 states in 3-DOF, 12 in 6-DOF) followed by [`EXTRA_STATES`]: the three
//!   servo angles of rate-limited surfaces and the four autopilot integrators. Only the components in use steer
//!   the step size, so a plain constant-rudder turn takes exactly the steps it took before the engine existed.

pub(crate) mod autopilot;
pub mod current;
mod dynamics;
pub(crate) mod error;
pub mod guidance;
pub mod history;
pub mod limits;
pub mod program;
mod result;
pub(crate) mod sample;
mod state;
pub(crate) mod trajectory;
pub mod waves;

use crate::model::motion::FinnedModel;
use crate::model::vehicle::Vehicle;

use program::Maneuver;

pub use autopilot::Gains;
pub use dynamics::EXTRA_STATES;
pub use error::RunError;
pub use result::{track_of, EndedBy, FiredEvent, LegSpan, RunResult, TrackPoint};
pub use sample::{RunSample, Setpoints, SAMPLE_BYTES};
pub(crate) use state::RunState;
pub use trajectory::Trajectory;

/// Runs a maneuver on a vehicle, whole. `models` must describe `vehicle` (both fin states where the maneuver moves the
/// fin); the front door ([`crate::simulator::Simulator`]) guarantees it.
pub(crate) fn run(vehicle: &Vehicle, models: &FinnedModel, maneuver: &Maneuver) -> Result<RunResult, RunError> {
    let mut state = RunState::start(vehicle, models, maneuver)?;
    state.advance(vehicle, models, maneuver, f64::INFINITY)?;
    Ok(state.into_result(vehicle, models, maneuver))
}
