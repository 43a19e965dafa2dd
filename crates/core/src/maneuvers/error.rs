//! Why a standard maneuver cannot be run: a parameter out of range (named by its field), or the run itself.

use crate::engine::RunError;
use crate::model::vehicle::{exact_number, VehicleError};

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
    /// A parameter error for `field` = `value` (a number written by the one formatter, [`exact_number`]).
    pub fn new(field: &'static str, value: impl Shown, reason: impl Into<String>) -> Self {
        Self {
            field,
            value: value.shown(),
            reason: reason.into(),
        }
    }
}

/// A value as a message writes it: a number in significant digits where that is the same number, else every digit
/// it has ([`exact_number`]: `1e-300`, not 300 zeros; 7200.0001 stays 7200.0001), text as it is.
pub trait Shown {
    /// The value's text.
    fn shown(&self) -> String;
}

impl Shown for f64 {
    fn shown(&self) -> String {
        exact_number(*self)
    }
}

impl Shown for &str {
    fn shown(&self) -> String {
        (*self).to_string()
    }
}

impl Shown for String {
    fn shown(&self) -> String {
        self.clone()
    }
}

impl Shown for &String {
    fn shown(&self) -> String {
        (*self).clone()
    }
}

macro_rules! shown_whole {
    ($($t:ty),*) => {$(
        impl Shown for $t {
            fn shown(&self) -> String {
                self.to_string()
            }
        }
    )*};
}
shown_whole!(i32, i64, u8, u32, u64, usize);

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
