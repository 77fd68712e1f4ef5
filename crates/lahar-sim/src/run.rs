//! A run: the simulation with its output writers on time schedules (VTU + PVD, probe and
//! gauge CSV, diagnostics CSV, checkpoints), started fresh or resumed from a checkpoint,
//! stopped at an end time or by a stop flag (Ctrl-C) after finishing the current output.
//!
//! Snapshots and series land on their requested times: a step that would pass the next
//! snapshot time (or the end time) is shortened to end on it, and probe and gauge rows are
//! interpolated linearly between the readings of the steps on either side of each row's time,
//! so that they never depend on `probe_interval` (nor shorten a step).

use crate::accounting::{BehindWalls, Exit, behind_walls, exit, exit_reach};
use crate::backend::Backend;
use crate::case::{Case, RunSettings, Setup};
use crate::geometry::Region;
use crate::output::checkpoint::{self, Clock};
use crate::output::csv::CsvSeries;
use crate::output::vtu;
use crate::probes::{self, Gauge, History, Probe};
use crate::simulation::{Failure, Simulation, StepInfo};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// A time schedule: due at multiples of `interval`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Schedule {
    pub interval: f64,
    pub next: f64,
}

impl Schedule {
    pub fn every(interval: f64) -> Self {
        Schedule {
            interval,
            next: 0.0,
        }
    }

    fn due(&self, t: f64) -> bool {
        t >= self.next - 1e-9 * self.interval
    }

    fn advance(&mut self, t: f64) {
        let k = (t / self.interval + 1e-9).floor() + 1.0;
        self.next = k * self.interval;
    }
}

#[derive(Debug)]
pub enum RunError {
    Failed(Failure),
    Io(PathBuf, std::io::Error),
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunError::Failed(e) => write!(f, "{e}"),
            RunError::Io(p, e) => write!(f, "{}: {e}", p.display()),
        }
    }
}

impl std::error::Error for RunError {}

/// How a call to [`Run::advance`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ended {
    Reached,
    Interrupted,
}

struct Outputs {
    dir: PathBuf,
    name: String,
    vtu: Schedule,
    probe: Schedule,
    diag: Schedule,
    checkpoint: Option<Schedule>,
    collection: Vec<(f64, String)>,
    probes_csv: Option<CsvSeries>,
    gauges_csv: Option<CsvSeries>,
    diag_csv: CsvSeries,
    /// The power each wall that exchanges heat gives the fluid, at the diagnostics times.
    heat_csv: Option<CsvSeries>,
    /// Every fluid particle removed: when, which, where, how fast, and how it left.
    removed_csv: CsvSeries,
    /// The readings of probes and gauges at the recent steps, from which each row is
    /// interpolated to its time and each windowed probe averaged.
    history: History,
}

pub struct Run<const D: usize, B: Backend<D>> {
    pub sim: Simulation<D, B>,
    pub settings: RunSettings,
    pub probes: Vec<Probe<D>>,
    pub gauges: Vec<Gauge<D>>,
    /// The walls' solid regions, which fluid must not enter.
    pub walls: Vec<Region<D>>,
    pub fluid: FluidAccount,
    /// A step count at which [`Run::advance`] stops even before its end time.
    pub stop_at_step: Option<u64>,
    outputs: Option<Outputs>,
    /// The simulated time of the checkpoint last written or resumed from.
    checkpointed: Option<f64>,
}

/// Where the fluid went: particles removed by how they left, and the most that lay behind a
/// wall's no-slip plane at one diagnostics time, with the deepest.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FluidAccount {
    pub open_side: usize,
    pub over_wall: usize,
    pub through_wall: usize,
    pub behind_walls: BehindWalls,
}

impl FluidAccount {
    /// The account in words, depths in units of `dp`.
    pub fn describe(&self, dp: f64) -> String {
        format!(
            "{} fluid particles left through open sides of the domain, {} over the top of a wall, \
             {} leaked through walls; at most {} lay behind a wall's no-slip plane at once, the \
             deepest {:.3} dp in",
            self.open_side,
            self.over_wall,
            self.through_wall,
            self.behind_walls.count,
            self.behind_walls.depth / dp
        )
    }
}

