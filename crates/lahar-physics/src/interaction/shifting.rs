//! Particle shifting (Sun et al. 2017, delta-plus-SPH): after each step a fluid particle moves
//! by `dr = -4 h U dt sum_b V_b (1 + R (W_ab / W(dp))^4) grad W_ab` (their
//! `-CFL Ma (2h)^2 sum ...` with `CFL Ma = U dt / h`), towards where its neighbours are
//! sparser, and the fields it carries follow to first order (`rho += dr . grad rho`,
//! `T += dr . grad T`, `v += (grad v) dr`): a particle shifted across a temperature gradient
//! takes the temperature of where it lands, as it does the density. The `R` term keeps pairs from closing in (tensile instability). Walls
//! count in the shift, so a particle is never shifted towards one.
//!
//! Only particles inside the fluid shift. A particle is in the surface zone where its own fluid's
//! kernel moment `M = sum_b V_b (-F_ab) r_ab (x) r_ab` (neighbours of the same fluid only, so an
//! interface with another fluid is a surface too) is short: `min(n . M n, tr M / dim)` below
//! [`SURFACE_MOMENT`], `n` the normal of its fluid's kernel sum (the trace alone where there is no
//! normal). It is the Rayleigh-quotient form of the eigenvalue test of Marrone et al. (2010) that
//! Sun et al. use. On a 2-D lattice at 1.3 dp with the plain kernel it gives 0.974 inside, 0.90 one
//! row below a free surface, 0.75 beside a missing neighbour, 0.49 in the top row and on a wall;
//! runs use the normalised kernel (`Model::kernel`), on which the inside reads about 1. In the
//! surface zone nothing shifts, except at an interface between fluids, where other fluids give
//! at least [`INTERFACE_SHARE`] of the whole moment and the trace over every neighbour (its
//! own fluid, the others, walls) is whole: there the shift keeps its part across its
//! own fluid's normal (`n` above), along the interface, so no particle is carried into the
//! other fluid. Measured on `rayleigh_taylor` at h = 1.3 dp, where its mode grows too slowly in
//! every variant (at the case's 1.6 dp it grows at the linear rate without shifting):
//! at dp 0.02, inviscid, from an amplitude of 0.0215, after 1.5 s 0.0509 without shifting,
//! 0.0600 shifting inside each fluid alone, 0.0749 with the interface rule (theory 0.081); at
//! the shipped dp 0.01 the fitted rate 0.72 /s without shifting, 0.78 /s at `U = 0.2` m/s
//! with a sine part of 1.5 % (shifting breaks the mirror symmetry), and at the default
//! `c0 / 10` the mode stalled at 0.03 (theory 1.25 /s). Measured in `hydrostatic_2d` (10 s at `U = c0 / 10`; layer
//! error, time-mean flow in sqrt(g H), kinetic energy over the last second; 0.66 %, 0.12 %,
//! 0.030 J without shifting): Sun's rule, the shift's part along the surface kept in the zone,
//! stirred still water (7.1 %, 9.2 %, 0.94 J); this rule 2.3 %, 2.0 %, 0.28 J, and at
//! `U = 0.05` m/s 0.79 %, 0.27 %, 0.0027 J. With walls in the moment, so that particles on walls
//! shift too, 12 particles leaked through the floor within 10 s at `U = 0.05` m/s.
//!
//! The pair sums are taken at a unit `U dt`; [`shift`] scales by `4 h`, and the integrator
//! multiplies the shift and its carried changes (linear in `dr`) by `U dt`.

use super::gradient::{GradientSums, gradient_pair, gradient_sums};
use super::{OTHER_FLUID, SAME_FLUID, WALL_NEIGHBOUR, in_support, relation};
use crate::kernel::{wendland_f, wendland_w};
use crate::math::Real;
use crate::matrix::{row_times, symmetric};
use crate::vector::{V3, add_scaled, dot, scaled, zero};
use cubecl::prelude::*;

