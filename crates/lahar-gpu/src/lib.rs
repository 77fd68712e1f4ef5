//! GPU backend of Lahar (in progress): device discovery, and kernels that launch the
//! lahar-physics formulas unchanged.

pub mod device;
pub mod kernels;
pub mod materials;
