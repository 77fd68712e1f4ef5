//! Two layers at rest in a closed box (`two_layers`): water under air (1:1000) as shipped,
//! and under a liquid of half its density (2:1). Each must stay at rest: over the last
//! second, the time-mean pressure of each layer dp thick of each fluid against the exact
//! two-layer hydrostatics, relative to `rho_heavy g H_heavy`; at every sampled instant, no
//! particle more than dp on the other fluid's side of the interface and the interface (per
//! column dp wide, midway between the heavy fluid's highest particle and the light fluid's
//! lowest) flat to within dp; and the time-mean velocity field. A run checkpoints every
//! quarter of the window and keeps what it measured beside the checkpoint
//! ([`run_measuring`]), so that it resumes.

use super::{Control, Report, ValidationResult, ValidationRun, as_pairs, run_measuring};
use crate::plot::{self, Panel, Series, Style};
use lahar_sim::case::Case;
use lahar_sim::case::schema::FieldSpec;
use lahar_sim::particles::Kind;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// The bar on the layer-mean pressure, over `rho_heavy g H_heavy`.
pub const TOLERANCE: f64 = 0.02;
/// The length of the window averaged over (s).
pub const WINDOW: f64 = 1.0;
/// Steps between the samples of crossings and interface shape outside the window.
const SAMPLE_EVERY: u64 = 50;

/// The light fluid of the 2:1 run, in place of the air.
const LIQUID: (&str, &str) = (
    "name = \"air\"\nrho0 = 1.0\ngamma = 1.4\nkinematic_viscosity = 1.5e-5",
    "name = \"air\"\nrho0 = 500.0\nkinematic_viscosity = 1.0e-6",
);

/// The exact pressure at height `z` under a light layer over a heavy one: the interface at
/// `interface`, the lid at `lid`.
fn hydrostatic(z: f64, rho: [f64; 2], g: f64, interface: f64, lid: f64) -> f64 {
    if z < interface {
        rho[1] * g * (lid - interface) + rho[0] * g * (interface - z)
    } else {
        rho[1] * g * (lid - z)
    }
}

/// The uniform pressure beyond the hydrostatic that the case starts every fluid at (its
/// fluids' `pressure`, one number for all; 0 where none gives one): a background the closed box
/// holds, against which the layers are measured.
fn background(case: &Case) -> Result<f64, String> {
    let given: Vec<Option<&FieldSpec>> = case
        .file
        .fluids
        .iter()
        .map(|f| f.pressure.as_ref())
        .collect();
    match given.as_slice() {
        [None, None] => Ok(0.0),
        [Some(FieldSpec::Number(a)), Some(FieldSpec::Number(b))] if a == b => Ok(*a),
        _ => Err(format!(
            "{}: fluid[].pressure: the layers are measured against hydrostatic plus one background: give both fluids the same number, or neither",
            case.path.display()
        )),
    }
}

/// Sums over the window, each value weighted by the step's dt.
#[derive(Default, Serialize, Deserialize)]
struct Window {
    /// By fluid and layer dp thick: the sums of `p dt`, `z dt` and `dt`.
    #[serde(with = "as_pairs")]
    layers: BTreeMap<(u32, i64), (f64, f64, f64)>,
    /// By fluid and 2 dp bin: the sums of `v dt` and `dt`.
    #[serde(with = "as_pairs")]
    flow: BTreeMap<(u32, [i64; 2]), ([f64; 2], f64)>,
    span: f64,
}

/// What a run measures: the window's sums; over the whole run, the most particles across the
/// interface at once and the largest spread, the spread at each sample (t, dp), and the sum
/// of the steps' dt with their count.
#[derive(Default, Serialize, Deserialize)]
struct Measured {
    window: Window,
    crossed: usize,
    spread: f64,
    shape: Vec<(f64, f64)>,
    steps: (f64, u64),
}