const CHECKPOINT: &str = "checkpoint.bin";

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> RunError + '_ {
    move |e| RunError::Io(path.to_path_buf(), e)
}

impl<const D: usize, B: Backend<D>> Run<D, B> {
    /// A run without output files (benchmarks, tests).
    pub fn quiet(setup: Setup<D>, backend: B) -> Self {
        let mut sim = Simulation::new(setup.model, backend);
        sim.initial_limits();
        Run {
            sim,
            settings: setup.run,
            probes: setup.probes,
            gauges: setup.gauges,
            walls: setup.walls,
            fluid: FluidAccount::default(),
            stop_at_step: None,
            outputs: None,
            checkpointed: None,
        }
    }

    /// A fresh run writing into `dir` (created); the case file is copied there so that
    /// `resume` needs nothing else.
    pub fn create(
        case: &Case,
        setup: Setup<D>,
        backend: B,
        dir: &Path,
        checkpoint_every: Option<f64>,
    ) -> Result<Self, RunError> {
        std::fs::create_dir_all(dir.join("vtu")).map_err(io_err(dir))?;
        let case_copy = dir.join("case.toml");
        crate::output::atomic::write(&case_copy, case.source.as_bytes())
            .map_err(io_err(&case_copy))?;
        let settings_path = dir.join("run.toml");
        let run_toml = match checkpoint_every {
            Some(c) => format!("checkpoint_every = {c:e}\n"),
            None => String::new(),
        };
        crate::output::atomic::write(&settings_path, run_toml.as_bytes())
            .map_err(io_err(&settings_path))?;
        let mut run = Self::quiet(setup, backend);
        run.outputs = Some(run.new_outputs(case, dir, checkpoint_every, None));
        run.write_due()?;
        Ok(run)
    }

    /// Continues the run in `dir` from its checkpoint.
    pub fn resume(case: &Case, setup: Setup<D>, backend: B, dir: &Path) -> Result<Self, RunError> {
        let settings_path = dir.join("run.toml");
        let run_toml = std::fs::read_to_string(&settings_path).map_err(io_err(&settings_path))?;
        let checkpoint_every = run_toml
            .lines()
            .find_map(|l| l.strip_prefix("checkpoint_every = "))
            .and_then(|v| v.trim().parse::<f64>().ok());
        let mut sim = Simulation::new(setup.model, backend);
        let path = dir.join(CHECKPOINT);
        let clock =
            checkpoint::read(&path, &mut sim.model.particles.fields).map_err(io_err(&path))?;
        if clock.dim as usize != D {
            return Err(RunError::Io(
                path,
                std::io::Error::other(format!("checkpoint is {}-D, case is {D}-D", clock.dim)),
            ));
        }
        sim.time = clock.time;
        sim.step = clock.step;
        sim.removed = clock.removed as usize;
        sim.backend.restore_neighbours(&mut sim.model);
        sim.initial_limits();
        // After the evaluation above, which measured the kernel afresh: the next step goes
        // on with the normalisation the interrupted run had.
        if let Some([f_norm, gradient_scale]) = clock.gradient {
            sim.model.kernel.f_norm = f_norm;
            sim.model.kernel.gradient_scale = gradient_scale;
        }
        let mut run = Run {
            sim,
            settings: setup.run,
            probes: setup.probes,
            gauges: setup.gauges,
            walls: setup.walls,
            fluid: FluidAccount {
                open_side: (clock.removed - clock.leaked - clock.over_wall) as usize,
                over_wall: clock.over_wall as usize,
                through_wall: clock.leaked as usize,
                behind_walls: BehindWalls {
                    count: clock.behind_walls as usize,
                    depth: clock.behind_depth,
                },
            },
            stop_at_step: None,
            outputs: None,
            checkpointed: Some(clock.time),
        };
        run.outputs = Some(run.new_outputs(case, dir, checkpoint_every, Some(&clock)));
        Ok(run)
    }

