//! Body-force driven plane Poiseuille flow of a Herschel–Bulkley fluid (Newtonian, power
//! law, Bingham: PHYSICS.md §8) between plates normal to the last axis, flowing along x: the
//! steady profile against the analytic one, with L1, L2 and Linf errors at several
//! resolutions and the observed order. The no-slip planes are the wall surfaces, dp/2 beyond
//! the last fluid layer.
//!
//! The steady flow depends only on the wall-normal coordinate, so each resolution runs in the
//! narrowest periodic box the neighbour search allows: three cells along every periodic axis.
//!
//! Steady state: each resolution runs to the case's end time; the run counts as steady when
//! the kinetic energy changed by less than [`STEADY_TOLERANCE`] (relative) over the last
//! [`STEADY_FRACTION`] of it (the last second of the paper's 7 s).

use super::{Control, Report, ValidationResult, narrowest, run_to_end, with_replaced};
use crate::plot::{self, Panel, Series, Style};
use lahar_sim::case::{self, Case};
use lahar_sim::materials::Rheology;
use lahar_sim::model::Model;
use lahar_sim::particles::Kind;
use std::path::Path;

/// Largest relative change of the kinetic energy over the last [`STEADY_FRACTION`] of a
/// steady run (about 0.25 % in velocity).
pub const STEADY_TOLERANCE: f64 = 5e-3;
pub const STEADY_FRACTION: f64 = 1.0 / 7.0;

/// Errors of one resolution, relative to the analytic peak velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Errors {
    pub dp: f64,
    pub l1: f64,
    pub l2: f64,
    pub linf: f64,
}

/// The analytic steady profile between no-slip planes `2 half_gap` apart, driven by the
/// pressure gradient `g = rho a`, with `z` measured from the mid-plane:
/// `u = n/(n+1) (G/K)^(1/n) [(L - z0)^(1+1/n) - (|z| - z0)^(1+1/n)]` outside the plug
/// `|z| < z0 = tau0 / G`, and the plug's velocity inside it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Analytic {
    pub k: f64,
    pub n: f64,
    pub tau0: f64,
    pub g: f64,
    pub half_gap: f64,
}

impl Analytic {
    pub fn of(rheology: &Rheology, temperature: f64, g: f64, half_gap: f64) -> Self {
        Analytic {
            k: rheology.consistency.at(temperature),
            n: rheology.index.at(temperature),
            tau0: rheology.yield_stress.at(temperature),
            g,
            half_gap,
        }
    }

    /// The profile of a model's plane Poiseuille case: its first fluid, driven along the first
    /// axis by the body force, between the plates of [`plates`].
    pub fn of_model<const D: usize>(model: &Model<D>) -> Self {
        let fluid = &model.fluids[0];
        Analytic::of(
            &fluid.rheology,
            fluid.temperature,
            fluid.rho0 * model.physics.body_force[0],
            0.5 * plates(model).1,
        )
    }

    /// Plug half-width `tau0 / G`.
    pub fn plug(&self) -> f64 {
        (self.tau0 / self.g).min(self.half_gap)
    }

    pub fn velocity(&self, z: f64) -> f64 {
        let (n, z0) = (self.n, self.plug());
        let e = 1.0 + 1.0 / n;
        n / (n + 1.0)
            * (self.g / self.k).powf(1.0 / n)
            * ((self.half_gap - z0).powf(e) - (z.abs().min(self.half_gap).max(z0) - z0).powf(e))
    }

    pub fn peak(&self) -> f64 {
        self.velocity(0.0)
    }

    /// Shear rate `(G (|z| - z0) / K)^(1/n)` (zero in the plug).
    pub fn shear_rate(&self, z: f64) -> f64 {
        (self.g * (z.abs() - self.plug()).max(0.0) / self.k).powf(1.0 / self.n)
    }
}

/// The lower no-slip plane and the gap of a plane Poiseuille case (plates across the last
/// axis) from its model at set-up: the fluid fills the gap on a lattice whose layers sit half
/// a cell from each plate.
pub fn plates<const D: usize>(model: &Model<D>) -> (f64, f64) {
    let z = D - 1;
    let c = model.particles.core;
    let f = &model.particles.fields;
    let (x, kind) = (f.vector::<D>(c.x), f.ints(c.kind));
    let mut layers: Vec<f64> = (0..f.len())
        .filter(|&i| kind[i] == Kind::FLUID)
        .map(|i| x[i][z])
        .collect();
    layers.sort_by(f64::total_cmp);
    layers.dedup_by(|a, b| (*a - *b).abs() < 1e-6 * model.dp);
    let (first, last) = (layers[0], layers[layers.len() - 1]);
    let cell = (last - first) / (layers.len() - 1).max(1) as f64;
    (first - 0.5 * cell, last - first + cell)
}

