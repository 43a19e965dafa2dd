//! Studies of many runs, on threads: sweeps over fin and rudder, sensitivity (elasticities), Monte Carlo
//! uncertainty and the fin designer's optimiser. Native only (rayon).

pub mod design;
pub mod maneuver_sweep;
pub mod sensitivity;
pub mod sweep;
pub mod uncertainty;