    fn new_outputs(
        &self,
        case: &Case,
        dir: &Path,
        checkpoint_every: Option<f64>,
        clock: Option<&Clock>,
    ) -> Outputs {
        // Rows kept on resume, in the order of `Outputs::row_counts`.
        let kept =
            |slot: usize| clock.and_then(|c| c.rows.get(slot)).copied().unwrap_or(0) as usize;
        let series = |file: &str, header: String, slot: usize| {
            let path = dir.join(file);
            match clock {
                Some(_) => CsvSeries::resume(path, header, kept(slot)),
                None => CsvSeries::new(path, header),
            }
        };
        let probe_header = std::iter::once("t".to_string())
            .chain(self.probes.iter().flat_map(|p| {
                std::iter::once(format!("{}_p", p.name))
                    .chain((0..D).map(move |k| format!("{}_v{}", p.name, ["x", "y", "z"][k])))
                    .chain(p.averaged().then(|| format!("{}_p_mean", p.name)))
            }))
            .collect::<Vec<_>>()
            .join(",");
        let gauge_header = std::iter::once("t".to_string())
            .chain(self.gauges.iter().map(|g| g.name.clone()))
            .collect::<Vec<_>>()
            .join(",");
        let mut vtu = Schedule::every(self.settings.vtu_interval);
        let mut probe = Schedule::every(self.settings.probe_interval);
        let mut diag = Schedule::every(self.settings.diagnostics_interval);
        let mut checkpoint = checkpoint_every.map(Schedule::every);
        let mut collection = Vec::new();
        if let Some(c) = clock {
            let mut next = c.schedules.iter().copied();
            for s in [
                Some(&mut vtu),
                Some(&mut probe),
                Some(&mut diag),
                checkpoint.as_mut(),
            ]
            .into_iter()
            .flatten()
            {
                s.next = next.next().unwrap_or(s.next);
            }
            collection = read_collection(&dir.join(format!("{}.pvd", case.name())), kept(3));
        }
        let history = clock.map_or_else(History::default, |c| {
            History::from_flat(&c.readings, 1 + self.readings_width())
        });
        Outputs {
            dir: dir.to_path_buf(),
            name: case.name(),
            vtu,
            probe,
            diag,
            checkpoint,
            collection,
            probes_csv: (!self.probes.is_empty()).then(|| series("probes.csv", probe_header, 0)),
            gauges_csv: (!self.gauges.is_empty()).then(|| series("gauges.csv", gauge_header, 1)),
            diag_csv: series(
                "diagnostics.csv",
                diagnostics_header::<D>(
                    &self.sim.backend.limit_names(),
                    self.sim.model.particles.heat.is_some(),
                    &self.sim.model.fluids,
                ),
                2,
            ),
            removed_csv: series("removed.csv", removed_header::<D>(), 4),
            heat_csv: (!self.sim.model.heat_walls.is_empty()).then(|| {
                let walls = &self.sim.model.heat_walls;
                let header = std::iter::once("t".to_string())
                    .chain(walls.iter().map(|w| format!("{}_W", w.name)))
                    .chain(
                        walls
                            .iter()
                            .filter(|w| w.reference.is_some())
                            .map(|w| format!("{}_Nu", w.name)),
                    )
                    .collect::<Vec<_>>()
                    .join(",");
                series("heat.csv", header, 5)
            }),
            history,
        }
    }

    /// Steps until `until` (or the case's end time, or [`Run::stop_at_step`]), calling
    /// `on_step` after each step.
    pub fn advance(
        &mut self,
        until: f64,
        stop: &AtomicBool,
        mut on_step: impl FnMut(&mut Self, &StepInfo),
    ) -> Result<Ended, RunError> {
        let until = until.min(self.settings.end_time);
        let step_limit = self.stop_at_step.unwrap_or(u64::MAX);
        while self.sim.time < until - 1e-12 && self.sim.step < step_limit {
            if stop.load(Ordering::Relaxed) {
                self.finish(true)?;
                return Ok(Ended::Interrupted);
            }
            let snapshot = self.outputs.as_ref().map_or(f64::INFINITY, |o| o.vtu.next);
            self.sim.stop_at = snapshot.min(self.settings.end_time);
            match self.sim.step() {
                Ok(info) => {
                    let mut o = self.outputs.take();
                    self.account(o.as_mut().map(|o| &mut o.removed_csv));
                    self.outputs = o;
                    self.write_due()?;
                    on_step(self, &info);
                }
                Err(failure) => {
                    self.write_failure()?;
                    return Err(RunError::Failed(failure));
                }
            }
        }
        self.finish(true)?;
        Ok(Ended::Reached)
    }

