//! Backends run the named passes; the simulation drives them through this one interface.
//! The CPU backend runs each pass as a rayon loop over the model's host fields.

use crate::model::Model;
use crate::neighbours::{self, NeighbourList};
use crate::particles::Kind;
use crate::passes::{self, force::Terms, timestep::DtLimits};
use crate::probes::{Sample, shepard};
use crate::vector::{Vector, dot};
use lahar_physics::eos::cole_pressure;
use lahar_physics::kernel::wendland_w;
use rayon::prelude::*;

pub trait Backend<const D: usize> {
    fn name(&self) -> &'static str;
    /// Brings the neighbour lists up to date: when none exist yet, a particle has moved more
    /// than [`Model::rebuild_displacement`] since the last build or a fluid particle has left
    /// the domain, sorts particles by (cell, id), drops those that left (returns how many)
    /// and rebuilds the lists.
    fn update_neighbours(&mut self, model: &mut Model<D>) -> usize;
    /// Rebuilds the lists exactly as last built, from the positions saved then (restart).
    fn restore_neighbours(&mut self, model: &mut Model<D>);
    /// One force evaluation at the current state: EOS → wall → viscosity → force.
    fn evaluate(&mut self, model: &mut Model<D>);
    fn dt_limits(&self, model: &Model<D>) -> DtLimits;
    /// Recomputes the derived fields of the current state that output shows (fluid pressure,
    /// wall pressure and density, effective viscosity, shear rate) without computing rates.
    fn refresh_derived(&mut self, model: &mut Model<D>);
    fn save_state(&mut self, model: &mut Model<D>);
    fn restore_state(&mut self, model: &mut Model<D>);
    fn predictor(&mut self, model: &mut Model<D>, dt: f64);
    fn corrector(&mut self, model: &mut Model<D>, dt: f64);
    /// The separate terms of one fluid particle at the current state (diagnostics).
    fn particle_terms(&self, model: &Model<D>, index: usize) -> Terms<D>;
    /// Fluid quantities interpolated at points (probes and gauges) from the current state.
    fn sample(&self, model: &Model<D>, points: &[Vector<D>]) -> Vec<Sample<D>>;
    /// Number of neighbour pairs in the current lists (benchmarks).
    fn pair_count(&self) -> usize;
}

/// Wall time spent in each pass, accumulated.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PassTimings {
    pub prepare: f64,
    pub eos: f64,
    pub wall: f64,
    pub viscosity: f64,
    pub force: f64,
    pub integrate: f64,
}

