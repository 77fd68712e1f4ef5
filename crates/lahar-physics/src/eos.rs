//! Cole (Tait) equation of state, per fluid (PHYSICS.md §2), with the rest-density form of
//! thermal expansion.

use crate::math::Real;
use cubecl::prelude::*;

/// The constants of one fluid's equation of state.
#[derive(CubeType, Clone, Copy, Debug, PartialEq)]
pub struct Eos<F: Float> {
    pub rho0: F,
    /// `B`.
    pub stiffness: F,
    pub gamma: F,
    /// `alpha` (1/K) of the rest-density form of thermal expansion ([`rest_density`]), zero
    /// under any other form, and the `T_ref` it is measured from.
    pub expansion: F,
    pub reference_temperature: F,
}

/// The rest density of a particle at temperature `t`: `rho0 (1 - alpha (T - T_ref))`. With
/// `alpha` zero (no thermal expansion, or the Boussinesq form) it is `rho0` exactly, so that
/// callers apply it unconditionally.
///
/// The stiffness `B = rho0 c0^2 / gamma` stays the reference's: a particle's pressure is
/// `B [(rho / rho0(T))^gamma - 1]`, zero at its own rest density, with one B for every
/// temperature (as multi-fluid WCSPH keeps one B for every fluid), so that the pressure
/// field stays continuous where the rest density varies.
#[cube]
pub fn rest_density<F: Float>(rho0: F, alpha: F, t: F, t_ref: F) -> F {
    rho0 * (F::new(1.0) - alpha * (t - t_ref))
}

/// [`rest_density`] in `P` from a device's constants in `F` and its temperature and
/// reference in `P`: a kelvin temperature in f32 rounds by up to 1.5e-5 K, which an
/// expansion of 0.6 /K (the lava lamp) makes 1.8e-5 of a rest density.
#[cube]
pub fn wide_rest_density<F: Float, P: Float>(rho0: F, alpha: F, t: P, t_ref: P) -> P {
    rest_density::<P>(P::cast_from(rho0), P::cast_from(alpha), t, t_ref)
}

/// The sound speed at rest density `rest` under the reference's stiffness: `c^2 = gamma B /
/// rest`, that is `c0 sqrt(rho0 / rest)` (`c0` exactly at `rest = rho0`).
#[cube]
pub fn rest_sound_speed<F: Real>(c0: F, rho0: F, rest: F) -> F {
    c0 * F::sqrt_of(rho0 / rest)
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

impl Eos<f64> {
    /// [`rest_density`] of this fluid at temperature `t`, as the host reads it.
    pub fn rest_at(&self, t: f64) -> f64 {
        rest_density(self.rho0, self.expansion, t, self.reference_temperature)
    }
}

/// `B = rho0 c0^2 / gamma`.
pub fn stiffness(rho0: f64, c0: f64, gamma: f64) -> f64 {
    rho0 * c0 * c0 / gamma
}
