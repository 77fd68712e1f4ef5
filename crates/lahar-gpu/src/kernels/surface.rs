//! Surface pass (PHYSICS.md §7) on the device: each fluid particle's colour gradient toward
//! its fluid's interface partner (`lahar_physics::interaction::surface`), gathered by [`walk`]
//! in the CPU lists' order.

use super::cells::{Gather, Grid, load, store, walk};
use crate::bound;
use cubecl::prelude::*;
use lahar_physics::Real;
use lahar_physics::codes::FLUID;
use lahar_physics::interaction::in_support;
use lahar_physics::interaction::surface::colour_pair;
use lahar_physics::vector::{V3, zero};

bound! {
    /// What the surface pass reads of each particle.
    pub struct State<F> => StateLaunch {
        x: F = "position32",
        rho: F = "density",
        m: F = "mass",
        kind: u32 = "kind",
        fluid: u32 = "fluid",
        partners: u32 = "interface_partners",
    }
}

bound! {
    /// What the surface pass writes.
    pub struct Gradients<F> => GradientsLaunch {
        grad: F = "colour_gradient",
    }
}

/// The home particle's volume and partner fluid, and the kernel's constants.
#[derive(CubeType)]
pub struct Home<F: Float> {
    pub vol: F,
    pub partner: u32,
    pub support2: F,
    pub h: F,
    pub f_norm: F,
}

#[cube]
impl<F: Real> Gather<F> for State<F> {
    type Home = Home<F>;
    type Sums = V3<F>;
    fn pair(
        this: &Self,
        home: &Home<F>,
        sums: &mut V3<F>,
        b: usize,
        r: V3<F>,
        r2: F,
        #[comptime] dim: u32,
    ) {
        // Cut before loading: most candidates of the 3^D cells lie beyond the support.
        if in_support::<F>(r2, home.support2) {
            colour_pair::<F>(
                sums,
                home.vol,
                home.partner,
                this.m[b] / this.rho[b],
                this.kind[b],
                this.fluid[b],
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

/// Writes `grad` of every fluid particle (zero where its fluid has no partner:
/// `partners[fluid]` is `surface::NO_PARTNER`).
#[cube(launch)]
pub fn surface<F: Real>(
    s: &State<F>,
    grid: &Grid<F>,
    h: F,
    f_norm: F,
    out: &mut Gradients<F>,
    #[comptime] dim: u32,
) {
    let a = ABSOLUTE_POS;
    if a < s.rho.len() && s.kind[a] == FLUID {
        let home = Home::<F> {
            vol: s.m[a] / s.rho[a],
            partner: s.partners[s.fluid[a] as usize],
            support2: F::new(4.0) * h * h,
            h,
            f_norm,
        };
        let mut grad = zero::<F>();
        walk::<F, State<F>>(
            s,
            &home,
            &mut grad,
            load::<F>(&s.x, a, dim),
            &s.x,
            grid,
            dim,
        );
        store::<F>(&mut out.grad, a, grad, dim);
    }
}
