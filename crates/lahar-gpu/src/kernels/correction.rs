//! Correction pass (PHYSICS.md §3) on the device: each fluid particle's kernel-gradient
//! correction matrix (`lahar_physics::interaction::correction`), gathered by [`walk`] in the
//! CPU lists' order.

use super::cells::{Gather, Grid, load, store_upper, walk};
use crate::bound;
use cubecl::prelude::*;
use lahar_physics::Real;
use lahar_physics::codes::FLUID;
use lahar_physics::interaction::correction::{correction_matrix, correction_pair};
use lahar_physics::interaction::in_support;
use lahar_physics::matrix::{M3, zero_matrix};
use lahar_physics::vector::V3;

bound! {
    /// What the correction pass reads of each particle.
    pub struct State<F> => StateLaunch {
        x: F = "position32",
        rho: F = "density",
        m: F = "mass",
        kind: u32 = "kind",
    }
}

bound! {
    /// What the correction pass writes.
    pub struct Matrices<F> => MatricesLaunch {
        l: F = "correction",
    }
}

/// The kernel's constants.
#[derive(CubeType)]
pub struct Home<F: Float> {
    pub support2: F,
    pub h: F,
    pub f_norm: F,
}

#[cube]
impl<F: Real> Gather<F> for State<F> {
    type Home = Home<F>;
    type Sums = M3<F>;
    fn pair(
        this: &Self,
        home: &Home<F>,
        sums: &mut M3<F>,
        b: usize,
        r: V3<F>,
        r2: F,
        #[comptime] dim: u32,
    ) {
        // Cut before loading: most candidates of the 3^D cells lie beyond the support.
        if in_support::<F>(r2, home.support2) {
            correction_pair::<F>(
                sums,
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

/// Writes `l` of every fluid particle.
#[cube(launch)]
pub fn correction<F: Real>(
    s: &State<F>,
    grid: &Grid<F>,
    h: F,
    f_norm: F,
    out: &mut Matrices<F>,
    #[comptime] dim: u32,
) {
    let a = ABSOLUTE_POS;
    if a < s.rho.len() && s.kind[a] == FLUID {
        let home = Home::<F> {
            support2: F::new(4.0) * h * h,
            h,
            f_norm,
        };
        let mut moment = zero_matrix::<F>();
        walk::<F, State<F>>(
            s,
            &home,
            &mut moment,
            load::<F>(&s.x, a, dim),
            &s.x,
            grid,
            dim,
        );
        store_upper::<F>(&mut out.l, a, &correction_matrix::<F>(&moment, dim), dim);
    }
}
