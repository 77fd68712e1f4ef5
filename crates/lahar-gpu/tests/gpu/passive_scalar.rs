//! The passive-scalar spike: a quantity carried by the particles, with its field, its pair
//! term, its named dt limit and its output, added to both backends from this one file and
//! no other (issue 10's proof that a new piece of physics lands once).
//!
//! The scalar obeys `dphi/dt = div(kappa grad phi)`. Its pair term is Morris' Laplacian, the
//! viscous term's with `mu = rho kappa`; its limit is `dt <= C h^2 / kappa`, the viscous
//! limit's. Both are `#[cube]` functions written once below. The CPU calls them from a
//! [`CpuPass`] in f64, and the device from a kernel launched by a [`GpuPass`] in f32.
#![cfg(feature = "wgpu")]

use cubecl::prelude::*;
use lahar_gpu::backend::{Gpu, GpuPass, Launch};
use lahar_gpu::bound;
use lahar_gpu::kernels::cells::{Gather, Grid, load, walk};
use lahar_physics::Real;
use lahar_physics::codes::FLUID;
use lahar_physics::interaction::in_support;
use lahar_physics::kernel::wendland_f;
use lahar_physics::pair::morris_laplacian;
use lahar_physics::timestep::viscous_limit;
use lahar_physics::vector::V3;
use lahar_sim::backend::{Backend, Cpu, CpuPass};
use lahar_sim::case::{self, Case};
use lahar_sim::fields::{RealId, Role};
use lahar_sim::model::Model;
use lahar_sim::neighbours::NeighbourList;
use lahar_sim::particles::Integrated;
use lahar_sim::passes::declare::{Pass, Shape};
use lahar_sim::passes::gather::Walker;
use lahar_sim::passes::timestep::Limit;
use lahar_sim::simulation::Simulation;
use std::f64::consts::TAU;
use std::path::Path;

// The physics, once.

/// A particle as the scalar's interaction reads it.
#[derive(CubeType, Clone, Copy)]
pub struct ScalarPoint<F: Float> {
    pub phi: F,
    pub kappa: F,
    pub rho: F,
    pub m: F,
    pub kind: u32,
}

#[derive(CubeType, CubeTypeMut, Clone, Copy)]
pub struct ScalarSums<F: Float> {
    pub rate: F,
}

#[derive(CubeType, Clone, Copy)]
pub struct ScalarConsts<F: Float> {
    pub h: F,
    pub f_norm: F,
    pub support2: F,
}

/// Fluid neighbour `b`'s share of `dphi_a/dt`.
#[cube]
pub fn scalar_pair<F: Real>(
    s: &mut ScalarSums<F>,
    a: &ScalarPoint<F>,
    b: &ScalarPoint<F>,
    r2: F,
    k: &ScalarConsts<F>,
) {
    if in_support::<F>(r2, k.support2) && b.kind == FLUID {
        let fab = wendland_f::<F>(F::sqrt_of(r2) / k.h, k.f_norm);
        let coef = morris_laplacian::<F>(b.m, a.rho * a.kappa, b.rho * b.kappa, a.rho, b.rho, fab);
        s.rate += coef * (a.phi - b.phi);
    }
}

/// The diffusion limit of one particle; `big` where it does not diffuse.
#[cube]
pub fn scalar_limit<F: Float>(c: F, h: F, p: &ScalarPoint<F>, big: F) -> F {
    viscous_limit::<F>(c, h, p.rho, p.rho * p.kappa, big)
}

const COEFFICIENT: f64 = 0.125;

const SCALAR: Pass = Pass {
    name: "scalar",
    shape: Shape::Gather,
    reads: &[
        "position",
        "scalar",
        "scalar_diffusivity",
        "density",
        "mass",
        "kind",
    ],
    writes: &["scalar_rate", "scalar_dt"],
    limits: &["diffusion"],
};

/// Registers the scalar's fields on the model (initial values `phi(x)`, a uniform
/// diffusivity) and its integrated triple: output, sorting, the device upload and both
/// integrators follow from the registry.
fn carry_scalar<const D: usize>(model: &mut Model<D>, phi: impl Fn(&[f64; D]) -> f64, kappa: f64) {
    let x: Vec<[f64; D]> = model
        .particles
        .fields
        .vector::<D>(model.particles.core.x)
        .to_vec();
    let f = &mut model.particles.fields;
    let field = f.add_real("scalar", 1, Role::State);
    let rate = f.add_real("scalar_rate", 1, Role::Derived);
    let saved = f.add_real("scalar_n", 1, Role::Scratch);
    let diffusivity = f.add_real("scalar_diffusivity", 1, Role::State);
    f.add_real("scalar_dt", 1, Role::Scratch);
    for (i, xi) in x.iter().enumerate() {
        f.scalar_mut(field)[i] = phi(xi);
        f.scalar_mut(diffusivity)[i] = kappa;
    }
    model
        .particles
        .integrated
        .push(Integrated { field, rate, saved });
}

