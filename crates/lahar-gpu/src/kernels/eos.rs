//! Equation-of-state pass: pressure and sound speed of each fluid particle from its density
//! and its fluid's constants (PHYSICS.md §2).

use cubecl::prelude::*;
use lahar_physics::Real;
use lahar_physics::codes::FLUID;
use lahar_physics::eos::{cole_pressure, sound_speed};

/// Fluid constants, one entry per fluid id in each array.
#[cube(launch)]
pub fn eos<F: Real>(
    rho: &Array<F>,
    fluid: &Array<u32>,
    kind: &Array<u32>,
    rho0: &Array<F>,
    stiffness: &Array<F>,
    gamma: &Array<F>,
    c0: &Array<F>,
    p: &mut Array<F>,
    cs: &mut Array<F>,
) {
    let i = ABSOLUTE_POS;
    if i < rho.len() {
        let m = fluid[i] as usize;
        if kind[i] == FLUID {
            p[i] = cole_pressure::<F>(rho[i], rho0[m], stiffness[m], gamma[m]);
            cs[i] = sound_speed::<F>(rho[i], rho0[m], c0[m], gamma[m]);
        } else {
            cs[i] = c0[m];
        }
    }
}
