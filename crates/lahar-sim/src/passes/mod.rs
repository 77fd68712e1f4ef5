//! The named passes of one force evaluation, in the order every backend runs them:
//! equation of state → wall (Adami extrapolation) → viscosity (effective viscosity of
//! each particle) → correction (kernel-gradient correction matrices) → force (continuity,
//! momentum) → dt reduce,
//! then the integrator stages (and, where the case shifts particles, the shifting pass after the
//! corrector). Each pass is one rayon loop here and one kernel on a GPU, and
//! calls the `lahar-physics` formulas; `declare` states what each reads and writes.

pub mod correction;
pub mod declare;
pub mod eos;
pub mod force;
pub mod gather;
pub mod integrate;
pub mod shifting;
pub mod surface;
pub mod timestep;
pub mod viscosity;
pub mod wall;
