//! The Adami et al. (2012) wall interaction (PHYSICS.md §6): a dummy wall particle gathers
//! from its fluid neighbours the sums that give its pressure (extrapolated with the
//! acceleration `g - a_w`), and the Shepard mean fluid velocity that gives its no-slip
//! mirror velocity `2 v_w - <v_f>`.
//!
//! Walls never attract in free-surface flows: each neighbour's extrapolated pressure is
//! clamped at zero before it is averaged (GPUSPH's order: one fluid particle in tension
//! cannot lower the wall's pressure below what its other neighbours give). A fluid particle's
//! own pressure stays in its wall pairs: there it balances the same pressure's pull towards
//! its fluid neighbours (the two halves of a truncated-kernel sum), and leaving it out pushes
//! a particle in tension off the wall (SPHERIC Test 2 then tore its run-up off the far wall
//! and stopped at 0.87 s). In closed boxes negative pressures are legitimate and nothing is
//! clamped, but a wall's pressure never falls below the suction floor, the pressure of the
//! least density the run allows (`suction_floor`), so that its density stays positive.
//!
//! With several fluids, a wall shows each fluid the pressure extrapolated from that fluid's
//! particles alone (the sums `of_fluid`), beside the one from all of them that it stores and
//! writes. The wall then mirrors each fluid to itself and carries no pressure from one fluid
//! to another: where a water particle in tension sits beside a corner, a wall extrapolated
//! from both fluids read -16 Pa beside air at 4.8 Pa, and pulled the air into the wall. Each
//! fluid's hydrostatic head already enters through its own `rho_f (g - a_w) . r_wf`, so at
//! rest the two forms agree.

use crate::codes::FLUID;
use crate::eos::{Eos, cole_pressure};
use crate::kernel::wendland_w;
use crate::math::Real;
use crate::vector::{V3, add_scaled, dot, zero};
use crate::wall::{adami_numerator, adami_pressure, mirrored_velocity};
use cubecl::prelude::*;

/// `sum (p_f + rho_f (g - a_w) . r_wf) W`, `sum W` and `sum v_f W`.
#[derive(CubeType, CubeTypeMut, Clone, Copy, Debug, PartialEq)]
pub struct WallSums<F: Float> {
    pub numerator: F,
    pub weight: F,
    pub velocity: V3<F>,
}

#[cube]
#[inline(always)]
pub fn wall_sums<F: Float>() -> WallSums<F> {
    WallSums::<F> {
        numerator: F::new(0.0),
        weight: F::new(0.0),
        velocity: zero::<F>(),
    }
}

/// The fluid filter of sums over the particles of every fluid.
pub const ANY_FLUID: u32 = u32::MAX;

/// Neighbour `b`'s contribution to a wall particle's sums (fluid neighbours of fluid
/// `of_fluid` only, or of any with [`ANY_FLUID`]); `accel` is `g - a_w`; `clamp` (1) keeps
/// the contribution's pressure non-negative.
#[cube]
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn wall_pair<F: Real>(
    s: &mut WallSums<F>,
    kind_b: u32,
    fluid_b: u32,
    of_fluid: u32,
    p_b: F,
    rho_b: F,
    v_b: V3<F>,
    r: V3<F>,
    r2: F,
    accel: V3<F>,
    h: F,
    w_norm: F,
    clamp: u32,
    #[comptime] dim: u32,
) {
    if kind_b == FLUID && (of_fluid == ANY_FLUID || fluid_b == of_fluid) {
        let w = wendland_w::<F>(F::sqrt_of(r2) / h, w_norm);
        let mut part = adami_numerator::<F>(p_b, rho_b, dot::<F>(accel, r, dim), w);
        if clamp == 1u32 && part < F::new(0.0) {
            part = F::new(0.0);
        }
        s.numerator += part;
        s.weight += w;
        add_scaled::<F>(&mut s.velocity, w, v_b, dim);
    }
}

/// The wall's pressure from its sums, not below `floor`.
#[cube]
#[inline(always)]
pub fn wall_pressure<F: Float>(s: &WallSums<F>, floor: F) -> F {
    adami_pressure::<F>(s.numerator, s.weight, floor)
}

/// The lowest pressure a wall of fluid `eos` may take: 0 when clamped, else the pressure at
/// `min_density_ratio` times the rest density (the least density the run allows).
#[cube]
#[inline(always)]
pub fn suction_floor<F: Real>(eos: &Eos<F>, clamp: u32, min_density_ratio: F) -> F {
    let mut floor = F::new(0.0);
    if clamp == 0u32 {
        floor = cole_pressure::<F>(
            min_density_ratio * eos.rho0,
            eos.rho0,
            eos.stiffness,
            eos.gamma,
        );
    }
    floor
}

/// The wall's no-slip mirror velocity from its own velocity `v_w` and its sums.
#[cube]
#[inline(always)]
pub fn wall_mirror_velocity<F: Float>(s: &WallSums<F>, v_w: V3<F>, #[comptime] dim: u32) -> V3<F> {
    let mut z = F::new(0.0);
    if dim == 3 {
        z = mirrored_velocity::<F>(v_w.z, s.velocity.z, s.weight);
    }
    V3::<F> {
        x: mirrored_velocity::<F>(v_w.x, s.velocity.x, s.weight),
        y: mirrored_velocity::<F>(v_w.y, s.velocity.y, s.weight),
        z,
    }
}
