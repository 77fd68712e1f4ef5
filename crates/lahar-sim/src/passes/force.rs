//! Force pass (PHYSICS.md §3): for each fluid particle, the density rate (continuity plus
//! density diffusion) and the acceleration (pressure, Morris viscosity, artificial viscosity,
//! gravity and body force), gathered over its neighbours in their canonical order.

use crate::model::Model;
use crate::neighbours::NeighbourList;
use crate::particles::Kind;
use crate::vector::{Vector, add_scaled, dot, sub};
use lahar_physics::kernel::wendland_f;
use lahar_physics::pair;
use rayon::prelude::*;

/// The terms of one fluid particle's rates, kept apart so that an instability can be traced
/// to the term that produced it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Terms<const D: usize> {
    pub continuity: f64,
    pub diffusion: f64,
    pub pressure: Vector<D>,
    pub viscous: Vector<D>,
    pub artificial: Vector<D>,
    pub external: Vector<D>,
}

impl<const D: usize> Default for Terms<D> {
    fn default() -> Self {
        let zero = [0.0; D];
        Terms {
            continuity: 0.0,
            diffusion: 0.0,
            pressure: zero,
            viscous: zero,
            artificial: zero,
            external: zero,
        }
    }
}

impl<const D: usize> Terms<D> {
    pub fn density_rate(&self) -> f64 {
        self.continuity + self.diffusion
    }

    pub fn acceleration(&self) -> Vector<D> {
        std::array::from_fn(|k| {
            self.pressure[k] + self.viscous[k] + self.artificial[k] + self.external[k]
        })
    }

    /// Name and magnitude of each term, for diagnostics.
    pub fn named(&self) -> [(&'static str, f64); 6] {
        let n = |v: &Vector<D>| dot(v, v).sqrt();
        [
            ("continuity", self.continuity.abs()),
            ("density diffusion", self.diffusion.abs()),
            ("pressure gradient", n(&self.pressure)),
            ("viscosity", n(&self.viscous)),
            ("artificial viscosity", n(&self.artificial)),
            ("gravity and body force", n(&self.external)),
        ]
    }
}

/// The terms of fluid particle `a` at the current state.
#[inline(always)]
pub fn particle_terms<const D: usize>(model: &Model<D>, nl: &NeighbourList, a: usize) -> Terms<D> {
    let c = model.particles.core;
    let f = &model.particles.fields;
    let (x, v, vm) = (
        f.vector::<D>(c.x),
        f.vector::<D>(c.v),
        f.vector::<D>(c.v_mirror),
    );
    let (rho, p, m) = (f.scalar(c.rho), f.scalar(c.p), f.scalar(c.m));
    let (mu, cs) = (f.scalar(c.mu), f.scalar(c.c));
    let (kind, fluid) = (f.ints(c.kind), f.ints(c.fluid));
    let k = model.kernel;
    let h = k.h;
    let support2 = 4.0 * h * h;
    let phys = &model.physics;
    let mat_a = &model.fluids[fluid[a] as usize];
    let diffusion = phys
        .density_diffusion
        .map(|d| (d.delta * h * mat_a.c0, d.hydrostatic_correction));
    // Hydrostatic equilibrium follows gravity; a body force drives flow instead.
    let g = phys.gravity;

    let mut t = Terms::<D> {
        external: phys.external_acceleration(),
        ..Terms::default()
    };
    for &b in nl.of(a) {
        let b = b as usize;
        let r = model.space.delta(&x[a], &x[b]);
        let r2 = dot(&r, &r);
        if r2 >= support2 || r2 == 0.0 {
            continue;
        }
        let fab = wendland_f(r2.sqrt() / h, k.f_norm);
        let wall = kind[b] == Kind::WALL;
        let v_ab = sub(&v[a], &v[b]);
        let v_dot_r = dot(&v_ab, &r);
        t.continuity += pair::continuity(m[b], v_dot_r, fab);
        if let Some((dhc, hydrostatic)) = diffusion
            && !wall
            && fluid[b] == fluid[a]
        {
            let hydro = if hydrostatic {
                pair::hydrostatic_density_difference(mat_a.rho0, dot(&g, &r), mat_a.c0)
            } else {
                0.0
            };
            t.diffusion += pair::density_diffusion(dhc, rho[a], rho[b], hydro, m[b] / rho[b], fab);
        }
        add_scaled(
            &mut t.pressure,
            pair::pressure(m[b], p[a], rho[a], p[b], rho[b], fab),
            &r,
        );
        let (mu_b, v_visc) = if wall {
            (mu[a], sub(&v[a], &vm[b]))
        } else {
            (mu[b], v_ab)
        };
        add_scaled(
            &mut t.viscous,
            pair::morris_viscosity(m[b], mu[a], mu_b, rho[a], rho[b], fab),
            &v_visc,
        );
        if let Some(alpha) = phys.artificial_viscosity {
            let c_b = if wall { cs[a] } else { cs[b] };
            let coef = pair::artificial_viscosity(
                alpha * h,
                0.5 * (cs[a] + c_b),
                0.5 * (rho[a] + rho[b]),
                m[b],
                v_dot_r,
                r2,
                h * h,
                fab,
            );
            add_scaled(&mut t.artificial, coef, &r);
        }
    }
    t
}

/// Writes `acceleration` and `density_rate` of every fluid particle.
pub fn run<const D: usize>(model: &mut Model<D>, nl: &NeighbourList) {
    let c = model.particles.core;
    let mut acc = model.particles.fields.take(c.a);
    let mut drho = model.particles.fields.take(c.drho);
    {
        let m: &Model<D> = model;
        let kind = m.particles.fields.ints(c.kind);
        acc.par_chunks_exact_mut(D)
            .zip(drho.par_iter_mut())
            .enumerate()
            .for_each(|(a, (acc, drho))| {
                if kind[a] == Kind::FLUID {
                    let t = particle_terms(m, nl, a);
                    acc.copy_from_slice(&t.acceleration());
                    *drho = t.density_rate();
                }
            });
    }
    model.particles.fields.restore(c.a, acc);
    model.particles.fields.restore(c.drho, drho);
}