/// One resolution's outcome.
pub struct Profile {
    pub errors: Errors,
    /// (distance from the lower no-slip plane, u, effective viscosity) of every fluid particle.
    pub points: Vec<(f64, f64, f64)>,
    pub analytic: Analytic,
    pub gap: f64,
    /// Relative change of the kinetic energy over the last [`STEADY_FRACTION`] of the run.
    pub steadiness: f64,
    pub end_time: f64,
}

/// Relative kinetic-energy change over the last `window` seconds of a `diagnostics.csv`.
fn steadiness(diagnostics: &str, window: f64) -> Option<f64> {
    let ke = diagnostics
        .lines()
        .next()?
        .split(',')
        .position(|c| c == "kinetic_energy")?;
    let rows: Vec<(f64, f64)> = diagnostics
        .lines()
        .skip(1)
        .filter_map(|l| {
            let cols: Vec<&str> = l.split(',').collect();
            Some((cols.first()?.parse().ok()?, cols.get(ke)?.parse().ok()?))
        })
        .collect();
    let &(t_end, ke_end) = rows.last()?;
    let &(_, ke_before) = rows.iter().rev().find(|(t, _)| *t <= t_end - window)?;
    Some((ke_end - ke_before).abs() / ke_end.max(f64::MIN_POSITIVE))
}

/// Runs one resolution to the case's end in `dir` (resuming from a checkpoint there) and
/// measures the profile error.
pub fn profile_at<const D: usize>(
    case: &Case,
    dir: &Path,
    ctl: &Control,
    mut on_step: impl FnMut(f64, f64),
) -> Result<Profile, Box<dyn std::error::Error>> {
    let setup = case::build::<D>(case)?;
    let z = D - 1;
    let (lo, gap) = plates(&setup.model);
    let analytic = Analytic::of_model(&setup.model);
    let checkpoint_every = (setup.run.end_time / 20.0).max(setup.run.vtu_interval);
    let run = run_to_end::<D>(case, dir, Some(checkpoint_every), ctl, |r| {
        on_step(r.sim.time, r.settings.end_time)
    })?;
    let steadiness = steadiness(
        &std::fs::read_to_string(dir.join("diagnostics.csv"))?,
        STEADY_FRACTION * run.sim.time,
    )
    .unwrap_or(f64::INFINITY);
    let m = &run.sim.model;
    let c = m.particles.core;
    let (x, v, mu, kind) = (
        m.particles.fields.vector::<D>(c.x),
        m.particles.fields.vector::<D>(c.v),
        m.particles.fields.scalar(c.mu),
        m.particles.fields.ints(c.kind),
    );
    let peak = analytic.peak();
    let (mut l1, mut l2, mut linf, mut n) = (0.0, 0.0, 0.0f64, 0.0);
    let mut points = Vec::new();
    for i in (0..x.len()).filter(|&i| kind[i] == Kind::FLUID) {
        let height = x[i][z] - lo;
        let e = (v[i][0] - analytic.velocity(height - 0.5 * gap)).abs() / peak;
        l1 += e;
        l2 += e * e;
        linf = linf.max(e);
        n += 1.0;
        points.push((height, v[i][0], mu[i]));
    }
    Ok(Profile {
        errors: Errors {
            dp: m.dp,
            l1: l1 / n,
            l2: (l2 / n).sqrt(),
            linf,
        },
        points,
        analytic,
        gap,
        steadiness,
        end_time: run.sim.time,
    })
}

/// Largest L2 error (relative to the peak velocity) at 32 particles across the gap and finer.
pub const L2_BAR: f64 = 0.02;

