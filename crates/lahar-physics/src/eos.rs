//! Cole (Tait) equation of state, per fluid (PHYSICS.md §2).

use crate::math::Real;
use cubecl::prelude::*;

/// The constants of one fluid's equation of state.
#[derive(CubeType, Clone, Copy, Debug, PartialEq)]
pub struct Eos<F: Float> {
    pub rho0: F,
    /// `B`.
    pub stiffness: F,
    pub gamma: F,
}

/// `P = B [(rho/rho0)^gamma - 1]`.
#[cube]
pub fn cole_pressure<F: Real>(rho: F, rho0: F, b: F, gamma: F) -> F {
    b * (F::powf_of(rho / rho0, gamma) - F::new(1.0))
}

/// Inverse of [`cole_pressure`]: `rho = rho0 (P/B + 1)^(1/gamma)`. Pressures below `-B`
/// (no density reproduces them) give zero density; callers treat that as a failure.
#[cube]
pub fn cole_density<F: Real>(p: F, rho0: F, b: F, gamma: F) -> F {
    let base = p / b + F::new(1.0);
    let mut rho = F::new(0.0);
    if base > F::new(0.0) {
        rho = rho0 * F::powf_of(base, F::new(1.0) / gamma);
    }
    rho
}

/// `c(rho) = c0 (rho/rho0)^((gamma - 1)/2)`.
#[cube]
pub fn sound_speed<F: Real>(rho: F, rho0: F, c0: F, gamma: F) -> F {
    c0 * F::powf_of(rho / rho0, (gamma - F::new(1.0)) * F::new(0.5))
}

/// `B = rho0 c0^2 / gamma`.
pub fn stiffness(rho0: f64, c0: f64, gamma: f64) -> f64 {
    rho0 * c0 * c0 / gamma
}
