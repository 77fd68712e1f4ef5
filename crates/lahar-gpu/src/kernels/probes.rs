//! Probes and gauges on the device: the Shepard sums of `lahar_physics::interaction::sample`
//! at each point (PHYSICS.md §7). The host divides them as `Sample::from_sums` does.

use super::cells::{Gather, Grid, load, walk};
use crate::bound;
use cubecl::prelude::*;
use lahar_physics::Real;
use lahar_physics::eos::{cole_pressure, wide_rest_density};
use lahar_physics::interaction::sample::{SampleSums, sample_pair, sample_sums};
use lahar_physics::vector::{V3, add, sub};

bound! {
    /// What sampling reads of the particles and their fluids (rest densities from the f64
    /// temperatures, as the equation-of-state pass takes them).
    pub struct Fluid<F, P> => FluidLaunch {
        x: F = "position32",
        v: F = "velocity",
        rho: F = "density",
        t: P = "temperature_wide",
        m: F = "mass",
        kind: u32 = "kind",
        fluid: u32 = "fluid",
        rho0: F = "rho0",
        stiffness: F = "stiffness",
        gamma: F = "gamma",
        expansion: F = "rest_expansion",
        reference_temperature: P = "expansion_reference_wide",
        external: F = "external",
    }
}

/// The kernel's constants, and the point's sensor relative to the point.
#[derive(CubeType)]
pub struct Home<F: Float> {
    pub h: F,
    pub w_norm: F,
    pub offset: V3<F>,
    pub accel: V3<F>,
}

#[cube]
impl<F: Real, P: Float> Gather<F> for Fluid<F, P> {
    type Home = Home<F>;
    type Sums = SampleSums<F>;
    fn pair(
        this: &Self,
        home: &Home<F>,
        sums: &mut SampleSums<F>,
        b: usize,
        r: V3<F>,
        r2: F,
        #[comptime] dim: u32,
    ) {
        let f = this.fluid[b] as usize;
        let rest = F::cast_from(wide_rest_density::<F, P>(
            this.rho0[f],
            this.expansion[f],
            this.t[b],
            this.reference_temperature[f],
        ));
        sample_pair::<F>(
            sums,
            this.kind[b],
            this.m[b],
            this.rho[b],
            cole_pressure::<F>(this.rho[b], rest, this.stiffness[f], this.gamma[f]),
            load::<F>(&this.v, b, dim),
            add::<F>(home.offset, r, dim),
            home.accel,
            r2,
            home.h,
            home.w_norm,
            dim,
        );
    }
}

/// `sums[(3 + dim) j ..]` = (`sum V W`, the walls' `sum V W`, `sum p V W`, `sum v V W`) at
/// point `j`, with the pressures carried to sensor `j`.
#[cube(launch)]
pub fn sample<F: Real, P: Float>(
    s: &Fluid<F, P>,
    grid: &Grid<F>,
    points: &Array<F>,
    sensors: &Array<F>,
    h: F,
    w_norm: F,
    sums: &mut Array<F>,
    #[comptime] dim: u32,
) {
    let j = ABSOLUTE_POS;
    if j * (dim as usize) < points.len() {
        let point = load::<F>(points, j, dim);
        let home = Home::<F> {
            h,
            w_norm,
            offset: sub::<F>(load::<F>(sensors, j, dim), point, dim),
            accel: load::<F>(&s.external, 0usize, dim),
        };
        let mut acc = sample_sums::<F>();
        walk::<F, Fluid<F, P>>(s, &home, &mut acc, point, &s.x, grid, dim);
        let stride = 3 + dim as usize;
        sums[j * stride] = acc.weight;
        sums[j * stride + 1] = acc.wall;
        sums[j * stride + 2] = acc.pressure;
        sums[j * stride + 3] = acc.velocity.x;
        sums[j * stride + 4] = acc.velocity.y;
        if dim == 3 {
            sums[j * stride + 5] = acc.velocity.z;
        }
    }
}
