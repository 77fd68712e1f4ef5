//! Lahar's solver library: the model (particles, materials, physics terms), the simulation
//! (time stepping, dt control), backends that run the named passes, case files and output.

// Component loops `for k in 0..D` over several fixed-size vectors read as the formulas do.
#![allow(clippy::needless_range_loop)]

pub mod accounting;
pub mod backend;
pub mod case;
pub mod diagnostics;
pub mod fields;
pub mod geometry;
pub mod heat;
pub mod materials;
pub mod model;
pub mod neighbours;
pub mod output;
pub mod particles;
pub mod passes;
pub mod probes;
pub mod regression;
pub mod run;
pub mod simulation;
pub mod space;
pub mod stepper;
pub mod vector;
