//! The model: particles, materials and the physics terms that act on them, with every option
//! resolved (no defaults are applied past this point).

use crate::heat::{HeatWall, WallSchedule};
use crate::materials::Fluid;
use crate::particles::{Kind, Particles};
use crate::space::Space;
use crate::vector::Vector;
use lahar_physics::eos::{Eos, rest_density};
use lahar_physics::kernel::KernelConsts;
use lahar_physics::timestep::LIMITS;

/// Time-step coefficients of PHYSICS.md §5.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DtCoefficients {
    pub force: f64,
    pub sound: f64,
    pub viscous: f64,
    pub thermal: f64,
    /// The capillary limit itself, a constant of the case (`timestep::CAPILLARY`): the least
    /// over its interfaces, unbounded without surface tension.
    pub capillary: f64,
}

impl DtCoefficients {
    /// The coefficient of each entry of `lahar_physics::timestep::LIMITS`.
    pub fn of_limits(&self) -> [f64; LIMITS.len()] {
        [
            self.force,
            self.sound,
            self.viscous,
            self.thermal,
            self.capillary,
        ]
    }
}

impl Default for DtCoefficients {
    fn default() -> Self {
        DtCoefficients {
            force: 0.3,
            sound: 0.3,
            viscous: 0.125,
            thermal: 0.1,
            capillary: f64::INFINITY,
        }
    }
}

/// Molteni–Colagrossi density diffusion between particles of the same fluid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DensityDiffusion {
    pub delta: f64,
    /// Subtract the density difference that hydrostatic equilibrium sustains.
    pub hydrostatic_correction: bool,
}

/// Monaghan's artificial viscosity: `alpha` in fluid pairs, `alpha wall_factor` in a fluid
/// particle's pairs with walls, where with `wall_normal_only` it damps only the relative
/// velocity along the wall's normal in front of the wall's face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArtificialViscosity {
    pub alpha: f64,
    pub wall_factor: f64,
    pub wall_normal_only: bool,
}

/// Delta-plus particle shifting (Sun et al. 2017): `velocity` is the `U` of its coefficient
/// `4 h U dt`, the flow's reference speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shifting {
    pub velocity: f64,
}

/// How the fluids' thermal expansion coefficients act (`[heat] expansion`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExpansionForm {
    /// Gravity acts only through the buoyancy `-beta (T - T_ref) g` of each fluid particle
    /// (`lahar_physics::interaction::heat::buoyancy`), the uniform `rho0 g` being absorbed in
    /// the pressure.
    Boussinesq,
    /// Each fluid particle's rest density is `rho0 (1 - alpha (T - T_ref))` in its equation
    /// of state (`lahar_physics::eos::rest_density`), and gravity acts whole.
    RestDensity,
}

/// Thermal expansion: its form and the temperature it is measured from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Expansion {
    pub form: ExpansionForm,
    pub reference_temperature: f64,
}

/// Several fluids in the number-density form (`lahar_physics::interaction::force`), with
/// Grenier's repulsion `interface_repulsion` between particles of different fluids, and the
/// pressure such a pair takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NumberDensity {
    pub interface_repulsion: f64,
    pub interface_pressure: InterfacePressure,
}

/// The pressure in the number-density pressure term between particles of different fluids
/// (`[multifluid] interface_pressure`; `lahar_physics::codes::OWN_PRESSURE` and the others).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InterfacePressure {
    /// Each its own (Grenier et al. 2009).
    Own,
    /// The density-weighted pressure both share (Hu & Adams 2006): a drop of water in air
    /// holds its Laplace pressure without a gap opening around it.
    Shared,
    /// The acoustic Riemann solution's (Rezavand, Zhang & Hu 2020): the impedance-weighted
    /// pressure with the limited dissipation of an approach, the fluids sharing one sound
    /// speed instead of one stiffness, so that air does not set the time step.
    Riemann,
}

impl InterfacePressure {
    pub fn code(self) -> u32 {
        match self {
            InterfacePressure::Own => lahar_physics::codes::OWN_PRESSURE,
            InterfacePressure::Shared => lahar_physics::codes::SHARED_PRESSURE,
            InterfacePressure::Riemann => lahar_physics::codes::RIEMANN_PRESSURE,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            InterfacePressure::Own => "own",
            InterfacePressure::Shared => "shared",
            InterfacePressure::Riemann => "riemann",
        }
    }
}