impl PassTimings {
    /// Milliseconds per step per pass, and each pass's share.
    pub fn breakdown(&self, steps: u64) -> String {
        let parts = [
            ("sort+neighbours", self.prepare),
            ("eos", self.eos),
            ("wall", self.wall),
            ("viscosity", self.viscosity),
            ("force", self.force),
            ("integrate+dt", self.integrate),
        ];
        let total: f64 = parts.iter().map(|p| p.1).sum();
        parts
            .iter()
            .map(|(n, t)| {
                format!(
                    "{n} {:.2} ms ({:.0}%)",
                    t * 1e3 / steps as f64,
                    100.0 * t / total.max(1e-12)
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Whether a particle has moved further than the lists' skin allows, or a fluid particle
/// has left the domain.
fn needs_rebuild<const D: usize>(model: &Model<D>) -> bool {
    let c = model.particles.core;
    let f = &model.particles.fields;
    let (x, built, kind) = (f.vector::<D>(c.x), f.vector::<D>(c.x_built), f.ints(c.kind));
    let limit2 = model.rebuild_displacement().powi(2);
    (0..x.len()).into_par_iter().any(|i| {
        let d = model.space.delta(&x[i], &built[i]);
        dot(&d, &d) > limit2 || (kind[i] == Kind::FLUID && !model.space.contains(&x[i]))
    })
}

fn timed<R>(slot: &mut f64, f: impl FnOnce() -> R) -> R {
    let start = std::time::Instant::now();
    let r = f();
    *slot += start.elapsed().as_secs_f64();
    r
}

#[derive(Default)]
pub struct Cpu {
    pub neighbours: NeighbourList,
    pub timings: PassTimings,
}

impl Cpu {
    fn sort_and_list<const D: usize>(&mut self, model: &mut Model<D>) -> usize {
        let radius = model.search_radius();
        let c = model.particles.core;
        let f = &mut model.particles.fields;
        let (x, id, kind) = (f.vector::<D>(c.x), f.ints(c.id), f.ints(c.kind));
        let order = neighbours::sort_order(&model.space, x, id);
        let kept: Vec<u32> = order
            .into_iter()
            .filter(|&i| kind[i as usize] != Kind::FLUID || model.space.contains(&x[i as usize]))
            .collect();
        let removed = f.len() - kept.len();
        f.gather(&kept);
        let x = f.take(c.x);
        f.restore(c.x_built, x.clone());
        f.restore(c.x, x);
        let kind = f.ints(c.kind);
        self.neighbours = neighbours::build(&model.space, f.vector::<D>(c.x), radius, |a| {
            kind[a] == Kind::FLUID
        });
        removed
    }
}

impl<const D: usize> Backend<D> for Cpu {
    fn name(&self) -> &'static str {
        "cpu"
    }

    fn update_neighbours(&mut self, model: &mut Model<D>) -> usize {
        let mut slot = self.timings.prepare;
        let removed = timed(&mut slot, || {
            if self.neighbours.start.len() == model.particles.len() + 1 && !needs_rebuild(model) {
                0
            } else {
                self.sort_and_list(model)
            }
        });
        self.timings.prepare = slot;
        removed
    }

    fn restore_neighbours(&mut self, model: &mut Model<D>) {
        let c = model.particles.core;
        let f = &model.particles.fields;
        let kind = f.ints(c.kind);
        self.neighbours = neighbours::build(
            &model.space,
            f.vector::<D>(c.x_built),
            model.search_radius(),
            |a| kind[a] == Kind::FLUID,
        );
    }

    fn evaluate(&mut self, model: &mut Model<D>) {
        let (t, nl) = (&mut self.timings, &self.neighbours);
        timed(&mut t.eos, || passes::eos::run(model));
        timed(&mut t.wall, || passes::wall::run(model, nl));
        timed(&mut t.viscosity, || passes::viscosity::run(model, nl));
        timed(&mut t.force, || passes::force::run(model, nl));
    }

    fn dt_limits(&self, model: &Model<D>) -> DtLimits {
        passes::timestep::run(model)
    }

    fn refresh_derived(&mut self, model: &mut Model<D>) {
        passes::eos::run(model);
        passes::wall::run(model, &self.neighbours);
        passes::viscosity::run(model, &self.neighbours);
    }

    fn save_state(&mut self, model: &mut Model<D>) {
        passes::integrate::save_state(model);
    }

    fn restore_state(&mut self, model: &mut Model<D>) {
        passes::integrate::restore_state(model);
    }

    fn predictor(&mut self, model: &mut Model<D>, dt: f64) {
        timed(&mut self.timings.integrate, || {
            passes::integrate::predictor(model, dt)
        });
    }

    fn corrector(&mut self, model: &mut Model<D>, dt: f64) {
        timed(&mut self.timings.integrate, || {
            passes::integrate::corrector(model, dt)
        });
    }

    fn particle_terms(&self, model: &Model<D>, index: usize) -> Terms<D> {
        passes::force::particle_terms(model, &self.neighbours, index)
    }

    fn pair_count(&self) -> usize {
        self.neighbours.pair_count()
    }

    fn sample(&self, model: &Model<D>, points: &[Vector<D>]) -> Vec<Sample<D>> {
        let c = model.particles.core;
        let f = &model.particles.fields;
        let (x, v) = (f.vector::<D>(c.x), f.vector::<D>(c.v));
        let (rho, m, kind, fluid) = (
            f.scalar(c.rho),
            f.scalar(c.m),
            f.ints(c.kind),
            f.ints(c.fluid),
        );
        let k = model.kernel;
        let cells = &self.neighbours.cell_start;
        points
            .par_iter()
            .map(|point| {
                let mut within = Vec::new();
                model
                    .space
                    .for_each_adjacent_cell(&model.space.cell_coords(point), |cell| {
                        for b in cells[cell] as usize..cells[cell + 1] as usize {
                            if kind[b] == Kind::FLUID {
                                let r = model.space.delta(point, &x[b]);
                                let q = dot(&r, &r).sqrt() / k.h;
                                if q < 2.0 {
                                    // Pressure of the current density: `p` holds the last evaluation's.
                                    let mat = &model.fluids[fluid[b] as usize];
                                    let p =
                                        cole_pressure(rho[b], mat.rho0, mat.stiffness(), mat.gamma);
                                    within.push((m[b] / rho[b], wendland_w(q, k.w_norm), p, v[b]));
                                }
                            }
                        }
                    });
                shepard(within.into_iter())
            })
            .collect()
    }
}
