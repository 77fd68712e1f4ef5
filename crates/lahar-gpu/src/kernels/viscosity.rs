//! Viscosity pass (PHYSICS.md §4) on the device: each fluid particle's effective viscosity from
//! its fluid's rheology at its temperature and, for shear-dependent fluids, the shear rate of
//! its corrected velocity gradient, as the CPU pass computes them (same neighbour order, same
//! correction, same fallback where the correction matrix is nearly singular).
//!
//! A rheological parameter of fluid `f` is entry `3 f + i` (i = 0: K, 1: n, 2: tau0) of the
//! law arrays: `law` 0 constant (`c0`), 1 exponential (`c0 exp(-c1 (T - c2))`), 2 VFT
//! (`10^(c0 + c1 / (T - c2))`), 3 table (`table_len` points from `table_start` in `table_t`,
//! `table_p`).

use super::cells::{Grid, adjacent_cell, adjacent_count, cell_count, component, delta, home_cell};
use cubecl::prelude::*;
use lahar_physics::Real;
use lahar_physics::kernel::wendland_f;
use lahar_physics::rheology::{
    MIN_CORRECTION_DETERMINANT, bi_viscosity, exponential_law, gradient_weight,
    papanastasiou_viscosity, shear_rate, table_segment, vft_law,
};

#[derive(CubeLaunch, CubeType)]
pub struct Rheology<F: Float> {
    pub law: Array<u32>,
    pub c0: Array<F>,
    pub c1: Array<F>,
    pub c2: Array<F>,
    pub table_start: Array<u32>,
    pub table_len: Array<u32>,
    pub table_t: Array<F>,
    pub table_p: Array<F>,
    /// Per fluid: 0 Papanastasiou, 1 bi-viscosity.
    pub regularisation: Array<u32>,
    pub time: Array<F>,
    pub min_shear_rate: Array<F>,
    pub max_viscosity: Array<F>,
    /// Per fluid: 1 when the viscosity depends on the shear rate.
    pub needs_shear_rate: Array<u32>,
}

