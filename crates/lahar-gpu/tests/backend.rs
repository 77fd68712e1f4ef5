//! The GPU backend against the CPU backend, end to end, on Mesa's lavapipe: the same case
//! stepped by both (the device in f32 with f64 positions, the CPU in f64), fields compared
//! particle by particle (matched by id) after N steps.

use cubecl::Runtime;
use cubecl::wgpu::{WgpuDevice, WgpuRuntime};
use lahar_gpu::backend::Gpu;
use lahar_sim::backend::{Backend, Cpu};
use lahar_sim::case::{self, Case};
use lahar_sim::model::Model;
use lahar_sim::particles::Kind;
use lahar_sim::simulation::Simulation;
use std::path::Path;

fn shipped(name: &str, dp: f64) -> Case {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases");
    let mut case = Case::load(&root.join(format!("{name}.toml"))).unwrap();
    case.file.particles.dp = dp;
    case
}

fn lavapipe() -> Gpu<WgpuRuntime> {
    Gpu::new(WgpuRuntime::client(&WgpuDevice::Cpu), "wgpu")
}

/// Fluid positions, velocities and densities by particle id.
fn by_id<const D: usize>(model: &Model<D>) -> Vec<(u32, [f64; D], [f64; D], f64)> {
    let c = model.particles.core;
    let f = &model.particles.fields;
    let mut out: Vec<_> = (0..f.len())
        .filter(|&i| f.ints(c.kind)[i] == Kind::FLUID)
        .map(|i| {
            (
                f.ints(c.id)[i],
                f.vector::<D>(c.x)[i],
                f.vector::<D>(c.v)[i],
                f.scalar(c.rho)[i],
            )
        })
        .collect();
    out.sort_by_key(|p| p.0);
    out
}

/// Largest differences after `steps` steps: position (m), velocity and density (relative to
/// the largest speed and to rho0), and the relative difference of the elapsed time.
struct Differences {
    x: f64,
    v: f64,
    rho: f64,
    time: f64,
    dp: f64,
    device_sorts: usize,
}

