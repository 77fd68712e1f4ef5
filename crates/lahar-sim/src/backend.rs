//! Backends run the named passes; the simulation drives them through this one interface.
//! The CPU backend runs each pass as a rayon loop over the model's host fields.

use crate::diagnostics::{self, Summary};
use crate::model::Model;
use crate::neighbours::{self, NeighbourList};
use crate::particles::Kind;
use crate::passes::declare::{
    CORRECTION, EOS, EVALUATION, FORCE, Pass, SHIFTING, SURFACE, VISCOSITY, WALL,
};
use crate::passes::gather::Walker;
use crate::passes::{
    self,
    timestep::{DtLimits, Limit},
};
use crate::probes::{Sample, SamplePoint};
use crate::vector::{Vector, dot, is_finite, sub};
use lahar_physics::eos::{Eos, cole_pressure};
use lahar_physics::interaction::force::ForceSums;
use lahar_physics::interaction::sample::{sample_pair, sample_sums};
use lahar_physics::timestep::LIMITS;
use lahar_physics::vector::{V3, add};
use rayon::prelude::*;

/// A fluid particle removed because it left the domain, as it was when removed.
#[derive(Clone, Debug, PartialEq)]
pub struct Departure<const D: usize> {
    pub id: u32,
    pub position: Vector<D>,
    pub velocity: Vector<D>,
}

pub trait Backend<const D: usize> {
    fn name(&self) -> &'static str;
    /// Brings the neighbour lists up to date: when none exist yet, a particle has moved more
    /// than [`Model::rebuild_displacement`] since the last build or a fluid particle has left
    /// the domain, sorts particles by (cell, id), drops those that left (returns them) and
    /// rebuilds the lists.
    fn update_neighbours(&mut self, model: &mut Model<D>) -> Vec<Departure<D>>;
    /// Rebuilds the lists exactly as last built, from the positions saved then (restart).
    fn restore_neighbours(&mut self, model: &mut Model<D>);
    /// Runs one pass of `passes::declare` at the current state.
    fn run_pass(&mut self, model: &mut Model<D>, pass: &Pass);
    /// The passes of one force evaluation, in order: those of `EVALUATION`, then those the
    /// backend was given beyond them.
    fn evaluation(&self) -> Vec<Pass> {
        EVALUATION.to_vec()
    }
    /// One force evaluation at the current state: the passes of [`Backend::evaluation`].
    fn evaluate(&mut self, model: &mut Model<D>) {
        for pass in self.evaluation() {
            self.run_pass(model, &pass);
        }
    }
    /// The names of the dt limits this backend reduces, in the order of [`DtLimits`]: those
    /// of `LIMITS`, then those of its further passes.
    fn limit_names(&self) -> Vec<&'static str> {
        let further = self.evaluation().into_iter().flat_map(|p| p.limits.iter());
        LIMITS.iter().chain(further).copied().collect()
    }
    fn dt_limits(&self, model: &Model<D>) -> DtLimits;
    /// Recomputes the derived fields of the current state that output shows (fluid pressure,
    /// wall pressure and density, effective viscosity, shear rate) without computing rates,
    /// and brings the host fields up to date.
    fn refresh_derived(&mut self, model: &mut Model<D>) {
        for pass in &EVALUATION[..3] {
            self.run_pass(model, pass);
        }
        self.sync_host(model);
    }
    fn save_state(&mut self, model: &mut Model<D>);
    fn restore_state(&mut self, model: &mut Model<D>);
    fn predictor(&mut self, model: &mut Model<D>, dt: f64);
    fn corrector(&mut self, model: &mut Model<D>, dt: f64);
    /// The separate terms of one fluid particle at the current state (diagnostics).
    fn particle_terms(&self, model: &Model<D>, index: usize) -> ForceSums<f64>;
    /// The power each of `model.heat_walls` gives the fluid at the current state
    /// (`heat::wall_heat_flows`).
    fn wall_heat(&self, model: &Model<D>) -> Vec<f64>;
    /// Fluid quantities interpolated at points (probes and gauges) from the current state.
    fn sample(&self, model: &Model<D>, points: &[SamplePoint<D>]) -> Vec<Sample<D>>;
    /// Number of neighbour pairs in the current lists (benchmarks), where the backend keeps
    /// lists.
    fn pair_count(&self) -> Option<usize>;
    /// The first fluid particle (lowest id) whose state is non-finite or whose density is out
    /// of range, and what is wrong with it; the host fields hold the backend's state when
    /// there is one.
    fn find_unstable(&mut self, model: &mut Model<D>) -> Option<(usize, String)>;
    /// Brings the host fields up to date with the backend's state (output, checkpoints).
    fn sync_host(&mut self, model: &mut Model<D>);
    /// Wall time per pass so far.
    fn timings(&self) -> PassTimings;
    fn reset_timings(&mut self);
    /// Whether pass timings are taken. The CPU always takes them (they cost nothing); a GPU
    /// backend then waits for each pass to finish, which slows it down.
    fn set_profiling(&mut self, _on: bool) {}
    /// Sorts so far: (on the device, on the host).
    fn sorts(&self) -> (usize, usize);
    /// Returns when the work submitted so far is done (timing an asynchronous device).
    fn wait(&self) {}
    /// The global diagnostics of the current state.
    fn summary(&self, model: &Model<D>) -> Summary {
        diagnostics::summary(model)
    }
}

