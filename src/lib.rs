//! dorsal: the REMUS 100 AUV of Trakht (MIT, 2019) and Prestero (MIT, 2001), with a retractable, rotatable dorsal
//! fin, from its geometry to its maneuvers.
//!
//! Layers, data flowing one way: [`model`] (pure physics) → [`maneuver`] (studies) → `record` / `report` / viewer.
//! The model is deterministic and in SI units; degrees appear only at the edges.

pub mod cli;
pub mod interrupt;
pub mod lab;
pub mod maneuver;
pub mod mesh;
pub mod model;
pub mod output;
pub mod record;
#[cfg(feature = "viewer")]
pub mod render;
pub mod report;
pub mod style;
#[cfg(feature = "viewer")]
pub mod ui;
#[cfg(feature = "viewer")]
pub mod viewer;
