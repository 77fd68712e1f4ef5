//! The sampling interaction (PHYSICS.md §7): the Shepard sums of the fluid particles in reach
//! of a point (a probe or a gauge sample), `sum V W`, `sum p V W` and `sum v V W`, with the
//! pressure of each particle's current density carried to the sensor along the hydrostatic
//! gradient, as the wall treatment extrapolates it (`p_b + rho_b (g - a_w) . (x_s - x_b)`,
//! PHYSICS.md §6, for a fixed sensor): a sensor on a wall face reads the pressure at the face
//! although the kernel is centred inside the fluid, where the fluid fraction is a fair test
//! of wetness. The walls' share of the kernel, `sum_w V W`, is summed too: near a wall or in
//! a corner the fluid can fill only the rest, and wetness is the fluid's share of that rest.

use crate::codes::FLUID;
use crate::kernel::wendland_w;
use crate::math::Real;
use crate::vector::{V3, add_scaled, dot, zero};
use crate::wall::adami_numerator;
use cubecl::prelude::*;

#[derive(CubeType, CubeTypeMut, Clone, Copy, Debug, PartialEq)]
pub struct SampleSums<F: Float> {
    pub weight: F,
    pub wall: F,
    pub pressure: F,
    pub velocity: V3<F>,
}

#[cube]
#[inline(always)]
pub fn sample_sums<F: Float>() -> SampleSums<F> {
    SampleSums::<F> {
        weight: F::new(0.0),
        wall: F::new(0.0),
        pressure: F::new(0.0),
        velocity: zero::<F>(),
    }
}

/// Neighbour `b`'s contribution to a point's sums (a wall particle adds its volume's weight
/// only); `p_b` is the pressure of its density now (its fluid's equation of state at its rest
/// density, which each backend takes at its temperature in f64), `reach` the vector from `b`
/// to the sensor and `accel` the external acceleration.
#[cube]
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn sample_pair<F: Real>(
    s: &mut SampleSums<F>,
    kind_b: u32,
    m_b: F,
    rho_b: F,
    p_b: F,
    v_b: V3<F>,
    reach: V3<F>,
    accel: V3<F>,
    r2: F,
    h: F,
    w_norm: F,
    #[comptime] dim: u32,
) {
    let q = F::sqrt_of(r2) / h;
    if q < F::new(2.0) {
        let vw = m_b / rho_b * wendland_w::<F>(q, w_norm);
        if kind_b != FLUID {
            s.wall += vw;
        } else {
            s.weight += vw;
            s.pressure += adami_numerator::<F>(p_b, rho_b, dot::<F>(accel, reach, dim), vw);
            add_scaled::<F>(&mut s.velocity, vw, v_b, dim);
        }
    }
}