/// `R` of the anti-clustering term `R (W_ab / W(dp))^4` (Sun et al. 2017).
pub const ANTI_CLUSTERING: f32 = 0.2;
/// Below this kernel moment along its surface normal a particle is in the surface zone.
pub const SURFACE_MOMENT: f32 = 0.7;
/// The least share of the whole moment from other fluids that makes a particle of the
/// surface zone one at an interface: well inside the first two rows on either side of a flat
/// interface (about 0.5 and 0.1 on the lattice), so that no such particle sits at the bar.
pub const INTERFACE_SHARE: f32 = 0.05;

/// The sums a particle's shift and its carried fields' gradients take.
#[derive(CubeType, CubeTypeMut, Clone, Copy, Debug, PartialEq)]
pub struct ShiftSums<F: Float> {
    /// `sum_b V_b (1 + R (W_ab / W(dp))^4) grad W_ab`.
    pub shift: V3<F>,
    /// `sum_b V_b grad W_ab` over the particle's own fluid (the normal of its kernel sum).
    pub first: V3<F>,
    /// `sum_b V_b (rho_b - rho_a) grad W_ab` over the particle's own fluid.
    pub density: V3<F>,
    /// `sum_b V_b (T_b - T_a) grad W_ab` over the particle's own fluid.
    pub temperature: V3<F>,
    /// The velocity-gradient interaction's sums over its own fluid: the uncorrected velocity
    /// gradient and the kernel moment `M` (`interaction::gradient`).
    pub velocity: GradientSums<F>,
    /// `tr M` over the neighbours of other fluids: zero in a case of one fluid.
    pub others_moment: F,
    /// `tr M` over the wall neighbours: with the fluids', whole at an interface that meets a
    /// wall.
    pub walls_moment: F,
}

#[cube]
#[inline(always)]
pub fn shift_sums<F: Float>() -> ShiftSums<F> {
    ShiftSums::<F> {
        shift: zero::<F>(),
        first: zero::<F>(),
        density: zero::<F>(),
        temperature: zero::<F>(),
        velocity: gradient_sums::<F>(),
        others_moment: F::new(0.0),
        walls_moment: F::new(0.0),
    }
}

/// The constants of the shifting interaction: the kernel's, and `W(dp)`.
#[derive(CubeType, CubeTypeMut, Clone, Copy, Debug)]
pub struct ShiftConsts<F: Float> {
    pub h: F,
    pub support2: F,
    pub w_norm: F,
    pub f_norm: F,
    pub w_dp: F,
}

/// Neighbour `b`'s contribution to fluid particle `a`'s sums: `vol_b = m_b / rho_b`.
#[cube]
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn shift_pair<F: Real>(
    s: &mut ShiftSums<F>,
    fluid_a: u32,
    rho_a: F,
    t_a: F,
    v_a: V3<F>,
    kind_b: u32,
    fluid_b: u32,
    rho_b: F,
    t_b: F,
    v_b: V3<F>,
    vol_b: F,
    r: V3<F>,
    r2: F,
    k: &ShiftConsts<F>,
    #[comptime] dim: u32,
) {
    if in_support::<F>(r2, k.support2) {
        let q = F::sqrt_of(r2) / k.h;
        let w = wendland_w::<F>(q, k.w_norm);
        let vf = vol_b * wendland_f::<F>(q, k.f_norm);
        let ratio = w / k.w_dp;
        let ratio2 = ratio * ratio;
        let anti = F::new(1.0) + F::new(ANTI_CLUSTERING) * ratio2 * ratio2;
        add_scaled::<F>(&mut s.shift, vf * anti, r, dim);
        let rel = relation(fluid_a, kind_b, fluid_b);
        if rel == OTHER_FLUID {
            s.others_moment -= vf * r2;
        }
        if rel == WALL_NEIGHBOUR {
            s.walls_moment -= vf * r2;
        }
        if rel == SAME_FLUID {
            add_scaled::<F>(&mut s.first, vf, r, dim);
            add_scaled::<F>(&mut s.density, vf * (rho_b - rho_a), r, dim);
            add_scaled::<F>(&mut s.temperature, vf * (t_b - t_a), r, dim);
            gradient_pair::<F>(
                &mut s.velocity,
                v_a,
                v_b,
                vol_b,
                r,
                r2,
                k.support2,
                k.h,
                k.f_norm,
                dim,
            );
        }
    }
}

