//! Kernels of the named passes, one per pass, each calling the lahar-physics formulas, and
//! the device's sort, reductions and per-step checks.

pub mod cells;
pub mod correction;
pub mod eos;
pub mod force;
pub mod integrate;
pub mod probes;
pub mod reduce;
pub mod shifting;
pub mod sort;
pub mod step;
pub mod surface;
pub mod viscosity;
pub mod wall;
