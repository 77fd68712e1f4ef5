//! The velocity-gradient interaction (PHYSICS.md §4): `(grad v)_a = - sum_b V_b v_ab (x)
//! r_ab F_ab` multiplied by the inverse of the same sum over `r_ab (x) r_ab`
//! (Randles–Libersky correction), so that the gradient of a linear field is exact wherever
//! the neighbourhood is complete, beside walls too (a wall neighbour shows its no-slip mirror
//! velocity). Where the correction matrix is nearly singular (a few neighbours at a free
//! surface) the uncorrected sum is used. Then the shear rate `sqrt(D:D / 2)`.

use super::in_support;
use crate::kernel::wendland_f;
use crate::math::Real;
use crate::rheology::{MIN_CORRECTION_DETERMINANT, gradient_weight, shear_rate};
use crate::vector::{V3, add_scaled, sub, zero};
use cubecl::prelude::*;

/// A 3 x 3 matrix by rows; a 2-D case uses the upper-left 2 x 2 block.
#[derive(CubeType, CubeTypeMut, Clone, Copy, Debug, PartialEq)]
pub struct M3<F: Float> {
    pub x: V3<F>,
    pub y: V3<F>,
    pub z: V3<F>,
}

#[cube]
#[inline(always)]
fn zero_matrix<F: Float>() -> M3<F> {
    M3::<F> {
        x: zero::<F>(),
        y: zero::<F>(),
        z: zero::<F>(),
    }
}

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
        let (wx, wy) = (w * r.x, w * r.y);
        add_scaled::<F>(&mut s.moment.x, wx, r, dim);
        s.moment.y.y += wy * r.y;
        if dim == 3 {
            add_scaled::<F>(&mut s.gradient.z, w * v_ab.z, r, dim);
            s.moment.y.z += wy * r.z;
            s.moment.z.z += w * r.z * r.z;
        }
    }
}

#[cube]
#[inline(always)]
fn determinant<F: Float>(m: &M3<F>, #[comptime] dim: u32) -> F {
    let mut det = m.x.x * m.y.y - m.x.y * m.y.x;
    if dim == 3 {
        det = m.x.x * (m.y.y * m.z.z - m.y.z * m.z.y) - m.x.y * (m.y.x * m.z.z - m.y.z * m.z.x)
            + m.x.z * (m.y.x * m.z.y - m.y.y * m.z.x);
    }
    det
}

/// The inverse by cofactors, `det` not small: entry `(i, j)` is the cofactor of `(j, i)`
/// over `det`.
#[cube]
#[inline(always)]
fn inverse<F: Float>(m: &M3<F>, det: F, #[comptime] dim: u32) -> M3<F> {
    let mut inv = zero_matrix::<F>();
    if dim == 3 {
        inv.x.x = (m.y.y * m.z.z - m.y.z * m.z.y) / det;
        inv.x.y = (m.z.y * m.x.z - m.z.z * m.x.y) / det;
        inv.x.z = (m.x.y * m.y.z - m.x.z * m.y.y) / det;
        inv.y.x = (m.y.z * m.z.x - m.y.x * m.z.z) / det;
        inv.y.y = (m.z.z * m.x.x - m.z.x * m.x.z) / det;
        inv.y.z = (m.x.z * m.y.x - m.x.x * m.y.z) / det;
        inv.z.x = (m.y.x * m.z.y - m.y.y * m.z.x) / det;
        inv.z.y = (m.z.x * m.x.y - m.z.y * m.x.x) / det;
        inv.z.z = (m.x.x * m.y.y - m.x.y * m.y.x) / det;
    } else {
        inv.x.x = m.y.y / det;
        inv.x.y = F::new(-1.0) * m.x.y / det;
        inv.y.x = F::new(-1.0) * m.y.x / det;
        inv.y.y = m.x.x / det;
    }
    inv
}

/// `out_j = sum_l g_l inv_lj` for each column `j` (row `g` times `inv`).
#[cube]
#[inline(always)]
fn row_times<F: Float>(out: &mut V3<F>, g: V3<F>, inv: &M3<F>, #[comptime] dim: u32) {
    out.x = g.x * inv.x.x + g.y * inv.y.x;
    out.y = g.x * inv.x.y + g.y * inv.y.y;
    if dim == 3 {
        out.x += g.z * inv.z.x;
        out.y += g.z * inv.z.y;
        out.z = g.x * inv.x.z + g.y * inv.y.z + g.z * inv.z.z;
    }
}

/// The corrected gradient `(grad v)_ij = dv_i/dx_j` from the sums.
#[cube]
#[inline(always)]
pub fn velocity_gradient<F: Float>(s: &GradientSums<F>, #[comptime] dim: u32) -> M3<F> {
    let mut m = s.moment;
    m.y.x = m.x.y;
    if dim == 3 {
        m.z.x = m.x.z;
        m.z.y = m.y.z;
    }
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

impl M3<f64> {
    /// From the upper-left `D x D` block of a host matrix.
    pub fn of<const D: usize>(m: &[[f64; D]; D]) -> Self {
        let row = |i: usize| {
            if i < D {
                V3::of(&m[i])
            } else {
                V3 {
                    x: 0.0,
                    y: 0.0,
                    z: 0.0,
                }
            }
        };
        M3 {
            x: row(0),
            y: row(1),
            z: row(2),
        }
    }

    /// The upper-left `D x D` block.
    pub fn to<const D: usize>(self) -> [[f64; D]; D] {
        let rows = [self.x, self.y, self.z];
        std::array::from_fn(|i| rows[i].to::<D>())
    }
}
