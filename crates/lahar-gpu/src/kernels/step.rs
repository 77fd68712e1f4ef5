//! Per-particle quantities the time loop reduces: the dt limits of PHYSICS.md §5, the
//! instability check, and whether the lists must be rebuilt.

use super::cells::component;
use crate::bound;
use cubecl::prelude::*;
use lahar_physics::Real;
use lahar_physics::codes::FLUID;
use lahar_physics::eos::wide_rest_density;
use lahar_physics::timestep::{LimitInputs, particle_limit};

/// Squared length of particle `i`'s vector.
#[cube]
fn norm2<F: Float>(a: &Array<F>, i: usize, #[comptime] dim: u32) -> F {
    let mut s = F::new(0.0);
    for k in 0..dim {
        let c = component::<F>(a, i, k, dim);
        s += c * c;
    }
    s
}

bound! {
    /// What the dt limits read of each particle.
    pub struct Limited<F> => LimitedLaunch {
        v: F = "velocity",
        a: F = "acceleration",
        rho: F = "density",
        mu: F = "viscosity",
        cs: F = "sound_speed",
        k: F = "conductivity",
        cp: F = "specific_heat",
        kind: u32 = "kind",
    }
}

/// Limit `which` (a code of `lahar_physics::timestep`) of each fluid particle (`big`
/// elsewhere), with its coefficient.
#[cube(launch)]
pub fn limit<F: Real>(
    s: &Limited<F>,
    coefficient: F,
    h: F,
    big: F,
    out: &mut Array<F>,
    #[comptime] which: u32,
    #[comptime] dim: u32,
) {
    let i = ABSOLUTE_POS;
    if i < s.kind.len() {
        let mut dt = big;
        if s.kind[i] == FLUID {
            let p = LimitInputs::<F> {
                accel2: norm2::<F>(&s.a, i, dim),
                speed2: norm2::<F>(&s.v, i, dim),
                c: s.cs[i],
                rho: s.rho[i],
                mu: s.mu[i],
                cp: s.cp[i],
                k: s.k[i],
            };
            dt = particle_limit::<F>(which, &p, coefficient, h, big);
        }
        out[i] = dt;
    }
}

bound! {
    /// What the instability check reads.
    pub struct Checked<P, F> => CheckedLaunch {
        x: P = "position",
        v: F = "velocity",
        rho: F = "density",
        t: P = "temperature_wide",
        kind: u32 = "kind",
        fluid: u32 = "fluid",
        rho0: F = "rho0",
        expansion: F = "rest_expansion",
        reference_temperature: P = "expansion_reference_wide",
    }
}

/// 0 for a fluid particle whose position, velocity or temperature is not finite or whose
/// density is outside `rho0 (1 ± max_dev)` (its rest density at its temperature), 1 elsewhere. NaN fails every ordered comparison, so a
/// component is finite exactly when `|c| <= big` holds.
#[cube(launch)]
pub fn stable<P: Float + CubeElement, F: Float + CubeElement>(
    s: &Checked<P, F>,
    max_dev: F,
    big_p: P,
    big: F,
    ok: &mut Array<u32>,
    #[comptime] dim: u32,
) {
    let i = ABSOLUTE_POS;
    if i < s.kind.len() {
        let mut good = 1u32;
        if s.kind[i] == FLUID {
            for k in 0..dim {
                let j = i * dim as usize + k as usize;
                let finite = P::abs(s.x[j]) <= big_p && F::abs(s.v[j]) <= big;
                if !finite {
                    good = 0u32;
                }
            }
            let t_finite = P::abs(s.t[i]) <= big_p;
            if !t_finite {
                good = 0u32;
            }
            let m = s.fluid[i] as usize;
            let rho0 = F::cast_from(wide_rest_density::<F, P>(
                s.rho0[m],
                s.expansion[m],
                s.t[i],
                s.reference_temperature[m],
            ));
            let in_range = F::abs(s.rho[i] / rho0 - F::new(1.0)) <= max_dev;
            if !in_range {
                good = 0u32;
            }
        }
        ok[i] = good;
    }
}

bound! {
    /// What the rebuild check reads: the positions now and at the last build.
    pub struct Moved<P> => MovedLaunch {
        x: P = "position",
        built: P = "position_at_list_build",
        kind: u32 = "kind",
    }
}

/// 0 where a particle has moved more than `limit` since the lists were built (nearest image
/// on periodic axes) or a fluid particle has left `[lo, hi]` on a non-periodic axis, else 1.
#[cube(launch)]
#[allow(clippy::too_many_arguments)]
pub fn lists_valid<P: Float + CubeElement>(
    s: &Moved<P>,
    lo: &Array<P>,
    hi: &Array<P>,
    periodic: &Array<u32>,
    limit2: P,
    ok: &mut Array<u32>,
    #[comptime] dim: u32,
) {
    let i = ABSOLUTE_POS;
    if i < s.kind.len() {
        let mut d2 = P::new(0.0);
        let mut inside = true;
        for k in 0..dim {
            let ku = k as usize;
            let j = i * dim as usize + ku;
            let mut d = s.x[j] - s.built[j];
            if periodic[ku] == 1u32 {
                let period = hi[ku] - lo[ku];
                if d > period * P::new(0.5) {
                    d -= period;
                } else if d < P::new(0.0) - period * P::new(0.5) {
                    d += period;
                }
            } else if s.x[j] < lo[ku] || s.x[j] > hi[ku] {
                inside = false;
            }
            d2 += d * d;
        }
        let mut good = 1u32;
        if d2 > limit2 || (s.kind[i] == FLUID && !inside) {
            good = 0u32;
        }
        ok[i] = good;
    }
}
