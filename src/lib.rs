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
//! Layers, data flowing one way (`docs/architecture.md`, held by `tests/module_graph.rs`): [`model`] (pure physics:
//! geometry → coefficients → forces → motion) → [`analysis`] (trim, linear stability) and [`engine`] (a maneuver's
//! program run on the model) → [`simulator`] (the front door) → [`maneuvers`] (the standard maneuvers, their
//! keywords and metrics) → `studies` (sweeps, sensitivity, uncertainty) → `record` / `report` / `cli` / the viewer /
//! the Python binding. The model is deterministic and in SI units; degrees appear only at the edges.
//!
//! The web build (`wasm32`, feature `web`) has the model, the engine, the maneuvers, the lab and the viewer; what
//! needs a file system, threads or processes (the command line, the recording layer, the report, the studies,
//! atomic output files) is native only, declared here and nowhere else.

pub mod analysis;
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
pub mod engine;
pub mod format;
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

pub use engine::current::Current;
pub use engine::program::{Maneuver, Step, Trigger, VehicleChoice};
pub use engine::{EndedBy, RunError, RunSample};
pub use maneuvers::{Standard, StandardManeuver};
pub use model::motion::{Dof, State};
pub use model::vehicle::{Vehicle, VehicleError};
pub use simulator::{ControlledRun, Run, Simulator};

/// What most programs need to build and run anything the command line can: the front door, the maneuver types, the
/// standard maneuvers with their keywords and metrics, the results and the errors.
pub mod prelude {
    pub use crate::analysis::stability::Stability;
    pub use crate::analysis::stability_report::StabilityReport;
    pub use crate::engine::current::Current;
    pub use crate::engine::history::RunTable;
    pub use crate::engine::program::{FinCommand, Maneuver, PlaneCommand, RudderCommand, Step, Trigger, VehicleChoice};
    pub use crate::engine::{EndedBy, FiredEvent, RunError, RunResult, RunSample};
    pub use crate::maneuvers::comparison::Comparison;
    pub use crate::maneuvers::depth_change::{DepthChangeMetrics, DepthChangeSpec};
    pub use crate::maneuvers::keywords::{KeywordError, KeywordValue, Keywords, RunOptions};
    pub use crate::maneuvers::mission::MissionReport;
    pub use crate::maneuvers::pullout::{PulloutReport, PulloutSpec};
    pub use crate::maneuvers::run_summary::{ProgramRun, RunSummary};
    pub use crate::maneuvers::spiral::{SpiralReport, SpiralSpec};
    pub use crate::maneuvers::survey::{SurveyReport, SurveySpec};
    pub use crate::maneuvers::turn::{TurnReport, TurnSpec};
    pub use crate::maneuvers::turn_metrics::TurnMetrics;
    pub use crate::maneuvers::zigzag::{Plane, ZigzagReport, ZigzagSpec};
    pub use crate::maneuvers::{
        LabelledRun, ParameterError, Standard, StandardError, StandardManeuver, StandardOutcome,
    };
    pub use crate::model::forces::{Family, ForceBreakdown};
    pub use crate::model::motion::{Dof, State};
    pub use crate::model::table::CoefficientValues;
    pub use crate::model::vehicle::{Vehicle, VehicleError};
    pub use crate::simulator::{ControlledRun, Run, Simulator};
    #[cfg(not(target_arch = "wasm32"))]
    pub use crate::studies::{sensitivity::SensitivityReport, uncertainty::UncertaintyReport};
}