fn named<const D: usize>(model: &Model<D>, name: &str) -> RealId {
    model.particles.fields.real_named(name).expect(name)
}

// The CPU side.

struct OnCpu;

/// The host fields the scalar's interaction reads, looked up by name once per pass.
struct HostScalar<'a> {
    phi: &'a [f64],
    kappa: &'a [f64],
    rho: &'a [f64],
    m: &'a [f64],
    kind: &'a [u32],
    id: &'a [u32],
}

impl<'a> HostScalar<'a> {
    fn of<const D: usize>(model: &'a Model<D>) -> Self {
        let (c, f) = (model.particles.core, &model.particles.fields);
        HostScalar {
            phi: f.scalar(named(model, "scalar")),
            kappa: f.scalar(named(model, "scalar_diffusivity")),
            rho: f.scalar(c.rho),
            m: f.scalar(c.m),
            kind: f.ints(c.kind),
            id: f.ints(c.id),
        }
    }

    fn point(&self, i: usize) -> ScalarPoint<f64> {
        ScalarPoint {
            phi: self.phi[i],
            kappa: self.kappa[i],
            rho: self.rho[i],
            m: self.m[i],
            kind: self.kind[i],
        }
    }
}

impl<const D: usize> CpuPass<D> for OnCpu {
    fn declaration(&self) -> Pass {
        SCALAR
    }

    fn run(&self, model: &mut Model<D>, lists: &NeighbourList) {
        let k = ScalarConsts {
            h: model.kernel.h,
            f_norm: model.kernel.f_norm,
            support2: model.kernel.support2(),
        };
        let walker = Walker::of(model);
        let host = HostScalar::of(model);
        let rates: Vec<f64> = (0..model.particles.len())
            .map(|a| {
                let home = host.point(a);
                let mut s = ScalarSums { rate: 0.0 };
                if home.kind == FLUID {
                    for (b, _, r2) in walker.listed(lists, a) {
                        scalar_pair(&mut s, &home, &host.point(b), r2, &k);
                    }
                }
                s.rate
            })
            .collect();
        let id = named(model, "scalar_rate");
        model.particles.fields.restore(id, rates);
    }

    fn limits(&self, model: &Model<D>) -> Vec<Limit> {
        let host = HostScalar::of(model);
        let least = (0..model.particles.len())
            .filter(|&i| host.kind[i] == FLUID)
            .map(|i| Limit {
                dt: scalar_limit(COEFFICIENT, model.kernel.h, &host.point(i), f64::INFINITY),
                id: host.id[i],
            })
            .fold(Limit::NONE, Limit::min);
        vec![least]
    }
}

// The device side.

bound! {
    pub struct ScalarState<F> => ScalarStateLaunch {
        x: F = "position32",
        phi: F = "scalar",
        kappa: F = "scalar_diffusivity",
        rho: F = "density",
        m: F = "mass",
        kind: u32 = "kind",
    }
}

bound! {
    pub struct ScalarRate<F> => ScalarRateLaunch {
        rate: F = "scalar_rate",
    }
}

bound! {
    pub struct ScalarDt<F> => ScalarDtLaunch {
        dt: F = "scalar_dt",
    }
}

#[derive(CubeType)]
pub struct ScalarHome<F: Float> {
    pub point: ScalarPoint<F>,
    pub consts: ScalarConsts<F>,
}

#[cube]
fn device_point<F: Float>(s: &ScalarState<F>, i: usize) -> ScalarPoint<F> {
    ScalarPoint::<F> {
        phi: s.phi[i],
        kappa: s.kappa[i],
        rho: s.rho[i],
        m: s.m[i],
        kind: s.kind[i],
    }
}

#[cube]
impl<F: Real> Gather<F> for ScalarState<F> {
    type Home = ScalarHome<F>;
    type Sums = ScalarSums<F>;
    fn pair(
        this: &Self,
        home: &ScalarHome<F>,
        sums: &mut ScalarSums<F>,
        b: usize,
        _r: V3<F>,
        r2: F,
        #[comptime] _dim: u32,
    ) {
        if in_support::<F>(r2, home.consts.support2) {
            let pb = device_point::<F>(this, b);
            scalar_pair::<F>(sums, &home.point, &pb, r2, &home.consts);
        }
    }
}

