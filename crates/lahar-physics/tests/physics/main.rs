//! The physics formulas' integration tests, one binary.

mod formulas;
mod interaction;
mod surface;
