//! Force pass (PHYSICS.md §3) on the device: for each fluid particle, the density rate and the
//! acceleration gathered over the particles of its 3^D neighbour cells, in the canonical order
//! the CPU lists use (adjacent cells in the order of `Space::for_each_adjacent_cell`, then by
//! position in the (cell, id) sort), so CPU and GPU sum the same terms in the same order.
//!
use super::cells::{Grid, adjacent_cell, adjacent_count, cell_count, component, delta, home_cell};
use cubecl::prelude::*;
use lahar_physics::Real;
use lahar_physics::kernel::wendland_f;
use lahar_physics::pair;

/// Per-particle state the force pass reads.
#[derive(CubeLaunch, CubeType)]
pub struct State<F: Float> {
    pub x: Array<F>,
    pub v: Array<F>,
    pub v_mirror: Array<F>,
    pub rho: Array<F>,
    pub p: Array<F>,
    pub m: Array<F>,
    pub mu: Array<F>,
    pub cs: Array<F>,
    pub kind: Array<u32>,
    pub fluid: Array<u32>,
}

/// The physics terms' constants: per-fluid arrays (`delta h c0`, `rho0`, `c0`) and vectors of
/// length `dim` (gravity, gravity plus body force).
#[derive(CubeLaunch, CubeType)]
pub struct Terms<F: Float> {
    pub delta_h_c0: Array<F>,
    pub rho0: Array<F>,
    pub c0: Array<F>,
    pub gravity: Array<F>,
    pub external: Array<F>,
}

#[cube(launch)]
#[allow(clippy::too_many_arguments)]
pub fn force<F: Real>(
    s: &State<F>,
    grid: &Grid<F>,
    terms: &Terms<F>,
    h: F,
    f_norm: F,
    alpha: F,
    diffusion: u32,
    hydrostatic: u32,
    acc: &mut Array<F>,
    drho: &mut Array<F>,
    #[comptime] dim: u32,
) {
    let a = ABSOLUTE_POS;
    if a < s.rho.len() && s.kind[a] == 0u32 {
        let fa = s.fluid[a] as usize;
        let xa0 = component::<F>(&s.x, a, 0u32, dim);
        let xa1 = component::<F>(&s.x, a, 1u32, dim);
        let xa2 = component::<F>(&s.x, a, 2u32, dim);
        let va0 = component::<F>(&s.v, a, 0u32, dim);
        let va1 = component::<F>(&s.v, a, 1u32, dim);
        let va2 = component::<F>(&s.v, a, 2u32, dim);
        let (c0, c1, c2) = home_cell::<F>(xa0, xa1, xa2, grid, dim);
        let support2 = F::new(4.0) * h * h;
        let mut cont = F::new(0.0);
        let mut diff = F::new(0.0);
        let mut ax = component::<F>(&terms.external, 0usize, 0u32, dim);
        let mut ay = component::<F>(&terms.external, 0usize, 1u32, dim);
        let mut az = component::<F>(&terms.external, 0usize, 2u32, dim);
        let g0 = component::<F>(&terms.gravity, 0usize, 0u32, dim);
        let g1 = component::<F>(&terms.gravity, 0usize, 1u32, dim);
        let g2 = component::<F>(&terms.gravity, 0usize, 2u32, dim);
        let off_grid = cell_count::<F>(grid, dim);
        for code in 0..adjacent_count(dim) {
            let cell = adjacent_cell::<F>(code, c0, c1, c2, grid, dim);
            if cell != off_grid {
                let cell = cell as usize;
                for b32 in grid.cell_start[cell]..grid.cell_start[cell + 1] {
                    let b = b32 as usize;
                    let r0 = delta::<F>(xa0, &s.x, b, 0u32, grid, dim);
                    let r1 = delta::<F>(xa1, &s.x, b, 1u32, grid, dim);
                    let r2c = delta::<F>(xa2, &s.x, b, 2u32, grid, dim);
                    let r2 = r0 * r0 + r1 * r1 + r2c * r2c;
                    if b != a && r2 < support2 && r2 > F::new(0.0) {
                        let fab = wendland_f::<F>(F::sqrt_of(r2) / h, f_norm);
                        let wall = s.kind[b] == 1u32;
                        let vb0 = component::<F>(&s.v, b, 0u32, dim);
                        let vb1 = component::<F>(&s.v, b, 1u32, dim);
                        let vb2 = component::<F>(&s.v, b, 2u32, dim);
                        let vdr = (va0 - vb0) * r0 + (va1 - vb1) * r1 + (va2 - vb2) * r2c;
                        cont += pair::continuity::<F>(s.m[b], vdr, fab);
                        if diffusion == 1u32 && !wall && s.fluid[b] == s.fluid[a] {
                            let mut hydro = F::new(0.0);
                            if hydrostatic == 1u32 {
                                hydro = pair::hydrostatic_density_difference::<F>(
                                    terms.rho0[fa],
                                    g0 * r0 + g1 * r1 + g2 * r2c,
                                    terms.c0[fa],
                                );
                            }
                            diff += pair::density_diffusion::<F>(
                                terms.delta_h_c0[fa],
                                s.rho[a],
                                s.rho[b],
                                hydro,
                                s.m[b] / s.rho[b],
                                fab,
                            );
                        }
                        let cp =
                            pair::pressure::<F>(s.m[b], s.p[a], s.rho[a], s.p[b], s.rho[b], fab);
                        let mut mu_b = s.mu[b];
                        let mut w0 = va0 - vb0;
                        let mut w1 = va1 - vb1;
                        let mut w2 = va2 - vb2;
                        let mut c_b = s.cs[b];
                        if wall {
                            mu_b = s.mu[a];
                            w0 = va0 - component::<F>(&s.v_mirror, b, 0u32, dim);
                            w1 = va1 - component::<F>(&s.v_mirror, b, 1u32, dim);
                            w2 = va2 - component::<F>(&s.v_mirror, b, 2u32, dim);
                            c_b = s.cs[a];
                        }
                        let cv = pair::morris_viscosity::<F>(
                            s.m[b], s.mu[a], mu_b, s.rho[a], s.rho[b], fab,
                        );
                        let mut ca = F::new(0.0);
                        if alpha > F::new(0.0) {
                            ca = pair::artificial_viscosity::<F>(
                                alpha * h,
                                (s.cs[a] + c_b) * F::new(0.5),
                                (s.rho[a] + s.rho[b]) * F::new(0.5),
                                s.m[b],
                                vdr,
                                r2,
                                h * h,
                                fab,
                            );
                        }
                        ax += (cp + ca) * r0 + cv * w0;
                        ay += (cp + ca) * r1 + cv * w1;
                        az += (cp + ca) * r2c + cv * w2;
                    }
                }
            }
        }
        acc[a * dim as usize] = ax;
        acc[a * dim as usize + 1] = ay;
        if dim == 3 {
            acc[a * dim as usize + 2] = az;
        }
        drho[a] = cont + diff;
    }
}
