//! Force pass (PHYSICS.md §3) on the device: for each fluid particle, the density rate and the
//! acceleration of `lahar_physics::interaction::force`, gathered by [`walk`] in the CPU
//! lists' order.

use super::cells::{Gather, Grid, load, load_upper, store, walk};
use crate::bound;
use cubecl::prelude::*;
use lahar_physics::Real;
use lahar_physics::codes::FLUID;
use lahar_physics::eos::rest_density;
use lahar_physics::interaction::force::{
    ForceConsts, ForcePoint, ForceSums, acceleration, at_rest_density, density_rate, finish,
    force_pair, force_sums, packing,
};
use lahar_physics::interaction::heat::{buoyancy, temperature_rate};
use lahar_physics::interaction::surface::NO_PARTNER;
use lahar_physics::interaction::{in_support, lends_mirror_velocity};
use lahar_physics::matrix::{M3, identity};
use lahar_physics::vector::{V3, zero};

bound! {
    /// Per-particle state the force pass reads.
    pub struct State<F, P> => StateLaunch {
        x: F = "position32",
        v: F = "velocity",
        v_mirror: F = "wall_velocity",
        normal: F = "wall_normal",
        depth: F = "wall_depth",
        rho: F = "density",
        p: F = "pressure",
        m: F = "mass",
        mu: F = "viscosity",
        cs: F = "sound_speed",
        l: F = "correction",
        kind: u32 = "kind",
        fluid: u32 = "fluid",
        constants: F = "force_constants",
        t: P = "temperature_wide",
        k: F = "conductivity",
        thermal: u32 = "wall_thermal",
        q: F = "wall_heat_flux",
        colour: F = "colour_gradient",
        seen: F = "wall_fluid_pressure",
    }
}

/// The entries of each fluid's row of `force_constants`, `CONSTANTS` a row: the physics
/// terms' constants and the EOS constants walls read in a case with several rest densities.
/// One array rather than one per constant: lavapipe lets a kernel bind 32 storage buffers.
pub const CONSTANTS: usize = 12;
pub const DELTA_H_C0: usize = 0;
pub const RHO0: usize = 1;
pub const C0: usize = 2;
pub const STIFFNESS: usize = 3;
pub const GAMMA: usize = 4;
/// The Boussinesq `beta` (zero without that form), `T_ref` and the rest-density `alpha` (zero
/// without that form).
pub const EXPANSION: usize = 5;
pub const REFERENCE_TEMPERATURE: usize = 6;
pub const REST_EXPANSION: usize = 7;
/// The fluid's interface partner (`surface::NO_PARTNER` for none, as a float: fluid numbers
/// are small) and that interface's sigma.
pub const PARTNER: usize = 8;
pub const SIGMA: usize = 9;
/// The temperature the force pass measures temperatures from, the same in every row
/// ([`temperature_origin`]); `REFERENCE_TEMPERATURE` is stored from it too.
pub const TEMPERATURE_ORIGIN: usize = 10;
/// The pressure the pressure term measures from (`force::measured_pressure`), the same in
/// every row.
pub const REFERENCE_PRESSURE: usize = 11;

/// The temperature origin of the force pass: the first fluid's initial temperature, as an f32
/// holds it. The pass reads each temperature as `T - origin`, differenced from the f64 values:
/// the pair terms difference temperatures (conduction), and in kelvin an f32 `T` is rounded
/// to within 1.5e-5 K, while `T - origin` keeps 6e-8 of the few kelvin a case spans.
pub fn temperature_origin(first_fluid_temperature: f64) -> f64 {
    first_fluid_temperature as f32 as f64
}

/// Row `fluid` of `force_constants` as the host uploads it, temperatures from `origin`
/// ([`temperature_origin`]).
pub fn constants_row(k: &ForceConsts<f64>, origin: f64) -> [f32; CONSTANTS] {
    let mut row = [0.0; CONSTANTS];
    row[DELTA_H_C0] = k.delta_h_c0 as f32;
    row[RHO0] = k.rho0 as f32;
    row[C0] = k.c0 as f32;
    row[STIFFNESS] = k.stiffness as f32;
    row[GAMMA] = k.gamma as f32;
    row[EXPANSION] = k.expansion as f32;
    row[REFERENCE_TEMPERATURE] = (k.reference_temperature - origin) as f32;
    row[REST_EXPANSION] = k.rest_expansion as f32;
    row[PARTNER] = if k.partner == NO_PARTNER {
        -1.0
    } else {
        k.partner as f32
    };
    row[SIGMA] = k.sigma as f32;
    row[TEMPERATURE_ORIGIN] = origin as f32;
    row[REFERENCE_PRESSURE] = k.reference_pressure as f32;
    row
}

