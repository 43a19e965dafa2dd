//! Linear and steady analysis of the model: trim, straight-line stability, the viewer's
//! prediction of a turn.

pub mod prediction;
pub mod stability;
pub mod stability_report;
pub mod trim;
