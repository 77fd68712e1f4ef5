//! The force interaction (PHYSICS.md §3): a fluid particle's density rate (continuity and
//! density diffusion inside one fluid) and acceleration (pressure, Morris viscosity,
//! artificial viscosity, gravity and body force) and, in a case that conducts heat, its
//! temperature rate (`interaction::heat`), gathered term by term so that an instability can
//! be traced to the term that produced it.
//!
//! Several fluids (PHYSICS.md §7) take the number-density form of Grenier et al. (2009) and
//! Hu & Adams (2006), in rate form. Each particle's number density `sigma_a = rho_a / m_a`
//! (its inverse volume) evolves by `d sigma_a/dt = sum_b v_ab . grad_a W_ab` over every
//! neighbour of every fluid and the walls, that is `d rho_a/dt = m_a sum_b v_ab . grad_a W_ab`
//! (the continuity sum weighs each neighbour by `a`'s own mass, not `b`'s), and the pressure
//! term is `-(1/m_a) sum_b (P_a/sigma_a^2 + P_b/sigma_b^2) grad_a W_ab`, with Grenier's
//! repulsion between different fluids beside it (`pair::number_density_pressure`,
//! `pair::interface_repulsion`). Within one fluid of uniform mass both are the mass form.
//! Where the case asks (`interface_pressure`), a pair of different fluids shares its pressure
//! (Hu & Adams 2006): each side's pressure is weighted by `w = 2 rho_other / (rho_a + rho_b)`
//! in the pressure term and `a`'s continuity takes `w_a v_ab`, its velocity relative to the
//! pair's contact velocity, so that the pair's pressure work stays its internal energy's change
//! (`pair::interface_weight`). The Riemann form (Rezavand, Zhang & Hu 2020) takes those weights
//! of the impedances `rho c`, and adds to the pair's pressure the dissipation of the acoustic
//! Riemann solution where the pair approaches (`pair::riemann_dissipation`), `-2 Delta P /
//! (sigma_a sigma_b) F_ab / m_a` along `r_ab`. Its fluids share one sound speed, not one
//! stiffness.
//! Grenier and GPUSPH take `sigma` as the kernel sum over all neighbours and the density as
//! the same-fluid Shepard mass over a volume from continuity, `M / omega`; with a uniform
//! mass per fluid that density is `m_a / omega_a`, which this rate form carries as `m_a
//! sigma_a`. The rate form needs no second neighbour pass, and it keeps a free surface: a
//! summed `sigma` is deficient there (the kernel is cut), which would put the surface in
//! tension, so the summed form needs the whole domain filled with fluid. The Morris viscosity
//! and the artificial viscosity already weigh a neighbour by `m_b / (rho_a rho_b)`, a volume
//! over the home density, and are unchanged; density diffusion stays within one fluid.

use super::correction::corrected;
use super::heat::heat_pair;
use super::surface::{curvature_pair, surface_acceleration};
use super::{OTHER_FLUID, SAME_FLUID, WALL_NEIGHBOUR, in_support, relation};
use crate::codes::{RIEMANN_PRESSURE, SHARED_PRESSURE};
use crate::eos::cole_density;
use crate::kernel::wendland_f;
use crate::math::Real;
use crate::matrix::M3;
use crate::pair;
use crate::vector::{V3, add, add_scaled, dot, scaled, sub, zero};
use cubecl::prelude::*;

