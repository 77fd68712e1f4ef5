//! The simulation: time stepping with the predictor–corrector of PHYSICS.md §5, adaptive dt
//! with its limiting term, particles that leave, and the instability check.

use crate::backend::{Backend, Departure};
use crate::model::Model;
use crate::passes::timestep::DtLimits;
use crate::stepper::{Coupler, NoCoupling, PredictorCorrector, StepSize, Stepper, Until};
use crate::vector::Vector;
use std::fmt;

/// What one step did.
#[derive(Clone, Debug)]
pub struct StepInfo {
    pub dt: f64,
    pub limits: DtLimits,
    /// `dt` was shortened below the limits to land on an output time.
    pub shortened: bool,
    pub removed: usize,
}

impl StepInfo {
    /// What chose dt: a limit's name and the particle (by id) that set it, or `output`.
    pub fn limit(&self) -> (&'static str, Option<u32>) {
        if self.shortened {
            ("output", None)
        } else {
            let (name, limit) = self.limits.limiting();
            (name, Some(limit.id))
        }
    }
}

/// Why a run stopped before its end.
#[derive(Clone, Debug, PartialEq)]
pub enum Failure {
    Unstable(Box<Instability>),
    TooManyLeft {
        removed: usize,
        initial: usize,
        max_fraction: f64,
    },
    /// Fluid left a sealed box: the volume it holds is no longer the fluid's.
    LeftSealedBox {
        removed: usize,
    },
}

/// A particle whose state became non-finite or whose density left the allowed range.
#[derive(Clone, Debug, PartialEq)]
pub struct Instability {
    pub step: u64,
    pub time: f64,
    pub id: u32,
    pub position: Vec<f64>,
    pub quantity: String,
    /// The largest term of the particle's rates in the evaluation that produced the state
    /// (non-finite terms first), with its magnitude.
    pub term: (&'static str, f64),
    pub terms: Vec<(&'static str, f64)>,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::Unstable(i) => {
                write!(
                    f,
                    "unstable at step {} (t = {:.6} s): particle {} at {:?}: {}; largest term: {} ({:.3e}); terms:",
                    i.step, i.time, i.id, i.position, i.quantity, i.term.0, i.term.1
                )?;
                for (name, v) in &i.terms {
                    write!(f, " {name} {v:.3e};")?;
                }
                Ok(())
            }
            Failure::TooManyLeft {
                removed,
                initial,
                max_fraction,
            } => write!(
                f,
                "{removed} of {initial} fluid particles left the domain, more than the allowed fraction {max_fraction}"
            ),
            Failure::LeftSealedBox { removed } => write!(
                f,
                "{removed} fluid particles left a sealed box (`boundary.sealed`): the volume it holds is no longer its fluid's, and each would lower its pressure level by its own volume's worth; removed.csv says how they left"
            ),
        }
    }
}

pub struct Simulation<const D: usize, B: Backend<D>> {
    pub model: Model<D>,
    pub backend: B,
    pub stepper: Box<dyn Stepper<D>>,
    pub coupler: Box<dyn Coupler<D>>,
    pub time: f64,
    pub step: u64,
    /// Fluid particles removed so far because they left the domain.
    pub removed: usize,
    /// Those removed since the run last took them (`take_departures`).
    departures: Vec<Departure<D>>,
    pub last: Option<StepInfo>,
    /// A time the next step must not pass (the next output): a longer step is shortened to
    /// end on it.
    pub stop_at: f64,
}

impl<const D: usize, B: Backend<D>> Simulation<D, B> {
    pub fn new(model: Model<D>, backend: B) -> Self {
        Simulation {
            model,
            backend,
            stepper: Box::new(PredictorCorrector),
            coupler: Box::new(NoCoupling),
            time: 0.0,
            step: 0,
            removed: 0,
            departures: Vec::new(),
            last: None,
            stop_at: f64::INFINITY,
        }
    }

    /// The dt limits at the current state, without stepping (for `lahar check`).
    pub fn initial_limits(&mut self) -> DtLimits {
        self.backend.update_neighbours(&mut self.model);
        self.backend.evaluate(&mut self.model);
        self.backend.dt_limits(&self.model)
    }

