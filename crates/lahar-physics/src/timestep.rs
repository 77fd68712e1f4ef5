//! Per-particle time-step limits (PHYSICS.md §5). Each returns a dt bound; the caller takes
//! the minimum over particles and remembers which particle set it.

use crate::math::Real;
use cubecl::prelude::*;

/// Force limit `C1 sqrt(h / |a|)`, from `|a|^2`; unbounded (`big`) for a particle at rest.
#[cube]
pub fn force_limit<F: Real>(c1: F, h: F, accel2: F, big: F) -> F {
    let mut dt = big;
    if accel2 > F::new(0.0) {
        dt = c1 * F::sqrt_of(h / F::sqrt_of(accel2));
    }
    dt
}

/// Sound (CFL) limit `C2 h / (c + |v|)`.
#[cube]
pub fn sound_limit<F: Real>(c2: F, h: F, c: F, speed2: F) -> F {
    c2 * h / (c + F::sqrt_of(speed2))
}

/// Viscous limit `C3 h^2 rho / mu`; unbounded for an inviscid particle.
#[cube]
pub fn viscous_limit<F: Float>(c3: F, h: F, rho: F, mu: F, big: F) -> F {
    let mut dt = big;
    if mu > F::new(0.0) {
        dt = c3 * h * h * rho / mu;
    }
    dt
}
