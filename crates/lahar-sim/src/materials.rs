//! The materials table, indexed by the `fluid` field: pair functions receive both particles'
//! parameters from it.

use lahar_physics::eos::stiffness;

#[derive(Clone, Debug, PartialEq)]
pub struct Fluid {
    pub name: String,
    pub rho0: f64,
    pub gamma: f64,
    pub c0: f64,
    /// Dynamic viscosity (Pa s).
    pub mu: f64,
}

impl Fluid {
    /// `B = rho0 c0^2 / gamma`.
    pub fn stiffness(&self) -> f64 {
        stiffness(self.rho0, self.c0, self.gamma)
    }
}
