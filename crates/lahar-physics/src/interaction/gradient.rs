//! The velocity-gradient interaction (PHYSICS.md §4): `(grad v)_a = - sum_b V_b v_ab (x)
//! r_ab F_ab` multiplied by the inverse of the same sum over `r_ab (x) r_ab`
//! (Randles–Libersky correction), so that the gradient of a linear field is exact wherever
//! the neighbourhood is complete, beside walls too (a wall neighbour shows its no-slip mirror
//! velocity). Where the correction matrix is nearly singular (a few neighbours at a free
//! surface) the uncorrected sum is used. Then the shear rate `sqrt(D:D / 2)`.

use super::in_support;
use crate::kernel::wendland_f;
use crate::math::Real;
use crate::matrix::{M3, add_moment, determinant, inverse, row_times, symmetric, zero_matrix};
use crate::rheology::{MIN_CORRECTION_DETERMINANT, gradient_weight, shear_rate};
use crate::vector::{V3, add_scaled, sub};
use cubecl::prelude::*;

/// The gradient sum and the (upper triangle of the) correction matrix.
#[derive(CubeType, CubeTypeMut, Clone, Copy, Debug, PartialEq)]
pub struct GradientSums<F: Float> {
    pub gradient: M3<F>,
    pub moment: M3<F>,
}

#[cube]
#[inline(always)]
pub fn gradient_sums<F: Float>() -> GradientSums<F> {
    GradientSums::<F> {
        gradient: zero_matrix::<F>(),
        moment: zero_matrix::<F>(),
    }
}

/// Neighbour `b`'s contribution: `v_b` is the velocity it shows (a wall's mirror velocity),
/// `vol_b = m_b / rho_b`.
#[cube]
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn gradient_pair<F: Real>(
    s: &mut GradientSums<F>,
    v_a: V3<F>,
    v_b: V3<F>,
    vol_b: F,
    r: V3<F>,
    r2: F,
    support2: F,
    h: F,
    f_norm: F,
    #[comptime] dim: u32,
) {
    if in_support::<F>(r2, support2) {
        let w = gradient_weight::<F>(vol_b, wendland_f::<F>(F::sqrt_of(r2) / h, f_norm));
        let v_ab = sub::<F>(v_a, v_b, dim);
        add_scaled::<F>(&mut s.gradient.x, w * v_ab.x, r, dim);
        add_scaled::<F>(&mut s.gradient.y, w * v_ab.y, r, dim);
        add_moment::<F>(&mut s.moment, w, r, dim);
        if dim == 3 {
            add_scaled::<F>(&mut s.gradient.z, w * v_ab.z, r, dim);
        }
    }
}

/// The corrected gradient `(grad v)_ij = dv_i/dx_j` from the sums.
#[cube]
#[inline(always)]
pub fn velocity_gradient<F: Float>(s: &GradientSums<F>, #[comptime] dim: u32) -> M3<F> {
    let m = symmetric::<F>(&s.moment, dim);
    let det = determinant::<F>(&m, dim);
    let mut g = s.gradient;
    if det >= F::new(MIN_CORRECTION_DETERMINANT) {
        let inv = inverse::<F>(&m, det, dim);
        row_times::<F>(&mut g.x, s.gradient.x, &inv, dim);
        row_times::<F>(&mut g.y, s.gradient.y, &inv, dim);
        if dim == 3 {
            row_times::<F>(&mut g.z, s.gradient.z, &inv, dim);
        }
    }
    g
}

/// `(g_ij + g_ji)^2` summed over `i, j` in row order: `D:D` of `D = grad v + grad v^T`.
#[cube]
#[inline(always)]
fn strain_rate_squared<F: Float>(g: &M3<F>, #[comptime] dim: u32) -> F {
    let xx = g.x.x + g.x.x;
    let xy = g.x.y + g.y.x;
    let yx = g.y.x + g.x.y;
    let yy = g.y.y + g.y.y;
    let mut dd = F::new(0.0);
    dd += xx * xx;
    dd += xy * xy;
    if dim == 3 {
        let xz = g.x.z + g.z.x;
        dd += xz * xz;
    }
    dd += yx * yx;
    dd += yy * yy;
    if dim == 3 {
        let yz = g.y.z + g.z.y;
        let zx = g.z.x + g.x.z;
        let zy = g.z.y + g.y.z;
        let zz = g.z.z + g.z.z;
        dd += yz * yz;
        dd += zx * zx;
        dd += zy * zy;
        dd += zz * zz;
    }
    dd
}

/// The shear rate `sqrt(D:D / 2)` of a velocity gradient.
#[cube]
#[inline(always)]
pub fn shear_rate_of<F: Real>(g: &M3<F>, #[comptime] dim: u32) -> F {
    shear_rate::<F>(strain_rate_squared::<F>(g, dim))
}
