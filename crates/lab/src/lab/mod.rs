//! The maneuvering lab behind the viewer, as pure logic (no window, no GPU; tested headless): the maneuver picker,
//! the session that runs the picked maneuver and the user's commands through the engine for the vehicle and a
//! ghost, the live metrics, the prediction of the steady turn, the free-body diagram's geometry, the side view's fin editor, and the towing tank's
//! tests of the session's vehicle with the identification of its run (the shipped scenarios are
//! [`dorsal_core::maneuvers::scenario`]).

pub mod choice;
pub mod design;
pub mod fin_editor;
pub mod free_body;
pub mod metrics;
pub mod prediction;
pub mod session;
pub mod tank;
