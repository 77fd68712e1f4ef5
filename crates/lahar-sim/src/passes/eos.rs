//! Equation-of-state pass: fluid pressure and sound speed from density and the fluid's
//! material.

use crate::model::Model;
use crate::particles::Kind;
use lahar_physics::eos::{cole_pressure, sound_speed};
use rayon::prelude::*;

pub fn run<const D: usize>(model: &mut Model<D>) {
    let c = model.particles.core;
    let f = &mut model.particles.fields;
    let mut p = f.take(c.p);
    let mut cs = f.take(c.c);
    let (rho, kind, fluid) = (f.scalar(c.rho), f.ints(c.kind), f.ints(c.fluid));
    let fluids = &model.fluids;
    p.par_iter_mut()
        .zip(cs.par_iter_mut())
        .enumerate()
        .for_each(|(i, (p, cs))| {
            let m = &fluids[fluid[i] as usize];
            if kind[i] == Kind::FLUID {
                *p = cole_pressure(rho[i], m.rho0, m.stiffness(), m.gamma);
                *cs = sound_speed(rho[i], m.rho0, m.c0, m.gamma);
            } else {
                // A wall particle takes its fluid's reference sound speed.
                *cs = m.c0;
            }
        });
    f.restore(c.p, p);
    f.restore(c.c, cs);
}