    /// Judges how each particle removed since the last call left, counts it and lists it.
    fn account(&mut self, mut listed: Option<&mut CsvSeries>) {
        let departures = self.sim.take_departures();
        if departures.is_empty() {
            return;
        }
        let dp = self.sim.model.dp;
        let reach = exit_reach(&self.walls, &self.sim.model.space) + dp;
        let step = 0.25 * dp;
        let t = self.sim.time;
        for d in departures {
            let how = exit(
                &self.walls,
                &d,
                reach,
                step,
                &self.sim.model.physics.gravity,
            );
            match how {
                Exit::OpenSide => self.fluid.open_side += 1,
                Exit::OverWall => self.fluid.over_wall += 1,
                Exit::ThroughWall => self.fluid.through_wall += 1,
            }
            if let Some(csv) = listed.as_deref_mut() {
                let mut row = format!("{t:.6},{}", d.id);
                for v in d.position.iter().chain(&d.velocity) {
                    row.push_str(&format!(",{v:.6e}"));
                }
                row.push(',');
                row.push_str(how.name());
                csv.push(row);
            }
        }
    }

    /// Writes every output that is due at the current time.
    fn write_due(&mut self) -> Result<(), RunError> {
        let Some(mut o) = self.outputs.take() else {
            return Ok(());
        };
        let result = self.write_due_into(&mut o);
        self.outputs = Some(o);
        result
    }

    fn write_due_into(&mut self, o: &mut Outputs) -> Result<(), RunError> {
        let t = self.sim.time;
        self.sample(o);
        if o.diag.due(t) {
            self.diagnostics_row(o);
            o.diag.advance(t);
        }
        if o.vtu.due(t) {
            self.snapshot(o)?;
            o.vtu.advance(t);
        }
        if o.checkpoint.is_some_and(|c| c.due(t)) && self.sim.step > 0 {
            if let Some(c) = o.checkpoint.as_mut() {
                c.advance(t);
            }
            self.write_checkpoint(o)?;
        }
        Ok(())
    }

    /// Writes a row for each probe time reached, interpolated between the readings of the
    /// steps around it, with each windowed probe's mean over the window ending there.
    /// Readings are taken at every step: a step may be longer than twice the previous one, so
    /// no rule of thumb tells which step's readings the next row will need.
    fn sample(&self, o: &mut Outputs) {
        if o.probes_csv.is_none() && o.gauges_csv.is_none() {
            return;
        }
        let t = self.sim.time;
        let now = probes::readings(
            &self.sim.backend,
            &self.sim.model,
            &self.probes,
            &self.gauges,
        );
        let keep = self.probes.iter().map(|p| p.window).fold(0.0, f64::max);
        o.history.push(t, now, keep);
        while o.probe.due(t) {
            let at = o.probe.next;
            let mut values = o.history.at(at);
            let mut column = 0;
            for p in &self.probes {
                column += p.width();
                if p.window > 0.0 {
                    values[column - 1] = o.history.window_mean(column - 1, at, p.window);
                }
            }
            self.push_rows(o, at, &values);
            o.probe.advance(at);
        }
    }

    /// Readings per step: the probes' columns, then one per gauge.
    fn readings_width(&self) -> usize {
        self.probes.iter().map(Probe::width).sum::<usize>() + self.gauges.len()
    }

    /// One row of each series at time `t` from `values` (probes', then gauges'); NaN is an
    /// empty cell (a dry probe).
    fn push_rows(&self, o: &mut Outputs, t: f64, values: &[f64]) {
        let (probes, gauges) = values.split_at(self.readings_width() - self.gauges.len());
        for (csv, values) in [
            (o.probes_csv.as_mut(), probes),
            (o.gauges_csv.as_mut(), gauges),
        ] {
            if let Some(csv) = csv {
                let mut row = format!("{t:.6}");
                for v in values {
                    if v.is_nan() {
                        row.push(',');
                    } else {
                        row.push_str(&format!(",{v:.6e}"));
                    }
                }
                csv.push(row);
            }
        }
    }

