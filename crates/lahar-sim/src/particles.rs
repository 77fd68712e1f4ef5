//! The particle set: the field registry plus handles to the fields every scheme uses.

use crate::fields::{Fields, IntId, RealId, Role};
use lahar_physics::codes;
use lahar_physics::matrix::upper_len;

/// What a particle is. Stored as the `kind` integer field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum Kind {
    Fluid = codes::FLUID,
    Wall = codes::WALL,
}

impl Kind {
    pub const FLUID: u32 = Kind::Fluid as u32;
    pub const WALL: u32 = Kind::Wall as u32;
}

/// Handles to the core fields. `*_n` hold state n while a step is in progress, so the last
/// good state survives a failed corrector.
#[derive(Clone, Copy, Debug)]
pub struct Core {
    pub x: RealId,
    pub v: RealId,
    pub rho: RealId,
    pub p: RealId,
    pub m: RealId,
    /// Temperature (K); integrated where the case conducts heat (`Particles::enable_heat`).
    pub t: RealId,
    /// Effective viscosity `mu_eff` of the current state (PHYSICS.md §4).
    pub mu: RealId,
    /// Sound speed `c(rho)` of the current density.
    pub c: RealId,
    pub a: RealId,
    pub drho: RealId,
    pub v_mirror: RealId,
    /// A fluid particle's kernel-gradient correction matrix, its upper triangle by rows.
    pub correction: RealId,
    pub x_n: RealId,
    /// Positions when the neighbour lists were last built: they decide the next rebuild and
    /// let a restart rebuild the very same lists.
    pub x_built: RealId,
    pub v_n: RealId,
    pub rho_n: RealId,
    pub id: IntId,
    pub kind: IntId,
    pub fluid: IntId,
    pub body: IntId,
    /// The `[[geometry]]` entry a particle was made by.
    pub piece: IntId,
    /// Which surface of its piece a wall particle lies nearest (`geometry::face`).
    pub face: IntId,
    /// A wall particle's unit normal into the fluid, of that surface (zero for fluid).
    pub normal: RealId,
    /// How far a wall particle lies behind that surface (zero for fluid).
    pub depth: RealId,
}

/// A field integrated in time: its storage, its rate, and where state n is kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Integrated {
    pub field: RealId,
    pub rate: RealId,
    pub saved: RealId,
}

#[derive(Clone, Debug)]
pub struct Particles {
    pub fields: Fields,
    pub core: Core,
    /// The fields every fluid particle integrates besides its position (velocity, density;
    /// a new conservation law registers its own).
    pub integrated: Vec<Integrated>,
    /// Shear rate, registered only when some fluid's viscosity depends on it.
    pub shear_rate: Option<RealId>,
    /// Particle shifting's per-step changes, registered only when the case shifts.
    pub shift: Option<Shift>,
    /// Heat conduction's fields, registered only when the case conducts heat.
    pub heat: Option<Heat>,
    /// The colour gradient, registered only when the case has surface tension.
    pub colour: Option<RealId>,
    /// Each wall particle's pressure as each fluid sees it, one component per fluid
    /// (`lahar_physics::interaction::wall`), registered only when the case has several fluids.
    pub fluid_walls: Option<RealId>,
}

/// The fields of heat conduction (`lahar_physics::interaction::heat`): the temperature's
/// rate and state n (temperature then joins the integrated fields), each particle's
/// conductivity and specific heat at its temperature, and what each wall particle does to
/// heat (its `temperature` holds an isothermal wall's).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Heat {
    pub rate: RealId,
    pub saved: RealId,
    pub conductivity: RealId,
    pub specific_heat: RealId,
    /// `codes::ADIABATIC`, `ISOTHERMAL` or `HEAT_FLUX`.
    pub wall: IntId,
    /// W/m^2 into the fluid, of a `HEAT_FLUX` wall particle.
    pub flux: RealId,
    /// One more than the index of the wall schedule an isothermal wall particle follows
    /// (`Model::wall_schedules`); 0 for none.
    pub schedule: IntId,
}

/// A fluid particle's shift and the changes of its carried fields, per unit `U dt`
/// (`lahar_physics::interaction::shifting`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shift {
    pub dr: RealId,
    pub density: RealId,
    pub temperature: RealId,
    pub velocity: RealId,
}