/// A particle as the force interaction reads it.
#[derive(CubeType, CubeTypeMut, Clone, Copy, Debug)]
pub struct ForcePoint<F: Float> {
    pub v: V3<F>,
    /// The velocity viscous terms see: its own, or a wall's mirror velocity.
    pub v_viscous: V3<F>,
    pub rho: F,
    pub p: F,
    pub m: F,
    pub mu: F,
    pub c: F,
    pub kind: u32,
    pub fluid: u32,
    /// A fluid particle's rest density (its fluid's `rho0`, at its temperature under the
    /// rest-density form of thermal expansion), a wall's the `rho0` of the fluid it was built
    /// with; loaded only where fluid particles' rest densities differ ([`wall_seen_by`]),
    /// else zero.
    pub rho0: F,
    /// A wall particle's unit normal into the fluid and how far it lies behind its face (zero
    /// for a fluid particle, and where the interaction reads neither: no wall-normal
    /// dissipation, no heat).
    pub normal: V3<F>,
    pub depth: F,
    /// Temperature and conductivity (zero where the case conducts no heat); a wall's thermal
    /// condition (`codes::ADIABATIC`, ...) and the flux it gives (`interaction::heat`).
    pub t: F,
    pub k: F,
    pub thermal: u32,
    pub q: F,
    /// The colour gradient toward the interface partner of the particle's fluid (zero where
    /// the case has no surface tension, and for walls: `interaction::surface`).
    pub colour: V3<F>,
}

/// The constants of the interaction for a particle of one fluid. Flags are 0 or 1.
#[derive(CubeType, CubeTypeMut, Clone, Copy, Debug)]
pub struct ForceConsts<F: Float> {
    pub h: F,
    pub f_norm: F,
    /// `(2h)^2`, computed as `4 h h`.
    pub support2: F,
    /// `h h`.
    pub h2: F,
    pub diffusion: u32,
    pub hydrostatic: u32,
    /// `delta h c0` of the particle's fluid.
    pub delta_h_c0: F,
    pub rho0: F,
    pub c0: F,
    pub artificial: u32,
    /// `alpha h` of the artificial viscosity, and in pairs with walls.
    pub alpha_h: F,
    pub wall_alpha_h: F,
    /// Whether the artificial viscosity of a wall pair sees only the relative velocity along
    /// the wall's normal ([`wall_dissipated_velocity`]).
    pub wall_normal: u32,
    /// Gravity alone: hydrostatic equilibrium follows it, a body force drives flow instead.
    pub gravity: V3<F>,
    /// Whether fluid particles' rest densities differ, between fluids or with temperature
    /// (the rest-density form of thermal expansion): a wall then shows each fluid particle
    /// its pressure at that particle's rest density ([`wall_seen_by`]). Known when a kernel
    /// is compiled, so that a kernel of one rest density carries none of it.
    #[cube(comptime)]
    pub several_rest_densities: bool,
    /// The stiffness `B` and exponent `gamma` of the particle's fluid.
    pub stiffness: F,
    pub gamma: F,
    /// Whether kernel gradients are corrected (`interaction::correction`).
    pub correct: u32,
    /// Whether the sums take the kernel's moment ([`packing`]).
    pub measure: u32,
    /// Whether the case conducts heat: known when a kernel is compiled, so that a case
    /// without heat carries none of it.
    #[cube(comptime)]
    pub thermal: bool,
    /// The Boussinesq expansion `beta` of the particle's fluid (zero without that form,
    /// `interaction::heat::buoyancy`), its rest-density expansion `alpha` (zero without that
    /// form, `eos::rest_density`) and the temperature either is measured from.
    pub expansion: F,
    pub rest_expansion: F,
    pub reference_temperature: F,
    /// Whether continuity and the pressure term take the number-density form (several
    /// fluids; the module's header), 0 or 1, and the interface repulsion's `epsilon` there.
    pub number_density: u32,
    pub repulsion: F,
    /// The pressure a pair of different fluids takes: `codes::OWN_PRESSURE`,
    /// `SHARED_PRESSURE` (`pair::interface_weight`) or `RIEMANN_PRESSURE`
    /// (`pair::riemann_dissipation`).
    pub interface_pressure: u32,
    /// The pressure the pressure term and the interface repulsion measure from: zero, or in a
    /// box the fluid fills, the case's `[boundary] reference_pressure` ([`measured_pressure`]).
    pub reference_pressure: F,
    /// Whether a wall neighbour's `p` is the pressure it shows the home particle's fluid
    /// (`interaction::wall`, several fluids), 0 or 1: its stored density is then not the
    /// one of that pressure ([`wall_seen_by`]).
    pub fluid_walls: u32,
    /// Whether the case has surface tension (0 or 1), the interface partner of the particle's
    /// fluid (`surface::NO_PARTNER` for none) and the interface's sigma.
    pub surface: u32,
    pub partner: u32,
    pub sigma: F,
}

