//! Linear and steady analysis of the model: trim, straight-line stability, the force balance, the viewer's
//! prediction of a turn.

pub mod balance;
pub mod prediction;
pub mod stability;
pub mod trim;
