//! Equation-of-state pass: pressure and sound speed of each fluid particle from its density,
//! its temperature (the rest-density form of thermal expansion) and its fluid's constants
//! (PHYSICS.md §2), the rest density in f64 (`lahar_physics::eos::wide_rest_density`).

use crate::bound;
use cubecl::prelude::*;
use lahar_physics::Real;
use lahar_physics::codes::FLUID;
use lahar_physics::eos::{cole_pressure, rest_sound_speed, sound_speed, wide_rest_density};

bound! {
    /// The density and each fluid's constants (one entry per fluid id).
    pub struct State<F, P> => StateLaunch {
        rho: F = "density",
        t: P = "temperature_wide",
        fluid: u32 = "fluid",
        kind: u32 = "kind",
        rho0: F = "rho0",
        stiffness: F = "stiffness",
        gamma: F = "gamma",
        c0: F = "c0",
        expansion: F = "rest_expansion",
        reference_temperature: P = "expansion_reference_wide",
    }
}

bound! {
    pub struct Pressure<F> => PressureLaunch {
        p: F = "pressure",
        cs: F = "sound_speed",
    }
}

#[cube(launch)]
pub fn eos<F: Real, P: Float>(s: &State<F, P>, out: &mut Pressure<F>) {
    let i = ABSOLUTE_POS;
    if i < s.rho.len() {
        let m = s.fluid[i] as usize;
        if s.kind[i] == FLUID {
            let rest = F::cast_from(wide_rest_density::<F, P>(
                s.rho0[m],
                s.expansion[m],
                s.t[i],
                s.reference_temperature[m],
            ));
            out.p[i] = cole_pressure::<F>(s.rho[i], rest, s.stiffness[m], s.gamma[m]);
            let c0 = rest_sound_speed::<F>(s.c0[m], s.rho0[m], rest);
            out.cs[i] = sound_speed::<F>(s.rho[i], rest, c0, s.gamma[m]);
        } else {
            // A wall particle takes its fluid's reference sound speed.
            out.cs[i] = s.c0[m];
        }
    }
}
