//! The vector type of the interaction layer: three components, of which a 2-D case uses the
//! first two (the third stays zero). Every operation takes the dimension as a comptime
//! argument, so a 2-D kernel does no work on the third component and the host code, inlined
//! with a constant dimension, does the same arithmetic in the same order as a `[f64; D]` loop.

use cubecl::prelude::*;

#[derive(CubeType, CubeTypeMut, Clone, Copy, Debug, PartialEq)]
pub struct V3<F: Float> {
    pub x: F,
    pub y: F,
    pub z: F,
}

/// The zero vector.
#[cube]
#[inline(always)]
pub fn zero<F: Float>() -> V3<F> {
    V3::<F> {
        x: F::new(0.0),
        y: F::new(0.0),
        z: F::new(0.0),
    }
}

/// `a - b`.
#[cube]
#[inline(always)]
pub fn sub<F: Float>(a: V3<F>, b: V3<F>, #[comptime] dim: u32) -> V3<F> {
    let mut z = F::new(0.0);
    if dim == 3 {
        z = a.z - b.z;
    }
    V3::<F> {
        x: a.x - b.x,
        y: a.y - b.y,
        z,
    }
}

/// `a + b`.
#[cube]
#[inline(always)]
pub fn add<F: Float>(a: V3<F>, b: V3<F>, #[comptime] dim: u32) -> V3<F> {
    let mut z = F::new(0.0);
    if dim == 3 {
        z = a.z + b.z;
    }
    V3::<F> {
        x: a.x + b.x,
        y: a.y + b.y,
        z,
    }
}

/// `a . b`, summed from zero in axis order.
#[cube]
#[inline(always)]
pub fn dot<F: Float>(a: V3<F>, b: V3<F>, #[comptime] dim: u32) -> F {
    let mut s = F::new(0.0);
    s += a.x * b.x;
    s += a.y * b.y;
    if dim == 3 {
        s += a.z * b.z;
    }
    s
}

/// `acc += s v`.
#[cube]
#[inline(always)]
pub fn add_scaled<F: Float>(acc: &mut V3<F>, s: F, v: V3<F>, #[comptime] dim: u32) {
    acc.x += s * v.x;
    acc.y += s * v.y;
    if dim == 3 {
        acc.z += s * v.z;
    }
}

/// `s v`.
#[cube]
#[inline(always)]
pub fn scaled<F: Float>(s: F, v: V3<F>, #[comptime] dim: u32) -> V3<F> {
    let mut z = F::new(0.0);
    if dim == 3 {
        z = s * v.z;
    }
    V3::<F> {
        x: s * v.x,
        y: s * v.y,
        z,
    }
}

impl V3<f64> {
    /// From the first `D` components of a host vector.
    #[inline(always)]
    pub fn of<const D: usize>(v: &[f64; D]) -> Self {
        V3 {
            x: v[0],
            y: v[1],
            z: if D == 3 { v[D - 1] } else { 0.0 },
        }
    }

    /// The first `D` components.
    #[inline(always)]
    pub fn to<const D: usize>(self) -> [f64; D] {
        std::array::from_fn(|k| [self.x, self.y, self.z][k])
    }
}
