//! The materials table, indexed by the `fluid` field: pair functions receive both particles'
//! parameters from it. Each fluid carries its equation of state and its rheology
//! (PHYSICS.md §2 and §4), whose parameters may depend on temperature.

use lahar_physics::codes;
use lahar_physics::eos::{Eos, stiffness};
use lahar_physics::rheology::{
    bi_viscosity, exponential_law, papanastasiou_viscosity, table_segment, vft_law,
};
use std::fmt;

/// A rheological parameter as a function of temperature.
#[derive(Clone, Debug, PartialEq)]
pub enum Parameter {
    Constant(f64),
    /// `value exp(-b (T - reference))`.
    Exponential {
        value: f64,
        b: f64,
        reference: f64,
    },
    /// `log10 p = a + b / (T - c)`, T in kelvin.
    Vft {
        a: f64,
        b: f64,
        c: f64,
    },
    /// Piecewise linear through `(temperature[i], value[i])` (increasing temperatures), held
    /// at the end values outside.
    Table {
        temperature: Vec<f64>,
        value: Vec<f64>,
    },
}

impl Parameter {
    pub fn at(&self, t: f64) -> f64 {
        match self {
            Parameter::Constant(v) => *v,
            Parameter::Exponential {
                value,
                b,
                reference,
            } => exponential_law(*value, *b, t, *reference),
            Parameter::Vft { a, b, c } => vft_law(*a, *b, *c, t, std::f64::consts::LN_10, f64::MAX),
            Parameter::Table { temperature, value } => {
                let last = temperature.len() - 1;
                if t <= temperature[0] {
                    value[0]
                } else if t >= temperature[last] {
                    value[last]
                } else {
                    let i = temperature.partition_point(|&ti| ti <= t) - 1;
                    table_segment(
                        t,
                        temperature[i],
                        value[i],
                        temperature[i + 1],
                        value[i + 1],
                    )
                }
            }
        }
    }

    /// The same law times `factor` (kinematic to dynamic viscosity).
    pub fn scaled(&self, factor: f64) -> Parameter {
        match self {
            Parameter::Constant(v) => Parameter::Constant(v * factor),
            Parameter::Exponential {
                value,
                b,
                reference,
            } => Parameter::Exponential {
                value: value * factor,
                b: *b,
                reference: *reference,
            },
            Parameter::Vft { a, b, c } => Parameter::Vft {
                a: a + factor.log10(),
                b: *b,
                c: *c,
            },
            Parameter::Table { temperature, value } => Parameter::Table {
                temperature: temperature.clone(),
                value: value.iter().map(|v| v * factor).collect(),
            },
        }
    }

    pub fn constant(&self) -> Option<f64> {
        match self {
            Parameter::Constant(v) => Some(*v),
            _ => None,
        }
    }
}

impl fmt::Display for Parameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Parameter::Constant(v) => write!(f, "{v}"),
            Parameter::Exponential {
                value,
                b,
                reference,
            } => {
                write!(f, "{value:e} exp(-{b} (T - {reference}))")
            }
            Parameter::Vft { a, b, c } => write!(f, "10^({a} + {b} / (T - {c}))"),
            Parameter::Table { temperature, value } => {
                write!(f, "table T {temperature:?} -> {value:?}")
            }
        }
    }
}

/// How the yield stress is made finite at zero shear rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Regularisation {
    /// `tau0 m_r phi(m_r gd)` (Papanastasiou; Zhu et al. 2005), `m_r` in seconds.
    Papanastasiou { time: f64 },
    /// `tau0 / gd`, capped at the maximum viscosity.
    BiViscosity,
}

/// A Herschel–Bulkley fluid `tau = tau0 + K gd^n`; Newtonian when `tau0 = 0` and `n = 1`.
#[derive(Clone, Debug, PartialEq)]
pub struct Rheology {
    /// K (Pa s^n); the viscosity of a Newtonian fluid.
    pub consistency: Parameter,
    /// n.
    pub index: Parameter,
    /// tau0 (Pa).
    pub yield_stress: Parameter,
    pub regularisation: Regularisation,
    /// `gd_min` (1/s): the shear rate below which the power-law term is held.
    pub min_shear_rate: f64,
    /// `mu_max` (Pa s), infinite when uncapped.
    pub max_viscosity: f64,
}

impl Rheology {
    pub fn newtonian(mu: Parameter) -> Self {
        Rheology {
            consistency: mu,
            index: Parameter::Constant(1.0),
            yield_stress: Parameter::Constant(0.0),
            regularisation: Regularisation::BiViscosity,
            min_shear_rate: 0.0,
            max_viscosity: f64::INFINITY,
        }
    }

