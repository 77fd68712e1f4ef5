//! The oscillating drop (`oscillating_drop`): a 2-D drop started at rest in the shape of its
//! second mode, `r = R (1 + eps cos 2 theta)`, in a fluid around it, no gravity, surface
//! tension sigma between them. Small oscillations of mode n of a 2-D drop have
//! `omega^2 = n (n^2 - 1) sigma / ((rho_i + rho_o) R^3)` (Lamb 1932, §275, in the plane),
//! `6 sigma / ((rho_i + rho_o) R^3)` for n = 2; a small viscosity (Ohnesorge number at most
//! 0.01) damps them and lowers the frequency by a fraction of the order of its square.
//!
//! The deformation is read from the drop's second moments about its centroid,
//! `e = (I_xx - I_yy) / (I_xx + I_yy)` (`2 eps cos(omega t)` while small), at every step. The
//! period is that of the damped cosine `c + exp(-beta t) (a cos(omega t) + b sin(omega t))`
//! fitted to the whole history by least squares, so that an offset of the deformation (the
//! lattice's own anisotropy) does not move it as it moves the zero crossings; the period from
//! the crossings, `2 (t_last - t_first) / (crossings - 1)`, is reported beside it.
//! The history is kept beside the run's checkpoints ([`run_measuring`]), so that it resumes.

use super::{
    Control, Report, ValidationResult, ValidationRun, equivalent_radius, fluid_positions,
    run_measuring,
};
use crate::plot::{self, Panel, Series, Style};
use lahar_sim::case::Case;
use std::f64::consts::PI;
use std::path::Path;

/// The bar on the period, relative to the inviscid theory's.
pub const TOLERANCE: f64 = 0.05;
/// Zero crossings of the deformation needed: an oscillation, not a decay.
const CROSSINGS: usize = 3;
/// The largest residual RMS of the fit, relative to its amplitude, for its period to count.
const MISFIT: f64 = 0.25;

/// The drop's deformation `(I_xx - I_yy) / (I_xx + I_yy)` and its particle count.
fn deformation(run: &ValidationRun<2>, drop: u32) -> (f64, usize) {
    let members = fluid_positions(&run.sim.model, drop);
    let n = members.len().max(1) as f64;
    let centre = [0, 1].map(|k| members.iter().map(|p| p[k]).sum::<f64>() / n);
    let (mut ixx, mut iyy) = (0.0, 0.0);
    for p in &members {
        ixx += (p[0] - centre[0]).powi(2);
        iyy += (p[1] - centre[1]).powi(2);
    }
    ((ixx - iyy) / (ixx + iyy), members.len())
}

/// The damped cosine `c + exp(-beta t) (a cos(omega t) + b sin(omega t))` closest to a
/// series in least squares.
#[derive(Debug, Clone, Copy)]
struct DampedCosine {
    omega: f64,
    beta: f64,
    cosine: f64,
    sine: f64,
    offset: f64,
    /// The RMS of the residual.
    residual: f64,
}

impl DampedCosine {
    fn at(&self, t: f64) -> f64 {
        let phase = self.omega * t;
        self.offset + (-self.beta * t).exp() * (self.cosine * phase.cos() + self.sine * phase.sin())
    }

    fn amplitude(&self) -> f64 {
        self.cosine.hypot(self.sine)
    }
}

/// Fits a [`DampedCosine`] with `omega` within a factor 2 of `omega_guess` and a decay rate
/// between 0 and `omega_guess / 2`: for each pair on a grid the offset and the two amplitudes
/// follow by linear least squares; the best pair's neighbourhood is searched again finer.
fn fit_damped_cosine(series: &[(f64, f64)], omega_guess: f64) -> DampedCosine {
    let stride = (series.len() / 2000).max(1);
    let samples: Vec<(f64, f64)> = series.iter().step_by(stride).copied().collect();
    let solve = |omega: f64, beta: f64| -> DampedCosine {
        let mut normal = [[0.0f64; 3]; 3];
        let mut rhs = [0.0f64; 3];
        for &(t, e) in &samples {
            let decay = (-beta * t).exp();
            let basis = [1.0, decay * (omega * t).cos(), decay * (omega * t).sin()];
            for i in 0..3 {
                rhs[i] += basis[i] * e;
                for j in 0..3 {
                    normal[i][j] += basis[i] * basis[j];
                }
            }
        }
        let [offset, cosine, sine] = solve3(normal, rhs);
        let mut fit = DampedCosine {
            omega,
            beta,
            cosine,
            sine,
            offset,
            residual: 0.0,
        };
        let squares: f64 = samples.iter().map(|&(t, e)| (e - fit.at(t)).powi(2)).sum();
        fit.residual = (squares / samples.len() as f64).sqrt();
        fit
    };
    let search = |omegas: (f64, f64), betas: (f64, f64), n: usize| -> DampedCosine {
        let at = |(lo, hi): (f64, f64), k: usize| lo + (hi - lo) * k as f64 / n as f64;
        (0..=n)
            .flat_map(|i| (0..=n).map(move |j| (i, j)))
            .map(|(i, j)| solve(at(omegas, i), at(betas, j).max(0.0)))
            .min_by(|x, y| x.residual.total_cmp(&y.residual))
            .expect("a grid of at least one point")
    };
    let (omegas, betas) = (
        (0.5 * omega_guess, 2.0 * omega_guess),
        (0.0, 0.5 * omega_guess),
    );
    let n = 60;
    let coarse = search(omegas, betas, n);
    let (dw, db) = (
        (omegas.1 - omegas.0) / n as f64,
        (betas.1 - betas.0) / n as f64,
    );
    search(
        (coarse.omega - dw, coarse.omega + dw),
        (coarse.beta - db, coarse.beta + db),
        n,
    )
}

