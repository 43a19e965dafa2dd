//! The pure simulation core: the REMUS 100 from its geometry to its equations of motion.
//!
//! Nothing here does I/O, reads a clock or knows that a window, a file or a recording exists.

pub(crate) mod added_mass;
pub(crate) mod coefficients;
pub(crate) mod consistency;
pub mod conventions;
pub(crate) mod fin;
pub(crate) mod fin_list;
pub mod forces;
pub mod hull;
pub mod inputs;
pub(crate) mod integrate;
pub mod motion;
pub mod published;
pub(crate) mod quadrature;
pub mod table;
pub mod validation;
pub mod vehicle;

pub use added_mass::AddedMass;
pub use coefficients::{
    Coefficients, ConvectiveAddedMass, CrossflowStrip, DragReductions, FinSurface, ParallelMidbody,
};
pub use fin::{LiftingSurface, Planform, TailFin};
pub use integrate::{IntegrationError, Stats, Tolerances};