/// The terms of one particle's rates, summed over its neighbours.
#[derive(CubeType, CubeTypeMut, Clone, Copy, Debug, PartialEq)]
pub struct ForceSums<F: Float> {
    pub continuity: F,
    pub diffusion: F,
    pub pressure: V3<F>,
    pub viscous: V3<F>,
    pub artificial: V3<F>,
    pub external: V3<F>,
    /// `sum_b V_b (-F_ab) |x_ab|^2` and `sum_b V_b F_ab x_ab` (where measured): the trace of
    /// the kernel's moment matrix and the gradient of the kernel sum ([`packing`]).
    pub moment: F,
    pub first: V3<F>,
    /// `cp_a dT_a/dt` (`interaction::heat`).
    pub heat: F,
    /// The curvature sums and the surface-tension acceleration (`interaction::surface`).
    pub curvature: F,
    pub curvature_norm: F,
    pub surface: V3<F>,
}

/// Empty sums, with the external acceleration (gravity plus body force) every fluid particle
/// feels.
#[cube]
#[inline(always)]
pub fn force_sums<F: Float>(external: V3<F>) -> ForceSums<F> {
    ForceSums::<F> {
        continuity: F::new(0.0),
        diffusion: F::new(0.0),
        pressure: zero::<F>(),
        viscous: zero::<F>(),
        artificial: zero::<F>(),
        external,
        moment: F::new(0.0),
        first: zero::<F>(),
        heat: F::new(0.0),
        curvature: F::new(0.0),
        curvature_norm: F::new(0.0),
        surface: zero::<F>(),
    }
}

/// The constants of fluid particle `a` of rest density `rest` (`ForcePoint::rho0`) where rest
/// densities differ: its hydrostatic correction and density diffusion take its own rest
/// density and sound speed (`eos::rest_sound_speed`), so that a fluid at a uniform
/// temperature behaves as a fluid of its rest density. Its fluid's where they do not.
#[cube]
#[inline(always)]
pub fn at_rest_density<F: Real>(k: &mut ForceConsts<F>, rest: F) {
    if k.several_rest_densities {
        let ratio = F::sqrt_of(k.rho0 / rest);
        k.c0 *= ratio;
        k.delta_h_c0 *= ratio;
        k.rho0 = rest;
    }
}

/// The density and mass a wall particle `b` shows a fluid particle `a` of another rest
/// density than the fluid the wall was built with (another fluid, or the same at another
/// temperature under the rest-density form): its pressure at `a`'s density (`a`'s EOS at its
/// rest density, inverted) and the mass of its volume at that density, so that the wall's
/// volume and pressure are the same to every fluid particle. Its own values otherwise, but
/// for the density where the wall shows each fluid its own pressure (`fluid_walls`).
#[cube]
#[inline(always)]
pub fn wall_seen_by<F: Real>(a: &ForcePoint<F>, b: &ForcePoint<F>, k: &ForceConsts<F>) -> (F, F) {
    let mut rho = b.rho;
    let mut m = b.m;
    if k.fluid_walls == 1u32 || b.fluid != a.fluid || b.rho0 != a.rho0 {
        rho = cole_density::<F>(b.p, a.rho0, k.stiffness, k.gamma);
        m = b.m * (a.rho0 / b.rho0);
    }
    (rho, m)
}

/// A pressure as the pressure term takes it, from the reference pressure.
///
/// In a box the fluid fills, a uniform pressure pushes no part of the fluid, so the continuum
/// does not know its level; the symmetric pressure term does. Its sum of `P (1/sigma_a^2 +
/// 1/sigma_b^2) grad W_ab` over a particle's neighbours vanishes only on a regular lattice, so
/// a background pressure pulls every particle back towards the lattice it leaves and gives
/// the particles a stiffness against slow flow, and Grenier's repulsion, a fraction of that
/// term, grows with it too. Measured on the coarse `rayleigh_taylor` (dp 0.02, h = 1.6 dp,
/// a theory rate of 1.2491 /s): 1.2493 /s without a background, 1.1394 /s (-8.8 %) with
/// both fluids 10 Pa over it, 0.7203 /s (-42 %) 30 Pa over it, and 1.2498 /s 30 Pa over it
/// measured from a reference of 30 Pa. Where the fluid meets a free surface, the missing
/// neighbours stand for a pressure of zero in the same sum: measured from a reference they
/// would stand for minus it, so the case accepts one only in a box the fluid fills.
#[cube]
#[inline(always)]
pub fn measured_pressure<F: Float>(p: F, k: &ForceConsts<F>) -> F {
    p - k.reference_pressure
}