    fn diagnostics_row(&mut self, o: &mut Outputs) {
        let behind = if self.walls.is_empty() {
            BehindWalls::default()
        } else {
            self.sim.backend.sync_host(&mut self.sim.model);
            behind_walls(&self.walls, &self.sim.model)
        };
        let seen = &mut self.fluid.behind_walls;
        seen.count = seen.count.max(behind.count);
        seen.depth = seen.depth.max(behind.depth);
        let s = self.sim.backend.summary(&self.sim.model);
        let t = self.sim.time;
        let mut row = format!("{t:.6},{}", self.sim.step);
        match &self.sim.last {
            Some(info) => {
                let (name, id) = info.limit();
                let id = id.map_or(String::new(), |id| id.to_string());
                row.push_str(&format!(",{:.6e},{name},{id}", info.dt));
                for (_, l) in info.limits.all() {
                    row.push_str(&format!(",{:.6e}", l.dt));
                }
            }
            // dt, limit, limit_particle and each limit: empty before the first step.
            None => row.push_str(&",".repeat(3 + self.sim.backend.limit_names().len())),
        }
        row.push_str(&format!(
            ",{:.9e},{},{},{:.9e},{},{},{},{},{:.4},{:.6}",
            s.kinetic_energy,
            s.fluid_particles,
            self.sim.removed,
            s.volume,
            self.fluid.open_side,
            self.fluid.over_wall,
            self.fluid.through_wall,
            behind.count,
            behind.depth / self.sim.model.dp,
            1.0 / self.sim.model.kernel.gradient_scale
        ));
        if self.sim.model.particles.heat.is_some() {
            row.push_str(&format!(",{:.15e}", s.thermal_energy));
        }
        for share in &s.fluids {
            row.push_str(&format!(",{:.9e}", share.volume));
            for x in &share.centroid[..D] {
                row.push_str(&format!(",{x:.9e}"));
            }
        }
        o.diag_csv.push(row);
        if let Some(csv) = o.heat_csv.as_mut() {
            let flows = self.sim.backend.wall_heat(&self.sim.model);
            let mut row: String = flows.iter().map(|q| format!(",{q:.9e}")).collect();
            for (q, w) in flows.iter().zip(&self.sim.model.heat_walls) {
                if let Some(reference) = w.reference {
                    row.push_str(&format!(",{:.9e}", q / reference));
                }
            }
            csv.push(format!("{t:.6}{row}"));
        }
    }

    fn snapshot(&mut self, o: &mut Outputs) -> Result<(), RunError> {
        let file = format!("vtu/{}_{:06}.vtu", o.name, o.collection.len());
        self.write_vtu(&o.dir.join(&file))?;
        self.account(Some(&mut o.removed_csv));
        o.collection.push((self.sim.time, file));
        let pvd = o.dir.join(format!("{}.pvd", o.name));
        vtu::write_collection(&pvd, &o.collection).map_err(io_err(&pvd))?;
        self.flush(o)
    }

    fn write_vtu(&mut self, path: &Path) -> Result<(), RunError> {
        self.sim.refresh_for_output();
        vtu::write(path, &self.sim.model.particles, D, self.sim.time).map_err(io_err(path))
    }

    fn flush(&self, o: &Outputs) -> Result<(), RunError> {
        for csv in [
            o.probes_csv.as_ref(),
            o.gauges_csv.as_ref(),
            Some(&o.diag_csv),
            Some(&o.removed_csv),
            o.heat_csv.as_ref(),
        ]
        .into_iter()
        .flatten()
        {
            csv.flush().map_err(io_err(csv.path()))?;
        }
        Ok(())
    }

