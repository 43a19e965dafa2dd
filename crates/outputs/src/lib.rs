//! What shows dorsal's results outside a window, on the simulation core (`dorsal-core`): the recordings
//! ([`record`], rerun; feature `record`), the ROS 2-typed MCAP logs ([`mcap`], feature `mcap`), what both take from
//! a run ([`track`]), the maneuvering report ([`report`], plotters; feature `report`), atomic
//! output files ([`output`]), the inputs a run read ([`input`]), interrupts ([`interrupt`]), and what the
//! recordings and the viewer both draw: the force families' colours ([`style`]) and the hull's mesh ([`mesh`]).
//! Files, signals, recordings and the report are native only.

#[cfg(not(target_arch = "wasm32"))]
pub mod input;
#[cfg(not(target_arch = "wasm32"))]
pub mod interrupt;
#[cfg(all(feature = "mcap", not(target_arch = "wasm32")))]
pub mod mcap;
pub mod mesh;
#[cfg(not(target_arch = "wasm32"))]
pub mod output;
#[cfg(all(feature = "record", not(target_arch = "wasm32")))]
pub mod record;
#[cfg(all(feature = "report", not(target_arch = "wasm32")))]
pub mod report;
pub mod style;
pub mod track;
