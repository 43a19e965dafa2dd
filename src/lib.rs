//! dorsal: the REMUS 100 AUV of Trakht (MIT, 2019) and Prestero (MIT, 2001), with a retractable, rotatable dorsal
//! fin, from its geometry to its maneuvers.
//!
//! Layers, data flowing one way: [`model`] (pure physics) → [`maneuver`] (studies) → `record` / `report` / viewer.
//! The model is deterministic and in SI units; degrees appear only at the edges.

//!
//! The web build (`wasm32`, feature `web`) has the model, the studies, the lab and the viewer; what needs a file
//! system, threads or processes (the command line, the recording layer, the report, atomic output files) is
//! native only, declared here and in [`maneuver`] and nowhere else.

pub mod analysis;
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
pub mod engine;
#[cfg(not(target_arch = "wasm32"))]
pub mod input;
#[cfg(not(target_arch = "wasm32"))]
pub mod interrupt;
pub mod lab;
pub mod maneuvers;
pub mod mesh;
pub mod model;
#[cfg(not(target_arch = "wasm32"))]
pub mod output;
#[cfg(not(target_arch = "wasm32"))]
pub mod record;
#[cfg(feature = "viewer")]
pub mod render;
#[cfg(not(target_arch = "wasm32"))]
pub mod report;
pub mod simulator;
#[cfg(not(target_arch = "wasm32"))]
pub mod studies;
pub mod style;
pub mod toml_strict;
#[cfg(feature = "viewer")]
pub mod ui;
#[cfg(feature = "viewer")]
pub mod viewer;