    /// Whether the viscosity depends on the shear rate (so the viscosity pass must compute it).
    pub fn needs_shear_rate(&self) -> bool {
        self.index != Parameter::Constant(1.0) || self.yield_stress != Parameter::Constant(0.0)
    }

    /// Effective viscosity (PHYSICS.md §4) at shear rate `gd` and temperature `t`.
    pub fn viscosity(&self, gd: f64, t: f64) -> f64 {
        let (k, n, tau0) = (
            self.consistency.at(t),
            self.index.at(t),
            self.yield_stress.at(t),
        );
        let (gd_min, mu_max) = (self.min_shear_rate, self.max_viscosity);
        match self.regularisation {
            Regularisation::Papanastasiou { time } => {
                papanastasiou_viscosity(k, n, tau0, time, gd, gd_min, mu_max)
            }
            Regularisation::BiViscosity => bi_viscosity(k, n, tau0, gd, gd_min, mu_max),
        }
    }
}

impl fmt::Display for Rheology {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.needs_shear_rate() {
            return write!(f, "Newtonian, mu = {} Pa s", self.consistency);
        }
        write!(
            f,
            "Herschel-Bulkley, K = {} Pa s^n, n = {}, tau0 = {} Pa",
            self.consistency, self.index, self.yield_stress
        )?;
        if self.yield_stress != Parameter::Constant(0.0) {
            match self.regularisation {
                Regularisation::Papanastasiou { time } => {
                    write!(f, ", Papanastasiou m_r = {time} s")?
                }
                Regularisation::BiViscosity => write!(f, ", bi-viscosity")?,
            }
        }
        write!(
            f,
            ", gd_min = {} 1/s, mu_max = {} Pa s",
            self.min_shear_rate, self.max_viscosity
        )
    }
}

/// How a fluid conducts and stores heat (PHYSICS.md §3).
#[derive(Clone, Debug, PartialEq)]
pub struct Thermal {
    /// k (W/(m K)).
    pub conductivity: Parameter,
    /// cp (J/(kg K)).
    pub specific_heat: Parameter,
    /// The volumetric thermal expansion coefficient (1/K); zero for none.
    pub expansion: f64,
}

/// What a wall does to heat (`lahar_physics::interaction::heat`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WallHeat {
    Adiabatic,
    /// Its face held at this temperature (K).
    Isothermal(f64),
    /// Its face held at the temperature of the model's wall schedule of this index
    /// (`Model::wall_schedules`), which the wall pass sets at each step.
    Scheduled(u32),
    /// This flux (W/m^2) into the fluid through its face.
    HeatFlux(f64),
}

impl WallHeat {
    /// Its code (`lahar_physics::codes`), the temperature it holds and the flux it gives.
    pub fn code(&self) -> (u32, Option<f64>, f64) {
        match *self {
            WallHeat::Adiabatic => (codes::ADIABATIC, None, 0.0),
            WallHeat::Isothermal(t) => (codes::ISOTHERMAL, Some(t), 0.0),
            WallHeat::Scheduled(_) => (codes::ISOTHERMAL, None, 0.0),
            WallHeat::HeatFlux(q) => (codes::HEAT_FLUX, None, q),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Fluid {
    pub name: String,
    pub rho0: f64,
    pub gamma: f64,
    pub c0: f64,
    pub rheology: Rheology,
    /// Initial temperature of its particles (K).
    pub temperature: f64,
    /// Its conduction, in a case that conducts heat.
    pub thermal: Option<Thermal>,
}

impl Fluid {
    /// `B = rho0 c0^2 / gamma`.
    pub fn stiffness(&self) -> f64 {
        stiffness(self.rho0, self.c0, self.gamma)
    }

    /// `(k, cp)` at temperature `t`: `(0, 1)` for a fluid that conducts nothing, whose
    /// particles then keep their temperature.
    pub fn heat_properties(&self, t: f64) -> (f64, f64) {
        self.thermal.as_ref().map_or((0.0, 1.0), |th| {
            (th.conductivity.at(t), th.specific_heat.at(t))
        })
    }

    /// The equation of state as the interactions read it, with the rest-density form's
    /// `(alpha, T_ref)` (`Physics::rest_expansion`).
    pub fn eos(&self, (expansion, reference_temperature): (f64, f64)) -> Eos<f64> {
        Eos {
            rho0: self.rho0,
            stiffness: self.stiffness(),
            gamma: self.gamma,
            expansion,
            reference_temperature,
        }
    }
}
