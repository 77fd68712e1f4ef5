//! The GPU backend's integration tests, one binary (one link of the solver and its kernels for
//! all of them): on lavapipe where they run kernels, through NVRTC where they compile them.

#[cfg(feature = "wgpu")]
mod common;

mod backend;
mod heat;
mod nvrtc;
mod parity;
mod passive_scalar;
mod validations;