fn run_both<const D: usize>(case: &Case, steps: usize) -> Differences {
    let setup = || case::build::<D>(case).unwrap().model;
    let mut cpu = Simulation::new(setup(), Cpu::default());
    let mut gpu = Simulation::new(setup(), lavapipe());
    for _ in 0..steps {
        cpu.step().unwrap();
        gpu.step().unwrap();
    }
    gpu.backend.sync_host(&mut gpu.model);
    assert_eq!(cpu.removed, gpu.removed, "particles removed");
    let (a, b) = (by_id(&cpu.model), by_id(&gpu.model));
    assert_eq!(a.len(), b.len(), "fluid particle count");
    let speed = a
        .iter()
        .map(|p| p.2.iter().map(|v| v * v).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    let rho0 = cpu.model.fluids[0].rho0;
    let mut d = Differences {
        x: 0.0,
        v: 0.0,
        rho: 0.0,
        time: (gpu.time / cpu.time - 1.0).abs(),
        dp: cpu.model.dp,
        device_sorts: gpu.backend.device_sorts,
    };
    for (p, q) in a.iter().zip(&b) {
        assert_eq!(p.0, q.0, "same particles");
        let dx = cpu.model.space.delta(&p.1, &q.1);
        d.x = d.x.max(dx.iter().map(|v| v * v).sum::<f64>().sqrt());
        let dv: f64 = (0..D).map(|k| (p.2[k] - q.2[k]).powi(2)).sum::<f64>().sqrt();
        d.v = d.v.max(dv / speed);
        d.rho = d.rho.max((p.3 - q.3).abs() / rho0);
    }
    eprintln!(
        "{} ({D}-D, {} particles, {steps} steps, t = {:.4e} s): max |dx| = {:.2e} dp, max |dv| = {:.2e} of max speed {speed:.3e}, max |drho| = {:.2e} rho0, time {:.1e}, {} device sorts",
        case.name(),
        cpu.model.particles.len(),
        cpu.time,
        d.x / d.dp,
        d.v,
        d.rho,
        d.time,
        d.device_sorts
    );
    d
}

// Tolerances: the device rounds every field to f32 (relative 6e-8) and sums pair terms in
// f32, and the acoustic noise of a weakly compressible flow amplifies such differences step
// by step. Measured on lavapipe: dam break 2-D after 300 steps (13 sorts on the device)
// |dx| 9.1e-6 dp, |dv| 3.9e-6 of the peak speed, |drho| 2.3e-7 rho0, elapsed time 1.2e-7;
// 3-D after 60 steps 1.7e-6 dp, 8.9e-6, 1.7e-7, 9.8e-8; Bingham Poiseuille after 200 steps
// 1.2e-11 dp, 2.3e-7, 9.2e-13, 4.0e-8. The bars sit about ten times above the largest of
// these: far below what a wrong term, a lost neighbour or a mis-sorted cell gives (1e-2 and
// more).

fn assert_close(d: &Differences) {
    assert!(d.x < 1e-4 * d.dp, "position differs by {:e} m", d.x);
    assert!(d.v < 2e-4, "velocity differs by {:e} of the peak", d.v);
    assert!(d.rho < 2e-6, "density differs by {:e} rho0", d.rho);
    assert!(d.time < 2e-6, "elapsed time differs by {:e}", d.time);
}

#[test]
fn dam_break_2d_matches_the_cpu_after_300_steps() {
    let d = run_both::<2>(&shipped("dam_break_2d", 0.02), 300);
    assert_close(&d);
    assert!(d.device_sorts > 0, "the run re-sorted on the device");
}

#[test]
fn dam_break_3d_matches_the_cpu_after_60_steps() {
    let d = run_both::<3>(&shipped("dam_break_3d", 0.05), 60);
    assert_close(&d);
    assert!(d.device_sorts > 0, "the run re-sorted on the device");
}

#[test]
fn bingham_poiseuille_matches_the_cpu_after_200_steps() {
    assert_close(&run_both::<2>(&shipped("poiseuille_bingham_2d", 1.0 / 16.0), 200));
}

/// Displaces the fluid particles of a freshly sorted model by up to `reach` of a cell along
/// each axis (a fixed pseudo-random pattern), wrapped on periodic axes, and pushes the fluid
/// particle furthest along axis 0 one dp further (out of the domain when it sits at the
/// domain's edge); the cells stay those of the sort.
fn displaced<const D: usize>(model: &mut Model<D>, reach: f64) {
    let c = model.particles.core;
    let cell = model.space.grid().cell;
    let dp = model.dp;
    let space = model.space.clone();
    let f = &mut model.particles.fields;
    let kind = f.ints(c.kind).to_vec();
    let mut far = (f64::MIN, 0);
    for (i, x) in f.vector_mut::<D>(c.x).iter_mut().enumerate() {
        if kind[i] == Kind::FLUID {
            for (k, xk) in x.iter_mut().enumerate() {
                *xk += reach * cell[k] * ((i * (2 * k + 3)) as f64 * 0.618).sin();
            }
            space.wrap(x);
            if x[0] > far.0 {
                far = (x[0], i);
            }
        }
    }
    f.vector_mut::<D>(c.x)[far.1][0] += dp;
}

/// Sorts a displaced model on the device and on the host: same order, same particles dropped.
fn sort_parity<const D: usize>(case: &Case, reach: f64) -> Gpu<WgpuRuntime> {
    let mut model = case::build::<D>(case).unwrap().model;
    let mut gpu = lavapipe();
    gpu.update_neighbours(&mut model);
    displaced(&mut model, reach);
    let mut host = model.clone();
    gpu.restore_neighbours(&mut model);
    let removed = gpu.update_neighbours(&mut model);
    gpu.sync_host(&mut model);
    let removed_host = lahar_sim::backend::sort_and_drop(&mut host);
    assert_eq!(removed, removed_host, "{}: particles dropped", case.name());
    let c = model.particles.core;
    let (f, g) = (&model.particles.fields, &host.particles.fields);
    assert_eq!(f.ints(c.id), g.ints(c.id), "{}: order", case.name());
    assert_eq!(
        f.vector::<D>(c.x),
        f.vector::<D>(c.x_built),
        "lists built at the new positions"
    );
    for (a, b) in f.vector::<D>(c.x).iter().zip(g.vector::<D>(c.x)) {
        assert_eq!(a, b, "{}: positions travel with their particles", case.name());
    }
    eprintln!(
        "{}: {} particles sorted, {removed} dropped",
        case.name(),
        f.len()
    );
    gpu
}

#[test]
fn device_sort_orders_by_cell_and_id_as_the_host_and_drops_leavers() {
    // Within a cell of the old one: sorted on the device.
    let gpu = sort_parity::<2>(&shipped("dam_break_2d", 0.02), 0.4);
    assert_eq!((gpu.device_sorts, gpu.host_sorts), (1, 1));
    let gpu = sort_parity::<2>(&shipped("poiseuille_bingham_2d", 1.0 / 16.0), 0.4);
    assert_eq!((gpu.device_sorts, gpu.host_sorts), (1, 1));
    let gpu = sort_parity::<3>(&shipped("dam_break_3d", 0.05), 0.4);
    assert_eq!((gpu.device_sorts, gpu.host_sorts), (1, 1));
    // Two cells away: the device notices and the host sorts.
    let gpu = sort_parity::<2>(&shipped("dam_break_2d", 0.02), 2.0);
    assert_eq!((gpu.device_sorts, gpu.host_sorts), (0, 2));
}
