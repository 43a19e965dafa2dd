//! Studies of many runs, on threads (rayon; on the page, one thread): sweeps over fin and rudder, sensitivity
//! (elasticities), Monte Carlo uncertainty and the fin designer's optimiser.

pub mod design;
pub mod maneuver_sweep;
pub mod sea_keeping;
pub mod sensitivity;
pub mod sweep;
pub mod uncertainty;
