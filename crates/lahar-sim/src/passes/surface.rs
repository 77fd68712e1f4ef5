//! Surface pass (PHYSICS.md §7): each fluid particle's colour gradient toward the interface
//! partner of its fluid (`lahar_physics::interaction::surface`), from its neighbours' volumes;
//! zero for a fluid without one.

use crate::model::Model;
use crate::neighbours::NeighbourList;
use crate::particles::Kind;
use crate::passes::gather::Walker;
use lahar_physics::interaction::in_support;
use lahar_physics::interaction::surface::colour_pair;
use lahar_physics::vector::V3;
use rayon::prelude::*;

/// Writes `colour_gradient` of every fluid particle; nothing where the case has no surface
/// tension.
pub fn run<const D: usize>(model: &mut Model<D>, nl: &NeighbourList) {
    let Some(id) = model.particles.colour else {
        return;
    };
    let c = model.particles.core;
    let mut grad = model.particles.fields.take(id);
    {
        let m: &Model<D> = model;
        let f = &m.particles.fields;
        let (kind, fluid, mass, rho) = (
            f.ints(c.kind),
            f.ints(c.fluid),
            f.scalar(c.m),
            f.scalar(c.rho),
        );
        let partners: Vec<Option<u32>> = (0..m.fluids.len() as u32)
            .map(|fl| m.physics.partner(fl).map(|p| p.0))
            .collect();
        let walker = Walker::of(m);
        let k = m.kernel;
        let support2 = k.support2();
        grad.par_chunks_exact_mut(D)
            .enumerate()
            .for_each(|(a, out)| {
                let mut g = V3::of(&[0.0; D]);
                if kind[a] == Kind::FLUID
                    && let Some(partner) = partners[fluid[a] as usize]
                {
                    let vol_a = mass[a] / rho[a];
                    for (b, r, r2) in walker.listed(nl, a) {
                        if in_support(r2, support2) {
                            colour_pair(
                                &mut g,
                                vol_a,
                                partner,
                                mass[b] / rho[b],
                                kind[b],
                                fluid[b],
                                r,
                                r2,
                                support2,
                                k.h,
                                k.f_norm,
                                D as u32,
                            );
                        }
                    }
                }
                out.copy_from_slice(&g.to::<D>());
            });
    }
    model.particles.fields.restore(id, grad);
}
