//! Surface tension between two fluids (PHYSICS.md §7), in the continuum-surface-force form of
//! Adami, Hu & Adams (2010), which holds at density ratios of 1:1000.
//!
//! Each fluid particle `a` whose fluid has an interface with a partner fluid carries the
//! gradient of its own fluid's colour (1 in its fluid, 0 in the partner):
//! `grad C_a = -(1/V_a) sum_{b in partner} (V_a^2 + V_b^2) / 2 grad_a W_ab`.
//! It points into `a`'s fluid. Of the force, each side of the interface takes the share
//! `2 rho_a / (rho_a + rho_p)` of the rest densities ([`tension_share`]): the inter-particle
//! density weighting of Hu & Adams (2006), which gives the heavy side of an interface of
//! 1:1000 all of the jump and the light side a thousandth, so that the force sits on the
//! particles that can carry it. It weights the force only. The normals and the threshold that
//! gives them read the gradient unweighted: weighted, the light side's gradient is a
//! thousandth of the heavy side's, falls below the threshold, and leaves the heavy side's
//! curvature one-sided (on particles in rings at R = 10 dp, at 1:1000, the force balance then
//! reads 1.147 sigma / R, with the light side's normals 1.097, at 20 dp 1.045). Where
//! `|grad C_a| h` exceeds [`NORMAL_THRESHOLD`], `a` has the unit normal
//! `n_a = grad C_a / |grad C_a|`; the curvature is the divergence of the normals over the
//! neighbours that have one (a partner's normal points into the partner, and counts reversed),
//! normalised by the kernel moment across the normal:
//! `kappa_a = (dim - 1) sum_b V_b (n_a - n_b) . grad_a W_ab / sum_b V_b (-F_ab) (r_ab^2 - (r_ab . n_a)^2)`,
//! positive where `a`'s fluid bulges out (a drop, from inside). The gradient of a unit normal
//! field lies across the normal (`(dim - 1) kappa` is its trace there), so the sum above reads
//! only the moment across it. Adami et al. divide by the whole moment `tr M` and multiply by
//! `dim`, which is exact only where `M` is isotropic: the neighbours that have normals lie in a
//! band along the interface, whose moment across the normal exceeds `tr M / dim`. On particles
//! in rings (a smooth interface, R = 10 to 40 dp) that form reads `kappa R` 1.30 to 1.33 at
//! every resolution; this one, the two sides' mean, 1.001 to 1.005 (`tests/physics/surface.rs`). The
//! force per volume is `share sigma kappa_a grad C_a`, so the acceleration is
//! `share sigma kappa_a grad C_a / rho_a`: it pushes into the convex fluid, and a drop of
//! radius `R` holds `sigma / R` (2-D) or `2 sigma / R` (3-D) more pressure than around it.

use super::force::ForceSums;
use super::in_support;
use crate::codes::FLUID;
use crate::kernel::wendland_f;
use crate::math::Real;
use crate::pair::interface_weight;
use crate::vector::{V3, add_scaled, dot, scaled, sub};
use cubecl::prelude::*;

/// `|grad C| h` from which a particle has an interface normal; further from the interface the
/// gradient's direction is noise. At 0.1 only the rows within about 1.5 dp of the interface
/// had normals, and on particles in rings they held 0.93 of the gradient's integral across it,
/// and so 0.93 of the jump; at this threshold the third row counts too and the integral is
/// whole (1.00 to 1.01).
pub const NORMAL_THRESHOLD: f32 = 0.02;

/// The share `2 rho_a / (rho_a + rho_p)` of an interface's tension that particles of rest
/// density `rho_a` take against a partner of rest density `rho_p`: 1 each at a density ratio of
/// 1, 2 and 0 in the limit of a heavy and a light fluid. It is the weight of the partner's side
/// of a pair that shares its pressure (`pair::interface_weight`).
pub fn tension_share(rho_a: f64, rho_p: f64) -> f64 {
    interface_weight::<f64>(rho_p, rho_a)
}

