//! dorsal's vehicle as an FMI 3.0 co-simulation FMU (Functional Mock-up Unit), for a controller designed in another
//! tool (FMPy, OpenModelica, Simulink, the Open Simulation Platform): the shared library's C interface ([`abi`]),
//! the instance it drives ([`instance`]: dorsal's own engine and integrator, stepping exactly to every communication
//! point), the variables ([`variables`]) and the model description written from them ([`description`]).
//! `dorsal fmu --out FILE` packs the library, the description and the vehicle into the `.fmu` (`docs/fmu.md`).
//!
//! Written against the standard's C header rather than with `fmi-export` (rust-fmi): that crate's derive fixes the
//! variables when the library is compiled, while an FMU of dorsal's carries the variables of the vehicle it was
//! exported with (its force families, its degrees of freedom), read at instantiation from its resources.

pub mod abi;
pub mod description;
pub mod instance;
pub mod variables;
