//! Why a standard maneuver cannot be run: a parameter out of range (named by its field), or the run itself.

use crate::engine::RunError;
use crate::model::vehicle::VehicleError;

/// A parameter of a standard maneuver that is out of range, named as its field is (`rudder_deg`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{field}` {value}: {reason}")]
pub struct ParameterError {
    /// The parameter's field name.
    pub field: &'static str,
    /// The value given, as written.
    pub value: String,
    /// What is wrong and what is allowed.
    pub reason: String,
}

impl ParameterError {
    /// A parameter error for `field` = `value`.
    pub fn new(field: &'static str, value: impl std::fmt::Display, reason: impl Into<String>) -> Self {
        Self {
            field,
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}

/// Why a standard maneuver could not be run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StandardError {
    /// A parameter is out of range.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// The engine refused or could not finish a run.
    #[error(transparent)]
    Run(#[from] RunError),
    /// The vehicle with the fin as the parameters set it is out of range.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
}
