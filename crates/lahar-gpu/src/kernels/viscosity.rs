//! Viscosity pass (PHYSICS.md §4) on the device: each fluid particle's effective viscosity from
//! its fluid's rheology at its temperature and, for shear-dependent fluids, the shear rate of
//! its corrected velocity gradient, as the CPU pass computes them (same neighbour order, same
//! correction, same fallback where the correction matrix is nearly singular).
//!
//! Where the case conducts heat, it also writes each fluid particle's conductivity and
//! specific heat at its temperature.
//!
//! Parameter `i` of fluid `f` (`codes::CONSISTENCY`, ..., `SPECIFIC_HEAT`) is entry
//! `PARAMETERS f + i` of the law arrays, whose `law` is one of `lahar_physics::codes` (`LAW_CONSTANT`: `c0`;
//! `LAW_EXPONENTIAL`: `c0 exp(-c1 (T - c2))`; `LAW_VFT`: `10^(c0 + c1 / (T - c2))`;
//! `LAW_TABLE`: `table_len` points from `table_start` in `table_t`, `table_p`).

use super::cells::{Gather, Grid, load, walk};
use crate::bound;
use cubecl::prelude::*;
use lahar_physics::Real;
use lahar_physics::codes::{
    CONDUCTIVITY, CONSISTENCY, FLUID, INDEX, LAW_EXPONENTIAL, LAW_TABLE, LAW_VFT, PAPANASTASIOU,
    PARAMETERS, SPECIFIC_HEAT, YIELD_STRESS,
};
use lahar_physics::interaction::gradient::{
    GradientSums, gradient_pair, gradient_sums, shear_rate_of, velocity_gradient,
};
use lahar_physics::interaction::{in_support, lends_mirror_velocity};
use lahar_physics::rheology::{
    bi_viscosity, exponential_law, papanastasiou_viscosity, table_segment, vft_law,
};
use lahar_physics::vector::V3;

bound! {
    pub struct Rheology<F> => RheologyLaunch {
        law: u32 = "rheology_law",
        c0: F = "rheology_c0",
        c1: F = "rheology_c1",
        c2: F = "rheology_c2",
        table_start: u32 = "rheology_table_start",
        table_len: u32 = "rheology_table_len",
        table_t: F = "rheology_table_t",
        table_p: F = "rheology_table_p",
        /// Per fluid: `PAPANASTASIOU` or `BI_VISCOSITY`.
        regularisation: u32 = "regularisation",
        time: F = "regularisation_time",
        min_shear_rate: F = "min_shear_rate",
        max_viscosity: F = "max_viscosity",
        /// Per fluid: 1 when the viscosity depends on the shear rate.
        needs_shear_rate: u32 = "needs_shear_rate",
    }
}

/// Parameter `j` (= PARAMETERS f + i) at temperature `t`.
#[cube]
fn parameter<F: Real>(r: &Rheology<F>, j: usize, t: F, ln10: F, big: F) -> F {
    let law = r.law[j];
    let mut p = r.c0[j];
    if law == LAW_EXPONENTIAL {
        p = exponential_law::<F>(r.c0[j], r.c1[j], t, r.c2[j]);
    } else if law == LAW_VFT {
        p = vft_law::<F>(r.c0[j], r.c1[j], r.c2[j], t, ln10, big);
    } else if law == LAW_TABLE {
        let start = r.table_start[j] as usize;
        let last = start + r.table_len[j] as usize - 1;
        p = r.table_p[start];
        if t >= r.table_t[last] {
            p = r.table_p[last];
        } else if t > r.table_t[start] {
            for k in start..last {
                if t >= r.table_t[k] && t < r.table_t[k + 1] {
                    p = table_segment::<F>(
                        t,
                        r.table_t[k],
                        r.table_p[k],
                        r.table_t[k + 1],
                        r.table_p[k + 1],
                    );
                }
            }
        }
    }
    p
}

bound! {
    /// What the viscosity pass reads of each particle.
    pub struct State<F> => StateLaunch {
        x: F = "position32",
        v: F = "velocity",
        v_mirror: F = "wall_velocity",
        rho: F = "density",
        m: F = "mass",
        t: F = "temperature",
        kind: u32 = "kind",
        fluid: u32 = "fluid",
    }
}

