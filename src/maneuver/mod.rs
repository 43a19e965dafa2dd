//! Maneuvering studies built on the model: turning circles, their metrics, and sweeps over fin and rudder.

pub mod balance;
pub mod live;
pub mod metrics;
pub mod prediction;
pub mod sweep;
pub mod turn;
