//! The GPU backend: the particle fields live on the device and every pass of the time loop
//! runs there as a kernel (sort, EOS, wall, viscosity, force, dt limits, integrator, checks,
//! probes). Per step only the dt minima and two flags come back; fields come back at output
//! and checkpoint times (`sync_host`).
//!
//! Fields mirror the host registry one to one: f32 on the device, except positions (the
//! current ones, those of state n and those the cells were built from) and the fields of
//! [`KEPT_WIDE`] (the current ones and, where integrated, those of state n), which are f64 as
//! on the CPU (see `kernels::integrate`), with an f32 copy of the current ones for the pair
//! kernels: the positions' bound as `position32`, a kept-wide field's by the field's own
//! name (its f64 values as that name and `_wide`).

use crate::bind::Named;
mod further;
mod launches;
mod reductions;
mod resort;

pub use further::{GpuPass, Launch};

use crate::kernels::{
    cells, correction, eos, force, integrate, probes, reduce, shifting, sort, step, surface,
    viscosity, wall,
};
use crate::materials::RheologyTables;
use cubecl::prelude::*;
use cubecl::server::Handle;
use lahar_physics::interaction::force::ForceSums;
use lahar_physics::interaction::surface::NO_PARTNER;
use lahar_physics::timestep::LIMITS;
use lahar_sim::backend::{self, Backend, Departure, PassTimings};
use lahar_sim::diagnostics::{FluidShare, Summary};
use lahar_sim::fields::RealId;
use lahar_sim::model::Model;
use lahar_sim::neighbours;
use lahar_sim::passes::declare::{
    CORRECTION, EOS, EVALUATION, FORCE, Pass, SHIFTING, SURFACE, VISCOSITY, WALL,
};
use lahar_sim::passes::gather::force_consts;
use lahar_sim::passes::timestep::{DtLimits, Limit};
use lahar_sim::probes::{Sample, SamplePoint};
use lahar_sim::vector::Vector;
use std::time::Instant;

/// The fields a case registers only where it needs them (`Particles::enable_shear_rate`,
/// `enable_heat`, `enable_fluid_walls`), which kernels bind in every case.
const OPTIONAL: [&str; 9] = [
    "shear_rate",
    "colour_gradient",
    "wall_fluid_pressure",
    "conductivity",
    "specific_heat",
    "temperature_rate",
    "wall_thermal",
    "wall_heat_flux",
    "wall_schedule",
];

/// The fields kept in f64 on the device besides the positions: each is a large value that a
/// step changes by a small part of itself (a density about its rest density by 1e-8 where
/// air's sound speed sets dt, a temperature in kelvin by a millionth of a kelvin), which an
/// f32 sum would drop under half an ulp.
pub const KEPT_WIDE: [&str; 2] = ["density", "temperature"];

/// Threads per workgroup: at 256, 16 M particles stay within the 65 535 workgroups one
/// dimension of a dispatch allows.
const BLOCK: u32 = 256;
/// Cells per thread of the scan's first and last stages. The middle stage scans the chunk
/// sums on one thread: at 256 cells a chunk, 4 M particles (about 300 000 cells) leave about
/// 1 200 sums for it.
const SCAN_CHUNK: u32 = 256;
/// Entries per thread of a reduction stage.
const REDUCE_SPAN: usize = 64;

/// A device array: its handle and its number of elements.
#[derive(Clone)]
struct Buf {
    handle: Handle,
    len: usize,
}

impl Buf {
    fn arg<R: Runtime>(&self) -> ArrayArg<R> {
        // SAFETY: `len` is the number of elements the buffer was created with, in the element
        // type of the kernel argument it is passed to (every caller pairs them so).
        unsafe { ArrayArg::from_raw_parts(self.handle.clone(), self.len) }
    }
}

/// One host field on the device.
#[derive(Clone)]
struct DeviceField {
    buf: Buf,
    comps: usize,
    /// f64 on the device (positions), else f32 (reals) or u32 (ints).
    wide: bool,
}