bound! {
    /// Gravity, then the external acceleration, `dim` components each.
    pub struct Terms<F> => TermsLaunch {
        forces: F = "forces",
    }
}

bound! {
    /// What the force pass writes.
    pub struct Rates<F> => RatesLaunch {
        acc: F = "acceleration",
        drho: F = "density_rate",
        cp: F = "specific_heat",
        dt_dt: F = "temperature_rate",
    }
}

/// The home particle, its correction matrix and its fluid's constants.
#[derive(CubeType)]
pub struct Home<F: Float> {
    pub point: ForcePoint<F>,
    pub l: M3<F>,
    pub consts: ForceConsts<F>,
}

/// Particle `i`; its rest density only where the case has several rest densities, its heat
/// only where it is `thermal`, a wall's normal and depth only where `wall_normal` (the wall
/// pairs' artificial viscosity reads them) or `thermal`, a fluid particle's colour gradient
/// only where the case has surface tension (`surface`).
#[cube]
#[allow(clippy::too_many_arguments)]
fn point<F: Float, P: Float>(
    s: &State<F, P>,
    i: usize,
    wall_normal: u32,
    surface: u32,
    #[comptime] several_rest_densities: bool,
    #[comptime] thermal: bool,
    #[comptime] dim: u32,
) -> ForcePoint<F> {
    let v = load::<F>(&s.v, i, dim);
    let mut v_viscous = v;
    if lends_mirror_velocity(s.kind[i]) {
        v_viscous = load::<F>(&s.v_mirror, i, dim);
    }
    let mut normal = zero::<F>();
    let mut depth = F::new(0.0);
    if (thermal || wall_normal == 1u32) && s.kind[i] != FLUID {
        normal = load::<F>(&s.normal, i, dim);
        depth = s.depth[i];
    }
    let mut t = F::new(0.0);
    let mut k = F::new(0.0);
    let mut wall_thermal = 0u32;
    let mut q = F::new(0.0);
    if thermal {
        t = F::cast_from(s.t[i] - P::cast_from(s.constants[TEMPERATURE_ORIGIN]));
        if s.kind[i] == FLUID {
            k = s.k[i];
        } else {
            wall_thermal = s.thermal[i];
            q = s.q[i];
        }
    }
    let mut rho0 = F::new(0.0);
    if several_rest_densities {
        let row = s.fluid[i] as usize * CONSTANTS;
        rho0 = s.constants[row + RHO0];
        if s.kind[i] == FLUID {
            rho0 = rest_density::<F>(
                rho0,
                s.constants[row + REST_EXPANSION],
                t,
                s.constants[row + REFERENCE_TEMPERATURE],
            );
        }
    }
    let mut colour = zero::<F>();
    if surface == 1u32 && s.kind[i] == FLUID {
        colour = load::<F>(&s.colour, i, dim);
    }
    ForcePoint::<F> {
        colour,
        v,
        v_viscous,
        rho: s.rho[i],
        p: s.p[i],
        m: s.m[i],
        mu: s.mu[i],
        c: s.cs[i],
        kind: s.kind[i],
        fluid: s.fluid[i],
        rho0,
        normal,
        depth,
        t,
        k,
        thermal: wall_thermal,
        q,
    }
}

/// A fluid's interface partner from its row of `force_constants` (negative for none).
#[cube]
fn partner_of<F: Float>(stored: F) -> u32 {
    let mut p = NO_PARTNER.runtime();
    if stored >= F::new(0.0) {
        p = u32::cast_from(stored);
    }
    p
}

#[cube]
impl<F: Real, P: Float> Gather<F> for State<F, P> {
    type Home = Home<F>;
    type Sums = ForceSums<F>;
    fn pair(
        this: &Self,
        home: &Home<F>,
        sums: &mut ForceSums<F>,
        b: usize,
        r: V3<F>,
        r2: F,
        #[comptime] dim: u32,
    ) {
        // Cut before loading: most candidates of the 3^D cells lie beyond the support.
        if in_support::<F>(r2, home.consts.support2) {
            let pb = point::<F, P>(
                this,
                b,
                home.consts.wall_normal,
                home.consts.surface,
                home.consts.several_rest_densities,
                home.consts.thermal,
                dim,
            );
            let mut pb = pb;
            // A wall shows the pressure it extrapolated from the home particle's fluid.
            if home.consts.fluid_walls == 1u32 && this.kind[b] != FLUID {
                let fluids = this.constants.len() / CONSTANTS;
                pb.p = this.seen[b * fluids + home.point.fluid as usize];
            }
            force_pair::<F>(sums, &home.point, &pb, &home.l, r, r2, &home.consts, dim);
        }
    }
}

