//! Viscosity pass (PHYSICS.md §4): each fluid particle's effective viscosity `mu_eff` from its
//! fluid's rheology at its temperature and, for shear-dependent fluids, the shear rate of its
//! corrected velocity gradient (`lahar_physics::interaction::gradient`); where the case
//! conducts heat, also its conductivity and specific heat at its temperature.

use crate::model::Model;
use crate::neighbours::NeighbourList;
use crate::particles::{Heat, Kind};
use crate::passes::gather::{HostParticles, Walker};
use lahar_physics::interaction::gradient::{
    gradient_pair, gradient_sums, shear_rate_of, velocity_gradient,
};
use lahar_physics::interaction::in_support;
use lahar_physics::matrix::M3;
use lahar_physics::vector::V3;
use rayon::prelude::*;

/// Corrected velocity gradient `(grad v)_ij = dv_i/dx_j` of fluid particle `a`.
#[inline(always)]
fn gradient_of<const D: usize>(
    model: &Model<D>,
    walker: &Walker<D>,
    particles: &HostParticles<D>,
    nl: &NeighbourList,
    a: usize,
) -> M3<f64> {
    let k = model.kernel;
    let support2 = k.support2();
    let v_a = V3::of(&particles.v[a]);
    let mut s = gradient_sums();
    for (b, r, r2) in walker.listed(nl, a) {
        if !in_support(r2, support2) {
            // Cut before loading (and dividing): beyond the support a particle adds nothing.
            continue;
        }
        gradient_pair(
            &mut s,
            v_a,
            particles.viscous_velocity(b),
            particles.m[b] / particles.rho[b],
            r,
            r2,
            support2,
            k.h,
            k.f_norm,
            D as u32,
        );
    }
    velocity_gradient(&s, D as u32)
}

/// The corrected velocity gradient of fluid particle `a` (tests, diagnostics).
pub fn velocity_gradient_of<const D: usize>(
    model: &Model<D>,
    nl: &NeighbourList,
    a: usize,
) -> M3<f64> {
    gradient_of(model, &Walker::of(model), &HostParticles::of(model), nl, a)
}

/// Writes `viscosity` (and `shear_rate`, when registered) of every fluid particle.
pub fn run<const D: usize>(model: &mut Model<D>, nl: &NeighbourList) {
    let c = model.particles.core;
    let mut mu = model.particles.fields.take(c.mu);
    let mut gd = model
        .particles
        .shear_rate
        .map(|id| model.particles.fields.take(id));
    {
        let m: &Model<D> = model;
        let f = &m.particles.fields;
        let (kind, fluid, t) = (f.ints(c.kind), f.ints(c.fluid), f.scalar(c.t));
        let viscosity_at =
            |a: usize, gd: f64| m.fluids[fluid[a] as usize].rheology.viscosity(gd, t[a]);
        match gd.as_mut() {
            Some(gd) => {
                let walker = Walker::of(m);
                let particles = HostParticles::of(m);
                mu.par_iter_mut()
                    .zip(gd.par_iter_mut())
                    .enumerate()
                    .for_each(|(a, (mu, gd))| {
                        if kind[a] == Kind::FLUID {
                            // A Newtonian fluid beside a non-Newtonian one needs no gradient.
                            if m.fluids[fluid[a] as usize].rheology.needs_shear_rate() {
                                let g = gradient_of(m, &walker, &particles, nl, a);
                                *gd = shear_rate_of(&g, D as u32);
                            }
                            *mu = viscosity_at(a, *gd);
                        }
                    })
            }
            None => mu.par_iter_mut().enumerate().for_each(|(a, mu)| {
                if kind[a] == Kind::FLUID {
                    *mu = viscosity_at(a, 0.0);
                }
            }),
        }
    }
    model.particles.fields.restore(c.mu, mu);
    if let (Some(id), Some(gd)) = (model.particles.shear_rate, gd) {
        model.particles.fields.restore(id, gd);
    }
    if let Some(heat) = model.particles.heat {
        heat_properties(model, heat);
    }
}

/// Writes `conductivity` and `specific_heat` of every fluid particle at its temperature, and
/// zero for every wall particle, which lends each fluid neighbour its own
/// (`interaction::heat`): written for every particle, they need nothing of the state they
/// replace, such as a restart's particle order.
pub fn heat_properties<const D: usize>(model: &mut Model<D>, heat: Heat) {
    let c = model.particles.core;
    let f = &mut model.particles.fields;
    let (mut k, mut cp) = (f.take(heat.conductivity), f.take(heat.specific_heat));
    let (kind, fluid, t) = (f.ints(c.kind), f.ints(c.fluid), f.scalar(c.t));
    k.par_iter_mut()
        .zip(cp.par_iter_mut())
        .enumerate()
        .for_each(|(a, (k, cp))| {
            (*k, *cp) = if kind[a] == Kind::FLUID {
                model.fluids[fluid[a] as usize].heat_properties(t[a])
            } else {
                (0.0, 0.0)
            };
        });
    f.restore(heat.conductivity, k);
    f.restore(heat.specific_heat, cp);
}
