//! The simulation's integration tests, one binary: each module a theme (one link and one
//! instantiation of the generic solver for all of them, where a binary each cost the suite's
//! build minutes).

mod common;

mod bad_input;
mod conservation;
mod heat;
mod initial_conditions;
mod multifluid;
mod physics_cases;
mod regression;
mod restart_and_output;
mod rheology;
mod thermal_expansion;