#[cube(launch)]
fn diffuse_scalar<F: Real>(
    s: &ScalarState<F>,
    grid: &Grid<F>,
    h: F,
    f_norm: F,
    out: &mut ScalarRate<F>,
    #[comptime] dim: u32,
) {
    let a = ABSOLUTE_POS;
    if a < s.rho.len() {
        let home = ScalarHome::<F> {
            point: device_point::<F>(s, a),
            consts: ScalarConsts::<F> {
                h,
                f_norm,
                support2: F::new(4.0) * h * h,
            },
        };
        let mut sums = ScalarSums::<F> { rate: F::new(0.0) };
        if s.kind[a] == FLUID {
            let at = load::<F>(&s.x, a, dim);
            walk::<F, ScalarState<F>>(s, &home, &mut sums, at, &s.x, grid, dim);
        }
        out.rate[a] = sums.rate;
    }
}

#[cube(launch)]
fn limit_scalar<F: Real>(s: &ScalarState<F>, c: F, h: F, big: F, out: &mut ScalarDt<F>) {
    let a = ABSOLUTE_POS;
    if a < s.rho.len() {
        let mut dt = big;
        if s.kind[a] == FLUID {
            dt = scalar_limit::<F>(c, h, &device_point::<F>(s, a), big);
        }
        out.dt[a] = dt;
    }
}

struct OnGpu;

impl<R: Runtime> GpuPass<R> for OnGpu {
    fn declaration(&self) -> Pass {
        SCALAR
    }

    fn run(&self, gpu: &Gpu<R>, at: &Launch) {
        let (count, dim) = gpu.per_particle();
        diffuse_scalar::launch::<f32, R>(
            gpu.client(),
            count,
            dim,
            ScalarState::<f32>::bind(gpu),
            gpu.cells(),
            at.h,
            at.f_norm,
            ScalarRate::<f32>::bind(gpu),
            at.dim,
        );
    }

    fn limits(&self, gpu: &Gpu<R>, at: &Launch) -> Vec<Limit> {
        let (count, dim) = gpu.per_particle();
        limit_scalar::launch::<f32, R>(
            gpu.client(),
            count,
            dim,
            ScalarState::<f32>::bind(gpu),
            COEFFICIENT as f32,
            at.h,
            f32::MAX,
            ScalarDt::<f32>::bind(gpu),
        );
        vec![gpu.min_by_id("scalar_dt")]
    }
}

// The tests.

/// A fluid at rest filling a box periodic along both axes: nothing moves, so the scalar
/// only diffuses.
const BOX: &str = r#"
name = "scalar_box"
dimension = 2

[domain]
min = [0.0, 0.0]
max = [1.0, 0.5]
periodic = ["x", "y"]

[particles]
dp = 0.025
# At h = 1.5 dp the Wendland kernel's second moment is exact on a lattice to 0.3 %.
h_factor = 1.5

[[fluid]]
name = "water"
rho0 = 1000.0
kinematic_viscosity = 1.0e-6

[sound_speed]
velocity = 0.1
length = 1.0

[forces]
gravity = [0.0, 0.0]

[time]
end = 1.0

[output]
vtu_interval = 0.05

[[geometry]]
shape = "fluid_box"
min = [0.0, 0.0]
max = [1.0, 0.5]
fluid = "water"
"#;

const KAPPA: f64 = 0.05;
const AMPLITUDE: f64 = 0.5;

fn scalar_box() -> (Case, Model<2>) {
    let case = Case::parse(Path::new("scalar_box.toml"), BOX.to_string()).unwrap();
    let mut model = case::build::<2>(&case).unwrap().model;
    carry_scalar(&mut model, |x| 1.0 + AMPLITUDE * (TAU * x[0]).sin(), KAPPA);
    (case, model)
}

/// The amplitude of the `sin(2 pi x)` mode (the particles fill a lattice).
fn mode<const D: usize>(model: &Model<D>) -> f64 {
    let f = &model.particles.fields;
    let x = f.vector::<D>(model.particles.core.x);
    let phi = f.scalar(named(model, "scalar"));
    let sum: f64 = x
        .iter()
        .zip(phi)
        .map(|(x, p)| (p - 1.0) * (TAU * x[0]).sin())
        .sum();
    2.0 * sum / phi.len() as f64
}

/// `sum m phi`, which the antisymmetric pair term conserves.
fn content<const D: usize>(model: &Model<D>) -> f64 {
    let f = &model.particles.fields;
    let m = f.scalar(model.particles.core.m);
    let phi = f.scalar(named(model, "scalar"));
    m.iter().zip(phi).map(|(m, p)| m * p).sum()
}