/// Runs every resolution (particles across the gap) in `dir/n<N>`, compares each with the
/// analytic profile and writes the profiles and the errors against resolution.
pub fn validate<const D: usize>(
    case: &Case,
    resolutions: &[u32],
    dir: &Path,
    ctl: &Control,
    mut on_step: impl FnMut(f64, f64),
) -> ValidationResult {
    let mut profiles = Vec::new();
    let gap = plates(&case::build::<D>(case)?.model).1;
    for &across in resolutions {
        let c = narrowest::<D>(&with_replaced(case, "dp", gap / across as f64)?)?;
        let p = profile_at::<D>(&c, &dir.join(format!("n{across}")), ctl, &mut on_step)?;
        let e = p.errors;
        eprintln!(
            "{}: {across} particles across: L1 {:.4e} L2 {:.4e} Linf {:.4e}, kinetic energy change over the last {:.3} s {:.2e}",
            case.name(),
            e.l1,
            e.l2,
            e.linf,
            STEADY_FRACTION * p.end_time,
            p.steadiness
        );
        profiles.push((across, p));
    }
    let mut r = Report::new(&case.name());
    let first = &profiles[0].1;
    let a = first.analytic;
    r.value("u_max_analytic", format!("{:.5e}", a.peak()));
    r.value("plug_half_width", format!("{:.4}", a.plug()));
    let rheology = &case::build::<D>(case)?.model.fluids[0].rheology;
    if rheology.min_shear_rate > 0.0 {
        // Where the analytic shear rate is below gd_min, the power-law term is held.
        let capped = 2.0 * a.k * rheology.min_shear_rate.powf(a.n) / (a.g * first.gap);
        r.value("capped_fraction_of_gap", format!("{capped:.3e}"));
    }
    for (across, p) in &profiles {
        let e = p.errors;
        r.value(&format!("n{across}_L1"), format!("{:.4e}", e.l1));
        r.value(&format!("n{across}_L2"), format!("{:.4e}", e.l2));
        r.value(&format!("n{across}_Linf"), format!("{:.4e}", e.linf));
        r.value(
            &format!("n{across}_steadiness"),
            format!("{:.2e}", p.steadiness),
        );
    }
    for w in profiles.windows(2) {
        let (e0, e1) = (w[0].1.errors, w[1].1.errors);
        let order = (e0.l2 / e1.l2).ln() / (e0.dp / e1.dp).ln();
        r.value(
            &format!("order_L2_{}_{}", w[0].0, w[1].0),
            format!("{order:.2}"),
        );
    }
    let finest = profiles.iter().map(|p| p.0).max().unwrap_or(0);
    r.passed = profiles
        .windows(2)
        .all(|w| w[1].1.errors.l2 < w[0].1.errors.l2)
        && profiles
            .iter()
            .filter(|(n, _)| *n >= 32 || *n == finest)
            .all(|(_, p)| p.errors.l2 < L2_BAR)
        && profiles
            .iter()
            .all(|(_, p)| p.steadiness < STEADY_TOLERANCE);
    r.notes.push(format!(
        "errors relative to the analytic peak velocity, over all fluid particles at t = {} s; bar: L2 < {} % at 32 particles across and finer, falling with resolution, kinetic energy steady to {STEADY_TOLERANCE:e} over the last seventh of the run",
        first.end_time,
        100.0 * L2_BAR
    ));
    std::fs::create_dir_all(dir)?;
    let figure = dir.join(format!("{}.png", case.name()));
    let peak = a.peak();
    let mut series: Vec<Series> = profiles
        .iter()
        .map(|(across, p)| Series {
            name: format!("{across} particles across"),
            points: p
                .points
                .iter()
                .map(|&(z, u, _)| (u / peak, z / p.gap))
                .collect(),
            style: Style::Points,
        })
        .collect();
    series.push(Series {
        name: "analytic".into(),
        points: (0..=200)
            .map(|i| {
                let s = i as f64 / 200.0;
                (a.velocity((s - 0.5) * first.gap) / peak, s)
            })
            .collect(),
        style: Style::Line,
    });
    let norm = |name: &str, pick: fn(&Errors) -> f64| Series {
        name: name.into(),
        points: profiles
            .iter()
            .map(|(n, p)| (*n as f64, pick(&p.errors)))
            .collect(),
        style: Style::Line,
    };
    let errors = vec![
        norm("L1", |e| e.l1),
        norm("L2", |e| e.l2),
        norm("Linf", |e| e.linf),
    ];
    plot::panels(
        &figure,
        &[
            Panel {
                title: format!("{}: velocity profiles", case.name()),
                x_label: "u / u_max".into(),
                y_label: "z / gap".into(),
                series,
                log_log: false,
            },
            plot::convergence(
                "error vs resolution",
                "particles across the gap",
                "error / u_max",
                errors,
            ),
        ],
        2,
    )?;
    r.figures.push(figure);
    Ok(r)
}