/// `diffusion`, `hydrostatic`, `artificial`, `wall_normal`, `correct`, `measure` and
/// `number_density`, `fluid_walls` and `surface` are 0 or 1 (`repulsion` the interface
/// repulsion of the number-density form, `interface_pressure` the pressure a pair of different
/// fluids takes there, `codes::OWN_PRESSURE` or another, `fluid_walls` whether walls show each fluid
/// their pressure in `wall_fluid_pressure`, `surface` whether the case has surface tension);
/// `alpha` is the artificial viscosity's alpha, `wall_alpha` its alpha in pairs with walls,
/// `wall_normal` whether those damp only the relative velocity along the wall's normal;
/// `several_rest_densities` whether fluid particles' rest densities differ
/// (`ForceConsts::several_rest_densities`), `thermal` whether it conducts heat (then it writes
/// `temperature_rate`). Where `measure` is 1, `packed[2 a ..]` is particle `a`'s [`packing`]
/// ((0, 0) for a wall particle).
#[cube(launch)]
#[allow(clippy::too_many_arguments)]
pub fn force<F: Real, P: Float>(
    s: &State<F, P>,
    grid: &Grid<F>,
    terms: &Terms<F>,
    h: F,
    f_norm: F,
    alpha: F,
    wall_alpha: F,
    diffusion: u32,
    hydrostatic: u32,
    artificial: u32,
    wall_normal: u32,
    correct: u32,
    measure: u32,
    number_density: u32,
    repulsion: F,
    interface_pressure: u32,
    fluid_walls: u32,
    surface: u32,
    out: &mut Rates<F>,
    packed: &mut Array<F>,
    #[comptime] several_rest_densities: bool,
    #[comptime] thermal: bool,
    #[comptime] dim: u32,
) {
    let a = ABSOLUTE_POS;
    if a < s.rho.len() && s.kind[a] != FLUID && measure == 1u32 {
        packed[2 * a] = F::new(0.0);
        packed[2 * a + 1] = F::new(0.0);
    }
    if a < s.rho.len() && s.kind[a] == FLUID {
        let row = s.fluid[a] as usize * CONSTANTS;
        let mut l = identity::<F>();
        if correct == 1u32 {
            l = load_upper::<F>(&s.l, a, dim);
        }
        // The home particle is fluid: it has no wall normal to load.
        let home_point = point::<F, P>(s, a, 0u32, surface, several_rest_densities, thermal, dim);
        let mut consts = ForceConsts::<F> {
            h,
            f_norm,
            support2: F::new(4.0) * h * h,
            h2: h * h,
            diffusion,
            hydrostatic,
            delta_h_c0: s.constants[row + DELTA_H_C0],
            rho0: s.constants[row + RHO0],
            c0: s.constants[row + C0],
            artificial,
            alpha_h: alpha * h,
            wall_alpha_h: wall_alpha * h,
            wall_normal,
            gravity: load::<F>(&terms.forces, 0usize, dim),
            several_rest_densities,
            stiffness: s.constants[row + STIFFNESS],
            gamma: s.constants[row + GAMMA],
            correct,
            measure,
            thermal,
            expansion: s.constants[row + EXPANSION],
            rest_expansion: s.constants[row + REST_EXPANSION],
            reference_temperature: s.constants[row + REFERENCE_TEMPERATURE],
            number_density,
            repulsion,
            interface_pressure,
            reference_pressure: s.constants[row + REFERENCE_PRESSURE],
            fluid_walls,
            surface,
            partner: partner_of::<F>(s.constants[row + PARTNER]),
            sigma: s.constants[row + SIGMA],
        };
        at_rest_density::<F>(&mut consts, home_point.rho0);
        let home = Home::<F> {
            point: home_point,
            l,
            consts,
        };
        let mut sums = force_sums::<F>(load::<F>(&terms.forces, 1usize, dim));
        if thermal {
            buoyancy::<F>(&mut sums, home.point.t, &home.consts, dim);
        }
        walk::<F, State<F, P>>(
            s,
            &home,
            &mut sums,
            load::<F>(&s.x, a, dim),
            &s.x,
            grid,
            dim,
        );
        finish::<F>(&mut sums, &home.point, &home.consts, dim);
        store::<F>(&mut out.acc, a, acceleration::<F>(&sums, dim), dim);
        out.drho[a] = density_rate::<F>(&sums);
        if thermal {
            out.dt_dt[a] = temperature_rate::<F>(&sums, out.cp[a]);
        }
        if measure == 1u32 {
            let pk = packing::<F>(&sums, h, dim);
            packed[2 * a] = pk.0;
            packed[2 * a + 1] = pk.1;
        }
    }
}
