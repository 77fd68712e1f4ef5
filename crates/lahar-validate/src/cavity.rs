//! The de Vahl Davis differentially heated cavity (`cases/de_vahl_davis.toml`) at several
//! Rayleigh numbers against the benchmark table (`../shared/validation/natural_convection/`):
//! the hot wall's mean Nusselt number and the largest velocities on the mid-lines, `u` on
//! the vertical one and `v` on the horizontal one, in units of `kappa / L`.

use super::{Control, Report, ValidationResult, run_to_end, with_replaced, with_value};
use crate::plot::{self, Panel, Series, Style};
use lahar_sim::backend::Backend;
use lahar_sim::case::{self, Case};
use lahar_sim::model::ExpansionForm;
use lahar_sim::particles::Kind;
use lahar_sim::probes::SamplePoint;
use std::path::Path;

/// The benchmark's file in its directory.
pub const REFERENCE_FILE: &str = "de_vahl_davis_1983.csv";
/// Largest relative error of the mean Nusselt number, up to Ra 1e5.
pub const NU_BAR: f64 = 0.02;
/// Largest relative error of `u_max` and `v_max`.
pub const VELOCITY_BAR: f64 = 0.05;

/// One row of the benchmark.
#[derive(Clone, Copy, Debug)]
pub struct Benchmark {
    pub ra: f64,
    pub u_max: f64,
    pub y_umax: f64,
    pub v_max: f64,
    pub x_vmax: f64,
    pub nu_0: f64,
}

/// The benchmark's rows.
pub fn read_reference(dir: &Path) -> Result<Vec<Benchmark>, Box<dyn std::error::Error>> {
    let path = dir.join(REFERENCE_FILE);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("{}: {e} (give its folder with --reference)", path.display()))?;
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().ok_or("empty benchmark")?.split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| format!("{}: no column {name}", path.display()))
    };
    let (ra, u, yu, v, xv, nu) = (
        col("Ra")?,
        col("u_max")?,
        col("y_umax")?,
        col("v_max")?,
        col("x_vmax")?,
        col("Nu_0")?,
    );
    lines
        .map(|l| {
            let cells: Vec<f64> = l
                .split(',')
                .map(|c| c.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|e| format!("{}: `{l}`: {e}", path.display()))?;
            Ok(Benchmark {
                ra: cells[ra],
                u_max: cells[u],
                y_umax: cells[yu],
                v_max: cells[v],
                x_vmax: cells[xv],
                nu_0: cells[nu],
            })
        })
        .collect()
}

/// What one Rayleigh number gave.
struct Cavity {
    reference: Benchmark,
    nu_hot: f64,
    nu_cold: f64,
    /// `Nu` of the hot wall over the last tenth of the run: its largest relative change.
    steadiness: f64,
    u: Vec<(f64, f64)>,
    v: Vec<(f64, f64)>,
    u_max: (f64, f64),
    v_max: (f64, f64),
    /// Fluid particles' (x, y, T).
    field: Vec<(f64, f64, f64)>,
}

/// The largest value of a profile and where it lies.
fn peak(profile: &[(f64, f64)]) -> (f64, f64) {
    profile
        .iter()
        .map(|&(at, value)| (value, at))
        .fold(
            (f64::NEG_INFINITY, 0.0),
            |a, b| if b.0 > a.0 { b } else { a },
        )
}

