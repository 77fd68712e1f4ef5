//! Equation-of-state pass: fluid pressure and sound speed from density, temperature (the
//! rest-density form of thermal expansion) and the fluid's material.

use crate::model::Model;
use crate::particles::Kind;
use lahar_physics::eos::{cole_pressure, rest_sound_speed, sound_speed};
use rayon::prelude::*;

pub fn run<const D: usize>(model: &mut Model<D>) {
    let eos: Vec<_> = (0..model.fluids.len()).map(|i| model.eos(i)).collect();
    let c = model.particles.core;
    let f = &mut model.particles.fields;
    let mut p = f.take(c.p);
    let mut cs = f.take(c.c);
    let (rho, t) = (f.scalar(c.rho), f.scalar(c.t));
    let (kind, fluid) = (f.ints(c.kind), f.ints(c.fluid));
    let fluids = &model.fluids;
    p.par_iter_mut()
        .zip(cs.par_iter_mut())
        .enumerate()
        .for_each(|(i, (p, cs))| {
            let m = fluid[i] as usize;
            let (e, c0) = (&eos[m], fluids[m].c0);
            if kind[i] == Kind::FLUID {
                let rest = e.rest_at(t[i]);
                *p = cole_pressure(rho[i], rest, e.stiffness, e.gamma);
                *cs = sound_speed(rho[i], rest, rest_sound_speed(c0, e.rho0, rest), e.gamma);
            } else {
                // A wall particle takes its fluid's reference sound speed.
                *cs = c0;
            }
        });
    f.restore(c.p, p);
    f.restore(c.c, cs);
}
