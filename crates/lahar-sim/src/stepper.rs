//! Time steppers and couplers. A stepper advances the state by one step through the
//! backend's primitives; [`PredictorCorrector`] (PHYSICS.md §5) is the one so far, and a
//! semi-implicit stepper will sit beside it. A coupler is called after the force evaluation of
//! each stage, before the state is advanced (a rigid-body engine will read the fluid's forces
//! on its bodies there and move their walls); [`NoCoupling`] does nothing.

use crate::backend::{Backend, Departure};
use crate::model::Model;
use crate::passes::timestep::DtLimits;

/// The stage of a step whose evaluation has just been done.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    Predictor,
    Corrector,
}

pub trait Coupler<const D: usize> {
    fn couple(&mut self, model: &mut Model<D>, stage: Stage, dt: f64);
}

/// Nothing is coupled to the particles.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoCoupling;

impl<const D: usize> Coupler<D> for NoCoupling {
    fn couple(&mut self, _model: &mut Model<D>, _stage: Stage, _dt: f64) {}
}

/// How far a step goes: to its end, or only up to its last force evaluation (a diagnosis
/// then reads the terms that produced the step's final state).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Until {
    End,
    LastEvaluation,
}

/// How a step's dt is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepSize {
    /// The limits at state n choose it, shortened to `at_most` (the time left to an output
    /// that the step must land on).
    Limited {
        at_most: f64,
    },
    Given(f64),
}

/// What a step did.
#[derive(Clone, Debug)]
pub struct Stepped<const D: usize> {
    pub dt: f64,
    /// The limits at state n, which chose `dt` unless it was given or shortened.
    pub limits: DtLimits,
    /// `dt` was shortened below the limits to land on an output time.
    pub shortened: bool,
    /// Fluid particles that left the domain during the step (removed at a re-sort).
    pub removed: Vec<Departure<D>>,
}

pub trait Stepper<const D: usize> {
    fn name(&self) -> &'static str;
    /// One step from the current state, which is saved first (so that `restore_state` gives
    /// it back).
    fn step(
        &mut self,
        backend: &mut dyn Backend<D>,
        model: &mut Model<D>,
        coupler: &mut dyn Coupler<D>,
        size: StepSize,
        until: Until,
    ) -> Stepped<D>;
}

/// The predictor–corrector of PHYSICS.md §5: rates at state n, a half step, rates there, a
/// full step from state n with them.
#[derive(Clone, Copy, Debug, Default)]
pub struct PredictorCorrector;

impl<const D: usize> Stepper<D> for PredictorCorrector {
    fn name(&self) -> &'static str {
        "predictor-corrector"
    }

    fn step(
        &mut self,
        backend: &mut dyn Backend<D>,
        model: &mut Model<D>,
        coupler: &mut dyn Coupler<D>,
        size: StepSize,
        until: Until,
    ) -> Stepped<D> {
        backend.save_state(model);
        backend.evaluate(model);
        let limits = backend.dt_limits(model);
        let (dt, shortened) = match size {
            StepSize::Limited { at_most } if at_most < limits.dt() => (at_most, true),
            StepSize::Limited { .. } => (limits.dt(), false),
            StepSize::Given(dt) => (dt, false),
        };
        coupler.couple(model, Stage::Predictor, dt);
        backend.predictor(model, dt);
        let removed = backend.update_neighbours(model);
        backend.evaluate(model);
        if until == Until::End {
            coupler.couple(model, Stage::Corrector, dt);
            backend.corrector(model, dt);
        }
        Stepped {
            dt,
            limits,
            shortened,
            removed,
        }
    }
}
