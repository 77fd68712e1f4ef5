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

    fn min(self, o: Limit) -> Limit {
        if o.dt < self.dt || (o.dt == self.dt && o.id < self.id) {
            o
        } else {
            self
        }
    }
}

/// Every limit, in the order of `LIMITS`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DtLimits {
    pub limits: [Limit; LIMITS.len()],
}

impl DtLimits {
    pub const NONE: DtLimits = DtLimits {
        limits: [Limit::NONE; LIMITS.len()],
    };

    /// Each limit with its name.
    pub fn all(&self) -> impl Iterator<Item = (&'static str, Limit)> + '_ {
        LIMITS.iter().copied().zip(self.limits.iter().copied())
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

    fn merge(self, o: DtLimits) -> DtLimits {
        DtLimits {
            limits: std::array::from_fn(|j| self.limits[j].min(o.limits[j])),
        }
    }
}

pub fn run<const D: usize>(model: &Model<D>) -> DtLimits {
    let c = model.particles.core;
    let f = &model.particles.fields;
    let (v, a) = (f.vector::<D>(c.v), f.vector::<D>(c.a));
    let (rho, mu, cs) = (f.scalar(c.rho), f.scalar(c.mu), f.scalar(c.c));
    let (kind, id) = (f.ints(c.kind), f.ints(c.id));
    let h = model.kernel.h;
    let co = model.physics.dt.of_limits();
    let partial: Vec<DtLimits> = (0..f.len().div_ceil(CHUNK))
        .into_par_iter()
        .map(|chunk| {
            let mut l = DtLimits::NONE;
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
                };
                let here = DtLimits {
                    limits: std::array::from_fn(|j| Limit {
                        dt: particle_limit(j as u32, &p, co[j], h, f64::INFINITY),
                        id: id[i],
                    }),
                };
                l = l.merge(here);
            }
            l
        })
        .collect();
    partial.into_iter().fold(DtLimits::NONE, DtLimits::merge)
}
