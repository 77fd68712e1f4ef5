//! The neighbour interactions, each written once: the body of every gather over neighbours
//! (force, Adami wall extrapolation, kernel-gradient correction, velocity gradient, probe
//! sampling) as a `#[cube]` pair
//! function over plain values, which the CPU walker (over neighbour lists, in f64) and the GPU
//! walker (over the 3^D cells, in f32) call unchanged. A walker hands each candidate neighbour
//! `b` with `r = x_a - x_b` and `r2 = |r|^2`; the body applies its own cut-off, so a candidate
//! beyond the kernel's support changes nothing.
//!
//! The rules of what neighbour `b` is to particle `a` live here too ([`relation`],
//! [`lends_mirror_velocity`]).

pub mod correction;
pub mod force;
pub mod gradient;
pub mod heat;
pub mod sample;
pub mod shifting;
pub mod surface;
pub mod wall;

use crate::codes::WALL;
use cubecl::prelude::*;

/// `b` is a fluid particle of `a`'s fluid.
pub const SAME_FLUID: u32 = 0;
/// `b` is a fluid particle of another fluid.
pub const OTHER_FLUID: u32 = 1;
/// `b` is a wall particle.
pub const WALL_NEIGHBOUR: u32 = 2;

/// What neighbour `b` (of kind `kind_b`, fluid `fluid_b`) is to a fluid particle of fluid
/// `fluid_a`.
#[cube]
#[inline(always)]
pub fn relation(fluid_a: u32, kind_b: u32, fluid_b: u32) -> u32 {
    let mut rel = OTHER_FLUID.runtime();
    if kind_b == WALL {
        rel = WALL_NEIGHBOUR;
    } else if fluid_b == fluid_a {
        rel = SAME_FLUID;
    }
    rel
}

/// Whether neighbour `b` at squared distance `r2` takes part in a kernel-gradient sum:
/// inside the support, not `a` itself. A NaN distance takes part, so that it reaches `a`'s
/// state and the instability check names `a`, instead of being dropped in silence.
#[cube]
#[inline(always)]
#[allow(clippy::neg_cmp_op_on_partial_ord)]
pub fn in_support<F: Float>(r2: F, support2: F) -> bool {
    !(r2 >= support2) && r2 != F::new(0.0)
}

/// Whether a particle of this kind shows its neighbours' viscous terms the no-slip mirror
/// velocity `2 v_w - <v_f>` of the wall pass instead of its own.
#[cube]
#[inline(always)]
pub fn lends_mirror_velocity(kind: u32) -> bool {
    kind == WALL
}
