//! Wall pass (PHYSICS.md §6): each dummy wall particle takes its pressure from the fluid
//! around it (Adami et al. 2012), its density from the inverse EOS of its fluid, and the
//! mirrored velocity `2 v_w - <v_f>` used for no-slip in the viscous term.

use crate::model::Model;
use crate::neighbours::NeighbourList;
use crate::particles::Kind;
use crate::vector::{Vector, dot};
use lahar_physics::eos::cole_density;
use lahar_physics::kernel::wendland_w;
use lahar_physics::wall::{adami_numerator, adami_pressure, mirrored_velocity};
use rayon::prelude::*;

pub fn run<const D: usize>(model: &mut Model<D>, nl: &NeighbourList) {
    let c = model.particles.core;
    let f = &mut model.particles.fields;
    let mut p = f.take(c.p);
    let mut rho = f.take(c.rho);
    let mut vm = f.take(c.v_mirror);
    let (x, v, a) = (f.vector::<D>(c.x), f.vector::<D>(c.v), f.vector::<D>(c.a));
    let (kind, fluid) = (f.ints(c.kind), f.ints(c.fluid));
    let space = &model.space;
    let k = model.kernel;
    let g = model.physics.external_acceleration();
    let clamp = model.physics.clamp_wall_pressure;
    let fluids = &model.fluids;
    let rho_fluid = rho.clone();
    let p_fluid = p.clone();
    p.par_iter_mut()
        .zip(rho.par_iter_mut())
        .zip(vm.par_chunks_exact_mut(D))
        .enumerate()
        .for_each(|(w, ((p_w, rho_w), vm_w))| {
            if kind[w] != Kind::WALL {
                return;
            }
            // Walls are fixed so far: their acceleration field stays zero.
            let accel: Vector<D> = std::array::from_fn(|d| g[d] - a[w][d]);
            let (mut num, mut weight) = (0.0, 0.0);
            let mut sum_v = [0.0; D];
            for &b in nl.of(w) {
                let b = b as usize;
                let r = space.delta(&x[w], &x[b]);
                let q = dot(&r, &r).sqrt() / k.h;
                let wk = wendland_w(q, k.w_norm);
                num += adami_numerator(p_fluid[b], rho_fluid[b], dot(&accel, &r), wk);
                weight += wk;
                for d in 0..D {
                    sum_v[d] += v[b][d] * wk;
                }
            }
            *p_w = adami_pressure(num, weight, clamp);
            let m = &fluids[fluid[w] as usize];
            *rho_w = cole_density(*p_w, m.rho0, m.stiffness(), m.gamma);
            for d in 0..D {
                vm_w[d] = mirrored_velocity(v[w][d], sum_v[d], weight);
            }
        });
    f.restore(c.p, p);
    f.restore(c.rho, rho);
    f.restore(c.v_mirror, vm);
}
