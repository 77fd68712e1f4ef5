//! Still water in a tank (`hydrostatic_2d`, `hydrostatic_3d`): after settling, the pressure
//! against `rho g (H - z)`, the particles that left or crossed a wall, and the volume drift.

use super::{Control, Report, ValidationResult, run_to_end};
use crate::plot::{self, Panel, Series, Style};
use lahar_sim::case::Case;
use lahar_sim::particles::Kind;
use std::path::Path;

/// The bar: layer-mean pressure within this fraction of `rho g H` for `z < H - 2h`.
pub const TOLERANCE: f64 = 0.02;

pub fn validate<const D: usize>(
    case: &Case,
    dir: &Path,
    ctl: &Control,
    on_step: impl FnMut(f64, f64),
) -> ValidationResult {
    let initial = lahar_sim::case::build::<D>(case)?;
    let m0 = &initial.model;
    let c = m0.particles.core;
    let (x0, kind0) = (
        m0.particles.fields.vector::<D>(c.x),
        m0.particles.fields.ints(c.kind),
    );
    let up = D - 1;
    let height = (0..x0.len())
        .filter(|&i| kind0[i] == Kind::FLUID)
        .map(|i| x0[i][up])
        .fold(f64::MIN, f64::max)
        + 0.5 * m0.dp;
    let volume0 = lahar_sim::diagnostics::summary(m0).volume;
    let run = run_to_end::<D>(case, dir, None, ctl, on_step)?;
    let m = &run.sim.model;
    let (fluid, g) = (&m.fluids[0], m.physics.gravity[up].abs());
    let scale = fluid.rho0 * g * height;
    let f = &m.particles.fields;
    let (x, p, kind) = (f.vector::<D>(c.x), f.scalar(c.p), f.ints(c.kind));
    // The tank's inner faces: half a cell beyond the fluid at set-up.
    let fluid0 = || (0..x0.len()).filter(|&i| kind0[i] == Kind::FLUID);
    let lo: [f64; D] = std::array::from_fn(|k| {
        fluid0().map(|i| x0[i][k]).fold(f64::INFINITY, f64::min) - 0.5 * m0.dp
    });
    let hi: [f64; D] = std::array::from_fn(|k| {
        fluid0().map(|i| x0[i][k]).fold(f64::NEG_INFINITY, f64::max) + 0.5 * m0.dp
    });
    let mut layers: std::collections::BTreeMap<i64, (f64, f64, usize)> = Default::default();
    let (mut worst_particle, mut through_wall) = (0.0f64, 0usize);
    let mut scatter = Vec::new();
    for i in (0..f.len()).filter(|&i| kind[i] == Kind::FLUID) {
        let z = x[i][up];
        if (0..D).any(|k| x[i][k] < lo[k] || (k != up && x[i][k] > hi[k])) {
            through_wall += 1;
        }
        scatter.push((p[i], z));
        if z < height - 2.0 * m.h() {
            let exact = fluid.rho0 * g * (height - z);
            worst_particle = worst_particle.max((p[i] - exact).abs() / scale);
            let e = layers.entry((z / m.dp).floor() as i64).or_default();
            e.0 += p[i];
            e.1 += z;
            e.2 += 1;
        }
    }
    let layer_error = layers
        .values()
        .map(|(ps, zs, n)| {
            (ps / *n as f64 - fluid.rho0 * g * (height - zs / *n as f64)).abs() / scale
        })
        .fold(0.0, f64::max);
    let volume = lahar_sim::diagnostics::summary(m).volume;
    let mut r = Report::new(&case.name());
    r.value("p_err_max", format!("{layer_error:.4}"));
    r.value("p_err_particle_max", format!("{worst_particle:.4}"));
    r.value("lost", run.sim.removed);
    r.value("leaked_through_walls", run.fluid.through_wall);
    r.value("most_behind_walls", run.fluid.behind_walls.count);
    r.value("through_wall", through_wall);
    r.value(
        "volume_drift",
        format!("{:.3e}", (volume - volume0) / volume0),
    );
    r.value("t", format!("{:.3}", run.sim.time));
    r.passed = layer_error < TOLERANCE && run.sim.removed == 0 && through_wall == 0;
    r.notes.push(format!(
        "p_err_max: largest layer-mean |p - rho g (H - z)| / (rho g H) over layers dp thick with z < H - 2h (H = {height:.4} m); p_err_particle_max: the same for single particles; bar {TOLERANCE}"
    ));
    let figure = dir.join(format!("{}_pressure.png", case.name()));
    let analytic = vec![(0.0, height), (scale, 0.0)];
    plot::panels(
        &figure,
        &[Panel {
            title: format!("{}: pressure at t = {:.2} s", case.name(), run.sim.time),
            x_label: "pressure (Pa)".into(),
            y_label: "height (m)".into(),
            series: vec![
                Series {
                    name: "particles".into(),
                    points: scatter,
                    style: Style::Points,
                },
                Series {
                    name: "rho g (H - z)".into(),
                    points: analytic,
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
