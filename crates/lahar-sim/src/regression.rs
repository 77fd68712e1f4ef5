//! Regression series: every shipped case stepped 200 times on the CPU, with its output
//! written as a user's run writes it (VTU, probes, gauges, diagnostics, checkpoint) and one
//! neighbour rebuild forced half-way, and a row of diagnostics and probe values recorded
//! every 50 steps (with the thermal energy, the fluid's temperature range and the heat through
//! each thermal wall where the case conducts heat, and each fluid's volume and centroid where
//! there are several). The series are stored beside the tests; a stored series that the code no
//! longer reproduces to [`TOLERANCE`] is a drift.
//!
//! A case of more than [`PARTICLES`] particles is stepped at twice its dp, again until it
//! fits: the same pieces, passes and output at an eighth of the cost of a 3-D case, so that
//! the default test suite keeps within its time (the 3-D rising bubble, 147 000 particles as
//! shipped, took a fifth of it).
//!
//! CPU runs are deterministic at any thread count, so the tolerance is tight: it lets a
//! column through only what a change of summation order in the last bits would move.

use crate::backend::{Backend, Cpu};
use crate::case::{self, Case};
use crate::neighbours::NeighbourList;
use crate::particles::Kind;
use crate::probes::readings;
use crate::run::Run;
use std::fmt::Write as _;
use std::path::Path;
use std::sync::atomic::AtomicBool;

pub const STEPS: u64 = 200;
pub const EVERY: u64 = 50;
/// Relative to the largest magnitude of the column over the series.
pub const TOLERANCE: f64 = 1e-9;
/// The most particles a case is stepped with.
pub const PARTICLES: usize = 20_000;

/// Named columns, one row per recorded step.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

/// One column that moved beyond the tolerance.
#[derive(Clone, Debug, PartialEq)]
pub struct Drift {
    pub column: String,
    pub step: f64,
    pub stored: f64,
    pub now: f64,
}

impl Series {
    /// The shortest text that reads back to the same values.
    pub fn to_csv(&self) -> String {
        let mut out = self.columns.join(",");
        out.push('\n');
        for row in &self.rows {
            let cells: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
            let _ = writeln!(out, "{}", cells.join(","));
        }
        out
    }

