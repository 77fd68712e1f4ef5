//! Rayleigh–Bénard convection in a square cavity heated from below with adiabatic sides:
//! the onset of convection (`cases/convection_onset.toml`, at Ra below and above the
//! critical 2585 of the box) and the paper's convection with a Pearson viscosity over four
//! decades (`cases/convection_pearson_2d.toml`). Both take `H` and `dT` from the case's
//! `[heat.nusselt]` and the Nusselt numbers from its `heat.csv`.

use super::{Control, Report, Table, ValidationResult, run_to_end, with_replaced};
use crate::plot::{self, Panel, Series, Style};
use lahar_sim::backend::Backend;
use lahar_sim::case::{self, Case};
use lahar_sim::model::Model;
use lahar_sim::particles::Kind;
use lahar_sim::probes::SamplePoint;
use std::path::Path;

/// Onset: at the Ra below critical the largest speed at the end stays under this fraction of
/// the Ra above critical's.
pub const DECAYED_SPEED: f64 = 0.01;
/// Onset: the least Nusselt number of the floor above critical.
pub const CONVECTING_NU: f64 = 1.1;
/// Pearson: the largest imbalance of the heat in at the floor and out at the lid, steady.
pub const HEAT_BALANCE: f64 = 0.02;
/// The last fraction of a run over which its Nusselt numbers are averaged.
const TAIL: f64 = 0.1;

/// What one run of a cavity gave.
struct Cell {
    ra: f64,
    /// Mean over the last tenth of the run: the floor's and the lid's Nusselt numbers
    /// (positive into the fluid).
    nu_floor: f64,
    nu_lid: f64,
    /// `(t, kinetic energy)` from diagnostics.csv.
    kinetic: Vec<(f64, f64)>,
    /// The largest fluid speed at the end, in `kappa / H`.
    speed: f64,
    /// `v` along the horizontal mid-line, in `kappa / H`.
    v_mid: Vec<(f64, f64)>,
    /// How many diagnostics rows each dt limit set.
    limits: Vec<(String, usize)>,
    /// Fluid particles' (x / H, y / H, (T - T_lid) / dT).
    field: Vec<(f64, f64, f64)>,
}

impl Cell {
    /// How many rolls the flow makes across the box: the sign changes of `v` on the
    /// mid-line where it runs at a tenth of its largest or more (one roll rises on one side
    /// and sinks on the other).
    fn rolls(&self) -> usize {
        let peak = self.v_mid.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
        let signs: Vec<bool> = self
            .v_mid
            .iter()
            .filter(|p| p.1.abs() >= 0.1 * peak)
            .map(|p| p.1 > 0.0)
            .collect();
        signs.windows(2).filter(|w| w[0] != w[1]).count()
    }

    /// The kinetic energy at the end over its value at `fraction` of the run.
    fn kinetic_ratio(&self, fraction: f64) -> f64 {
        let end = self.kinetic.last().map_or(0.0, |p| p.0);
        let at = self
            .kinetic
            .iter()
            .find(|p| p.0 >= fraction * end)
            .map_or(f64::NAN, |p| p.1);
        self.kinetic.last().map_or(f64::NAN, |p| p.1) / at
    }

    fn limiting(&self) -> &str {
        self.limits
            .iter()
            .max_by_key(|l| l.1)
            .map_or("none", |l| l.0.as_str())
    }
}

/// The cavity's scales: `H`, `dT`, `kappa` and `g beta` per kelvin of the case's fluid.
struct Scales {
    height: f64,
    dt: f64,
    kappa: f64,
    g: f64,
}

impl Scales {
    fn of(case: &Case, model: &Model<2>) -> Result<Scales, Box<dyn std::error::Error>> {
        let nusselt = case
            .file
            .heat
            .nusselt
            .as_ref()
            .ok_or("the case defines no [heat.nusselt] (its H and dT)")?;
        let fluid = &model.fluids[0];
        if fluid.thermal.is_none() {
            return Err("the cavity's fluid conducts no heat".into());
        }
        let (k, cp) = fluid.heat_properties(fluid.temperature);
        Ok(Scales {
            height: nusselt.length,
            dt: nusselt.temperature_difference,
            kappa: k / (fluid.rho0 * cp),
            g: model
                .physics
                .gravity
                .iter()
                .map(|g| g * g)
                .sum::<f64>()
                .sqrt(),
        })
    }

