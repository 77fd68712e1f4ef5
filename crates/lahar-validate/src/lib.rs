//! Validations: shipped cases run against analytic solutions or experiments, each giving
//! numbers (a [`Report`]) and PNG figures.

pub mod cavity;
pub mod conduction;
pub mod convection;
pub mod hydrostatic;
pub mod laplace_drop;
pub mod lava_lamp;
pub mod oscillating_drop;
pub mod plot;
pub mod poiseuille;
pub mod rayleigh_taylor;
mod record;
pub mod rising_bubble;
pub mod spheric;
mod table;
pub mod two_layers;

pub use record::{as_pairs, run_measuring};
pub use table::Table;

use lahar_sim::backend::{self, Backend, Backends, CpuBackends};
use lahar_sim::case::{self, Case};
use lahar_sim::model::Model;
use lahar_sim::particles::Kind;
use lahar_sim::run::{Ended, Run, RunError};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

/// Figures of one validation: named numbers in order, whether the stated bar was met, and
/// the figures written.
#[derive(Clone, Debug, Default)]
pub struct Report {
    pub case: String,
    pub values: Vec<(String, String)>,
    pub passed: bool,
    pub figures: Vec<PathBuf>,
    pub notes: Vec<String>,
}

impl Report {
    pub fn new(case: &str) -> Self {
        Report {
            case: case.to_string(),
            passed: true,
            ..Default::default()
        }
    }

    pub fn value(&mut self, key: &str, v: impl std::fmt::Display) {
        self.values.push((key.to_string(), v.to_string()));
    }

    /// The machine-readable line `result: case=... key=value ...`.
    pub fn result_line(&self) -> String {
        let mut s = format!("result: case={}", self.case);
        for (k, v) in &self.values {
            let _ = write!(s, " {k}={v}");
        }
        let _ = write!(s, " passed={}", self.passed);
        s
    }
}

pub type ValidationResult = Result<Report, Box<dyn std::error::Error>>;

/// What a validation runs on and what stops it: the backend to build its runs with, and the
/// flag Ctrl-C sets.
#[derive(Clone, Copy)]
pub struct Control<'a> {
    pub stop: &'a AtomicBool,
    pub backends: &'a dyn Backends,
}

impl<'a> Control<'a> {
    /// On the CPU.
    pub fn cpu(stop: &'a AtomicBool) -> Self {
        Control {
            stop,
            backends: &CpuBackends,
        }
    }
}

/// A run as the validations make it.
pub type ValidationRun<const D: usize> = Run<D, Box<dyn Backend<D>>>;

/// Runs a case to its end in `dir`, resuming from a checkpoint there when one exists (so a
/// long validation survives interruption), with checkpoints every `checkpoint_every`.
/// `on_step` sees the run after each step (its time and end time for progress; the state for
/// measurements over time).
pub fn run_to_end<const D: usize>(
    case: &Case,
    dir: &Path,
    checkpoint_every: Option<f64>,
    ctl: &Control,
    mut on_step: impl FnMut(&mut ValidationRun<D>),
) -> Result<ValidationRun<D>, Box<dyn std::error::Error>> {
    let mut run = open_run::<D>(case, dir, checkpoint_every, ctl)?;
    let ended = run.advance(run.settings.end_time, ctl.stop, |r, _| on_step(r));
    reached(run, ended)
}

/// The run in `dir`: resumed from its checkpoint where there is one, else created.
fn open_run<const D: usize>(
    case: &Case,
    dir: &Path,
    checkpoint_every: Option<f64>,
    ctl: &Control,
) -> Result<ValidationRun<D>, Box<dyn std::error::Error>> {
    let setup = case::build::<D>(case)?;
    let backend = backend::make::<D>(ctl.backends)?;
    if dir.join("checkpoint.bin").is_file() && dir.join("case.toml").is_file() {
        let saved = std::fs::read_to_string(dir.join("case.toml"))?;
        if saved != case.source {
            return Err(format!(
                "{} holds a run of a different case: remove it or pick another --out",
                dir.display()
            )
            .into());
        }
        Ok(Run::resume(case, setup, backend, dir)?)
    } else {
        Ok(Run::create(case, setup, backend, dir, checkpoint_every)?)
    }
}

/// The run, where [`Run::advance`] reached its end.
fn reached<const D: usize>(
    run: ValidationRun<D>,
    ended: Result<Ended, RunError>,
) -> Result<ValidationRun<D>, Box<dyn std::error::Error>> {
    match ended.map_err(|e| e.to_string())? {
        Ended::Reached => Ok(run),
        Ended::Interrupted => Err(format!(
            "interrupted at t = {:.4} s; run the same command again to resume",
            run.sim.time
        )
        .into()),
    }
}