/// Case constants on the device, uploaded once.
struct Consts {
    /// The cell grid as `cells::Grid` reads it.
    grid_axes: Buf,
    grid_shape: Buf,
    periodic: Buf,
    lo: Buf,
    hi: Buf,
    lo64: Buf,
    hi64: Buf,
    period64: Buf,
    /// Per-fluid tables and the force vectors, by the names kernels bind them with.
    named: Vec<(&'static str, Buf)>,
    cells: usize,
}

pub struct Gpu<R: Runtime> {
    client: ComputeClient<R>,
    name: &'static str,
    consts: Option<Consts>,
    real: Vec<DeviceField>,
    int: Vec<Buf>,
    /// The registry names of `real` and `int`.
    real_names: Vec<&'static str>,
    int_names: Vec<&'static str>,
    /// f32 copy of the positions, for the pair kernels.
    x32: Buf,
    /// f32 copies of the fields of [`KEPT_WIDE`], by their index in `real`.
    copies: Vec<(usize, Buf)>,
    /// Each particle's cell at the last build, and the cell ranges of that build.
    cell: Buf,
    cell_start: Buf,
    /// What kernels bind for a field of [`OPTIONAL`] that the case does not register: they
    /// read and write none of it then (zeros all the same).
    scratch: Buf,
    n: usize,
    /// Synchronise after each pass so that `timings` attributes time to passes (benchmarks).
    pub profile: bool,
    /// Sorts done on the device, and on the host (the first, and after a particle jumped
    /// more than one cell).
    pub device_sorts: usize,
    pub host_sorts: usize,
    timings: PassTimings,
    /// Passes run after those of `EVALUATION`, in order.
    further: Vec<Box<dyn GpuPass<R>>>,
}

fn f32s(v: &[f64]) -> Vec<f32> {
    v.iter().map(|&x| x as f32).collect()
}

impl<R: Runtime> Gpu<R> {
    pub fn new(client: ComputeClient<R>, name: &'static str) -> Self {
        let empty = Buf {
            handle: client.create_from_slice(u32::as_bytes(&[0])),
            len: 1,
        };
        Gpu {
            client,
            name,
            consts: None,
            real: Vec::new(),
            int: Vec::new(),
            real_names: Vec::new(),
            int_names: Vec::new(),
            x32: empty.clone(),
            copies: Vec::new(),
            cell: empty.clone(),
            cell_start: empty.clone(),
            scratch: empty,
            n: 0,
            profile: false,
            device_sorts: 0,
            host_sorts: 0,
            timings: PassTimings::default(),
            further: Vec::new(),
        }
    }

    fn f32_buf(&self, v: &[f32]) -> Buf {
        Buf {
            handle: self.client.create_from_slice(f32::as_bytes(v)),
            len: v.len(),
        }
    }

    fn u32_buf(&self, v: &[u32]) -> Buf {
        Buf {
            handle: self.client.create_from_slice(u32::as_bytes(v)),
            len: v.len(),
        }
    }

    fn f64_buf(&self, v: &[f64]) -> Buf {
        Buf {
            handle: self.client.create_from_slice(f64::as_bytes(v)),
            len: v.len(),
        }
    }

    fn empty(&self, len: usize, bytes: usize) -> Buf {
        Buf {
            handle: self.client.empty(len.max(1) * bytes),
            len,
        }
    }

    /// The elements of each buffer, in one transfer; `T` is the buffers' element type.
    fn read<T: CubeElement>(&self, bufs: &[&Buf]) -> Vec<Vec<T>> {
        let bytes = cubecl::future::block_on(
            self.client
                .read_async(bufs.iter().map(|b| b.handle.clone()).collect()),
        )
        .expect("reading device memory");
        bytes
            .iter()
            .zip(bufs)
            .map(|(b, buf)| T::from_bytes(b)[..buf.len].to_vec())
            .collect()
    }

    fn blocks(n: usize) -> CubeCount {
        CubeCount::Static((n as u32).div_ceil(BLOCK).max(1), 1, 1)
    }

    fn dim() -> CubeDim {
        CubeDim::new_1d(BLOCK)
    }

    fn consts(&self) -> &Consts {
        self.consts.as_ref().expect("uploaded before use")
    }

    fn field(&self, id: RealId) -> &Buf {
        &self.real[id.0].buf
    }