    pub fn from_csv(text: &str) -> Result<Series, String> {
        let mut lines = text.lines();
        let columns: Vec<String> = lines
            .next()
            .ok_or("empty series")?
            .split(',')
            .map(str::to_string)
            .collect();
        let rows = lines
            .map(|l| {
                l.split(',')
                    .map(|v| v.parse::<f64>().map_err(|e| format!("`{v}`: {e}")))
                    .collect::<Result<Vec<f64>, String>>()
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Series { columns, rows })
    }

    /// The columns of `now` that differ from `self` (the stored series) beyond the tolerance;
    /// a missing or extra column or row is a drift of its own.
    pub fn drifts(&self, now: &Series) -> Vec<Drift> {
        let mut out = Vec::new();
        let shape = |what: &str, stored: usize, now: usize| Drift {
            column: what.to_string(),
            step: f64::NAN,
            stored: stored as f64,
            now: now as f64,
        };
        if self.columns != now.columns {
            out.push(shape("(columns)", self.columns.len(), now.columns.len()));
            return out;
        }
        if self.rows.len() != now.rows.len() {
            out.push(shape("(rows)", self.rows.len(), now.rows.len()));
            return out;
        }
        for (j, name) in self.columns.iter().enumerate() {
            let scale = self.rows.iter().map(|r| r[j].abs()).fold(0.0, f64::max);
            for (a, b) in self.rows.iter().zip(&now.rows) {
                // A NaN on either side is a drift unless both are the same NaN.
                let same = a[j].to_bits() == b[j].to_bits();
                let close = (a[j] - b[j]).abs() <= TOLERANCE * scale;
                if !same && !close {
                    out.push(Drift {
                        column: name.clone(),
                        step: a[0],
                        stored: a[j],
                        now: b[j],
                    });
                }
            }
        }
        out
    }
}

/// The series of `case`, its output written into `dir`.
pub fn series(case: &Case, dir: &Path) -> Result<Series, String> {
    match case.dimension() {
        2 => series_dim::<2>(case, dir),
        _ => series_dim::<3>(case, dir),
    }
}

fn series_dim<const D: usize>(case: &Case, dir: &Path) -> Result<Series, String> {
    let mut case = case.clone();
    let mut setup = case::build::<D>(&case).map_err(|e| e.to_string())?;
    while setup.model.particles.len() > PARTICLES {
        case.file.particles.dp *= 2.0;
        setup = case::build::<D>(&case).map_err(|e| e.to_string())?;
    }
    let mut run =
        Run::create(&case, setup, Cpu::default(), dir, None).map_err(|e| e.to_string())?;
    let mut columns: Vec<String> = [
        "step",
        "t",
        "dt",
        "kinetic_energy",
        "volume",
        "fluid_particles",
        "momentum_x",
        "momentum_y",
        "momentum_z",
        "mean_pressure",
        "max_density",
        "sorts",
    ]
    .map(String::from)
    .to_vec();
    for p in &run.probes {
        columns.push(format!("{}_p", p.name));
        columns.extend((0..D).map(|k| format!("{}_v{}", p.name, ["x", "y", "z"][k])));
        // The face-averaged pressure of the step itself, before any time window.
        if p.averaged() {
            columns.push(format!("{}_p_face", p.name));
        }
    }
    columns.extend(run.gauges.iter().map(|g| g.name.clone()));
    if run.sim.model.particles.heat.is_some() {
        columns.extend(["thermal_energy", "min_temperature", "max_temperature"].map(String::from));
        columns.extend(
            run.sim
                .model
                .heat_walls
                .iter()
                .map(|w| format!("{}_W", w.name)),
        );
    }
    if run.sim.model.fluids.len() > 1 {
        for fl in &run.sim.model.fluids {
            columns.push(format!("volume_{}", fl.name));
            columns.extend((0..D).map(|k| format!("{}_{}", ["x", "y", "z"][k], fl.name)));
        }
    }
    let mut rows = vec![row(&run)];
    let never = AtomicBool::new(false);
    for k in 1..=STEPS / EVERY {
        if (k - 1) * EVERY == STEPS / 2 {
            // Half-way: the next step sorts and rebuilds its lists whether or not a particle
            // has used up the skin.
            run.sim.backend.neighbours = NeighbourList::default();
        }
        run.stop_at_step = Some(k * EVERY);
        run.advance(f64::INFINITY, &never, |_, _| {})
            .map_err(|e| e.to_string())?;
        if run.sim.step != k * EVERY {
            return Err(format!(
                "the case ended at step {} before step {}",
                run.sim.step,
                k * EVERY
            ));
        }
        rows.push(row(&run));
    }
    Ok(Series { columns, rows })
}

fn row<const D: usize>(run: &Run<D, Cpu<D>>) -> Vec<f64> {
    let sim = &run.sim;
    let m = &sim.model;
    let s = sim.backend.summary(m);
    let c = m.particles.core;
    let f = &m.particles.fields;
    let (p, rho, kind) = (f.scalar(c.p), f.scalar(c.rho), f.ints(c.kind));
    let fluid = (0..f.len()).filter(|&i| kind[i] == Kind::FLUID);
    let mean_p = fluid.clone().map(|i| p[i]).sum::<f64>() / s.fluid_particles.max(1) as f64;
    let max_rho = fluid.map(|i| rho[i]).fold(0.0, f64::max);
    let mut out = vec![
        sim.step as f64,
        sim.time,
        sim.last.as_ref().map_or(0.0, |l| l.dt),
        s.kinetic_energy,
        s.volume,
        s.fluid_particles as f64,
        s.momentum[0],
        s.momentum[1],
        s.momentum[2],
        mean_p,
        max_rho,
        sim.backend.sorts as f64,
    ];
    out.extend(readings(&sim.backend, m, &run.probes, &run.gauges));
    if m.particles.heat.is_some() {
        let t = f.scalar(c.t);
        let fluid = (0..f.len()).filter(|&i| kind[i] == Kind::FLUID);
        out.push(s.thermal_energy);
        out.push(fluid.clone().map(|i| t[i]).fold(f64::INFINITY, f64::min));
        out.push(fluid.map(|i| t[i]).fold(f64::NEG_INFINITY, f64::max));
        out.extend(sim.backend.wall_heat(m));
    }
    for share in &s.fluids {
        out.push(share.volume);
        out.extend(&share.centroid[..D]);
    }
    out
}
