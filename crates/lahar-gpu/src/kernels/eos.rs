//! Equation-of-state pass: pressure and sound speed of each fluid particle from its density
//! and its fluid's constants (PHYSICS.md §2).

use crate::bound;
use cubecl::prelude::*;
use lahar_physics::Real;
use lahar_physics::codes::FLUID;
use lahar_physics::eos::{cole_pressure, sound_speed};

bound! {
    /// The density and each fluid's constants (one entry per fluid id).
    pub struct State<F> => StateLaunch {
        rho: F = "density",
        fluid: u32 = "fluid",
        kind: u32 = "kind",
        rho0: F = "rho0",
        stiffness: F = "stiffness",
        gamma: F = "gamma",
        c0: F = "c0",
    }
}

bound! {
    pub struct Pressure<F> => PressureLaunch {
        p: F = "pressure",
        cs: F = "sound_speed",
    }
}

#[cube(launch)]
pub fn eos<F: Real>(s: &State<F>, out: &mut Pressure<F>) {
    let i = ABSOLUTE_POS;
    if i < s.rho.len() {
        let m = s.fluid[i] as usize;
        if s.kind[i] == FLUID {
            out.p[i] = cole_pressure::<F>(s.rho[i], s.rho0[m], s.stiffness[m], s.gamma[m]);
            out.cs[i] = sound_speed::<F>(s.rho[i], s.rho0[m], s.c0[m], s.gamma[m]);
        } else {
            // A wall particle takes its fluid's reference sound speed.
            out.cs[i] = s.c0[m];
        }
    }
}
