//! The standard maneuvers (reference `maneuvering-tests.md`): each builds its engine program from typed
//! parameters and computes its metrics from the run.

pub mod catalogue;
pub mod comparison;
pub mod depth_change;
pub mod error;
pub mod keywords;
pub mod mission;
pub mod parameter;
pub mod pullout;
pub mod run_summary;
pub mod scenario;
pub mod spiral;
pub mod standard;
pub(crate) mod summary;
pub mod survey;
pub mod turn;
pub mod turn_metrics;
pub mod zigzag;

pub use catalogue::{Standard, StandardOutcome};
pub use error::{ParameterError, StandardError};
pub use parameter::{Parameter, ParameterKind, Presence};
pub use standard::{FinGiven, LabControls, LabelledRun, Scalar, ScalarValue, StandardManeuver, Studied, Swept};