/// Parameter `j` (= 3 f + i) at temperature `t`.
#[cube]
fn parameter<F: Real>(r: &Rheology<F>, j: usize, t: F, ln10: F, big: F) -> F {
    let law = r.law[j];
    let mut p = r.c0[j];
    if law == 1u32 {
        p = exponential_law::<F>(r.c0[j], r.c1[j], t, r.c2[j]);
    } else if law == 2u32 {
        p = vft_law::<F>(r.c0[j], r.c1[j], r.c2[j], t, ln10, big);
    } else if law == 3u32 {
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

/// What the viscosity pass reads of each particle.
#[derive(CubeLaunch, CubeType)]
pub struct State<F: Float> {
    pub x: Array<F>,
    pub v: Array<F>,
    pub v_mirror: Array<F>,
    pub rho: Array<F>,
    pub m: Array<F>,
    pub t: Array<F>,
    pub kind: Array<u32>,
    pub fluid: Array<u32>,
}

/// Writes `mu` (and `gd`, the shear rate) of every fluid particle. `ln10` is ln 10 and `big`
/// the largest finite value (the VFT law below its divergence).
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
    mu: &mut Array<F>,
    gd_out: &mut Array<F>,
    #[comptime] dim: u32,
) {
    let a = ABSOLUTE_POS;
    if a < s.rho.len() && s.kind[a] == 0u32 {
        let fa = s.fluid[a] as usize;
        let mut gd = F::new(0.0);
        if r.needs_shear_rate[fa] == 1u32 {
            let xa0 = component::<F>(&s.x, a, 0u32, dim);
            let xa1 = component::<F>(&s.x, a, 1u32, dim);
            let xa2 = component::<F>(&s.x, a, 2u32, dim);
            let va0 = component::<F>(&s.v, a, 0u32, dim);
            let va1 = component::<F>(&s.v, a, 1u32, dim);
            let va2 = component::<F>(&s.v, a, 2u32, dim);
            let (c0, c1, c2) = home_cell::<F>(xa0, xa1, xa2, grid, dim);
            let support2 = F::new(4.0) * h * h;
            // Gradient g_ij = dv_i/dx_j and the symmetric correction matrix m_ij.
            let mut g00 = F::new(0.0);
            let mut g01 = F::new(0.0);
            let mut g02 = F::new(0.0);
            let mut g10 = F::new(0.0);
            let mut g11 = F::new(0.0);
            let mut g12 = F::new(0.0);
            let mut g20 = F::new(0.0);
            let mut g21 = F::new(0.0);
            let mut g22 = F::new(0.0);
            let mut m00 = F::new(0.0);
            let mut m01 = F::new(0.0);
            let mut m02 = F::new(0.0);
            let mut m11 = F::new(0.0);
            let mut m12 = F::new(0.0);
            let mut m22 = F::new(0.0);
            let off_grid = cell_count::<F>(grid, dim);
            for code in 0..adjacent_count(dim) {
                let cell = adjacent_cell::<F>(code, c0, c1, c2, grid, dim);
                if cell != off_grid {
                    let cell = cell as usize;
                    for b32 in grid.cell_start[cell]..grid.cell_start[cell + 1] {
                        let b = b32 as usize;
                        let r0 = delta::<F>(xa0, &s.x, b, 0u32, grid, dim);
                        let r1 = delta::<F>(xa1, &s.x, b, 1u32, grid, dim);
                        let r2 = delta::<F>(xa2, &s.x, b, 2u32, grid, dim);
                        let rr = r0 * r0 + r1 * r1 + r2 * r2;
                        if b != a && rr < support2 && rr > F::new(0.0) {
                            let w = gradient_weight::<F>(
                                s.m[b] / s.rho[b],
                                wendland_f::<F>(F::sqrt_of(rr) / h, f_norm),
                            );
                            let mut vb0 = component::<F>(&s.v, b, 0u32, dim);
                            let mut vb1 = component::<F>(&s.v, b, 1u32, dim);
                            let mut vb2 = component::<F>(&s.v, b, 2u32, dim);
                            if s.kind[b] == 1u32 {
                                vb0 = component::<F>(&s.v_mirror, b, 0u32, dim);
                                vb1 = component::<F>(&s.v_mirror, b, 1u32, dim);
                                vb2 = component::<F>(&s.v_mirror, b, 2u32, dim);
                            }
                            let w0 = w * (va0 - vb0);
                            let w1 = w * (va1 - vb1);
                            let w2 = w * (va2 - vb2);
                            g00 += w0 * r0;
                            g01 += w0 * r1;
                            g02 += w0 * r2;
                            g10 += w1 * r0;
                            g11 += w1 * r1;
                            g12 += w1 * r2;
                            g20 += w2 * r0;
                            g21 += w2 * r1;
                            g22 += w2 * r2;
                            m00 += w * r0 * r0;
                            m01 += w * r0 * r1;
                            m02 += w * r0 * r2;
                            m11 += w * r1 * r1;
                            m12 += w * r1 * r2;
                            m22 += w * r2 * r2;
                        }
                    }
                }
            }
            // Corrected gradient G M^-1 (M symmetric), by cofactors.
            let mut det = m00 * m11 - m01 * m01;
            if dim == 3 {
                det = m00 * (m11 * m22 - m12 * m12) - m01 * (m01 * m22 - m12 * m02)
                    + m02 * (m01 * m12 - m11 * m02);
            }
            if det >= F::new(MIN_CORRECTION_DETERMINANT) {
                // Inverse entries i_jk (symmetric).
                let mut i00 = m11 / det;
                let mut i01 = F::new(0.0) - m01 / det;
                let mut i11 = m00 / det;
                let mut i02 = F::new(0.0);
                let mut i12 = F::new(0.0);
                let mut i22 = F::new(0.0);
                if dim == 3 {
                    i00 = (m11 * m22 - m12 * m12) / det;
                    i01 = (m02 * m12 - m01 * m22) / det;
                    i02 = (m01 * m12 - m02 * m11) / det;
                    i11 = (m00 * m22 - m02 * m02) / det;
                    i12 = (m01 * m02 - m00 * m12) / det;
                    i22 = (m00 * m11 - m01 * m01) / det;
                }
                let n00 = g00 * i00 + g01 * i01 + g02 * i02;
                let n01 = g00 * i01 + g01 * i11 + g02 * i12;
                let n02 = g00 * i02 + g01 * i12 + g02 * i22;
                let n10 = g10 * i00 + g11 * i01 + g12 * i02;
                let n11 = g10 * i01 + g11 * i11 + g12 * i12;
                let n12 = g10 * i02 + g11 * i12 + g12 * i22;
                let n20 = g20 * i00 + g21 * i01 + g22 * i02;
                let n21 = g20 * i01 + g21 * i11 + g22 * i12;
                let n22 = g20 * i02 + g21 * i12 + g22 * i22;
                g00 = n00;
                g01 = n01;
                g02 = n02;
                g10 = n10;
                g11 = n11;
                g12 = n12;
                g20 = n20;
                g21 = n21;
                g22 = n22;
            }
            let d01 = g01 + g10;
            let d02 = g02 + g20;
            let d12 = g12 + g21;
            let dd = F::new(4.0) * (g00 * g00 + g11 * g11 + g22 * g22)
                + F::new(2.0) * (d01 * d01 + d02 * d02 + d12 * d12);
            gd = shear_rate::<F>(dd);
            gd_out[a] = gd;
        }
        let t = s.t[a];
        let k = parameter::<F>(r, 3 * fa, t, ln10, big);
        let n = parameter::<F>(r, 3 * fa + 1, t, ln10, big);
        let tau0 = parameter::<F>(r, 3 * fa + 2, t, ln10, big);
        if r.regularisation[fa] == 0u32 {
            mu[a] = papanastasiou_viscosity::<F>(
                k,
                n,
                tau0,
                r.time[fa],
                gd,
                r.min_shear_rate[fa],
                r.max_viscosity[fa],
            );
        } else {
            mu[a] = bi_viscosity::<F>(k, n, tau0, gd, r.min_shear_rate[fa], r.max_viscosity[fa]);
        }
    }
}