    /// The lid's temperature: the Boussinesq reference, midway between the plates.
    fn lid(&self, model: &Model<2>) -> Result<f64, Box<dyn std::error::Error>> {
        let reference = model
            .physics
            .boussinesq()
            .ok_or("the cavity has no Boussinesq buoyancy")?;
        Ok(reference - 0.5 * self.dt)
    }

    /// `Ra = g beta dT H^3 / (nu kappa)` at the viscosity `nu`.
    fn rayleigh(&self, beta: f64, nu: f64) -> f64 {
        self.g * beta * self.dt * self.height.powi(3) / (nu * self.kappa)
    }
}

/// The time-mean of column `name` of `table` over the last [`TAIL`] of the run.
fn tail_mean(table: &Table, name: &str) -> Result<f64, String> {
    let (t, y) = (
        table.column("t").ok_or("no t column")?,
        table.column(name).ok_or(format!("no column {name}"))?,
    );
    let end = *t.last().ok_or("no rows")?;
    let tail: Vec<f64> = t
        .iter()
        .zip(y)
        .filter(|p| *p.0 >= (1.0 - TAIL) * end)
        .map(|p| *p.1)
        .collect();
    Ok(tail.iter().sum::<f64>() / tail.len() as f64)
}

/// How many rows of diagnostics.csv each dt limit set (steps shortened to hit an output
/// time are left out).
fn limit_counts(diagnostics: &str) -> Vec<(String, usize)> {
    let mut lines = diagnostics.lines();
    let Some(col) = lines
        .next()
        .and_then(|h| h.split(',').position(|c| c == "limit"))
    else {
        return Vec::new();
    };
    let mut counts: Vec<(String, usize)> = Vec::new();
    for name in lines.filter_map(|l| l.split(',').nth(col)) {
        if name.is_empty() || name == "output" {
            continue;
        }
        match counts.iter_mut().find(|c| c.0 == name) {
            Some(c) => c.1 += 1,
            None => counts.push((name.to_string(), 1)),
        }
    }
    counts
}

/// Runs `case` to its end in `dir` (resumable) and measures the cell.
fn cell(
    case: &Case,
    ra: f64,
    dir: &Path,
    ctl: &Control,
    on_step: &mut impl FnMut(f64, f64),
) -> Result<Cell, Box<dyn std::error::Error>> {
    let run = run_to_end::<2>(case, dir, Some(0.05 * case.file.time.end), ctl, |r| {
        on_step(r.sim.time, r.settings.end_time)
    })?;
    let m = &run.sim.model;
    let s = Scales::of(case, m)?;
    let lid = s.lid(m)?;
    let heat = Table::read(&dir.join("heat.csv"))?;
    let nu_of = |face: &str| -> Result<f64, String> {
        let wall = m
            .heat_walls
            .iter()
            .find(|w| w.name.ends_with(face))
            .ok_or(format!("no thermal wall on face {face}"))?;
        tail_mean(&heat, &format!("{}_Nu", wall.name))
    };
    let diagnostics = Table::read_skipping(&dir.join("diagnostics.csv"), &["limit"])?;
    let kinetic = diagnostics
        .points("t", "kinetic_energy")
        .ok_or("diagnostics.csv has no t or kinetic_energy")?;
    let scale = s.kappa / s.height;
    let f = &m.particles.fields;
    let cc = m.particles.core;
    let (x, v, t, kind) = (
        f.vector::<2>(cc.x),
        f.vector::<2>(cc.v),
        f.scalar(cc.t),
        f.ints(cc.kind),
    );
    let fluid = || (0..f.len()).filter(|&i| kind[i] == Kind::FLUID);
    let speed = fluid().map(|i| v[i][0].hypot(v[i][1])).fold(0.0, f64::max) / scale;
    let points: Vec<SamplePoint<2>> = (0..=100)
        .map(|i| SamplePoint::at([s.height * (0.005 + 0.99 * i as f64 / 100.0), 0.5 * s.height]))
        .collect();
    let v_mid = run
        .sim
        .backend
        .sample(m, &points)
        .iter()
        .zip(&points)
        .map(|(sample, p)| (p.point[0] / s.height, sample.velocity[1] / scale))
        .collect();
    let field = fluid()
        .map(|i| (x[i][0] / s.height, x[i][1] / s.height, (t[i] - lid) / s.dt))
        .collect();
    Ok(Cell {
        ra,
        nu_floor: nu_of("y-")?,
        nu_lid: nu_of("y+")?,
        kinetic,
        speed,
        v_mid,
        limits: limit_counts(&std::fs::read_to_string(dir.join("diagnostics.csv"))?),
        field,
    })
}

