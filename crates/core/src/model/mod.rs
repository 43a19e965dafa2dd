//! The pure simulation core: the REMUS 100 from its geometry to its equations of motion.
//!
//! Nothing here does I/O, reads a clock or knows that a window, a file or a recording exists.

pub mod added_mass;
pub mod coefficients;
pub(crate) mod consistency;
pub mod conventions;
pub mod fin;
pub mod forces;
pub mod hull;
pub mod inputs;
pub mod integrate;
pub mod motion;
pub mod published;
pub(crate) mod quadrature;
pub mod table;
pub mod validation;
pub mod vehicle;