bound! {
    /// What the viscosity pass writes.
    pub struct Viscous<F> => ViscousLaunch {
        mu: F = "viscosity",
        gd: F = "shear_rate",
        k: F = "conductivity",
        cp: F = "specific_heat",
    }
}

/// The home particle's velocity and the kernel's constants.
#[derive(CubeType)]
pub struct Home<F: Float> {
    pub v: V3<F>,
    pub support2: F,
    pub h: F,
    pub f_norm: F,
}

#[cube]
impl<F: Real> Gather<F> for State<F> {
    type Home = Home<F>;
    type Sums = GradientSums<F>;
    fn pair(
        this: &Self,
        home: &Home<F>,
        sums: &mut GradientSums<F>,
        b: usize,
        r: V3<F>,
        r2: F,
        #[comptime] dim: u32,
    ) {
        // Cut before loading: most candidates of the 3^D cells lie beyond the support.
        if in_support::<F>(r2, home.support2) {
            let mut v_b = load::<F>(&this.v, b, dim);
            if lends_mirror_velocity(this.kind[b]) {
                v_b = load::<F>(&this.v_mirror, b, dim);
            }
            gradient_pair::<F>(
                sums,
                home.v,
                v_b,
                this.m[b] / this.rho[b],
                r,
                r2,
                home.support2,
                home.h,
                home.f_norm,
                dim,
            );
        }
    }
}

/// Writes `mu` (and `gd`, the shear rate; `k` and `cp` where the case is `thermal`) of every
/// fluid particle, and a wall particle's `k` and `cp` as zero (`passes::viscosity::
/// heat_properties`). `ln10` is ln 10 and `big` the largest finite value (the VFT law below
/// its divergence).
#[cube(launch)]
#[allow(clippy::too_many_arguments)]
pub fn viscosity<F: Real>(
    s: &State<F>,
    grid: &Grid<F>,
    r: &Rheology<F>,
    h: F,
    f_norm: F,
    ln10: F,
    big: F,
    out: &mut Viscous<F>,
    #[comptime] thermal: bool,
    #[comptime] dim: u32,
) {
    let a = ABSOLUTE_POS;
    if a < s.rho.len() && s.kind[a] == FLUID {
        let fa = s.fluid[a] as usize;
        let mut gd = F::new(0.0);
        if r.needs_shear_rate[fa] == 1u32 {
            let home = Home::<F> {
                v: load::<F>(&s.v, a, dim),
                support2: F::new(4.0) * h * h,
                h,
                f_norm,
            };
            let mut sums = gradient_sums::<F>();
            walk::<F, State<F>>(
                s,
                &home,
                &mut sums,
                load::<F>(&s.x, a, dim),
                &s.x,
                grid,
                dim,
            );
            gd = shear_rate_of::<F>(&velocity_gradient::<F>(&sums, dim), dim);
            out.gd[a] = gd;
        }
        let t = s.t[a];
        let of = PARAMETERS * fa;
        let k = parameter::<F>(r, of + CONSISTENCY, t, ln10, big);
        let n = parameter::<F>(r, of + INDEX, t, ln10, big);
        let tau0 = parameter::<F>(r, of + YIELD_STRESS, t, ln10, big);
        if thermal {
            out.k[a] = parameter::<F>(r, of + CONDUCTIVITY, t, ln10, big);
            out.cp[a] = parameter::<F>(r, of + SPECIFIC_HEAT, t, ln10, big);
        }
        if r.regularisation[fa] == PAPANASTASIOU {
            out.mu[a] = papanastasiou_viscosity::<F>(
                k,
                n,
                tau0,
                r.time[fa],
                gd,
                r.min_shear_rate[fa],
                r.max_viscosity[fa],
            );
        } else {
            out.mu[a] =
                bi_viscosity::<F>(k, n, tau0, gd, r.min_shear_rate[fa], r.max_viscosity[fa]);
        }
    } else if a < s.rho.len() && thermal {
        out.k[a] = F::new(0.0);
        out.cp[a] = F::new(0.0);
    }
}
