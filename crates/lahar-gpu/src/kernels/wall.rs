//! Wall pass (PHYSICS.md §6) on the device: each dummy wall particle takes its pressure from
//! its fluid neighbours (`lahar_physics::interaction::wall`), its density from the inverse EOS
//! of its fluid, and the no-slip mirror velocity `2 v_w - <v_f>`, gathered in the CPU lists'
//! order.

use super::cells::{Gather, Grid, load, store, walk};
use crate::bound;
use cubecl::prelude::*;
use lahar_physics::Real;
use lahar_physics::codes::{FLUID, WALL};
use lahar_physics::eos::{Eos, cole_density};
use lahar_physics::interaction::wall::{
    ANY_FLUID, WallSums, suction_floor, wall_mirror_velocity, wall_pair, wall_pressure, wall_sums,
};
use lahar_physics::vector::{V3, sub};

bound! {
    /// What the wall pass reads and writes: the particles, whose walls' `p`, `rho` and
    /// `v_mirror` it writes from the fluid particles' `p` and `rho` in the same arrays (and,
    /// with several fluids, the pressure each wall shows each fluid, `seen`, a row of one
    /// per fluid), and the per-fluid EOS constants.
    pub struct Particles<F> => ParticlesLaunch {
        x: F = "position32",
        v: F = "velocity",
        a: F = "acceleration",
        kind: u32 = "kind",
        fluid: u32 = "fluid",
        p: F = "pressure",
        rho: F = "density",
        v_mirror: F = "wall_velocity",
        seen: F = "wall_fluid_pressure",
        t: F = "temperature",
        schedule: u32 = "wall_schedule",
        rho0: F = "rho0",
        stiffness: F = "stiffness",
        gamma: F = "gamma",
    }
}

/// The wall particle's `g - a_w`, the kernel's constants and the fluid its sums are over
/// (`ANY_FLUID` for all).
#[derive(CubeType)]
pub struct Home<F: Float> {
    pub accel: V3<F>,
    pub h: F,
    pub w_norm: F,
    pub clamp: u32,
    pub of_fluid: u32,
}

#[cube]
impl<F: Real> Gather<F> for Particles<F> {
    type Home = Home<F>;
    type Sums = WallSums<F>;
    fn pair(
        this: &Self,
        home: &Home<F>,
        sums: &mut WallSums<F>,
        b: usize,
        r: V3<F>,
        r2: F,
        #[comptime] dim: u32,
    ) {
        // Fluid neighbours only, checked before loading their values.
        if this.kind[b] == FLUID {
            wall_pair::<F>(
                sums,
                this.kind[b],
                this.fluid[b],
                home.of_fluid,
                this.p[b],
                this.rho[b],
                load::<F>(&this.v, b, dim),
                r,
                r2,
                home.accel,
                home.h,
                home.w_norm,
                home.clamp,
                dim,
            );
        }
    }
}

/// `external` is gravity plus the body force (length `dim`), `clamp` (1) keeps wall
/// pressures non-negative, `min_density_ratio` sets the suction floor when they are not;
/// `fluid_walls` (1) writes the pressure each wall shows each fluid;
/// `scheduled` holds the temperature now of each wall schedule, which a wall particle with
/// `schedule` s > 0 takes (entry s - 1). The wall's density and temperature go to the f32
/// copies the pair kernels read and to `rho_wide` and `t_wide`, those kept in `P`
/// (`integrate::advance_wide`).
#[cube(launch)]
#[allow(clippy::too_many_arguments)]
pub fn wall<P: Float + CubeElement, F: Real>(
    s: &mut Particles<F>,
    rho_wide: &mut Array<P>,
    t_wide: &mut Array<P>,
    grid: &Grid<F>,
    external: &Array<F>,
    h: F,
    w_norm: F,
    clamp: u32,
    min_density_ratio: F,
    fluid_walls: u32,
    scheduled: &Array<F>,
    #[comptime] dim: u32,
) {
    let w = ABSOLUTE_POS;
    if w < s.kind.len() && s.kind[w] == WALL {
        let accel = sub::<F>(
            load::<F>(external, 0usize, dim),
            load::<F>(&s.a, w, dim),
            dim,
        );
        let home = Home::<F> {
            accel,
            h,
            w_norm,
            clamp,
            of_fluid: ANY_FLUID,
        };
        let sums = sums_of::<F>(s, &home, grid, w, dim);
        let m = s.fluid[w] as usize;
        let pw = wall_pressure::<F>(&sums, floor_of::<F>(s, m, clamp, min_density_ratio));
        s.p[w] = pw;
        let rho = cole_density::<F>(pw, s.rho0[m], s.stiffness[m], s.gamma[m]);
        s.rho[w] = rho;
        rho_wide[w] = P::cast_from(rho);
        let mirror = wall_mirror_velocity::<F>(&sums, load::<F>(&s.v, w, dim), dim);
        store::<F>(&mut s.v_mirror, w, mirror, dim);
        if fluid_walls == 1u32 {
            let fluids = s.rho0.len();
            for of in 0..fluids {
                let own = Home::<F> {
                    accel,
                    h,
                    w_norm,
                    clamp,
                    of_fluid: of as u32,
                };
                let sums = sums_of::<F>(s, &own, grid, w, dim);
                s.seen[w * fluids + of] =
                    wall_pressure::<F>(&sums, floor_of::<F>(s, of, clamp, min_density_ratio));
            }
        }
        let schedule = s.schedule[w];
        if schedule > 0 {
            let t = scheduled[schedule as usize - 1];
            s.t[w] = t;
            t_wide[w] = P::cast_from(t);
        }
    }
}

/// Wall particle `w`'s sums over its neighbours of `home`'s fluid.
#[cube]
fn sums_of<F: Real>(
    s: &Particles<F>,
    home: &Home<F>,
    grid: &Grid<F>,
    w: usize,
    #[comptime] dim: u32,
) -> WallSums<F> {
    let mut sums = wall_sums::<F>();
    walk::<F, Particles<F>>(s, home, &mut sums, load::<F>(&s.x, w, dim), &s.x, grid, dim);
    sums
}

/// Fluid `m`'s suction floor (`interaction::wall::suction_floor`). A wall's density is that of
/// its fluid at the reference rest density, whatever its temperature; fluid particles of other
/// rest densities see it through `interaction::force::wall_seen_by`.
#[cube]
fn floor_of<F: Real>(s: &Particles<F>, m: usize, clamp: u32, min_density_ratio: F) -> F {
    let eos = Eos::<F> {
        rho0: s.rho0[m],
        stiffness: s.stiffness[m],
        gamma: s.gamma[m],
        expansion: F::new(0.0),
        reference_temperature: F::new(0.0),
    };
    suction_floor::<F>(&eos, clamp, min_density_ratio)
}
