//! Integrator stages (PHYSICS.md §5) on the device, as the CPU's: each integrated field is
//! `saved + step * rate`, and positions `x^n + step (v^n + v) / 2`, wrapped into the period on
//! periodic axes. Fluid particles only.
//!
//! Positions are kept in `P` = f64 (only additions and comparisons: exact on every backend
//! that has f64, unlike f64 `exp`/`pow` on Vulkan), so displacements of 1e-9 m are not lost
//! 1 m from the origin; the pair kernels read an f32 copy. So are densities and
//! temperatures (`backend::KEPT_WIDE`, [`advance_wide`]): under a sound speed set by air at
//! 1:1000 a step changes a density by about 1e-8 of itself, under half an f32 ulp (6e-8), so
//! that an f32 sum `rho^n + dt drho` drops every step's change. A compensated f32 pair (hi, lo) does
//! not survive the shader compilers: Mesa's NIR simplifies the error term `(hi - (s - bb)) +
//! (d - bb)` to zero, and wgpu's SPIR-V does not mark it precise.

use cubecl::prelude::*;
use lahar_physics::codes::FLUID;
use lahar_physics::sealed::{held_volume, level_shift, shifted_density};

/// `out = saved + step * rate`, `comps` components per particle.
#[cube(launch)]
pub fn advance<F: Float + CubeElement>(
    out: &mut Array<F>,
    saved: &Array<F>,
    rate: &Array<F>,
    kind: &Array<u32>,
    step: F,
    #[comptime] comps: u32,
) {
    let i = ABSOLUTE_POS;
    if i < kind.len() && kind[i] == FLUID {
        for k in 0..comps {
            let j = i * comps as usize + k as usize;
            out[j] = saved[j] + step * rate[j];
        }
    }
}

/// `out = saved + step * rate` as [`advance`], into a field kept in `P` (f64), whose f32 copy
/// `out32` the pair kernels read.
#[cube(launch)]
pub fn advance_wide<P: Float + CubeElement, F: Float + CubeElement>(
    out: &mut Array<P>,
    out32: &mut Array<F>,
    saved: &Array<P>,
    rate: &Array<F>,
    kind: &Array<u32>,
    step: P,
    #[comptime] comps: u32,
) {
    let i = ABSOLUTE_POS;
    if i < kind.len() && kind[i] == FLUID {
        for k in 0..comps {
            let j = i * comps as usize + k as usize;
            let value = saved[j] + step * P::cast_from(rate[j]);
            out[j] = value;
            out32[j] = F::cast_from(value);
        }
    }
}

/// A sealed box's pressure shift (`lahar_physics::sealed`) on the fluid particles' f64
/// densities `rho` and their f32 copy, from the fluid's volume, compliance and rest volume
/// summed in `sums` (`reduce::sealed_stage`) and the volume it held at the start, `volume`:
/// where it `follows_rest`, scaled by its rest volume's change from `start_rest`.
#[cube(launch)]
#[allow(clippy::too_many_arguments)]
pub fn seal<P: Float + CubeElement, F: Float + CubeElement>(
    rho: &mut Array<P>,
    rho32: &mut Array<F>,
    cs: &Array<F>,
    kind: &Array<u32>,
    sums: &Array<P>,
    volume: P,
    start_rest: P,
    #[comptime] follows_rest: bool,
) {
    let i = ABSOLUTE_POS;
    if i < kind.len() && kind[i] == FLUID {
        let mut target = volume;
        if follows_rest {
            target = held_volume::<P>(volume, start_rest, sums[2]);
        }
        let dp = level_shift::<P>(sums[0], sums[1], target);
        let value = shifted_density::<P>(rho[i], P::cast_from(cs[i]), dp);
        rho[i] = value;
        rho32[i] = F::cast_from(value);
    }
}

/// `out = input` rounded to `F`, element by element (the f32 copy of a field kept in `P`).
#[cube(launch)]
pub fn narrow<P: Float + CubeElement, F: Float + CubeElement>(
    input: &Array<P>,
    out: &mut Array<F>,
) {
    let i = ABSOLUTE_POS;
    if i < out.len() {
        out[i] = F::cast_from(input[i]);
    }
}

/// `out = input`, element by element (saving and restoring state n).
#[cube(launch)]
pub fn copy<T: Numeric>(input: &Array<T>, out: &mut Array<T>) {
    let i = ABSOLUTE_POS;
    if i < out.len() {
        out[i] = input[i];
    }
}

/// The positions' axes: lower bound, period and whether it wraps, `dim` entries each.
#[derive(CubeLaunch, CubeType)]
pub struct Axes<P: Float> {
    pub min: Array<P>,
    pub period: Array<P>,
    pub periodic: Array<u32>,
}

/// Coordinate `p` on axis `k`, wrapped into the period where the axis is periodic.
#[cube]
pub fn wrapped<P: Float>(p: P, axes: &Axes<P>, k: usize) -> P {
    let mut p = p;
    if axes.periodic[k] == 1u32 {
        if p >= axes.min[k] + axes.period[k] {
            p -= axes.period[k];
        } else if p < axes.min[k] {
            p += axes.period[k];
        }
    }
    p
}

/// `x = x^n + step (v^n + v) / 2`, then wrapped into the period; `x32` receives the f32 copy.
#[cube(launch)]
#[allow(clippy::too_many_arguments)]
pub fn advance_positions<P: Float + CubeElement, F: Float + CubeElement>(
    x: &mut Array<P>,
    x32: &mut Array<F>,
    xn: &Array<P>,
    vn: &Array<F>,
    v: &Array<F>,
    kind: &Array<u32>,
    axes: &Axes<P>,
    step: P,
    #[comptime] dim: u32,
) {
    let i = ABSOLUTE_POS;
    if i < kind.len() && kind[i] == FLUID {
        for k in 0..dim {
            let j = i * dim as usize + k as usize;
            let p = wrapped::<P>(
                xn[j] + step * P::cast_from((vn[j] + v[j]) * F::new(0.5)),
                axes,
                k as usize,
            );
            x[j] = p;
            x32[j] = F::cast_from(p);
        }
    }
}