/// Sets the first `key = ...` line of a case's source to `value` (resolution overrides) and
/// re-parses it.
pub fn with_replaced(
    case: &Case,
    key: &str,
    value: f64,
) -> Result<Case, Box<dyn std::error::Error>> {
    with_value(case, key, &format!("{value:e}"))
}

/// A line as TOML reads it: without its comment and the blanks around it.
fn bare(line: &str) -> &str {
    line.split('#').next().unwrap_or("").trim()
}

/// In `lines`, the header of `[table]` and the first line that sets `name` within it, or
/// anywhere without a table.
fn setting_lines(
    lines: &[&str],
    table: Option<&str>,
    name: &str,
) -> (Option<usize>, Option<usize>) {
    let header = table.map(|t| format!("[{t}]"));
    let (mut header_at, mut inside) = (None, header.is_none());
    for (i, line) in lines.iter().map(|l| bare(l)).enumerate() {
        if let Some(h) = &header
            && line.starts_with('[')
        {
            inside = line == h;
            if inside && header_at.is_none() {
                header_at = Some(i);
            }
        }
        let sets = line
            .strip_prefix(name)
            .is_some_and(|rest| rest.trim_start().starts_with('='));
        if inside && sets {
            return (header_at, Some(i));
        }
    }
    (header_at, None)
}

/// Sets the first `key = ...` line of a case's source to the TOML value `value` and re-parses
/// it; `table.key` sets the first within `[table]`.
pub fn with_value(case: &Case, key: &str, value: &str) -> Result<Case, Box<dyn std::error::Error>> {
    let (table, name) = match key.rsplit_once('.') {
        Some((t, k)) => (Some(t), k),
        None => (None, key),
    };
    let mut lines: Vec<String> = case.source.lines().map(str::to_string).collect();
    let borrowed: Vec<&str> = lines.iter().map(String::as_str).collect();
    let Some(at) = setting_lines(&borrowed, table, name).1 else {
        return Err(format!("{}: no `{key}` to replace", case.path.display()).into());
    };
    lines[at] = format!("{name} = {value}");
    Ok(Case::parse(&case.path, lines.join("\n") + "\n")?)
}

/// Sets `table.key` of a case's source to the TOML value `value` as [`with_value`] does where
/// the table holds the key, or adds it to its table, and the table to the case, where not.
pub fn with_setting(
    case: &Case,
    key: &str,
    value: &str,
) -> Result<Case, Box<dyn std::error::Error>> {
    let (table, name) = key
        .rsplit_once('.')
        .ok_or_else(|| format!("{key}: a setting names its table"))?;
    let mut lines: Vec<&str> = case.source.lines().collect();
    let (header_at, key_at) = setting_lines(&lines, Some(table), name);
    if key_at.is_some() {
        return with_value(case, key, value);
    }
    let line = format!("{name} = {value}");
    let source = match header_at {
        Some(at) => {
            lines.insert(at + 1, &line);
            lines.join("\n") + "\n"
        }
        None => format!("{}\n[{table}]\n{line}\n", case.source),
    };
    Ok(Case::parse(&case.path, source)?)
}

/// The span along `axis` of the case's boxes (fluid, wall and obstacle boxes, tanks): with no
/// `[domain]` bounds, a periodic axis's period.
pub fn box_span(case: &Case, axis: usize) -> Option<(f64, f64)> {
    use lahar_sim::case::schema::Shape;
    case.file
        .geometry
        .iter()
        .filter_map(|s| match s {
            Shape::FluidBox { min, max, .. }
            | Shape::WallBox { min, max, .. }
            | Shape::Tank { min, max, .. }
            | Shape::ObstacleBox { min, max, .. } => Some((*min.get(axis)?, *max.get(axis)?)),
            _ => None,
        })
        .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
}

/// The case with every periodic axis set to the narrowest period the neighbour search
/// allows (three cells), for flows that depend only on the other axes.
pub fn narrowest<const D: usize>(case: &Case) -> Result<Case, Box<dyn std::error::Error>> {
    let p = &case.file.particles;
    let (dp, cell) = (
        p.dp,
        lahar_sim::model::search_radius(p.h_factor.unwrap_or(1.3) * p.dp),
    );
    let length = (3.0 * cell / dp - 1e-9).ceil() * dp;
    let mut out = case.clone();
    for axis in &case.file.domain.periodic {
        let axis = ["x", "y", "z"]
            .iter()
            .position(|a| a == axis)
            .ok_or_else(|| format!("unknown periodic axis `{axis}`"))?;
        out = with_period(&out, axis, length)?;
    }
    Ok(out)
}