fn cavity(
    case: &Case,
    reference: Benchmark,
    dir: &Path,
    ctl: &Control,
    on_step: &mut impl FnMut(f64, f64),
) -> Result<Cavity, Box<dyn std::error::Error>> {
    let model = case::build::<2>(case)?.model;
    let fluid = &model.fluids[0];
    if fluid.thermal.is_none() {
        return Err("the cavity's fluid conducts no heat".into());
    }
    let (k, cp) = fluid.heat_properties(fluid.temperature);
    let kappa = k / (fluid.rho0 * cp);
    let nu = fluid.rheology.viscosity(0.0, fluid.temperature) / fluid.rho0;
    let g = model
        .physics
        .gravity
        .iter()
        .map(|g| g * g)
        .sum::<f64>()
        .sqrt();
    // The unit cavity between plates at 1 and 0: Ra = g beta / (nu kappa). The Boussinesq
    // form sets beta for it; the rest-density form keeps alpha dT (the departure from
    // Boussinesq) and sets g.
    let rest_density = model
        .physics
        .expansion
        .is_some_and(|e| e.form == ExpansionForm::RestDensity);
    let mut c = if rest_density {
        let alpha = fluid.thermal.as_ref().map_or(0.0, |t| t.expansion);
        let g = reference.ra * nu * kappa / alpha;
        let c = with_value(case, "forces.gravity", &format!("[0.0, {:e}]", -g))?;
        // The particles shift at the buoyant speed `sqrt(g alpha (dT / 2) L)`, the rate that
        // the Boussinesq form's `c0 / 10` gives them (c0 follows the hydrostatic head here).
        match c.file.shifting.as_ref().and_then(|s| s.velocity) {
            Some(_) => {
                let u = (0.5 * g * alpha).sqrt();
                with_value(&c, "shifting.velocity", &format!("{u:e}"))?
            }
            None => c,
        }
    } else {
        with_replaced(case, "expansion", reference.ra * nu * kappa / g)?
    };
    let scale = kappa;
    // The sound speed from the benchmark's largest speed, with a third more.
    c = with_value(
        &c,
        "sound_speed.velocity",
        &format!("{:e}", 1.35 * reference.v_max * scale),
    )?;
    let run = run_to_end::<2>(&c, dir, Some(0.05 * c.file.time.end), ctl, |r| {
        on_step(r.sim.time, r.settings.end_time)
    })?;
    let m = &run.sim.model;
    let heat = std::fs::read_to_string(dir.join("heat.csv"))?;
    let hot = m
        .heat_walls
        .iter()
        .position(|w| w.name.ends_with("x-"))
        .ok_or("no hot wall")?;
    let rows: Vec<(f64, f64)> = heat
        .lines()
        .skip(1)
        .filter_map(|l| {
            let cells: Vec<f64> = l.split(',').filter_map(|c| c.parse().ok()).collect();
            Some((*cells.first()?, *cells.get(1 + hot)?))
        })
        .collect();
    let end = run.settings.end_time;
    let last: Vec<f64> = rows
        .iter()
        .filter(|r| r.0 >= 0.9 * end)
        .map(|r| r.1)
        .collect();
    let final_q = *last.last().ok_or("no heat rows")?;
    let steadiness = last
        .iter()
        .map(|q| (q / final_q - 1.0).abs())
        .fold(0.0, f64::max);
    let flows = run.sim.backend.wall_heat(m);
    let nu_of = |wall: usize| -> Result<f64, String> {
        let reference = m.heat_walls[wall]
            .reference
            .ok_or("the cavity's case defines no [heat.nusselt] reference")?;
        Ok(flows[wall].abs() / reference)
    };
    let cold = 1 - hot;
    // Velocity component `component` along the mid-line that runs along axis `along`.
    let mid_line = |along: usize, component: usize| -> Vec<(f64, f64)> {
        let points: Vec<SamplePoint<2>> = (0..=100)
            .map(|i| {
                let mut p = [0.5, 0.5];
                p[along] = 0.005 + 0.99 * i as f64 / 100.0;
                SamplePoint::at(p)
            })
            .collect();
        run.sim
            .backend
            .sample(m, &points)
            .iter()
            .zip(&points)
            .map(|(s, p)| (p.point[along], s.velocity[component] / scale))
            .collect()
    };
    let (u, v) = (mid_line(1, 0), mid_line(0, 1));
    let f = &m.particles.fields;
    let cc = m.particles.core;
    let (x, t, kind) = (f.vector::<2>(cc.x), f.scalar(cc.t), f.ints(cc.kind));
    let field = (0..f.len())
        .filter(|&i| kind[i] == Kind::FLUID)
        .map(|i| (x[i][0], x[i][1], t[i]))
        .collect();
    Ok(Cavity {
        reference,
        nu_hot: nu_of(hot)?,
        nu_cold: nu_of(cold)?,
        steadiness,
        u_max: peak(&u),
        v_max: peak(&v),
        u,
        v,
        field,
    })
}