/// A sum over a sealed box's fluid particles at the start, from the case's state, as the
/// host sums it and as a device that keeps masses and fluid constants in f32 does (each
/// rounded by its own fraction of an ulp): a device's host copy holds the rounded masses once
/// it has synchronised, so the device's start comes from the case, not from the state it
/// uploads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summed {
    pub host: f64,
    pub device: f64,
}

/// What a sealed box holds (`lahar_physics::sealed`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SealedVolume {
    /// The fluid volume `sum m / rho` at the start.
    pub volume: Summed,
    /// Where the fluids expand with temperature (the rest-density form), their rest volume
    /// `sum m / rho0(T)` at the start: the box then holds its volume scaled by the rest
    /// volume's change (`lahar_physics::sealed::held_volume`).
    pub rest: Option<Summed>,
}

/// Surface tension `sigma` (N/m) between two fluids (`lahar_physics::interaction::surface`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interface {
    pub fluids: [u32; 2],
    pub sigma: f64,
}

/// The physics terms and their parameters. An absent term is `None` and costs nothing.
#[derive(Clone, Debug, PartialEq)]
pub struct Physics<const D: usize> {
    pub gravity: Vector<D>,
    pub body_force: Vector<D>,
    pub density_diffusion: Option<DensityDiffusion>,
    /// Monaghan artificial viscosity.
    pub artificial_viscosity: Option<ArtificialViscosity>,
    /// Clamp extrapolated wall pressures at zero (free surfaces).
    pub clamp_wall_pressure: bool,
    /// Where the fluids fill a sealed box, the total fluid volume held after each step
    /// (`lahar_physics::sealed`).
    pub sealed: Option<SealedVolume>,
    /// The pressure the pressure term measures from, in a box the fluid fills
    /// (`lahar_physics::interaction::force::measured_pressure`); zero elsewhere.
    pub reference_pressure: f64,
    /// Renormalise kernel gradients (`lahar_physics::interaction::correction`).
    pub kernel_correction: bool,
    /// Divide the kernel gradient by its moment measured on the particles at each force
    /// evaluation (`lahar_physics::interaction::force::packing`).
    pub measured_gradient: bool,
    /// Particle shifting after each step (`lahar_physics::interaction::shifting`).
    pub shifting: Option<Shifting>,
    /// Thermal expansion, where a fluid expands.
    pub expansion: Option<Expansion>,
    /// The number-density form of continuity and the pressure term (several fluids); the
    /// mass form where `None`.
    pub number_density: Option<NumberDensity>,
    /// Surface tension between pairs of fluids; a fluid has at most one interface.
    pub interfaces: Vec<Interface>,
    pub dt: DtCoefficients,
    /// Largest |rho/rho0 - 1| before the run is stopped as unstable.
    pub max_density_deviation: f64,
}

impl<const D: usize> Physics<D> {
    /// The least density a run allows, over the rest density: below it a fluid particle is
    /// unstable, and a wall's pressure is not let below that density's (the suction floor).
    pub fn min_density_ratio(&self) -> f64 {
        (1.0 - self.max_density_deviation).max(0.0)
    }

    /// The interface partner of fluid `fluid` and the interface's sigma, where it has one.
    pub fn partner(&self, fluid: u32) -> Option<(u32, f64)> {
        self.interfaces.iter().find_map(|i| match i.fluids {
            [a, b] if a == fluid => Some((b, i.sigma)),
            [a, b] if b == fluid => Some((a, i.sigma)),
            _ => None,
        })
    }

    /// The reference temperature of the Boussinesq form, where the case takes it.
    pub fn boussinesq(&self) -> Option<f64> {
        self.expansion
            .filter(|e| e.form == ExpansionForm::Boussinesq)
            .map(|e| e.reference_temperature)
    }

    /// The rest-density form's `(alpha, T_ref)` of fluid `fluid`, `(0, 0)` under any other
    /// (`lahar_physics::eos::rest_density` then gives `rho0` exactly).
    pub fn rest_expansion(&self, fluid: &Fluid) -> (f64, f64) {
        match (self.expansion, &fluid.thermal) {
            (
                Some(Expansion {
                    form: ExpansionForm::RestDensity,
                    reference_temperature,
                }),
                Some(th),
            ) => (th.expansion, reference_temperature),
            _ => (0.0, 0.0),
        }
    }