#[test]
fn the_scalar_decays_as_the_diffusion_equation_says_and_is_conserved() {
    let (_, model) = scalar_box();
    let before = content(&model);
    let mut sim = Simulation::new(model, Cpu::default().with(OnCpu));
    while sim.time < 0.25 {
        sim.step().unwrap();
    }
    let expected = AMPLITUDE * (-KAPPA * TAU * TAU * sim.time).exp();
    let got = mode(&sim.model);
    let drift = (content(&sim.model) - before).abs() / before;
    eprintln!(
        "t {:.4}: mode {got:.6} vs {expected:.6} ({:+.3} %), content drift {drift:.2e}, {} steps",
        sim.time,
        100.0 * (got / expected - 1.0),
        sim.step
    );
    assert!((got / expected - 1.0).abs() < 0.01, "{got} vs {expected}");
    assert!(drift < 1e-12, "sum m phi drifted by {drift:e}");
    // The diffusion limit is the smallest here, and sets dt.
    let limits = &sim.last.as_ref().unwrap().limits;
    let (name, limit) = limits.limiting();
    let h = sim.model.kernel.h;
    assert_eq!(name, "diffusion");
    assert!((limit.dt / (COEFFICIENT * h * h / KAPPA) - 1.0).abs() < 1e-12);
}

#[test]
fn cpu_and_lavapipe_carry_the_same_scalar() {
    let (_, model) = scalar_box();
    let mut cpu = Simulation::new(model.clone(), Cpu::default().with(OnCpu));
    let mut gpu = Simulation::new(model, crate::common::lavapipe().with(OnGpu));
    assert_eq!(
        Backend::<2>::limit_names(&gpu.backend),
        cpu.backend.limit_names()
    );
    for _ in 0..40 {
        cpu.step().unwrap();
        gpu.step().unwrap();
    }
    gpu.backend.sync_host(&mut gpu.model);
    let by_id = |m: &Model<2>| {
        let f = &m.particles.fields;
        let mut v: Vec<(u32, f64)> = f
            .ints(m.particles.core.id)
            .iter()
            .copied()
            .zip(f.scalar(named(m, "scalar")).iter().copied())
            .collect();
        v.sort_by_key(|p| p.0);
        v
    };
    let worst = by_id(&cpu.model)
        .iter()
        .zip(by_id(&gpu.model))
        .map(|(c, g)| (c.1 - g.1).abs())
        .fold(0.0f64, f64::max);
    let dt_cpu = cpu.last.as_ref().unwrap().limits.dt();
    let dt_gpu = gpu.last.as_ref().unwrap().limits.dt();
    eprintln!(
        "after 40 steps: max |dphi| {worst:.2e} (phi ~ 1), dt {dt_cpu:.6e} vs {dt_gpu:.6e}, t {:.4} vs {:.4}",
        cpu.time, gpu.time
    );
    // f32 carries phi to 6e-8; 40 steps of sums over ~20 neighbours each stay well within 1e-5.
    assert!(worst < 1e-5, "max |dphi| {worst:e}");
    assert!((dt_gpu / dt_cpu - 1.0).abs() < 1e-6);
}

#[test]
fn the_scalar_and_its_limit_reach_the_output() {
    let (case, model) = scalar_box();
    let dir = crate::common::fresh_dir("passive-scalar");
    let setup = case::Setup {
        model,
        ..case::build::<2>(&case).unwrap()
    };
    let mut run =
        lahar_sim::run::Run::create(&case, setup, Cpu::default().with(OnCpu), &dir, None).unwrap();
    run.advance(0.06, &Default::default(), |_, _| {}).unwrap();
    let diagnostics = std::fs::read_to_string(dir.join("diagnostics.csv")).unwrap();
    let mut lines = diagnostics.lines();
    let columns: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert!(columns.contains(&"dt_diffusion"), "{columns:?}");
    let limit = columns.iter().position(|c| *c == "limit").unwrap();
    let last: Vec<&str> = lines.last().unwrap().split(',').collect();
    assert_eq!(last.len(), columns.len());
    assert_eq!(last[limit], "diffusion");
    let vtu = std::fs::read_dir(dir.join("vtu"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .max()
        .unwrap();
    let header = std::fs::read_to_string(&vtu).unwrap();
    for array in ["scalar", "scalar_rate", "scalar_diffusivity"] {
        assert!(
            header.contains(&format!("Name=\"{array}\"")),
            "{}: no {array}",
            vtu.display()
        );
    }
}