/// No partner fluid: the particle's fluid has no interface with surface tension.
pub const NO_PARTNER: u32 = 0xFFFF_FFFF;

/// Neighbour `b`'s contribution to fluid particle `a`'s colour gradient; `vol` is `m / rho`.
#[cube]
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn colour_pair<F: Real>(
    grad: &mut V3<F>,
    vol_a: F,
    partner: u32,
    vol_b: F,
    kind_b: u32,
    fluid_b: u32,
    r: V3<F>,
    r2: F,
    support2: F,
    h: F,
    f_norm: F,
    #[comptime] dim: u32,
) {
    if in_support::<F>(r2, support2) && kind_b == FLUID && fluid_b == partner {
        let fab = wendland_f::<F>(F::sqrt_of(r2) / h, f_norm);
        let w = (vol_a * vol_a + vol_b * vol_b) / (F::new(2.0) * vol_a);
        add_scaled::<F>(grad, F::new(0.0) - w * fab, r, dim);
    }
}

/// Whether a colour gradient is strong enough to give a normal.
#[cube]
#[inline(always)]
pub fn has_normal<F: Real>(grad: V3<F>, h: F, #[comptime] dim: u32) -> bool {
    let limit = F::new(NORMAL_THRESHOLD) / h;
    dot::<F>(grad, grad, dim) > limit * limit
}

/// The unit normal of a colour gradient that has one ([`has_normal`]).
#[cube]
#[inline(always)]
pub fn unit<F: Real>(grad: V3<F>, #[comptime] dim: u32) -> V3<F> {
    scaled::<F>(
        F::new(1.0) / F::sqrt_of(dot::<F>(grad, grad, dim)),
        grad,
        dim,
    )
}

/// The curvature sums of fluid particle `a` (`ForceSums::curvature` and `curvature_norm`),
/// to which neighbour `b` adds where both have normals: `b` of `a`'s fluid (`same`) with its normal, of the partner
/// with it reversed; nothing from other neighbours. `fab` is the kernel's `F_ab`, `vol_b` the
/// neighbour's volume.
#[cube]
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn curvature_pair<F: Real>(
    s: &mut ForceSums<F>,
    grad_a: V3<F>,
    grad_b: V3<F>,
    same: bool,
    partner: bool,
    vol_b: F,
    r: V3<F>,
    r2: F,
    fab: F,
    h: F,
    #[comptime] dim: u32,
) {
    if (same || partner) && has_normal::<F>(grad_a, h, dim) && has_normal::<F>(grad_b, h, dim) {
        let mut n_b = unit::<F>(grad_b, dim);
        if partner {
            n_b = scaled::<F>(F::new(-1.0), n_b, dim);
        }
        let n_a = unit::<F>(grad_a, dim);
        let dn = sub::<F>(n_a, n_b, dim);
        let along = dot::<F>(r, n_a, dim);
        s.curvature += vol_b * fab * dot::<F>(dn, r, dim);
        s.curvature_norm -= vol_b * fab * (r2 - along * along);
    }
}

/// Sets the surface-tension acceleration `sigma kappa grad C / rho` of a particle with
/// colour gradient `grad` from its curvature sums; zero without a normal or curvature. `sigma`
/// is the particle's share of the interface's tension ([`tension_share`]).
#[cube]
#[inline(always)]
pub fn surface_acceleration<F: Real>(
    s: &mut ForceSums<F>,
    grad: V3<F>,
    sigma: F,
    rho: F,
    h: F,
    #[comptime] dim: u32,
) {
    if s.curvature_norm > F::new(0.0) && has_normal::<F>(grad, h, dim) {
        let mut across = F::new(1.0);
        if dim == 3 {
            across = F::new(2.0);
        }
        let kappa = across * s.curvature / s.curvature_norm;
        s.surface = scaled::<F>(sigma * kappa / rho, grad, dim);
    }
}