/// Makes the backend a command names, in either dimension (a validation builds several runs).
pub trait Backends {
    fn make2(&self) -> Result<Box<dyn Backend<2>>, String>;
    fn make3(&self) -> Result<Box<dyn Backend<3>>, String>;
}

/// A backend of dimension `D` from `backends`.
pub fn make<const D: usize>(backends: &dyn Backends) -> Result<Box<dyn Backend<D>>, String> {
    let made: Box<dyn std::any::Any> = match D {
        2 => Box::new(backends.make2()?),
        _ => Box::new(backends.make3()?),
    };
    made.downcast::<Box<dyn Backend<D>>>()
        .map(|b| *b)
        .map_err(|_| format!("no {D}-D backend"))
}

/// The CPU backend in both dimensions.
pub struct CpuBackends;

impl Backends for CpuBackends {
    fn make2(&self) -> Result<Box<dyn Backend<2>>, String> {
        Ok(Box::new(Cpu::default()))
    }
    fn make3(&self) -> Result<Box<dyn Backend<3>>, String> {
        Ok(Box::new(Cpu::default()))
    }
}

/// Sorts the host particles by (cell, id), drops fluid particles that left the domain
/// (returns them, in that order) and records the positions the lists are built from.
pub fn sort_and_drop<const D: usize>(model: &mut Model<D>) -> Vec<Departure<D>> {
    let c = model.particles.core;
    let f = &mut model.particles.fields;
    let (x, v, id, kind) = (
        f.vector::<D>(c.x),
        f.vector::<D>(c.v),
        f.ints(c.id),
        f.ints(c.kind),
    );
    let order = neighbours::sort_order(&model.space, x, id);
    let (kept, left): (Vec<u32>, Vec<u32>) = order
        .into_iter()
        .partition(|&i| kind[i as usize] != Kind::FLUID || model.space.contains(&x[i as usize]));
    let removed = left
        .iter()
        .map(|&i| Departure {
            id: id[i as usize],
            position: x[i as usize],
            velocity: v[i as usize],
        })
        .collect();
    f.gather(&kept);
    let x = f.take(c.x);
    f.restore(c.x_built, x.clone());
    f.restore(c.x, x);
    removed
}

