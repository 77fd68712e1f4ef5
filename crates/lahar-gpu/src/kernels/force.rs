//! Force pass (PHYSICS.md §3) on the device: for each fluid particle, the density rate and the
//! acceleration gathered over the particles of its 3^D neighbour cells, in the canonical order
//! the CPU lists use (adjacent cells in the order of `Space::for_each_adjacent_cell`, then by
//! position in the (cell, id) sort), so CPU and GPU sum the same terms in the same order.
//!
//! Vectors are stored with stride `dim`; the third component of a 2-D case reads as zero.

use cubecl::prelude::*;
use lahar_physics::Real;
use lahar_physics::kernel::wendland_f;
use lahar_physics::pair;

/// Component `k` of particle `i`'s vector, zero beyond the dimension.
#[cube]
fn component<F: Float>(a: &Array<F>, i: usize, k: u32, #[comptime] dim: u32) -> F {
    let mut v = F::new(0.0);
    if k < dim {
        v = a[i * dim as usize + k as usize];
    }
    v
}

/// Nearest-image difference along one axis.
#[cube]
fn nearest<F: Float>(d: F, periodic: u32, period: F) -> F {
    let mut r = d;
    if periodic == 1u32 {
        if d > period * F::new(0.5) {
            r = d - period;
        } else if d < F::new(0.0) - period * F::new(0.5) {
            r = d + period;
        }
    }
    r
}

/// The cell grid and periodic axes, one entry per axis.
#[derive(CubeLaunch, CubeType)]
pub struct Grid<F: Float> {
    pub origin: Array<F>,
    pub cell: Array<F>,
    pub dims: Array<u32>,
    pub periodic: Array<u32>,
    pub period: Array<F>,
    pub cell_start: Array<u32>,
}

/// Cell coordinate of `x` along axis `k`, clamped into the grid (as `Space::cell_coords`).
#[cube]
fn cell_of<F: Float>(x: F, grid: &Grid<F>, k: usize) -> u32 {
    let c = F::floor((x - grid.origin[k]) / grid.cell[k]);
    let mut ci = 0u32;
    if c > F::new(0.0) {
        ci = u32::cast_from(c);
    }
    if ci > grid.dims[k] - 1u32 {
        ci = grid.dims[k] - 1u32;
    }
    ci
}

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
        let c0 = cell_of::<F>(xa0, grid, 0usize);
        let c1 = cell_of::<F>(xa1, grid, 1usize);
        let mut c2 = 0u32;
        if dim == 3 {
            c2 = cell_of::<F>(xa2, grid, 2usize);
        }
        let support2 = F::new(4.0) * h * h;
        let mut cont = F::new(0.0);
        let mut diff = F::new(0.0);
        let mut ax = component::<F>(&terms.external, 0usize, 0u32, dim);
        let mut ay = component::<F>(&terms.external, 0usize, 1u32, dim);
        let mut az = component::<F>(&terms.external, 0usize, 2u32, dim);
        let g0 = component::<F>(&terms.gravity, 0usize, 0u32, dim);
        let g1 = component::<F>(&terms.gravity, 0usize, 1u32, dim);
        let g2 = component::<F>(&terms.gravity, 0usize, 2u32, dim);
        let mut total = 9u32;
        if dim == 3 {
            total = 27u32;
        }
        for code in 0..total {
            // Offsets -1, 0, +1 per axis, axis 0 fastest, as `for_each_adjacent_cell`.
            let o0 = code % 3u32;
            let o1 = (code / 3u32) % 3u32;
            let o2 = code / 9u32;
            let mut valid = true;
            let mut n0 = c0 + o0;
            let mut n1 = c1 + o1;
            let mut n2 = c2 + o2;
            // n = c + o - 1, wrapped on periodic axes; off the grid elsewhere.
            if n0 == 0u32 || n0 > grid.dims[0] {
                if grid.periodic[0] == 1u32 {
                    n0 = (n0 + grid.dims[0] - 1u32) % grid.dims[0];
                } else {
                    valid = false;
                }
            } else {
                n0 -= 1u32;
            }
            if n1 == 0u32 || n1 > grid.dims[1] {
                if grid.periodic[1] == 1u32 {
                    n1 = (n1 + grid.dims[1] - 1u32) % grid.dims[1];
                } else {
                    valid = false;
                }
            } else {
                n1 -= 1u32;
            }
            let mut cell = n0 + grid.dims[0] * n1;
            if dim == 3 {
                if n2 == 0u32 || n2 > grid.dims[2] {
                    if grid.periodic[2] == 1u32 {
                        n2 = (n2 + grid.dims[2] - 1u32) % grid.dims[2];
                    } else {
                        valid = false;
                    }
                } else {
                    n2 -= 1u32;
                }
                cell = n0 + grid.dims[0] * (n1 + grid.dims[1] * n2);
            }
            if dim == 2 && o2 != 0u32 {
                valid = false;
            }
            if valid {
                let cell = cell as usize;
                for b32 in grid.cell_start[cell]..grid.cell_start[cell + 1] {
                    let b = b32 as usize;
                    let r0 = nearest::<F>(
                        xa0 - component::<F>(&s.x, b, 0u32, dim),
                        grid.periodic[0],
                        grid.period[0],
                    );
                    let r1 = nearest::<F>(
                        xa1 - component::<F>(&s.x, b, 1u32, dim),
                        grid.periodic[1],
                        grid.period[1],
                    );
                    let mut r2c = F::new(0.0);
                    if dim == 3 {
                        r2c = nearest::<F>(
                            xa2 - component::<F>(&s.x, b, 2u32, dim),
                            grid.periodic[2],
                            grid.period[2],
                        );
                    }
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
