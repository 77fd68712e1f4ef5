//! Integrator stages (PHYSICS.md §5) over (field, rate) pairs. State n is saved before the
//! step and kept until the corrector has finished, so a failed step leaves it intact.
//! Positions are the one special pair: the corrector advances them with the mean of the old
//! and new velocities, `x^{n+1} = x^n + dt (v^n + dt/2 a*)`.

use crate::model::Model;
use crate::particles::Kind;
use lahar_physics::sealed::{held_volume, level_shift, shifted_density, volume_and_compliance};
use rayon::prelude::*;

/// Copies the integrated fields (positions included) to or from their state-n copies.
fn copy_state<const D: usize>(model: &mut Model<D>, to_saved: bool) {
    let c = model.particles.core;
    let f = &mut model.particles.fields;
    for (field, saved) in [(c.x, c.x_n)].into_iter().chain(
        model
            .particles
            .integrated
            .iter()
            .map(|i| (i.field, i.saved)),
    ) {
        let (from, to) = if to_saved {
            (field, saved)
        } else {
            (saved, field)
        };
        let src = f.take(from);
        let mut dst = f.take(to);
        dst.clone_from(&src);
        f.restore(from, src);
        f.restore(to, dst);
    }
}

/// Copies state n aside.
pub fn save_state<const D: usize>(model: &mut Model<D>) {
    copy_state(model, true);
}

/// Puts state n back (after a failed step).
pub fn restore_state<const D: usize>(model: &mut Model<D>) {
    copy_state(model, false);
}

/// `field = saved + factor * dt * rate` for every integrated pair, fluid particles only.
fn advance_pairs<const D: usize>(model: &mut Model<D>, step: f64) {
    let c = model.particles.core;
    for pair in model.particles.integrated.clone() {
        let f = &mut model.particles.fields;
        let comps = f.real[pair.field.0].comps;
        let mut out = f.take(pair.field);
        let (saved, rate, kind) = (f.scalar(pair.saved), f.scalar(pair.rate), f.ints(c.kind));
        out.par_chunks_exact_mut(comps)
            .enumerate()
            .for_each(|(i, o)| {
                if kind[i] == Kind::FLUID {
                    for k in 0..comps {
                        o[k] = saved[i * comps + k] + step * rate[i * comps + k];
                    }
                }
            });
        f.restore(pair.field, out);
    }
}

/// `x = x^n + step (v^n + v) / 2` for fluid particles, wrapped into periodic axes.
fn advance_positions<const D: usize>(model: &mut Model<D>, step: f64) {
    let c = model.particles.core;
    let space = &model.space;
    let f = &mut model.particles.fields;
    let mut x = f.take(c.x);
    let (xn, vn, v) = (
        f.vector::<D>(c.x_n),
        f.vector::<D>(c.v_n),
        f.vector::<D>(c.v),
    );
    let kind = f.ints(c.kind);
    x.as_chunks_mut::<D>()
        .0
        .par_iter_mut()
        .enumerate()
        .for_each(|(i, x)| {
            if kind[i] == Kind::FLUID {
                for k in 0..D {
                    x[k] = xn[i][k] + step * (0.5 * (vn[i][k] + v[i][k]));
                }
                space.wrap(x);
            }
        });
    f.restore(c.x, x);
}

/// Predictor: `x* = x^n + dt/2 v^n`, `f* = f^n + dt/2 rate^n` (positions first, while
/// `v` still equals `v^n`).
pub fn predictor<const D: usize>(model: &mut Model<D>, dt: f64) {
    advance_positions(model, 0.5 * dt);
    advance_pairs(model, 0.5 * dt);
}

/// Corrector: `f^{n+1} = f^n + dt rate*`, then `x^{n+1} = x^n + dt/2 (v^n + v^{n+1})`,
/// which is `x^n + dt (v^n + dt/2 a*)`.
pub fn corrector<const D: usize>(model: &mut Model<D>, dt: f64) {
    advance_pairs(model, dt);
    advance_positions(model, dt);
}

/// Where the fluids fill a sealed box, moves every fluid particle's pressure by the one shift
/// that puts the box's fluid volume back at the volume it holds (`lahar_physics::sealed`:
/// its start, scaled by the rest volume's change where the fluids expand with temperature),
/// after the step (and its shifting) is done.
pub fn seal<const D: usize>(model: &mut Model<D>) {
    let Some(sealed) = model.physics.sealed else {
        return;
    };
    let target = match sealed.rest {
        Some(rest) => held_volume(sealed.volume.host, rest.host, model.rest_volume(|v| v)),
        None => sealed.volume.host,
    };
    let c = model.particles.core;
    let f = &mut model.particles.fields;
    let mut rho = f.take(c.rho);
    let (m, cs, kind) = (f.scalar(c.m), f.scalar(c.c), f.ints(c.kind));
    let fluid = |i: &usize| kind[*i] == Kind::FLUID;
    // In order, one thread: the same sums whatever the thread count.
    let (volume, compliance) = (0..rho.len())
        .filter(fluid)
        .map(|i| volume_and_compliance(m[i], rho[i], cs[i]))
        .fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
    let dp = level_shift(volume, compliance, target);
    rho.par_iter_mut().enumerate().for_each(|(i, r)| {
        if fluid(&i) {
            *r = shifted_density(*r, cs[i], dp);
        }
    });
    f.restore(c.rho, rho);
}
