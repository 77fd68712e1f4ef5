//! Body-force driven plane Poiseuille flow (`poiseuille_2d`): the steady profile against
//! `u(y) = f y (L - y) / (2 nu)` (no-slip planes at the wall surfaces, dp/2 beyond the last
//! fluid layer), with L1, L2 and Linf errors at several resolutions and the observed order.

use super::{Report, ValidationResult, with_replaced};
use crate::backend::Cpu;
use crate::case::{self, Case};
use crate::output::plot::{self, Panel, Series, Style};
use crate::particles::Kind;
use crate::run::Run;
use std::path::Path;

/// Errors of one resolution, relative to the analytic peak velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Errors {
    pub dp: f64,
    pub l1: f64,
    pub l2: f64,
    pub linf: f64,
}

/// One resolution's outcome: its errors, the (y - y_wall, u) points, the analytic peak and
/// the gap.
pub type Profile = (Errors, Vec<(f64, f64)>, f64, f64);

/// Runs one resolution to the case's end and measures the profile error.
pub fn errors_at(case: &Case) -> Result<Profile, Box<dyn std::error::Error>> {
    let setup = case::build::<2>(case)?;
    let gap = setup.model.space.max[1] - setup.model.space.min[1];
    let y0 = setup.model.space.min[1];
    let nu = setup.model.fluids[0].mu / setup.model.fluids[0].rho0;
    let force = setup.model.physics.body_force[0];
    let end = setup.run.end_time;
    let mut run = Run::quiet(setup, Cpu::default());
    while run.sim.time < end {
        run.sim.step()?;
    }
    let m = &run.sim.model;
    let c = m.particles.core;
    let (x, v, kind) = (
        m.particles.fields.vector::<2>(c.x),
        m.particles.fields.vector::<2>(c.v),
        m.particles.fields.ints(c.kind),
    );
    let exact = |y: f64| force * (y - y0) * (gap - (y - y0)) / (2.0 * nu);
    let peak = exact(y0 + 0.5 * gap);
    let (mut l1, mut l2, mut linf, mut n) = (0.0, 0.0, 0.0f64, 0.0);
    let mut profile = Vec::new();
    for i in (0..x.len()).filter(|&i| kind[i] == Kind::FLUID) {
        let e = (v[i][0] - exact(x[i][1])).abs() / peak;
        l1 += e;
        l2 += e * e;
        linf = linf.max(e);
        n += 1.0;
        profile.push((x[i][1] - y0, v[i][0]));
    }
    Ok((
        Errors {
            dp: m.dp,
            l1: l1 / n,
            l2: (l2 / n).sqrt(),
            linf,
        },
        profile,
        peak,
        gap,
    ))
}

pub fn validate(case: &Case, resolutions: &[f64], dir: &Path) -> ValidationResult {
    let mut results = Vec::new();
    let mut profiles = Vec::new();
    let (mut peak, mut gap) = (0.0, 0.0);
    for &dp in resolutions {
        let c = with_replaced(case, "dp", dp)?;
        let (e, profile, p, g) = errors_at(&c)?;
        eprintln!(
            "poiseuille: dp = {dp:e}: L1 {:.4e} L2 {:.4e} Linf {:.4e}",
            e.l1, e.l2, e.linf
        );
        results.push(e);
        profiles.push((dp, profile));
        (peak, gap) = (p, g);
    }
    let mut r = Report::new(&case.name());
    for e in &results {
        let n = (gap / e.dp).round();
        r.value(&format!("n{n}_L1"), format!("{:.4e}", e.l1));
        r.value(&format!("n{n}_L2"), format!("{:.4e}", e.l2));
        r.value(&format!("n{n}_Linf"), format!("{:.4e}", e.linf));
    }
    for w in results.windows(2) {
        let order = (w[0].l2 / w[1].l2).ln() / (w[0].dp / w[1].dp).ln();
        r.value(
            &format!("order_L2_{:.0}_{:.0}", gap / w[0].dp, gap / w[1].dp),
            format!("{order:.2}"),
        );
    }
    r.passed = results.windows(2).all(|w| w[1].l2 < w[0].l2) && results.iter().all(|e| e.l2 < 0.05);
    r.notes.push("errors relative to the analytic peak velocity, over all fluid particles at the end time; bar: L2 < 5 % and falling with resolution".into());
    std::fs::create_dir_all(dir)?;
    let figure = dir.join("poiseuille_2d.png");
    let mut series: Vec<Series> = profiles
        .iter()
        .map(|(dp, pts)| Series {
            name: format!("{} particles across", (gap / dp).round()),
            points: pts.iter().map(|&(y, u)| (u / peak, y / gap)).collect(),
            style: Style::Points,
        })
        .collect();
    let exact: Vec<(f64, f64)> = (0..=50)
        .map(|i| {
            let s = i as f64 / 50.0;
            (4.0 * s * (1.0 - s), s)
        })
        .collect();
    series.push(Series {
        name: "analytic".into(),
        points: exact,
        style: Style::Line,
    });
    let errors = vec![
        Series {
            name: "L1".into(),
            points: results.iter().map(|e| (gap / e.dp, e.l1)).collect(),
            style: Style::Line,
        },
        Series {
            name: "L2".into(),
            points: results.iter().map(|e| (gap / e.dp, e.l2)).collect(),
            style: Style::Line,
        },
        Series {
            name: "Linf".into(),
            points: results.iter().map(|e| (gap / e.dp, e.linf)).collect(),
            style: Style::Line,
        },
    ];
    plot::panels(
        &figure,
        &[
            Panel {
                title: "Poiseuille: velocity profiles".into(),
                x_label: "u / u_max".into(),
                y_label: "y / L".into(),
                series,
                log_log: false,
            },
            Panel {
                title: "error vs resolution".into(),
                x_label: "particles across the gap".into(),
                y_label: "error / u_max".into(),
                series: errors,
                log_log: results.len() > 1,
            },
        ],
        2,
    )?;
    r.figures.push(figure);
    Ok(r)
}