    fn grid(&self, cell_start: &Buf) -> cells::GridLaunch<f32, R> {
        let c = self.consts();
        cells::GridLaunch::new(c.grid_axes.arg(), c.grid_shape.arg(), cell_start.arg())
    }

    /// Whether field `id` is f64 on the device: a position, a field of [`KEPT_WIDE`], or the
    /// state n of one.
    fn wide(id: RealId, particles: &lahar_sim::particles::Particles) -> bool {
        let core = &particles.core;
        let kept = |id: RealId| KEPT_WIDE.contains(&particles.fields.real[id.0].name);
        [core.x, core.x_n, core.x_built].contains(&id)
            || kept(id)
            || particles
                .integrated
                .iter()
                .any(|pair| pair.saved == id && kept(pair.field))
    }

    /// The f32 copy of field `id`, where it is kept wide.
    fn copy_of(&self, id: RealId) -> Option<&Buf> {
        self.copies.iter().find(|(i, _)| *i == id.0).map(|(_, b)| b)
    }

    fn upload_consts<const D: usize>(&mut self, model: &Model<D>) {
        let grid = model.space.grid();
        let sp = &model.space;
        let axes = |g: &dyn Fn(usize) -> f64| -> Vec<f64> { (0..D).map(g).collect() };
        let per_fluid = |g: &dyn Fn(&lahar_sim::materials::Fluid) -> f64| -> Vec<f32> {
            model.fluids.iter().map(|f| g(f) as f32).collect()
        };
        let t = RheologyTables::of(&model.fluids);
        let rest: Vec<(f64, f64)> = model
            .fluids
            .iter()
            .map(|f| model.physics.rest_expansion(f))
            .collect();
        let temperature_origin = force::temperature_origin(model.fluids[0].temperature);
        let named = vec![
            ("rheology_law", self.u32_buf(&t.law)),
            ("rheology_c0", self.f32_buf(&t.c0)),
            ("rheology_c1", self.f32_buf(&t.c1)),
            ("rheology_c2", self.f32_buf(&t.c2)),
            ("rheology_table_start", self.u32_buf(&t.table_start)),
            ("rheology_table_len", self.u32_buf(&t.table_len)),
            ("rheology_table_t", self.f32_buf(&t.table_t)),
            ("rheology_table_p", self.f32_buf(&t.table_p)),
            ("regularisation", self.u32_buf(&t.regularisation)),
            ("regularisation_time", self.f32_buf(&t.time)),
            ("min_shear_rate", self.f32_buf(&t.min_shear_rate)),
            ("max_viscosity", self.f32_buf(&t.max_viscosity)),
            ("needs_shear_rate", self.u32_buf(&t.needs_shear_rate)),
            ("rho0", self.f32_buf(&per_fluid(&|f| f.rho0))),
            ("stiffness", self.f32_buf(&per_fluid(&|f| f.stiffness()))),
            ("gamma", self.f32_buf(&per_fluid(&|f| f.gamma))),
            ("c0", self.f32_buf(&per_fluid(&|f| f.c0))),
            (
                "interface_partners",
                self.u32_buf(
                    &(0..model.fluids.len() as u32)
                        .map(|f| model.physics.partner(f).map_or(NO_PARTNER, |p| p.0))
                        .collect::<Vec<_>>(),
                ),
            ),
            (
                "rest_expansion",
                self.f32_buf(&f32s(&rest.iter().map(|e| e.0).collect::<Vec<_>>())),
            ),
            (
                "expansion_reference_wide",
                self.f64_buf(&rest.iter().map(|e| e.1).collect::<Vec<_>>()),
            ),
            (
                "force_constants",
                self.f32_buf(
                    &(0..model.fluids.len())
                        .flat_map(|f| {
                            force::constants_row(&force_consts(model, f), temperature_origin)
                        })
                        .collect::<Vec<_>>(),
                ),
            ),
            (
                "forces",
                self.f32_buf(&f32s(
                    &[model.physics.gravity, model.physics.external_acceleration()].concat(),
                )),
            ),
            (
                "external",
                self.f32_buf(&f32s(&model.physics.external_acceleration())),
            ),
        ];
        let (grid_axes, grid_shape) = cells::grid_arrays(
            &grid.origin,
            &grid.cell,
            &axes(&|k| sp.max[k] - sp.min[k]),
            &grid.dims,
            &sp.periodic,
        );
        self.consts = Some(Consts {
            grid_axes: self.f32_buf(&grid_axes),
            grid_shape: self.u32_buf(&grid_shape),
            periodic: self.u32_buf(&sp.periodic.map(u32::from)),
            lo: self.f32_buf(&f32s(&sp.min)),
            hi: self.f32_buf(&f32s(&sp.max)),
            lo64: self.f64_buf(&sp.min),
            hi64: self.f64_buf(&sp.max),
            period64: self.f64_buf(&axes(&|k| sp.max[k] - sp.min[k])),
            named,
            cells: sp.cell_count(),
        });
    }

