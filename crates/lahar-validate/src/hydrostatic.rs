//! Still water in a tank (`hydrostatic_2d`, `hydrostatic_3d`): whether it stays still and
//! settles to `rho g (H - z)`. Over the last second of the run, the time-mean velocity field
//! (2 dp bins) and the time-mean pressure of each layer; the kinetic energy of that second
//! against the second around half time (it must not grow); the particles that left or lie
//! behind a wall; the volume drift. The windows and the energy's history are kept beside the
//! run's checkpoints ([`run_measuring`]), so that it resumes.

use super::{Control, Report, ValidationResult, ValidationRun, as_pairs, run_measuring};
use crate::plot::{self, Panel, Series, Style};
use lahar_sim::case::Case;
use lahar_sim::particles::Kind;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// The bar on the layer-mean pressure: within this fraction of `rho g H` for `z < H - 2h`.
pub const TOLERANCE: f64 = 0.01;
/// The bar on the largest speed of the time-mean velocity field, over `sqrt(g H)`.
pub const MEAN_FLOW_TOLERANCE: f64 = 0.005;
/// The length of the windows averaged over (s).
pub const WINDOW: f64 = 1.0;

/// Sums over a time window, each value weighted by the step's dt.
#[derive(Default, Serialize, Deserialize)]
struct Window {
    /// By 2 dp bin (its index 0 along the axes the case does not have): the sum of `v dt` of the
    /// particles in it, and of their `dt`.
    #[serde(with = "as_pairs")]
    flow: BTreeMap<[i64; 3], ([f64; 3], f64)>,
    /// By layer dp thick: the sums of `p dt`, `z dt` and `dt`.
    layers: BTreeMap<i64, (f64, f64, f64)>,
    /// The sums of `KE dt` and `dt`.
    energy: (f64, f64),
}

/// What the run has measured: the middle and last windows, and the kinetic energy over time.
#[derive(Default, Serialize, Deserialize)]
struct Measured {
    middle: Window,
    last: Window,
    energy: Vec<(f64, f64)>,
}

impl Window {
    fn add<const D: usize>(&mut self, run: &ValidationRun<D>, dt: f64, height: f64) {
        let m = &run.sim.model;
        let c = m.particles.core;
        let f = &m.particles.fields;
        let (x, v, p, mass, kind) = (
            f.vector::<D>(c.x),
            f.vector::<D>(c.v),
            f.scalar(c.p),
            f.scalar(c.m),
            f.ints(c.kind),
        );
        let up = D - 1;
        let mut ke = 0.0;
        for i in (0..f.len()).filter(|&i| kind[i] == Kind::FLUID) {
            let speed2: f64 = v[i].iter().map(|u| u * u).sum();
            ke += 0.5 * mass[i] * speed2;
            let mut bin = [0; 3];
            for (b, xk) in bin.iter_mut().zip(&x[i]) {
                *b = (xk / (2.0 * m.dp)).floor() as i64;
            }
            let e = self.flow.entry(bin).or_default();
            for (sum, u) in e.0.iter_mut().zip(&v[i]) {
                *sum += u * dt;
            }
            e.1 += dt;
            let z = x[i][up];
            if z < height - 2.0 * m.h() {
                let l = self.layers.entry((z / m.dp).floor() as i64).or_default();
                l.0 += p[i] * dt;
                l.1 += z * dt;
                l.2 += dt;
            }
        }
        self.energy.0 += ke * dt;
        self.energy.1 += dt;
    }

    fn mean_energy(&self) -> f64 {
        self.energy.0 / self.energy.1
    }

    /// The largest speed of the time-mean velocity field over bins occupied at least one
    /// particle's worth of the window on average.
    fn largest_mean_speed(&self) -> f64 {
        let span = self.energy.1;
        self.flow
            .values()
            .filter(|(_, t)| *t >= span)
            .map(|(vt, t)| vt.iter().map(|u| (u / t).powi(2)).sum::<f64>().sqrt())
            .fold(0.0, f64::max)
    }

    /// The largest `|<p> - rho g (H - <z>)|` over the layers, and the layers' time means.
    fn layer_error(&self, rho_g: f64, height: f64) -> (f64, Vec<(f64, f64)>) {
        let means: Vec<(f64, f64)> = self
            .layers
            .values()
            .map(|(pt, zt, t)| (pt / t, zt / t))
            .collect();
        let worst = means
            .iter()
            .map(|(p, z)| (p - rho_g * (height - z)).abs())
            .fold(0.0, f64::max);
        (worst, means)
    }
}

