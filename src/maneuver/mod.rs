//! Maneuvering studies built on the model: the maneuver engine (programs, events, autopilots, actuators), the
//! standard maneuvers and their metrics, sweeps over fin and rudder, live stepping and prediction.

pub mod autopilot;
pub mod balance;
pub mod depth_change;
pub mod engine;
pub mod history;
pub mod metrics;
pub mod prediction;
pub mod program;
pub mod pullout;
#[cfg(not(target_arch = "wasm32"))]
pub mod sensitivity;
pub mod spiral;
pub mod stability;
#[cfg(not(target_arch = "wasm32"))]
pub mod sweep;
pub mod trajectory;
pub mod trim;
pub mod turn;
#[cfg(not(target_arch = "wasm32"))]
pub mod uncertainty;
pub mod zigzag;
