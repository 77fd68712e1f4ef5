//! Conduction across a slab (`cases/conduction_slab.toml`): fluid at rest at `T0` between two
//! isothermal plates switched at t = 0 to `T_hot` (x = 0) and `T_cold` (x = L). The profile
//! against the series solution of the heat equation at `kappa t / L^2` = 0.01, 0.05 and 0.2,
//! then the steady straight line and the Nusselt number of each plate, `Nu = Q / (k dT / L)`
//! per unit area of plate, at several resolutions.

use super::{Control, Report, ValidationResult, narrowest, with_replaced};
use crate::plot::{self, Panel, Series, Style};
use lahar_sim::backend::{self, Backend};
use lahar_sim::case::schema::{Shape, ThermalSpec, WallTemperatureSpec};
use lahar_sim::case::{self, Case};
use lahar_sim::model::Model;
use lahar_sim::particles::Kind;
use lahar_sim::simulation::Simulation;
use std::f64::consts::PI;
use std::path::Path;

/// `kappa t / L^2` of the transient's comparisons.
pub const TIMES: [f64; 3] = [0.01, 0.05, 0.2];
/// Largest L2 error, over the temperature jump, at 50 particles across and finer.
pub const L2_BAR: f64 = 0.01;
/// Largest `|Nu - 1|` of either plate at 50 particles across and finer.
pub const NU_BAR: f64 = 0.01;

/// The slab: its plates' temperatures and positions, its initial temperature, diffusivity
/// and conductivity.
#[derive(Clone, Copy, Debug)]
pub struct Slab {
    pub hot: f64,
    pub cold: f64,
    pub initial: f64,
    pub x0: f64,
    pub length: f64,
    pub kappa: f64,
    pub k: f64,
}

impl Slab {
    /// From the case: its tank's isothermal `x-` and `x+` faces and its one fluid.
    pub fn of<const D: usize>(case: &Case) -> Result<Slab, Box<dyn std::error::Error>> {
        let (min, max, thermal) = case
            .file
            .geometry
            .iter()
            .find_map(|s| match s {
                Shape::Tank {
                    min, max, thermal, ..
                } => Some((min[0], max[0], thermal)),
                _ => None,
            })
            .ok_or("the slab needs a tank")?;
        let plate = |face: &str| match thermal.get(face) {
            Some(ThermalSpec::Isothermal {
                temperature: WallTemperatureSpec::Constant(t),
            }) => Ok(*t),
            _ => Err(format!("the slab's `{face}` face must be isothermal")),
        };
        let model = case::build::<D>(case)?.model;
        let fluid = &model.fluids[0];
        let (k, cp) = fluid.heat_properties(fluid.temperature);
        Ok(Slab {
            hot: plate("x-")?,
            cold: plate("x+")?,
            initial: fluid.temperature,
            x0: min,
            length: max - min,
            kappa: k / (fluid.rho0 * cp),
            k,
        })
    }

    /// The series solution at `x` and `tau = kappa t / L^2`: the steady line plus the sine
    /// modes of the initial departure from it, `b_n = 2 int_0^1 (T0 - T_line) sin(n pi s) ds`.
    pub fn temperature(&self, x: f64, tau: f64) -> f64 {
        let s = (x - self.x0) / self.length;
        let jump = self.hot - self.cold;
        let line = self.cold + jump * (1.0 - s);
        let transient: f64 = (1..=400)
            .map(|n| {
                let n = n as f64;
                let npi = n * PI;
                let odd = if n as u64 % 2 == 1 { 2.0 } else { 0.0 };
                let b = 2.0 * ((self.initial - self.cold) * odd - jump) / npi;
                b * (npi * s).sin() * (-npi * npi * tau).exp()
            })
            .sum();
        line + transient
    }
}

/// Fluid particles' (x, T) at the current host state.
fn profile<const D: usize>(model: &Model<D>) -> Vec<(f64, f64)> {
    let c = model.particles.core;
    let f = &model.particles.fields;
    let (x, t, kind) = (f.vector::<D>(c.x), f.scalar(c.t), f.ints(c.kind));
    (0..f.len())
        .filter(|&i| kind[i] == Kind::FLUID)
        .map(|i| (x[i][0], t[i]))
        .collect()
}

/// L2 error over the fluid particles, relative to the temperature jump.
fn l2(points: &[(f64, f64)], exact: impl Fn(f64) -> f64, jump: f64) -> f64 {
    let sum: f64 = points.iter().map(|(x, t)| (t - exact(*x)).powi(2)).sum();
    (sum / points.len() as f64).sqrt() / jump.abs()
}

/// One resolution: the errors at each of [`TIMES`], the steady error, and each plate's Nu.
struct Resolution {
    across: u32,
    errors: Vec<f64>,
    steady: f64,
    nu: Vec<(String, f64)>,
    profiles: Vec<Vec<(f64, f64)>>,
}

