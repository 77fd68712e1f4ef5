//! SPH formulas written once: each is a `#[cube]` function, called from the CPU passes
//! (rayon loops) and, unchanged, from GPU kernels. Arguments are scalars so that a formula
//! reads the same on both sides; vector directions are applied by the caller.

pub mod codes;
pub mod eos;
pub mod interaction;
pub mod kernel;
pub mod math;
pub mod matrix;
pub mod pair;
pub mod rheology;
pub mod sealed;
pub mod timestep;
pub mod vector;
pub mod wall;

pub use math::Real;
