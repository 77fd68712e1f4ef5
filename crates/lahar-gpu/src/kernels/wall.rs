//! Wall pass (PHYSICS.md §6) on the device: each dummy wall particle takes its pressure from
//! its fluid neighbours (Adami et al. 2012), its density from the inverse EOS of its fluid, and
//! the no-slip mirror velocity `2 v_w - <v_f>`, gathered in the CPU lists' order.

use super::cells::{Grid, adjacent_cell, adjacent_count, cell_count, component, delta, home_cell};
use cubecl::prelude::*;
use lahar_physics::Real;
use lahar_physics::eos::cole_density;
use lahar_physics::kernel::wendland_w;
use lahar_physics::wall::{adami_numerator, adami_pressure, mirrored_velocity};

/// What the wall pass reads: fluid state, and per-fluid EOS constants.
#[derive(CubeLaunch, CubeType)]
pub struct Fluid<F: Float> {
    pub x: Array<F>,
    pub v: Array<F>,
    pub a: Array<F>,
    pub kind: Array<u32>,
    pub fluid: Array<u32>,
    pub rho0: Array<F>,
    pub stiffness: Array<F>,
    pub gamma: Array<F>,
}

/// Writes `p`, `rho` and `v_mirror` of the wall particles from the fluid particles' `p` and
/// `rho` in the same arrays; `external` is gravity plus the body force (length `dim`),
/// `clamp` (1) keeps wall pressures non-negative.
#[cube(launch)]
#[allow(clippy::too_many_arguments)]
pub fn wall<F: Real>(
    s: &Fluid<F>,
    grid: &Grid<F>,
    external: &Array<F>,
    h: F,
    w_norm: F,
    clamp: u32,
    p: &mut Array<F>,
    rho: &mut Array<F>,
    v_mirror: &mut Array<F>,
    #[comptime] dim: u32,
) {
    let w = ABSOLUTE_POS;
    if w < s.kind.len() && s.kind[w] == 1u32 {
        let xw0 = component::<F>(&s.x, w, 0u32, dim);
        let xw1 = component::<F>(&s.x, w, 1u32, dim);
        let xw2 = component::<F>(&s.x, w, 2u32, dim);
        // Walls are fixed so far: `g - a_w` with the wall's (zero) acceleration.
        let g0 = component::<F>(external, 0usize, 0u32, dim) - component::<F>(&s.a, w, 0u32, dim);
        let g1 = component::<F>(external, 0usize, 1u32, dim) - component::<F>(&s.a, w, 1u32, dim);
        let g2 = component::<F>(external, 0usize, 2u32, dim) - component::<F>(&s.a, w, 2u32, dim);
        let (c0, c1, c2) = home_cell::<F>(xw0, xw1, xw2, grid, dim);
        let mut num = F::new(0.0);
        let mut weight = F::new(0.0);
        let mut sv0 = F::new(0.0);
        let mut sv1 = F::new(0.0);
        let mut sv2 = F::new(0.0);
        let off_grid = cell_count::<F>(grid, dim);
        for code in 0..adjacent_count(dim) {
            let cell = adjacent_cell::<F>(code, c0, c1, c2, grid, dim);
            if cell != off_grid {
                let cell = cell as usize;
                for b32 in grid.cell_start[cell]..grid.cell_start[cell + 1] {
                    let b = b32 as usize;
                    if s.kind[b] == 0u32 {
                        let r0 = delta::<F>(xw0, &s.x, b, 0u32, grid, dim);
                        let r1 = delta::<F>(xw1, &s.x, b, 1u32, grid, dim);
                        let r2 = delta::<F>(xw2, &s.x, b, 2u32, grid, dim);
                        let q = F::sqrt_of(r0 * r0 + r1 * r1 + r2 * r2) / h;
                        let wk = wendland_w::<F>(q, w_norm);
                        num += adami_numerator::<F>(p[b], rho[b], g0 * r0 + g1 * r1 + g2 * r2, wk);
                        weight += wk;
                        sv0 += component::<F>(&s.v, b, 0u32, dim) * wk;
                        sv1 += component::<F>(&s.v, b, 1u32, dim) * wk;
                        sv2 += component::<F>(&s.v, b, 2u32, dim) * wk;
                    }
                }
            }
        }
        let pw = adami_pressure::<F>(num, weight, clamp == 1u32);
        p[w] = pw;
        let m = s.fluid[w] as usize;
        rho[w] = cole_density::<F>(pw, s.rho0[m], s.stiffness[m], s.gamma[m]);
        let base = w * dim as usize;
        v_mirror[base] = mirrored_velocity::<F>(component::<F>(&s.v, w, 0u32, dim), sv0, weight);
        v_mirror[base + 1] =
            mirrored_velocity::<F>(component::<F>(&s.v, w, 1u32, dim), sv1, weight);
        if dim == 3 {
            v_mirror[base + 2] =
                mirrored_velocity::<F>(component::<F>(&s.v, w, 2u32, dim), sv2, weight);
        }
    }
}
