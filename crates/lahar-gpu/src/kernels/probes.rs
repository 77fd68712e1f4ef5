//! Probes and gauges on the device: the Shepard sums of the fluid particles in reach of each
//! point (PHYSICS.md §7), `sum V W`, `sum p V W` and `sum v V W`, with the pressure of each
//! particle's current density. The host divides them as `probes::shepard` does.

use super::cells::{Grid, adjacent_cell, adjacent_count, cell_count, component, delta, home_cell};
use cubecl::prelude::*;
use lahar_physics::Real;
use lahar_physics::eos::cole_pressure;
use lahar_physics::kernel::wendland_w;

/// What sampling reads of the particles and their fluids.
#[derive(CubeLaunch, CubeType)]
pub struct Fluid<F: Float> {
    pub x: Array<F>,
    pub v: Array<F>,
    pub rho: Array<F>,
    pub m: Array<F>,
    pub kind: Array<u32>,
    pub fluid: Array<u32>,
    pub rho0: Array<F>,
    pub stiffness: Array<F>,
    pub gamma: Array<F>,
}

/// `sums[(2 + dim) j ..]` = (`sum V W`, `sum p V W`, `sum v V W`) at point `j`.
#[cube(launch)]
pub fn sample<F: Real>(
    s: &Fluid<F>,
    grid: &Grid<F>,
    points: &Array<F>,
    h: F,
    w_norm: F,
    sums: &mut Array<F>,
    #[comptime] dim: u32,
) {
    let j = ABSOLUTE_POS;
    if j * (dim as usize) < points.len() {
        let p0 = component::<F>(points, j, 0u32, dim);
        let p1 = component::<F>(points, j, 1u32, dim);
        let p2 = component::<F>(points, j, 2u32, dim);
        let (c0, c1, c2) = home_cell::<F>(p0, p1, p2, grid, dim);
        let mut weight = F::new(0.0);
        let mut pw = F::new(0.0);
        let mut v0 = F::new(0.0);
        let mut v1 = F::new(0.0);
        let mut v2 = F::new(0.0);
        let off_grid = cell_count::<F>(grid, dim);
        for code in 0..adjacent_count(dim) {
            let cell = adjacent_cell::<F>(code, c0, c1, c2, grid, dim);
            if cell != off_grid {
                let cell = cell as usize;
                for b32 in grid.cell_start[cell]..grid.cell_start[cell + 1] {
                    let b = b32 as usize;
                    if s.kind[b] == 0u32 {
                        let r0 = delta::<F>(p0, &s.x, b, 0u32, grid, dim);
                        let r1 = delta::<F>(p1, &s.x, b, 1u32, grid, dim);
                        let r2 = delta::<F>(p2, &s.x, b, 2u32, grid, dim);
                        let q = F::sqrt_of(r0 * r0 + r1 * r1 + r2 * r2) / h;
                        if q < F::new(2.0) {
                            let f = s.fluid[b] as usize;
                            let vw = s.m[b] / s.rho[b] * wendland_w::<F>(q, w_norm);
                            let p =
                                cole_pressure::<F>(s.rho[b], s.rho0[f], s.stiffness[f], s.gamma[f]);
                            weight += vw;
                            pw += p * vw;
                            v0 += component::<F>(&s.v, b, 0u32, dim) * vw;
                            v1 += component::<F>(&s.v, b, 1u32, dim) * vw;
                            v2 += component::<F>(&s.v, b, 2u32, dim) * vw;
                        }
                    }
                }
            }
        }
        let base = j * (2 + dim as usize);
        sums[base] = weight;
        sums[base + 1] = pw;
        sums[base + 2] = v0;
        sums[base + 3] = v1;
        if dim == 3 {
            sums[base + 4] = v2;
        }
    }
}