/// The isotherms and the mid-line velocity of a cell, and its kinetic energy in time.
fn panels_of(c: &Cell, name: &str) -> Vec<Panel> {
    vec![
        plot::isotherms(
            &format!(
                "{name}: isotherms, Nu {:.3}, {} cell(s)",
                c.nu_floor,
                c.rolls()
            ),
            &c.field,
        ),
        Panel {
            title: format!("{name}: v on y = H / 2 (kappa / H)"),
            x_label: "x / H".into(),
            y_label: "v H / kappa".into(),
            series: vec![Series {
                name: "v(x)".into(),
                points: c.v_mid.clone(),
                style: Style::Line,
            }],
            log_log: false,
        },
    ]
}

/// The onset of convection: the case at `ras` (default 2000 and 5000), each in `dir/ra<Ra>`.
pub fn validate_onset(
    case: &Case,
    ras: &[f64],
    dir: &Path,
    ctl: &Control,
    mut on_step: impl FnMut(f64, f64),
) -> ValidationResult {
    let model = case::build::<2>(case)?.model;
    let s = Scales::of(case, &model)?;
    let fluid = &model.fluids[0];
    let nu = fluid.rheology.viscosity(0.0, fluid.temperature) / fluid.rho0;
    let mut cells = Vec::new();
    for &ra in ras {
        let beta = ra * nu * s.kappa / (s.g * s.dt * s.height.powi(3));
        let c = with_replaced(case, "expansion", beta)?;
        let cell = cell(&c, ra, &dir.join(format!("ra{ra}")), ctl, &mut on_step)?;
        eprintln!(
            "{}: Ra {ra}: Nu floor {:.4} lid {:.4}, largest speed {:.3e} kappa/H, {} roll(s), kinetic energy at the end over half-way {:.3e}",
            case.name(),
            cell.nu_floor,
            cell.nu_lid,
            cell.speed,
            cell.rolls(),
            cell.kinetic_ratio(0.5)
        );
        cells.push(cell);
    }
    let critical = 2585.0;
    let below: Vec<&Cell> = cells.iter().filter(|c| c.ra < critical).collect();
    let above: Vec<&Cell> = cells.iter().filter(|c| c.ra > critical).collect();
    let fastest = above.iter().map(|c| c.speed).fold(0.0, f64::max);
    let mut r = Report::new(&case.name());
    for c in &cells {
        let tag = format!("ra{}", c.ra);
        r.value(&format!("{tag}_Nu_floor"), format!("{:.4}", c.nu_floor));
        r.value(&format!("{tag}_Nu_lid"), format!("{:.4}", c.nu_lid));
        r.value(&format!("{tag}_speed"), format!("{:.3e}", c.speed));
        r.value(&format!("{tag}_rolls"), c.rolls());
        r.value(
            &format!("{tag}_kinetic_end_over_half"),
            format!("{:.3e}", c.kinetic_ratio(0.5)),
        );
    }
    r.passed = !below.is_empty() && !above.is_empty();
    for c in &below {
        let speed_ratio = c.speed / fastest;
        r.value(
            &format!("ra{}_speed_over_convecting", c.ra),
            format!("{speed_ratio:.3e}"),
        );
        r.passed &= c.kinetic_ratio(0.5) < 1.0 && speed_ratio < DECAYED_SPEED;
    }
    for c in &above {
        r.passed &= c.rolls() == 1 && c.nu_floor >= CONVECTING_NU;
    }
    r.notes.push(format!(
        "below Ra 2585 the kinetic energy must fall over the second half of the run and the largest speed at the end stay under {} % of the convecting run's; above it one roll (v on y = H/2 changes sign once) and the floor's Nu (heat.csv, mean over the last tenth) at least {CONVECTING_NU}",
        100.0 * DECAYED_SPEED
    ));
    std::fs::create_dir_all(dir)?;
    let figure = dir.join(format!("{}.png", case.name()));
    let mut panels: Vec<Panel> = cells
        .iter()
        .flat_map(|c| panels_of(c, &format!("Ra {}", c.ra)))
        .collect();
    panels.push(Panel {
        title: "kinetic energy (J/m)".into(),
        x_label: "t (s)".into(),
        y_label: "kinetic energy".into(),
        series: cells
            .iter()
            .map(|c| Series {
                name: format!("Ra {}", c.ra),
                points: c
                    .kinetic
                    .iter()
                    .copied()
                    .filter(|p| p.0 > 0.0 && p.1 > 0.0)
                    .collect(),
                style: Style::Line,
            })
            .collect(),
        log_log: true,
    });
    plot::panels(&figure, &panels, 2)?;
    r.figures.push(figure);
    Ok(r)
}

