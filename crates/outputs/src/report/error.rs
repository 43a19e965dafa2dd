//! Why the report could not be made, and why each of its studies could not be run.

use crate::output::OutputError;
use dorsal_core::analysis::trim::TrimError;
use dorsal_core::engine::RunError;
use dorsal_core::maneuvers::StandardError;
use dorsal_core::model::motion::ModelError;
use dorsal_core::model::vehicle::VehicleError;
use dorsal_core::studies::sensitivity::StudyError;
use dorsal_core::studies::sweep::SweepError;

/// Why the report could not be made: a study that failed (naming what), a file that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// The staging directory or a file of it.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A preset could not be loaded or changed.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    /// A vehicle has no model.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A sweep of the studies failed.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// A standard maneuver failed.
    #[error(transparent)]
    Maneuvers(#[from] ManeuverStudyError),
    /// The currents-and-guidance studies failed.
    #[error(transparent)]
    Ocean(#[from] OceanStudyError),
    /// The sensitivity or uncertainty study failed.
    #[error(transparent)]
    Study(#[from] StudyError),
    /// No straight-run trim.
    #[error(transparent)]
    Trim(#[from] TrimError),
    /// A run failed.
    #[error(transparent)]
    Run(#[from] RunError),
    /// The text could not be formatted.
    #[error(transparent)]
    Format(#[from] std::fmt::Error),
    /// A figure could not be drawn or written, or the text could not be written (naming the file).
    /// A towing-tank test failed.
    #[error(transparent)]
    Tank(#[from] dorsal_core::tank::TankError),
    #[error("{0}")]
    Write(String),
}

impl<E: std::error::Error + Send + Sync> From<plotters::drawing::DrawingAreaErrorKind<E>> for ReportError {
    fn from(e: plotters::drawing::DrawingAreaErrorKind<E>) -> Self {
        ReportError::Write(e.to_string())
    }
}

/// A report step's result.
pub type Result<T, E = ReportError> = std::result::Result<T, E>;

/// Why the maneuver studies could not be run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ManeuverStudyError {
    /// A preset could not be loaded or changed.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    /// A maneuver failed.
    #[error(transparent)]
    Maneuver(#[from] StandardError),
}

/// Why the studies could not be run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OceanStudyError {
    /// A preset could not be loaded or changed.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    /// A standard maneuver failed.
    #[error(transparent)]
    Maneuver(#[from] StandardError),
    /// A mission run failed.
    #[error(transparent)]
    Run(#[from] RunError),
}
