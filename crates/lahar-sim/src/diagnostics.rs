//! Global diagnostics of the fluid: kinetic energy, particle count, volume, momentum and
//! thermal energy. Sums are reduced in fixed chunks so they never depend on the thread count.

use crate::model::Model;
use crate::particles::Kind;
use crate::vector::dot;
use rayon::prelude::*;

const CHUNK: usize = 4096;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    pub kinetic_energy: f64,
    pub fluid_particles: usize,
    /// `sum m/rho` over fluid particles.
    pub volume: f64,
    /// Total fluid momentum (first components; 3 slots for 2-D and 3-D).
    pub momentum: [f64; 3],
    /// `sum m cp T` (J) over fluid particles where the case conducts heat, else 0.
    pub thermal_energy: f64,
}

pub fn summary<const D: usize>(model: &Model<D>) -> Summary {
    let c = model.particles.core;
    let f = &model.particles.fields;
    let (v, m, rho, kind) = (
        f.vector::<D>(c.v),
        f.scalar(c.m),
        f.scalar(c.rho),
        f.ints(c.kind),
    );
    let (t, cp) = (
        f.scalar(c.t),
        model.particles.heat.map(|h| f.scalar(h.specific_heat)),
    );
    let parts: Vec<(f64, usize, f64, [f64; 3], f64)> = (0..f.len().div_ceil(CHUNK))
        .into_par_iter()
        .map(|chunk| {
            let mut s = (0.0, 0usize, 0.0, [0.0; 3], 0.0);
            for i in chunk * CHUNK..((chunk + 1) * CHUNK).min(f.len()) {
                if kind[i] == Kind::FLUID {
                    s.0 += 0.5 * m[i] * dot(&v[i], &v[i]);
                    s.1 += 1;
                    s.2 += m[i] / rho[i];
                    for k in 0..D {
                        s.3[k] += m[i] * v[i][k];
                    }
                    if let Some(cp) = cp {
                        s.4 += m[i] * cp[i] * t[i];
                    }
                }
            }
            s
        })
        .collect();
    let mut out = Summary {
        kinetic_energy: 0.0,
        fluid_particles: 0,
        volume: 0.0,
        momentum: [0.0; 3],
        thermal_energy: 0.0,
    };
    for p in parts {
        out.kinetic_energy += p.0;
        out.fluid_particles += p.1;
        out.volume += p.2;
        for k in 0..3 {
            out.momentum[k] += p.3[k];
        }
        out.thermal_energy += p.4;
    }
    out
}