impl Window {
    fn add(&mut self, run: &ValidationRun<2>, dt: f64) {
        let m = &run.sim.model;
        let c = m.particles.core;
        let f = &m.particles.fields;
        let (x, v, p, kind, fluid) = (
            f.vector::<2>(c.x),
            f.vector::<2>(c.v),
            f.scalar(c.p),
            f.ints(c.kind),
            f.ints(c.fluid),
        );
        for i in (0..f.len()).filter(|&i| kind[i] == Kind::FLUID) {
            let layer = (fluid[i], (x[i][1] / m.dp).floor() as i64);
            let l = self.layers.entry(layer).or_default();
            l.0 += p[i] * dt;
            l.1 += x[i][1] * dt;
            l.2 += dt;
            let bin = x[i].map(|u| (u / (2.0 * m.dp)).floor() as i64);
            let e = self.flow.entry((fluid[i], bin)).or_default();
            e.0[0] += v[i][0] * dt;
            e.0[1] += v[i][1] * dt;
            e.1 += dt;
        }
        self.span += dt;
    }

    /// Each fluid's layer means `(<p>, <z>)`.
    fn layer_means(&self, fluid: u32) -> Vec<(f64, f64)> {
        self.layers
            .iter()
            .filter(|((f, _), _)| *f == fluid)
            .map(|(_, (pt, zt, t))| (pt / t, zt / t))
            .collect()
    }

    /// The largest speed of fluid `fluid`'s time-mean velocity field over bins it occupied
    /// at least one particle's worth of the window.
    fn largest_mean_speed(&self, fluid: u32) -> f64 {
        self.flow
            .iter()
            .filter(|((f, _), (_, t))| *f == fluid && *t >= self.span)
            .map(|(_, (vt, t))| (vt[0] / t).hypot(vt[1] / t))
            .fold(0.0, f64::max)
    }
}

/// The interface at one instant: particles more than dp on the other fluid's side of the
/// initial interface, and the spread (max - min) of the interface height over columns.
fn interface(run: &ValidationRun<2>, height: f64) -> (usize, f64) {
    let m = &run.sim.model;
    let c = m.particles.core;
    let f = &m.particles.fields;
    let (x, kind, fluid) = (f.vector::<2>(c.x), f.ints(c.kind), f.ints(c.fluid));
    let mut crossed = 0;
    let mut columns: BTreeMap<i64, (f64, f64)> = BTreeMap::new();
    for i in (0..f.len()).filter(|&i| kind[i] == Kind::FLUID) {
        let z = x[i][1];
        let heavy = fluid[i] == 0;
        if (heavy && z > height + m.dp) || (!heavy && z < height - m.dp) {
            crossed += 1;
        }
        let col = columns
            .entry((x[i][0] / m.dp).floor() as i64)
            .or_insert((f64::MIN, f64::MAX));
        if heavy {
            col.0 = col.0.max(z);
        } else {
            col.1 = col.1.min(z);
        }
    }
    let heights: Vec<f64> = columns
        .values()
        .filter(|(top, bottom)| *top > f64::MIN && *bottom < f64::MAX)
        .map(|(top, bottom)| 0.5 * (top + bottom))
        .collect();
    let spread = heights.iter().copied().fold(f64::MIN, f64::max)
        - heights.iter().copied().fold(f64::MAX, f64::min);
    (crossed, spread.max(0.0))
}

/// What one run of the two layers gave.
struct Layers {
    label: String,
    p_err: f64,
    crossed: usize,
    spread: f64,
    mean_flow: [f64; 2],
    means: [Vec<(f64, f64)>; 2],
    exact: Vec<(f64, f64)>,
    shape: Vec<(f64, f64)>,
    dt: f64,
}

