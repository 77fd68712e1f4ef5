//! Particle shifting on the device (`lahar_physics::interaction::shifting`): the `shifting`
//! pass gathers each fluid particle's shift and carried changes per unit `U dt` in the CPU
//! lists' order, and [`apply_shift`] moves the particles by `U dt` times them, as the CPU's
//! integrator does.

use super::cells::{Gather, Grid, load, store, walk};
use super::integrate::{Axes, wrapped};
use crate::bound;
use cubecl::prelude::*;
use lahar_physics::Real;
use lahar_physics::codes::FLUID;
use lahar_physics::interaction::in_support;
use lahar_physics::interaction::shifting::{
    ShiftConsts, ShiftSums, carried_scalar, carried_velocity, shift, shift_pair, shift_sums,
};
use lahar_physics::vector::V3;

bound! {
    /// What the shifting pass reads of each particle.
    pub struct State<F> => StateLaunch {
        x: F = "position32",
        v: F = "velocity",
        rho: F = "density",
        t: F = "temperature",
        m: F = "mass",
        kind: u32 = "kind",
        fluid: u32 = "fluid",
    }
}

bound! {
    /// What the shifting pass writes.
    pub struct Shifts<F> => ShiftsLaunch {
        dr: F = "shift",
        density: F = "shift_density",
        temperature: F = "shift_temperature",
        velocity: F = "shift_velocity",
    }
}

/// The home particle's fluid, density, temperature and velocity, and the interaction's
/// constants.
#[derive(CubeType)]
pub struct Home<F: Float> {
    pub fluid: u32,
    pub rho: F,
    pub t: F,
    pub v: V3<F>,
    pub k: ShiftConsts<F>,
}

#[cube]
impl<F: Real> Gather<F> for State<F> {
    type Home = Home<F>;
    type Sums = ShiftSums<F>;
    fn pair(
        this: &Self,
        home: &Home<F>,
        sums: &mut ShiftSums<F>,
        b: usize,
        r: V3<F>,
        r2: F,
        #[comptime] dim: u32,
    ) {
        // Cut before loading: most candidates of the 3^D cells lie beyond the support.
        if in_support::<F>(r2, home.k.support2) {
            shift_pair::<F>(
                sums,
                home.fluid,
                home.rho,
                home.t,
                home.v,
                this.kind[b],
                this.fluid[b],
                this.rho[b],
                this.t[b],
                load::<F>(&this.v, b, dim),
                this.m[b] / this.rho[b],
                r,
                r2,
                &home.k,
                dim,
            );
        }
    }
}

/// Writes the shift fields of every fluid particle; `w_dp` is `W(dp)`.
#[cube(launch)]
#[allow(clippy::too_many_arguments)]
pub fn shifting<F: Real>(
    s: &State<F>,
    grid: &Grid<F>,
    h: F,
    w_norm: F,
    f_norm: F,
    w_dp: F,
    out: &mut Shifts<F>,
    #[comptime] dim: u32,
) {
    let a = ABSOLUTE_POS;
    if a < s.rho.len() && s.kind[a] == FLUID {
        let home = Home::<F> {
            fluid: s.fluid[a],
            rho: s.rho[a],
            t: s.t[a],
            v: load::<F>(&s.v, a, dim),
            k: ShiftConsts::<F> {
                h,
                support2: F::new(4.0) * h * h,
                w_norm,
                f_norm,
                w_dp,
            },
        };
        let mut sums = shift_sums::<F>();
        walk::<F, State<F>>(
            s,
            &home,
            &mut sums,
            load::<F>(&s.x, a, dim),
            &s.x,
            grid,
            dim,
        );
        let dr = shift::<F>(&sums, h, dim);
        store::<F>(&mut out.dr, a, dr, dim);
        out.density[a] = carried_scalar::<F>(sums.density, dr, dim);
        out.temperature[a] = carried_scalar::<F>(sums.temperature, dr, dim);
        store::<F>(
            &mut out.velocity,
            a,
            carried_velocity::<F>(&sums, dr, dim),
            dim,
        );
    }
}

bound! {
    /// What applying the shift changes, and the shift.
    pub struct Shifted<P, F> => ShiftedLaunch {
        x: P = "position",
        x32: F = "position32",
        v: F = "velocity",
        rho: P = "density_wide",
        rho32: F = "density",
        t: P = "temperature_wide",
        t32: F = "temperature",
        dr: F = "shift",
        drho: F = "shift_density",
        dt: F = "shift_temperature",
        dv: F = "shift_velocity",
        kind: u32 = "kind",
    }
}

/// Moves each fluid particle by `step = U dt` times its shift, wrapped into periodic axes
/// (`x32` receives the f32 copy), and changes its density and temperature (kept in `P`, with
/// their f32 copies) and velocity with it.
#[cube(launch)]
pub fn apply_shift<P: Float + CubeElement, F: Float + CubeElement>(
    s: &mut Shifted<P, F>,
    axes: &Axes<P>,
    step: P,
    #[comptime] dim: u32,
) {
    let i = ABSOLUTE_POS;
    if i < s.kind.len() && s.kind[i] == FLUID {
        let step32 = F::cast_from(step);
        for k in 0..dim {
            let j = i * dim as usize + k as usize;
            let p = wrapped::<P>(s.x[j] + step * P::cast_from(s.dr[j]), axes, k as usize);
            s.x[j] = p;
            s.x32[j] = F::cast_from(p);
            s.v[j] += step32 * s.dv[j];
        }
        let rho = s.rho[i] + step * P::cast_from(s.drho[i]);
        s.rho[i] = rho;
        s.rho32[i] = F::cast_from(rho);
        let t = s.t[i] + step * P::cast_from(s.dt[i]);
        s.t[i] = t;
        s.t32[i] = F::cast_from(t);
    }
}
