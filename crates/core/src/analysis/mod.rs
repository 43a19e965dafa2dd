//! Linear and steady analysis of the model: trim and straight-line stability (its report, the JSON of `dorsal
//! stability`). Depends on the model alone.

pub mod stability;
pub mod stability_report;
pub mod trim;
