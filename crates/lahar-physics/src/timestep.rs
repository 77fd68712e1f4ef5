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

/// Thermal limit `C4 h^2 rho cp / k`; unbounded where nothing conducts.
#[cube]
pub fn thermal_limit<F: Float>(c4: F, h: F, rho: F, cp: F, k: F, big: F) -> F {
    let mut dt = big;
    if k > F::new(0.0) {
        dt = c4 * h * h * rho * cp / k;
    }
    dt
}

/// The dt limits, by name, in the order of their codes below: the diagnostics CSV, the
/// progress bar and the `limit` column take their names from here, and every backend reduces
/// each entry over the fluid particles.
pub const LIMITS: [&str; 5] = ["force", "sound", "viscous", "thermal", "capillary"];
pub const FORCE: u32 = 0;
pub const SOUND: u32 = 1;
pub const VISCOUS: u32 = 2;
pub const THERMAL: u32 = 3;
/// The capillary limit `C5 sqrt(rho_avg h^3 / (2 pi sigma))` of the case's interfaces is a
/// constant of the case (each interface's sigma and its fluids' mean rest density), computed
/// on the host ([`capillary_limit`]) and given as this entry's "coefficient": every fluid
/// particle reports it.
pub const CAPILLARY: u32 = 4;

/// The capillary limit `c5 sqrt(rho_avg h^3 / (2 pi sigma))` of one interface (Brackbill et
/// al. 1992; Adami et al. 2010).
pub fn capillary_limit(c5: f64, rho_avg: f64, h: f64, sigma: f64) -> f64 {
    c5 * (rho_avg * h * h * h / (2.0 * std::f64::consts::PI * sigma)).sqrt()
}

/// What the limits read of one particle.
#[derive(CubeType, Clone, Copy, Debug, PartialEq)]
pub struct LimitInputs<F: Float> {
    /// `|a|^2`.
    pub accel2: F,
    /// `|v|^2`.
    pub speed2: F,
    /// Sound speed.
    pub c: F,
    pub rho: F,
    pub mu: F,
    /// Specific heat and conductivity (`k` zero where the case conducts no heat).
    pub cp: F,
    pub k: F,
}

/// Limit number `which` (one of the codes above) of a particle, with its coefficient;
/// `big` stands for unbounded.
#[cube]
#[inline(always)]
pub fn particle_limit<F: Real>(
    #[comptime] which: u32,
    p: &LimitInputs<F>,
    coefficient: F,
    h: F,
    big: F,
) -> F {
    let mut dt = big;
    if which == FORCE {
        dt = force_limit::<F>(coefficient, h, p.accel2, big);
    } else if which == SOUND {
        dt = sound_limit::<F>(coefficient, h, p.c, p.speed2);
    } else if which == VISCOUS {
        dt = viscous_limit::<F>(coefficient, h, p.rho, p.mu, big);
    } else if which == THERMAL {
        dt = thermal_limit::<F>(coefficient, h, p.rho, p.cp, p.k, big);
    } else if which == CAPILLARY {
        dt = F::min(coefficient, big);
    }
    dt
}