/// Runs the cavity at each of `ras` (benchmark rows) in `dir/ra<Ra>`, each resumable.
pub fn validate(
    case: &Case,
    reference_dir: &Path,
    ras: &[f64],
    dir: &Path,
    ctl: &Control,
    mut on_step: impl FnMut(f64, f64),
) -> ValidationResult {
    let table = read_reference(reference_dir)?;
    let mut runs = Vec::new();
    for &ra in ras {
        let reference = *table
            .iter()
            .find(|b| (b.ra / ra - 1.0).abs() < 1e-9)
            .ok_or_else(|| format!("the benchmark has no Ra {ra:e}"))?;
        let c = cavity(
            case,
            reference,
            &dir.join(format!("ra{ra:e}")),
            ctl,
            &mut on_step,
        )?;
        eprintln!(
            "{}: Ra {ra:e}: Nu hot {:.4} cold {:.4} (table {}), u_max {:.3} at y {:.3} (table {} at {}), v_max {:.3} at x {:.3} (table {} at {}), steady to {:.1e}",
            case.name(),
            c.nu_hot,
            c.nu_cold,
            reference.nu_0,
            c.u_max.0,
            c.u_max.1,
            reference.u_max,
            reference.y_umax,
            c.v_max.0,
            c.v_max.1,
            reference.v_max,
            reference.x_vmax,
            c.steadiness
        );
        runs.push(c);
    }
    let mut r = Report::new(&case.name());
    let rel = |a: f64, b: f64| a / b - 1.0;
    r.passed = true;
    for c in &runs {
        let b = c.reference;
        let tag = format!("ra{:e}", b.ra);
        r.value(&format!("{tag}_Nu_hot"), format!("{:.4}", c.nu_hot));
        r.value(&format!("{tag}_Nu_cold"), format!("{:.4}", c.nu_cold));
        r.value(
            &format!("{tag}_Nu_error"),
            format!("{:+.4}", rel(c.nu_hot, b.nu_0)),
        );
        r.value(&format!("{tag}_u_max"), format!("{:.3}", c.u_max.0));
        r.value(
            &format!("{tag}_u_max_error"),
            format!("{:+.4}", rel(c.u_max.0, b.u_max)),
        );
        r.value(&format!("{tag}_v_max"), format!("{:.3}", c.v_max.0));
        r.value(
            &format!("{tag}_v_max_error"),
            format!("{:+.4}", rel(c.v_max.0, b.v_max)),
        );
        r.value(
            &format!("{tag}_steadiness"),
            format!("{:.1e}", c.steadiness),
        );
        if b.ra <= 1e5 {
            r.passed &= rel(c.nu_hot, b.nu_0).abs() < NU_BAR
                && rel(c.u_max.0, b.u_max).abs() < VELOCITY_BAR
                && rel(c.v_max.0, b.v_max).abs() < VELOCITY_BAR;
        }
    }
    r.notes.push(format!(
        "Nu = Q / (k dT) of the hot wall (heat.csv) against the table's Nu_0; u_max on x = 0.5 and v_max on y = 0.5 from the Shepard-interpolated velocity (probes' sampling) in units of kappa / L; steadiness: the largest change of the hot wall's heat over the last tenth of the run; bars up to Ra 1e5: Nu within {} %, u_max and v_max within {} %",
        100.0 * NU_BAR,
        100.0 * VELOCITY_BAR
    ));
    std::fs::create_dir_all(dir)?;
    let figure = dir.join(format!("{}.png", case.name()));
    let mut panels = Vec::new();
    for c in &runs {
        let b = c.reference;
        panels.push(plot::isotherms(
            &format!(
                "Ra {:e}: isotherms, Nu {:.3} (table {})",
                b.ra, c.nu_hot, b.nu_0
            ),
            &c.field,
        ));
        panels.push(Panel {
            title: format!("Ra {:e}: mid-line velocities (kappa / L)", b.ra),
            x_label: "position along the mid-line / L".into(),
            y_label: "u on x = 0.5, v on y = 0.5".into(),
            series: vec![
                Series {
                    name: "u(y), x = 0.5".into(),
                    points: c.u.clone(),
                    style: Style::Line,
                },
                Series {
                    name: "v(x), y = 0.5".into(),
                    points: c.v.clone(),
                    style: Style::Line,
                },
                Series {
                    name: "table u_max, v_max".into(),
                    points: vec![(b.y_umax, b.u_max), (b.x_vmax, b.v_max)],
                    style: Style::Points,
                },
            ],
            log_log: false,
        });
    }
    plot::panels(&figure, &panels, 2)?;
    r.figures.push(figure);
    Ok(r)
}
