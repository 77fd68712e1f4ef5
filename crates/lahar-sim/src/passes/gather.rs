//! The CPU side of the interaction layer: one walker that hands each candidate neighbour to
//! an interaction of `lahar_physics::interaction` (from a particle's neighbour list, or from
//! the cells around a point), and the host loaders that read a particle's values into the
//! interaction's types.

use crate::materials::Fluid;
use crate::model::{Model, Physics};
use crate::neighbours::NeighbourList;
use crate::particles::Kind;
use crate::space::Space;
use crate::vector::{Vector, dot};
use lahar_physics::codes::OWN_PRESSURE;
use lahar_physics::interaction::force::{ForceConsts, ForcePoint};
use lahar_physics::interaction::lends_mirror_velocity;
use lahar_physics::interaction::surface::{NO_PARTNER, tension_share};
use lahar_physics::matrix::{M3, identity, upper_len};
use lahar_physics::vector::V3;

/// Candidates `b` with `r = x_a - x_b` (nearest image) and `r2 = |r|^2`.
#[derive(Clone, Copy)]
pub struct Walker<'a, const D: usize> {
    pub space: &'a Space<D>,
    pub x: &'a [Vector<D>],
}

impl<'a, const D: usize> Walker<'a, D> {
    pub fn of(model: &'a Model<D>) -> Self {
        let c = model.particles.core;
        Walker {
            space: &model.space,
            x: model.particles.fields.vector::<D>(c.x),
        }
    }

    #[inline(always)]
    fn candidate(&self, at: &Vector<D>, b: usize) -> (usize, V3<f64>, f64) {
        let r = self.space.delta(at, &self.x[b]);
        (b, V3::of(&r), dot(&r, &r))
    }

    /// Particle `a`'s listed neighbours, in the lists' canonical order. An iterator rather
    /// than a callback, so that the interaction's body is compiled into the pass's loop.
    #[inline(always)]
    pub fn listed(
        &self,
        nl: &'a NeighbourList,
        a: usize,
    ) -> impl Iterator<Item = (usize, V3<f64>, f64)> + '_ {
        let at = self.x[a];
        nl.of(a)
            .iter()
            .map(move |&b| self.candidate(&at, b as usize))
    }

    /// The particles of the 3^D cells around `point` (cell ranges `cell_start` of the
    /// particles as sorted), in the cells' fixed order.
    pub fn around(
        &self,
        cell_start: &[u32],
        point: &Vector<D>,
        mut pair: impl FnMut(usize, V3<f64>, f64),
    ) {
        let space = self.space;
        space.for_each_adjacent_cell(&space.cell_coords(point), |cell| {
            for b in cell_start[cell] as usize..cell_start[cell + 1] as usize {
                let (b, r, r2) = self.candidate(point, b);
                pair(b, r, r2);
            }
        });
    }
}

/// The host fields every interaction reads, by particle.
#[derive(Clone, Copy)]
pub struct HostParticles<'a, const D: usize> {
    pub v: &'a [Vector<D>],
    pub v_mirror: &'a [Vector<D>],
    /// Walls' normals and depths, loaded only where the wall pairs' artificial viscosity or
    /// the thermal walls read them (`wall_faces`).
    pub normal: &'a [Vector<D>],
    pub depth: &'a [f64],
    pub wall_faces: bool,
    /// Temperature; conductivity, wall conditions and fluxes where the case conducts heat
    /// (empty otherwise).
    pub t: &'a [f64],
    pub k: &'a [f64],
    pub wall_thermal: &'a [u32],
    pub q: &'a [f64],
    pub rho: &'a [f64],
    pub p: &'a [f64],
    pub m: &'a [f64],
    pub mu: &'a [f64],
    pub c: &'a [f64],
    /// Correction matrices, `upper_len(D)` values per particle.
    pub l: &'a [f64],
    /// Colour gradients where the case has surface tension (empty otherwise).
    pub colour: &'a [Vector<D>],
    /// Each wall's pressure as each fluid sees it, a row of one per fluid, where the case has
    /// several fluids (empty otherwise).
    pub wall_fluid_pressure: &'a [f64],
    pub kind: &'a [u32],
    pub fluid: &'a [u32],
    pub fluids: &'a [Fluid],
    pub physics: &'a Physics<D>,
}

