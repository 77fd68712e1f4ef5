//! Force pass (PHYSICS.md §3): for each fluid particle, the density rate and the acceleration
//! of `lahar_physics::interaction::force`, gathered over its neighbours in their canonical
//! order.

use crate::model::Model;
use crate::neighbours::NeighbourList;
use crate::particles::Kind;
use crate::passes::gather::{HostParticles, Walker, force_consts};
use lahar_physics::interaction::force::{
    ForceConsts, ForceSums, acceleration, at_rest_density, density_rate, finish, force_pair,
    force_sums, packing,
};
use lahar_physics::interaction::heat::{buoyancy, temperature_rate};
use lahar_physics::interaction::in_support;
use lahar_physics::vector::V3;
use rayon::prelude::*;

/// The terms of fluid particle `a`'s rates at the current state, in a case with `SEVERAL`
/// rest densities or one, `THERMAL` or not: constants the loop is compiled for.
#[inline(always)]
fn sums_of<const D: usize, const SEVERAL: bool, const THERMAL: bool>(
    walker: &Walker<D>,
    particles: &HostParticles<D>,
    consts: &ForceConsts<f64>,
    external: V3<f64>,
    nl: &NeighbourList,
    a: usize,
) -> ForceSums<f64> {
    let mut consts = ForceConsts {
        several_rest_densities: SEVERAL,
        thermal: THERMAL,
        ..*consts
    };
    let home = particles.force_point::<SEVERAL, THERMAL>(a);
    at_rest_density(&mut consts, home.rho0);
    let consts = &consts;
    let l_a = particles.correction(a, consts.correct == 1);
    let mut s = force_sums(external);
    if THERMAL {
        buoyancy(&mut s, home.t, consts, D as u32);
    }
    for (b, r, r2) in walker.listed(nl, a) {
        // Cut before loading: a listed particle beyond the support costs no loads.
        if in_support(r2, consts.support2) {
            let pb = particles.force_neighbour::<SEVERAL, THERMAL>(b, home.fluid);
            force_pair(&mut s, &home, &pb, &l_a, r, r2, consts, D as u32)
        }
    }
    finish(&mut s, &home, consts, D as u32);
    s
}

/// [`sums_of`] compiled for the case's one fluid or several, with heat or without.
#[inline(always)]
fn sums<const D: usize>(
    walker: &Walker<D>,
    particles: &HostParticles<D>,
    consts: &ForceConsts<f64>,
    external: V3<f64>,
    nl: &NeighbourList,
    a: usize,
) -> ForceSums<f64> {
    match (consts.several_rest_densities, consts.thermal) {
        (true, true) => sums_of::<D, true, true>(walker, particles, consts, external, nl, a),
        (true, false) => sums_of::<D, true, false>(walker, particles, consts, external, nl, a),
        (false, true) => sums_of::<D, false, true>(walker, particles, consts, external, nl, a),
        (false, false) => sums_of::<D, false, false>(walker, particles, consts, external, nl, a),
    }
}

/// The terms of fluid particle `a` at the current state (diagnostics).
pub fn particle_terms<const D: usize>(
    model: &Model<D>,
    nl: &NeighbourList,
    a: usize,
) -> ForceSums<f64> {
    let particles = HostParticles::of(model);
    let consts = force_consts(model, particles.fluid[a] as usize);
    let external = V3::of(&model.physics.external_acceleration());
    sums(&Walker::of(model), &particles, &consts, external, nl, a)
}

/// Writes `acceleration` and `density_rate` (and `temperature_rate`, where the case conducts
/// heat) of every fluid particle; where the kernel gradient is measured, renormalises the
/// kernel by its mean moment (summed in particle order, so that the result does not depend on
/// the thread count).
pub fn run<const D: usize>(model: &mut Model<D>, nl: &NeighbourList) {
    let c = model.particles.core;
    let mut acc = model.particles.fields.take(c.a);
    let mut drho = model.particles.fields.take(c.drho);
    let heat = model.particles.heat;
    let packed: Vec<(f64, f64, f64)> = {
        let m: &Model<D> = model;
        let particles = HostParticles::of(m);
        let walker = Walker::of(m);
        let consts: Vec<ForceConsts<f64>> =
            (0..m.fluids.len()).map(|f| force_consts(m, f)).collect();
        let external = V3::of(&m.physics.external_acceleration());
        let cp = heat.map_or(&[][..], |h| m.particles.fields.scalar(h.specific_heat));
        acc.par_chunks_exact_mut(D)
            .zip(drho.par_iter_mut())
            .enumerate()
            .map(|(a, (acc, drho))| {
                if particles.kind[a] != Kind::FLUID {
                    return (0.0, 0.0, 0.0);
                }
                let k = &consts[particles.fluid[a] as usize];
                let s = sums(&walker, &particles, k, external, nl, a);
                acc.copy_from_slice(&acceleration(&s, D as u32).to::<D>());
                *drho = density_rate(&s);
                let t_rate = if k.thermal {
                    temperature_rate(&s, cp[a])
                } else {
                    0.0
                };
                let (moment, count) = if k.measure == 1 {
                    packing(&s, k.h, D as u32)
                } else {
                    (0.0, 0.0)
                };
                (moment, count, t_rate)
            })
            .collect()
    };
    model.particles.fields.restore(c.a, acc);
    model.particles.fields.restore(c.drho, drho);
    if let Some(h) = heat {
        let rate = model.particles.fields.scalar_mut(h.rate);
        for (r, p) in rate.iter_mut().zip(&packed) {
            *r = p.2;
        }
    }
    if model.physics.measured_gradient {
        let (moment, count) = packed
            .iter()
            .fold((0.0, 0.0), |(m, n), &(pm, pn, _)| (m + pm, n + pn));
        model.renormalise_gradient(moment, count);
    }
}
