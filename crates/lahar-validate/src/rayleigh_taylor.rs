//! The Rayleigh–Taylor instability (`rayleigh_taylor`): a heavy fluid over a light one,
//! periodic in x with period L, the interface perturbed by one cosine mode of wavenumber
//! `k = 2 pi / L`. While the mode is small (`k a < 0.3`) its amplitude grows at a linear
//! rate. The bar is on the approximation `n = sqrt(A k g + nu^2 k^4) - nu k^2` of
//! equal kinematic viscosities (A the Atwood number); the exact rate, the root of the
//! interface conditions of two deep viscous layers (Chandrasekhar 1961, ch. X:
//! [`exact_rate`]), lies below it where the vortex sheet of the inviscid mode meets a
//! viscous layer thinner than the wavelength: 1.1446 /s against 1.2491 /s for the shipped
//! case (Re 420), and the two meet in the Stokes limit. Both are reported and both are held
//! to the bar. Started from rest, the growing mode comes with the decaying one, `n' = -n -
//! 2 nu k^2`, in the proportion that gives no initial growth: `a(t) = a0 (-n' e^(n t) + n
//! e^(n' t)) / (n - n')`. The rate is fitted to that shape.
//! The amplitudes and the shapes are kept beside the run's checkpoints ([`run_measuring`]),
//! so that it resumes.

use super::{Control, Report, ValidationResult, ValidationRun, run_measuring};
use crate::plot::{self, Panel, Series, Style};
use lahar_sim::case::Case;
use lahar_sim::particles::Kind;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::path::Path;

/// The bar on the fitted growth rate, relative to the linear theory.
pub const TOLERANCE: f64 = 0.1;
/// The linear regime the rate is fitted over: `k a` below this.
pub const LINEAR_LIMIT: f64 = 0.3;
/// Simulated time between amplitude samples (s).
const SAMPLE_INTERVAL: f64 = 0.02;
/// The instants the interface is drawn at (s).
const SHAPES: [f64; 3] = [1.0, 3.0, 5.0];
/// Simulated time between checkpoints (s).
const CHECKPOINT_EVERY: f64 = 0.5;

/// What the run has measured: the `(t, amplitude)` samples, the largest sine part in the
/// linear regime, the heavy fluid's particles at each of `SHAPES`, and the next sample's time.
#[derive(Default, Serialize, Deserialize)]
struct Measured {
    samples: Vec<(f64, f64)>,
    asymmetry: f64,
    shapes: Vec<(f64, Vec<(f64, f64)>)>,
    next_sample: f64,
}

/// The case's parameters that the theory needs: the period, gravity, viscosity, densities.
struct Setup {
    period: f64,
    g: f64,
    nu: f64,
    /// The heavy and the light fluid's densities.
    rho: (f64, f64),
    heavy: u32,
}

impl Setup {
    fn atwood(&self) -> f64 {
        (self.rho.0 - self.rho.1) / (self.rho.0 + self.rho.1)
    }

    fn wavenumber(&self) -> f64 {
        2.0 * PI / self.period
    }

    /// The linear growth rate and the paired decay rate.
    fn rates(&self) -> (f64, f64) {
        let (k, nu) = (self.wavenumber(), self.nu);
        let root = (self.atwood() * k * self.g + nu * nu * k.powi(4)).sqrt();
        (root - nu * k * k, -root - nu * k * k)
    }

    /// `ln(a / a0)` at `t` for the growth rate `n`, the decay rate paired with it.
    fn log_shape(&self, n: f64, t: f64) -> f64 {
        let k = self.wavenumber();
        let decay = -n - 2.0 * self.nu * k * k;
        (((-decay) * (n * t).exp() + n * (decay * t).exp()) / (n - decay)).ln()
    }
}

