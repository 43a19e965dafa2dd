//! dorsal: the REMUS 100 AUV of Trakht (MIT, 2019) and Prestero (MIT, 2001), with a retractable, rotatable dorsal
//! fin, from its geometry to its maneuvers.
//!
//! The front door is [`Simulator`]: a validated vehicle whose hydrodynamic model is derived from its geometry once.
//! It runs a [`Maneuver`] (a maneuver file, a program built in code, or a standard maneuver of the
//! [`maneuvers`] catalogue) into a [`Run`], which answers the state and the forces at any time, its CSV table and
//! its metrics. The 10°/10° zig-zag of the default vehicle and its overshoots:
//!
//! ```
//! use dorsal::prelude::*;
//!
//! let simulator = Simulator::preset("remus100-trakht2019")?;
//! let zigzag = ZigzagSpec::default(); // rudder ±10°, switching at ±10° of heading change
//! let run = simulator.run(&zigzag.maneuver(VehicleChoice::default()))?;
//! let metrics = run.metrics(&zigzag);
//! println!("overshoots: {:?} deg", metrics.overshoot_deg);
//! assert_eq!(metrics.overshoot_deg.len(), 4);
//! assert!(metrics.overshoot_deg.iter().all(|o| *o > 0.0 && *o < 10.0));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! This crate is the `dorsal` command line ([`cli`]) and the library's facade: the modules of the workspace's
//! crates under one name, layers whose data flows one way (`docs/architecture.md`; Cargo holds the crates' order,
//! `tests/module_graph.rs` the modules'):
//!
//! - `dorsal-core` (crates/core): [`format`](mod@format), [`toml_strict`] → [`model`] (pure physics: geometry → coefficients →
//!   forces → motion) → [`analysis`] (trim, linear stability) and [`engine`] (a maneuver's program run on the model)
//!   → [`simulator`] (the front door) → [`maneuvers`] (the standard maneuvers, their keywords and metrics) →
//!   `studies` (sweeps, sensitivity, uncertainty);
//! - `dorsal-outputs` (crates/outputs): `record` (rerun), `report`, `output`, `input`, `interrupt`, [`style`],
//!   [`mesh`];
//! - `dorsal-lab` (crates/lab): [`lab`], the lab's logic without a window;
//! - `dorsal-viewer` (crates/viewer, feature `viewer`): `render`, `ui`, `viewer`;
//! - this crate: [`cli`]; beside it, the Python binding (python/) on the core and the outputs.
//!
//! The model is deterministic and in SI units; degrees appear only at the edges. The web build (`wasm32`, feature
//! `web`) has the core (but the studies), the lab and the viewer; what needs a file system, threads or processes
//! (the command line, the recording layer, the report, the studies, atomic output files) is native only.

#[cfg(not(target_arch = "wasm32"))]
pub mod cli;

#[cfg(not(target_arch = "wasm32"))]
pub use dorsal_core::studies;
pub use dorsal_core::{
    analysis, engine, format, ident, maneuvers, memory, model, prelude, simulator, tank, toml_strict, waves,
};
pub use dorsal_core::{
    ControlledRun, Current, Dof, EndedBy, Maneuver, Run, RunError, RunSample, Simulator, Standard, StandardManeuver,
    State, Step, Trigger, Vehicle, VehicleChoice, VehicleError,
};
pub use dorsal_lab::lab;
#[cfg(not(target_arch = "wasm32"))]
pub use dorsal_outputs::{input, interrupt, mcap, output, record, report};
pub use dorsal_outputs::{mesh, style};
#[cfg(feature = "viewer")]
pub use dorsal_viewer::{render, ui, viewer};