/// `tr M` of the particle's own fluid.
#[cube]
#[inline(always)]
fn own_trace<F: Real>(s: &ShiftSums<F>, #[comptime] dim: u32) -> F {
    let m = symmetric::<F>(&s.velocity.moment, dim);
    let mut trace = m.x.x + m.y.y;
    if dim == 3 {
        trace += m.z.z;
    }
    trace
}

/// The least of the kernel moment along the particle's surface normal and its mean, `tr M / dim`
/// (the mean alone without a normal).
#[cube]
#[inline(always)]
pub fn surface_moment<F: Real>(s: &ShiftSums<F>, #[comptime] dim: u32) -> F {
    let m = symmetric::<F>(&s.velocity.moment, dim);
    let mut least = own_trace::<F>(s, dim) / F::new(dim as f32);
    let g2 = dot::<F>(s.first, s.first, dim);
    if g2 > F::new(0.0) {
        let mut mg = zero::<F>();
        row_times::<F>(&mut mg, s.first, &m, dim);
        least = F::min(least, dot::<F>(mg, s.first, dim) / g2);
    }
    least
}

/// The shift `dr` per unit `U dt` from the sums: the whole of it inside the fluid; at an
/// interface with another fluid (its own fluid's moment short, every fluid's whole) its part
/// along the interface, across the normal of its own fluid's kernel sum, so that it never
/// carries a particle into the other fluid; none at a free surface or beside a wall.
#[cube]
#[inline(always)]
pub fn shift<F: Real>(s: &ShiftSums<F>, h: F, #[comptime] dim: u32) -> V3<F> {
    let mut dr = zero::<F>();
    let whole = F::new(SURFACE_MOMENT);
    if surface_moment::<F>(s, dim) >= whole {
        dr = scaled::<F>(F::new(-4.0) * h, s.shift, dim);
    } else {
        let g2 = dot::<F>(s.first, s.first, dim);
        let d = F::new(dim as f32);
        let every = own_trace::<F>(s, dim) + s.others_moment + s.walls_moment;
        if s.others_moment >= F::new(INTERFACE_SHARE) * d && every >= whole * d && g2 > F::new(0.0)
        {
            let full = scaled::<F>(F::new(-4.0) * h, s.shift, dim);
            let normal = dot::<F>(full, s.first, dim) / g2;
            dr = full;
            add_scaled::<F>(&mut dr, -normal, s.first, dim);
        }
    }
    dr
}

/// The first-order change of a carried scalar along `dr`, `dr . grad f`, from its gradient
/// sum (`ShiftSums::density` or `ShiftSums::temperature`).
#[cube]
#[inline(always)]
pub fn carried_scalar<F: Float>(gradient: V3<F>, dr: V3<F>, #[comptime] dim: u32) -> F {
    dot::<F>(dr, gradient, dim)
}

/// The first-order change of the velocity along `dr`: `(grad v) dr`.
#[cube]
#[inline(always)]
pub fn carried_velocity<F: Float>(s: &ShiftSums<F>, dr: V3<F>, #[comptime] dim: u32) -> V3<F> {
    let mut z = F::new(0.0);
    if dim == 3 {
        z = dot::<F>(s.velocity.gradient.z, dr, dim);
    }
    V3::<F> {
        x: dot::<F>(s.velocity.gradient.x, dr, dim),
        y: dot::<F>(s.velocity.gradient.y, dr, dim),
        z,
    }
}