/// The exact linear growth rate of a mode of wavenumber `k` on the interface between deep
/// layers of densities `rho_heavy` over `rho_light` of one kinematic viscosity `nu > 0` under
/// gravity `g`: the root of [`interface_determinant`] below the inviscid rate `sqrt(A k
/// g)`, which bounds it, bracketed on a logarithmic scan and bisected (NaN where the scan
/// finds no sign change).
pub fn exact_rate(k: f64, g: f64, rho_heavy: f64, rho_light: f64, nu: f64) -> f64 {
    let inviscid = (k * g * (rho_heavy - rho_light) / (rho_heavy + rho_light)).sqrt();
    let det = |n: f64| interface_determinant(n, k, g, rho_heavy, rho_light, nu);
    const SCAN: usize = 600;
    let at = |i: usize| inviscid * 10f64.powf(-6.0 * (1.0 - i as f64 / SCAN as f64));
    let Some(i) = (0..SCAN).find(|&i| det(at(i)) * det(at(i + 1)) <= 0.0) else {
        return f64::NAN;
    };
    bisect(det, at(i), at(i + 1))
}

/// The root of `f` in `[lo, hi]`, where `f` changes sign, to the precision of `f64`.
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(lo) * f(mid) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The determinant of the linear interface conditions for a mode `e^(i k x + n t)`. Each
/// layer's vertical velocity is a potential part `e^(-k |z|)` and a vortical one `e^(-q |z|)`,
/// `q = sqrt(k^2 + n / nu)`; only the potential part carries a pressure, `rho n w / k` (the
/// vortical one satisfies `rho n w = mu lap w`). The rows: `w` continuous, `dw/dz` (the
/// tangential velocity) continuous, the shear stress `mu (d2w/dz2 + k^2 w)` continuous,
/// and the normal stress `-p + 2 mu dw/dz` jumping by the weight `(rho_heavy - rho_light) g
/// eta` of the displaced interface, `eta = w(0) / n`.
fn interface_determinant(n: f64, k: f64, g: f64, rho_u: f64, rho_l: f64, nu: f64) -> f64 {
    let q = (k * k + n / nu).sqrt();
    let (mu_u, mu_l) = (rho_u * nu, rho_l * nu);
    let weight = (rho_u - rho_l) * g / n;
    let mut m = [
        [1.0, 1.0, -1.0, -1.0],
        [-k, -q, -k, -q],
        [
            2.0 * mu_u * k * k,
            mu_u * (q * q + k * k),
            -2.0 * mu_l * k * k,
            -mu_l * (q * q + k * k),
        ],
        [
            -rho_u * n / k - 2.0 * mu_u * k + weight,
            -2.0 * mu_u * q + weight,
            -rho_l * n / k - 2.0 * mu_l * k,
            -2.0 * mu_l * q,
        ],
    ];
    determinant(&mut m)
}

/// The determinant of a 4 x 4 matrix by elimination with partial pivoting (the matrix is
/// overwritten).
fn determinant(m: &mut [[f64; 4]; 4]) -> f64 {
    let mut det = 1.0;
    for col in 0..4 {
        let pivot = (col..4)
            .max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))
            .unwrap_or(col);
        if pivot != col {
            m.swap(pivot, col);
            det = -det;
        }
        let p = m[col][col];
        if p == 0.0 {
            return 0.0;
        }
        det *= p;
        let pivot_row = m[col];
        for row in m.iter_mut().skip(col + 1) {
            let f = row[col] / p;
            for (x, y) in row.iter_mut().zip(pivot_row).skip(col) {
                *x -= f * y;
            }
        }
    }
    det
}

/// The interface's amplitudes in the modes `cos(k x)` and `sin(k x)`: per column dp wide, the
/// height midway between the heavy fluid's lowest particle and the light fluid's highest,
/// projected on each. The perturbation is a cosine, so the sine's part measures how far the
/// flow has lost its mirror symmetry about `x = L / 2`.
fn amplitudes(run: &ValidationRun<2>, s: &Setup) -> (f64, f64) {
    let m = &run.sim.model;
    let c = m.particles.core;
    let f = &m.particles.fields;
    let (x, kind, fluid) = (f.vector::<2>(c.x), f.ints(c.kind), f.ints(c.fluid));
    let columns = (s.period / m.dp).round() as usize;
    let mut bounds = vec![(f64::MAX, f64::MIN); columns];
    for i in (0..f.len()).filter(|&i| kind[i] == Kind::FLUID) {
        let col = ((x[i][0] / m.dp).floor() as i64).rem_euclid(columns as i64) as usize;
        let b = &mut bounds[col];
        if fluid[i] == s.heavy {
            b.0 = b.0.min(x[i][1]);
        } else {
            b.1 = b.1.max(x[i][1]);
        }
    }
    let heights: Vec<(f64, f64)> = bounds
        .iter()
        .enumerate()
        .filter(|(_, (lo, hi))| *lo < f64::MAX && *hi > f64::MIN)
        .map(|(j, (lo, hi))| ((j as f64 + 0.5) * m.dp, 0.5 * (lo + hi)))
        .collect();
    let n = heights.len().max(1) as f64;
    let mean = heights.iter().map(|h| h.1).sum::<f64>() / n;
    let project = |mode: fn(f64) -> f64| {
        2.0 * heights
            .iter()
            .map(|(xc, h)| (h - mean) * mode(s.wavenumber() * xc))
            .sum::<f64>()
            / n
    };
    (project(f64::cos), project(f64::sin))
}

