//! Studies of many runs, on threads: sweeps over fin and rudder, sensitivity (elasticities) and Monte Carlo
//! uncertainty. Native only (rayon).

pub mod maneuver_sweep;
pub mod sensitivity;
pub mod sweep;
pub mod uncertainty;
