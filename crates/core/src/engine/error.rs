//! Why a maneuver cannot be run: the one error type of the program's validation and of the engine's checks,
//! naming the maneuver field (as a file writes it) and what is allowed. Its own module, so that the program and the
//! autopilot (whose gains it checks) both use it without importing each other.

use crate::model::integrate::IntegrationError;
use crate::model::motion::ModelError;

/// A maneuver that cannot be run, naming the field and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("maneuver field `{field}`: {reason}")]
pub struct ProgramError {
    /// Dotted path of the field, e.g. `step[2].when.time_s`.
    pub field: String,
    /// What is wrong and what is allowed.
    pub reason: String,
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