    /// Uploads every host field, in the host's order, with the cells and cell ranges of the
    /// positions the host sorted them at.
    fn upload<const D: usize>(&mut self, model: &Model<D>) {
        if self.consts.is_none() {
            self.upload_consts(model);
        }
        let core = model.particles.core;
        let f = &model.particles.fields;
        self.n = f.len();
        self.real_names = f.real.iter().map(|r| r.name).collect();
        self.int_names = f.int.iter().map(|i| i.name).collect();
        self.real = f
            .real
            .iter()
            .enumerate()
            .map(|(i, rf)| {
                let wide = Self::wide(RealId(i), &model.particles);
                let buf = if wide {
                    self.f64_buf(&rf.data)
                } else {
                    self.f32_buf(&f32s(&rf.data))
                };
                DeviceField {
                    buf,
                    comps: rf.comps,
                    wide,
                }
            })
            .collect();
        self.int = f.int.iter().map(|i| self.u32_buf(&i.data)).collect();
        self.x32 = self.f32_buf(&f32s(&f.real[core.x.0].data));
        self.copies = f
            .real
            .iter()
            .enumerate()
            .filter(|(_, r)| KEPT_WIDE.contains(&r.name))
            .map(|(i, r)| (i, self.f32_buf(&f32s(&r.data))))
            .collect();
        let cells = neighbours::cells_of(&model.space, f.vector::<D>(core.x_built));
        self.cell_start = self.u32_buf(&neighbours::cell_ranges(&cells, model.space.cell_count()));
        self.cell = self.u32_buf(&cells);
        self.scratch = self.u32_buf(&vec![0; self.n.max(1)]);
    }

    /// The host fields from the device (resized to the device's particle count).
    fn download<const D: usize>(&self, model: &mut Model<D>) {
        let f = &mut model.particles.fields;
        f.resize(self.n);
        let (wide, narrow): (Vec<_>, Vec<_>) = self.real.iter().partition(|d| d.wide);
        let mut wide_data = self.read::<f64>(&wide.iter().map(|d| &d.buf).collect::<Vec<_>>());
        let mut narrow_data = self.read::<f32>(&narrow.iter().map(|d| &d.buf).collect::<Vec<_>>());
        for (host, dev) in f.real.iter_mut().zip(&self.real).rev() {
            host.data = if dev.wide {
                wide_data.pop().expect("one per wide field")
            } else {
                let v = narrow_data.pop().expect("one per narrow field");
                v.iter().map(|&x| x as f64).collect()
            };
        }
        let ints = self.read::<u32>(&self.int.iter().collect::<Vec<_>>());
        for (host, data) in f.int.iter_mut().zip(ints) {
            host.data = data;
        }
    }

    /// Waits for the device's queue to drain.
    fn finish(&self) {
        cubecl::future::block_on(self.client.sync()).expect("device synchronisation");
    }