fn layers(
    case: &Case,
    label: &str,
    dir: &Path,
    ctl: &Control,
    on_step: &mut impl FnMut(f64, f64),
) -> Result<Layers, Box<dyn std::error::Error>> {
    let initial = lahar_sim::case::build::<2>(case)?;
    let background = background(case)?;
    let m0 = &initial.model;
    if m0.fluids.len() != 2 {
        return Err(format!("{}: two fluids expected", case.path.display()).into());
    }
    let c = m0.particles.core;
    let f0 = &m0.particles.fields;
    let (x0, kind0, fluid0) = (f0.vector::<2>(c.x), f0.ints(c.kind), f0.ints(c.fluid));
    let top_of = |fl: u32| {
        (0..x0.len())
            .filter(|&i| kind0[i] == Kind::FLUID && fluid0[i] == fl)
            .map(|i| x0[i][1])
            .fold(f64::MIN, f64::max)
            + 0.5 * m0.dp
    };
    let (height, lid) = (top_of(0), top_of(1));
    let end = initial.run.end_time;
    if end < WINDOW {
        return Err(format!(
            "{}: time.end must be at least {WINDOW} s",
            case.path.display()
        )
        .into());
    }
    let late = end - WINDOW;
    let every = Some(0.25 * WINDOW);
    let (run, measured) =
        run_measuring::<2, Measured>(case, dir, every, ctl, Measured::default(), |r, m| {
            let t = r.sim.time;
            on_step(t, end);
            let dt = r.sim.last.as_ref().map_or(0.0, |i| i.dt);
            m.steps = (m.steps.0 + dt, m.steps.1 + 1);
            if t > late || r.sim.step % SAMPLE_EVERY == 0 {
                r.sim.backend.sync_host(&mut r.sim.model);
                if t > late {
                    m.window.add(r, dt);
                }
                let (n, s) = interface(r, height);
                m.crossed = m.crossed.max(n);
                m.spread = m.spread.max(s);
                if r.sim.step % SAMPLE_EVERY == 0 {
                    m.shape.push((t, s / r.sim.model.dp));
                }
            }
        })?;
    let Measured {
        window,
        crossed,
        spread,
        shape,
        steps,
    } = measured;
    let m = &run.sim.model;
    let g = m.physics.gravity[1].abs();
    let rho = [m.fluids[0].rho0, m.fluids[1].rho0];
    let scale = rho[0] * g * height;
    let means = [window.layer_means(0), window.layer_means(1)];
    let p_err = means
        .iter()
        .flatten()
        .map(|(p, z)| (p - background - hydrostatic(*z, rho, g, height, lid)).abs())
        .fold(0.0, f64::max)
        / scale;
    let wave_speed = (g * height).sqrt();
    let exact = [0.0, height, lid]
        .iter()
        .map(|&z| (background + hydrostatic(z, rho, g, height, lid), z))
        .collect();
    Ok(Layers {
        label: label.to_string(),
        p_err,
        crossed,
        spread: spread / m.dp,
        mean_flow: [0, 1].map(|fl| window.largest_mean_speed(fl) / wave_speed),
        means,
        exact,
        shape,
        dt: steps.0 / steps.1.max(1) as f64,
    })
}