/// Neighbour `b`'s contribution to fluid particle `a`'s sums; `l_a` is `a`'s kernel-gradient
/// correction matrix (`interaction::correction`), unused where the case does not correct.
#[cube]
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn force_pair<F: Real>(
    s: &mut ForceSums<F>,
    a: &ForcePoint<F>,
    b: &ForcePoint<F>,
    l_a: &M3<F>,
    r: V3<F>,
    r2: F,
    k: &ForceConsts<F>,
    #[comptime] dim: u32,
) {
    if in_support::<F>(r2, k.support2) {
        let fab = wendland_f::<F>(F::sqrt_of(r2) / k.h, k.f_norm);
        let rel = relation(a.fluid, b.kind, b.fluid);
        let mut rho_b = b.rho;
        let mut m_b = b.m;
        if k.several_rest_densities && rel == WALL_NEIGHBOUR {
            let seen = wall_seen_by::<F>(a, b, k);
            rho_b = seen.0;
            m_b = seen.1;
        }
        // The kernel gradient `F_ab r_ab`, corrected by `a`'s matrix in fluid pairs.
        let mut dir = r;
        if k.correct == 1u32 && rel != WALL_NEIGHBOUR {
            dir = corrected::<F>(l_a, r, dim);
        }
        let v_ab = sub::<F>(a.v, b.v, dim);
        let v_dot_r = dot::<F>(v_ab, r, dim);
        let mut m_continuity = m_b;
        if k.number_density == 1u32 {
            m_continuity = a.m;
        }
        // A pair of different fluids that shares its pressure moves a's volume by a's velocity
        // relative to the pair's contact velocity, `w_a v_ab` (`pair::interface_weight`); the
        // Riemann solution weighs by impedances, and dissipates an approach.
        let mut w_a = F::new(1.0);
        let mut dissipation = F::new(0.0);
        if rel == OTHER_FLUID && k.interface_pressure == SHARED_PRESSURE {
            w_a = pair::interface_weight::<F>(a.rho, rho_b);
        }
        if rel == OTHER_FLUID && k.interface_pressure == RIEMANN_PRESSURE {
            let (z_a, z_b) = (a.rho * a.c, rho_b * b.c);
            w_a = pair::interface_weight::<F>(z_a, z_b);
            // `in_support` has excluded coincident particles.
            let approach = F::new(0.0) - v_dot_r / F::sqrt_of(r2);
            dissipation = pair::riemann_dissipation::<F>(z_a, z_b, a.rho, rho_b, approach);
        }
        s.continuity += pair::continuity::<F>(w_a * m_continuity, dot::<F>(v_ab, dir, dim), fab);
        if k.diffusion == 1u32 && rel == SAME_FLUID {
            let mut hydro = F::new(0.0);
            if k.hydrostatic == 1u32 {
                hydro = pair::hydrostatic_density_difference::<F>(
                    k.rho0,
                    dot::<F>(k.gravity, r, dim),
                    k.c0,
                );
            }
            // Between rest densities, what diffuses is each particle's density over its own
            // rest density, which is what its pressure follows: `(rho0_a + rho0_b) / 2 (rho_a
            // / rho0_a - rho_b / rho0_b)`, which is `rho_a - rho_b` less the term below. The
            // excess `rho - rho0` is not: at one pressure it differs by `(rho0_a - rho0_b)
            // (rho / rho0 - 1)`, so a background pressure made it a gradient to smooth. In the
            // lava lamp (20 Pa over hydrostatic, the lava's rest density 0.80 to 0.86 across
            // its layer) it pulled the lava's pressure 1.65 Pa below the oil's at the flat
            // interface within 10 s with conduction off, where a lamp without thermal
            // expansion holds 0.13 Pa; with this form 0.07 Pa at 5 s.
            if k.several_rest_densities {
                hydro += (a.rho0 - b.rho0) * (a.rho / a.rho0 + b.rho / b.rho0) * F::new(0.5);
            }
            s.diffusion +=
                pair::density_diffusion::<F>(k.delta_h_c0, a.rho, b.rho, hydro, b.m / b.rho, fab);
        }
        let (measured_a, measured_b) = (
            measured_pressure::<F>(a.p, k),
            measured_pressure::<F>(b.p, k),
        );
        let p_coef = if k.number_density == 1u32 {
            let sigma_a = a.rho / a.m;
            let sigma_b = rho_b / m_b;
            let p_a = w_a * measured_a;
            let p_b = (F::new(2.0) - w_a) * measured_b;
            let mut coef = pair::number_density_pressure::<F>(a.m, p_a, sigma_a, p_b, sigma_b, fab);
            if rel == OTHER_FLUID {
                // The dissipation in the pair's pressure `P*`, in `2 P* / (sigma_a sigma_b)`.
                coef -= F::new(2.0) * dissipation / (sigma_a * sigma_b) * fab / a.m;
                coef += pair::interface_repulsion::<F>(
                    k.repulsion,
                    a.m,
                    measured_a,
                    sigma_a,
                    measured_b,
                    sigma_b,
                    fab,
                );
            }
            coef
        } else {
            pair::pressure::<F>(m_b, measured_a, a.rho, measured_b, rho_b, fab)
        };
        add_scaled::<F>(&mut s.pressure, p_coef, dir, dim);
        // A wall lends the fluid particle its own viscosity and sound speed.
        let mut mu_b = b.mu;
        let mut c_b = b.c;
        if rel == WALL_NEIGHBOUR {
            mu_b = a.mu;
            c_b = a.c;
        }
        add_scaled::<F>(
            &mut s.viscous,
            pair::morris_laplacian::<F>(m_b, a.mu, mu_b, a.rho, rho_b, fab),
            sub::<F>(a.v, b.v_viscous, dim),
            dim,
        );
        if k.artificial == 1u32 {
            let mut alpha_h = k.alpha_h;
            let mut dissipated = v_dot_r;
            if rel == WALL_NEIGHBOUR {
                alpha_h = k.wall_alpha_h;
                if k.wall_normal == 1u32 && dot::<F>(r, b.normal, dim) > b.depth {
                    dissipated =
                        dot::<F>(wall_dissipated_velocity::<F>(v_ab, b.normal, dim), r, dim);
                }
            }
            let coef = pair::artificial_viscosity::<F>(
                alpha_h,
                F::new(0.5) * (a.c + c_b),
                F::new(0.5) * (a.rho + rho_b),
                m_b,
                dissipated,
                r2,
                k.h2,
                fab,
            );
            add_scaled::<F>(&mut s.artificial, coef, r, dim);
        }
        if k.thermal {
            heat_pair::<F>(s, a, b, rel, m_b, rho_b, r, fab, k.h, dim);
        }
        if k.surface == 1u32 {
            curvature_pair::<F>(
                s,
                a.colour,
                b.colour,
                rel == SAME_FLUID,
                rel == OTHER_FLUID && b.fluid == k.partner,
                m_b / rho_b,
                r,
                r2,
                fab,
                k.h,
                dim,
            );
        }
        if k.measure == 1u32 {
            let vf = m_b / rho_b * fab;
            s.moment -= vf * r2;
            add_scaled::<F>(&mut s.first, vf, r, dim);
        }
    }
}