    fn timed(&mut self, pass: &'static str, start: Instant) {
        if self.profile {
            self.finish();
            self.timings.add(pass, start.elapsed().as_secs_f64());
        }
    }
}

impl<R: Runtime> Named<R> for Gpu<R> {
    /// A particle field by its registry name (the f32 copy of a field of [`KEPT_WIDE`], its
    /// f64 values by its name and `_wide`), `position32` (the f32 positions), the shear rate's
    /// scratch where no fluid registers it, or a per-fluid table.
    fn named(&self, name: &str) -> ArrayArg<R> {
        let field = |n: &str| self.real_names.iter().position(|r| *r == n);
        let wide = name
            .strip_suffix("_wide")
            .filter(|n| KEPT_WIDE.contains(n))
            .and_then(field);
        let buf = if name == "position32" {
            Some(&self.x32)
        } else if let Some(i) = wide {
            Some(&self.real[i].buf)
        } else if let Some(i) = field(name) {
            Some(self.copy_of(RealId(i)).unwrap_or(&self.real[i].buf))
        } else if let Some(i) = self.int_names.iter().position(|n| *n == name) {
            Some(&self.int[i])
        } else if OPTIONAL.contains(&name) {
            Some(&self.scratch)
        } else {
            self.consts()
                .named
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, b)| b)
        };
        buf.unwrap_or_else(|| panic!("no device array named `{name}`"))
            .arg()
    }
}

