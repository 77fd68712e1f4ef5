//! Viscosity pass (PHYSICS.md §4): each fluid particle's effective viscosity `mu_eff` from its
//! fluid's rheology at its temperature and, for shear-dependent fluids, its shear rate.
//!
//! The velocity gradient `-sum_b V_b v_ab (x) r_ab F_ab` is multiplied by the inverse of the
//! same sum taken over `r_ab (x) r_ab` (Randles–Libersky correction), so that the gradient of
//! a linear field is exact wherever the neighbourhood is complete, also beside walls. Wall
//! neighbours contribute their no-slip mirror velocity `2 v_w - <v_f>` from the wall pass.
//! Where the correction matrix is nearly singular (a few neighbours at a free surface), the
//! uncorrected sum is used.

use crate::model::Model;
use crate::neighbours::NeighbourList;
use crate::particles::Kind;
use crate::vector::{dot, sub};
use lahar_physics::kernel::wendland_f;
use lahar_physics::rheology::{MIN_CORRECTION_DETERMINANT, gradient_weight, shear_rate};
use rayon::prelude::*;

type Matrix<const D: usize> = [[f64; D]; D];

fn determinant<const D: usize>(m: &Matrix<D>) -> f64 {
    match D {
        2 => m[0][0] * m[1][1] - m[0][1] * m[1][0],
        _ => {
            m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
        }
    }
}

/// Inverse by cofactors (D = 2 or 3), for a matrix whose determinant `det` is not small.
fn inverse<const D: usize>(m: &Matrix<D>, det: f64) -> Matrix<D> {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let cofactor = match D {
                2 => {
                    let s = if (i + j) % 2 == 0 { 1.0 } else { -1.0 };
                    s * m[1 - j][1 - i]
                }
                _ => {
                    let (r0, r1) = ((j + 1) % 3, (j + 2) % 3);
                    let (c0, c1) = ((i + 1) % 3, (i + 2) % 3);
                    m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]
                }
            };
            cofactor / det
        })
    })
}

/// Corrected velocity gradient `(grad v)_ij = dv_i/dx_j` of fluid particle `a`.
pub fn velocity_gradient<const D: usize>(
    model: &Model<D>,
    nl: &NeighbourList,
    a: usize,
) -> Matrix<D> {
    let c = model.particles.core;
    let f = &model.particles.fields;
    let (x, v, vm) = (
        f.vector::<D>(c.x),
        f.vector::<D>(c.v),
        f.vector::<D>(c.v_mirror),
    );
    let (rho, m, kind) = (f.scalar(c.rho), f.scalar(c.m), f.ints(c.kind));
    let k = model.kernel;
    let support2 = 4.0 * k.h * k.h;
    let mut grad = [[0.0; D]; D];
    let mut moment = [[0.0; D]; D];
    for &b in nl.of(a) {
        let b = b as usize;
        let r = model.space.delta(&x[a], &x[b]);
        let r2 = dot(&r, &r);
        if r2 >= support2 || r2 == 0.0 {
            continue;
        }
        let w = gradient_weight(m[b] / rho[b], wendland_f(r2.sqrt() / k.h, k.f_norm));
        let v_b = if kind[b] == Kind::WALL { &vm[b] } else { &v[b] };
        let v_ab = sub(&v[a], v_b);
        for i in 0..D {
            let (wv, wr) = (w * v_ab[i], w * r[i]);
            for j in 0..D {
                grad[i][j] += wv * r[j];
            }
            for j in i..D {
                moment[i][j] += wr * r[j];
            }
        }
    }
    for i in 1..D {
        for j in 0..i {
            moment[i][j] = moment[j][i];
        }
    }
    let det = determinant(&moment);
    if det < MIN_CORRECTION_DETERMINANT as f64 {
        return grad;
    }
    let inv = inverse(&moment, det);
    std::array::from_fn(|i| std::array::from_fn(|j| (0..D).map(|l| grad[i][l] * inv[l][j]).sum()))
}

/// Shear rate `sqrt(D:D / 2)` of a velocity gradient, `D = grad v + grad v^T`.
pub fn shear_rate_of<const D: usize>(grad: &Matrix<D>) -> f64 {
    let mut dd = 0.0;
    for i in 0..D {
        for j in 0..D {
            let s = grad[i][j] + grad[j][i];
            dd += s * s;
        }
    }
    shear_rate(dd)
}

/// Writes `viscosity` (and `shear_rate`, when registered) of every fluid particle.
pub fn run<const D: usize>(model: &mut Model<D>, nl: &NeighbourList) {
    let c = model.particles.core;
    let mut mu = model.particles.fields.take(c.mu);
    let mut gd = model
        .particles
        .shear_rate
        .map(|id| model.particles.fields.take(id));
    {
        let m: &Model<D> = model;
        let f = &m.particles.fields;
        let (kind, fluid, t) = (f.ints(c.kind), f.ints(c.fluid), f.scalar(c.t));
        let viscosity_at =
            |a: usize, gd: f64| m.fluids[fluid[a] as usize].rheology.viscosity(gd, t[a]);
        match gd.as_mut() {
            Some(gd) => mu
                .par_iter_mut()
                .zip(gd.par_iter_mut())
                .enumerate()
                .for_each(|(a, (mu, gd))| {
                    if kind[a] == Kind::FLUID {
                        // A Newtonian fluid beside a non-Newtonian one needs no gradient.
                        if m.fluids[fluid[a] as usize].rheology.needs_shear_rate() {
                            *gd = shear_rate_of(&velocity_gradient(m, nl, a));
                        }
                        *mu = viscosity_at(a, *gd);
                    }
                }),
            None => mu.par_iter_mut().enumerate().for_each(|(a, mu)| {
                if kind[a] == Kind::FLUID {
                    *mu = viscosity_at(a, 0.0);
                }
            }),
        }
    }
    model.particles.fields.restore(c.mu, mu);
    if let (Some(id), Some(gd)) = (model.particles.shear_rate, gd) {
        model.particles.fields.restore(id, gd);
    }
}
