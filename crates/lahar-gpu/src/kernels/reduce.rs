//! Minimum with its key over an array, in stages of fixed shape: thread `t` of `threads`
//! takes entries `t, t + threads, ...`, then the next stage reduces the partial results.
//! The minimum of (value, key) pairs, ties to the smaller key, is one and the same whatever
//! the grouping, so the result does not depend on the device or the launch shape.

use crate::bound;
use cubecl::prelude::*;
use lahar_physics::codes::FLUID;
use lahar_physics::eos::wide_rest_density;
use lahar_physics::sealed::volume_and_compliance;

#[cube(launch)]
#[allow(clippy::too_many_arguments)]
pub fn min_stage<V: Numeric + CubeElement>(
    values: &Array<V>,
    keys: &Array<u32>,
    count: u32,
    threads: u32,
    none: V,
    out_values: &mut Array<V>,
    out_keys: &mut Array<u32>,
) {
    let t = ABSOLUTE_POS as u32;
    if t < threads {
        let mut best = none;
        let mut best_key = 0xFFFF_FFFFu32;
        let mut i = t;
        loop {
            if i >= count {
                break;
            }
            let v = values[i as usize];
            let k = keys[i as usize];
            if v < best || (v == best && k < best_key) {
                best = v;
                best_key = k;
            }
            i += threads;
        }
        out_values[t as usize] = best;
        out_keys[t as usize] = best_key;
    }
}

bound! {
    /// What the global diagnostics read.
    pub struct Summed<F> => SummedLaunch {
        v: F = "velocity",
        m: F = "mass",
        rho: F = "density",
        t: F = "temperature",
        cp: F = "specific_heat",
        kind: u32 = "kind",
    }
}

/// Rows of the global diagnostics' sums.
pub const SUMMARY_ROWS: u32 = 7;

/// First stage of the global diagnostics (PHYSICS.md §7 output): thread `t` of `threads` sums,
/// in f64, over fluid particles `t, t + threads, ...` the kinetic energy `m v^2 / 2`, the
/// count, the volume `m / rho`, the momentum `m v` (three slots) and the thermal energy
/// `m cp T` (zero where the case conducts no heat: its `specific_heat` binds zeros), into
/// `out[SUMMARY_ROWS t ..]`.
#[cube(launch)]
pub fn summary_stage<F: Float, P: Float>(
    s: &Summed<F>,
    threads: u32,
    out: &mut Array<P>,
    #[comptime] dim: u32,
) {
    let t = ABSOLUTE_POS as u32;
    if t < threads {
        let mut ke = P::new(0.0);
        let mut count = P::new(0.0);
        let mut volume = P::new(0.0);
        let mut p0 = P::new(0.0);
        let mut p1 = P::new(0.0);
        let mut p2 = P::new(0.0);
        let mut heat = P::new(0.0);
        let mut i = t;
        loop {
            if i >= s.kind.len() as u32 {
                break;
            }
            let iu = i as usize;
            if s.kind[iu] == FLUID {
                let mi = P::cast_from(s.m[iu]);
                let base = iu * dim as usize;
                let v0 = P::cast_from(s.v[base]);
                let v1 = P::cast_from(s.v[base + 1]);
                let mut v2 = P::new(0.0);
                if dim == 3 {
                    v2 = P::cast_from(s.v[base + 2]);
                }
                ke += P::new(0.5) * mi * (v0 * v0 + v1 * v1 + v2 * v2);
                count += P::new(1.0);
                volume += mi / P::cast_from(s.rho[iu]);
                p0 += mi * v0;
                p1 += mi * v1;
                p2 += mi * v2;
                heat += mi * P::cast_from(s.cp[iu]) * P::cast_from(s.t[iu]);
            }
            i += threads;
        }
        let o = (t * SUMMARY_ROWS) as usize;
        out[o] = ke;
        out[o + 1] = count;
        out[o + 2] = volume;
        out[o + 3] = p0;
        out[o + 4] = p1;
        out[o + 5] = p2;
        out[o + 6] = heat;
    }
}

bound! {
    /// What each fluid's volume and centroid read.
    pub struct Shared<F, P> => SharedLaunch {
        x: P = "position",
        m: F = "mass",
        rho: F = "density",
        kind: u32 = "kind",
        fluid: u32 = "fluid",
    }
}

