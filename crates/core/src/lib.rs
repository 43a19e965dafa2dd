//! dorsal's simulation core: the REMUS 100 AUV of Trakht (MIT, 2019) and Prestero (MIT, 2001), with a retractable,
//! rotatable dorsal fin, from its geometry to its maneuvers. No GPU, UI, recording or file-output dependency.
//!
//! The front door is [`Simulator`]: a validated vehicle whose hydrodynamic model is derived from its geometry once.
//! It runs a [`Maneuver`] (a maneuver file, a program built in code, or a standard maneuver of the
//! [`maneuvers`] catalogue) into a [`Run`], which answers the state and the forces at any time, its table and its
//! metrics. Most programs use it through the `dorsal` crate's facade (`dorsal::prelude`); the 10°/10° zig-zag:
//!
//! ```
//! use dorsal_core::prelude::*;
//!
//! let simulator = Simulator::preset("remus100-trakht2019")?;
//! let zigzag = ZigzagSpec::default();
//! let run = simulator.run(&zigzag.maneuver(VehicleChoice::default()))?;
//! assert_eq!(run.metrics(&zigzag).overshoot_deg.len(), 4);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Layers, data flowing one way (`docs/architecture.md`, held by `tests/module_graph.rs`): [`format`](mod@format) and
//! [`toml_strict`] (the base) → [`model`] (pure physics: geometry → coefficients → forces → motion) → [`analysis`]
//! (trim, linear stability) and [`engine`] (a maneuver's program run on the model) → [`simulator`] (the front
//! door) and [`tank`] (captive tests) → [`maneuvers`] (the standard maneuvers, their keywords and metrics) and
//! [`ident`] (identification from trials) → `studies` (sweeps, sensitivity,
//! uncertainty; native only: threads). The model is deterministic and in SI units; degrees appear only at the
//! edges.

pub mod analysis;
pub mod engine;
pub mod format;
pub mod ident;
pub mod maneuvers;
pub mod memory;
pub mod model;
pub mod simulator;
pub mod studies;
pub mod tank;
pub mod toml_strict;
pub mod waves;

pub use engine::current::Current;
pub use engine::program::{Maneuver, Step, Trigger, VehicleChoice};
pub use engine::{EndedBy, RunError, RunSample};
pub use maneuvers::{Standard, StandardManeuver};
pub use model::motion::{Dof, State};
pub use model::vehicle::{Vehicle, VehicleError};
pub use simulator::{ControlledRun, ResumableRun, Run, Simulator};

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
        FinGiven, LabelledRun, Parameter, ParameterError, ParameterKind, Presence, Standard, StandardError,
        StandardManeuver, StandardOutcome,
    };
    pub use crate::model::forces::{Family, ForceBreakdown};
    pub use crate::model::motion::{Dof, State};
    pub use crate::model::table::CoefficientValues;
    pub use crate::model::vehicle::{Vehicle, VehicleError};
    pub use crate::simulator::{ControlledRun, ResumableRun, Run, Simulator};
    pub use crate::studies::{sensitivity::SensitivityReport, uncertainty::UncertaintyReport};
}