/// The part of a fluid particle's velocity relative to a wall that the wall's artificial
/// viscosity damps where the case asks for the normal part only and the particle is in front
/// of the wall's face: `(v_ab . n) n`, `n` the wall's normal. Sliding along a wall is then
/// free of it (the Monaghan term on the whole `v_ab` is a friction on every surge over a
/// floor: it holds the SPHERIC Test 2 front back and strengthens its impact on P1), while an
/// approach to the wall is damped as before. Behind the face the wall damps the whole relative
/// velocity, so that it holds a particle that got into it (with the normal part alone, four
/// particles of SPHERIC Test 2 slid down inside a side wall and fell through the floor).
#[cube]
#[inline(always)]
pub fn wall_dissipated_velocity<F: Float>(v_ab: V3<F>, n: V3<F>, #[comptime] dim: u32) -> V3<F> {
    scaled::<F>(dot::<F>(v_ab, n, dim), n, dim)
}

/// Below this `|sum_b V_b grad W_ab| h` a particle's neighbourhood counts as complete. It is
/// below 0.015 for nine in ten fluid particles of settled still water in 2-D and 3-D; it
/// reaches 0.3-0.8 at a free surface, where the kernel is cut.
pub const COMPLETE_NEIGHBOURHOOD: f32 = 0.05;

