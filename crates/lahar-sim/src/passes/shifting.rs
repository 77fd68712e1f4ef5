//! Particle shifting (`lahar_physics::interaction::shifting`): the `shifting` pass writes each
//! fluid particle's shift and its carried density, temperature and velocity changes per unit `U dt`, from
//! its neighbours at the corrected state; [`apply`] then moves every particle at once, so the
//! order of particles does not matter.

use crate::model::Model;
use crate::neighbours::NeighbourList;
use crate::particles::Kind;
use crate::passes::gather::Walker;
use lahar_physics::interaction::in_support;
use lahar_physics::interaction::shifting::{
    ShiftConsts, carried_scalar, carried_velocity, shift, shift_pair, shift_sums,
};
use lahar_physics::kernel::wendland_w;
use lahar_physics::vector::V3;
use rayon::prelude::*;

/// The shifting interaction's constants for `model`.
pub fn consts<const D: usize>(model: &Model<D>) -> ShiftConsts<f64> {
    let k = model.kernel;
    ShiftConsts {
        h: k.h,
        support2: k.support2(),
        w_norm: k.w_norm,
        f_norm: k.f_norm,
        w_dp: wendland_w(model.dp / k.h, k.w_norm),
    }
}

/// Writes the shift fields of every fluid particle; nothing where the case does not shift.
pub fn run<const D: usize>(model: &mut Model<D>, nl: &NeighbourList) {
    let Some(fields) = model.particles.shift else {
        return;
    };
    let c = model.particles.core;
    let k = consts(model);
    let f = &mut model.particles.fields;
    let (mut dr_out, mut drho_out, mut dt_out, mut dv_out) = (
        f.take(fields.dr),
        f.take(fields.density),
        f.take(fields.temperature),
        f.take(fields.velocity),
    );
    {
        let m: &Model<D> = model;
        let f = &m.particles.fields;
        let (kind, fluid) = (f.ints(c.kind), f.ints(c.fluid));
        let (mass, rho, t, v) = (
            f.scalar(c.m),
            f.scalar(c.rho),
            f.scalar(c.t),
            f.vector::<D>(c.v),
        );
        let walker = Walker::of(m);
        dr_out
            .par_chunks_exact_mut(D)
            .zip(drho_out.par_iter_mut())
            .zip(dt_out.par_iter_mut())
            .zip(dv_out.par_chunks_exact_mut(D))
            .enumerate()
            .for_each(|(a, (((dr_a, drho_a), dt_a), dv_a))| {
                if kind[a] != Kind::FLUID {
                    return;
                }
                let mut s = shift_sums();
                let v_a = V3::of(&v[a]);
                for (b, r, r2) in walker.listed(nl, a) {
                    if in_support(r2, k.support2) {
                        shift_pair(
                            &mut s,
                            fluid[a],
                            rho[a],
                            t[a],
                            v_a,
                            kind[b],
                            fluid[b],
                            rho[b],
                            t[b],
                            V3::of(&v[b]),
                            mass[b] / rho[b],
                            r,
                            r2,
                            &k,
                            D as u32,
                        );
                    }
                }
                let dr = shift(&s, k.h, D as u32);
                dr_a.copy_from_slice(&dr.to::<D>());
                *drho_a = carried_scalar(s.density, dr, D as u32);
                *dt_a = carried_scalar(s.temperature, dr, D as u32);
                dv_a.copy_from_slice(&carried_velocity(&s, dr, D as u32).to::<D>());
            });
    }
    let f = &mut model.particles.fields;
    f.restore(fields.dr, dr_out);
    f.restore(fields.density, drho_out);
    f.restore(fields.temperature, dt_out);
    f.restore(fields.velocity, dv_out);
}

/// Moves each fluid particle by `step = U dt` times its shift (wrapped into periodic axes) and
/// changes its density, temperature and velocity with it.
pub fn apply<const D: usize>(model: &mut Model<D>, step: f64) {
    let Some(fields) = model.particles.shift else {
        return;
    };
    let c = model.particles.core;
    let space = &model.space;
    let f = &mut model.particles.fields;
    let (mut x, mut rho, mut t, mut v) = (f.take(c.x), f.take(c.rho), f.take(c.t), f.take(c.v));
    let (dr, drho, dt, dv) = (
        f.vector::<D>(fields.dr),
        f.scalar(fields.density),
        f.scalar(fields.temperature),
        f.vector::<D>(fields.velocity),
    );
    let kind = f.ints(c.kind);
    x.as_chunks_mut::<D>()
        .0
        .par_iter_mut()
        .zip(rho.par_iter_mut())
        .zip(t.par_iter_mut())
        .zip(v.as_chunks_mut::<D>().0.par_iter_mut())
        .enumerate()
        .for_each(|(i, (((x, rho), t), v))| {
            if kind[i] == Kind::FLUID {
                for k in 0..D {
                    x[k] += step * dr[i][k];
                    v[k] += step * dv[i][k];
                }
                *rho += step * drho[i];
                *t += step * dt[i];
                space.wrap(x);
            }
        });
    f.restore(c.x, x);
    f.restore(c.rho, rho);
    f.restore(c.t, t);
    f.restore(c.v, v);
}