/// Solves a symmetric 3 x 3 system by Cramer's rule (the normal equations of three basis
/// functions that are never collinear over a history of several samples).
fn solve3(m: [[f64; 3]; 3], r: [f64; 3]) -> [f64; 3] {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let whole = det(m);
    [0, 1, 2].map(|k| {
        let mut column = m;
        for (row, value) in column.iter_mut().zip(r) {
            row[k] = value;
        }
        det(column) / whole
    })
}

/// The times `series` crosses zero, by linear interpolation between samples.
fn zero_crossings(series: &[(f64, f64)]) -> Vec<f64> {
    series
        .windows(2)
        .filter(|w| w[0].1 != 0.0 && w[0].1.signum() != w[1].1.signum())
        .map(|w| {
            let ((t0, e0), (t1, e1)) = (w[0], w[1]);
            t0 + (t1 - t0) * e0 / (e0 - e1)
        })
        .collect()
}

pub fn validate(
    case: &Case,
    dir: &Path,
    ctl: &Control,
    mut on_step: impl FnMut(f64, f64),
) -> ValidationResult {
    let initial = lahar_sim::case::build::<2>(case)?;
    let m0 = &initial.model;
    let drop = m0
        .fluids
        .iter()
        .position(|f| f.name == "drop")
        .ok_or_else(|| format!("{}: no fluid named `drop`", case.path.display()))?
        as u32;
    let interface = m0
        .physics
        .interfaces
        .first()
        .ok_or_else(|| format!("{}: no [[interface]]", case.path.display()))?;
    let (sigma, pair) = (interface.sigma, interface.fluids);
    let densities = pair.map(|f| m0.fluids[f as usize].rho0);
    let end = initial.run.end_time;
    let every = Some(0.1 * end);
    let (run, history) =
        run_measuring::<2, Vec<(f64, f64)>>(case, dir, every, ctl, Vec::new(), |r, history| {
            on_step(r.sim.time, end);
            r.sim.backend.sync_host(&mut r.sim.model);
            history.push((r.sim.time, deformation(r, drop).0));
        })?;
    let count = deformation(&run, drop).1;
    let dp = run.sim.model.dp;
    let radius = equivalent_radius::<2>(count, dp);
    let fl = &run.sim.model.fluids[drop as usize];
    let mu = fl.rheology.viscosity(1.0, fl.temperature);
    let omega = (6.0 * sigma / ((densities[0] + densities[1]) * radius.powi(3))).sqrt();
    let theory = 2.0 * PI / omega;
    let crossings = zero_crossings(&history);
    let mut r = Report::new(&case.name());
    r.value("radius_dp", format!("{:.2}", radius / dp));
    r.value("theory_period_s", format!("{theory:.4}"));
    r.value("crossings", crossings.len());
    let ohnesorge = mu / (fl.rho0 * sigma * radius).sqrt();
    r.value("ohnesorge", format!("{ohnesorge:.4}"));
    let e0 = history[0].1;
    r.value("initial_deformation", format!("{e0:.4}"));
    if let Some(first) = crossings.first() {
        r.value("first_crossing_s", format!("{first:.4}"));
        r.value("quarter_period_s", format!("{:.4}", 0.25 * theory));
    }
    let fit = fit_damped_cosine(&history, omega);
    let period = 2.0 * PI / fit.omega;
    let err = period / theory - 1.0;
    r.value("period_s", format!("{period:.4}"));
    r.value("period_err", format!("{err:+.4}"));
    r.value("decay_rate_per_s", format!("{:.4}", fit.beta));
    r.value("fit_amplitude", format!("{:.4}", fit.amplitude()));
    r.value("fit_offset", format!("{:+.4}", fit.offset));
    let misfit = fit.residual / fit.amplitude();
    r.value("fit_residual_of_amplitude", format!("{misfit:.3}"));
    if crossings.len() >= 2 {
        let span = crossings[crossings.len() - 1] - crossings[0];
        r.value(
            "period_crossings_s",
            format!("{:.4}", 2.0 * span / (crossings.len() - 1) as f64),
        );
        let last = history
            .iter()
            .filter(|(t, _)| *t >= crossings[crossings.len() - 2])
            .map(|(_, e)| e.abs())
            .fold(0.0, f64::max);
        r.value("last_swing_of_initial", format!("{:.3}", last / e0.abs()));
    }
    r.passed = err.abs() < TOLERANCE && misfit < MISFIT && crossings.len() >= CROSSINGS;
    r.notes.push(format!(
        "period: of the damped cosine c + exp(-beta t) (a cos(omega t) + b sin(omega t)) fitted by least squares to the deformation (I_xx - I_yy) / (I_xx + I_yy) of the drop's particles at every step, against 2 pi / omega with omega^2 = 6 sigma / ((rho_i + rho_o) R^3), R the radius of the drop's area; bar {TOLERANCE}, with the fit's residual RMS below {MISFIT} of its amplitude and at least {CROSSINGS} zero crossings; period_crossings_s: 2 (t_last - t_first) / (crossings - 1); first_crossing_s: the first zero crossing, against a quarter of the theory's period; last_swing_of_initial: the largest |deformation| after the last but one crossing over the initial"
    ));
    let figure = dir.join(format!("{}.png", case.name()));
    let curve = |f: &dyn Fn(f64) -> f64| -> Vec<(f64, f64)> {
        history
            .iter()
            .step_by(10)
            .map(|(t, _)| (*t, f(*t)))
            .collect()
    };
    let theory_curve = curve(&|t| e0 * (omega * t).cos());
    let fit_curve = curve(&|t| fit.at(t));
    plot::panels(
        &figure,
        &[Panel {
            title: "drop deformation (I_xx - I_yy) / (I_xx + I_yy)".into(),
            x_label: "t (s)".into(),
            y_label: "deformation".into(),
            series: vec![
                Series {
                    name: "Lahar".into(),
                    points: history.iter().step_by(5).copied().collect(),
                    style: Style::Line,
                },
                Series {
                    name: "inviscid theory".into(),
                    points: theory_curve,
                    style: Style::Line,
                },
                Series {
                    name: "damped cosine fitted".into(),
                    points: fit_curve,
                    style: Style::Line,
                },
            ],
            log_log: false,
        }],
        1,
    )?;
    r.figures.push(figure);
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::{fit_damped_cosine, zero_crossings};

    #[test]
    fn the_fit_finds_a_damped_cosine_about_an_offset() {
        let (omega, beta) = (1.7, 0.08);
        let series: Vec<(f64, f64)> = (0..3000)
            .map(|i| {
                let t = i as f64 * 3e-3;
                let wobble = 2e-3 * (37.0 * t).sin();
                (
                    t,
                    0.01 + (-beta * t).exp() * 0.1 * (omega * t + 0.3).cos() + wobble,
                )
            })
            .collect();
        let fit = fit_damped_cosine(&series, 1.5);
        assert!((fit.omega / omega - 1.0).abs() < 2e-3, "{fit:?}");
        assert!((fit.beta - beta).abs() < 5e-3, "{fit:?}");
        assert!((fit.offset - 0.01).abs() < 1e-3, "{fit:?}");
        assert!((fit.amplitude() - 0.1).abs() < 2e-3, "{fit:?}");
    }

    #[test]
    fn crossings_fall_between_the_samples_of_opposite_sign() {
        let series: Vec<(f64, f64)> = (0..=40)
            .map(|i| {
                let t = i as f64 * 0.1;
                (t, (std::f64::consts::PI * t).cos())
            })
            .collect();
        let found = zero_crossings(&series);
        assert_eq!(found.len(), 4, "{found:?}");
        for (k, t) in found.iter().enumerate() {
            assert!((t - (0.5 + k as f64)).abs() < 2e-3, "{found:?}");
        }
    }
}