    /// Brings the derived fields that output shows up to date with the current state. The
    /// corrector may have moved particles past the lists' skin, so the lists are checked
    /// first (and particles that left are removed and counted, as the next step would).
    pub fn refresh_for_output(&mut self) {
        let left = self.backend.update_neighbours(&mut self.model);
        self.depart(left);
        self.backend.refresh_derived(&mut self.model);
    }

    fn depart(&mut self, left: Vec<Departure<D>>) -> usize {
        self.removed += left.len();
        let n = left.len();
        self.departures.extend(left);
        n
    }

    /// The fluid particles removed since the last call, in the order they were removed.
    pub fn take_departures(&mut self) -> Vec<Departure<D>> {
        std::mem::take(&mut self.departures)
    }

    /// The time left to `stop_at`; unbounded once it is reached (a rounding remainder must
    /// not make a step of nothing).
    fn time_to_stop(&self) -> f64 {
        let left = self.stop_at - self.time;
        if left > 1e-12 * self.stop_at.abs().max(1.0) {
            left
        } else {
            f64::INFINITY
        }
    }

    /// Advances one step. On failure state n is restored, so the caller can write it.
    pub fn step(&mut self) -> Result<StepInfo, Failure> {
        // Walls that follow a temperature table hold their value at the step's start over it.
        if !self.model.wall_schedules.is_empty() {
            self.model.schedule_walls(self.time);
        }
        let left = self.backend.update_neighbours(&mut self.model);
        let mut removed = self.depart(left);
        let m = &self.model;
        if m.physics.sealed.is_some() && self.removed > 0 {
            return Err(Failure::LeftSealedBox {
                removed: self.removed,
            });
        }
        if self.removed as f64 > m.leaving.max_fraction * m.initial_fluid as f64 {
            return Err(Failure::TooManyLeft {
                removed: self.removed,
                initial: m.initial_fluid,
                max_fraction: m.leaving.max_fraction,
            });
        }
        let at_most = self.time_to_stop();
        let stepped = self.stepper.step(
            &mut self.backend,
            &mut self.model,
            self.coupler.as_mut(),
            StepSize::Limited { at_most },
            Until::End,
        );
        removed += self.depart(stepped.removed);
        let (dt, limits, shortened) = (stepped.dt, stepped.limits, stepped.shortened);
        if let Some((index, quantity)) = self.backend.find_unstable(&mut self.model) {
            return Err(self.diagnose(index, quantity, dt));
        }
        self.time += dt;
        self.step += 1;
        let info = StepInfo {
            dt,
            limits,
            shortened,
            removed,
        };
        self.last = Some(info.clone());
        Ok(info)
    }

    /// Re-evaluates the failing particle's terms at the predictor state that produced its
    /// bad state, then restores state n.
    fn diagnose(&mut self, index: usize, quantity: String, dt: f64) -> Failure {
        let c = self.model.particles.core;
        let id = self.model.particles.fields.ints(c.id)[index];
        let bad_position: Vector<D> = self.model.particles.fields.vector::<D>(c.x)[index];
        self.backend.restore_state(&mut self.model);
        self.stepper.step(
            &mut self.backend,
            &mut self.model,
            self.coupler.as_mut(),
            StepSize::Given(dt),
            Until::LastEvaluation,
        );
        let terms = self.backend.particle_terms(&self.model, index);
        self.backend.restore_state(&mut self.model);
        self.backend.evaluate(&mut self.model);
        let named = terms.named(
            self.model.particles.heat.is_some(),
            !self.model.physics.interfaces.is_empty(),
        );
        let term = named
            .iter()
            .copied()
            .max_by(|a, b| {
                let key = |v: f64| if v.is_finite() { (0, v) } else { (1, 0.0) };
                key(a.1)
                    .partial_cmp(&key(b.1))
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
            .unwrap_or(("none", 0.0));
        Failure::Unstable(Box::new(Instability {
            step: self.step,
            time: self.time,
            id,
            position: bad_position.to_vec(),
            quantity,
            term,
            terms: named.to_vec(),
        }))
    }
}

impl std::error::Error for Failure {}
