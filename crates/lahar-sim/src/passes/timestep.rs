//! dt-reduce pass (PHYSICS.md §5): the force, sound and viscous limits, each the minimum over
//! fluid particles, with the particle that sets it. Reduced in fixed chunks so the result
//! (ties included) never depends on the thread count.

use crate::model::Model;
use crate::particles::Kind;
use crate::vector::dot;
use lahar_physics::timestep::{force_limit, sound_limit, viscous_limit};
use rayon::prelude::*;

const CHUNK: usize = 4096;

/// One limit and the particle (by id) that sets it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limit {
    pub dt: f64,
    pub id: u32,
}

impl Limit {
    const NONE: Limit = Limit {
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

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DtLimits {
    pub force: Limit,
    pub sound: Limit,
    pub viscous: Limit,
}

impl DtLimits {
    pub fn all(&self) -> [(&'static str, Limit); 3] {
        [
            ("force", self.force),
            ("sound", self.sound),
            ("viscous", self.viscous),
        ]
    }

    /// The smallest limit: the step's dt and the term that sets it.
    pub fn limiting(&self) -> (&'static str, Limit) {
        let mut best = self.all()[0];
        for (name, l) in self.all() {
            if l.dt < best.1.dt {
                best = (name, l);
            }
        }
        best
    }

    pub fn dt(&self) -> f64 {
        self.limiting().1.dt
    }

    fn merge(self, o: DtLimits) -> DtLimits {
        DtLimits {
            force: self.force.min(o.force),
            sound: self.sound.min(o.sound),
            viscous: self.viscous.min(o.viscous),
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
    let co = model.physics.dt;
    let none = DtLimits {
        force: Limit::NONE,
        sound: Limit::NONE,
        viscous: Limit::NONE,
    };
    let partial: Vec<DtLimits> = (0..f.len().div_ceil(CHUNK))
        .into_par_iter()
        .map(|chunk| {
            let mut l = none;
            for i in chunk * CHUNK..((chunk + 1) * CHUNK).min(f.len()) {
                if kind[i] != Kind::FLUID {
                    continue;
                }
                let here = DtLimits {
                    force: Limit {
                        dt: force_limit(co.force, h, dot(&a[i], &a[i]), f64::INFINITY),
                        id: id[i],
                    },
                    sound: Limit {
                        dt: sound_limit(co.sound, h, cs[i], dot(&v[i], &v[i])),
                        id: id[i],
                    },
                    viscous: Limit {
                        dt: viscous_limit(co.viscous, h, rho[i], mu[i], f64::INFINITY),
                        id: id[i],
                    },
                };
                l = l.merge(here);
            }
            l
        })
        .collect();
    partial.into_iter().fold(none, DtLimits::merge)
}