/// The first fluid particle (lowest id) of the host state that is non-finite or whose
/// density is out of range, and what is wrong with it.
pub fn unstable_particle<const D: usize>(m: &Model<D>) -> Option<(usize, String)> {
    let c = m.particles.core;
    let f = &m.particles.fields;
    let (x, v, rho, t) = (
        f.vector::<D>(c.x),
        f.vector::<D>(c.v),
        f.scalar(c.rho),
        f.scalar(c.t),
    );
    let (kind, fluid, id) = (f.ints(c.kind), f.ints(c.fluid), f.ints(c.id));
    let max_dev = m.physics.max_density_deviation;
    let mut worst: Option<(u32, usize, String)> = None;
    for i in 0..f.len() {
        if kind[i] != Kind::FLUID {
            continue;
        }
        let e = m.eos(fluid[i] as usize);
        let rho0 = e.rest_at(t[i]);
        let what = if !is_finite(&x[i]) {
            Some(format!("position is {:?}", x[i]))
        } else if !is_finite(&v[i]) {
            Some(format!("velocity is {:?}", v[i]))
        } else if !t[i].is_finite() {
            Some(format!("temperature is {}", t[i]))
        } else if !rho[i].is_finite() || (rho[i] / rho0 - 1.0).abs() > max_dev {
            Some(format!(
                "density {} outside rho0 (1 ± {max_dev}) = {rho0} (1 ± {max_dev}){}",
                rho[i],
                if e.expansion != 0.0 {
                    format!(" (its rest density at T = {})", t[i])
                } else {
                    String::new()
                }
            ))
        } else {
            None
        };
        if let Some(w) = what
            && worst.as_ref().is_none_or(|(wid, _, _)| id[i] < *wid)
        {
            worst = Some((id[i], i, w));
        }
    }
    worst.map(|(_, i, w)| (i, w))
}

/// Neighbour lists of the host particles, built from the positions they were sorted at.
pub fn host_lists<const D: usize>(model: &Model<D>) -> NeighbourList {
    let c = model.particles.core;
    let f = &model.particles.fields;
    let kind = f.ints(c.kind);
    neighbours::build(
        &model.space,
        f.vector::<D>(c.x_built),
        model.search_radius(),
        |a| kind[a] == Kind::FLUID,
    )
}

/// A boxed backend is a backend: the binary picks one at run time.
impl<const D: usize> Backend<D> for Box<dyn Backend<D>> {
    fn name(&self) -> &'static str {
        (**self).name()
    }
    fn update_neighbours(&mut self, model: &mut Model<D>) -> Vec<Departure<D>> {
        (**self).update_neighbours(model)
    }
    fn restore_neighbours(&mut self, model: &mut Model<D>) {
        (**self).restore_neighbours(model)
    }
    fn run_pass(&mut self, model: &mut Model<D>, pass: &Pass) {
        (**self).run_pass(model, pass)
    }
    fn evaluation(&self) -> Vec<Pass> {
        (**self).evaluation()
    }
    fn limit_names(&self) -> Vec<&'static str> {
        (**self).limit_names()
    }
    fn dt_limits(&self, model: &Model<D>) -> DtLimits {
        (**self).dt_limits(model)
    }
    fn save_state(&mut self, model: &mut Model<D>) {
        (**self).save_state(model)
    }
    fn restore_state(&mut self, model: &mut Model<D>) {
        (**self).restore_state(model)
    }
    fn predictor(&mut self, model: &mut Model<D>, dt: f64) {
        (**self).predictor(model, dt)
    }
    fn corrector(&mut self, model: &mut Model<D>, dt: f64) {
        (**self).corrector(model, dt)
    }
    fn particle_terms(&self, model: &Model<D>, index: usize) -> ForceSums<f64> {
        (**self).particle_terms(model, index)
    }
    fn wall_heat(&self, model: &Model<D>) -> Vec<f64> {
        (**self).wall_heat(model)
    }
    fn sample(&self, model: &Model<D>, points: &[SamplePoint<D>]) -> Vec<Sample<D>> {
        (**self).sample(model, points)
    }
    fn pair_count(&self) -> Option<usize> {
        (**self).pair_count()
    }
    fn find_unstable(&mut self, model: &mut Model<D>) -> Option<(usize, String)> {
        (**self).find_unstable(model)
    }
    fn sync_host(&mut self, model: &mut Model<D>) {
        (**self).sync_host(model)
    }
    fn timings(&self) -> PassTimings {
        (**self).timings()
    }
    fn reset_timings(&mut self) {
        (**self).reset_timings()
    }
    fn set_profiling(&mut self, on: bool) {
        (**self).set_profiling(on)
    }
    fn sorts(&self) -> (usize, usize) {
        (**self).sorts()
    }
    fn wait(&self) {
        (**self).wait()
    }
    fn summary(&self, model: &Model<D>) -> Summary {
        (**self).summary(model)
    }
}