    fn write_checkpoint(&mut self, o: &Outputs) -> Result<(), RunError> {
        self.sim.backend.sync_host(&mut self.sim.model);
        let schedules: Vec<f64> = [Some(o.vtu), Some(o.probe), Some(o.diag), o.checkpoint]
            .into_iter()
            .flatten()
            .map(|s| s.next)
            .collect();
        let clock = Clock {
            dim: D as u32,
            time: self.sim.time,
            step: self.sim.step,
            removed: self.sim.removed as u64,
            leaked: self.fluid.through_wall as u64,
            over_wall: self.fluid.over_wall as u64,
            behind_walls: self.fluid.behind_walls.count as u64,
            behind_depth: self.fluid.behind_walls.depth,
            schedules,
            rows: vec![
                o.probes_csv.as_ref().map_or(0, |c| c.len()) as u64,
                o.gauges_csv.as_ref().map_or(0, |c| c.len()) as u64,
                o.diag_csv.len() as u64,
                o.collection.len() as u64,
                o.removed_csv.len() as u64,
                o.heat_csv.as_ref().map_or(0, |c| c.len()) as u64,
            ],
            readings: o.history.flat(),
            gradient: self.sim.model.physics.measured_gradient.then_some([
                self.sim.model.kernel.f_norm,
                self.sim.model.kernel.gradient_scale,
            ]),
        };
        let path = o.dir.join(CHECKPOINT);
        checkpoint::write(&path, &self.sim.model.particles.fields, &clock)
            .map_err(io_err(&path))?;
        self.checkpointed = Some(self.sim.time);
        Ok(())
    }

    /// The simulated time of the checkpoint this run last wrote or resumed from: what a
    /// caller that keeps its own measurements beside the checkpoint must have saved them at.
    pub fn checkpoint_time(&self) -> Option<f64> {
        self.checkpointed
    }

    /// Flushes series and writes a checkpoint, so the run can be resumed from here.
    fn finish(&mut self, checkpoint: bool) -> Result<(), RunError> {
        let Some(o) = self.outputs.take() else {
            return Ok(());
        };
        let mut result = self.flush(&o);
        if checkpoint && result.is_ok() {
            result = self.write_checkpoint(&o);
        }
        self.outputs = Some(o);
        result
    }

    /// After a failed step (state n restored): the last good state as `failure.vtu`.
    /// Writes the state the failed step started from, and lists the particles that left
    /// before it failed (a sealed box's failure is their leaving).
    fn write_failure(&mut self) -> Result<(), RunError> {
        let Some(mut o) = self.outputs.take() else {
            self.account(None);
            return Ok(());
        };
        self.account(Some(&mut o.removed_csv));
        let path = o.dir.join("failure.vtu");
        let result = self.write_vtu(&path).and_then(|_| self.flush(&o));
        self.outputs = Some(o);
        result
    }
}

/// The columns of `diagnostics.csv`: one `dt_<name>` per dt limit; the fluid removed so far
/// (all, then by how it left), the fluid behind the walls' no-slip planes now (how many,
/// and the deepest in dp), the moment the plain kernel gradient is divided by and, where the
/// case conducts heat, the fluid's thermal energy `sum m cp T`; with several fluids, each
/// one's volume and the centroid of that volume (`volume_<fluid>`, `x_<fluid>`, ...).
fn diagnostics_header<const D: usize>(
    limit_names: &[&str],
    thermal: bool,
    fluids: &[crate::materials::Fluid],
) -> String {
    let limits: String = limit_names.iter().map(|n| format!(",dt_{n}")).collect();
    let mut shares = String::new();
    if fluids.len() > 1 {
        for fl in fluids {
            shares.push_str(&format!(",volume_{}", fl.name));
            for axis in &["x", "y", "z"][..D] {
                shares.push_str(&format!(",{axis}_{}", fl.name));
            }
        }
    }
    format!(
        "t,step,dt,limit,limit_particle{limits},kinetic_energy,fluid_particles,removed,volume,\
         left_open_side,left_over_wall,left_through_wall,behind_walls,behind_walls_depth_dp,kernel_moment{}{shares}",
        if thermal { ",thermal_energy" } else { "" }
    )
}

/// The columns of `removed.csv`.
fn removed_header<const D: usize>() -> String {
    let axes = &["x", "y", "z"][..D];
    let v: Vec<String> = axes.iter().map(|a| format!("v{a}")).collect();
    format!("t,id,{},{},exit", axes.join(","), v.join(","))
}

/// The first `count` entries of an existing collection (for resume).
fn read_collection(path: &Path, count: usize) -> Vec<(f64, String)> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Vec::new();
    };
    text.lines()
        .filter_map(|l| {
            let t: f64 = l
                .split("timestep=\"")
                .nth(1)?
                .split('"')
                .next()?
                .parse()
                .ok()?;
            let file = l.split("file=\"").nth(1)?.split('"').next()?.to_string();
            Some((t, file))
        })
        .take(count)
        .collect()
}