/// Sets the period of axis `axis` to `length`: the domain's `max` and every geometry `max`
/// that sat on the old period move with it (flows that depend only on the other axes).
pub fn with_period(
    case: &Case,
    axis: usize,
    length: f64,
) -> Result<Case, Box<dyn std::error::Error>> {
    let mut doc: toml_edit::DocumentMut = case.source.parse()?;
    let (lo, hi) = match (&case.file.domain.min, &case.file.domain.max) {
        (Some(min), Some(max)) => (min[axis], max[axis]),
        _ => box_span(case, axis).ok_or("the case has no box to take the period from")?,
    };
    let new_hi = lo + length;
    let moved = |max: &mut toml_edit::Item| {
        if let Some(v) = max.get_mut(axis)
            && v.as_float().or_else(|| v.as_integer().map(|i| i as f64)) == Some(hi)
        {
            *v = toml_edit::value(new_hi);
        }
    };
    if let Some(max) = doc.get_mut("domain").and_then(|d| d.get_mut("max")) {
        moved(max);
    }
    if let Some(shapes) = doc
        .get_mut("geometry")
        .and_then(|g| g.as_array_of_tables_mut())
    {
        for shape in shapes.iter_mut() {
            if let Some(max) = shape.get_mut("max") {
                moved(max);
            }
        }
    }
    Ok(Case::parse(&case.path, doc.to_string())?)
}

/// The positions of fluid `fluid`'s particles.
pub fn fluid_positions<const D: usize>(model: &Model<D>, fluid: u32) -> Vec<[f64; D]> {
    let (c, f) = (model.particles.core, &model.particles.fields);
    let (x, kind, of) = (f.vector::<D>(c.x), f.ints(c.kind), f.ints(c.fluid));
    (0..f.len())
        .filter(|&i| kind[i] == Kind::FLUID && of[i] == fluid)
        .map(|i| x[i])
        .collect()
}

/// The radius of the disc (2-D) or sphere (3-D) of the volume `count dp^D` of `count`
/// particles.
pub fn equivalent_radius<const D: usize>(count: usize, dp: f64) -> f64 {
    let volume = count as f64 * dp.powi(D as i32);
    if D == 2 {
        (volume / std::f64::consts::PI).sqrt()
    } else {
        (3.0 * volume / (4.0 * std::f64::consts::PI)).cbrt()
    }
}

#[cfg(test)]
mod tests {
    use super::with_setting;
    use lahar_sim::case::Case;
    use lahar_sim::model::InterfacePressure;
    use std::path::Path;

    fn shipped(name: &str) -> Case {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../cases/{name}.toml"));
        Case::load(&path).unwrap()
    }

    /// `two_layers` has no `[multifluid]` table; with one that holds only the repulsion (its
    /// header commented), the key is added to it; `laplace_drop` has the key itself. Each
    /// ends with the Riemann interface pressure, and its fluids with one sound speed.
    #[test]
    fn a_setting_is_replaced_or_added_with_its_table() {
        let layers = shipped("two_layers");
        let with_table = Case::parse(
            &layers.path,
            format!(
                "{}\n[multifluid]  # comment\ninterface_repulsion = 0.01\n",
                layers.source
            ),
        )
        .unwrap();
        for case in [layers, with_table, shipped("laplace_drop")] {
            let set = with_setting(&case, "multifluid.interface_pressure", "\"riemann\"").unwrap();
            let m = lahar_sim::case::build::<2>(&set).unwrap().model;
            let n = m.physics.number_density.unwrap();
            assert_eq!(
                n.interface_pressure,
                InterfacePressure::Riemann,
                "{}",
                case.name()
            );
            let c: Vec<f64> = m.fluids.iter().map(|f| f.c0).collect();
            assert!(c.iter().all(|&ci| ci == c[0]), "{}: {c:?}", case.name());
        }
        // A value the case rejects is its own error, not a second key.
        let rejected = with_setting(
            &shipped("laplace_drop"),
            "multifluid.interface_pressure",
            "\"Riemann\"",
        );
        let err = rejected.unwrap_err().to_string();
        assert!(err.contains("unknown variant"), "{err}");
    }
}
