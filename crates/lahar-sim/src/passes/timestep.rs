//! dt-reduce pass (PHYSICS.md §5): each limit of `lahar_physics::timestep::LIMITS`, the
//! minimum over fluid particles, with the particle that sets it. Reduced in fixed chunks so
//! the result (ties included) never depends on the thread count.

use crate::model::Model;
use crate::particles::Kind;
use crate::vector::dot;
use lahar_physics::timestep::{LIMITS, LimitInputs, particle_limit};
use rayon::prelude::*;

const CHUNK: usize = 4096;

/// One limit and the particle (by id) that sets it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limit {
    pub dt: f64,
    pub id: u32,
}

impl Limit {
    pub const NONE: Limit = Limit {
        dt: f64::INFINITY,
        id: u32::MAX,
    };

    pub fn min(self, o: Limit) -> Limit {
        if o.dt < self.dt || (o.dt == self.dt && o.id < self.id) {
            o
        } else {
            self
        }
    }
}

/// Every limit with its name: those of `LIMITS` first, in that order, then those of any
/// further pass a backend runs (a model-registered limit joins here by name).
#[derive(Clone, Debug, PartialEq)]
pub struct DtLimits {
    pub limits: Vec<(&'static str, Limit)>,
}

impl DtLimits {
    /// No bound yet on any of `names`.
    pub fn none(names: &[&'static str]) -> DtLimits {
        DtLimits {
            limits: names.iter().map(|&n| (n, Limit::NONE)).collect(),
        }
    }

    /// The limits of `LIMITS`, in that order.
    pub fn of_core(limits: [Limit; LIMITS.len()]) -> DtLimits {
        DtLimits {
            limits: LIMITS.iter().copied().zip(limits).collect(),
        }
    }

    /// Adds a limit that a further pass sets.
    pub fn push(&mut self, name: &'static str, limit: Limit) {
        self.limits.push((name, limit));
    }

    /// Each limit with its name.
    pub fn all(&self) -> impl Iterator<Item = (&'static str, Limit)> + '_ {
        self.limits.iter().copied()
    }

    /// The smallest limit (the first of equal ones): the step's dt and the term that sets it.
    pub fn limiting(&self) -> (&'static str, Limit) {
        let mut all = self.all();
        let first = all.next().expect("at least one limit");
        all.fold(first, |best, l| if l.1.dt < best.1.dt { l } else { best })
    }

    pub fn dt(&self) -> f64 {
        self.limiting().1.dt
    }
}

/// The minimum over particles of each limit of `LIMITS`.
type CoreLimits = [Limit; LIMITS.len()];

fn merge(a: CoreLimits, b: CoreLimits) -> CoreLimits {
    std::array::from_fn(|j| a[j].min(b[j]))
}

pub fn run<const D: usize>(model: &Model<D>) -> DtLimits {
    let c = model.particles.core;
    let f = &model.particles.fields;
    let (v, a) = (f.vector::<D>(c.v), f.vector::<D>(c.a));
    let (rho, mu, cs) = (f.scalar(c.rho), f.scalar(c.mu), f.scalar(c.c));
    let (kind, id) = (f.ints(c.kind), f.ints(c.id));
    let heat = model.particles.heat;
    let (k, cp) = (
        heat.map(|h| f.scalar(h.conductivity)),
        heat.map(|h| f.scalar(h.specific_heat)),
    );
    let h = model.kernel.h;
    let co = model.physics.dt.of_limits();
    let partial: Vec<CoreLimits> = (0..f.len().div_ceil(CHUNK))
        .into_par_iter()
        .map(|chunk| {
            let mut l = [Limit::NONE; LIMITS.len()];
            for i in chunk * CHUNK..((chunk + 1) * CHUNK).min(f.len()) {
                if kind[i] != Kind::FLUID {
                    continue;
                }
                let p = LimitInputs {
                    accel2: dot(&a[i], &a[i]),
                    speed2: dot(&v[i], &v[i]),
                    c: cs[i],
                    rho: rho[i],
                    mu: mu[i],
                    cp: cp.map_or(1.0, |cp| cp[i]),
                    k: k.map_or(0.0, |k| k[i]),
                };
                let here = std::array::from_fn(|j| Limit {
                    dt: particle_limit(j as u32, &p, co[j], h, f64::INFINITY),
                    id: id[i],
                });
                l = merge(l, here);
            }
            l
        })
        .collect();
    DtLimits::of_core(partial.into_iter().fold([Limit::NONE; LIMITS.len()], merge))
}