impl<const D: usize, R: Runtime> Backend<D> for Gpu<R> {
    fn name(&self) -> &'static str {
        self.name
    }

    fn update_neighbours(&mut self, model: &mut Model<D>) -> Vec<Departure<D>> {
        let start = Instant::now();
        let on_device = if self.consts.is_none() {
            None
        } else if self.lists_valid(model) || self.device_sort(model) {
            Some(Vec::new())
        } else {
            None
        };
        let removed = on_device.unwrap_or_else(|| {
            if self.consts.is_some() {
                self.download(model);
            }
            let removed = backend::sort_and_drop(model);
            self.upload(model);
            self.host_sorts += 1;
            removed
        });
        self.timed(backend::PREPARE, start);
        removed
    }

    fn restore_neighbours(&mut self, model: &mut Model<D>) {
        self.upload(model);
    }

    fn run_pass(&mut self, model: &mut Model<D>, pass: &Pass) {
        let start = Instant::now();
        match *pass {
            EOS => self.eos(),
            WALL => self.wall(model),
            VISCOSITY => self.viscosity(model),
            CORRECTION => self.correction(model),
            SURFACE => self.surface(model),
            FORCE => self.force(model),
            SHIFTING => self.shifting(model),
            _ => match self.further.iter().find(|p| p.declaration() == *pass) {
                Some(further) => further.run(self, &Launch::of(model)),
                None => panic!("the GPU backend runs no pass `{}`", pass.name),
            },
        }
        self.timed(pass.name, start);
    }

    fn dt_limits(&self, model: &Model<D>) -> DtLimits {
        let mut limits = DtLimits::of_core(self.core_limits(model));
        let at = Launch::of(model);
        for pass in &self.further {
            for (name, limit) in pass.declaration().limits.iter().zip(pass.limits(self, &at)) {
                limits.push(name, limit);
            }
        }
        limits
    }

    fn evaluation(&self) -> Vec<Pass> {
        let further = self.further.iter().map(|p| p.declaration());
        EVALUATION.into_iter().chain(further).collect()
    }

    fn save_state(&mut self, model: &mut Model<D>) {
        self.copy_state(model, true);
    }

    fn restore_state(&mut self, model: &mut Model<D>) {
        self.copy_state(model, false);
    }

    fn predictor(&mut self, model: &mut Model<D>, dt: f64) {
        let start = Instant::now();
        self.advance_positions(model, 0.5 * dt);
        self.advance_pairs(model, 0.5 * dt);
        self.timed(backend::INTEGRATE, start);
    }

    fn corrector(&mut self, model: &mut Model<D>, dt: f64) {
        let start = Instant::now();
        self.advance_pairs(model, dt);
        self.advance_positions(model, dt);
        self.timed(backend::INTEGRATE, start);
        if let Some(shifting) = model.physics.shifting {
            self.run_pass(model, &SHIFTING);
            let start = Instant::now();
            self.apply_shift::<D>(shifting.velocity * dt);
            self.timed(backend::INTEGRATE, start);
        }
        if let Some(sealed) = model.physics.sealed {
            let start = Instant::now();
            self.seal(model, sealed);
            self.timed(backend::INTEGRATE, start);
        }
    }

    /// The terms on the host, in f64, from the device's state (`find_unstable` brought the
    /// host fields up to date; the diagnosis re-evaluates on the device first).
    fn particle_terms(&self, model: &Model<D>, index: usize) -> ForceSums<f64> {
        let mut host = model.clone();
        self.download(&mut host);
        let lists = backend::host_lists(&host);
        lahar_sim::passes::force::particle_terms(&host, &lists, index)
    }

    /// On the host, in f64, from the device's state: output times only.
    fn wall_heat(&self, model: &Model<D>) -> Vec<f64> {
        if model.heat_walls.is_empty() {
            return Vec::new();
        }
        let mut host = model.clone();
        self.download(&mut host);
        let lists = backend::host_lists(&host);
        lahar_sim::heat::wall_heat_flows(&host, &lists, &host.heat_walls)
    }

    fn sample(&self, model: &Model<D>, points: &[SamplePoint<D>]) -> Vec<Sample<D>> {
        if points.is_empty() {
            return Vec::new();
        }
        let flat = |of: fn(&SamplePoint<D>) -> &Vector<D>| -> Vec<f32> {
            points.iter().flat_map(of).map(|&x| x as f32).collect()
        };
        let pts = self.f32_buf(&flat(|p| &p.point));
        let sensors = self.f32_buf(&flat(|p| &p.sensor));
        let sums = self.empty(points.len() * (3 + D), 4);
        probes::sample::launch::<f32, f64, R>(
            &self.client,
            Self::blocks(points.len()),
            Self::dim(),
            probes::Fluid::<f32, f64>::bind(self),
            self.grid(&self.cell_start),
            pts.arg(),
            sensors.arg(),
            model.h() as f32,
            model.kernel.w_norm as f32,
            sums.arg(),
            D as u32,
        );
        self.read::<f32>(&[&sums])[0]
            .chunks_exact(3 + D)
            .map(|s| {
                Sample::from_sums(
                    s[0] as f64,
                    s[1] as f64,
                    s[2] as f64,
                    std::array::from_fn(|k| s[3 + k] as f64),
                )
            })
            .collect()
    }

    fn pair_count(&self) -> Option<usize> {
        None
    }

    fn find_unstable(&mut self, model: &mut Model<D>) -> Option<(usize, String)> {
        let ok = self.empty(self.n, 4);
        step::stable::launch::<f64, f32, R>(
            &self.client,
            Self::blocks(self.n),
            Self::dim(),
            step::Checked::<f64, f32>::bind(self),
            model.physics.max_density_deviation as f32,
            f64::MAX,
            f32::MAX,
            ok.arg(),
            D as u32,
        );
        if self.all_ok(ok) {
            return None;
        }
        self.download(model);
        backend::unstable_particle(model)
    }

    fn sync_host(&mut self, model: &mut Model<D>) {
        if self.consts.is_some() {
            self.download(model);
        }
    }

    fn timings(&self) -> PassTimings {
        self.timings.clone()
    }

    fn reset_timings(&mut self) {
        self.timings = PassTimings::default();
    }

    fn set_profiling(&mut self, on: bool) {
        self.profile = on;
    }

    fn sorts(&self) -> (usize, usize) {
        (self.device_sorts, self.host_sorts)
    }

    fn wait(&self) {
        self.finish();
    }

    /// Summed on the device in f64, in stages of fixed shape.
    fn summary(&self, model: &Model<D>) -> Summary {
        let threads = self.n.div_ceil(REDUCE_SPAN).max(1);
        let rows = reduce::SUMMARY_ROWS as usize;
        let partial = self.empty(rows * threads, 8);
        reduce::summary_stage::launch::<f32, f64, R>(
            &self.client,
            Self::blocks(threads),
            Self::dim(),
            reduce::Summed::<f32>::bind(self),
            threads as u32,
            partial.arg(),
            D as u32,
        );
        let partial = self.sum_rows::<f64>(partial, threads, rows, 8);
        let s = self.read::<f64>(&[&partial]).remove(0);
        Summary {
            kinetic_energy: s[0],
            fluid_particles: s[1] as usize,
            volume: s[2],
            momentum: [s[3], s[4], s[5]],
            thermal_energy: s[6],
            fluids: self.fluid_shares(model),
        }
    }
}