fn resolution<const D: usize>(
    case: &Case,
    slab: &Slab,
    across: u32,
    ctl: &Control,
    on_step: &mut impl FnMut(f64, f64),
) -> Result<Resolution, Box<dyn std::error::Error>> {
    let c = narrowest::<D>(&with_replaced(case, "dp", slab.length / across as f64)?)?;
    let setup = case::build::<D>(&c)?;
    let end_tau = setup.run.end_time * slab.kappa / slab.length.powi(2);
    let mut sim = Simulation::new(setup.model, backend::make::<D>(ctl.backends)?);
    let scale = slab.length.powi(2) / slab.kappa;
    let mut out = Resolution {
        across,
        errors: Vec::new(),
        steady: 0.0,
        nu: Vec::new(),
        profiles: Vec::new(),
    };
    for tau in TIMES.iter().copied().chain([end_tau]) {
        sim.stop_at = tau * scale;
        while sim.time < sim.stop_at * (1.0 - 1e-12) {
            if ctl.stop.load(std::sync::atomic::Ordering::Relaxed) {
                return Err("interrupted".into());
            }
            sim.step().map_err(|e| e.to_string())?;
            on_step(sim.time, end_tau * scale);
        }
        sim.backend.sync_host(&mut sim.model);
        let points = profile(&sim.model);
        let exact = |x: f64| slab.temperature(x, tau);
        if tau == end_tau {
            out.steady = l2(&points, exact, slab.hot - slab.cold);
            // Per unit area of plate: the periodic axes' extent.
            let space = &sim.model.space;
            let area: f64 = (1..D).map(|k| space.max[k] - space.min[k]).product();
            let reference = slab.k * (slab.hot - slab.cold) / slab.length * area;
            let flows = sim.backend.wall_heat(&sim.model);
            out.nu = sim
                .model
                .heat_walls
                .iter()
                .zip(flows)
                .map(|(w, q)| (w.name.clone(), q.abs() / reference))
                .collect();
        } else {
            out.errors.push(l2(&points, exact, slab.hot - slab.cold));
        }
        out.profiles.push(points);
    }
    Ok(out)
}

/// Runs each resolution (particles across the slab) and compares it with the series.
pub fn validate<const D: usize>(
    case: &Case,
    resolutions: &[u32],
    dir: &Path,
    ctl: &Control,
    mut on_step: impl FnMut(f64, f64),
) -> ValidationResult {
    let slab = Slab::of::<D>(case)?;
    let mut runs = Vec::new();
    for &across in resolutions {
        let r = resolution::<D>(case, &slab, across, ctl, &mut on_step)?;
        eprintln!(
            "{}: {across} across: L2 {:?} at kappa t/L^2 {TIMES:?}, steady {:.2e}, Nu {:?}",
            case.name(),
            r.errors,
            r.steady,
            r.nu
        );
        runs.push(r);
    }
    let mut rep = Report::new(&case.name());
    rep.value("kappa", format!("{:.4e}", slab.kappa));
    for r in &runs {
        for (tau, e) in TIMES.iter().zip(&r.errors) {
            rep.value(&format!("n{}_L2_tau{tau}", r.across), format!("{e:.3e}"));
        }
        rep.value(
            &format!("n{}_L2_steady", r.across),
            format!("{:.3e}", r.steady),
        );
        for (name, nu) in &r.nu {
            rep.value(&format!("n{}_Nu_{name}", r.across), format!("{nu:.5}"));
        }
    }
    let fine = |r: &&Resolution| r.across >= 50;
    rep.passed = runs.windows(2).all(|w| {
        w[0].errors
            .iter()
            .zip(&w[1].errors)
            .all(|(coarse, finer)| finer < coarse)
    }) && runs.iter().filter(fine).all(|r| {
        r.errors.iter().all(|&e| e < L2_BAR)
            && r.steady < L2_BAR
            && r.nu.iter().all(|(_, nu)| (nu - 1.0).abs() < NU_BAR)
    });
    rep.notes.push(format!(
        "h = 1.5 dp with the measured kernel normalisation; L2 over every fluid particle against the series (400 modes), relative to the plates' temperature difference; bar: below {} % at each time at 50 particles across and finer, falling with resolution; steady: |Nu - 1| < {NU_BAR} for both plates",
        100.0 * L2_BAR
    ));
    std::fs::create_dir_all(dir)?;
    let figure = dir.join(format!("{}.png", case.name()));
    let taus: Vec<f64> = TIMES.iter().copied().chain([1.0]).collect();
    let finest = runs.last().ok_or("no resolution")?;
    let mut series: Vec<Series> = Vec::new();
    for (i, tau) in taus.iter().enumerate() {
        let tau_exact = if i == TIMES.len() { 10.0 } else { *tau };
        series.push(Series {
            name: format!("series, kappa t/L^2 = {tau}"),
            points: (0..=200)
                .map(|j| {
                    let x = slab.x0 + slab.length * j as f64 / 200.0;
                    (x, slab.temperature(x, tau_exact))
                })
                .collect(),
            style: Style::Line,
        });
        series.push(Series {
            name: format!("{} across", finest.across),
            points: finest.profiles[i].clone(),
            style: Style::Points,
        });
    }
    let errors: Vec<Series> = TIMES
        .iter()
        .enumerate()
        .map(|(i, tau)| Series {
            name: format!("kappa t/L^2 = {tau}"),
            points: runs
                .iter()
                .map(|r| (r.across as f64, r.errors[i]))
                .collect(),
            style: Style::Line,
        })
        .collect();
    plot::panels(
        &figure,
        &[
            Panel {
                title: format!("{}: temperature across the slab", case.name()),
                x_label: "x (m)".into(),
                y_label: "T".into(),
                series,
                log_log: false,
            },
            plot::convergence(
                "L2 error / temperature jump",
                "particles across",
                "L2 / dT",
                errors,
            ),
        ],
        2,
    )?;
    rep.figures.push(figure);
    Ok(rep)
}