impl<'a, const D: usize> HostParticles<'a, D> {
    pub fn of(model: &'a Model<D>) -> Self {
        let c = model.particles.core;
        let f = &model.particles.fields;
        let heat = model.particles.heat;
        HostParticles {
            v: f.vector::<D>(c.v),
            v_mirror: f.vector::<D>(c.v_mirror),
            normal: f.vector::<D>(c.normal),
            depth: f.scalar(c.depth),
            wall_faces: heat.is_some()
                || model
                    .physics
                    .artificial_viscosity
                    .is_some_and(|av| av.wall_normal_only),
            t: f.scalar(c.t),
            k: heat.map_or(&[], |h| f.scalar(h.conductivity)),
            wall_thermal: heat.map_or(&[], |h| f.ints(h.wall)),
            q: heat.map_or(&[], |h| f.scalar(h.flux)),
            rho: f.scalar(c.rho),
            p: f.scalar(c.p),
            m: f.scalar(c.m),
            mu: f.scalar(c.mu),
            c: f.scalar(c.c),
            l: f.scalar(c.correction),
            colour: model.particles.colour.map_or(&[], |id| f.vector::<D>(id)),
            wall_fluid_pressure: model.particles.fluid_walls.map_or(&[], |id| f.scalar(id)),
            kind: f.ints(c.kind),
            fluid: f.ints(c.fluid),
            fluids: &model.fluids,
            physics: &model.physics,
        }
    }

    /// Particle `i`'s rest density: its fluid's `rho0`, at its temperature under the
    /// rest-density form for a fluid particle (`eos::rest_density`).
    #[inline(always)]
    pub fn rest_density(&self, i: usize) -> f64 {
        let fl = &self.fluids[self.fluid[i] as usize];
        if self.kind[i] == Kind::WALL {
            return fl.rho0;
        }
        fl.eos(self.physics.rest_expansion(fl)).rest_at(self.t[i])
    }

    /// The velocity particle `i` shows viscous terms (a wall's mirror velocity).
    #[inline(always)]
    pub fn viscous_velocity(&self, i: usize) -> V3<f64> {
        if lends_mirror_velocity(self.kind[i]) {
            V3::of(&self.v_mirror[i])
        } else {
            V3::of(&self.v[i])
        }
    }

    /// Particle `i` as the force interaction reads it; its rest density only where the case
    /// has `SEVERAL` rest densities (`ForceConsts::several_rest_densities`), its heat only
    /// where it is `THERMAL` (constants, so that a loop carries none of what its case lacks).
    #[inline(always)]
    pub fn force_point<const SEVERAL: bool, const THERMAL: bool>(
        &self,
        i: usize,
    ) -> ForcePoint<f64> {
        let wall = self.kind[i] == Kind::WALL;
        let (normal, depth) = if self.wall_faces && wall {
            (V3::of(&self.normal[i]), self.depth[i])
        } else {
            (V3::of(&[0.0; D]), 0.0)
        };
        let (t, k, thermal, q) = match (THERMAL, wall) {
            (false, _) => (0.0, 0.0, 0, 0.0),
            (true, false) => (self.t[i], self.k[i], 0, 0.0),
            (true, true) => (self.t[i], 0.0, self.wall_thermal[i], self.q[i]),
        };
        ForcePoint {
            v: V3::of(&self.v[i]),
            v_viscous: self.viscous_velocity(i),
            rho: self.rho[i],
            p: self.p[i],
            m: self.m[i],
            mu: self.mu[i],
            c: self.c[i],
            kind: self.kind[i],
            fluid: self.fluid[i],
            rho0: if SEVERAL { self.rest_density(i) } else { 0.0 },
            normal,
            depth,
            t,
            k,
            thermal,
            q,
            colour: if self.colour.is_empty() {
                V3::of(&[0.0; D])
            } else {
                V3::of(&self.colour[i])
            },
        }
    }

