//! Kernels of the named passes, one per pass, each calling the lahar-physics formulas.

pub mod cells;
pub mod eos;
pub mod force;
pub mod integrate;
pub mod viscosity;
pub mod wall;
