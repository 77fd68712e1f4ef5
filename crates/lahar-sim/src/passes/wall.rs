//! Wall pass (PHYSICS.md §6): each dummy wall particle takes its pressure from the fluid
//! around it (`lahar_physics::interaction::wall`), its density from the inverse EOS of its
//! fluid, and the mirrored velocity `2 v_w - <v_f>` used for no-slip in the viscous terms.

use crate::model::Model;
use crate::neighbours::NeighbourList;
use crate::particles::Kind;
use crate::passes::gather::Walker;
use lahar_physics::eos::cole_density;
use lahar_physics::interaction::wall::{
    ANY_FLUID, suction_floor, wall_mirror_velocity, wall_pair, wall_pressure, wall_sums,
};
use lahar_physics::vector::{V3, sub};
use rayon::prelude::*;

pub fn run<const D: usize>(model: &mut Model<D>, nl: &NeighbourList) {
    let c = model.particles.core;
    let mut p = model.particles.fields.take(c.p);
    let mut rho = model.particles.fields.take(c.rho);
    let mut vm = model.particles.fields.take(c.v_mirror);
    let fluid_walls = model.particles.fluid_walls;
    let mut seen = fluid_walls.map(|id| model.particles.fields.take(id));
    // The fluid's values, read while the walls' are written.
    let (p_fluid, rho_fluid) = (p.clone(), rho.clone());
    let m: &Model<D> = model;
    let f = &m.particles.fields;
    let (v, a) = (f.vector::<D>(c.v), f.vector::<D>(c.a));
    let (kind, fluid) = (f.ints(c.kind), f.ints(c.fluid));
    let walker = Walker::of(m);
    let k = m.kernel;
    let g = V3::of(&m.physics.external_acceleration());
    let clamp = u32::from(m.physics.clamp_wall_pressure);
    let min_ratio = m.physics.min_density_ratio();
    let floor = |fl: usize| suction_floor(&m.eos(fl), clamp, min_ratio);
    // Wall particle `w`'s sums over the fluid particles of `of_fluid`.
    let sums = |w: usize, of_fluid: u32| {
        let accel = sub(g, V3::of(&a[w]), D as u32);
        let mut s = wall_sums();
        for (b, r, r2) in walker.listed(nl, w) {
            wall_pair(
                &mut s,
                kind[b],
                fluid[b],
                of_fluid,
                p_fluid[b],
                rho_fluid[b],
                V3::of(&v[b]),
                r,
                r2,
                accel,
                k.h,
                k.w_norm,
                clamp,
                D as u32,
            );
        }
        s
    };
    p.par_iter_mut()
        .zip(rho.par_iter_mut())
        .zip(vm.par_chunks_exact_mut(D))
        .enumerate()
        .for_each(|(w, ((p_w, rho_w), vm_w))| {
            if kind[w] != Kind::WALL {
                return;
            }
            let s = sums(w, ANY_FLUID);
            let eos = m.eos(fluid[w] as usize);
            *p_w = wall_pressure(&s, floor(fluid[w] as usize));
            *rho_w = cole_density(*p_w, eos.rho0, eos.stiffness, eos.gamma);
            vm_w.copy_from_slice(&wall_mirror_velocity(&s, V3::of(&v[w]), D as u32).to::<D>());
        });
    if let Some(seen) = &mut seen {
        let n_fluids = m.fluids.len();
        seen.par_chunks_exact_mut(n_fluids)
            .enumerate()
            .for_each(|(w, row)| {
                if kind[w] == Kind::WALL {
                    for (of, p_of) in row.iter_mut().enumerate() {
                        *p_of = wall_pressure(&sums(w, of as u32), floor(of));
                    }
                }
            });
    }
    let f = &mut model.particles.fields;
    f.restore(c.p, p);
    f.restore(c.rho, rho);
    f.restore(c.v_mirror, vm);
    if let (Some(id), Some(seen)) = (fluid_walls, seen) {
        f.restore(id, seen);
    }
    scheduled_temperatures(model);
}

/// Gives each isothermal wall particle that follows a table its temperature now.
fn scheduled_temperatures<const D: usize>(model: &mut Model<D>) {
    let Some(heat) = model.particles.heat else {
        return;
    };
    if model.wall_schedules.is_empty() {
        return;
    }
    let c = model.particles.core;
    let mut t = model.particles.fields.take(c.t);
    let schedule = model.particles.fields.ints(heat.schedule);
    for (t, &s) in t.iter_mut().zip(schedule) {
        if s > 0 {
            *t = model.scheduled_temperatures[s as usize - 1];
        }
    }
    model.particles.fields.restore(c.t, t);
}