pub fn validate<const D: usize>(
    case: &Case,
    dir: &Path,
    ctl: &Control,
    mut on_step: impl FnMut(f64, f64),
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
    let end = initial.run.end_time;
    if end < 2.0 * WINDOW {
        return Err(format!(
            "{}: time.end = {end} s is too short: the still-water windows need {} s",
            case.path.display(),
            2.0 * WINDOW
        )
        .into());
    }
    let (mid, late) = (0.5 * (end - WINDOW), end - WINDOW);
    let every = Some(0.5 * WINDOW);
    let (run, measured) =
        run_measuring::<D, Measured>(case, dir, every, ctl, Measured::default(), |r, w| {
            let t = r.sim.time;
            on_step(t, end);
            let dt = r.sim.last.as_ref().map_or(0.0, |i| i.dt);
            let in_middle = t > mid && t <= mid + WINDOW;
            if in_middle || t > late || r.sim.step % 50 == 0 {
                r.sim.backend.sync_host(&mut r.sim.model);
                if in_middle {
                    w.middle.add(r, dt, height);
                }
                if t > late {
                    w.last.add(r, dt, height);
                }
                w.energy.push((
                    t,
                    lahar_sim::diagnostics::summary(&r.sim.model).kinetic_energy,
                ));
            }
        })?;
    let Measured {
        middle,
        last,
        energy,
    } = measured;
    let m = &run.sim.model;
    let (fluid, g) = (&m.fluids[0], m.physics.gravity[up].abs());
    let scale = fluid.rho0 * g * height;
    let wave_speed = (g * height).sqrt();
    let f = &m.particles.fields;
    let (x, p, kind) = (f.vector::<D>(c.x), f.scalar(c.p), f.ints(c.kind));
    let scatter: Vec<(f64, f64)> = (0..f.len())
        .filter(|&i| kind[i] == Kind::FLUID)
        .map(|i| (p[i], x[i][up]))
        .collect();
    let (layer_error, layer_means) = last.layer_error(fluid.rho0 * g, height);
    let layer_error = layer_error / scale;
    let mean_flow = last.largest_mean_speed() / wave_speed;
    let (ke_mid, ke_late) = (middle.mean_energy(), last.mean_energy());
    let volume = lahar_sim::diagnostics::summary(m).volume;
    let leaks = run.fluid.through_wall;
    let mut r = Report::new(&case.name());
    r.value("p_err_max", format!("{layer_error:.4}"));
    r.value("mean_flow_max", format!("{mean_flow:.5}"));
    r.value("ke_mid", format!("{ke_mid:.4e}"));
    r.value("ke_late", format!("{ke_late:.4e}"));
    r.value("removed", run.sim.removed);
    r.value("left_over_walls", run.fluid.over_wall);
    r.value("leaked_through_walls", leaks);
    r.value("most_behind_walls", run.fluid.behind_walls.count);
    r.value(
        "volume_drift",
        format!("{:.3e}", (volume - volume0) / volume0),
    );
    r.value("t", format!("{:.3}", run.sim.time));
    r.passed = layer_error < TOLERANCE
        && mean_flow < MEAN_FLOW_TOLERANCE
        && ke_late <= ke_mid
        && run.sim.removed == 0
        && leaks == 0;
    r.notes.push(format!(
        "over the last {WINDOW} s ([{late}, {end}] s): p_err_max, the largest |<p> - rho g (H - <z>)| / (rho g H) of the time-mean pressure of layers dp thick with z < H - 2h (H = {height:.4} m), bar {TOLERANCE}; mean_flow_max, the largest speed of the time-mean velocity field in 2 dp bins over sqrt(g H) = {wave_speed:.3} m/s, bar {MEAN_FLOW_TOLERANCE}"
    ));
    r.notes.push(format!(
        "ke_mid, ke_late: the time-mean kinetic energy (J) over [{mid}, {}] s and over the last {WINDOW} s; bar ke_late <= ke_mid (the start-up waves may decay, nothing may grow)",
        mid + WINDOW
    ));
    let figure = dir.join(format!("{}_pressure.png", case.name()));
    let analytic = vec![(0.0, height), (scale, 0.0)];
    plot::panels(
        &figure,
        &[
            Panel {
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
                        name: format!("layer means over the last {WINDOW} s"),
                        points: layer_means,
                        style: Style::Points,
                    },
                    Series {
                        name: "rho g (H - z)".into(),
                        points: analytic,
                        style: Style::Line,
                    },
                ],
                log_log: false,
            },
            Panel {
                title: format!("{}: kinetic energy", case.name()),
                x_label: "t (s)".into(),
                y_label: "kinetic energy (J)".into(),
                series: vec![Series {
                    name: "fluid".into(),
                    points: energy,
                    style: Style::Line,
                }],
                log_log: false,
            },
        ],
        2,
    )?;
    r.figures.push(figure);
    Ok(r)
}