    /// Gravity plus the constant body force: the acceleration every fluid particle feels
    /// (the body force alone under the Boussinesq form, where gravity acts as buoyancy).
    pub fn external_acceleration(&self) -> Vector<D> {
        let g = if self.boussinesq().is_some() {
            0.0
        } else {
            1.0
        };
        std::array::from_fn(|k| g * self.gravity[k] + self.body_force[k])
    }
}

/// What happens to fluid particles that leave the domain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeavingPolicy {
    /// Abort once more than this fraction of the initial fluid particles has left.
    pub max_fraction: f64,
}

#[derive(Clone, Debug)]
pub struct Model<const D: usize> {
    pub particles: Particles,
    pub fluids: Vec<Fluid>,
    pub dp: f64,
    pub kernel: KernelConsts,
    pub space: Space<D>,
    pub physics: Physics<D>,
    pub leaving: LeavingPolicy,
    /// Fluid particles at the start, for the leaving fraction.
    pub initial_fluid: usize,
    /// The walls that exchange heat with the fluid (`heat.csv`).
    pub heat_walls: Vec<HeatWall>,
    /// The isothermal walls' temperatures that follow a table in time, and each one's value
    /// now (`Model::schedule_walls`), which the wall pass gives their particles.
    pub wall_schedules: Vec<WallSchedule>,
    pub scheduled_temperatures: Vec<f64>,
}

impl<const D: usize> Model<D> {
    /// Sets the scheduled wall temperatures to their values at time `t`; the next wall pass
    /// gives them to the wall particles.
    pub fn schedule_walls(&mut self, t: f64) {
        self.scheduled_temperatures = self.wall_schedules.iter().map(|s| s.at(t)).collect();
    }

    pub fn h(&self) -> f64 {
        self.kernel.h
    }

    /// Whether fluid particles' rest densities differ: several fluids, or the rest-density
    /// form of thermal expansion (`ForceConsts::several_rest_densities`).
    pub fn several_rest_densities(&self) -> bool {
        self.fluids.len() > 1
            || self
                .physics
                .expansion
                .is_some_and(|e| e.form == ExpansionForm::RestDensity)
    }

    /// Fluid `fluid`'s equation of state, with its rest-density expansion where the case
    /// takes that form.
    pub fn eos(&self, fluid: usize) -> Eos<f64> {
        let fl = &self.fluids[fluid];
        fl.eos(self.physics.rest_expansion(fl))
    }

    /// The fluid's rest volume `sum m / rho0(T)` in index order, its masses, rest densities
    /// and expansions first passed through `round` (to f32 for what a device starts from;
    /// a device keeps temperatures and their reference in f64).
    pub fn rest_volume(&self, round: impl Fn(f64) -> f64) -> f64 {
        let c = self.particles.core;
        let f = &self.particles.fields;
        let (m, t, kind, fluid) = (
            f.scalar(c.m),
            f.scalar(c.t),
            f.ints(c.kind),
            f.ints(c.fluid),
        );
        let eos: Vec<_> = (0..self.fluids.len()).map(|i| self.eos(i)).collect();
        (0..m.len())
            .filter(|&i| kind[i] == Kind::FLUID)
            .map(|i| {
                let e = &eos[fluid[i] as usize];
                let rest = rest_density(
                    round(e.rho0),
                    round(e.expansion),
                    t[i],
                    e.reference_temperature,
                );
                round(m[i]) / rest
            })
            .sum()
    }

    /// Renormalises the kernel gradient by the mean moment `moment / count` that its current
    /// gradient measured over `count` fluid particles with complete neighbourhoods; unchanged
    /// where there are none (a fluid of splashes only keeps its last normalisation).
    pub fn renormalise_gradient(&mut self, moment: f64, count: f64) {
        if count > 0.0 && moment > 0.0 {
            self.kernel = self.kernel.renormalised(moment / count);
        }
    }

    /// Search radius of the neighbour lists: the kernel support plus a skin, so that lists
    /// stay valid over several steps.
    pub fn search_radius(&self) -> f64 {
        search_radius(self.kernel.h)
    }

    /// Lists are rebuilt once a particle has moved this far since the last build (two
    /// particles approaching each other by this much use up the skin).
    pub fn rebuild_displacement(&self) -> f64 {
        0.5 * (self.search_radius() - self.kernel.support())
    }
}

/// Skin of the neighbour lists, in units of h.
pub const SKIN: f64 = 0.3;

/// `(2 + SKIN) h`: see [`Model::search_radius`].
pub fn search_radius(h: f64) -> f64 {
    (2.0 + SKIN) * h
}