/// Wall time spent in each pass, accumulated, by pass name in the order the passes first ran.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PassTimings {
    pub passes: Vec<(&'static str, f64)>,
}

impl PassTimings {
    pub fn add(&mut self, pass: &'static str, seconds: f64) {
        match self.passes.iter_mut().find(|(n, _)| *n == pass) {
            Some((_, t)) => *t += seconds,
            None => self.passes.push((pass, seconds)),
        }
    }

    /// Runs `f`, adding its wall time to `pass`.
    pub fn time<R>(&mut self, pass: &'static str, f: impl FnOnce() -> R) -> R {
        let start = std::time::Instant::now();
        let r = f();
        self.add(pass, start.elapsed().as_secs_f64());
        r
    }

    /// Milliseconds per step per pass, and each pass's share.
    pub fn breakdown(&self, steps: u64) -> String {
        let total: f64 = self.passes.iter().map(|p| p.1).sum();
        self.passes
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

/// The timing names of the steps around the passes, shared by the backends.
pub const PREPARE: &str = "sort+neighbours";
pub const INTEGRATE: &str = "integrate";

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

/// A pass beyond those of `passes::declare`, as the CPU runs it: a model-registered term
/// (its fields in the registry, its triple in `Particles::integrated`) joins a CPU backend
/// through [`Cpu::with`] and runs after the built-in passes of each evaluation.
pub trait CpuPass<const D: usize>: Send + Sync {
    fn declaration(&self) -> Pass;
    fn run(&self, model: &mut Model<D>, lists: &NeighbourList);
    /// The dt limits it sets at the current state, in the order its declaration names them.
    fn limits(&self, _model: &Model<D>) -> Vec<Limit> {
        Vec::new()
    }
}

#[derive(Default)]
pub struct Cpu<const D: usize> {
    pub neighbours: NeighbourList,
    pub timings: PassTimings,
    pub sorts: usize,
    /// Passes run after those of `EVALUATION`, in order.
    pub further: Vec<Box<dyn CpuPass<D>>>,
}

impl<const D: usize> Cpu<D> {
    /// This backend, also running `pass` at each evaluation.
    pub fn with(mut self, pass: impl CpuPass<D> + 'static) -> Self {
        self.further.push(Box::new(pass));
        self
    }
}

impl<const D: usize> Backend<D> for Cpu<D> {
    fn name(&self) -> &'static str {
        "cpu"
    }

    fn update_neighbours(&mut self, model: &mut Model<D>) -> Vec<Departure<D>> {
        let mut timings = std::mem::take(&mut self.timings);
        let removed = timings.time(PREPARE, || {
            if self.neighbours.start.len() == model.particles.len() + 1 && !needs_rebuild(model) {
                Vec::new()
            } else {
                let removed = sort_and_drop(model);
                self.neighbours = host_lists(model);
                self.sorts += 1;
                removed
            }
        });
        self.timings = timings;
        removed
    }

    fn restore_neighbours(&mut self, model: &mut Model<D>) {
        self.neighbours = host_lists(model);
    }

    fn run_pass(&mut self, model: &mut Model<D>, pass: &Pass) {
        let nl = &self.neighbours;
        self.timings.time(pass.name, || match *pass {
            EOS => passes::eos::run(model),
            WALL => passes::wall::run(model, nl),
            VISCOSITY => passes::viscosity::run(model, nl),
            CORRECTION => passes::correction::run(model, nl),
            SURFACE => passes::surface::run(model, nl),
            FORCE => passes::force::run(model, nl),
            SHIFTING => passes::shifting::run(model, nl),
            _ => match self.further.iter().find(|p| p.declaration() == *pass) {
                Some(further) => further.run(model, nl),
                None => panic!("the CPU backend runs no pass `{}`", pass.name),
            },
        });
    }

    fn evaluation(&self) -> Vec<Pass> {
        let further = self.further.iter().map(|p| p.declaration());
        EVALUATION.into_iter().chain(further).collect()
    }

    fn dt_limits(&self, model: &Model<D>) -> DtLimits {
        let mut limits = passes::timestep::run(model);
        for pass in &self.further {
            for (name, limit) in pass.declaration().limits.iter().zip(pass.limits(model)) {
                limits.push(name, limit);
            }
        }
        limits
    }

    fn save_state(&mut self, model: &mut Model<D>) {
        passes::integrate::save_state(model);
    }

    fn restore_state(&mut self, model: &mut Model<D>) {
        passes::integrate::restore_state(model);
    }

    fn predictor(&mut self, model: &mut Model<D>, dt: f64) {
        self.timings
            .time(INTEGRATE, || passes::integrate::predictor(model, dt));
    }

    fn corrector(&mut self, model: &mut Model<D>, dt: f64) {
        self.timings
            .time(INTEGRATE, || passes::integrate::corrector(model, dt));
        if let Some(shifting) = model.physics.shifting {
            self.run_pass(model, &SHIFTING);
            self.timings.time(INTEGRATE, || {
                passes::shifting::apply(model, shifting.velocity * dt)
            });
        }
        self.timings
            .time(INTEGRATE, || passes::integrate::seal(model));
    }

    fn particle_terms(&self, model: &Model<D>, index: usize) -> ForceSums<f64> {
        passes::force::particle_terms(model, &self.neighbours, index)
    }

    fn wall_heat(&self, model: &Model<D>) -> Vec<f64> {
        crate::heat::wall_heat_flows(model, &self.neighbours, &model.heat_walls)
    }

    fn pair_count(&self) -> Option<usize> {
        Some(self.neighbours.pair_count())
    }

    fn find_unstable(&mut self, model: &mut Model<D>) -> Option<(usize, String)> {
        unstable_particle(model)
    }

    fn sync_host(&mut self, _model: &mut Model<D>) {}

    fn timings(&self) -> PassTimings {
        self.timings.clone()
    }

    fn reset_timings(&mut self) {
        self.timings = PassTimings::default();
    }

    fn sorts(&self) -> (usize, usize) {
        (0, self.sorts)
    }

    fn sample(&self, model: &Model<D>, points: &[SamplePoint<D>]) -> Vec<Sample<D>> {
        let c = model.particles.core;
        let f = &model.particles.fields;
        let (v, rho, m, t) = (
            f.vector::<D>(c.v),
            f.scalar(c.rho),
            f.scalar(c.m),
            f.scalar(c.t),
        );
        let (kind, fluid) = (f.ints(c.kind), f.ints(c.fluid));
        let k = model.kernel;
        let eos: Vec<Eos<f64>> = (0..model.fluids.len()).map(|i| model.eos(i)).collect();
        let accel = V3::of(&model.physics.external_acceleration());
        let walker = Walker::of(model);
        points
            .par_iter()
            .map(|at| {
                let mut s = sample_sums();
                let offset = V3::of(&sub(&at.sensor, &at.point));
                walker.around(&self.neighbours.cell_start, &at.point, |b, r, r2| {
                    let e = &eos[fluid[b] as usize];
                    sample_pair(
                        &mut s,
                        kind[b],
                        m[b],
                        rho[b],
                        cole_pressure(rho[b], e.rest_at(t[b]), e.stiffness, e.gamma),
                        V3::of(&v[b]),
                        add(offset, r, D as u32),
                        accel,
                        r2,
                        k.h,
                        k.w_norm,
                        D as u32,
                    )
                });
                Sample::from_sums(s.weight, s.wall, s.pressure, s.velocity.to::<D>())
            })
            .collect()
    }
}
