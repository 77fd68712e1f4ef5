//! Correction pass (PHYSICS.md §3): each fluid particle's kernel-gradient correction matrix
//! (`lahar_physics::interaction::correction`) from its neighbours' volumes, walls included.

use crate::model::Model;
use crate::neighbours::NeighbourList;
use crate::particles::Kind;
use crate::passes::gather::Walker;
use lahar_physics::interaction::correction::{correction_matrix, correction_pair};
use lahar_physics::interaction::in_support;
use lahar_physics::matrix::{upper_len, zero_matrix};
use rayon::prelude::*;

/// Writes `correction` of every fluid particle; nothing where the case does not correct.
pub fn run<const D: usize>(model: &mut Model<D>, nl: &NeighbourList) {
    if !model.physics.kernel_correction {
        return;
    }
    let c = model.particles.core;
    let mut l = model.particles.fields.take(c.correction);
    {
        let m: &Model<D> = model;
        let f = &m.particles.fields;
        let (kind, mass, rho) = (f.ints(c.kind), f.scalar(c.m), f.scalar(c.rho));
        let walker = Walker::of(m);
        let k = m.kernel;
        let support2 = k.support2();
        l.par_chunks_exact_mut(upper_len(D))
            .enumerate()
            .for_each(|(a, out)| {
                if kind[a] == Kind::FLUID {
                    let mut moment = zero_matrix();
                    for (b, r, r2) in walker.listed(nl, a) {
                        if in_support(r2, support2) {
                            correction_pair(
                                &mut moment,
                                mass[b] / rho[b],
                                r,
                                r2,
                                support2,
                                k.h,
                                k.f_norm,
                                D as u32,
                            );
                        }
                    }
                    correction_matrix(&moment, D as u32).upper::<D>(out);
                }
            });
    }
    model.particles.fields.restore(c.correction, l);
}