/// How the kernel's gradient sees particle `a`'s neighbourhood: `(tr(M) / dim, 1)` with `M =
/// sum_b V_b (-F_ab) x_ab (x) x_ab` where the neighbourhood is complete (1 for a consistent
/// gradient), `(0, 0)` elsewhere; its mean over the fluid renormalises the kernel
/// (`KernelConsts::renormalised`).
#[cube]
#[inline(always)]
pub fn packing<F: Float>(s: &ForceSums<F>, h: F, #[comptime] dim: u32) -> (F, F) {
    let g = dot::<F>(s.first, s.first, dim);
    let limit = F::new(COMPLETE_NEIGHBOURHOOD) / h;
    let mut per_axis = F::new(0.5);
    if dim == 3 {
        per_axis = F::new(1.0) / F::new(3.0);
    }
    let mut out = (F::new(0.0), F::new(0.0));
    if g < limit * limit {
        out = (s.moment * per_axis, F::new(1.0));
    }
    out
}

/// The acceleration: pressure, viscous, artificial, external and surface-tension terms,
/// summed in that order.
#[cube]
#[inline(always)]
pub fn acceleration<F: Float>(s: &ForceSums<F>, #[comptime] dim: u32) -> V3<F> {
    let pv = add::<F>(s.pressure, s.viscous, dim);
    let pva = add::<F>(pv, s.artificial, dim);
    add::<F>(add::<F>(pva, s.external, dim), s.surface, dim)
}

/// Finishes fluid particle `a`'s sums after its neighbours: its surface-tension acceleration
/// where the case has surface tension (`interaction::surface`).
#[cube]
#[inline(always)]
pub fn finish<F: Real>(
    s: &mut ForceSums<F>,
    a: &ForcePoint<F>,
    k: &ForceConsts<F>,
    #[comptime] dim: u32,
) {
    if k.surface == 1u32 {
        surface_acceleration::<F>(s, a.colour, k.sigma, a.rho, k.h, dim);
    }
}

/// The density rate: continuity plus diffusion.
#[cube]
#[inline(always)]
pub fn density_rate<F: Float>(s: &ForceSums<F>) -> F {
    s.continuity + s.diffusion
}

impl ForceSums<f64> {
    /// Name and magnitude of each term, for diagnostics (conduction where `thermal`, surface
    /// tension where the case has it).
    pub fn named(&self, thermal: bool, surface: bool) -> Vec<(&'static str, f64)> {
        let n = |v: &V3<f64>| (v.x * v.x + v.y * v.y + v.z * v.z).sqrt();
        let mut out = vec![
            ("continuity", self.continuity.abs()),
            ("density diffusion", self.diffusion.abs()),
            ("pressure gradient", n(&self.pressure)),
            ("viscosity", n(&self.viscous)),
            ("artificial viscosity", n(&self.artificial)),
            ("gravity and body force", n(&self.external)),
        ];
        if surface {
            out.push(("surface tension", n(&self.surface)));
        }
        if thermal {
            out.push(("heat conduction", self.heat.abs()));
        }
        out
    }
}