    /// Neighbour `b` of a particle of fluid `fluid_a` as the force interaction reads it: a
    /// wall shows the pressure it extrapolated from that fluid, where it has one per fluid.
    #[inline(always)]
    pub fn force_neighbour<const SEVERAL: bool, const THERMAL: bool>(
        &self,
        b: usize,
        fluid_a: u32,
    ) -> ForcePoint<f64> {
        let mut point = self.force_point::<SEVERAL, THERMAL>(b);
        if !self.wall_fluid_pressure.is_empty() && self.kind[b] == Kind::WALL {
            point.p = self.wall_fluid_pressure[b * self.fluids.len() + fluid_a as usize];
        }
        point
    }

    /// Particle `i`'s kernel-gradient correction matrix where `correct`, else the identity.
    pub fn correction(&self, i: usize, correct: bool) -> M3<f64> {
        let n = upper_len(D);
        if correct {
            M3::of_upper::<D>(&self.l[n * i..n * (i + 1)])
        } else {
            identity()
        }
    }
}

/// The force interaction's constants for particles of fluid `fluid`.
pub fn force_consts<const D: usize>(model: &Model<D>, fluid: usize) -> ForceConsts<f64> {
    let h = model.kernel.h;
    let phys = &model.physics;
    let mat = &model.fluids[fluid];
    let diffusion = phys.density_diffusion;
    let rest = phys.rest_expansion(mat);
    let partner = phys.partner(fluid as u32);
    ForceConsts {
        h,
        f_norm: model.kernel.f_norm,
        support2: model.kernel.support2(),
        h2: h * h,
        diffusion: u32::from(diffusion.is_some()),
        hydrostatic: u32::from(diffusion.is_some_and(|d| d.hydrostatic_correction)),
        delta_h_c0: diffusion.map_or(0.0, |d| d.delta * h * mat.c0),
        rho0: mat.rho0,
        c0: mat.c0,
        artificial: u32::from(phys.artificial_viscosity.is_some()),
        alpha_h: phys.artificial_viscosity.map_or(0.0, |av| av.alpha * h),
        wall_alpha_h: phys
            .artificial_viscosity
            .map_or(0.0, |av| av.alpha * av.wall_factor * h),
        wall_normal: u32::from(
            phys.artificial_viscosity
                .is_some_and(|av| av.wall_normal_only),
        ),
        gravity: V3::of(&phys.gravity),
        several_rest_densities: model.several_rest_densities(),
        stiffness: mat.stiffness(),
        gamma: mat.gamma,
        correct: u32::from(phys.kernel_correction),
        measure: u32::from(phys.measured_gradient),
        thermal: model.particles.heat.is_some(),
        expansion: match (phys.boussinesq(), &mat.thermal) {
            (Some(_), Some(th)) => th.expansion,
            _ => 0.0,
        },
        rest_expansion: rest.0,
        reference_temperature: phys.expansion.map_or(0.0, |e| e.reference_temperature),
        number_density: u32::from(phys.number_density.is_some()),
        repulsion: phys.number_density.map_or(0.0, |n| n.interface_repulsion),
        interface_pressure: phys
            .number_density
            .map_or(OWN_PRESSURE, |n| n.interface_pressure.code()),
        reference_pressure: phys.reference_pressure,
        fluid_walls: u32::from(model.particles.fluid_walls.is_some()),
        surface: u32::from(!phys.interfaces.is_empty()),
        partner: partner.map_or(NO_PARTNER, |p| p.0),
        sigma: partner.map_or(0.0, |(p, sigma)| {
            sigma * tension_share(mat.rho0, model.fluids[p as usize].rho0)
        }),
    }
}