pub fn validate(
    case: &Case,
    dir: &Path,
    ctl: &Control,
    mut on_step: impl FnMut(f64, f64),
) -> ValidationResult {
    if !case.source.contains(LIQUID.0) {
        return Err(format!(
            "{}: the air's block is not the shipped one, which the 2:1 run replaces",
            case.path.display()
        )
        .into());
    }
    let liquid = Case::parse(&case.path, case.source.replace(LIQUID.0, LIQUID.1))?;
    let runs = [
        layers(case, "1:1000", &dir.join("air"), ctl, &mut on_step)?,
        layers(&liquid, "2:1", &dir.join("liquid"), ctl, &mut on_step)?,
    ];
    let mut r = Report::new(&case.name());
    for run in &runs {
        let tag = if run.label == "1:1000" {
            "air"
        } else {
            "liquid"
        };
        r.value(&format!("{tag}_p_err_max"), format!("{:.4}", run.p_err));
        r.value(&format!("{tag}_crossed"), run.crossed);
        r.value(
            &format!("{tag}_interface_spread_dp"),
            format!("{:.3}", run.spread),
        );
        r.value(
            &format!("{tag}_mean_flow_heavy"),
            format!("{:.5}", run.mean_flow[0]),
        );
        r.value(
            &format!("{tag}_mean_flow_light"),
            format!("{:.5}", run.mean_flow[1]),
        );
        r.value(&format!("{tag}_mean_dt"), format!("{:.3e}", run.dt));
        r.passed &= run.p_err < TOLERANCE && run.crossed == 0 && run.spread < 1.0;
    }
    r.notes.push(format!(
        "p_err_max: the largest |<p> - p_exact(<z>)| / (rho_heavy g H_heavy), p_exact hydrostatic plus the fluids' uniform initial pressure, of the time-mean pressure of layers dp thick of each fluid over the last {WINDOW} s, bar {TOLERANCE}; crossed: the most particles at once more than dp beyond the initial interface into the other fluid, bar 0; interface_spread_dp: the largest spread over the run of the interface height (per column dp wide, midway between the heavy fluid's highest particle and the light fluid's lowest), in dp, bar 1 (sampled every {SAMPLE_EVERY} steps and every step of the window)"
    ));
    r.notes.push(
        "mean_flow: the largest speed of each fluid's time-mean velocity field over the window in 2 dp bins, over sqrt(g H_heavy); no bar (reported)".into(),
    );
    let figure = dir.join(format!("{}.png", case.name()));
    let mut panels = Vec::new();
    for run in &runs {
        panels.push(Panel {
            title: format!("{}: time-mean pressure of each layer", run.label),
            x_label: "pressure (Pa)".into(),
            y_label: "height (m)".into(),
            series: vec![
                Series {
                    name: "heavy fluid".into(),
                    points: run.means[0].clone(),
                    style: Style::Points,
                },
                Series {
                    name: "light fluid".into(),
                    points: run.means[1].clone(),
                    style: Style::Points,
                },
                Series {
                    name: "exact".into(),
                    points: run.exact.clone(),
                    style: Style::Line,
                },
            ],
            log_log: false,
        });
    }
    panels.push(Panel {
        title: "spread of the interface height".into(),
        x_label: "t (s)".into(),
        y_label: "spread (dp)".into(),
        series: runs
            .iter()
            .map(|run| Series {
                name: run.label.clone(),
                points: run.shape.clone(),
                style: Style::Line,
            })
            .collect(),
        log_log: false,
    });
    plot::panels(&figure, &panels, 3)?;
    r.figures.push(figure);
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::background;
    use lahar_sim::case::Case;
    use std::path::Path;

    fn with_pressures(water: &str, air: &str) -> Case {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases/two_layers.toml");
        // The shipped case's own background taken out, each fluid's given in its place.
        let source: String = std::fs::read_to_string(&path)
            .unwrap()
            .lines()
            .filter(|l| !l.starts_with("pressure = "))
            .map(|l| format!("{l}\n"))
            .collect();
        let edit = |src: String, fluid: &str, line: &str| {
            let viscosity = if fluid == "water" { "1.0e-6" } else { "1.5e-5" };
            let key = format!("kinematic_viscosity = {viscosity}\n");
            src.replacen(&key, &format!("{key}{line}"), 1)
        };
        let source = edit(edit(source, "water", water), "air", air);
        Case::parse(&path, source).unwrap()
    }

    #[test]
    fn the_layers_are_measured_over_one_background_or_none() {
        assert_eq!(background(&with_pressures("", "")), Ok(0.0));
        let both = "pressure = 100.0\n";
        assert_eq!(background(&with_pressures(both, both)), Ok(100.0));
        assert!(background(&with_pressures(both, "")).is_err());
        assert!(background(&with_pressures(both, "pressure = 50.0\n")).is_err());
        assert!(background(&with_pressures(both, "pressure = \"10 * y\"\n")).is_err());
    }
}
