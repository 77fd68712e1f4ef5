//! Global diagnostics of the fluid: kinetic energy, particle count, volume, momentum and
//! thermal energy, and with several fluids each one's volume and centroid. Sums are reduced in
//! fixed chunks so they never depend on the thread count.

use crate::model::Model;
use crate::particles::Kind;
use crate::vector::dot;
use rayon::prelude::*;

const CHUNK: usize = 4096;

/// One fluid's share of the fluid: its volume `sum m/rho` and the centroid of that volume.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FluidShare {
    pub volume: f64,
    /// 3 slots for 2-D and 3-D.
    pub centroid: [f64; 3],
}

impl FluidShare {
    /// The share from the sums `sum V` and `sum V x`; a fluid of no volume has its centroid at
    /// the origin.
    pub fn of_sums(volume: f64, moment: [f64; 3]) -> Self {
        let scale = if volume > 0.0 { 1.0 / volume } else { 0.0 };
        FluidShare {
            volume,
            centroid: moment.map(|m| m * scale),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    pub kinetic_energy: f64,
    pub fluid_particles: usize,
    /// `sum m/rho` over fluid particles.
    pub volume: f64,
    /// Total fluid momentum (first components; 3 slots for 2-D and 3-D).
    pub momentum: [f64; 3],
    /// `sum m cp T` (J) over fluid particles where the case conducts heat, else 0.
    pub thermal_energy: f64,
    /// Each fluid's share, in the order of the case's fluids, where it has several (empty
    /// with one).
    pub fluids: Vec<FluidShare>,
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
        fluids: fluid_shares(model),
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

/// Each fluid's [`FluidShare`] where the case has several fluids; none with one.
fn fluid_shares<const D: usize>(model: &Model<D>) -> Vec<FluidShare> {
    let n = model.fluids.len();
    if n < 2 {
        return Vec::new();
    }
    let c = model.particles.core;
    let f = &model.particles.fields;
    let (x, m, rho, kind, fluid) = (
        f.vector::<D>(c.x),
        f.scalar(c.m),
        f.scalar(c.rho),
        f.ints(c.kind),
        f.ints(c.fluid),
    );
    let parts: Vec<Vec<(f64, [f64; 3])>> = (0..f.len().div_ceil(CHUNK))
        .into_par_iter()
        .map(|chunk| {
            let mut s = vec![(0.0, [0.0; 3]); n];
            for i in chunk * CHUNK..((chunk + 1) * CHUNK).min(f.len()) {
                if kind[i] == Kind::FLUID {
                    let share = &mut s[fluid[i] as usize];
                    let vol = m[i] / rho[i];
                    share.0 += vol;
                    for k in 0..D {
                        share.1[k] += vol * x[i][k];
                    }
                }
            }
            s
        })
        .collect();
    let mut total = vec![(0.0, [0.0; 3]); n];
    for part in parts {
        for (t, p) in total.iter_mut().zip(part) {
            t.0 += p.0;
            for k in 0..3 {
                t.1[k] += p.1[k];
            }
        }
    }
    total
        .into_iter()
        .map(|(v, moment)| FluidShare::of_sums(v, moment))
        .collect()
}
