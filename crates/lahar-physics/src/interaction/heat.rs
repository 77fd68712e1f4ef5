//! Heat conduction (PHYSICS.md §3, the paper's equation 4) and the thermal walls (§6), one
//! more output of the force interaction: `rho_a cp_a dT_a/dt` is Cleary and Monaghan's
//! form of `div(k grad T)`, the Morris Laplacian with the harmonic mean of the
//! conductivities (`pair::morris_laplacian`), so that heat flows from hot to cold and the
//! pair terms cancel in pairs: between fluid particles `sum m cp T` is conserved to rounding.
//!
//! A wall particle `b` shows fluid particle `a` the temperature its condition implies, pair
//! by pair, along the wall's normal `n_b` (into the fluid), with `a` at
//! `front = r_ab . n_b - depth_b` ahead of the face and `b` at `depth_b` behind it. Each is
//! exact for a linear
//! profile across the wall, as the steady state of conduction through a slab is:
//! - `ADIABATIC`: `T_b = T_a`, no flux. The pair adds nothing, so walls exchange no heat and
//!   the fluid's energy is conserved exactly (a Shepard-mirrored temperature would be
//!   adiabatic only to the accuracy of its average).
//! - `ISOTHERMAL` at `T_w` (the wall particle's `temperature`): the line through `T_a` at `a`
//!   and `T_w` on the face, `T_a - T_b = (T_a - T_w)(1 + depth_b / front)` (Morris et al. 1997's
//!   no-slip extrapolation, for temperature). The Adami form `2 T_w - <T_f>` puts `T_w` at
//!   the wall particle, not on the face, unless the fluid's Shepard mean sits at its mirror
//!   point; it does not near a corner or at the first layer, and the slab's steady profile
//!   would not be linear. `front` is held at `h / 4` or more, so that a particle pushed
//!   against the face does not see an unbounded gradient (the first fluid layer lies at dp/2,
//!   above h/4 for every h/dp up to 2).
//! - `HEAT_FLUX` `q` (W/m^2 into the fluid, the wall's `wall_heat_flux`): the ghost with the
//!   gradient `-q / k_a` along `n_b`, `T_a - T_b = -q (r_ab . n_b) / k_a`. Summed over a
//!   flat wall's half space, `sum_a sum_b V_a V_b 2 q (r_ab . n_b)(-F_ab)` is `q` per unit
//!   area when the kernel's second moment is one (`int r (x) grad W dV = -I`), which the
//!   measured normalisation makes it.
//!
//! A wall lends `a` its own conductivity (as it lends its viscosity), so a pair's harmonic
//! mean is `k_a`.

use super::WALL_NEIGHBOUR;
use super::force::{ForceConsts, ForcePoint, ForceSums};
use crate::codes::{HEAT_FLUX, ISOTHERMAL};
use crate::pair;
use crate::vector::{V3, add_scaled, dot};
use cubecl::prelude::*;

/// `T_a - T_b` as wall particle `b` shows it to fluid particle `a` at `r = x_a - x_b`; `h`
/// the smoothing length.
#[cube]
#[inline(always)]
pub fn wall_temperature_difference<F: Float>(
    a: &ForcePoint<F>,
    b: &ForcePoint<F>,
    r: V3<F>,
    h: F,
    #[comptime] dim: u32,
) -> F {
    let along = dot::<F>(r, b.normal, dim);
    let mut d = F::new(0.0);
    if b.thermal == ISOTHERMAL {
        let front = F::max(along - b.depth, F::new(0.25) * h);
        d = (a.t - b.t) * (F::new(1.0) + b.depth / front);
    } else if b.thermal == HEAT_FLUX {
        d = F::new(0.0) - b.q * along / a.k;
    }
    d
}

/// Neighbour `b`'s share of fluid particle `a`'s `rho_a cp_a dT_a / dt` over `rho_a`, that
/// is of `cp_a dT_a/dt`; `rel` is what `b` is to `a` (`interaction::relation`), `m_b` and
/// `rho_b` as the force interaction sees them, `fab` the kernel's `F_ab`.
#[cube]
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn heat_pair<F: Float>(
    s: &mut ForceSums<F>,
    a: &ForcePoint<F>,
    b: &ForcePoint<F>,
    rel: u32,
    m_b: F,
    rho_b: F,
    r: V3<F>,
    fab: F,
    h: F,
    #[comptime] dim: u32,
) {
    let mut k_b = b.k;
    let mut difference = a.t - b.t;
    if rel == WALL_NEIGHBOUR {
        k_b = a.k;
        difference = wall_temperature_difference::<F>(a, b, r, h, dim);
    }
    s.heat += pair::morris_laplacian::<F>(m_b, a.k, k_b, a.rho, rho_b, fab) * difference;
}

/// The Boussinesq buoyancy of a fluid particle at temperature `t`, added to its external
/// acceleration: `-beta (T - T_ref) g`, with `beta` its fluid's expansion (zero where the
/// case does not take the Boussinesq form) and `g` gravity, which then acts through this
/// term alone (the uniform `rho0 g` is absorbed in the pressure).
#[cube]
#[inline(always)]
pub fn buoyancy<F: Float>(s: &mut ForceSums<F>, t: F, k: &ForceConsts<F>, #[comptime] dim: u32) {
    let lift = F::new(0.0) - k.expansion * (t - k.reference_temperature);
    add_scaled::<F>(&mut s.external, lift, k.gravity, dim);
}

/// `dT/dt` of a fluid particle of specific heat `cp` from its sums.
#[cube]
#[inline(always)]
pub fn temperature_rate<F: Float>(s: &ForceSums<F>, cp: F) -> F {
    s.heat / cp
}