/// The growth rate (and `a0`) whose shape fits the samples `(t, a)` best in `ln a`, by a
/// golden-section search (the error is unimodal in the rate over the bracket).
fn fit_rate(s: &Setup, samples: &[(f64, f64)]) -> (f64, f64) {
    let offset = |n: f64| {
        samples
            .iter()
            .map(|(t, a)| a.ln() - s.log_shape(n, *t))
            .sum::<f64>()
            / samples.len() as f64
    };
    let misfit = |n: f64| {
        let b = offset(n);
        samples
            .iter()
            .map(|(t, a)| (a.ln() - b - s.log_shape(n, *t)).powi(2))
            .sum::<f64>()
    };
    let (mut lo, mut hi) = (1e-3, 20.0);
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..100 {
        let (p, q) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
        if misfit(p) < misfit(q) {
            hi = q;
        } else {
            lo = p;
        }
    }
    let n = 0.5 * (lo + hi);
    (n, offset(n).exp())
}

/// Whether amplitude `a` is in the linear regime.
fn k_a_linear(s: &Setup, a: f64) -> bool {
    s.wavenumber() * a < LINEAR_LIMIT
}

fn setup(run: &ValidationRun<2>, case: &Case) -> Result<Setup, Box<dyn std::error::Error>> {
    let m = &run.sim.model;
    if m.fluids.len() != 2 {
        return Err(format!("{}: two fluids expected", case.path.display()).into());
    }
    let heavy = u32::from(m.fluids[1].rho0 > m.fluids[0].rho0);
    let (rh, rl) = (
        m.fluids[heavy as usize].rho0,
        m.fluids[1 - heavy as usize].rho0,
    );
    let nus: Vec<f64> = m
        .fluids
        .iter()
        .map(|fl| {
            let mu = fl.rheology.consistency.constant()?;
            (!fl.rheology.needs_shear_rate()).then_some(mu / fl.rho0)
        })
        .collect::<Option<_>>()
        .ok_or_else(|| format!("{}: both fluids must be Newtonian", case.path.display()))?;
    if (nus[0] - nus[1]).abs() > 1e-6 * nus[0] {
        return Err(format!(
            "{}: the theory needs equal kinematic viscosities, found {} and {}",
            case.path.display(),
            nus[0],
            nus[1]
        )
        .into());
    }
    let period = super::box_span(case, 0)
        .map(|(a, b)| b - a)
        .filter(|_| m.space.periodic[0])
        .ok_or_else(|| format!("{}: x must be periodic", case.path.display()))?;
    Ok(Setup {
        period,
        g: m.physics.gravity[1].abs(),
        nu: nus[0],
        rho: (rh, rl),
        heavy,
    })
}

