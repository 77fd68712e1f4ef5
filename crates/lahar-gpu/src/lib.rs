//! GPU backend of Lahar: device discovery, the backend that keeps particles on the device,
//! and the kernels, which launch the lahar-physics formulas unchanged.

pub mod backend;
pub mod bind;
pub mod device;
pub mod kernels;
pub mod materials;
pub mod parity;
pub mod select;