/// Rows of each fluid's sums: its volume `m / rho` and that volume's moment `V x` (three
/// slots).
pub const SHARE_ROWS: u32 = 4;

/// First stage of each fluid's volume and centroid (`lahar_sim::diagnostics::FluidShare`):
/// thread `t` of `threads` sums, in f64, over fluid particles `t, t + threads, ...` fluid
/// `f`'s volume and moment into `out[(fluids t + f) SHARE_ROWS ..]`.
#[cube(launch)]
pub fn shares_stage<F: Float, P: Float>(
    s: &Shared<F, P>,
    threads: u32,
    out: &mut Array<P>,
    #[comptime] fluids: u32,
    #[comptime] dim: u32,
) {
    let t = ABSOLUTE_POS as u32;
    if t < threads {
        let o = (t * fluids * SHARE_ROWS) as usize;
        for k in 0..fluids * SHARE_ROWS {
            out[o + k as usize] = P::new(0.0);
        }
        let mut i = t;
        loop {
            if i >= s.kind.len() as u32 {
                break;
            }
            let iu = i as usize;
            if s.kind[iu] == FLUID {
                let vol = P::cast_from(s.m[iu]) / P::cast_from(s.rho[iu]);
                let row = o + (s.fluid[iu] * SHARE_ROWS) as usize;
                out[row] += vol;
                for k in 0..dim {
                    out[row + 1 + k as usize] += vol * s.x[iu * dim as usize + k as usize];
                }
            }
            i += threads;
        }
    }
}

bound! {
    /// What a sealed box's volume reads.
    pub struct Sealed<F, P> => SealedLaunch {
        m: F = "mass",
        rho: P = "density_wide",
        cs: F = "sound_speed",
        t: P = "temperature_wide",
        kind: u32 = "kind",
        fluid: u32 = "fluid",
        rho0: F = "rho0",
        expansion: F = "rest_expansion",
        reference_temperature: P = "expansion_reference_wide",
    }
}

/// The columns of a sealed box's sums: the fluid's volume, its compliance and its rest
/// volume.
pub const SEALED_COLUMNS: u32 = 3;

/// First stage of a sealed box's fluid volume, compliance and rest volume
/// (`lahar_physics::sealed`; the rest volume only where the box `follows_rest`, else zero):
/// thread `t` of `threads` sums, in f64, over fluid particles `t, t + threads, ...` into row
/// `t` of [`SEALED_COLUMNS`].
#[cube(launch)]
pub fn sealed_stage<F: Float, P: Float>(
    s: &Sealed<F, P>,
    threads: u32,
    out: &mut Array<P>,
    #[comptime] follows_rest: bool,
) {
    let t = ABSOLUTE_POS as u32;
    if t < threads {
        let mut volume = P::new(0.0);
        let mut compliance = P::new(0.0);
        let mut rest_volume = P::new(0.0);
        let mut i = t;
        loop {
            if i >= s.kind.len() as u32 {
                break;
            }
            let iu = i as usize;
            if s.kind[iu] == FLUID {
                let m = P::cast_from(s.m[iu]);
                let vk = volume_and_compliance::<P>(m, s.rho[iu], P::cast_from(s.cs[iu]));
                volume += vk.0;
                compliance += vk.1;
                if follows_rest {
                    let f = s.fluid[iu] as usize;
                    rest_volume += m / wide_rest_density::<F, P>(
                        s.rho0[f],
                        s.expansion[f],
                        s.t[iu],
                        s.reference_temperature[f],
                    );
                }
            }
            i += threads;
        }
        let row = (SEALED_COLUMNS * t) as usize;
        out[row] = volume;
        out[row + 1] = compliance;
        out[row + 2] = rest_volume;
    }
}

/// Later stages: thread `t` of `threads` sums rows `t, t + threads, ...` of `comps` columns.
#[cube(launch)]
pub fn sum_stage<P: Float>(
    input: &Array<P>,
    threads: u32,
    out: &mut Array<P>,
    #[comptime] comps: u32,
) {
    let t = ABSOLUTE_POS as u32;
    if t < threads {
        let rows = input.len() as u32 / comps;
        for c in 0..comps {
            let mut s = P::new(0.0);
            let mut r = t;
            loop {
                if r >= rows {
                    break;
                }
                s += input[(r * comps + c) as usize];
                r += threads;
            }
            out[(t * comps + c) as usize] = s;
        }
    }
}