/// The paper's Pearson convection in 2-D: a steady cell, the heat in at the floor balancing
/// the heat out at the lid, and the viscous limit setting dt; `ra`, if given, the Rayleigh
/// number at the lid's viscosity that the expansion is set for.
pub fn validate_pearson(
    case: &Case,
    ra: Option<f64>,
    dir: &Path,
    ctl: &Control,
    mut on_step: impl FnMut(f64, f64),
) -> ValidationResult {
    let model = case::build::<2>(case)?.model;
    let s = Scales::of(case, &model)?;
    let lid = s.lid(&model)?;
    let fluid = &model.fluids[0];
    let viscosity = |t: f64| fluid.rheology.viscosity(0.0, t) / fluid.rho0;
    let (nu_lid, nu_floor) = (viscosity(lid), viscosity(lid + s.dt));
    // The expansion that gives `ra` at the lid, where one is asked for; else the case's.
    let (case, beta) = match ra {
        Some(ra) => {
            let beta = ra * nu_lid * s.kappa / (s.g * s.dt * s.height.powi(3));
            (with_replaced(case, "expansion", beta)?, beta)
        }
        None => (
            case.clone(),
            fluid.thermal.as_ref().map_or(0.0, |t| t.expansion),
        ),
    };
    let case = &case;
    let ra = s.rayleigh(beta, nu_lid);
    eprintln!(
        "{}: Ra {ra:.4e} at the lid's viscosity {nu_lid:.3e} m^2/s ({:.3e} at the floor's: {:.1} decades)",
        case.name(),
        s.rayleigh(beta, nu_floor),
        (nu_floor / nu_lid).log10()
    );
    let c = cell(case, ra, dir, ctl, &mut on_step)?;
    let imbalance = (c.nu_floor + c.nu_lid).abs() / c.nu_floor.abs();
    let mut r = Report::new(&case.name());
    r.value("Ra_lid", format!("{ra:.4e}"));
    r.value(
        "viscosity_decades",
        format!("{:.2}", (nu_floor / nu_lid).log10()),
    );
    r.value("Nu_floor", format!("{:.4}", c.nu_floor));
    r.value("Nu_lid", format!("{:.4}", c.nu_lid));
    r.value("heat_imbalance", format!("{imbalance:.2e}"));
    r.value("rolls", c.rolls());
    r.value("speed", format!("{:.3e}", c.speed));
    r.value(
        "kinetic_end_over_0.8",
        format!("{:.4}", c.kinetic_ratio(0.8)),
    );
    r.value("limiting", c.limiting());
    r.passed =
        imbalance < HEAT_BALANCE && c.rolls() == 1 && c.nu_floor > 1.0 && c.limiting() == "viscous";
    r.notes.push(format!(
        "Nu of floor and lid: heat.csv, mean over the last tenth; bars: the heat in at the floor and out at the lid within {} %, one roll, Nu above 1 (convecting), dt limited by viscosity over most of the run",
        100.0 * HEAT_BALANCE
    ));
    std::fs::create_dir_all(dir)?;
    let figure = dir.join(format!("{}.png", case.name()));
    plot::panels(&figure, &panels_of(&c, &format!("Ra {ra:.2e}")), 2)?;
    r.figures.push(figure);
    Ok(r)
}
