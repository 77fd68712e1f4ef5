//! The passes as declarations: what each reads and writes of the particle fields (by their
//! registry names) and its shape. The GPU backend binds every kernel's buffers by these
//! names (a test holds each kernel's bindings to its pass), and a distributed backend will
//! exchange exactly the halos of what a gather reads.

use lahar_physics::timestep::LIMITS;

/// How a pass visits the particles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// Each particle (or point) sums over its neighbours: needs the neighbours' `reads`.
    Gather,
    /// Each particle on its own.
    PerParticle,
    /// A minimum or sum over all particles.
    Reduction,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pass {
    pub name: &'static str,
    pub shape: Shape,
    pub reads: &'static [&'static str],
    pub writes: &'static [&'static str],
    /// The dt limits it sets, by name (each joins the named list of `DtLimits`).
    pub limits: &'static [&'static str],
}

impl Pass {
    /// Whether the pass reads or writes the field `name`.
    pub fn touches(&self, name: &str) -> bool {
        self.reads.contains(&name) || self.writes.contains(&name)
    }
}

pub const EOS: Pass = Pass {
    name: "eos",
    shape: Shape::PerParticle,
    reads: &["density", "temperature", "kind", "fluid"],
    writes: &["pressure", "sound_speed"],
    limits: &[],
};

/// Walls read their fluid neighbours' pressure and density and write their own (and, with
/// several fluids, the pressure they show each fluid); an isothermal wall that follows a
/// table takes its temperature now.
pub const WALL: Pass = Pass {
    name: "wall",
    shape: Shape::Gather,
    reads: &[
        "position",
        "velocity",
        "acceleration",
        "kind",
        "fluid",
        "pressure",
        "density",
        "wall_schedule",
    ],
    writes: &[
        "pressure",
        "density",
        "wall_velocity",
        "wall_fluid_pressure",
        "temperature",
    ],
    limits: &[],
};

pub const VISCOSITY: Pass = Pass {
    name: "viscosity",
    shape: Shape::Gather,
    reads: &[
        "position",
        "velocity",
        "wall_velocity",
        "density",
        "mass",
        "temperature",
        "kind",
        "fluid",
    ],
    writes: &["viscosity", "shear_rate", "conductivity", "specific_heat"],
    limits: &[],
};

/// Each fluid particle's kernel-gradient correction matrix, from its neighbours' volumes
/// (the walls' after the wall pass).
pub const CORRECTION: Pass = Pass {
    name: "correction",
    shape: Shape::Gather,
    reads: &["position", "density", "mass", "kind"],
    writes: &["correction"],
    limits: &[],
};

/// Each fluid particle's colour gradient toward its fluid's interface partner, where the case
/// has surface tension (`lahar_physics::interaction::surface`).
pub const SURFACE: Pass = Pass {
    name: "surface",
    shape: Shape::Gather,
    reads: &["position", "density", "mass", "kind", "fluid"],
    writes: &["colour_gradient"],
    limits: &[],
};

/// Where the case conducts heat, also each fluid particle's temperature rate
/// (`lahar_physics::interaction::heat`).
pub const FORCE: Pass = Pass {
    name: "force",
    shape: Shape::Gather,
    reads: &[
        "position",
        "velocity",
        "wall_velocity",
        "wall_normal",
        "wall_depth",
        "density",
        "pressure",
        "mass",
        "viscosity",
        "sound_speed",
        "correction",
        "kind",
        "fluid",
        "temperature",
        "conductivity",
        "specific_heat",
        "wall_thermal",
        "wall_heat_flux",
        "colour_gradient",
        "wall_fluid_pressure",
    ],
    writes: &["acceleration", "density_rate", "temperature_rate"],
    limits: &[],
};

pub const DT: Pass = Pass {
    name: "dt",
    shape: Shape::Reduction,
    reads: &[
        "velocity",
        "acceleration",
        "density",
        "viscosity",
        "sound_speed",
        "conductivity",
        "specific_heat",
        "kind",
        "id",
    ],
    writes: &[],
    limits: &LIMITS,
};

/// Probes and gauges: a gather at points.
pub const SAMPLE: Pass = Pass {
    name: "sample",
    shape: Shape::Gather,
    reads: &[
        "position",
        "velocity",
        "density",
        "temperature",
        "mass",
        "kind",
        "fluid",
    ],
    writes: &[],
    limits: &[],
};

/// Whether every fluid particle's state is finite and its density within range (after each
/// step; the first failing particle is then found on the host).
pub const STABILITY: Pass = Pass {
    name: "stability",
    shape: Shape::Reduction,
    reads: &[
        "position",
        "velocity",
        "density",
        "temperature",
        "kind",
        "fluid",
    ],
    writes: &[],
    limits: &[],
};

/// A sealed box's pressure shift after the step (`lahar_physics::sealed`): the fluid's
/// volume, compliance and rest volume summed, then every fluid particle's density moved by
/// the one shift that gives the volume it holds.
pub const SEAL: Pass = Pass {
    name: "seal",
    shape: Shape::Reduction,
    reads: &[
        "mass",
        "density",
        "sound_speed",
        "temperature",
        "kind",
        "fluid",
    ],
    writes: &["density"],
    limits: &[],
};

/// Whether the neighbour lists still hold: no particle past the skin, no fluid particle out.
pub const LISTS_CHECK: Pass = Pass {
    name: "lists_check",
    shape: Shape::Reduction,
    reads: &["position", "position_at_list_build", "kind"],
    writes: &[],
    limits: &[],
};

/// The global diagnostics (kinetic energy, count, volume, momentum, thermal energy; each
/// fluid's volume and centroid where there are several).
pub const SUMMARY: Pass = Pass {
    name: "summary",
    shape: Shape::Reduction,
    reads: &[
        "position",
        "velocity",
        "mass",
        "density",
        "temperature",
        "specific_heat",
        "kind",
        "fluid",
    ],
    writes: &[],
    limits: &[],
};

/// Particle shifting after the corrector, where the case shifts: each fluid particle's shift
/// and the first-order changes of its density and velocity along it, per unit `U dt` (the
/// integrator applies them).
pub const SHIFTING: Pass = Pass {
    name: "shifting",
    shape: Shape::Gather,
    reads: &[
        "position",
        "velocity",
        "density",
        "temperature",
        "mass",
        "kind",
        "fluid",
    ],
    writes: &[
        "shift",
        "shift_density",
        "shift_temperature",
        "shift_velocity",
    ],
    limits: &[],
};

/// One force evaluation, in order. The first three are what output shows.
pub const EVALUATION: [Pass; 6] = [EOS, WALL, VISCOSITY, CORRECTION, SURFACE, FORCE];