impl Particles {
    pub fn new(dim: usize) -> Self {
        let mut f = Fields::default();
        let core = Core {
            x: f.add_real("position", dim, Role::State),
            v: f.add_real("velocity", dim, Role::State),
            rho: f.add_real("density", 1, Role::State),
            p: f.add_real("pressure", 1, Role::Derived),
            m: f.add_real("mass", 1, Role::State),
            t: f.add_real("temperature", 1, Role::State),
            mu: f.add_real("viscosity", 1, Role::Derived),
            c: f.add_real("sound_speed", 1, Role::Scratch),
            a: f.add_real("acceleration", dim, Role::Derived),
            drho: f.add_real("density_rate", 1, Role::Derived),
            v_mirror: f.add_real("wall_velocity", dim, Role::Scratch),
            correction: f.add_real("correction", upper_len(dim), Role::Scratch),
            x_n: f.add_real("position_n", dim, Role::Scratch),
            x_built: f.add_real("position_at_list_build", dim, Role::Internal),
            v_n: f.add_real("velocity_n", dim, Role::Scratch),
            rho_n: f.add_real("density_n", 1, Role::Scratch),
            id: f.add_int("id", Role::State),
            kind: f.add_int("kind", Role::State),
            fluid: f.add_int("fluid", Role::State),
            body: f.add_int("body", Role::State),
            piece: f.add_int("piece", Role::State),
            face: f.add_int("face", Role::State),
            normal: f.add_real("wall_normal", dim, Role::State),
            depth: f.add_real("wall_depth", 1, Role::State),
        };
        let integrated = vec![
            Integrated {
                field: core.v,
                rate: core.a,
                saved: core.v_n,
            },
            Integrated {
                field: core.rho,
                rate: core.drho,
                saved: core.rho_n,
            },
        ];
        Particles {
            fields: f,
            core,
            integrated,
            shear_rate: None,
            shift: None,
            heat: None,
            colour: None,
            fluid_walls: None,
        }
    }

    /// Registers the shear-rate field (non-Newtonian fluids), once.
    pub fn enable_shear_rate(&mut self) -> RealId {
        *self
            .shear_rate
            .get_or_insert_with(|| self.fields.add_real("shear_rate", 1, Role::Derived))
    }

    /// Registers particle shifting's fields, once.
    pub fn enable_shift(&mut self) -> Shift {
        let dim = self.fields.real[self.core.x.0].comps;
        let f = &mut self.fields;
        *self.shift.get_or_insert_with(|| Shift {
            dr: f.add_real("shift", dim, Role::Scratch),
            density: f.add_real("shift_density", 1, Role::Scratch),
            temperature: f.add_real("shift_temperature", 1, Role::Scratch),
            velocity: f.add_real("shift_velocity", dim, Role::Scratch),
        })
    }

    /// Registers the colour gradient of surface tension (`lahar_physics::interaction::surface`),
    /// once.
    pub fn enable_surface(&mut self) -> RealId {
        let dim = self.fields.real[self.core.x.0].comps;
        *self
            .colour
            .get_or_insert_with(|| self.fields.add_real("colour_gradient", dim, Role::Scratch))
    }

    /// Registers the walls' per-fluid pressures of a case of `fluids` fluids, once.
    pub fn enable_fluid_walls(&mut self, fluids: usize) -> RealId {
        *self.fluid_walls.get_or_insert_with(|| {
            self.fields
                .add_real("wall_fluid_pressure", fluids, Role::Scratch)
        })
    }

    /// Registers heat conduction's fields and integrates the temperature, once.
    pub fn enable_heat(&mut self) -> Heat {
        if let Some(heat) = self.heat {
            return heat;
        }
        let f = &mut self.fields;
        let heat = Heat {
            rate: f.add_real("temperature_rate", 1, Role::Derived),
            saved: f.add_real("temperature_n", 1, Role::Scratch),
            conductivity: f.add_real("conductivity", 1, Role::Derived),
            specific_heat: f.add_real("specific_heat", 1, Role::Derived),
            wall: f.add_int("wall_thermal", Role::State),
            flux: f.add_real("wall_heat_flux", 1, Role::State),
            schedule: f.add_int("wall_schedule", Role::State),
        };
        self.integrated.push(Integrated {
            field: self.core.t,
            rate: heat.rate,
            saved: heat.saved,
        });
        self.heat = Some(heat);
        heat
    }

    pub fn len(&self) -> usize {
        self.fields.len()
    }

    pub fn is_empty(&self) -> bool {
        self.fields.is_empty()
    }

    pub fn count_kind(&self, kind: u32) -> usize {
        self.fields
            .ints(self.core.kind)
            .iter()
            .filter(|&&k| k == kind)
            .count()
    }
}