pub fn validate(
    case: &Case,
    dir: &Path,
    ctl: &Control,
    mut on_step: impl FnMut(f64, f64),
) -> ValidationResult {
    let mut setup_found: Option<Setup> = None;
    let mut failure: Option<String> = None;
    let every = Some(CHECKPOINT_EVERY);
    let (run, measured) =
        run_measuring::<2, Measured>(case, dir, every, ctl, Measured::default(), |r, m| {
            let t = r.sim.time;
            on_step(t, r.settings.end_time);
            if setup_found.is_none() && failure.is_none() {
                match setup(r, case) {
                    Ok(s) => setup_found = Some(s),
                    Err(e) => failure = Some(e.to_string()),
                }
            }
            let Some(s) = &setup_found else { return };
            let shape_due = |m: &Measured| {
                SHAPES
                    .iter()
                    .copied()
                    .find(|&ts| t >= ts - 1e-9 && m.shapes.iter().all(|(done, _)| *done != ts))
            };
            if t + 1e-12 < m.next_sample && shape_due(m).is_none() {
                return;
            }
            r.sim.backend.sync_host(&mut r.sim.model);
            if t + 1e-12 >= m.next_sample {
                let (a, b) = amplitudes(r, s);
                if k_a_linear(s, a) {
                    m.asymmetry = m.asymmetry.max(b.abs() / a.abs());
                }
                m.samples.push((t, a));
                m.next_sample += SAMPLE_INTERVAL;
            }
            if let Some(ts) = shape_due(m) {
                let model = &r.sim.model;
                let (c, f) = (model.particles.core, &model.particles.fields);
                let (x, kind, fluid) = (f.vector::<2>(c.x), f.ints(c.kind), f.ints(c.fluid));
                let heavy = (0..f.len())
                    .filter(|&i| kind[i] == Kind::FLUID && fluid[i] == s.heavy)
                    .map(|i| (x[i][0].rem_euclid(s.period), x[i][1]))
                    .collect();
                m.shapes.push((ts, heavy));
            }
        })?;
    if let Some(e) = failure {
        return Err(e.into());
    }
    let Measured {
        samples,
        asymmetry,
        shapes,
        ..
    } = measured;
    let s = setup_found.ok_or("the run took no step")?;
    let mut table = String::from("t,amplitude\n");
    for (t, a) in &samples {
        table.push_str(&format!("{t:.6},{a:.6e}\n"));
    }
    std::fs::write(dir.join("amplitude.csv"), table)?;
    let dt_mean = run.sim.time / run.sim.step.max(1) as f64;
    let k = s.wavenumber();
    let linear: Vec<(f64, f64)> = samples
        .iter()
        .copied()
        .take_while(|(_, a)| k_a_linear(&s, *a))
        .collect();
    if linear.len() < 10 || linear.iter().any(|(_, a)| *a <= 0.0) {
        return Err(format!(
            "{}: {} samples in the linear regime, some not growing: no rate to fit",
            case.path.display(),
            linear.len()
        )
        .into());
    }
    let (theory, _) = s.rates();
    let exact = exact_rate(k, s.g, s.rho.0, s.rho.1, s.nu);
    let (rate, a0) = fit_rate(&s, &linear);
    let error = (rate - theory) / theory;
    let error_exact = (rate - exact) / exact;
    let mut r = Report::new(&case.name());
    r.value("atwood", format!("{:.4}", s.atwood()));
    r.value("nu", format!("{:.4e}", s.nu));
    r.value("growth_rate", format!("{rate:.4}"));
    r.value("growth_rate_theory", format!("{theory:.4}"));
    r.value("growth_rate_err", format!("{error:+.4}"));
    r.value("growth_rate_exact", format!("{exact:.4}"));
    r.value("growth_rate_err_exact", format!("{error_exact:+.4}"));
    r.value("a0", format!("{a0:.5}"));
    r.value(
        "linear_until",
        format!("{:.3}", linear.last().map_or(0.0, |l| l.0)),
    );
    r.value("asymmetry", format!("{asymmetry:.2e}"));
    r.value("mean_dt", format!("{dt_mean:.3e}"));
    r.passed = error.abs() < TOLERANCE && error_exact.abs() < TOLERANCE;
    r.notes.push(format!(
        "growth_rate: the rate n of a0 (-n' e^(n t) + n e^(n' t)) / (n - n') (n' = -n - 2 nu k^2) fitted in ln a to the amplitude of the interface's cos(k x) mode (per column dp wide, midway between the heavy fluid's lowest and the light fluid's highest particle), sampled every {SAMPLE_INTERVAL} s while k a < {LINEAR_LIMIT}; theory sqrt(A k g + nu^2 k^4) - nu k^2 (the issue's approximation) and the exact root of two deep viscous layers' interface conditions (Chandrasekhar 1961); bar {TOLERANCE} on both"
    ));
    r.notes.push(
        "asymmetry: the largest |sin(k x) amplitude| / |cos(k x) amplitude| in the linear regime (the start is mirror-symmetric about x = L/2); no bar (reported)".into(),
    );
    let fitted = linear
        .iter()
        .map(|(t, _)| (*t, a0 * s.log_shape(rate, *t).exp()))
        .collect();
    let predicted = |n: f64| {
        linear
            .iter()
            .map(|(t, _)| (*t, a0 * s.log_shape(n, *t).exp()))
            .collect()
    };
    let mut panels = vec![Panel {
        title: "amplitude of the interface mode".into(),
        x_label: "t (s)".into(),
        y_label: "a (m)".into(),
        series: vec![
            Series {
                name: "SPH".into(),
                points: samples
                    .iter()
                    .copied()
                    .filter(|(_, a)| k * a < 2.0 * LINEAR_LIMIT)
                    .collect(),
                style: Style::Points,
            },
            Series {
                name: format!("fit, n = {rate:.3} /s"),
                points: fitted,
                style: Style::Line,
            },
            Series {
                name: format!("approximate theory, n = {theory:.3} /s"),
                points: predicted(theory),
                style: Style::Line,
            },
            Series {
                name: format!("exact linear theory, n = {exact:.3} /s"),
                points: predicted(exact),
                style: Style::Line,
            },
        ],
        log_log: false,
    }];
    for (ts, heavy) in shapes {
        panels.push(Panel {
            title: format!("heavy fluid at t = {ts} s"),
            x_label: "x (m)".into(),
            y_label: "y (m)".into(),
            series: vec![Series {
                name: "heavy".into(),
                points: heavy,
                style: Style::Points,
            }],
            log_log: false,
        });
    }
    let figure = dir.join(format!("{}.png", case.name()));
    plot::panels(&figure, &panels, 4)?;
    r.figures.push(figure);
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::{bisect, exact_rate};
    use std::f64::consts::PI;

    const K: f64 = 2.0 * PI;

    #[test]
    fn in_the_stokes_limit_the_exact_rate_is_the_weight_over_both_viscosities() {
        let (rh, rl, g, nu) = (1.0, 0.9, 9.81, 1.0);
        let stokes = (rh - rl) * g / (2.0 * K * (rh + rl) * nu);
        let n = exact_rate(K, g, rh, rl, nu);
        assert!((n / stokes - 1.0).abs() < 1e-3, "{n} against {stokes}");
    }

    #[test]
    fn over_a_void_the_exact_rate_is_the_free_surface_root() {
        // A heavy fluid over nothing: `(n + 2 nu k^2)^2 - g k = 4 nu^2 k^3 sqrt(k^2 + n/nu)`
        // (Chandrasekhar 1961, the single viscous fluid).
        for nu in [0.1, 0.01] {
            let lamb = |n: f64| {
                (n + 2.0 * nu * K * K).powi(2)
                    - 9.81 * K
                    - 4.0 * nu * nu * K.powi(3) * (K * K + n / nu).sqrt()
            };
            let expected = bisect(lamb, 1e-9, 50.0);
            let n = exact_rate(K, 9.81, 1.0, 1e-9, nu);
            assert!(
                (n / expected - 1.0).abs() < 1e-6,
                "nu {nu}: {n} against {expected}"
            );
        }
    }

    #[test]
    fn the_exact_rate_lies_below_the_approximation_and_tends_to_the_inviscid_one() {
        let (rh, rl, g) = (1.8, 1.0, 1.0);
        let a = (rh - rl) / (rh + rl);
        let nu = 1.0 / 420.0;
        let approximate = (a * K * g + nu * nu * K.powi(4)).sqrt() - nu * K * K;
        let n = exact_rate(K, g, rh, rl, nu);
        assert!(n < 0.95 * approximate, "{n} against {approximate}");
        let inviscid = (a * K * g).sqrt();
        let nearly = exact_rate(K, g, rh, rl, 1e-9);
        assert!(
            (nearly / inviscid - 1.0).abs() < 1e-3,
            "{nearly} against {inviscid}"
        );
    }
}
