//! The 3 x 3 matrices of the interaction layer (velocity gradients, correction matrices):
//! rows of [`V3`], of which a 2-D case uses the upper-left 2 x 2 block. A symmetric matrix is
//! summed in its upper triangle and completed by [`symmetric`]; it is stored per particle as
//! that triangle by rows (`xx xy yy` in 2-D, `xx xy xz yy yz zz` in 3-D).

use crate::vector::{V3, add_scaled, zero};
use cubecl::prelude::*;

/// A 3 x 3 matrix by rows.
#[derive(CubeType, CubeTypeMut, Clone, Copy, Debug, PartialEq)]
pub struct M3<F: Float> {
    pub x: V3<F>,
    pub y: V3<F>,
    pub z: V3<F>,
}

#[cube]
#[inline(always)]
pub fn zero_matrix<F: Float>() -> M3<F> {
    M3::<F> {
        x: zero::<F>(),
        y: zero::<F>(),
        z: zero::<F>(),
    }
}

#[cube]
#[inline(always)]
pub fn identity<F: Float>() -> M3<F> {
    let mut m = zero_matrix::<F>();
    m.x.x = F::new(1.0);
    m.y.y = F::new(1.0);
    m.z.z = F::new(1.0);
    m
}

/// Adds `w r (x) r` to the upper triangle of `m`.
#[cube]
#[inline(always)]
pub fn add_moment<F: Float>(m: &mut M3<F>, w: F, r: V3<F>, #[comptime] dim: u32) {
    let (wx, wy) = (w * r.x, w * r.y);
    add_scaled::<F>(&mut m.x, wx, r, dim);
    m.y.y += wy * r.y;
    if dim == 3 {
        m.y.z += wy * r.z;
        m.z.z += w * r.z * r.z;
    }
}

/// `m` with its lower triangle copied from its upper one.
#[cube]
#[inline(always)]
pub fn symmetric<F: Float>(m: &M3<F>, #[comptime] dim: u32) -> M3<F> {
    let mut s = *m;
    s.y.x = m.x.y;
    if dim == 3 {
        s.z.x = m.x.z;
        s.z.y = m.y.z;
    }
    s
}

#[cube]
#[inline(always)]
pub fn determinant<F: Float>(m: &M3<F>, #[comptime] dim: u32) -> F {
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
pub fn inverse<F: Float>(m: &M3<F>, det: F, #[comptime] dim: u32) -> M3<F> {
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

/// `out_j = sum_l g_l m_lj` for each column `j` (row `g` times `m`).
#[cube]
#[inline(always)]
pub fn row_times<F: Float>(out: &mut V3<F>, g: V3<F>, m: &M3<F>, #[comptime] dim: u32) {
    out.x = g.x * m.x.x + g.y * m.y.x;
    out.y = g.x * m.x.y + g.y * m.y.y;
    if dim == 3 {
        out.x += g.z * m.z.x;
        out.y += g.z * m.z.y;
        out.z = g.x * m.x.z + g.y * m.y.z + g.z * m.z.z;
    }
}

/// `a + s (b - a)`, entry by entry.
#[cube]
#[inline(always)]
pub fn lerp<F: Float>(a: &M3<F>, b: &M3<F>, s: F, #[comptime] dim: u32) -> M3<F> {
    let mut m = *a;
    m.x.x += s * (b.x.x - a.x.x);
    m.x.y += s * (b.x.y - a.x.y);
    m.y.x += s * (b.y.x - a.y.x);
    m.y.y += s * (b.y.y - a.y.y);
    if dim == 3 {
        m.x.z += s * (b.x.z - a.x.z);
        m.y.z += s * (b.y.z - a.y.z);
        m.z.x += s * (b.z.x - a.z.x);
        m.z.y += s * (b.z.y - a.z.y);
        m.z.z += s * (b.z.z - a.z.z);
    }
    m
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

    /// The symmetric matrix stored as its upper triangle by rows (`D (D + 1) / 2` values).
    pub fn of_upper<const D: usize>(u: &[f64]) -> Self {
        let mut m = [[0.0; D]; D];
        for ((i, j), v) in upper_entries(D).zip(u) {
            m[i][j] = *v;
            m[j][i] = *v;
        }
        M3::of(&m)
    }

    /// The upper triangle by rows of a symmetric matrix.
    pub fn upper<const D: usize>(self, out: &mut [f64]) {
        let m = self.to::<D>();
        for ((i, j), v) in upper_entries(D).zip(out) {
            *v = m[i][j];
        }
    }
}

/// The `(row, column)` of each stored entry of a symmetric `dim x dim` matrix, in order.
fn upper_entries(dim: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..dim).flat_map(move |i| (i..dim).map(move |j| (i, j)))
}

/// The number of stored values of a symmetric `dim x dim` matrix.
pub const fn upper_len(dim: usize) -> usize {
    dim * (dim + 1) / 2
}
